//! Every built-in scene against its committed reference image.
//!
//! Limit: mean FLIP ≤ 0.02 (FLIP is 0 for identical images; differences between Mesa's Vulkan
//! and GL rasterisers measure below 0.005). Update references only with
//! `RELIEF_UPDATE_REFERENCES=1`; a failure leaves `-actual` and `-diff` images in
//! `target/test-output/`.

mod common;

use relief_core::presets;
use relief_render::render_to_image;

const MAX_MEAN_FLIP: f32 = 0.02;

fn check_preset(name: &str, width: u32, height: u32) {
    let (_ctx, mut renderer) = common::gpu();
    let scene = presets::by_name(name).unwrap_or_else(|e| panic!("{e}"));
    let image = render_to_image(&mut renderer, &scene, width, height).unwrap();
    common::assert_matches_reference(name, &image, MAX_MEAN_FLIP);
}

#[test]
fn default_scene() {
    check_preset("default", 320, 240);
}

#[test]
fn phong_cutoff() {
    check_preset("phong-cutoff", 320, 240);
}

#[test]
fn parallax_wall() {
    check_preset("parallax-wall", 320, 240);
}

#[test]
fn learnopengl_blinn() {
    check_preset("learnopengl-blinn", 320, 240);
}

#[test]
fn learnopengl_phong() {
    check_preset("learnopengl-phong", 320, 240);
}

#[test]
fn learnopengl_normal() {
    check_preset("learnopengl-normal", 320, 240);
}

#[test]
fn learnopengl_parallax() {
    check_preset("learnopengl-parallax", 320, 240);
}

#[test]
fn learnopengl_steep() {
    check_preset("learnopengl-steep", 320, 240);
}

#[test]
fn learnopengl_pom() {
    check_preset("learnopengl-pom", 320, 240);
}

/// The comparison itself must be able to fail: a changed scene is caught.
#[test]
fn a_changed_scene_exceeds_the_limit() {
    let (_ctx, mut renderer) = common::gpu();
    let a = presets::by_name("default").unwrap();
    let mut b = a.clone();
    b.lights.truncate(1);
    let ia = render_to_image(&mut renderer, &a, 160, 120).unwrap();
    let ib = render_to_image(&mut renderer, &b, 160, 120).unwrap();
    let (mean, _) = common::flip(&ia, &ib);
    assert!(
        mean > MAX_MEAN_FLIP,
        "removing two lights changed mean FLIP by only {mean}"
    );
}
