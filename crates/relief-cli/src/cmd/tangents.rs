//! `relief tangents MODEL_OR_PRIMITIVE [--method mikktspace|per-triangle]`: generate tangents and
//! report what came out, and how far they are from any the model supplied.

use std::path::Path;

use anyhow::{Context, Result, bail};
use glam::{Vec2, Vec3};
use relief_core::mesh::Mesh;
use relief_core::primitives;
use relief_core::tangents::{self, TangentMethod};

#[derive(Debug, clap::Args)]
pub struct Args {
    /// A primitive (quad, plane, cube, sphere, torus) or a Wavefront OBJ file.
    #[arg(value_name = "MODEL_OR_PRIMITIVE")]
    pub model: String,
    /// How tangents are generated.
    #[arg(long, value_enum, default_value_t = Method::Mikktspace)]
    pub method: Method,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Method {
    /// MikkTSpace, the convention normal-map bakers use.
    Mikktspace,
    /// The per-triangle edge/ΔUV solve, averaged per vertex.
    PerTriangle,
}

impl From<Method> for TangentMethod {
    fn from(m: Method) -> Self {
        match m {
            Method::Mikktspace => TangentMethod::MikkTSpace,
            Method::PerTriangle => TangentMethod::PerTriangle,
        }
    }
}

pub fn run(args: Args) -> Result<()> {
    let mesh = load_mesh(&args.model)?;
    let summary = tangents::report_for(&mesh, args.method.into())
        .with_context(|| format!("tangents for {}", args.model))?;
    crate::output::out!("model             {}", args.model);
    crate::output::out!("{summary}");
    Ok(())
}

/// A primitive name first, then a model file.
fn load_mesh(name: &str) -> Result<Mesh> {
    if let Some(mesh) = primitives::by_name(name) {
        return Ok(mesh);
    }
    let path = Path::new(name);
    if path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("obj"))
    {
        return load_obj(path);
    }
    bail!(
        "{name:?} is neither a primitive ({}) nor an .obj file",
        primitives::NAMES.join(", ")
    )
}

/// Every object of an OBJ file as one mesh. OBJ's `vt` already has v growing upwards, which is
/// relief's convention; OBJ has no tangents, so the report compares nothing.
fn load_obj(path: &Path) -> Result<Mesh> {
    // tobj opens whatever it is given: a FIFO would block and a device never end.
    relief_core::files::check_input_file(path)
        .with_context(|| format!("cannot load model {}", path.display()))?;
    let (models, _materials) = tobj::load_obj(path, &tobj::GPU_LOAD_OPTIONS)
        .with_context(|| format!("cannot load model {}", path.display()))?;
    let mut mesh = Mesh::default();
    let mut needs_normals = false;
    for model in &models {
        let m = &model.mesh;
        let count = m.positions.len() / 3;
        if m.texcoords.len() != count * 2 {
            bail!(
                "{}: object {:?} has no texture coordinates; tangents need UVs",
                path.display(),
                model.name
            );
        }
        needs_normals |= m.normals.len() != count * 3;
        let base = mesh.positions.len() as u32;
        mesh.positions
            .extend(m.positions.chunks_exact(3).map(Vec3::from_slice));
        mesh.uvs
            .extend(m.texcoords.chunks_exact(2).map(Vec2::from_slice));
        if m.normals.len() == count * 3 {
            mesh.normals
                .extend(m.normals.chunks_exact(3).map(Vec3::from_slice));
        } else {
            mesh.normals.extend(std::iter::repeat_n(Vec3::ZERO, count));
        }
        mesh.indices.extend(m.indices.iter().map(|i| i + base));
    }
    if needs_normals {
        mesh.compute_smooth_normals();
    }
    mesh.validate()
        .with_context(|| format!("model {}", path.display()))?;
    Ok(mesh)
}
