// Uniform layouts, pipeline constants and the frame binding shared by every relief shader.
// The Rust twins live in relief-render/src/uniforms.rs; a test compares both layouts field by
// field through naga.

// Every constant and the per-draw group's bindings (draw, material_sampler, one texture per
// map slot) come from the prelude generated from Rust (relief-render/src/codes.rs).

struct LightUniform {
    position: vec3<f32>,
    kind: u32,
    // Where the light travels, for directional and spot lights: unit length (normalised on the
    // CPU, so no fragment normalises it).
    direction: vec3<f32>,
    cos_inner: f32,
    color: vec3<f32>,
    cos_outer: f32,
    // constant, linear, quadratic
    attenuation: vec3<f32>,
    _pad: f32,
}

struct FrameUniform {
    view_proj: mat4x4<f32>,
    // The camera's position (w = 1) or, orthographic, the direction towards the viewer
    // (w = 0): V is eye.xyz − p · eye.w, as a light's L is.
    eye: vec4<f32>,
    lights: array<LightUniform, MAX_LIGHTS>,
}

struct DrawUniform {
    model: mat4x4<f32>,
    // Inverse-transpose of the model matrix's upper 3×3: normals stay perpendicular under
    // non-uniform scale. Tangents use `model` itself.
    normal_matrix: mat3x3<f32>,
    uv_transform: mat3x3<f32>,
    albedo: vec4<f32>,
    // Linear RGB added to the lit colour (times the emissive map).
    emissive: vec3<f32>,
    // glTF's occlusionTexture.strength.
    occlusion_strength: f32,
    ambient: f32,
    specular_strength: f32,
    shininess: f32,
    normal_strength: f32,
    height_scale: f32,
    height_bias: f32,
    min_layers: f32,
    max_layers: f32,
    refine_steps: u32,
    // Share of the fragment's albedo in its specular colour: a metal's highlight takes its
    // base colour (relief_core::shading::surface). Read only under MAT_TINTED_SPECULAR.
    specular_from_albedo: f32,
    // Under MAT_ALPHA_MASK: coverage (albedo alpha × albedo.a) under which a fragment is cut out.
    alpha_cutoff: f32,
    _pad2: u32,
}

// Pipeline-overridable constants: each pipeline is specialised for what its draws use, so a
// software rasteriser's JIT (and any GPU compiler) drops the code paths a material does not
// take, instead of branching on uniforms per fragment (Mesa's rasterisers run both sides of
// such a branch). The Rust side sets them from the material's and the frame's keys, through
// one table (relief-render/src/keys.rs: MaterialKey, FrameKey, OVERRIDES).
override SPEC_PARALLAX: u32 = 0u;
override SPEC_NORMAL_MAP: bool = true;
override SPEC_SHADOWS: bool = false;
override SPEC_DEBUG: u32 = 0u;
override SPEC_TBN: u32 = 0u;
override SPEC_LIGHTS: u32 = 8u;
// TRANSFER_* code.
override SPEC_TRANSFER: u32 = 0u;
// FRAME_* bits.
override SPEC_FRAME_FLAGS: u32 = 0u;
// MAT_* bits.
override SPEC_MATERIAL_FLAGS: u32 = 0u;
// MODEL_* code.
override SPEC_LIGHTING_MODEL: u32 = 1u;
// LIGHT_* kind of each light, two bits per slot.
override SPEC_LIGHT_KINDS: u32 = 0u;
// Bit i: light slot i falls off with distance.
override SPEC_LIGHT_ATTENUATED: u32 = 255u;
// Bit i: light slot i's colour is exactly white.
override SPEC_LIGHT_WHITE: u32 = 0u;
// The material has an occlusion map / a non-black emissive factor.
override SPEC_OCCLUSION_MAP: bool = false;
override SPEC_EMISSIVE: bool = false;
// The sampler filters anisotropically, which explicit mip levels would switch off.
override SPEC_ANISOTROPIC: bool = false;
// Bit i: light slot i casts shadows through a shadow map (shadow.wgsl). SPEC_SHADOWS above is
// the height field's self-shadowing.
override SPEC_SHADOW_MAPS: u32 = 0u;
// The shadow filter's SHADOW_FILTER_* code, and how many texels it reaches from its centre
// (ShadowFilter::reach), which the slope bias grows with.
override SPEC_SHADOW_FILTER: u32 = 1u;
override SPEC_SHADOW_REACH: f32 = 2.0;

// A light with its kind taken from the pipeline, so the kind's branches fold away.
fn frame_light(i: u32) -> LightUniform {
    var light = frame.lights[i];
    light.kind = (SPEC_LIGHT_KINDS >> (2u * i)) & 3u;
    return light;
}

@group(0) @binding(0) var<uniform> frame: FrameUniform;

fn has_flag(flags: u32, flag: u32) -> bool {
    return (flags & flag) != 0u;
}
