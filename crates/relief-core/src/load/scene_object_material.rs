//! The `material` key of a scene object. On a primitive it names a material of `[materials]`
//! or is an inline material table. On a model it replaces the model's own materials: a name
//! puts that scene material on every part of the model; a table maps the model's material
//! names (as [`LoadedScene::material_names`] gives them) to scene materials, and the parts it
//! does not name keep theirs.

use std::collections::HashMap;

use toml::Spanned;

use super::scene_ctx::Ctx;
use super::scene_material::material;
use super::scene_schema::MaterialSpec;
use super::{LoadError, LoadedScene, ensure_mapped_tangents};
use crate::material::Material;
use crate::tangents::TangentPolicy;

/// `line L, column C` of byte `offset` in `text`, as the TOML parser's errors say it.
pub(crate) fn position(text: &str, offset: usize) -> String {
    let before = &text.as_bytes()[..offset.min(text.len())];
    let line = before.iter().filter(|&&b| b == b'\n').count() + 1;
    let line_start = before
        .iter()
        .rposition(|&b| b == b'\n')
        .map_or(0, |p| p + 1);
    let column = String::from_utf8_lossy(&before[line_start..])
        .chars()
        .count()
        + 1;
    format!("line {line}, column {column}")
}

fn named(
    ctx: &Ctx,
    el: &str,
    name: &str,
    materials: &HashMap<String, Material>,
) -> Result<Material, LoadError> {
    materials.get(name).cloned().ok_or_else(|| {
        let mut known: Vec<&str> = materials.keys().map(String::as_str).collect();
        known.sort_unstable();
        ctx.invalid(
            el,
            format!(
                "unknown material '{}' (defined: {})",
                crate::text::quoted(name),
                crate::text::quoted(&known.join(", "))
            ),
        )
    })
}

/// A primitive's material: the default, a named one or an inline table.
pub(crate) fn primitive_material(
    ctx: &mut Ctx,
    el: &str,
    spec: Option<&Spanned<toml::Value>>,
    materials: &HashMap<String, Material>,
) -> Result<Material, LoadError> {
    let Some(spec) = spec else {
        return Ok(Material::default());
    };
    match spec.get_ref() {
        toml::Value::String(name) => named(ctx, el, name, materials),
        toml::Value::Table(_) => {
            let inline: MaterialSpec = spec.get_ref().clone().try_into().map_err(|e| {
                ctx.invalid(
                    position(ctx.text, spec.span().start),
                    e.message().trim().replace('\n', " "),
                )
            })?;
            material(ctx, &inline, &format!("{el} material"))
        }
        _ => Err(ctx.invalid(el, "material must be a material's name or a table")),
    }
}

fn own_names(loaded: &LoadedScene) -> String {
    let mut names: Vec<&str> = loaded.material_names.iter().map(String::as_str).collect();
    names.sort_unstable();
    names.dedup();
    names.join(", ")
}

/// Puts the scene's materials on a loaded model's objects, as `spec` says; `model` is how the
/// scene names the model, for errors.
pub(crate) fn override_model_materials(
    ctx: &mut Ctx,
    el: &str,
    model: &str,
    spec: Option<&Spanned<toml::Value>>,
    materials: &HashMap<String, Material>,
    loaded: &mut LoadedScene,
) -> Result<(), LoadError> {
    let Some(spec) = spec else {
        return Ok(());
    };
    let mut replaced = 0usize;
    match spec.get_ref() {
        toml::Value::String(name) => {
            let m = named(ctx, el, name, materials)?;
            for o in &mut loaded.objects {
                o.material = m.clone();
            }
            replaced = loaded.objects.len();
            log::info!("{el}: material '{name}' on every part of {model}");
        }
        toml::Value::Table(table) => {
            for (own, scene_name) in table {
                let toml::Value::String(scene_name) = scene_name else {
                    return Err(ctx.invalid(
                        el,
                        format!(
                            "material.{own}: give the name of a material of [materials] \
                             (an inline table is for primitives)"
                        ),
                    ));
                };
                if !loaded.material_names.iter().any(|n| n == own) {
                    return Err(ctx.invalid(
                        el,
                        format!(
                            "{model} has no material '{own}' (its materials: {})",
                            own_names(loaded)
                        ),
                    ));
                }
                let m = named(ctx, el, scene_name, materials)?;
                for (o, n) in loaded.objects.iter_mut().zip(&loaded.material_names) {
                    if n == own {
                        o.material = m.clone();
                        replaced += 1;
                    }
                }
                log::info!("{el}: material '{scene_name}' in place of {model}'s '{own}'");
            }
        }
        _ => {
            return Err(ctx.invalid(
                el,
                format!(
                    "material must be a material's name or a table from {model}'s material \
                     names ({}) to materials' names",
                    own_names(loaded)
                ),
            ));
        }
    }
    if replaced > 0 {
        // A scene material may bring a normal or height map to a mesh loaded without tangents.
        ensure_mapped_tangents(&mut loaded.objects, TangentPolicy::UseSupplied, ctx.path)?;
    }
    Ok(())
}
