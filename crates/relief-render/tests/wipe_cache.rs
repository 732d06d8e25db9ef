//! The viewer's wipe compare draws its two sides with one renderer: both sides share one
//! cache of meshes, textures and pipelines, and each side's image is exactly what a renderer
//! of its own would draw, even when the sides differ in target format and samples.

mod common;

use relief_core::material::ParallaxMethod;
use relief_core::presets::{self, WallView};
use relief_core::{LightingModel, OutputEncoding};
use relief_render::{Renderer, render_to_image};

const W: u32 = 96;
const H: u32 = 72;

#[test]
fn both_wipe_sides_share_one_cache_and_draw_what_their_own_renderer_would() {
    let (ctx, mut shared) = common::gpu();
    let a = presets::parallax_wall(ParallaxMethod::Occlusion, WallView::Oblique);
    let mut b = a.clone();
    b.settings.lighting_override = Some(LightingModel::Phong);
    b.settings.output = OutputEncoding::Linear;
    b.settings.msaa = if a.settings.msaa == 1 { 4 } else { 1 };

    let alone = |scene| {
        let mut r = Renderer::for_context(&ctx);
        let img = render_to_image(&mut r, scene, W, H).unwrap();
        (img, r.cached())
    };
    let (a_alone, a_counts) = alone(&a);
    let (b_alone, b_counts) = alone(&b);

    // Two wipe frames: A, B, A, B.
    let mut images = Vec::new();
    for _ in 0..2 {
        for side in [&a, &b] {
            images.push(render_to_image(&mut shared, side, W, H).unwrap());
        }
    }
    let both = shared.cached();
    assert_eq!(both.meshes, a_counts.meshes, "{both:?} vs {a_counts:?}");
    assert_eq!(both.textures, a_counts.textures, "{both:?} vs {a_counts:?}");
    assert_eq!(
        both.bind_groups, a_counts.bind_groups,
        "{both:?} vs {a_counts:?}"
    );
    assert!(
        both.pipelines <= a_counts.pipelines + b_counts.pipelines,
        "{both:?} vs {a_counts:?} + {b_counts:?}"
    );
    assert!(a_counts.textures > 0 && a_counts.meshes > 0, "{a_counts:?}");
    for (i, img) in images.iter().enumerate() {
        let expected = if i % 2 == 0 { &a_alone } else { &b_alone };
        assert!(
            img == expected,
            "wipe frame {} side {} differs",
            i / 2,
            i % 2
        );
    }
    assert!(a_alone != b_alone, "the two sides should differ");
}
