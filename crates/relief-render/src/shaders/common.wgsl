// Uniform layouts and bindings shared by every relief shader. The Rust twins live in
// relief-render/src/uniforms.rs; a test compares both layouts field by field through naga.

const MAX_LIGHTS: u32 = 8u;

const LIGHT_POINT: u32 = 0u;
const LIGHT_DIRECTIONAL: u32 = 1u;
const LIGHT_SPOT: u32 = 2u;

const MODEL_PHONG: u32 = 0u;
const MODEL_BLINN_PHONG: u32 = 1u;

// How the shaded value is turned into what the target stores (see OutputTransfer in Rust).
const TRANSFER_NONE: u32 = 0u;
const TRANSFER_ENCODE_SRGB: u32 = 1u;
const TRANSFER_DECODE_SRGB: u32 = 2u;

const TBN_WORLD: u32 = 0u;
const TBN_TANGENT: u32 = 1u;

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
    camera_position: vec3<f32>,
    light_count: u32,
    output_transfer: u32,
    debug_view: u32,
    tbn_mode: u32,
    // FRAME_* bits.
    frame_flags: u32,
    lights: array<LightUniform, 8>,
}

const FRAME_GRAM_SCHMIDT: u32 = 1u;
// The target encodes to sRGB on write (debug views undo that so their values are stored raw).
const FRAME_TARGET_SRGB: u32 = 2u;

struct DrawUniform {
    model: mat4x4<f32>,
    // Inverse-transpose of the model matrix's upper 3×3: normals stay perpendicular under
    // non-uniform scale. Tangents use `model` itself.
    normal_matrix: mat3x3<f32>,
    uv_transform: mat3x3<f32>,
    albedo: vec4<f32>,
    ambient: f32,
    specular_strength: f32,
    shininess: f32,
    lighting_model: u32,
    normal_strength: f32,
    // Bits: see MAT_* below.
    material_flags: u32,
    height_scale: f32,
    height_bias: f32,
    parallax_method: u32,
    min_layers: f32,
    max_layers: f32,
    refine_steps: u32,
}

const MAT_NORMAL_MAP: u32 = 1u;
const MAT_NORMAL_DIRECTX: u32 = 2u;
const MAT_NORMAL_XY: u32 = 4u;
const MAT_HEIGHT_MAP: u32 = 8u;
const MAT_HEIGHT_IS_DEPTH: u32 = 16u;
const MAT_HEIGHT_IN_ALPHA: u32 = 32u;
const MAT_PARALLAX_SHADOWS: u32 = 64u;
const MAT_EDGE_CLAMP: u32 = 128u;
const MAT_DEPTH_OFFSET: u32 = 256u;
const MAT_DOUBLE_SIDED: u32 = 512u;

// Pipeline-overridable constants: each pipeline is specialised for what its draws use, so a
// software rasteriser's JIT (and any GPU compiler) drops the code paths a material does not
// take, instead of branching on uniforms per fragment (Mesa's rasterisers run both sides of
// such a branch). The uniforms still carry the same values, for the CPU twins and the layout
// tests; the Rust side derives the constants from them (ShaderSpec::new).
override SPEC_PARALLAX: u32 = 0u;
override SPEC_NORMAL_MAP: bool = true;
override SPEC_SHADOWS: bool = false;
override SPEC_DEBUG: u32 = 0u;
override SPEC_TBN: u32 = 0u;
override SPEC_LIGHTS: u32 = 8u;
// FrameUniform::output_transfer.
override SPEC_TRANSFER: u32 = 0u;
// FrameUniform::frame_flags.
override SPEC_FRAME_FLAGS: u32 = 0u;
// DrawUniform::material_flags.
override SPEC_MATERIAL_FLAGS: u32 = 0u;
// DrawUniform::lighting_model.
override SPEC_LIGHTING_MODEL: u32 = 1u;
// LightUniform::kind of each light, two bits per slot.
override SPEC_LIGHT_KINDS: u32 = 0u;
// The sampler filters anisotropically, which explicit mip levels would switch off.
override SPEC_ANISOTROPIC: bool = false;

// A light with its kind taken from the pipeline, so the kind's branches fold away.
fn frame_light(i: u32) -> LightUniform {
    var light = frame.lights[i];
    light.kind = (SPEC_LIGHT_KINDS >> (2u * i)) & 3u;
    return light;
}

@group(0) @binding(0) var<uniform> frame: FrameUniform;
@group(1) @binding(0) var<uniform> draw: DrawUniform;
@group(1) @binding(1) var albedo_map: texture_2d<f32>;
@group(1) @binding(2) var normal_map: texture_2d<f32>;
@group(1) @binding(3) var height_map: texture_2d<f32>;
@group(1) @binding(4) var material_sampler: sampler;

fn has_flag(flags: u32, flag: u32) -> bool {
    return (flags & flag) != 0u;
}
