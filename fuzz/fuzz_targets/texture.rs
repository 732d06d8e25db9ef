//! Image decoding (`Texture::load_for`, `texture::decode_file`, `texture::dimensions`) and what
//! the renderer does next with a decoded texture: mip chain, PNG encoding, height field bake.
//!
//! Input: one selector byte (extension and role), then the file's bytes.

#![no_main]

use libfuzzer_sys::fuzz_target;
use relief_core::bake::{BakeOptions, HeightField, height_to_normal};
use relief_core::material::{Channel, HeightKind};
use relief_core::texture::{self, PngLayout, Texture, TextureRole};

const EXTENSIONS: [&str; 7] = ["png", "jpg", "tga", "hdr", "exr", "bin", "PNG"];
const ROLES: [TextureRole; 4] = [
    TextureRole::Albedo,
    TextureRole::Normal,
    TextureRole::Height,
    TextureRole::Data,
];

fuzz_target!(|data: &[u8]| {
    let Some((&selector, bytes)) = data.split_first() else {
        return;
    };
    let ext = EXTENSIONS[selector as usize % EXTENSIONS.len()];
    let role = ROLES[(selector as usize / EXTENSIONS.len()) % ROLES.len()];
    let path = relief_fuzz::write_scratch(&format!("input.{ext}"), bytes);
    let header = texture::dimensions(&path);
    if !relief_fuzz::small_enough(&path) {
        return;
    }
    let Ok(t) = Texture::load_for(&path, role) else {
        return;
    };
    assert!(t.width > 0 && t.height > 0, "an empty texture loaded");
    assert_eq!(t.texels.len(), t.width as usize * t.height as usize * 4);
    if let Ok((w, h)) = header {
        assert_eq!((w, h), (t.width, t.height), "header and decode disagree");
    }
    let chain = t.mip_chain(role);
    let last = chain.last().expect("a chain has a base level");
    assert_eq!((last.width, last.height), (1, 1));
    t.encode_png(PngLayout::Rgba)
        .expect("a decoded texture encodes");
    let field = HeightField::from_texture(&t, HeightKind::Height, Channel::R);
    let normals = height_to_normal(&field, &BakeOptions::default());
    assert_eq!(normals.x.len(), field.data.len());
});
