//! Wavefront OBJ with MTL materials.
//!
//! Faces are triangulated (quads and convex n-gons as fans) and given one index per vertex by
//! `tobj`; negative (relative) indices and CRLF line ends are accepted. Every face index is
//! checked first ([`super::obj_check`]), so that a bad one is an error naming its line.
//!
//! # MTL → relief
//! * `Kd` → albedo, taken as linear: MTL has no colour space, and exporters (Blender among them)
//!   write the linear factors their renderer multiplies with. `map_Kd` → sRGB albedo map.
//! * `Ks` → `specular_strength` = mean of its components; `illum 0`/`1` (no highlight) → 0.
//! * `Ns` → `shininess`, clamped to [1, 1024].
//! * `norm` → tangent-space normal map (OpenGL convention), `-bm` as its strength.
//! * `bump`/`map_Bump` → a height map with `scale = -bm · 0.05` (relief's height scale is in
//!   UV units; 0.05 is a moderate relief), as the MTL specification defines it. Exporters
//!   (Blender's among them) also write tangent-space *normal maps* here, so an image that is
//!   plainly one (bluish: mean blue > 0.7, red and green near 0.5) is used as a normal map
//!   instead, with a warning.
//! * `disp` → height map (it wins over a `bump` height map). `-imfchan m` reads alpha.
//! * `-o` / `-s` → the material's UV transform (from the normal map's statement, else the
//!   albedo's).
//! * `d` under 1 (or `Tr` over 0) → a see-through material of that opacity
//!   ([`Material::alpha_blend`](crate::Material::alpha_blend)).
//! * `map_d` → the albedo map's alpha (a white albedo map if there is none), read from
//!   `-imfchan`'s channel, else from the image's alpha if it has any below opaque, else its
//!   luminance; a cut-out at one half, or blended with `d` under 1. The other maps are
//!   warned about and ignored.
//! * `Ka` is ignored: exporters write 1 there, which as an ambient fraction would wash
//!   everything out; relief's default ambient is kept.
//!
//! Texture paths are relative to the MTL file; backslashes are read as separators.

use std::cell::RefCell;
use std::io::Cursor;
use std::path::{Path, PathBuf};

use glam::{Vec2, Vec3, Vec4};

use super::images::FileImages;
use super::mtl::{self, MapKind, MtlMaterial};
use super::normals::generate_normals;
use super::obj_check::check_faces;
use super::obj_material::convert;
use super::paths::AssetRoot;
use super::{LoadError, LoadOptions, LoadedScene, Warnings};
use crate::material::Material;
use crate::mesh::Mesh;
use crate::scene::Object;

/// A material library as loaded: its path and its materials.
struct Library {
    path: PathBuf,
    materials: Vec<MtlMaterial>,
}

pub(crate) fn load(
    path: &Path,
    root: &AssetRoot,
    opts: &LoadOptions,
) -> Result<LoadedScene, LoadError> {
    let file = path.display().to_string();
    let bytes = root.read(path, &file)?;
    let text = String::from_utf8_lossy(&bytes);
    let usemtl = check_faces(&text, &file)?;
    super::admit::obj_text(&text, &file)?;

    let mut warnings = Warnings::default();
    let libs: RefCell<Vec<Library>> = RefCell::new(Vec::new());
    let failure: RefCell<Option<LoadError>> = RefCell::new(None);
    let lib_warnings: RefCell<Vec<String>> = RefCell::new(Vec::new());
    let load_options = tobj::LoadOptions {
        triangulate: true,
        single_index: true,
        ignore_points: true,
        ignore_lines: true,
    };
    let loaded = tobj::load_obj_buf(
        &mut Cursor::new(text.as_bytes()),
        &load_options,
        |mtl_ref| {
            let reference = mtl_ref.to_string_lossy().replace('\\', "/");
            // `mtllib a.mtl b.mtl` names two libraries, unless one file has that name.
            let whole = load_library(path, root, &reference);
            let results = match whole {
                Err(LoadError::Missing { .. }) if reference.contains(char::is_whitespace) => {
                    reference
                        .split_whitespace()
                        .map(|r| load_library(path, root, r))
                        .collect()
                }
                other => vec![other],
            };
            let mut names = Vec::new();
            let mut loaded_any = false;
            for result in results {
                match result {
                    Ok((lib, w)) => {
                        lib_warnings.borrow_mut().extend(w);
                        // tobj only needs the names, to number the materials `usemtl` picks.
                        names.extend(lib.materials.iter().map(|m| m.name.clone()));
                        libs.borrow_mut().push(lib);
                        loaded_any = true;
                    }
                    Err(LoadError::Missing {
                        reference,
                        path: looked,
                        ..
                    }) => {
                        lib_warnings.borrow_mut().push(format!(
                            "{file}: material library {reference} not found (looked for {looked}); \
                             default materials used"
                        ));
                    }
                    Err(e) => {
                        failure.borrow_mut().get_or_insert(e);
                    }
                }
            }
            if !loaded_any {
                return Err(tobj::LoadError::OpenFileFailed);
            }
            let map = names
                .iter()
                .enumerate()
                .map(|(i, n)| (n.clone(), i))
                .collect();
            let materials = names
                .into_iter()
                .map(|name| tobj::Material {
                    name,
                    ..Default::default()
                })
                .collect();
            Ok((materials, map))
        },
    );
    if let Some(e) = failure.into_inner() {
        return Err(e);
    }
    let (models, _) = loaded.map_err(|e| match first_bad_vertex_line(&text) {
        Some(line) => LoadError::Invalid {
            file: file.clone(),
            element: format!("line {line}"),
            message: format!("invalid OBJ: {e}"),
        },
        None => LoadError::Format {
            file: file.clone(),
            message: format!("invalid OBJ: {e}"),
        },
    })?;
    lib_warnings
        .into_inner()
        .into_iter()
        .for_each(|w| warnings.push(w));
    let libs = libs.into_inner();
    let flat: Vec<(&Path, &MtlMaterial)> = libs
        .iter()
        .flat_map(|l| l.materials.iter().map(move |m| (l.path.as_path(), m)))
        .collect();
    for (line, name) in usemtl {
        if !flat.iter().any(|(_, m)| m.name == name) {
            warnings.push(format!(
                "{file}: line {line}: usemtl {}: no such material; default used",
                crate::text::quoted(&name)
            ));
        }
    }

    // Only the materials some object uses: a shared library may name textures this model
    // does not ship.
    let used: std::collections::BTreeSet<usize> =
        models.iter().filter_map(|m| m.mesh.material_id).collect();
    let mut images = FileImages::default();
    let mut wanted = Vec::new();
    for &i in &used {
        let Some((mtl_path, m)) = flat.get(i) else {
            continue;
        };
        for map in m.maps.iter().filter(|m| m.kind != MapKind::Unsupported) {
            let p = root.resolve(mtl_path, &map.file.replace('\\', "/"), "texture")?;
            wanted.push((p, mtl_path.display().to_string()));
        }
    }
    images.decode_all(&wanted, root, opts)?;
    let mut materials: Vec<Option<Material>> = vec![None; flat.len()];
    for &i in &used {
        if let Some((mtl_path, m)) = flat.get(i) {
            materials[i] = Some(convert(m, mtl_path, root, &mut images, &mut warnings)?);
        }
    }

    let mut out = LoadedScene::default();
    // tobj closes a model at every `o`/`g`, faces or not.
    for (index, model) in models
        .into_iter()
        .enumerate()
        .filter(|(_, m)| !m.mesh.indices.is_empty())
    {
        let element = format!("object {index} ({})", crate::text::quoted(&model.name));
        let mut material = model
            .mesh
            .material_id
            .and_then(|i| materials.get(i).cloned().flatten())
            .unwrap_or_default();
        let material_name = model
            .mesh
            .material_id
            .and_then(|i| flat.get(i))
            .map_or_else(|| "default".to_owned(), |(_, m)| m.name.clone());
        let (mesh, had_uvs) = build_mesh(model.mesh, opts).map_err(|source| LoadError::Mesh {
            file: file.clone(),
            element: element.clone(),
            source,
        })?;
        let textured = material.albedo_map.is_some()
            || material.normal_map.is_some()
            || material.height_map.is_some();
        if !had_uvs && textured {
            warnings.push(format!(
                "{file}: {element} has no texture coordinates; its material's textures are ignored"
            ));
            material.albedo_map = None;
            material.normal_map = None;
            material.height_map = None;
        }
        out.objects.push(Object::new(
            crate::text::quoted(&model.name),
            mesh,
            glam::Mat4::IDENTITY,
            material,
        ));
        out.material_names.push(material_name);
    }
    if out.objects.is_empty() {
        return Err(LoadError::Format {
            file,
            message: "no faces".to_owned(),
        });
    }
    out.warnings = warnings.into_vec();
    Ok(out)
}

fn load_library(
    obj: &Path,
    root: &AssetRoot,
    reference: &str,
) -> Result<(Library, Vec<String>), LoadError> {
    let path = root.resolve(obj, reference, "material library")?;
    let shown = path.display().to_string();
    let text = String::from_utf8_lossy(&root.read(&path, &obj.display().to_string())?).into_owned();
    let (materials, warnings) =
        mtl::parse(&text).map_err(|(line, message)| LoadError::Invalid {
            file: shown.clone(),
            element: format!("line {line}"),
            message,
        })?;
    let warnings = warnings
        .into_iter()
        .map(|w| format!("{shown}: {w}"))
        .collect();
    Ok((Library { path, materials }, warnings))
}

/// The first `v`/`vt`/`vn` line tobj would reject, to give its error a line number.
fn first_bad_vertex_line(text: &str) -> Option<usize> {
    text.lines().enumerate().find_map(|(i, raw)| {
        let mut words = raw.split_whitespace();
        let need = match words.next()? {
            "v" | "vn" => 3,
            "vt" => 2,
            _ => return None,
        };
        let ok = words
            .take(need)
            .filter(|w| w.parse::<f32>().is_ok())
            .count()
            == need;
        (!ok).then_some(i + 1)
    })
}

/// A relief mesh from a tobj mesh; normals generated where the file has none for it.
fn build_mesh(m: tobj::Mesh, opts: &LoadOptions) -> Result<(Mesh, bool), crate::mesh::MeshError> {
    let positions: Vec<Vec3> = m.positions.chunks_exact(3).map(Vec3::from_slice).collect();
    let n = positions.len();
    let normals: Vec<Vec3> = m.normals.chunks_exact(3).map(Vec3::from_slice).collect();
    let uvs: Vec<Vec2> = m.texcoords.chunks_exact(2).map(Vec2::from_slice).collect();
    // A file may give normals or UVs to some faces only: then they are treated as missing.
    let has_normals = normals.len() == n;
    let has_uvs = uvs.len() == n;
    // `v x y z r g b`: read as `Kd` is, linear RGB multiplying the albedo.
    let colors: Vec<Vec4> = m
        .vertex_color
        .chunks_exact(3)
        .map(|c| Vec3::from_slice(c).extend(1.0))
        .collect();
    let has_colors = !colors.is_empty();
    let mut mesh = Mesh {
        positions,
        normals: if has_normals {
            normals
        } else {
            vec![Vec3::Z; n]
        },
        uvs: if has_uvs { uvs } else { vec![Vec2::ZERO; n] },
        tangents: None,
        colors: has_colors.then_some(colors),
        indices: m.indices,
    };
    mesh.validate()?;
    if !has_normals {
        generate_normals(&mut mesh, opts.crease_angle_deg);
    }
    Ok((mesh, has_uvs))
}
