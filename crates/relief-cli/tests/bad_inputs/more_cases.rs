//! The catalogue's cases for `relief tangents`, `relief diff`, `relief material`, for bad
//! arguments and for outputs that cannot be written.

use super::{Case, case, usage};

pub(super) fn tangents_cases() -> Vec<Case> {
    vec![
        case(
            "tangents-index-out-of-range",
            &["tangents", "oob.obj"],
            "oob.obj: line 3: position index 3 is out of range (2 defined)",
        ),
        case(
            "tangents-nan",
            &["tangents", "nan.obj"],
            "nan.obj: object 0 (unnamed_object): position of vertex 0 is not finite",
        ),
        case(
            "tangents-fifo",
            &["tangents", "fifo.obj"],
            "cannot read fifo.obj: it is not a regular file",
        ),
        case(
            "tangents-unknown",
            &["tangents", "nope"],
            "\"nope\" is neither a primitive (quad, plane, cube, sphere, torus) nor a model file",
        ),
        case(
            "tangents-mtllib-device",
            &["tangents", "mtl-device.obj"],
            "mtl-device.obj: /dev/zero is outside the asset folder",
        ),
        case(
            "tangents-mtllib-device-allowed",
            &["tangents", "mtl-device.obj", "--allow-outside-paths"],
            "mtl-device.obj: material library /dev/zero: is not a file",
        ),
        case(
            "tangents-mtllib-fifo",
            &["tangents", "mtl-fifo.obj"],
            "mtl-fifo.obj: material library fifo.mtl: is not a file",
        ),
        case(
            "tangents-texture-fifo",
            &["tangents", "map-fifo.obj"],
            "map-fifo.mtl: texture fifo.png: is not a file",
        ),
        case(
            "tangents-mtllib-outside",
            &["tangents", "mtl-outside.obj"],
            "mtl-outside.obj: ../outside.mtl is outside the asset folder",
        ),
        case(
            "tangents-mtllib-absolute",
            &["tangents", "mtl-absolute.obj"],
            "mtl-absolute.obj: /etc/hostname is outside the asset folder",
        ),
        case(
            "tangents-texture-outside",
            &["tangents", "map-outside.obj"],
            "../h.png is outside the asset folder",
        ),
        case(
            "tangents-mtl-short-colour",
            &["tangents", "mtl-short.obj"],
            "Kd needs 1 or 3 numbers, found '0.5 0.5'",
        ),
        case(
            "tangents-mtl-not-a-number",
            &["tangents", "mtl-word.obj"],
            "Kd: 'red' is not a number",
        ),
        case(
            "tangents-output-not-glb",
            &["tangents", "cyclic.gltf", "-o", "out.gltf"],
            "-o out.gltf: the output is a GLB file and must end in .glb",
        ),
        case(
            "tangents-output-is-input",
            &["tangents", "magic.glb", "-o", "./magic.glb"],
            "output ./magic.glb is also an input; refusing to overwrite it",
        ),
    ]
}

pub(super) fn argument_cases() -> Vec<Case> {
    vec![
        case(
            "preset-unknown",
            &["render", "--preset", "nope"],
            "unknown preset 'nope'; known presets: default,",
        ),
        usage(
            "size-zero",
            &["render", "--size", "0x10"],
            "invalid size '0x10': expected WIDTHxHEIGHT with each side 1 to 16384",
        ),
        usage(
            "size-giant",
            &["compare", "--lighting", "--size", "99999x99999"],
            "invalid size '99999x99999'",
        ),
        case(
            "time-without-model",
            &["render", "--time", "1.5"],
            "--time and --animation pose glTF models: give a model or a scene file",
        ),
        usage(
            "time-nan",
            &["render", "--time", "nan"],
            "invalid time 'nan': expected a finite number of seconds",
        ),
        usage(
            "msaa-unsupported",
            &["render", "--msaa", "3"],
            "invalid MSAA sample count '3': use 1 or 4",
        ),
        usage(
            "shadow-map-size-giant",
            &["render", "--shadow-map-size", "9000"],
            "9000 is not in 16..=8192",
        ),
        usage(
            "strength-nan",
            &["bake", "h.png", "--strength", "nan", "-o", "out-s.png"],
            "invalid strength 'nan': expected a finite number",
        ),
        usage(
            "procedural-size-zero",
            &["procedural", "bricks", "--size", "0", "-o", "out-p"],
            "0 is not in 1..=16384",
        ),
        usage(
            "procedural-size-giant",
            &["procedural", "bricks", "--size", "100000", "-o", "out-p"],
            "100000 is not in 1..=16384",
        ),
        case(
            "compare-no-figure",
            &["compare", "-o", "out-c.png"],
            "choose a comparison: --lighting, --parallax, --parallax-all, --tbn, --convention, \
             --debug-views, --shadows, --shadow-filters, --specular-aa or --silhouette",
        ),
        usage(
            "orbit-malformed",
            &["render", "--orbit", "60", "-o", "out-o.png"],
            "invalid orbit '60': expected AZIMUTH,ELEVATION[,DISTANCE] in degrees, e.g. 60,0,3.5",
        ),
        usage(
            "orbit-elevation",
            &[
                "compare",
                "--parallax",
                "--orbit",
                "0,95",
                "-o",
                "out-o.png",
            ],
            "invalid orbit '0,95': elevation must be between -90 and 90 degrees",
        ),
        usage(
            "orbit-distance",
            &["bench", "--orbit", "10,10,0"],
            "invalid orbit '10,10,0': distance must be a positive number",
        ),
        usage(
            "orbit-and-view",
            &[
                "render",
                "--orbit",
                "0,0",
                "--view",
                "top",
                "-o",
                "out-o.png",
            ],
            "the argument '--orbit <AZ,EL[,DIST]>' cannot be used with '--view <VIEW>'",
        ),
        case(
            "bench-zero-frames",
            &["bench", "--frames", "0"],
            "--frames must be at least 1",
        ),
        case(
            "view-script-orbit-nan",
            &["view", "--frames", "1", "--script-orbit", "nan"],
            "--script-orbit must be a number of degrees between -360 and 360, not NaN",
        ),
        case(
            "bake-output-unknown-format",
            &["bake", "h.png", "-o", "out-u.bmp"],
            "cannot write out-u.bmp: unknown output format \".bmp\" (supported: .png, .tga, .exr, .jpg/.jpeg)",
        ),
        case(
            "bake-output-jpeg",
            &["bake", "h.png", "-o", "out-j.jpg"],
            "cannot write out-j.jpg: JPEG is lossy and for colour maps only",
        ),
        case(
            "bake-cone-not-png",
            &["bake", "--cone", "h.png", "-o", "out-c.tga"],
            "a cone map is written as PNG: out-c.tga does not end in .png",
        ),
        case(
            "bake-cone-truncated",
            &["bake", "--cone", "cut.png", "-o", "out-c.png"],
            "cannot decode texture cut.png: unexpected end of file",
        ),
        case(
            "bake-output-tga-16-bit",
            &["bake", "h.png", "--bits", "16", "-o", "out-t.tga"],
            "cannot write out-t.tga: TGA holds 8 bits per channel; use .png or .exr for 16-bit",
        ),
        case(
            "bake-batch-to-one-file",
            &["bake", "h.png", "cut.png", "-o", "out-b.png"],
            "with several inputs, -o must be a folder or a pattern with {stem}",
        ),
        case(
            "bake-batch-same-output",
            &["bake", "h.png", "sub/h.png", "-o", "out-batch/"],
            "h.png and sub/h.png would both be written to out-batch/h_normal.png",
        ),
        case(
            "bake-batch-one-bad",
            &["bake", "h.png", "cut.png", "-o", "out-one/{stem}_n.png"],
            "1 of 2 files failed: cut.png",
        ),
        case(
            "procedural-output-named-like-a-file",
            &["procedural", "bricks", "--size", "8", "-o", "out-p.png"],
            "-o out-p.png looks like a file name, but relief procedural writes three maps",
        ),
        case(
            "procedural-pattern-without-map",
            &[
                "procedural",
                "bricks",
                "--size",
                "8",
                "-o",
                "out-{kind}.png",
            ],
            "the pattern out-{kind}.png needs {map} too",
        ),
        case(
            "doctor-strict-warning",
            &["doctor", "--strict", "--role", "normal", "h.png"],
            "--strict: 1 of 1 maps have warnings",
        ),
        case(
            "fix-output-unknown-format",
            &["fix", "flip-green", "h.png", "-o", "out-f.webp"],
            "cannot write out-f.webp: unknown output format \".webp\"",
        ),
        case(
            "fix-output-is-input",
            &["fix", "renormalise", "h.png", "-o", "h.png"],
            "refusing to overwrite the input h.png with the output",
        ),
    ]
}

pub(super) fn diff_cases() -> Vec<Case> {
    vec![
        case(
            "diff-missing",
            &["diff", "missing.png", "h.png"],
            "cannot read texture missing.png: No such file or directory",
        ),
        case(
            "diff-corrupt",
            &["diff", "h.png", "cut.png", "-o", "out-diff.png"],
            "cannot decode texture cut.png: unexpected end of file",
        ),
        case(
            "diff-size-mismatch",
            &["diff", "h.png", "small.png", "-o", "out-diff.png"],
            "cannot compare h.png with small.png: the images differ in size: 16×16 and 8×8",
        ),
        case(
            "diff-output-is-input",
            &["diff", "h.png", "small.png", "-o", "./small.png"],
            "output ./small.png is also an input; refusing to overwrite it",
        ),
        usage(
            "diff-flip-limit-out-of-range",
            &["diff", "h.png", "h.png", "--max-flip", "2"],
            "invalid FLIP limit '2': expected a number from 0 to 1",
        ),
        usage(
            "diff-one-image",
            &["diff", "h.png"],
            "the following required arguments were not provided",
        ),
    ]
}

pub(super) fn material_cases() -> Vec<Case> {
    vec![
        case(
            "material-missing",
            &["material", "missing.png", "-o", "out-m"],
            "relief material missing.png: cannot read texture missing.png: No such file or directory",
        ),
        case(
            "material-not-an-image",
            &["material", "text.png", "-o", "out-m"],
            "relief material text.png: cannot decode texture text.png: Format error decoding Png: Invalid PNG signature.",
        ),
        case(
            "material-output-is-a-file",
            &["material", "h.png", "-o", "notes.bin"],
            "cannot write into notes.bin: it is not a directory",
        ),
        case(
            "material-output-named-like-a-file",
            &["material", "h.png", "small.png", "-o", "out-m.png"],
            "-o out-m.png looks like a file name, but relief material writes a folder of maps: give a folder (e.g. out/) or a pattern with {stem} (e.g. materials/{stem})",
        ),
        case(
            "material-one-preview-for-several",
            &[
                "material",
                "h.png",
                "small.png",
                "-o",
                "out-m",
                "--preview",
                "out-p.png",
            ],
            "with several photos, --preview needs {stem} (e.g. previews/{stem}.png), not the one file out-p.png",
        ),
        case(
            "material-option-out-of-range",
            &["material", "h.png", "-o", "out-m", "--gloss", "2"],
            "--gloss 2 must be within 0 to 1",
        ),
        case(
            "material-photo-is-its-own-output",
            &["material", "h.png", "-o", ".", "--preview", "h.png"],
            "output h.png is also an input; refusing to overwrite it",
        ),
    ]
}

/// Outputs that cannot be written, or would overwrite an input.
pub(super) fn output_cases() -> Vec<Case> {
    vec![
        case(
            "output-disk-full-bake",
            &["bake", "h.png", "-o", "/dev/full"],
            "cannot write /dev/full: No space left on device",
        ),
        case(
            "output-disk-full-render",
            &[
                "render",
                "--preset",
                "phong-cutoff",
                "--size",
                "16x16",
                "-o",
                "/dev/full",
            ],
            "cannot write /dev/full: No space left on device",
        ),
        case(
            "output-disk-full-compare",
            &[
                "compare",
                "--lighting",
                "--size",
                "16x16",
                "-o",
                "/dev/full",
            ],
            "cannot write /dev/full: No space left on device",
        ),
        case(
            "output-directory",
            &["render", "--size", "16x16", "-o", "dir.png"],
            "cannot write dir.png: it is a directory",
        ),
        case(
            "output-missing-folder",
            &["bake", "h.png", "-o", "no/such/out.png"],
            "cannot write no/such/out.png: No such file or directory",
        ),
        case(
            "output-under-a-file",
            &["bake", "h.png", "-o", "notes.bin/out.png"],
            "cannot write notes.bin/out.png: Not a directory",
        ),
        case(
            "output-is-input-bake",
            &["bake", "h.png", "-o", "./h.png"],
            "refusing to overwrite the input ./h.png with the output",
        ),
        case(
            "output-is-input-render",
            &["render", "ok.toml", "--size", "16x16", "-o", "ok.toml"],
            "output ok.toml is also an input; refusing to overwrite it",
        ),
        case(
            "output-folder-is-a-file",
            &["procedural", "bricks", "--size", "8", "-o", "notes.bin"],
            "cannot write into notes.bin: it is not a directory",
        ),
    ]
}
