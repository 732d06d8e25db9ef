//! The doctor is total over float maps: any share of NaN, infinities and huge values in any
//! channel gives findings with finite numbers, never a panic (a percentile of the finite values
//! once indexed an empty list when most of a channel was NaN).

use proptest::prelude::*;
use relief_core::doctor::{MapKind, detect_convention, diagnose_file, diagnose_height_map, diagnose_normal_map};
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
    (1u32..24, 1u32..24, [0.0f64..=1.0, 0.0..=1.0, 0.0..=1.0, 0.0..=1.0])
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

fn all_finite(text: &str) -> bool {
    !text.contains("NaN") && !text.contains("inf")
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn findings_of_any_float_map_are_finite(t in float_map()) {
        for f in diagnose_normal_map(&t).into_iter().chain(diagnose_height_map(&t)) {
            let text = f.to_string();
            prop_assert!(all_finite(&text), "{text}");
        }
        let text = detect_convention(&t).to_string();
        prop_assert!(all_finite(&text), "{text}");
    }
}

/// The reported crash: an EXR whose red is mostly NaN, kind left to the doctor.
#[test]
fn a_float_file_with_a_mostly_nan_channel_is_diagnosed() {
    let dir = tempfile::tempdir().unwrap();
    for (name, share) in [("most.exr", 7), ("all.exr", 10)] {
        let img = image::Rgba32FImage::from_fn(64, 64, |x, y| {
            let nan = (y * 64 + x) % 10 < share;
            image::Rgba([if nan { f32::NAN } else { 0.5 }, 0.5, 1.0, 1.0])
        });
        let p = dir.path().join(name);
        image::DynamicImage::ImageRgba32F(img).save(&p).unwrap();
        for kind in [None, Some(MapKind::Normal), Some(MapKind::Height)] {
            let (_, findings) = diagnose_file(&p, kind).unwrap();
            let text: Vec<String> = findings.iter().map(ToString::to_string).collect();
            assert!(text.iter().all(|t| all_finite(t)), "{name} {kind:?}: {text:?}");
            assert!(
                text.iter().any(|t| t.contains("values are NaN or infinite")),
                "{name} {kind:?}: {text:?}"
            );
        }
    }
}
