//! Mip chains of normal maps keep the average of their normals, unnormalised: its length is
//! the spread specular anti-aliasing reads (Toksvig's `|Nₐ|`).

use glam::Vec3;
use relief_core::material::NormalEncoding;
use relief_core::procedural::{ProceduralKind, generate};
use relief_core::shading::specular_aa::normal_length;
use relief_core::texture::MipLevel;
use relief_core::{ColorSpace, Texels, Texture, TextureRole};

fn vectors(level: &MipLevel) -> Vec<Vec3> {
    let Texels::Rgba8(v) = &level.texels else {
        panic!("8-bit levels expected")
    };
    v.chunks_exact(4)
        .map(|p| Vec3::new(p[0] as f32, p[1] as f32, p[2] as f32) / 255.0 * 2.0 - 1.0)
        .collect()
}

/// The mean of `normal_length` over a level: the Toksvig factor's input as the shader reads it.
fn mean_length(level: &MipLevel) -> f32 {
    let v = vectors(level);
    let sum: f32 = v
        .iter()
        .map(|n| normal_length((*n * 0.5 + 0.5).extend(1.0), NormalEncoding::Xyz))
        .sum();
    sum / v.len() as f32
}

#[test]
fn a_flat_map_keeps_unit_normals_at_every_level() {
    let flat = Texture::from_rgba8(
        "flat",
        64,
        64,
        [128, 128, 255, 255].repeat(64 * 64),
        ColorSpace::Linear,
    )
    .unwrap();
    let chain = flat.mip_chain(TextureRole::Normal);
    assert_eq!(chain.len(), 7);
    for (i, level) in chain.iter().enumerate() {
        assert_eq!(mean_length(level), 1.0, "level {i}");
    }
}

#[test]
fn a_noisy_maps_average_shortens_with_every_level_and_keeps_its_direction() {
    let normal = generate(ProceduralKind::Cobblestones, 256, 2).normal;
    let chain = normal.mip_chain(TextureRole::Normal);
    assert_eq!(chain.len(), 9, "256² has 9 levels down to 1×1");
    let lengths: Vec<f32> = chain.iter().map(mean_length).collect();
    assert!(lengths[0] > 0.97, "the base is unit normals: {lengths:?}");
    // Shorter at every level while the boxes grow past the cobbles' size; then the average is
    // the whole map's (about 0.85) and only 8-bit rounding moves it.
    for i in 1..lengths.len() {
        let slack = if i <= 5 { 0.0 } else { 0.01 };
        assert!(
            lengths[i] < lengths[i - 1] + slack,
            "level {i} is longer than the one above: {lengths:?}"
        );
    }
    assert!(
        lengths[5] < 0.9,
        "8×8 texels of cobbles spread: {lengths:?}"
    );
    // Each texel's direction is the renormalised average of the four above it.
    let (one, two) = (vectors(&chain[1]), vectors(&chain[2]));
    let w = chain[2].width as usize;
    for (j, n) in two.iter().enumerate() {
        let (x, y) = (j % w, j / w);
        let sum: Vec3 = [(0, 0), (1, 0), (0, 1), (1, 1)]
            .iter()
            .map(|(dx, dy)| one[(2 * y + dy) * 2 * w + 2 * x + dx])
            .sum();
        let angle = n.normalize().angle_between(sum.normalize()).to_degrees();
        assert!(angle < 3.0, "texel {j}: {angle}° off the average");
    }
}
