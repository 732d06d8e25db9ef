//! `relief material` through the binary: every map and the material file from a photo, the
//! same bytes from run to run, a batch with a bad photo among good ones, a tile-blended
//! albedo, and (on a GPU) the material file rendering and the preview; and `relief
//! procedural`'s sizes, bit depths, conventions and parameters.

mod common;

use std::path::{Path, PathBuf};

use common::{files_in, ok, relief, stderr, text};

/// A photo-like albedo: a generated brick set's colour map, `size`² in `dir/photos/NAME.png`.
fn photo(dir: &Path, kind: &str, size: u32, name: &str) -> PathBuf {
    let tmp = format!("gen-{name}");
    ok(&relief(
        dir,
        &["procedural", kind, "--size", &size.to_string(), "-o", &tmp],
    ));
    std::fs::create_dir_all(dir.join("photos")).unwrap();
    let p = dir.join("photos").join(format!("{name}.png"));
    std::fs::rename(dir.join(&tmp).join(format!("{kind}_albedo.png")), &p).unwrap();
    p
}

const MAPS: [&str; 7] = [
    "albedo", "height", "normal", "ao", "cavity", "specular", "gloss",
];

fn grey(p: &Path) -> Vec<f32> {
    let img = image::open(p).unwrap();
    match img {
        image::DynamicImage::ImageLuma8(g) => g.pixels().map(|p| p.0[0] as f32 / 255.0).collect(),
        image::DynamicImage::ImageLuma16(g) => {
            g.pixels().map(|p| p.0[0] as f32 / 65535.0).collect()
        }
        other => panic!("{} is {:?}, not grey", p.display(), other.color()),
    }
}

fn mean(v: &[f32]) -> f32 {
    v.iter().sum::<f32>() / v.len() as f32
}

#[test]
fn a_photo_gives_every_map_and_a_material_file_the_same_each_time() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let p = photo(d, "bricks", 96, "wall");
    let p = p.to_str().unwrap();
    // The second run on one thread: the sums must not depend on how the work was split.
    for (out, threads) in [("m1", "4"), ("m2", "1")] {
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_relief"))
            .args(["material", p, "-o", out])
            .current_dir(d)
            .env("RAYON_NUM_THREADS", threads)
            .output()
            .unwrap();
        ok(&o);
        assert!(
            text(&o.stdout).contains("wrote 7 maps and"),
            "{}",
            text(&o.stdout)
        );
    }
    let mut want: Vec<String> = MAPS.iter().map(|m| format!("wall_{m}.png")).collect();
    want.push("wall.toml".into());
    want.sort();
    assert_eq!(files_in(&d.join("m1")), want);
    for f in &want {
        assert_eq!(
            std::fs::read(d.join("m1").join(f)).unwrap(),
            std::fs::read(d.join("m2").join(f)).unwrap(),
            "{f} differs between two runs"
        );
    }
    let m = d.join("m1");
    // Formats: 16-bit heights, 8-bit RGB normals, 8-bit grey for the rest.
    let colour = |name: &str| image::open(m.join(name)).unwrap().color();
    assert_eq!(colour("wall_height.png"), image::ColorType::L16);
    assert_eq!(colour("wall_normal.png"), image::ColorType::Rgb8);
    for g in ["ao", "cavity", "specular", "gloss"] {
        assert_eq!(
            colour(&format!("wall_{g}.png")),
            image::ColorType::L8,
            "{g}"
        );
    }
    // The heights use the range; mortar (dark, recessed) is occluded and concave.
    let h = grey(&m.join("wall_height.png"));
    let ao = grey(&m.join("wall_ao.png"));
    let cav = grey(&m.join("wall_cavity.png"));
    let (lo, hi) = h
        .iter()
        .fold((1f32, 0f32), |(a, b), &v| (a.min(v), b.max(v)));
    assert!(lo < 0.1 && hi > 0.9, "{lo} {hi}");
    let low: Vec<usize> = (0..h.len()).filter(|&i| h[i] < 0.2).collect();
    let high: Vec<usize> = (0..h.len()).filter(|&i| h[i] > 0.6).collect();
    let avg = |v: &[f32], idx: &[usize]| idx.iter().map(|&i| v[i]).sum::<f32>() / idx.len() as f32;
    assert!(
        avg(&ao, &low) + 0.1 < avg(&ao, &high),
        "AO low {} high {}",
        avg(&ao, &low),
        avg(&ao, &high)
    );
    assert!(avg(&cav, &low) > avg(&cav, &high) + 0.1);
    // The material file loads as a scene, with every map and the documented scalars.
    let scene = relief_core::load::open(&m.join("wall.toml"), &Default::default()).unwrap();
    let mat = &scene.objects[0].material;
    assert!(mat.albedo_map.is_some() && mat.occlusion_map.is_some());
    assert_eq!(mat.height_map.as_ref().unwrap().scale, 0.02);
    let spec = mean(&grey(&m.join("wall_specular.png")));
    assert!(
        (mat.specular_strength - spec).abs() < 2.0 / 255.0,
        "{} {spec}",
        mat.specular_strength
    );
    let gloss = mean(&grey(&m.join("wall_gloss.png")));
    let n = relief_core::photo::shininess(gloss);
    assert!(
        (mat.shininess / n - 1.0).abs() < 0.05,
        "{} {n}",
        mat.shininess
    );

    // DirectX is OpenGL with green flipped; 16 bits when asked.
    ok(&relief(
        d,
        &["material", p, "-o", "dx", "--convention", "dx"],
    ));
    let gl = image::open(m.join("wall_normal.png")).unwrap().into_rgb8();
    let dx = image::open(d.join("dx/wall_normal.png"))
        .unwrap()
        .into_rgb8();
    for (a, b) in gl.pixels().zip(dx.pixels()) {
        assert_eq!((a.0[0], a.0[2]), (b.0[0], b.0[2]));
        assert!(
            (a.0[1] as i32 + b.0[1] as i32 - 255).abs() <= 1,
            "{a:?} {b:?}"
        );
    }
    ok(&relief(d, &["material", p, "-o", "b16", "--bits", "16"]));
    assert_eq!(
        image::open(d.join("b16/wall_normal.png")).unwrap().color(),
        image::ColorType::Rgb16
    );
    // The photo is never touched.
    assert!(Path::new(p).is_file());
}

#[test]
fn a_batch_writes_the_good_photos_and_fails_for_the_bad_one() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    photo(d, "bricks", 48, "bricks");
    photo(d, "cobblestones", 48, "stones");
    std::fs::write(d.join("photos/broken.png"), b"not a png").unwrap();
    let o = relief(d, &["material", "photos", "-o", "mats/{stem}"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.lines()
            .any(|l| l.starts_with("failed: relief material photos/broken.png: cannot decode")),
        "{err}"
    );
    assert!(
        err.contains("error: 1 of 3 files failed: photos/broken.png"),
        "{err}"
    );
    assert!(text(&o.stdout).contains("made materials from 2 of 3 files"));
    assert_eq!(files_in(&d.join("mats")), ["bricks", "stones"]);
    for s in ["bricks", "stones"] {
        assert_eq!(files_in(&d.join("mats").join(s)).len(), 8, "{s}");
    }
    // Several photos and one named file are refused before any work.
    let o = relief(
        d,
        &[
            "material",
            "photos/bricks.png",
            "photos/stones.png",
            "-o",
            "one.png",
        ],
    );
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("looks like a file name"),
        "{}",
        stderr(&o)
    );
    assert!(!d.join("one.png").exists());
}

/// Mean absolute difference between columns `a` and `b` of an RGB image.
fn column_gap(img: &image::RgbImage, a: u32, b: u32) -> f32 {
    let mut s = 0.0;
    for y in 0..img.height() {
        for k in 0..3 {
            s += (img.get_pixel(a, y).0[k] as f32 - img.get_pixel(b, y).0[k] as f32).abs();
        }
    }
    s / (3 * img.height()) as f32
}

fn row_gap(img: &image::RgbImage, a: u32, b: u32) -> f32 {
    let t = image::imageops::rotate90(img);
    let h = img.height();
    column_gap(&t, h - 1 - a, h - 1 - b)
}

/// The wrap-around steps against the largest interior steps, across and down.
fn seams(img: &image::RgbImage) -> (f32, f32, f32, f32) {
    let (w, h) = img.dimensions();
    let inner_x = (0..w - 1)
        .map(|c| column_gap(img, c, c + 1))
        .fold(0.0, f32::max);
    let inner_y = (0..h - 1)
        .map(|r| row_gap(img, r, r + 1))
        .fold(0.0, f32::max);
    (
        column_gap(img, w - 1, 0),
        inner_x,
        row_gap(img, h - 1, 0),
        inner_y,
    )
}

#[test]
fn seamless_blends_a_photo_that_does_not_tile() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // A diagonal gradient with fine stripes: its opposite edges differ by the whole range.
    let img = image::RgbImage::from_fn(80, 60, |x, y| {
        let v = ((x + y) * 180 / 138) as u8 + if (x + y) % 4 < 2 { 20 } else { 0 };
        image::Rgb([v, v / 2 + 40, 200 - v / 2])
    });
    img.save(d.join("grad.png")).unwrap();
    let (sx, ix, _, _) = seams(&img);
    assert!(sx > 4.0 * ix, "the input must not tile: {sx} {ix}");
    ok(&relief(d, &["material", "grad.png", "-o", "plain"]));
    let plain = image::open(d.join("plain/grad_albedo.png"))
        .unwrap()
        .into_rgb8();
    assert_eq!(plain, img, "without --seamless the albedo is the photo");
    ok(&relief(
        d,
        &["material", "grad.png", "-o", "tiled", "--seamless", "0.25"],
    ));
    let tiled = image::open(d.join("tiled/grad_albedo.png"))
        .unwrap()
        .into_rgb8();
    let (sx, ix, sy, iy) = seams(&tiled);
    assert!(
        sx <= ix * 1.05 + 0.5 && sy <= iy * 1.05 + 0.5,
        "{sx} {ix} {sy} {iy}"
    );
    // The middle is the photo's own.
    assert_eq!(tiled.get_pixel(37, 28), img.get_pixel(37, 28));
}

#[test]
fn the_material_file_renders_and_the_preview_and_sheet_show_it() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let p = photo(d, "tiles", 64, "tiles");
    let o = relief(
        d,
        &[
            "material",
            p.to_str().unwrap(),
            "-o",
            "m",
            "--preview",
            "prev.png",
            "--preview-size",
            "160x120",
            "--sheet",
            "sheet.png",
            "--sheet-panel",
            "48",
        ],
    );
    ok(&o);
    let prev = image::open(d.join("prev.png")).unwrap().into_rgb8();
    assert_eq!(prev.dimensions(), (160, 120));
    // Sphere (left) and cube (right) are lit and textured, unlike the clear colour above.
    let patch = |x0: u32, y0: u32| -> (f32, f32) {
        let v: Vec<f32> = (0..12)
            .flat_map(|dy| (0..12).map(move |dx| (dx, dy)))
            .map(|(dx, dy)| {
                let px = prev.get_pixel(x0 + dx, y0 + dy).0;
                (px[0] as f32 + px[1] as f32 + px[2] as f32) / 3.0
            })
            .collect();
        let m = mean(&v);
        (
            m,
            (v.iter().map(|x| (x - m).powi(2)).sum::<f32>() / v.len() as f32).sqrt(),
        )
    };
    let (sky, sky_var) = patch(74, 2);
    let (sphere, _) = patch(38, 50);
    let (floor, floor_var) = patch(74, 100);
    assert!(sky_var < 1.0, "{sky} {sky_var}");
    assert!(sphere > sky + 30.0, "{sphere}");
    assert!(floor > sky + 20.0 && floor_var > 2.0, "{floor} {floor_var}");
    // The sheet: eight labelled panels of 48, four across.
    let sheet = image::open(d.join("sheet.png")).unwrap();
    assert!(
        sheet.width() >= 4 * 48 && sheet.height() >= 2 * 48,
        "{}x{}",
        sheet.width(),
        sheet.height()
    );
    // The material file is a scene of its own.
    ok(&relief(
        d,
        &["render", "m/tiles.toml", "--size", "64x64", "-o", "r.png"],
    ));
    let r = image::open(d.join("r.png")).unwrap().into_rgb8();
    let c = r.get_pixel(32, 32).0;
    assert!(c.iter().map(|&v| v as u32).sum::<u32>() > 60, "{c:?}");
}
