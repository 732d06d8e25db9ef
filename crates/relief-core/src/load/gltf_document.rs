//! A glTF file's document and buffers: parsed, its required extensions checked, every buffer
//! read (GLB chunk, data URI or file inside the asset folder) before any mesh is built.

use std::path::Path;

use super::LoadError;
use super::gltf_data::read_uri;
use super::paths::AssetRoot;

/// Extensions relief reads; any other in `extensionsRequired` refuses the file.
pub(crate) const SUPPORTED_REQUIRED: &[&str] = &[
    "KHR_lights_punctual",
    "KHR_texture_transform",
    "KHR_materials_emissive_strength",
    "KHR_mesh_quantization",
    "EXT_mesh_gpu_instancing",
];

pub(crate) fn parse_document(json: &[u8], file: &str) -> Result<gltf::Document, LoadError> {
    let format = |message: String| LoadError::Format {
        file: file.to_owned(),
        message,
    };
    let mut root = gltf::json::Root::from_slice(json)
        .map_err(|e| format(format!("invalid glTF JSON: {e}")))?;
    if let Some(ext) = root
        .extensions_required
        .iter()
        .find(|e| !SUPPORTED_REQUIRED.contains(&e.as_str()))
    {
        return Err(LoadError::Unsupported {
            file: file.to_owned(),
            what: format!("the glTF extension {ext} (the file requires it)"),
        });
    }
    // The gltf crate does not know KHR_mesh_quantization; the accessor readers here do.
    root.extensions_required
        .retain(|e| e != "KHR_mesh_quantization");
    // gltf-json's validation indexes the accessors with the POSITION attribute unchecked.
    let positions = gltf::json::validation::Checked::Valid(gltf::json::mesh::Semantic::Positions);
    for (m, mesh) in root.meshes.iter().enumerate() {
        for (p, prim) in mesh.primitives.iter().enumerate() {
            if prim
                .attributes
                .get(&positions)
                .is_some_and(|a| a.value() >= root.accessors.len())
            {
                return Err(format(format!(
                    "invalid glTF: meshes[{m}].primitives[{p}].attributes[\"POSITION\"]: Index out of bounds"
                )));
            }
        }
    }
    // gltf's Image::source unwraps an image's mimeType (buffer view images) and uri (the rest);
    // its validation checks neither.
    for (i, image) in root.images.iter().enumerate() {
        let problem = match (&image.buffer_view, &image.uri, &image.mime_type) {
            (Some(_), _, None) => "an image in a buffer view needs a mimeType",
            (None, None, _) => "has neither a uri nor a bufferView",
            _ => continue,
        };
        return Err(format(format!("invalid glTF: images[{i}]: {problem}")));
    }
    gltf::Document::from_json(root).map_err(|e| match e {
        gltf::Error::Validation(errors) => {
            let (path, err) = &errors[0];
            let more = match errors.len() {
                1 => String::new(),
                n => format!(" (and {} more)", n - 1),
            };
            format(format!("invalid glTF: {path}: {err}{more}"))
        }
        other => format(format!("invalid glTF: {other}")),
    })
}

pub(crate) fn load_buffers(
    doc: &gltf::Document,
    bin: Option<&[u8]>,
    path: &Path,
    root: &AssetRoot,
    file: &str,
) -> Result<Vec<Vec<u8>>, LoadError> {
    doc.buffers()
        .map(|buffer| {
            let element = format!("buffer {}", buffer.index());
            let mut data = match buffer.source() {
                gltf::buffer::Source::Bin => {
                    bin.map(<[u8]>::to_vec).ok_or_else(|| LoadError::Invalid {
                        file: file.to_owned(),
                        element: element.clone(),
                        message: "refers to the GLB binary chunk, which the file lacks".to_owned(),
                    })?
                }
                gltf::buffer::Source::Uri(uri) => read_uri(uri, path, root, "buffer", &element)?,
            };
            if data.len() < buffer.length() {
                return Err(LoadError::Invalid {
                    file: file.to_owned(),
                    element,
                    message: format!("has {} bytes but declares {}", data.len(), buffer.length()),
                });
            }
            // Only the declared bytes exist for the views: whoever reads the buffer later (the
            // loader's views, the GLB writer) then sees the same bytes, and a view past the
            // declared length (or a buffer with none declared) is an error, not data.
            data.truncate(buffer.length());
            Ok(data)
        })
        .collect()
}
