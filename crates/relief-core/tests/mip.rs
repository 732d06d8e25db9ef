//! Mip chains of normal maps keep unit vectors; a plain average would not.

use relief_core::procedural::{ProceduralKind, generate};
use relief_core::texture::MipLevel;
use relief_core::{Texels, TextureRole};

fn lengths(level: &MipLevel) -> Vec<f32> {
    let Texels::Rgba8(v) = &level.texels else {
        panic!("8-bit levels expected")
    };
    v.chunks_exact(4)
        .map(|p| {
            let n = glam::Vec3::new(p[0] as f32, p[1] as f32, p[2] as f32) / 255.0 * 2.0 - 1.0;
            n.length()
        })
        .collect()
}

#[test]
fn normal_map_mips_stay_unit_length_and_plain_averages_shrink() {
    let normal = generate(ProceduralKind::Cobblestones, 256, 2).normal;
    let chain = normal.mip_chain(TextureRole::Normal);
    assert_eq!(chain.len(), 9, "256² has 9 levels down to 1×1");
    for (i, level) in chain.iter().enumerate() {
        assert_eq!(level.width, 256 >> i);
        // 8-bit quantisation alone moves a unit vector's length by up to ~0.007.
        let worst = lengths(level)
            .iter()
            .map(|l| (l - 1.0).abs())
            .fold(0.0, f32::max);
        assert!(worst < 0.012, "level {i}: |n| off by {worst}");
    }
    let plain = normal.mip_chain(TextureRole::Data);
    let shortest = lengths(&plain[4]).into_iter().fold(1.0, f32::min);
    assert!(
        shortest < 0.9,
        "averaging without renormalising should shorten vectors ({shortest})"
    );
}
