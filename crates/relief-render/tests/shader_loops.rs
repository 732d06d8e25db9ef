//! The mesh shaders are compiled without wgpu's runtime checks (`pipeline.rs`), so nothing but
//! their own code stops a loop: each must end on a counter, whatever NaNs its floats hold.
//! This reads the WGSL sources and holds every loop to one of two forms:
//! - `for (var i = 0u; i < CONSTANT; i++)`;
//! - `loop { ... }` whose body counts a `u32` up (`n += 1u`) and breaks at `n >= MAX_...`, or
//!   at a `let` bound that is `min(..., MAX_...)`.

use std::path::{Path, PathBuf};

fn shader_files() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("src/shaders");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("reading {}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "wgsl"))
        .collect();
    files.sort();
    assert!(files.len() >= 5, "found only {files:?}");
    files
}

/// The text between the `{` at `open` and its matching `}`.
fn block(src: &str, open: usize) -> &str {
    let mut depth = 0usize;
    for (i, c) in src[open..].char_indices() {
        match c {
            '{' => depth += 1,
            '}' => {
                depth -= 1;
                if depth == 0 {
                    return &src[open + 1..open + i];
                }
            }
            _ => {}
        }
    }
    panic!("unbalanced braces after byte {open}");
}

fn is_constant(name: &str) -> bool {
    !name.is_empty()
        && name
            .chars()
            .all(|c| c.is_ascii_uppercase() || c.is_ascii_digit() || c == '_')
}

/// Whether `bound` is a MAX_ constant, or a `let` in `src` defined as `min(..., MAX_...)`.
fn is_step_limit(src: &str, bound: &str) -> bool {
    if bound.starts_with("MAX_") && is_constant(bound) {
        return true;
    }
    src.lines().any(|line| {
        let line = line.trim();
        line.strip_prefix(&format!("let {bound} = min("))
            .is_some_and(|rest| rest.contains("MAX_"))
    })
}

/// The loop body's counters: names incremented by `+= 1u` and compared `>=` a step limit.
fn bounded_by_counter(src: &str, body: &str) -> bool {
    body.match_indices(" += 1u;").any(|(at, _)| {
        let name = body[..at]
            .rsplit(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
            .next()
            .unwrap_or("");
        !name.is_empty()
            && src.contains(&format!("var {name} = 0u;"))
            && body
                .match_indices(&format!("{name} >= "))
                .any(|(cmp, pat)| {
                    let rest = &body[cmp + pat.len()..];
                    let bound: String = rest
                        .chars()
                        .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                        .collect();
                    is_step_limit(src, &bound)
                })
    })
}

fn loop_faults(name: &str, src: &str) -> Vec<String> {
    let mut faults = Vec::new();
    let line_of = |at: usize| src[..at].lines().count() + 1;
    if src.contains("while ") || src.contains("while(") {
        faults.push(format!("{name}: a while loop"));
    }
    for (at, _) in src.match_indices("for (") {
        let header = &src[at..at + src[at..].find(')').unwrap() + 1];
        let ok = header
            .strip_prefix("for (var ")
            .and_then(|h| h.split_once(" = 0u; "))
            .and_then(|(var, rest)| {
                let (bound, step) = rest.strip_prefix(&format!("{var} < "))?.split_once("; ")?;
                Some(is_constant(bound) && step == format!("{var}++)"))
            })
            .unwrap_or(false);
        if !ok {
            faults.push(format!(
                "{name}:{}: `{header}` is not `for (var i = 0u; i < CONSTANT; i++)`",
                line_of(at)
            ));
        }
    }
    for (at, _) in src.match_indices("loop {") {
        let open = at + "loop ".len();
        if !bounded_by_counter(src, block(src, open)) {
            faults.push(format!(
                "{name}:{}: a loop without a u32 counter broken at a MAX_ step limit",
                line_of(at)
            ));
        }
    }
    faults
}

#[test]
fn every_shader_loop_ends_on_a_counted_step_limit() {
    let mut faults = Vec::new();
    let mut loops = 0;
    for path in shader_files() {
        let src = std::fs::read_to_string(&path).unwrap();
        loops += src.matches("loop {").count() + src.matches("for (").count();
        faults.extend(loop_faults(
            &path.file_name().unwrap().to_string_lossy(),
            &src,
        ));
    }
    assert!(faults.is_empty(), "{}", faults.join("\n"));
    // The marches, searches and shadow kernels: the check must see them to mean anything.
    assert!(loops >= 10, "only {loops} loops found");
}

#[test]
fn the_check_refuses_loops_that_only_floats_end() {
    let float_ended = "fn f() {\n    var r = 4.0;\n    loop {\n        r -= 1.0;\n        if r < 0.0 { break; }\n    }\n}\n";
    assert_eq!(loop_faults("t", float_ended).len(), 1);
    let counted_but_unlimited = "fn f(n: u32) {\n    var i = 0u;\n    loop {\n        i += 1u;\n        if i >= n { break; }\n    }\n}\n";
    assert_eq!(loop_faults("t", counted_but_unlimited).len(), 1);
    let for_on_uniform = "fn f() {\n    for (var i = 0u; i < draw.count; i++) {\n    }\n}\n";
    assert_eq!(loop_faults("t", for_on_uniform).len(), 1);
    let counted = "fn f(n: u32) {\n    var i = 0u;\n    let count = min(n, MAX_REFINE_STEPS);\n    loop {\n        i += 1u;\n        if i >= count { break; }\n    }\n    var k = 0u;\n    loop {\n        k += 1u;\n        if k >= MAX_PARALLAX_STEPS { break; }\n    }\n    for (var j = 0u; j < POISSON_TAPS; j++) {\n    }\n}\n";
    assert_eq!(loop_faults("t", counted), Vec::<String>::new());
}
