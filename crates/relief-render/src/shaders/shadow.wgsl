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
    // The light's radius (world units; directional: tangent of its angular radius), for pcss.
    size: f32,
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

fn shadow_lookup_point(p: vec3<f32>, n: vec3<f32>, l: vec3<f32>, offsets: vec3<f32>, texel_world: f32, reach: f32) -> vec3<f32> {
    let c = clamp(dot(n, l), MIN_BIAS_COS, 1.0);
    let t = sqrt(1.0 - c * c) / c;
    return p + n * (offsets.z * texel_world) + l * ((offsets.x + offsets.y * t * reach) * texel_world);
}

// Texture coordinates (v down) and depth of p in a view.
fn shadow_project(view_proj: mat4x4<f32>, p: vec3<f32>) -> vec3<f32> {
    let clip = view_proj * vec4<f32>(p, 1.0);
    let ndc = clip.xyz / clip.w;
    return vec3<f32>(ndc.x * 0.5 + 0.5, 0.5 - ndc.y * 0.5, ndc.z);
}

// Whether c (layer coordinates and depth) lies outside its layer or beyond the far plane,
// where nothing is known to block the light.
fn shadow_outside(c: vec3<f32>) -> bool {
    return any(c.xy < vec2<f32>(0.0)) || any(c.xy > vec2<f32>(1.0)) || c.z > 1.0;
}

// One hardware tap: a 2×2 comparison blended bilinearly (linear filtering of a comparison
// sampler).
fn compare_bilinear(uv: vec2<f32>, depth: f32, layer: u32) -> f32 {
    return textureSampleCompareLevel(shadow_map, shadow_sampler, uv, layer, depth);
}

// The 3×3 or 5×5 tent of bilinear taps, folded into 2 or 3 taps per axis whose positions
// make each bilinear blend the tent's weights over a 2×2 block (Castaño's optimised PCF):
// 4 and 9 fetches instead of 9 and 25. SPEC_SHADOW_FILTER picks one at pipeline creation.
fn shadow_pcf(c: vec3<f32>, layer: u32) -> f32 {
    if SPEC_SHADOW_FILTER == SHADOW_FILTER_HARD {
        return select(compare_bilinear(c.xy, c.z, layer), 1.0, shadow_outside(c));
    }
    let n = shadow.map_size;
    let uv = c.xy * n;
    let base = floor(uv + 0.5);
    let s = uv + 0.5 - base;
    let origin = base - 0.5;
    var sum = 0.0;
    if SPEC_SHADOW_FILTER == SHADOW_FILTER_PCF5 {
        let w0 = 4.0 - 3.0 * s;
        let w1 = vec2<f32>(7.0);
        let w2 = 1.0 + 3.0 * s;
        let o0 = (origin + (3.0 - 2.0 * s) / w0 - 2.0) / n;
        let o1 = (origin + (3.0 + s) / w1) / n;
        let o2 = (origin + s / w2 + 2.0) / n;
        sum += w0.x * w0.y * compare_bilinear(vec2<f32>(o0.x, o0.y), c.z, layer);
        sum += w1.x * w0.y * compare_bilinear(vec2<f32>(o1.x, o0.y), c.z, layer);
        sum += w2.x * w0.y * compare_bilinear(vec2<f32>(o2.x, o0.y), c.z, layer);
        sum += w0.x * w1.y * compare_bilinear(vec2<f32>(o0.x, o1.y), c.z, layer);
        sum += w1.x * w1.y * compare_bilinear(vec2<f32>(o1.x, o1.y), c.z, layer);
        sum += w2.x * w1.y * compare_bilinear(vec2<f32>(o2.x, o1.y), c.z, layer);
        sum += w0.x * w2.y * compare_bilinear(vec2<f32>(o0.x, o2.y), c.z, layer);
        sum += w1.x * w2.y * compare_bilinear(vec2<f32>(o1.x, o2.y), c.z, layer);
        sum += w2.x * w2.y * compare_bilinear(vec2<f32>(o2.x, o2.y), c.z, layer);
        sum /= 144.0;
    } else {
        let w0 = 3.0 - 2.0 * s;
        let w1 = 1.0 + 2.0 * s;
        let o0 = (origin + (2.0 - s) / w0 - 1.0) / n;
        let o1 = (origin + s / w1 + 1.0) / n;
        sum += w0.x * w0.y * compare_bilinear(vec2<f32>(o0.x, o0.y), c.z, layer);
        sum += w1.x * w0.y * compare_bilinear(vec2<f32>(o1.x, o0.y), c.z, layer);
        sum += w0.x * w1.y * compare_bilinear(vec2<f32>(o0.x, o1.y), c.z, layer);
        sum += w1.x * w1.y * compare_bilinear(vec2<f32>(o1.x, o1.y), c.z, layer);
        sum /= 16.0;
    }
    return select(sum, 1.0, shadow_outside(c));
}

// Jimenez's interleaved gradient noise of a pixel (whole pixel coordinates).
fn interleaved_gradient_noise(pixel: vec2<f32>) -> f32 {
    return fract(52.982918 * fract(0.06711056 * pixel.x + 0.00583715 * pixel.y));
}

// (cos, sin) of the kernel's turn at a pixel.
fn shadow_rotation(pixel: vec2<f32>) -> vec2<f32> {
    let a = 6.2831855 * interleaved_gradient_noise(pixel);
    return vec2<f32>(cos(a), sin(a));
}

// POISSON_DISK's offset i turned by rot and scaled to radius texels, in layer coordinates.
fn poisson_offset(i: u32, rot: vec2<f32>, radius: f32) -> vec2<f32> {
    let d = POISSON_DISK[i];
    return vec2<f32>(d.x * rot.x - d.y * rot.y, d.x * rot.y + d.y * rot.x) * (radius / shadow.map_size);
}

fn poisson_taps(c: vec3<f32>, layer: u32, rot: vec2<f32>, radius: f32) -> f32 {
    var sum = 0.0;
    for (var i = 0u; i < POISSON_TAPS; i++) {
        sum += compare_bilinear(c.xy + poisson_offset(i, rot, radius), c.z, layer);
    }
    return sum / f32(POISSON_TAPS);
}

fn shadow_poisson(c: vec3<f32>, layer: u32, pixel: vec2<f32>) -> f32 {
    return select(poisson_taps(c, layer, shadow_rotation(pixel), POISSON_RADIUS), 1.0, shadow_outside(c));
}

// How far towards the light a blocker must be for the penumbra to reach PCSS_MAX_RADIUS
// texels (distance < 0: directional).
fn pcss_reach(size: f32, texel_world: f32, distance: f32) -> f32 {
    let w = PCSS_MAX_RADIUS * texel_world;
    let sz = max(size, 1e-6);
    return select(w * distance / (sz + w), w / sz, distance < 0.0);
}

// Filter radius in texels for blockers h from the receiver on average.
fn pcss_radius(size: f32, texel_world: f32, distance: f32, h: f32) -> f32 {
    let w = select(size * h / max(distance - h, 1e-6), size * h, distance < 0.0);
    return clamp(w / texel_world, 1.0, PCSS_MAX_RADIUS);
}

// Fraction of the blocker search's taps blocked at depth.
fn pcss_blocked(uv: vec2<f32>, depth: f32, layer: u32, rot: vec2<f32>) -> f32 {
    var lit = 0.0;
    for (var i = 0u; i < PCSS_SEARCH_TAPS; i++) {
        lit += compare_bilinear(uv + poisson_offset(i, rot, PCSS_MAX_RADIUS), depth, layer);
    }
    return 1.0 - lit / f32(PCSS_SEARCH_TAPS);
}

// Percentage-closer soft shadows (see the CPU twin for the counting blocker search): q is
// the lookup point, l the unit direction towards the light; its depth moved s towards the
// light is the blocker search's depth level.
fn shadow_pcss(c: vec3<f32>, layer: u32, pixel: vec2<f32>, size: f32, texel_world: f32, distance: f32, q: vec3<f32>, l: vec3<f32>) -> f32 {
    if shadow_outside(c) {
        return 1.0;
    }
    let rot = shadow_rotation(pixel);
    let near = pcss_blocked(c.xy, c.z, layer, rot);
    if near <= 0.0 {
        return 1.0;
    }
    let reach = pcss_reach(size, texel_world, distance);
    let step = reach / f32(PCSS_LEVELS);
    var far = 0.0;
    for (var k = 0u; k < PCSS_LEVELS; k++) {
        let depth = shadow_project(shadow.views[layer], q + l * ((f32(k) + 0.5) * step)).z;
        far += pcss_blocked(c.xy, depth, layer, rot);
    }
    let h = min(step * far / near, reach);
    return poisson_taps(c, layer, rot, pcss_radius(size, texel_world, distance, h));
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
// (the same point without parallax) with geometric normal n (1: all), at pixel `pixel`
// (whole coordinates: the Poisson kernels turn by it).
fn shadow_visibility(i: u32, light: LightUniform, hit: vec3<f32>, surface: vec3<f32>, n: vec3<f32>, pixel: vec2<f32>) -> f32 {
    let s = shadow.lights[i];
    let p = shadow_receiver(hit, surface, n, light_vector(light, hit).xyz);
    let lv = light_vector(light, p);
    let texel_world = shadow_texel_world(s.offsets.w, lv.w);
    let q = shadow_lookup_point(p, n, lv.xyz, s.offsets.xyz, texel_world, SPEC_SHADOW_REACH);
    let layer = s.first_layer + select(0u, cube_face(q - light.position), light.kind == LIGHT_POINT);
    let c = shadow_project(shadow.views[layer], q);
    if SPEC_SHADOW_FILTER == SHADOW_FILTER_POISSON {
        return shadow_poisson(c, layer, pixel);
    }
    if SPEC_SHADOW_FILTER == SHADOW_FILTER_PCSS {
        return shadow_pcss(c, layer, pixel, s.size, texel_world, lv.w, q, lv.xyz);
    }
    return shadow_pcf(c, layer);
}

fn combine_shadows(self_shadow: f32, map: f32) -> f32 {
    return min(self_shadow, map);
}
