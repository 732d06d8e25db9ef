//! The doctor's verdicts on synthetic maps with known answers and on LearnOpenGL's maps.

use std::path::PathBuf;

use relief_core::bake::{BakeOptions, HeightField, height_to_normal};
use relief_core::doctor::{Finding, detect_convention, diagnose_height_map, diagnose_normal_map};
use relief_core::material::NormalConvention::{self, DirectX, OpenGl};
use relief_core::procedural::noise::fbm;
use relief_core::procedural::{ProceduralKind, generate};
use relief_core::shading::linear_to_srgb;
use relief_core::{ColorSpace, Texels, Texture, TextureRole};

fn learnopengl(file: &str) -> Texture {
    let path: PathBuf = relief_core::assets::learnopengl_dir().join(file);
    assert!(
        path.exists(),
        "test asset missing: {} (set RELIEF_SHARED)",
        path.display()
    );
    Texture::load_for(&path, TextureRole::Normal).unwrap()
}

/// The same map with its green channel inverted: the other convention.
fn flip_green(t: &Texture) -> Texture {
    let mut t = t.clone();
    match &mut t.texels {
        Texels::Rgba8(v) => v.chunks_exact_mut(4).for_each(|p| p[1] = 255 - p[1]),
        Texels::Rgba16(v) => v.chunks_exact_mut(4).for_each(|p| p[1] = 65535 - p[1]),
        Texels::RgbaF32(v) => v.chunks_exact_mut(4).for_each(|p| p[1] = 1.0 - p[1]),
    }
    t
}

fn map_rgb(t: &Texture, f: impl Fn(u8, usize) -> u8) -> Texture {
    let mut t = t.clone();
    let Texels::Rgba8(v) = &mut t.texels else {
        panic!("8-bit maps only")
    };
    v.chunks_exact_mut(4)
        .for_each(|p| (0..3).for_each(|c| p[c] = f(p[c], c)));
    t
}

fn convention(f: &Finding) -> (NormalConvention, f32) {
    match f {
        Finding::Convention {
            convention,
            confidence,
            ..
        } => (*convention, *confidence),
        other => panic!("no convention found: {other}"),
    }
}

fn noise_normals(convention: NormalConvention) -> Texture {
    let h = HeightField::from_fn(256, 256, |c, r| {
        fbm(
            glam::Vec2::new(c as f32 / 256.0, r as f32 / 256.0),
            8,
            4,
            11,
            0,
        )
    });
    let opts = BakeOptions {
        strength: 40.0,
        convention,
        ..Default::default()
    };
    height_to_normal(&h, &opts).to_texture("noise", relief_core::bake::BitDepth::Eight)
}

#[test]
fn synthetic_maps_are_read_in_the_convention_they_were_baked_in() {
    for baked in [OpenGl, DirectX] {
        let t = noise_normals(baked);
        let (found, confidence) = convention(&detect_convention(&t));
        assert_eq!(found, baked);
        assert!(confidence > 0.8, "{baked:?}: confidence {confidence}");
        let (flipped, _) = convention(&detect_convention(&flip_green(&t)));
        assert_ne!(flipped, baked);
    }
    for kind in [
        ProceduralKind::Bricks,
        ProceduralKind::Cobblestones,
        ProceduralKind::Rivets,
    ] {
        let m = generate(kind, 256, 4);
        let (found, confidence) = convention(&detect_convention(&m.normal));
        assert_eq!(found, OpenGl, "{kind}");
        assert!(confidence > 0.5, "{kind}: confidence {confidence}");
        assert_eq!(
            convention(&detect_convention(&flip_green(&m.normal))).0,
            DirectX,
            "{kind}"
        );
    }
}

#[test]
fn grooves_along_one_axis_give_no_evidence() {
    let h = HeightField::from_fn(128, 128, |c, _| ((c as f32) * 0.3).sin() * 0.5 + 0.5);
    let t = height_to_normal(
        &h,
        &BakeOptions {
            strength: 5.0,
            ..Default::default()
        },
    )
    .to_texture("grooves", relief_core::bake::BitDepth::Eight);
    let f = detect_convention(&t);
    assert!(matches!(f, Finding::ConventionUnclear { .. }), "{f}");
}

/// LearnOpenGL samples its maps with v = 0 at the top row (no flip on load), so its tangent
/// frame's +Y points down the image. Its maps are therefore green-down in image terms: at the
/// lower edge of every brick, where the surface falls away towards the mortar below, the
/// texels are green (high G, a normal pointing down the image); at the upper edge they are
/// magenta (low G). Read that way, the slopes integrate to raised bricks.
#[test]
fn learnopengl_maps_are_green_down_in_image_terms() {
    for file in ["bricks2_normal.jpg", "brickwall_normal.jpg"] {
        let t = learnopengl(file);
        let (found, confidence) = convention(&detect_convention(&t));
        assert_eq!(found, DirectX, "{file}");
        assert!(confidence > 0.4, "{file}: confidence {confidence}");
        let (flipped, confidence) = convention(&detect_convention(&flip_green(&t)));
        assert_eq!(flipped, OpenGl, "{file} with green flipped");
        assert!(confidence > 0.4, "{file} flipped: confidence {confidence}");
    }
}

#[test]
fn learnopengl_bricks_are_green_below_and_magenta_above() {
    // The direct look that the curl test must agree with: bricks2_normal.jpg has a mortar line
    // across rows ~83–90 (512² image). The brick above ends there, the brick below starts.
    let t = learnopengl("bricks2_normal.jpg");
    let mean_g = |rows: std::ops::Range<u32>| {
        let n = rows.len() as f32 * 400.0;
        rows.map(|r| (50..450).map(|c| t.texel(c, r)[1] as f32).sum::<f32>())
            .sum::<f32>()
            / n
    };
    let profile: Vec<f32> = (60..110).map(|r| mean_g(r..r + 1)).collect();
    let (argmax, argmin) = (
        profile
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .unwrap()
            .0,
        profile
            .iter()
            .enumerate()
            .min_by(|a, b| a.1.total_cmp(b.1))
            .unwrap()
            .0,
    );
    // Green peaks (bottom edge of the upper brick) above the trough (top edge of the lower one).
    assert!(
        argmax < argmin,
        "green peak at row {} and trough at row {}",
        argmax + 60,
        argmin + 60
    );
}

#[test]
fn lengths_srgb_and_two_channel_maps_are_recognised() {
    let good = noise_normals(OpenGl);
    let findings = diagnose_normal_map(&good);
    assert!(findings.iter().all(|f| !f.is_problem()), "{findings:?}");
    assert!(
        findings
            .iter()
            .any(|f| matches!(f, Finding::Encoding { srgb: false, .. }))
    );

    // Shrink every vector to 80 % of unit length.
    let short = map_rgb(&good, |v, _| {
        ((v as f32 / 255.0 - 0.5) * 0.8 * 255.0 + 127.5).round() as u8
    });
    let f = diagnose_normal_map(&short);
    let norm = f
        .iter()
        .find(|f| matches!(f, Finding::Normalisation { .. }))
        .unwrap();
    assert!(norm.is_problem(), "{norm}");
    assert!(
        norm.to_string().starts_with("warning: not normalised"),
        "{norm}"
    );

    // Saved through an sRGB encode: flat (128, 128, 255) becomes (188, 188, 255).
    let srgb = map_rgb(&good, |v, _| {
        (linear_to_srgb(v as f32 / 255.0) * 255.0).round() as u8
    });
    let f = diagnose_normal_map(&srgb);
    let enc = f
        .iter()
        .find(|f| matches!(f, Finding::Encoding { .. }))
        .unwrap();
    let Finding::Encoding {
        srgb: true,
        flat_rgb: [r, g, b],
        ..
    } = enc
    else {
        panic!("{enc}")
    };
    assert!(
        r.abs_diff(188) <= 2 && g.abs_diff(188) <= 2 && *b >= 250,
        "{enc}"
    );

    // Blue dropped: a two-channel map, and its convention still shows.
    let xy = map_rgb(&good, |v, c| if c == 2 { 0 } else { v });
    let f = diagnose_normal_map(&xy);
    assert!(f.contains(&Finding::TwoChannel), "{f:?}");
    assert_eq!(convention(f.last().unwrap()).0, OpenGl);

    // An albedo-tagged load is called out.
    let mut tagged = good.clone();
    tagged.color_space = ColorSpace::Srgb;
    assert!(diagnose_normal_map(&tagged).contains(&Finding::TaggedSrgb));
}

#[test]
fn height_maps_are_checked_for_range_and_mix_ups() {
    let disp = learnopengl("bricks2_disp.jpg");
    let f = diagnose_height_map(&disp);
    assert!(f.iter().all(|f| !f.is_problem()), "{f:?}");
    let Some(Finding::HeightRange { min, max, .. }) = f.last() else {
        panic!("{f:?}")
    };
    assert!(*min < 0.02 && *max > 0.95, "{min}..{max}");
    assert!(diagnose_normal_map(&disp).contains(&Finding::Grey));

    let narrow = map_rgb(&disp, |v, _| 100 + v / 8);
    let f = diagnose_height_map(&narrow);
    let range = f.last().unwrap();
    assert!(range.is_problem(), "{range}");
    assert!(
        range
            .to_string()
            .starts_with("warning: heights span only 0.392–0.514"),
        "{range}"
    );

    let f = diagnose_height_map(&learnopengl("bricks2_normal.jpg"));
    assert!(f.contains(&Finding::LooksLikeNormalMap), "{f:?}");
}

#[test]
fn every_finding_is_one_line() {
    let maps = [
        noise_normals(OpenGl),
        learnopengl("brickwall_normal.jpg"),
        learnopengl("bricks2_disp.jpg"),
    ];
    for t in &maps {
        for f in diagnose_normal_map(t)
            .into_iter()
            .chain(diagnose_height_map(t))
        {
            let line = f.to_string();
            assert!(
                !line.contains('\n') && (line.starts_with("ok: ") || line.starts_with("warning: ")),
                "{line}"
            );
        }
    }
}

/// Every number a finding reports, for checking that none is NaN or infinite.
fn numbers(f: &Finding) -> Vec<f32> {
    match *f {
        Finding::Convention {
            confidence,
            curl_gl,
            curl_dx,
            ..
        } => vec![confidence, curl_gl, curl_dx],
        Finding::ConventionUnclear { curl_gl, curl_dx } => vec![curl_gl, curl_dx],
        Finding::Normalisation {
            mean_length,
            within,
        } => vec![mean_length, within],
        Finding::Encoding {
            error_linear,
            error_srgb,
            ..
        } => vec![error_linear, error_srgb],
        Finding::HeightRange { min, max, .. } => vec![min, max],
        _ => vec![],
    }
}

/// Found by fuzzing: a float map with values near `f32::MAX` overflowed the curl sums and the
/// doctor reported a NaN confidence; NaN and infinite texels did the same.
#[test]
fn huge_and_non_finite_float_texels_keep_every_statistic_finite() {
    let base = noise_normals(OpenGl);
    let mut values: Vec<f32> = base.to_rgba8().iter().map(|&c| c as f32 / 255.0).collect();
    for (i, v) in values.iter_mut().enumerate().skip(226).step_by(2).take(40) {
        *v = -1.08e37 * (1 + i % 3) as f32;
    }
    values[3] = f32::NAN;
    values[10] = f32::INFINITY;
    values[11] = f32::NEG_INFINITY;
    let t = Texture::from_rgba_f32("huge", base.width, base.height, values, ColorSpace::Linear)
        .unwrap();
    for findings in [diagnose_normal_map(&t), diagnose_height_map(&t)] {
        assert_eq!(findings[0], Finding::NonFinite { count: 3 }, "{findings:?}");
        assert!(findings[0].is_problem());
        for f in &findings[1..] {
            assert!(numbers(f).iter().all(|x| x.is_finite()), "{f:?}");
            assert!(!f.to_string().contains("NaN"), "{f}");
        }
    }
    let c = detect_convention(&t);
    assert!(numbers(&c).iter().all(|x| x.is_finite()), "{c:?}");
}
