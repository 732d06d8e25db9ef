//! WGSL sources. WGSL has no `#include`, so each shader module is the concatenation of the
//! files it needs, in order: the prelude generated from Rust ([`crate::codes::prelude`]:
//! constants and per-draw bindings), shared declarations, entry points last.

/// The files of the surface shader, in the order they are concatenated.
pub const MESH_FILES: &[(&str, &str)] = &[
    ("common.wgsl", include_str!("shaders/common.wgsl")),
    ("lighting.wgsl", include_str!("shaders/lighting.wgsl")),
    ("normal_map.wgsl", include_str!("shaders/normal_map.wgsl")),
    ("parallax.wgsl", include_str!("shaders/parallax.wgsl")),
    ("silhouette.wgsl", include_str!("shaders/silhouette.wgsl")),
    ("shadow.wgsl", include_str!("shaders/shadow.wgsl")),
    ("mesh.wgsl", include_str!("shaders/mesh.wgsl")),
    ("shadow_pass.wgsl", include_str!("shaders/shadow_pass.wgsl")),
];

/// Values the surface shader's stages hand on, at most (the highest `@location` of a stage's
/// inputs or outputs, plus one); a test derives it from the shader. An adapter with fewer gets
/// a clear error before any pipeline is made.
pub const INTERSTAGE_VARIABLES: u32 = 16;

/// The whole surface shader as one WGSL module.
pub fn mesh_source() -> String {
    let files: String = MESH_FILES
        .iter()
        .map(|(name, src)| format!("// ---- {name}\n{src}\n"))
        .collect();
    format!("// ---- prelude\n{}\n{files}", crate::codes::prelude())
}

/// WGSL functions and their CPU twins in `relief_core` (which the test oracle calls): taking
/// each twin's address makes one that is renamed or removed a compile error, and a test fails
/// for a shader function that is. Built outside tests too, so the compile error comes first.
#[cfg_attr(not(test), allow(dead_code))]
pub fn twins() -> Vec<(&'static str, *const ())> {
    use relief_core::shading::cone as cn;
    use relief_core::shading::maxmip as mm;
    use relief_core::shading::parallax::{self as p, ParallaxParams, ParallaxResult};
    use relief_core::shading::shadow as sh;
    use relief_core::shading::shadow_filter as sf;
    use relief_core::shading::silhouette as si;
    use relief_core::shading::{self as s};
    use relief_core::tangents as t;
    type Depth = fn(glam::Vec2) -> f32;
    type Stored = fn(u32, u32) -> f32;
    type Uv = fn(glam::Vec2, glam::Vec3, &ParallaxParams, Depth) -> ParallaxResult;
    type Shadow = fn(glam::Vec2, f32, glam::Vec3, &ParallaxParams, Depth) -> f32;
    type Curved =
        fn(glam::Vec2, glam::Vec3, &ParallaxParams, glam::Vec2, Depth) -> si::CurvedResult;
    type Cone = fn(
        glam::Vec2,
        glam::Vec3,
        &ParallaxParams,
        f32,
        fn(glam::Vec2) -> glam::Vec3,
    ) -> ParallaxResult;
    type MaxMip =
        fn(glam::Vec2, glam::Vec3, &ParallaxParams, Option<&mm::Skip>, Depth) -> ParallaxResult;
    vec![
        ("light_vector", s::light_vector as *const ()),
        ("attenuation_factor", s::attenuation_factor as *const ()),
        ("spot_factor", s::spot_factor as *const ()),
        ("diffuse_term", s::diffuse_term as *const ()),
        ("phong_specular", s::phong_specular as *const ()),
        ("blinn_phong_specular", s::blinn_phong_specular as *const ()),
        ("specular_term", s::specular_term as *const ()),
        ("light_falloff", s::light_falloff as *const ()),
        ("brdf", s::brdf as *const ()),
        ("shade_light", s::shade_light as *const ()),
        ("specular_colour", s::surface::specular_colour as *const ()),
        ("alpha_masked", s::alpha_masked as *const ()),
        ("occlusion_factor", s::occlusion_factor as *const ()),
        ("ambient_term", s::ambient_term as *const ()),
        ("linear_to_srgb", s::linear_to_srgb as *const ()),
        ("srgb_to_linear", s::srgb_to_linear as *const ()),
        ("decode_normal", s::decode_normal as *const ()),
        ("mirrored_normal", s::mirrored_normal as *const ()),
        ("orthonormalize", t::orthonormalize as *const ()),
        ("bitangent", t::bitangent as *const ()),
        ("parallax_offset", p::parallax_offset as Uv as *const ()),
        (
            "parallax_offset_limited",
            p::parallax_offset_limited as Uv as *const (),
        ),
        ("layer_count", p::layer_count as *const ()),
        ("brilinear_lod", p::brilinear_lod as *const ()),
        ("parallax_march", p::parallax_march as Uv as *const ()),
        ("parallax_uv", p::parallax_uv as Uv as *const ()),
        (
            "parallax_maxmip",
            mm::parallax_maxmip as MaxMip as *const (),
        ),
        ("skip_plan", mm::skip_plan as *const ()),
        ("parallax_cone", cn::parallax_cone as Cone as *const ()),
        ("offset_is_exact", cn::offset_is_exact as *const ()),
        (
            "decode_cone",
            relief_core::texture::cone::decode_cone as *const (),
        ),
        ("parallax_shadow", p::parallax_shadow as Shadow as *const ()),
        ("world_curvature", si::world_curvature as *const ()),
        ("silhouette_bend", si::silhouette_bend as *const ()),
        ("curve_depth", si::curve_depth as *const ()),
        (
            "parallax_curved",
            si::parallax_curved as Curved as *const (),
        ),
        ("cube_face", sh::cube_face as *const ()),
        ("shadow_texel_world", sh::shadow_texel_world as *const ()),
        ("shadow_lookup_point", sh::shadow_lookup_point as *const ()),
        ("shadow_project", sh::shadow_project as *const ()),
        ("shadow_receiver", sh::shadow_receiver as *const ()),
        ("shadow_pcf", sf::shadow_pcf::<Stored> as *const ()),
        ("shadow_outside", sf::shadow_outside as *const ()),
        (
            "compare_bilinear",
            sf::compare_bilinear::<Stored> as *const (),
        ),
        (
            "interleaved_gradient_noise",
            sf::interleaved_gradient_noise as *const (),
        ),
        ("shadow_rotation", sf::shadow_rotation as *const ()),
        ("poisson_offset", sf::poisson_offset as *const ()),
        ("poisson_taps", sf::poisson_taps::<Stored> as *const ()),
        ("shadow_poisson", sf::shadow_poisson::<Stored> as *const ()),
        ("pcss_reach", sf::pcss_reach as *const ()),
        ("pcss_radius", sf::pcss_radius as *const ()),
        ("pcss_blocked", sf::pcss_blocked::<Stored> as *const ()),
        (
            "shadow_pcss",
            sf::shadow_pcss::<Stored, fn(f32) -> f32> as *const (),
        ),
        ("combine_shadows", sh::combine_shadows as *const ()),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Parses and validates the composed module and checks each entry point exists, without a
    /// GPU: a shader error fails here, on any machine, before a device ever sees it.
    #[test]
    fn every_entry_point_validates() {
        let src = mesh_source();
        let module = naga::front::wgsl::parse_str(&src)
            .unwrap_or_else(|e| panic!("{}", e.emit_to_string(&src)));
        naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::all(),
        )
        .validate(&module)
        .unwrap_or_else(|e| panic!("{}", e.emit_to_string(&src)));
        let mut names: Vec<_> = module
            .entry_points
            .iter()
            .map(|e| e.name.as_str())
            .collect();
        names.sort();
        assert_eq!(
            names,
            [
                "fs_curved",
                "fs_depth_offset",
                "fs_main",
                "fs_shadow_depth_offset",
                "fs_shadow_mask",
                "vs_colored",
                "vs_curved",
                "vs_main"
            ]
        );
    }

    #[test]
    fn every_named_twin_is_a_shader_function() {
        let module = naga::front::wgsl::parse_str(&mesh_source()).expect("mesh shader parses");
        for (name, _) in twins() {
            assert!(
                module
                    .functions
                    .iter()
                    .any(|(_, f)| f.name.as_deref() == Some(name)),
                "{name} has a CPU twin but no shader function"
            );
        }
    }

    /// The functions a set of roots call, directly or not, the roots included.
    fn reachable<'a>(
        module: &'a naga::Module,
        roots: impl IntoIterator<Item = &'a naga::Function>,
    ) -> Vec<&'a naga::Function> {
        fn calls(block: &naga::Block, out: &mut Vec<naga::Handle<naga::Function>>) {
            for statement in block.iter() {
                match statement {
                    naga::Statement::Block(b) => calls(b, out),
                    naga::Statement::If { accept, reject, .. } => {
                        calls(accept, out);
                        calls(reject, out);
                    }
                    naga::Statement::Switch { cases, .. } => {
                        cases.iter().for_each(|c| calls(&c.body, out));
                    }
                    naga::Statement::Loop {
                        body, continuing, ..
                    } => {
                        calls(body, out);
                        calls(continuing, out);
                    }
                    naga::Statement::Call { function, .. } => out.push(*function),
                    _ => {}
                }
            }
        }
        let mut found: Vec<&naga::Function> = roots.into_iter().collect();
        let mut seen = std::collections::HashSet::new();
        let mut next = 0;
        while next < found.len() {
            let mut callees = Vec::new();
            calls(&found[next].body, &mut callees);
            for h in callees {
                if seen.insert(h) {
                    found.push(&module.functions[h]);
                }
            }
            next += 1;
        }
        found
    }

    /// The draw's scalars that every fragment reads (`DrawScalars` in mesh.wgsl) reach the
    /// fragment stage as flat inputs: no function a fragment entry point calls reads them from
    /// the `draw` uniform, which Mesa's software rasterisers fetch afresh per block of
    /// fragments. And every one of them is carried (the struct's fields are draw's).
    #[test]
    fn fragments_take_the_draw_scalars_from_their_inputs() {
        let module = naga::front::wgsl::parse_str(&mesh_source()).expect("mesh shader parses");
        let members = |name: &str| -> Vec<String> {
            let (_, ty) = module
                .types
                .iter()
                .find(|(_, t)| t.name.as_deref() == Some(name))
                .unwrap_or_else(|| panic!("no struct {name}"));
            match &ty.inner {
                naga::TypeInner::Struct { members, .. } => members
                    .iter()
                    .map(|m| m.name.clone().unwrap_or_default())
                    .collect(),
                other => panic!("{name} is not a struct: {other:?}"),
            }
        };
        let carried = members("DrawScalars");
        let uniform = members("DrawUniform");
        assert!(carried.iter().all(|c| uniform.contains(c)), "{carried:?}");
        let (draw, _) = module
            .global_variables
            .iter()
            .find(|(_, g)| g.name.as_deref() == Some("draw"))
            .expect("the draw uniform");
        let fragment = module
            .entry_points
            .iter()
            .filter(|e| e.stage == naga::ShaderStage::Fragment)
            .map(|e| &e.function);
        let mut offenders = Vec::new();
        for f in reachable(&module, fragment) {
            for (_, e) in f.expressions.iter() {
                if let naga::Expression::AccessIndex { base, index } = *e
                    && matches!(f.expressions[base], naga::Expression::GlobalVariable(g) if g == draw)
                    && carried.contains(&uniform[index as usize])
                {
                    offenders.push(format!(
                        "{} reads draw.{}",
                        f.name.as_deref().unwrap_or("an entry point"),
                        uniform[index as usize]
                    ));
                }
            }
        }
        assert!(offenders.is_empty(), "{offenders:?}");
    }

    /// INTERSTAGE_VARIABLES is what the shader's stages use: between the vertex and fragment
    /// stages (not a vertex shader's inputs, which are vertex attributes, nor a fragment
    /// shader's outputs, which are colour targets).
    #[test]
    fn interstage_variables_are_the_shaders() {
        let module = naga::front::wgsl::parse_str(&mesh_source()).expect("mesh shader parses");
        let locations = |ty: naga::Handle<naga::Type>, binding: &Option<naga::Binding>| {
            let mut found = Vec::new();
            if let Some(naga::Binding::Location { location, .. }) = binding {
                found.push(*location);
            }
            if let naga::TypeInner::Struct { members, .. } = &module.types[ty].inner {
                for m in members {
                    if let Some(naga::Binding::Location { location, .. }) = m.binding {
                        found.push(location);
                    }
                }
            }
            found
        };
        let handed_on = module.entry_points.iter().flat_map(|e| {
            let f = &e.function;
            match e.stage {
                naga::ShaderStage::Vertex => f.result.iter().map(|r| (r.ty, &r.binding)).collect(),
                naga::ShaderStage::Fragment => {
                    f.arguments.iter().map(|a| (a.ty, &a.binding)).collect()
                }
                _ => Vec::new(),
            }
        });
        let highest = handed_on.flat_map(|(ty, b)| locations(ty, b)).max();
        assert_eq!(highest.map(|l| l + 1), Some(INTERSTAGE_VARIABLES));
    }

    /// WebGPU guarantees 16 sampled textures per shader stage; every map slot is one.
    #[test]
    fn map_slots_fit_the_webgpu_texture_limit() {
        let limit = wgpu::Limits::downlevel_webgl2_defaults().max_sampled_textures_per_shader_stage;
        assert!(relief_core::MapSlot::COUNT as u32 <= limit);
        assert!(
            relief_core::MapSlot::COUNT as u32
                <= wgpu::Limits::default().max_sampled_textures_per_shader_stage
        );
    }
}
