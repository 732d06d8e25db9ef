#!/usr/bin/env bash
# Builds the fuzz targets with libFuzzer and runs them, without needing cargo-fuzz.
#
#   fuzz/run.sh build                 # nightly build of every target
#   fuzz/run.sh seeds                 # (re)generate fuzz/corpus/TARGET/
#   fuzz/run.sh run TARGET SECONDS    # fuzz one target, crashes to fuzz/artifacts/TARGET/
#
# With cargo-fuzz installed, `cargo +nightly fuzz run TARGET fuzz/corpus/TARGET` works as well.
# CARGO_TARGET_DIR is honoured; keep it apart from the main build's (flags differ).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
cd "$here"
target_dir="${CARGO_TARGET_DIR:-$here/target}"
triple="$(rustc +nightly -vV | sed -n 's/^host: //p')"

flags=(
  -Cpasses=sancov-module
  -Cllvm-args=-sanitizer-coverage-level=4
  -Cllvm-args=-sanitizer-coverage-inline-8bit-counters
  -Cllvm-args=-sanitizer-coverage-pc-table
  -Cllvm-args=-sanitizer-coverage-trace-compares
  --cfg fuzzing
)

case "${1:-}" in
  build)
    RUSTFLAGS="${flags[*]}" CARGO_TARGET_DIR="$target_dir" \
      cargo +nightly build --release --target "$triple" -p relief-fuzz --bins
    ;;
  seeds)
    CARGO_TARGET_DIR="$target_dir" cargo +nightly run --release -p relief-fuzz-seeds -- "$here/corpus"
    ;;
  run)
    name="${2:?target name}"
    seconds="${3:-600}"
    mkdir -p "corpus/$name" "artifacts/$name"
    shift 3 || true
    "$target_dir/$triple/release/$name" "corpus/$name" \
      -artifact_prefix="artifacts/$name/" -max_total_time="$seconds" \
      -rss_limit_mb=4096 -timeout=20 -max_len=262144 -print_final_stats=1 "$@"
    ;;
  *)
    sed -n '2,9p' "$0"
    exit 2
    ;;
esac
