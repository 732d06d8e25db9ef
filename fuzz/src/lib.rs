//! What the fuzz targets share: a private scratch folder for readers that take paths, and a
//! cap on the images a target decodes in full.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// Images with more texels than this are only checked up to their header: the decoder itself
/// is exercised as well on small ones, and a fuzzer that decodes gigabyte images finds nothing
/// faster.
pub const MAX_FUZZ_TEXELS: u64 = 1 << 20;

/// A folder of this process's own, so that fuzzers running side by side never share a file.
pub fn scratch_dir() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let base = std::env::var_os("RELIEF_FUZZ_SCRATCH")
            .map(PathBuf::from)
            .unwrap_or_else(std::env::temp_dir);
        let dir = base.join(format!("relief-fuzz-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("cannot create the scratch folder");
        dir
    })
}

/// Writes `bytes` to `name` in the scratch folder and returns its path.
pub fn write_scratch(name: &str, bytes: &[u8]) -> PathBuf {
    let path = scratch_dir().join(name);
    std::fs::write(&path, bytes).expect("cannot write a scratch file");
    path
}

/// Splits `data` at the first occurrence of `sep`: the part before and the part after.
pub fn split_at_marker<'a>(data: &'a [u8], sep: &[u8]) -> (&'a [u8], &'a [u8]) {
    match data.windows(sep.len()).position(|w| w == sep) {
        Some(i) => (&data[..i], &data[i + sep.len()..]),
        None => (data, &[]),
    }
}

/// Whether an image of this size is decoded in full (see [`MAX_FUZZ_TEXELS`]).
pub fn small_enough(path: &Path) -> bool {
    match relief_core::texture::dimensions(path) {
        Ok((w, h)) => (w as u64) * (h as u64) <= MAX_FUZZ_TEXELS,
        // A header the probe cannot read still goes to the decoder: that is an error path too.
        Err(_) => true,
    }
}

/// Separates a model from its companion file (MTL library, glTF buffer) in one fuzz input.
pub const COMPANION: &[u8] = b"\n#--companion--\n";

/// Loader limits small enough that no input can spend seconds generating or decoding.
pub fn load_options() -> relief_core::load::LoadOptions {
    relief_core::load::LoadOptions {
        max_texture_dim: 256,
        max_texture_bytes: 1 << 22,
        ..Default::default()
    }
}

/// Files that fuzzed models and scenes may name: `tex.png` (4×4 RGBA), `grey.png` (a height
/// map), `quad.obj` and `quad.glb` (written once per process).
pub fn write_fixtures() {
    static DONE: OnceLock<()> = OnceLock::new();
    DONE.get_or_init(|| {
        use relief_core::texture::{ColorSpace, PngLayout, Texture};
        let tex = Texture::from_rgba8(
            "tex",
            4,
            4,
            (0..64).map(|i| (i * 4) as u8).collect(),
            ColorSpace::Srgb,
        )
        .expect("4×4");
        let png = |t: &Texture, layout| t.encode_png(layout).expect("encodes");
        write_scratch("tex.png", &png(&tex, PngLayout::Rgba));
        write_scratch("grey.png", &png(&tex, PngLayout::Grey));
        write_scratch(
            "quad.obj",
            b"v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nf 1/1 2/2 3/3 4/4\n",
        );
        write_scratch("quad.glb", &triangle_glb());
    });
}

/// A minimal GLB: one triangle, positions only, in the embedded buffer.
pub fn triangle_glb() -> Vec<u8> {
    let mut json = br#"{"asset":{"version":"2.0"},"buffers":[{"byteLength":36}],"bufferViews":[{"buffer":0,"byteLength":36}],"accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}],"meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],"nodes":[{"mesh":0}],"scenes":[{"nodes":[0]}]}"#.to_vec();
    while json.len() % 4 != 0 {
        json.push(b' ');
    }
    let bin: Vec<u8> = [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0]
        .iter()
        .flat_map(|f| f.to_le_bytes())
        .collect();
    let total = 12 + 8 + json.len() + 8 + bin.len();
    let mut out = Vec::with_capacity(total);
    for word in [
        0x4654_6c67u32,
        2,
        total as u32,
        json.len() as u32,
        0x4e4f_534a,
    ] {
        out.extend_from_slice(&word.to_le_bytes());
    }
    out.extend_from_slice(&json);
    for word in [bin.len() as u32, 0x004e_4942] {
        out.extend_from_slice(&word.to_le_bytes());
    }
    out.extend_from_slice(&bin);
    out
}

/// What every successful load promises (see `relief_core::load`): valid meshes, tangents on
/// every normal- or height-mapped object, no mirroring transform, and a scene the renderer
/// accepts.
pub fn check_scene(scene: &relief_core::Scene) {
    for (i, o) in scene.objects.iter().enumerate() {
        assert_eq!(o.mesh.validate(), Ok(()), "object {i} ({})", o.name);
        let mapped = o.material.normal_map.is_some() || o.material.height_map.is_some();
        assert!(
            !mapped || o.mesh.tangents.is_some(),
            "object {i} ({}) is mapped but has no tangents",
            o.name
        );
        assert!(
            o.transform.determinant() >= 0.0 || !o.transform.is_finite(),
            "object {i} ({}) mirrors",
            o.name
        );
    }
}
