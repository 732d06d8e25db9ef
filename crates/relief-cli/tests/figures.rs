//! `relief compare`'s figures and `--orbit` through the binary: labels stay inside their
//! panels at any size, walls fill their panels, figures are the same from run to run, and an
//! orbit is the camera a scene file would place there.

mod common;

use common::{ok, relief};
use image::{Rgba, RgbaImage};

const BACKGROUND: Rgba<u8> = Rgba([24, 24, 28, 255]);
const INK: Rgba<u8> = Rgba([235, 235, 235, 255]);
const GAP: u32 = 4;
/// `--parallax-all` shows every method, one panel each.
const ALL_PANELS: u32 = relief_core::material::ParallaxMethod::ALL.len() as u32;

fn compare(dir: &std::path::Path, args: &[&str], out: &str) -> RgbaImage {
    let mut all = vec!["compare"];
    all.extend_from_slice(args);
    all.extend_from_slice(&["-o", out]);
    ok(&relief(dir, &all));
    image::open(dir.join(out)).unwrap().into_rgba8()
}

/// The panel images of a one-row figure of `n` panels `w`×`h`: they sit at the bottom.
fn panels(img: &RgbaImage, n: u32, w: u32, h: u32) -> Vec<RgbaImage> {
    assert_eq!(img.width(), n * w + (n - 1) * GAP);
    let top = img.height() - h;
    (0..n)
        .map(|i| image::imageops::crop_imm(img, i * (w + GAP), top, w, h).to_image())
        .collect()
}

/// Share of the panel taken by its single most common colour: a flat background shows as a
/// large share, a textured wall has none.
fn flat_share(p: &RgbaImage) -> f64 {
    let mut counts = std::collections::HashMap::new();
    for px in p.pixels() {
        *counts.entry(px.0).or_insert(0u32) += 1;
    }
    f64::from(*counts.values().max().unwrap()) / f64::from(p.width() * p.height())
}

#[test]
fn parallax_all_labels_stay_inside_their_panels_and_walls_fill_them_at_three_sizes() {
    let dir = tempfile::tempdir().unwrap();
    for (w, h) in [(112, 84), (200, 150), (320, 240)] {
        let size = format!("{w}x{h}");
        let img = compare(dir.path(), &["--parallax-all", "--size", &size], "all.png");
        let n = ALL_PANELS;
        let header = img.height() - h;
        assert!(header >= 10, "{size}: header {header}");
        for i in 0..n {
            let (x0, x1) = (i * (w + GAP), i * (w + GAP) + w);
            // The gap between this panel and the next is bare, from top to bottom.
            if i + 1 < n {
                for x in x1..x1 + GAP {
                    for y in 0..img.height() {
                        assert_eq!(
                            *img.get_pixel(x, y),
                            BACKGROUND,
                            "{size}: gap pixel {x},{y}"
                        );
                    }
                }
            }
            // The label is drawn, inside its column with room on both sides, and centred.
            let ink: Vec<u32> = (x0..x1)
                .flat_map(|x| (0..header).map(move |y| (x, y)))
                .filter(|&(x, y)| *img.get_pixel(x, y) == INK)
                .map(|(x, _)| x)
                .collect();
            assert!(!ink.is_empty(), "{size}: panel {i} has no label");
            let (lo, hi) = (*ink.iter().min().unwrap(), *ink.iter().max().unwrap());
            assert!(
                lo > x0 && hi < x1 - 1,
                "{size}: panel {i} label spans {lo}..{hi}"
            );
            let centre = (lo + hi) as f64 / 2.0 - (x0 + x1 - 1) as f64 / 2.0;
            assert!(
                centre.abs() <= 4.0,
                "{size}: panel {i} label off-centre by {centre}"
            );
            // No ink reaches into the image below the header.
            for y in header..img.height() {
                for x in x0..x1 {
                    assert_ne!(
                        *img.get_pixel(x, y),
                        INK,
                        "{size}: ink in panel {i} at {x},{y}"
                    );
                }
            }
        }
        for (i, p) in panels(&img, n, w, h).iter().enumerate() {
            let flat = flat_share(p);
            assert!(
                flat < 0.05,
                "{size}: panel {i} is {:.0}% one colour",
                flat * 100.0
            );
        }
    }
}

#[test]
fn figures_are_the_same_from_run_to_run_unless_timed() {
    let dir = tempfile::tempdir().unwrap();
    let args = ["--parallax-all", "--size", "96x72"];
    let a = compare(dir.path(), &args, "a.png");
    compare(dir.path(), &args, "b.png");
    let bytes = |f: &str| std::fs::read(dir.path().join(f)).unwrap();
    assert!(
        bytes("a.png") == bytes("b.png"),
        "two runs gave two figures"
    );
    let timed = compare(
        dir.path(),
        &[
            "--parallax-all",
            "--size",
            "96x72",
            "--timings",
            "--frames",
            "2",
        ],
        "t.png",
    );
    assert!(
        panels(&a, ALL_PANELS, 96, 72) == panels(&timed, ALL_PANELS, 96, 72),
        "timing changed the images"
    );
    assert!(a != timed, "the labels carry no times");
}

#[test]
fn compare_parallax_takes_a_view() {
    let dir = tempfile::tempdir().unwrap();
    let front = compare(
        dir.path(),
        &["--parallax", "--size", "96x72", "--view", "front"],
        "f.png",
    );
    let grazing = compare(
        dir.path(),
        &["--parallax", "--size", "96x72", "--orbit", "72,0"],
        "g.png",
    );
    let named = compare(
        dir.path(),
        &["--parallax-all", "--size", "96x72", "--view", "front"],
        "n.png",
    );
    let default = compare(dir.path(), &["--parallax-all", "--size", "96x72"], "d.png");
    assert!(
        front != grazing,
        "--view front and --orbit 72,0 give the same figure"
    );
    assert!(named != default, "--parallax-all ignored --view");
}

#[test]
fn tbn_figure_shows_where_the_strategies_differ_and_convention_figure_flips_the_light() {
    let dir = tempfile::tempdir().unwrap();
    let img = compare(dir.path(), &["--tbn", "--size", "160x120"], "tbn.png");
    let p = panels(&img, 3, 160, 120);
    assert!(p[0] != p[1], "world and tangent agree on a coarse sphere");
    let lit = p[2]
        .pixels()
        .filter(|px| px[0].max(px[1]).max(px[2]) > 40)
        .count();
    assert!(lit > 100, "the amplified difference shows ({lit} pixels)");

    let img = compare(
        dir.path(),
        &["--convention", "--size", "160x120"],
        "conv.png",
    );
    let p = panels(&img, 2, 160, 120);
    let differing = p[0]
        .pixels()
        .zip(p[1].pixels())
        .filter(|(a, b)| a[1].abs_diff(b[1]) > 16)
        .count();
    assert!(
        differing > 500,
        "a flipped green channel relights the panel ({differing})"
    );
}

#[test]
fn debug_views_figure_has_a_legend_under_the_tbn_view() {
    let dir = tempfile::tempdir().unwrap();
    let img = compare(dir.path(), &["--debug-views", "--size", "96x72"], "d.png");
    assert_eq!(img.width(), 4 * 96 + 3 * GAP);
    // Row 2, column 2 is `tbn`: under its image, a bar from black to bright.
    let row = (img.height() - GAP) / 2;
    let x0 = 96 + GAP;
    let bar = (row + GAP..img.height())
        .find(|&y| img.get_pixel(x0 + 90, y)[0] > 200 && img.get_pixel(x0 + 5, y)[0] < 10);
    assert!(bar.is_some(), "no colour bar under the tbn view");
}

/// A cube scene with its camera at `position`.
fn cube_scene(position: [f32; 3]) -> String {
    format!(
        "[camera]\nposition = {position:?}\ntarget = [0.0, 0.0, 0.0]\nfov_deg = 45\n\n\
         [render]\nsize = [96, 72]\nmsaa = 1\n\n\
         [[lights]]\nkind = \"point\"\nposition = [1.5, 2.0, 2.5]\n\n\
         [[objects]]\nname = \"cube\"\nprimitive = \"cube\"\nrotate_deg = [0.0, 20.0, 0.0]\n"
    )
}

#[test]
fn an_orbit_renders_what_a_scene_file_camera_at_that_point_renders() {
    let dir = tempfile::tempdir().unwrap();
    let a = 60f32.to_radians();
    std::fs::write(dir.path().join("front.toml"), cube_scene([0.0, 0.0, 3.0])).unwrap();
    std::fs::write(
        dir.path().join("placed.toml"),
        cube_scene([3.5 * a.sin(), 0.0, 3.5 * a.cos()]),
    )
    .unwrap();
    let render = |args: &[&str], out: &str| {
        let mut all = vec!["render"];
        all.extend_from_slice(args);
        all.extend_from_slice(&["-o", out]);
        ok(&relief(dir.path(), &all));
        image::open(dir.path().join(out)).unwrap().into_rgba8()
    };
    let orbited = render(&["front.toml", "--orbit", "60,0,3.5"], "o.png");
    let placed = render(&["placed.toml"], "p.png");
    let front = render(&["front.toml"], "f.png");
    let worst = orbited
        .pixels()
        .zip(placed.pixels())
        .map(|(a, b)| (0..3).map(|c| a[c].abs_diff(b[c])).max().unwrap())
        .max()
        .unwrap();
    assert!(worst <= 1, "orbit and placed camera differ by {worst}/255");
    assert!(orbited != front, "the orbit did not move the camera");
}

/// `--silhouette`: the curved panel clips the sphere's outline, so it shows more of the clear
/// colour than the flat one, and the figure is the same PNG from run to run.
#[test]
fn silhouette_figure_clips_the_outline_and_repeats() {
    let dir = tempfile::tempdir().unwrap();
    let (w, h) = (160, 120);
    let args = ["--silhouette", "--size", "160x120"];
    let img = compare(dir.path(), &args, "a.png");
    let again = compare(dir.path(), &args, "b.png");
    assert!(img == again, "the figure changed between runs");
    let p = panels(&img, 2, w, h);
    let (flat, curved) = (flat_share(&p[0]), flat_share(&p[1]));
    assert!(
        curved > flat + 0.01,
        "background share: flat {flat:.3}, curved {curved:.3}"
    );
}
