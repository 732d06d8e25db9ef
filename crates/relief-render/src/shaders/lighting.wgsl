// Lighting functions. All but output_transfer have a CPU twin of the same name in
// relief_core::shading, used as the test oracle (relief-render/src/shaders.rs lists the twins
// and a test checks that both sides exist). L always points from the surface towards the
// light: the course's `frag_pos - light_pos` points the other way and leaves lit surfaces
// black.

fn light_vector(light: LightUniform, frag_pos: vec3<f32>) -> vec4<f32> {
    // xyz: unit direction towards the light, w: distance (-1 for a directional light).
    // LightUniform::direction is normalised on the CPU, not once per fragment here.
    if light.kind == LIGHT_DIRECTIONAL {
        return vec4<f32>(-light.direction, -1.0);
    }
    return unit_and_length(light.position - frag_pos);
}

// light_vector from the vector towards the light the vertex stage interpolated (the light's
// position less the point's, or the direction towards a directional light).
fn light_vector_along(light: LightUniform, towards: vec3<f32>) -> vec4<f32> {
    let lv = unit_and_length(towards);
    if light.kind == LIGHT_DIRECTIONAL {
        return vec4<f32>(lv.xyz, -1.0);
    }
    return lv;
}

// `d` as its unit direction (xyz, zero for a zero vector) and its length (w). One reciprocal
// square root and multiplies instead of a square root and three divisions (a software
// rasteriser's divisions are its slowest arithmetic); the length, when nothing needs it,
// folds away.
fn unit_and_length(d: vec3<f32>) -> vec4<f32> {
    let len2 = dot(d, d);
    let inv = select(0.0, inverseSqrt(len2), len2 > 0.0);
    return vec4<f32>(d * inv, len2 * inv);
}

fn attenuation_factor(a: vec3<f32>, distance: f32) -> f32 {
    if distance < 0.0 {
        return 1.0;
    }
    return 1.0 / max(a.x + a.y * distance + a.z * distance * distance, 1e-6);
}

fn spot_factor(spot_direction: vec3<f32>, l: vec3<f32>, cos_inner: f32, cos_outer: f32) -> f32 {
    let cos_theta = dot(-l, spot_direction);
    return clamp((cos_theta - cos_outer) / max(cos_inner - cos_outer, 1e-6), 0.0, 1.0);
}

fn diffuse_term(n: vec3<f32>, l: vec3<f32>) -> f32 {
    return max(dot(n, l), 0.0);
}

fn phong_specular(n: vec3<f32>, l: vec3<f32>, v: vec3<f32>, shininess: f32) -> f32 {
    let r = reflect(-l, n);
    return pow(max(dot(v, r), 0.0), shininess);
}

fn blinn_phong_specular(n: vec3<f32>, l: vec3<f32>, v: vec3<f32>, shininess: f32) -> f32 {
    let hv = l + v;
    let len2 = dot(hv, hv);
    let h = hv * select(0.0, inverseSqrt(len2), len2 > 0.0);
    return pow(max(dot(n, h), 0.0), shininess);
}

fn specular_term(model: u32, n: vec3<f32>, l: vec3<f32>, v: vec3<f32>, shininess: f32) -> f32 {
    if model == MODEL_PHONG {
        return phong_specular(n, l, v, shininess);
    }
    return blinn_phong_specular(n, l, v, shininess);
}

// Distance and cone falloff of a light at a world-space point (rotation-invariant, so the
// tangent-space strategy evaluates it in world space too).
fn light_falloff(light: LightUniform, world_pos: vec3<f32>) -> f32 {
    return falloff_along(light, light_vector(light, world_pos));
}

// light_falloff for the light vector `lv` (light_vector's form).
fn falloff_along(light: LightUniform, lv: vec4<f32>) -> f32 {
    var f = attenuation_factor(light.attenuation, lv.w);
    if light.kind == LIGHT_SPOT {
        f *= spot_factor(light.direction, lv.xyz, light.cos_inner, light.cos_outer);
    }
    return f;
}

// What the lighting model needs of a surface point, all passed in: the BRDF reads no globals,
// so its CPU twin (relief_core::shading::BlinnPhongInputs, brdf) is the same pure function.
struct BlinnPhongInputs {
    albedo: vec3<f32>,
    specular: vec3<f32>,
    shininess: f32,
    // MODEL_* code.
    model: u32,
}

// Reflected light for a unit light from `l` seen from `v`, the cosine term included.
fn brdf(n: vec3<f32>, l: vec3<f32>, v: vec3<f32>, s: BlinnPhongInputs) -> vec3<f32> {
    let diffuse = diffuse_term(n, l) * s.albedo;
    return diffuse + specular_term(s.model, n, l, v, s.shininess) * s.specular;
}

// Whether a cut-out surface is missing here (relief_core::shading::alpha_masked, its twin).
fn alpha_masked(coverage: f32, cutoff: f32) -> bool {
    return coverage < cutoff;
}

// A fragment's specular colour: the grey `strength` plus `from_albedo` of its albedo, which
// only a metal has (relief_core::shading::surface::specular_colour, its twin).
fn specular_colour(albedo: vec3<f32>, strength: f32, from_albedo: f32) -> vec3<f32> {
    return vec3<f32>(strength) + from_albedo * albedo;
}

// One light's contribution with L and V already in the space of `n`.
fn shade_light(n: vec3<f32>, l: vec3<f32>, v: vec3<f32>, s: BlinnPhongInputs, color: vec3<f32>, falloff: f32) -> vec3<f32> {
    return brdf(n, l, v, s) * color * falloff;
}

// glTF's occlusion: 1 + strength · (R − 1), so strength 0 leaves ambient light whole.
fn occlusion_factor(r: f32, strength: f32) -> f32 {
    return 1.0 + strength * (r - 1.0);
}

// Ambient light, darkened by occlusion (which darkens nothing else).
fn ambient_term(albedo: vec3<f32>, ambient: f32, occlusion: f32) -> vec3<f32> {
    return ambient * albedo * occlusion;
}

fn linear_to_srgb(c: vec3<f32>) -> vec3<f32> {
    let x = clamp(c, vec3<f32>(0.0), vec3<f32>(1.0));
    return select(1.055 * pow(x, vec3<f32>(1.0 / 2.4)) - 0.055, x * 12.92, x <= vec3<f32>(0.0031308));
}

fn srgb_to_linear(c: vec3<f32>) -> vec3<f32> {
    let x = clamp(c, vec3<f32>(0.0), vec3<f32>(1.0));
    return select(pow((x + 0.055) / 1.055, vec3<f32>(2.4)), x / 12.92, x <= vec3<f32>(0.04045));
}

// Makes the stored pixel the same whatever the target's format: an sRGB target encodes on
// write, so a linear-output frame rendered into one must be decoded first, and vice versa.
fn output_transfer(c: vec3<f32>) -> vec3<f32> {
    switch SPEC_TRANSFER {
        case TRANSFER_ENCODE_SRGB: { return linear_to_srgb(c); }
        case TRANSFER_DECODE_SRGB: { return srgb_to_linear(c); }
        default: { return c; }
    }
}
