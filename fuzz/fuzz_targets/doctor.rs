//! `relief doctor`'s diagnosis (`relief_core::doctor`), on files and on raw texels of every
//! precision, NaN and infinity included.
//!
//! Input: one mode byte, then either the file's bytes or a width byte and raw texels.

#![no_main]

use libfuzzer_sys::fuzz_target;
use relief_core::doctor::{self, Finding, MapKind};
use relief_core::texture::{ColorSpace, Texels, Texture};

fn check(findings: &[Finding]) {
    for f in findings {
        let line = f.to_string();
        assert!(!line.contains('\n'), "a finding spans lines: {line:?}");
        if let Finding::Convention { confidence, .. } = f {
            assert!((0.0..=1.0).contains(confidence), "confidence {confidence}");
        }
    }
}

fn raw_texture(mode: u8, rest: &[u8]) -> Option<Texture> {
    let (&w, rest) = rest.split_first()?;
    let width = (w as usize % 64) + 1;
    let space = if mode & 0x20 != 0 {
        ColorSpace::Srgb
    } else {
        ColorSpace::Linear
    };
    let (texels, per_texel) = match (mode >> 3) % 3 {
        0 => (Texels::Rgba8(rest.to_vec()), 4),
        1 => (
            Texels::Rgba16(
                rest.chunks_exact(2)
                    .map(|c| u16::from_le_bytes([c[0], c[1]]))
                    .collect(),
            ),
            8,
        ),
        _ => (
            Texels::RgbaF32(
                rest.chunks_exact(4)
                    .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
                    .collect(),
            ),
            16,
        ),
    };
    let height = rest.len() / per_texel / width;
    if height == 0 {
        return None;
    }
    let texels = match texels {
        Texels::Rgba8(mut v) => {
            v.truncate(width * height * 4);
            Texels::Rgba8(v)
        }
        Texels::Rgba16(mut v) => {
            v.truncate(width * height * 4);
            Texels::Rgba16(v)
        }
        Texels::RgbaF32(mut v) => {
            v.truncate(width * height * 4);
            Texels::RgbaF32(v)
        }
    };
    Some(
        Texture::from_texels("fuzz", width as u32, height as u32, texels, space)
            .expect("sizes computed to fit"),
    )
}

fuzz_target!(|data: &[u8]| {
    let Some((&mode, rest)) = data.split_first() else {
        return;
    };
    let kind = match mode & 3 {
        0 => None,
        1 => Some(MapKind::Normal),
        _ => Some(MapKind::Height),
    };
    if mode & 4 == 0 {
        let ext = if mode & 0x40 != 0 { "tga" } else { "png" };
        let path = relief_fuzz::write_scratch(&format!("map.{ext}"), rest);
        if !relief_fuzz::small_enough(&path) {
            return;
        }
        if let Ok((_, findings)) = doctor::diagnose_file(&path, kind) {
            check(&findings);
        }
        return;
    }
    let Some(t) = raw_texture(mode, rest) else {
        return;
    };
    check(&doctor::diagnose_normal_map(&t));
    check(&doctor::diagnose_height_map(&t));
    check(&[doctor::detect_convention(&t)]);
});
