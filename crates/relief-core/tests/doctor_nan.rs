//! The doctor is total over float maps: any share of NaN, infinities and huge values in any
//! channel gives findings with finite numbers, never a panic (a percentile of the finite values
//! once indexed an empty list when most of a channel was NaN).

use proptest::prelude::*;
use relief_core::doctor::{
    Finding, MapKind, detect_convention, diagnose_file, diagnose_height_map, diagnose_normal_map,
};
use relief_core::{ColorSpace, Texels, Texture};

fn config() -> ProptestConfig {
    let cases = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(64);
    ProptestConfig {
        cases,
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

/// Texel values where the non-finite ones are common.
fn value() -> impl Strategy<Value = f32> {
    prop_oneof![
        3 => 0.0f32..1.0,
        2 => Just(f32::NAN),
        1 => Just(f32::INFINITY),
        1 => Just(f32::NEG_INFINITY),
        1 => prop_oneof![Just(f32::MAX), Just(-f32::MAX), Just(1e30f32)],
    ]
}

/// A float map in which each channel is NaN in a chosen share of the texels, the rest drawn
/// from [`value`].
fn float_map() -> impl Strategy<Value = Texture> {
    (
        1u32..24,
        1u32..24,
        [0.0f64..=1.0, 0.0..=1.0, 0.0..=1.0, 0.0..=1.0],
    )
        .prop_flat_map(|(w, h, nan_share)| {
            let n = (w * h * 4) as usize;
            (
                Just((w, h, nan_share)),
                proptest::collection::vec(value(), n),
                proptest::collection::vec(0.0f64..1.0, n),
            )
        })
        .prop_map(|((w, h, share), mut v, coin)| {
            for (i, x) in v.iter_mut().enumerate() {
                if coin[i] < share[i % 4] {
                    *x = f32::NAN;
                }
            }
            Texture::from_texels("prop", w, h, Texels::RgbaF32(v), ColorSpace::Linear).unwrap()
        })
}

/// Whether no number in the finding prints as NaN or infinite (the count of non-finite values
/// names them in words, and is skipped).
fn all_finite(f: &Finding) -> bool {
    matches!(f, Finding::NonFinite { .. })
        || !f
            .to_string()
            .split(|c: char| !c.is_alphanumeric())
            .any(|w| w == "NaN" || w == "inf")
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn findings_of_any_float_map_are_finite(t in float_map()) {
        for f in diagnose_normal_map(&t).into_iter().chain(diagnose_height_map(&t)) {
            prop_assert!(all_finite(&f), "{f}");
        }
        let f = detect_convention(&t);
        prop_assert!(all_finite(&f), "{f}");
    }
}

/// The reported crash: an EXR with one channel mostly (or all) NaN, kind left to the doctor
/// or given. NaN in blue used to leave no "bluest 5 %" texels and index an empty list.
#[test]
fn a_float_file_with_a_mostly_nan_channel_is_diagnosed() {
    let dir = tempfile::tempdir().unwrap();
    for channel in 0..3 {
        for share in [7, 10] {
            let img = image::Rgba32FImage::from_fn(64, 64, |x, y| {
                let mut px = [0.5, 0.5, 1.0, 1.0];
                if (y * 64 + x) % 10 < share {
                    px[channel] = f32::NAN;
                }
                image::Rgba(px)
            });
            let p = dir.path().join(format!("nan-{channel}-{share}.exr"));
            image::DynamicImage::ImageRgba32F(img).save(&p).unwrap();
            for kind in [None, Some(MapKind::Normal), Some(MapKind::Height)] {
                let (_, findings) = diagnose_file(&p, kind).unwrap();
                let text: Vec<String> = findings.iter().map(ToString::to_string).collect();
                let what = format!("channel {channel}, {share}0% NaN, {kind:?}: {text:?}");
                assert!(findings.iter().all(all_finite), "{what}");
                assert!(
                    text.iter()
                        .any(|t| t.contains("values are NaN or infinite")),
                    "{what}"
                );
            }
        }
    }
}
