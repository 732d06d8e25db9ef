// Shadow maps: the receiving side. Each function but shadow_visibility has a CPU twin of the
// same name in relief_core::shading::shadow; the views they look up are computed there too
// (ShadowPlan) and reach the shader through ShadowUniform (Rust twin:
// relief-render/src/shadow.rs). The bindings of group 2 come from the generated prelude.

struct ShadowLight {
    // x: constant bias, y: slope-scaled bias, z: normal offset (all in texels), w: world size
    // of a texel (directional) or of a texel at unit distance (spot, point).
    offsets: vec4<f32>,
    // Its first layer in shadow_map; a point light's six faces follow it.
    first_layer: u32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
}

struct ShadowUniform {
    views: array<mat4x4<f32>, MAX_SHADOW_VIEWS>,
    lights: array<ShadowLight, MAX_LIGHTS>,
    // Texels per side of a layer.
    map_size: f32,
    _pad0: f32,
    _pad1: f32,
    _pad2: f32,
}

// Light slot i casts shadows: a pipeline constant, so slots without a map cost nothing.
fn casts_shadow(i: u32) -> bool {
    return has_flag(SPEC_SHADOW_MAPS, 1u << i);
}

// Which of a point light's six views (+X −X +Y −Y +Z −Z) sees direction d: its major axis.
// Selects rather than branches: the faces differ per fragment, and software rasterisers run
// both sides of a branch anyway.
fn cube_face(d: vec3<f32>) -> u32 {
    let a = abs(d);
    let x = select(1u, 0u, d.x > 0.0);
    let y = select(3u, 2u, d.y > 0.0);
    let z = select(5u, 4u, d.z > 0.0);
    return select(select(z, y, a.y >= a.z), x, a.x >= a.y && a.x >= a.z);
}

// distance < 0: a directional light (light_vector's convention), whose texels are one size.
fn shadow_texel_world(texel: f32, distance: f32) -> f32 {
    return select(texel * distance, texel, distance < 0.0);
}

fn shadow_lookup_point(p: vec3<f32>, n: vec3<f32>, l: vec3<f32>, offsets: vec3<f32>, texel_world: f32, filter_width: u32) -> vec3<f32> {
    let c = clamp(dot(n, l), MIN_BIAS_COS, 1.0);
    let t = sqrt(1.0 - c * c) / c;
    let reach = f32(filter_width + 1u) * 0.5;
    return p + n * (offsets.z * texel_world) + l * ((offsets.x + offsets.y * t * reach) * texel_world);
}

// Texture coordinates (v down) and depth of p in a view.
fn shadow_project(view_proj: mat4x4<f32>, p: vec3<f32>) -> vec3<f32> {
    let clip = view_proj * vec4<f32>(p, 1.0);
    let ndc = clip.xyz / clip.w;
    return vec3<f32>(ndc.x * 0.5 + 0.5, 0.5 - ndc.y * 0.5, ndc.z);
}

// SPEC_SHADOW_PCF² taps one texel apart, each a 2×2 hardware comparison (linear filtering of
// a comparison sampler), averaged.
fn shadow_pcf(c: vec3<f32>, layer: u32) -> f32 {
    let texel = 1.0 / shadow.map_size;
    let half = f32(SPEC_SHADOW_PCF - 1u) * 0.5;
    var sum = 0.0;
    for (var j = 0u; j < SPEC_SHADOW_PCF; j++) {
        for (var i = 0u; i < SPEC_SHADOW_PCF; i++) {
            let o = (vec2<f32>(f32(i), f32(j)) - half) * texel;
            sum += textureSampleCompareLevel(shadow_map, shadow_sampler, c.xy + o, layer, c.z);
        }
    }
    let outside = any(c.xy < vec2<f32>(0.0)) || any(c.xy > vec2<f32>(1.0)) || c.z > 1.0;
    return select(sum / f32(SPEC_SHADOW_PCF * SPEC_SHADOW_PCF), 1.0, outside);
}

// Where the ray from a parallax hit towards the light leaves the polygon's plane (through
// `surface`, normal n): below it the height field's self-shadowing decides, above it the
// shadow map, which holds the flat polygon and would otherwise shadow every hit under it. A
// surface turned (nearly) away from the light is looked up where its polygon is.
fn shadow_receiver(hit: vec3<f32>, surface: vec3<f32>, n: vec3<f32>, l: vec3<f32>) -> vec3<f32> {
    let c = dot(n, l);
    return select(surface, hit + l * (dot(surface - hit, n) / max(c, MIN_BIAS_COS)), c > MIN_BIAS_COS);
}

// How much of light slot i reaches the parallax hit `hit` of the polygon point `surface`
// (the same point without parallax) with geometric normal n (1: all).
fn shadow_visibility(i: u32, light: LightUniform, hit: vec3<f32>, surface: vec3<f32>, n: vec3<f32>) -> f32 {
    let s = shadow.lights[i];
    let p = shadow_receiver(hit, surface, n, light_vector(light, hit).xyz);
    let lv = light_vector(light, p);
    let q = shadow_lookup_point(p, n, lv.xyz, s.offsets.xyz, shadow_texel_world(s.offsets.w, lv.w), SPEC_SHADOW_PCF);
    let layer = s.first_layer + select(0u, cube_face(q - light.position), light.kind == LIGHT_POINT);
    return shadow_pcf(shadow_project(shadow.views[layer], q), layer);
}

fn combine_shadows(self_shadow: f32, map: f32) -> f32 {
    return min(self_shadow, map);
}
