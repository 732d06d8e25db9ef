//! The catalogue's `relief tangents` cases (`docs/bad-inputs.md`, their own table).

use super::{Case, case};

/// `relief tangents` loads through the renderer's loader: the same checks on everything a model
/// names (material libraries and textures stay inside its folder, no FIFOs or devices).
pub fn cases() -> Vec<Case> {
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
