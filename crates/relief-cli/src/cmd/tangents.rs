//! `relief tangents MODEL_OR_PRIMITIVE [--method ...] [--json] [-o out.glb]`: generate tangents
//! for every mesh of a model, report what came out and how far they are from any the model
//! supplied; `-o` writes a glTF model back as GLB with them.
//!
//! Models load through `relief_core::load` with every check the renderer's loading has (paths
//! kept inside the model's folder, bounded reads, no FIFOs or devices), tangents as supplied.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use anyhow::{Context, Result, bail};
use relief_core::load::{self, LoadOptions};
use relief_core::mesh::Mesh;
use relief_core::primitives;
use relief_core::tangents::{self, TangentMethod, TangentPolicy, TangentSummary};
use serde_json::{Value, json};

#[derive(Debug, clap::Args)]
pub struct Args {
    /// A primitive (quad, plane, cube, sphere, torus), a model (.gltf, .glb, .obj) or a scene
    /// file (.toml).
    #[arg(value_name = "MODEL_OR_PRIMITIVE")]
    pub model: String,
    /// How tangents are generated.
    #[arg(long, value_enum, default_value_t = Method::Mikktspace)]
    pub method: Method,
    /// Print the report as JSON on standard output.
    #[arg(long)]
    pub json: bool,
    /// Write a glTF model back as GLB with the generated tangents (and normals where missing).
    #[arg(short, long, value_name = "OUT.glb")]
    pub output: Option<PathBuf>,
    /// Let a model or scene read files outside its own folder (absolute paths, `..`).
    #[arg(long)]
    pub allow_outside_paths: bool,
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

/// One distinct mesh of the input and the objects that draw it.
struct Part {
    objects: Vec<String>,
    mesh: Arc<Mesh>,
}

pub fn run(args: Args) -> Result<()> {
    let method = TangentMethod::from(args.method);
    let opts = LoadOptions {
        allow_outside_paths: args.allow_outside_paths,
        tangents: TangentPolicy::AsSupplied,
        ..Default::default()
    };
    if let Some(out) = &args.output {
        check_output(&args.model, out)?;
    }
    let (parts, warnings) = load_parts(&args.model, &opts)?;
    if let Some(out) = &args.output {
        crate::output::check_not_input(out)?;
    }
    let mut summaries = Vec::with_capacity(parts.len());
    for (i, part) in parts.iter().enumerate() {
        let summary = tangents::report_for(&part.mesh, method).with_context(|| {
            format!(
                "{}: mesh {} ({}): tangents",
                args.model,
                i + 1,
                part.objects.join(", ")
            )
        })?;
        summaries.push(summary);
    }
    let written = match &args.output {
        Some(out) => {
            let written = load::glb_with_tangents(Path::new(&args.model), &opts, method)?;
            crate::output::write_atomically(out, &written.bytes)?;
            Some(written)
        }
        None => None,
    };
    if args.json {
        let report = json_report(&args, method, &parts, &summaries, &warnings, &written);
        crate::output::out!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        print_text(&args.model, &parts, &summaries);
        if let (Some(out), Some(w)) = (&args.output, &written) {
            crate::output::status!(
                "wrote             {} ({} primitives with new tangents, {} with new normals)",
                out.display(),
                w.primitives_written,
                w.normals_generated
            );
        }
    }
    Ok(())
}

/// `-o` writes glTF models only, never over the input, and as `.glb`.
fn check_output(model: &str, out: &Path) -> Result<()> {
    let ext = |p: &Path| {
        p.extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
    };
    if !matches!(ext(Path::new(model)).as_deref(), Some("gltf" | "glb")) {
        bail!("-o writes glTF models back as GLB; {model} is not a .gltf or .glb file");
    }
    if ext(out).as_deref() != Some("glb") {
        bail!(
            "-o {}: the output is a GLB file and must end in .glb",
            out.display()
        );
    }
    // Before loading, the model named; after it, every file the load read (check_not_input).
    if relief_core::files::same_file(Path::new(model), out) {
        bail!(
            "output {} is also an input; refusing to overwrite it",
            out.display()
        );
    }
    Ok(())
}

/// A primitive name first, then a model or scene file; meshes shared by several objects once.
fn load_parts(name: &str, opts: &LoadOptions) -> Result<(Vec<Part>, Vec<String>)> {
    if let Some(mesh) = primitives::by_name(name) {
        let part = Part {
            objects: vec![name.to_owned()],
            mesh: Arc::new(mesh),
        };
        return Ok((vec![part], Vec::new()));
    }
    let path = Path::new(name);
    let is_scene = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("toml"));
    if path.extension().is_none() {
        bail!(
            "{name:?} is neither a primitive ({}) nor a model file (.gltf, .glb, .obj, .toml)",
            primitives::NAMES.join(", ")
        );
    }
    let (objects, warnings) = if is_scene {
        (load::load_scene_file(path, opts)?.objects, Vec::new())
    } else {
        let loaded = load::load_model(path, opts)?;
        (loaded.objects, loaded.warnings)
    };
    let mut parts: Vec<Part> = Vec::new();
    for o in objects {
        match parts.iter_mut().find(|p| Arc::ptr_eq(&p.mesh, &o.mesh)) {
            Some(p) => p.objects.push(o.name),
            None => parts.push(Part {
                objects: vec![o.name],
                mesh: o.mesh,
            }),
        }
    }
    if parts.is_empty() {
        bail!("{name}: no triangle meshes to give tangents");
    }
    Ok((parts, warnings))
}

/// All UVs equal: the model has no texture coordinates, and every face is degenerate in UV.
fn lacks_uvs(mesh: &Mesh) -> bool {
    mesh.uvs.iter().all(|uv| *uv == mesh.uvs[0])
}

fn handedness(mesh: &Mesh) -> Option<(usize, usize)> {
    let t = mesh.tangents.as_deref()?;
    let positive = t.iter().filter(|t| t.w >= 0.0).count();
    Some((positive, t.len() - positive))
}

fn print_text(model: &str, parts: &[Part], summaries: &[TangentSummary]) {
    crate::output::out!("model             {model}");
    if parts.len() > 1 {
        crate::output::out!("meshes            {}", parts.len());
    }
    for (i, (part, summary)) in parts.iter().zip(summaries).enumerate() {
        if parts.len() > 1 {
            crate::output::out!();
            crate::output::out!("mesh {}            {}", i + 1, part.objects.join(", "));
        }
        if lacks_uvs(&part.mesh) {
            crate::output::out!(
                "uvs               none: every face is degenerate, tangents are fallbacks"
            );
        }
        if let Some((p, n)) = handedness(&part.mesh) {
            crate::output::out!(
                "supplied          {} vertices, handedness +1: {p}  -1: {n}",
                part.mesh.vertex_count()
            );
        }
        crate::output::out!("{summary}");
    }
}

fn json_report(
    args: &Args,
    method: TangentMethod,
    parts: &[Part],
    summaries: &[TangentSummary],
    warnings: &[String],
    written: &Option<load::GlbWritten>,
) -> Value {
    let meshes: Vec<Value> = parts
        .iter()
        .zip(summaries)
        .map(|(part, s)| {
            let r = &s.report;
            let supplied = s.supplied_vs_regenerated.map(|a| {
                let (p, n) = handedness(&part.mesh).unwrap_or_default();
                json!({
                    "vertices": part.mesh.vertex_count(),
                    "handedness": { "positive": p, "negative": n },
                    "compared": a.compared,
                    "median_deg": a.median_deg,
                    "p99_deg": a.p99_deg,
                    "max_deg": a.max_deg,
                    "handedness_mismatches": a.handedness_mismatches,
                    "handedness_agreement_percent": a.handedness_agreement_percent(),
                    "worst_faces": s.worst_faces.iter()
                        .map(|w| json!({ "face": w.face, "max_deg": w.max_deg }))
                        .collect::<Vec<_>>(),
                })
            });
            json!({
                "objects": part.objects,
                "has_uvs": !lacks_uvs(&part.mesh),
                "vertices": r.vertices,
                "triangles": r.triangles,
                "degenerate_faces": r.degenerate_faces,
                "split_vertices": r.split_vertices,
                "handedness": { "positive": r.positive_w, "negative": r.negative_w },
                "supplied": supplied,
            })
        })
        .collect();
    json!({
        "model": args.model,
        "method": method.name(),
        "meshes": meshes,
        "warnings": warnings,
        "output": written.as_ref().map(|w| json!({
            "path": args.output.as_ref().map(|p| p.display().to_string()),
            "primitives_written": w.primitives_written,
            "normals_generated": w.normals_generated,
            "warnings": w.warnings,
        })),
    })
}
