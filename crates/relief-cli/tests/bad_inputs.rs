//! The bad-input catalogue (`docs/bad-inputs.md`): every broken file, argument and output the
//! `relief` binary is known to meet, run through the real binary. Each must fail with exit
//! status 1 (2 for argument errors), print exactly one `error:` line containing the expected
//! text, never panic, and leave no output or temporary file behind.
//!
//! The inputs are made by `fixtures` at test time (see `bad_inputs/README.md`).

#[path = "bad_inputs/budget.rs"]
mod budget;
#[path = "bad_inputs/fixtures.rs"]
mod fixtures;
#[path = "bad_inputs/hardening.rs"]
mod hardening;
#[path = "bad_inputs/more_cases.rs"]
mod more_cases;

use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::process::Command;

use fixtures::Fixtures;
use more_cases::{argument_cases, diff_cases, material_cases, output_cases, tangents_cases};

/// One catalogue entry.
struct Case {
    /// Its name in `docs/bad-inputs.md`.
    id: &'static str,
    args: Vec<OsString>,
    /// Text the one error line must contain.
    want: String,
    /// 1 for a failed run, 2 for arguments clap refuses, 0 for a run that must succeed (with
    /// `want` in its output and no `error:` line).
    code: i32,
    /// Outputs that must not exist afterwards (relative to the fixture folder).
    outputs: Vec<PathBuf>,
    /// Environment variables set for the run.
    env: Vec<(&'static str, &'static str)>,
}

fn case(id: &'static str, args: &[&str], want: &str) -> Case {
    Case {
        id,
        args: args.iter().map(OsString::from).collect(),
        want: want.to_owned(),
        code: 1,
        outputs: args
            .windows(2)
            .filter(|w| w[0] == "-o" && w[1].starts_with("out"))
            .map(|w| PathBuf::from(w[1]))
            .collect(),
        env: Vec::new(),
    }
}

fn usage(id: &'static str, args: &[&str], want: &str) -> Case {
    Case {
        code: 2,
        ..case(id, args, want)
    }
}

/// Runs every case and reports all failures at once.
fn run_all(fx: &Fixtures, cases: Vec<Case>) {
    let mut failures = Vec::new();
    for c in &cases {
        if let Err(e) = run(fx.dir(), c) {
            failures.push(format!("{}: {e}", c.id));
        }
    }
    assert!(failures.is_empty(), "\n{}", failures.join("\n"));
}

fn run(dir: &Path, c: &Case) -> Result<(), String> {
    let o = Command::new(env!("CARGO_BIN_EXE_relief"))
        .args(&c.args)
        .current_dir(dir)
        .env("RUST_BACKTRACE", "0")
        .env_remove(relief_core::budget::ENV_VAR)
        .envs(c.env.iter().copied())
        .output()
        .map_err(|e| format!("cannot run relief: {e}"))?;
    let err = String::from_utf8_lossy(&o.stderr);
    if err.contains("panicked") {
        return Err(format!("panicked: {err}"));
    }
    if o.status.code() != Some(c.code) {
        return Err(format!(
            "exit status {:?}, expected {}: {err}",
            o.status, c.code
        ));
    }
    let errors: Vec<&str> = err.lines().filter(|l| l.starts_with("error:")).collect();
    if c.code == 0 {
        let all = format!("{}{err}", String::from_utf8_lossy(&o.stdout));
        return match (errors.is_empty(), all.contains(&c.want)) {
            (true, true) => Ok(()),
            (false, _) => Err(format!("succeeded with an error line: {err}")),
            (true, false) => Err(format!("output does not contain {:?}: {all}", c.want)),
        };
    }
    if errors.len() != 1 {
        return Err(format!("expected one error line, got: {err}"));
    }
    if !errors[0].contains(&c.want) {
        return Err(format!("{:?} does not contain {:?}", errors[0], c.want));
    }
    for out in &c.outputs {
        if dir.join(out).exists() {
            return Err(format!("left {} behind", out.display()));
        }
    }
    let leftovers = fixtures::temporaries(dir);
    if !leftovers.is_empty() {
        return Err(format!("left temporary files: {leftovers:?}"));
    }
    Ok(())
}

fn image_cases(fx: &Fixtures) -> Vec<Case> {
    let unreadable = fx.unreadable();
    let mut cases = vec![
        case(
            "image-empty",
            &["bake", "empty.png", "-o", "out-a.png"],
            "cannot decode texture empty.png: unexpected end of file",
        ),
        case(
            "image-truncated",
            &["bake", "cut.png", "-o", "out-b.png"],
            "cannot decode texture cut.png: unexpected end of file",
        ),
        case(
            "image-wrong-magic",
            &["bake", "text.png", "-o", "out-c.png"],
            "cannot decode texture text.png: Format error decoding Png: Invalid PNG signature.",
        ),
        case(
            "image-unknown-format",
            &["doctor", "notes.bin"],
            "cannot decode texture notes.bin: not a PNG, JPEG, TGA, HDR or EXR image",
        ),
        case(
            "image-zero-size",
            &["bake", "zero.png", "-o", "out-d.png"],
            "cannot decode texture zero.png: Format error decoding Png: Invalid image dimensions",
        ),
        case(
            "image-giant",
            &["doctor", "giant.png"],
            "texture giant.png is too large: 100000×100000 exceeds the limit of 16384×16384",
        ),
        case(
            "image-missing",
            &["bake", "missing.png", "-o", "out-e.png"],
            "cannot read texture missing.png: No such file or directory",
        ),
        case(
            "image-directory",
            &["bake", "dir.png", "-o", "out-f.png"],
            "cannot read texture dir.png: it is a directory",
        ),
        case(
            "image-fifo",
            &["doctor", "fifo.png"],
            "cannot read texture fifo.png: it is not a regular file",
        ),
        case(
            "image-device",
            &["doctor", "/dev/zero"],
            "cannot read texture /dev/zero: it is not a regular file",
        ),
        case(
            "image-truncated-doctor",
            &["doctor", "cut.png"],
            "relief doctor cut.png: cannot decode texture cut.png: unexpected end of file",
        ),
        case(
            "image-unreadable",
            &["doctor", unreadable.name],
            &unreadable.want_texture,
        ),
        case(
            "image-normal-map-truncated",
            &["bake", "--to-height", "cut.png", "-o", "out-g.png"],
            "cannot decode texture cut.png: unexpected end of file",
        ),
    ];
    let mut non_utf8 = case(
        "image-non-utf8-path",
        &["bake"],
        "cannot decode texture \u{fffd}\u{fffd}.png: Format error decoding Png",
    );
    non_utf8.args.push(fixtures::non_utf8_name());
    non_utf8
        .args
        .extend(["-o", "out-h.png"].map(OsString::from));
    non_utf8.outputs.push("out-h.png".into());
    cases.push(non_utf8);
    cases
}

fn model_cases() -> Vec<Case> {
    let r = |file: &'static str| -> Vec<&'static str> {
        vec!["render", file, "--size", "16x16", "-o", "out.png"]
    };
    vec![
        case(
            "scene-missing",
            &["render", "--scene", "missing.toml"],
            "cannot read missing.toml: No such file or directory",
        ),
        case(
            "scene-syntax",
            &r("syntax.toml"),
            "syntax.toml: line 1, column 8: unclosed table",
        ),
        case(
            "scene-unknown-key",
            &r("unknown.toml"),
            "unknown.toml: line 2, column 1: unknown field `sizee`",
        ),
        case(
            "scene-not-utf8",
            &r("latin1.toml"),
            "latin1.toml: not UTF-8 text",
        ),
        case(
            "scene-giant-procedural",
            &r("giant.toml"),
            "giant.toml: object 0 material: albedo_map: procedural size 100000 must be within 1..=16384",
        ),
        case(
            "scene-giant-mesh",
            &r("segments.toml"),
            "segments.toml: object 0: segments must be within 3..=2048, not 4000000000",
        ),
        case(
            "scene-shadow-bias",
            &r("shadow-bias.toml"),
            "shadow-bias.toml: light 0: shadow.bias -1 must be within 0..=100 (texels)",
        ),
        case(
            "scene-shadow-map-size",
            &r("shadow-size.toml"),
            "shadow-size.toml: render: shadow_map_size 100000 must be within 16..=8192",
        ),
        case(
            "scene-nan",
            &r("nan.toml"),
            "nan.toml: object 0: translate must be finite",
        ),
        case(
            "scene-time-on-primitive",
            &r("posed-cube.toml"),
            "posed-cube.toml: object 0: time applies to models, not to a primitive",
        ),
        case(
            "scene-missing-texture",
            &r("missing-texture.toml"),
            "missing-texture.toml: missing texture gone.png",
        ),
        case(
            "scene-outside-folder",
            &r("outside.toml"),
            "is outside the asset folder",
        ),
        case(
            "scene-texture-truncated",
            &r("cut-texture.toml"),
            "cut.png: unexpected end of file",
        ),
        case(
            "model-unknown-type",
            &r("model.fbx"),
            "model.fbx: unknown file type (expected .gltf, .glb, .obj or .toml)",
        ),
        case(
            "obj-index-out-of-range",
            &r("oob.obj"),
            "oob.obj: line 3: position index 3 is out of range (2 defined)",
        ),
        case(
            "obj-nan",
            &r("nan.obj"),
            "nan.obj: object 0 (unnamed_object): position of vertex 0 is not finite",
        ),
        case("obj-empty", &r("empty.obj"), "empty.obj: no faces"),
        case(
            "gltf-cyclic-nodes",
            &r("cyclic.gltf"),
            "cyclic.gltf: node 0: is part of a cycle in the node hierarchy",
        ),
        case(
            "gltf-index-out-of-range",
            &r("oob.gltf"),
            "oob.gltf: mesh 0 primitive 0: index 7 at position 2 is out of range (mesh has 3 vertices)",
        ),
        case(
            "gltf-nan",
            &r("nan.gltf"),
            "nan.gltf: mesh 0 primitive 0: position of vertex 1 is not finite",
        ),
        case(
            "gltf-giant-accessor",
            // A budget big enough to admit it, so the accessor's own check is what refuses it.
            &[
                "render",
                "huge.gltf",
                "--size",
                "16x16",
                "-o",
                "out.png",
                "--max-memory",
                "200G",
            ],
            "huge.gltf: mesh 0 primitive 0: POSITION: accessor 0: 1000000000 elements",
        ),
        case(
            "glb-truncated",
            &r("cut.glb"),
            "cut.glb: truncated .glb: its header declares 255 bytes but the file has 12",
        ),
        case(
            "glb-wrong-magic",
            &r("magic.glb"),
            "magic.glb: invalid glTF JSON",
        ),
        case(
            "bench-bad-model",
            &["bench", "oob.obj", "--frames", "1"],
            "oob.obj: line 3: position index 3 is out of range",
        ),
        case(
            "scene-alpha",
            &r("alpha.toml"),
            "alpha.toml: object 0 material: alpha must be within 0..=1, not 2",
        ),
        case(
            "gltf-skin-joint",
            &r("skin.gltf"),
            "skin.gltf: mesh 0 primitive 0: JOINTS_0: vertex 0 names joint 5 of a skin with 1 joint",
        ),
        case(
            "scene-wrap",
            &r("wrap.toml"),
            "wrap.toml: line 3, column 12: unknown variant `mirrored`, expected one of `repeat`, `clamp`, `mirror`",
        ),
        case(
            "obj-opacity-map-missing",
            &r("no-mask.obj"),
            "missing texture gone-mask.png",
        ),
    ]
}

#[test]
fn broken_images() {
    let fx = Fixtures::new();
    run_all(&fx, image_cases(&fx));
}

#[test]
fn broken_models_and_scenes() {
    run_all(&Fixtures::new(), model_cases());
}

#[test]
fn broken_models_for_tangents() {
    run_all(&Fixtures::new(), tangents_cases());
}

#[test]
fn bad_arguments() {
    run_all(&Fixtures::new(), argument_cases());
}

#[test]
fn bad_images_to_compare() {
    let fx = Fixtures::new();
    run_all(&fx, diff_cases());
    assert!(fx.dir().join("small.png").is_file(), "the input must stay");
}

#[test]
fn bad_outputs() {
    let fx = Fixtures::new();
    run_all(&fx, output_cases());
    run_all(&fx, material_cases());
    assert_eq!(
        std::fs::read(fx.dir().join("ok.toml")).unwrap(),
        fixtures::OK_SCENE.as_bytes(),
        "the input must be untouched"
    );
    assert!(fixtures::is_char_device(Path::new("/dev/full")));
}

#[test]
fn hardened_inputs_and_outputs() {
    let fx = Fixtures::new();
    hardening::make(fx.dir());
    let before = fixtures::snapshot(fx.dir());
    run_all(&fx, hardening::cases());
    let after = fixtures::snapshot(fx.dir());
    for (name, bytes) in &before {
        assert_eq!(after.get(name), Some(bytes), "input {name} changed");
    }
    for partial in [
        "blocked/bricks_albedo.png",
        "blocked/h_albedo.png",
        "full/bricks_albedo.png",
        "full/bricks_height.png",
    ] {
        assert!(!fx.dir().join(partial).exists(), "{partial} was written");
    }
}

#[test]
fn over_the_memory_budget() {
    let fx = Fixtures::new();
    budget::write_fixtures(fx.dir());
    run_all(&fx, budget::cases());
}

/// Every case above has a row in the catalogue, and every row a case.
#[test]
fn the_catalogue_lists_every_case() {
    let doc = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../docs/bad-inputs.md"
    ))
    .expect("docs/bad-inputs.md");
    let rows: Vec<&str> = doc
        .lines()
        .filter_map(|l| l.strip_prefix("| `"))
        .filter_map(|l| l.split('`').next())
        .collect();
    let fx = Fixtures::new();
    let all = [
        image_cases(&fx),
        model_cases(),
        tangents_cases(),
        argument_cases(),
        diff_cases(),
        output_cases(),
        material_cases(),
        hardening::cases(),
        budget::cases(),
    ];
    let ids: Vec<&str> = all.iter().flatten().map(|c| c.id).collect();
    assert!(ids.len() >= 50, "only {} cases", ids.len());
    for id in &ids {
        assert!(rows.contains(id), "docs/bad-inputs.md has no row for {id}");
    }
    for row in &rows {
        assert!(
            ids.contains(row),
            "docs/bad-inputs.md lists {row}, which no test runs"
        );
    }
}
