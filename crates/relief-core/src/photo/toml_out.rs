//! The scene-file material of a photo material: its maps by relative path, and a small scene
//! around it so that `relief render STEM.toml` shows it as it is.

use std::fmt::Write;

use super::PhotoMaterial;
use crate::material::NormalConvention;

/// `s` as a TOML basic string.
fn quoted(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if c.is_control() => {
                let _ = write!(out, "\\u{:04X}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// The text of `STEM.toml`.
pub(super) fn material_file(m: &PhotoMaterial, stem: &str, source: &str) -> String {
    let o = &m.options;
    let (specular, shininess) = m.scalars();
    let file = |map: &str| quoted(&format!("{stem}_{map}.png"));
    let convention = match o.convention {
        NormalConvention::OpenGl => "opengl",
        NormalConvention::DirectX => "directx",
    };
    let key = quoted(stem);
    format!(
        "# Made by `relief material` from {source}. `relief render {stem}.toml` shows it; the
# [materials.{key}] table can be copied into any scene file in this folder (the paths are
# relative to the scene file).
# The scene format has one specular strength and one shininess per material: they are the
# mean of {stem}_specular.png and the shininess of the mean of {stem}_gloss.png
# (shininess = 2^(1 + 9 * gloss)); {stem}_cavity.png is for texturing tools.

[materials.{key}]
albedo_map = {albedo}
normal_map = {{ file = {normal}, convention = \"{convention}\" }}
height_map = {{ file = {height}, scale = {depth} }}
occlusion_map = {ao}
specular = {specular:.4}
shininess = {shininess:.2}

[camera]
position = [0.0, 0.0, 2.2]
fov_deg = 40

[[lights]]
kind = \"point\"
position = [1.2, 1.4, 2.0]
intensity = 1.2

[[lights]]
kind = \"directional\"
direction = [0.3, 0.2, -1.0]
intensity = 0.25

[[objects]]
name = \"swatch\"
primitive = \"quad\"
width = 1.6
height = 1.6
material = {key}
",
        albedo = file("albedo"),
        normal = file("normal"),
        height = file("height"),
        ao = file("ao"),
        depth = o.depth,
    )
}
