//! The catalogue's cases for `relief tangents` and for bad arguments.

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
        usage(
            "msaa-unsupported",
            &["render", "--msaa", "3"],
            "invalid MSAA sample count '3': use 1 or 4",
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
            "choose a comparison: --lighting, --parallax or --parallax-all",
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
    ]
}
