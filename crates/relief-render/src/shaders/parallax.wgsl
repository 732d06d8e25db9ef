// Parallax (displacement) mapping of texture coordinates: the course's offset formula, offset
// limiting, and the layered ray marches (steep, occlusion, relief), plus self-shadowing.
// The displacement functions (parallax_offset, parallax_offset_limited, layer_count,
// parallax_march, parallax_maxmip, skip_plan, parallax_cone, decode_cone, parallax_uv, parallax_shadow) have
// CPU twins of the same name in relief_core::shading::parallax (parallax_maxmip and skip_plan in
// relief_core::shading::maxmip, parallax_cone in relief_core::shading::cone, decode_cone in
// relief_core::texture::cone);
// the sampling helpers (mip_level, uv_grad, depth_at, ...)
// stand for the CPU's `depth_at` closure.
//
// Everything works on depth (0 at the surface, 1 deepest) in tangent space, where V points from
// the surface towards the eye and xy runs along +u, +v. Height maps are read as 1 − height.

// PARALLAX_* codes, MAX_PARALLAX_STEPS, MAX_REFINE_STEPS and SHADOW_SHARPNESS come from Rust
// (relief_core::shading::parallax, through the generated prelude).

// Every loop here fetches first and decides after: a software rasteriser runs a loop's body
// for a block of pixels until all of them have left, and a pass that every pixel leaves at its
// top still runs the rest of the body, masked, fetch included. Deciding right after the fetch
// makes the last pass the one that reads the last depth a pixel needs, one fetch fewer per
// loop than testing first. The CPU twins test first; the result is the same.

// Derivatives of the undisplaced UVs, taken once in uniform control flow: sampling inside the
// loops with these (or the mip level they give) keeps mip selection stable (no aliasing when minified, no seams where
// neighbouring pixels took different numbers of steps).
struct UvGrad {
    dx: vec2<f32>,
    dy: vec2<f32>,
    // Mip level of the height map for these derivatives.
    height_lod: f32,
}

// The mip level a sampler would pick for UV derivatives `dx`, `dy` on a texture of `size`
// texels (isotropic: the longer footprint axis).
fn mip_level(dx: vec2<f32>, dy: vec2<f32>, size: vec2<f32>) -> f32 {
    let a = dx * size;
    let b = dy * size;
    return max(0.5 * log2(max(dot(a, a), dot(b, b))), 0.0);
}

// A mip level that blends two levels only within a quarter level of halfway between them,
// and is a whole level elsewhere (brilinear filtering). A sampler given a whole level fetches
// from that level alone: on Mesa's software rasterisers an explicit-level fetch then costs
// 0.55× a trilinear one (283 against 513 instructions per fetch, llvmpipe), which is what
// their own implicit-derivative sampling does; the march's depths and the final colours move
// by less than a quarter level's blend.
fn brilinear_lod(lod: f32) -> f32 {
    let whole = floor(lod);
    return whole + clamp((lod - whole - 0.5) * 2.0 + 0.5, 0.0, 1.0);
}

fn uv_grad(dx: vec2<f32>, dy: vec2<f32>) -> UvGrad {
    let size = vec2<f32>(textureDimensions(height_map));
    return UvGrad(dx, dy, brilinear_lod(mip_level(dx, dy, size)));
}

struct ParallaxResult {
    uv: vec2<f32>,
    // Depth (0..1) of the point the view ray hit.
    depth: f32,
    // Steps taken, for the layer heat map.
    steps: f32,
}

fn depth_at(uv: vec2<f32>, g: UvGrad) -> f32 {
    var texel: vec4<f32>;
    if SPEC_ANISOTROPIC {
        texel = textureSampleGrad(height_map, material_sampler, uv, g.dx, g.dy);
    } else {
        // An explicit level: the same mip as the gradients would give (isotropically), without
        // a software rasteriser working it out again at every step.
        texel = textureSampleLevel(height_map, material_sampler, uv, g.height_lod);
    }
    return texel_depth(texel.r);
}

// Depth from a height-map texel's R, where the uploader puts the material's height channel
// (R, or A of a packed normal map).
fn texel_depth(v: f32) -> f32 {
    return select(1.0 - v, v, has_flag(SPEC_MATERIAL_FLAGS, MAT_HEIGHT_IS_DEPTH));
}

fn parallax_marches() -> bool {
    return SPEC_PARALLAX == PARALLAX_STEEP || SPEC_PARALLAX == PARALLAX_OCCLUSION || SPEC_PARALLAX == PARALLAX_RELIEF || SPEC_PARALLAX == PARALLAX_MAX_MIP || SPEC_PARALLAX == PARALLAX_CONE;
}

// The depth at the undisplaced UV, for the single-offset methods: in uniform control flow, so
// the hardware's derivatives serve (cheaper than the march's explicit level).
fn surface_depth(uv: vec2<f32>) -> f32 {
    return texel_depth(textureSample(height_map, material_sampler, uv).r);
}

// The course's formula: uv − V.xy / V.z · (depth · scale + bias).
fn parallax_offset(uv: vec2<f32>, v: vec3<f32>, g: UvGrad) -> ParallaxResult {
    let d = surface_depth(uv);
    let p = v.xy * ((d * draw_fs.height_scale + draw_fs.height_bias) / max(v.z, 1e-3));
    return ParallaxResult(uv - p, d, 1.0);
}

// Offset limiting: no division by V.z, so the offset never exceeds the depth at grazing angles.
fn parallax_offset_limited(uv: vec2<f32>, v: vec3<f32>, g: UvGrad) -> ParallaxResult {
    let d = surface_depth(uv);
    let p = v.xy * (d * draw_fs.height_scale + draw_fs.height_bias);
    return ParallaxResult(uv - p, d, 1.0);
}

fn layer_count(cos_angle: f32) -> f32 {
    return clamp(mix(draw_fs.max_layers, draw_fs.min_layers, abs(cos_angle)), 1.0, f32(MAX_PARALLAX_STEPS));
}

// Steep parallax: march the view ray down through layers until it is below the surface.
// Occlusion then interpolates linearly between the last two layers; relief binary-searches.
fn parallax_march(uv: vec2<f32>, v: vec3<f32>, g: UvGrad, method: u32) -> ParallaxResult {
    let layers = layer_count(v.z);
    let layer_depth = 1.0 / layers;
    // UV shift from the surface to depth 1 along the view ray. One division, not four: the
    // layer's share is a multiply by layer_depth (a software rasteriser divides slowly).
    let full = v.xy * (draw_fs.height_scale / max(v.z, 1e-3));
    let delta = full * layer_depth;
    var cur_uv = uv;
    var cur_layer = 0.0;
    var cur_depth = 0.0;
    // Carried from the march so that occlusion's interpolation needs no extra fetch.
    var prev_depth = 0.0;
    var steps = 0u;
    loop {
        cur_depth = depth_at(cur_uv, g);
        if cur_layer >= cur_depth || steps >= MAX_PARALLAX_STEPS || cur_layer >= 1.0 {
            break;
        }
        prev_depth = cur_depth;
        cur_uv -= delta;
        cur_layer += layer_depth;
        steps += 1u;
    }
    if method == PARALLAX_OCCLUSION && steps > 0u {
        let prev_uv = cur_uv + delta;
        let after = cur_depth - cur_layer;
        let before = prev_depth - cur_layer + layer_depth;
        let denom = after - before;
        let w = select(0.0, after / denom, abs(denom) > 1e-6);
        return ParallaxResult(mix(cur_uv, prev_uv, w), mix(cur_layer, cur_layer - layer_depth, w), f32(steps));
    }
    if method == PARALLAX_RELIEF && steps > 0u {
        // The surface lies between the previous layer (above) and this one (below).
        var lo_uv = cur_uv + delta;
        var lo_layer = cur_layer - layer_depth;
        var hi_uv = cur_uv;
        var hi_layer = cur_layer;
        // Counted at the bottom, so the pass that ends the search is the one that fetched the
        // last midpoint (refine_steps 0 still reads one midpoint, and keeps nothing of it).
        let count = min(draw.refine_steps, MAX_REFINE_STEPS);
        var i = 0u;
        loop {
            let mid_uv = 0.5 * (lo_uv + hi_uv);
            let mid_layer = 0.5 * (lo_layer + hi_layer);
            let below = mid_layer >= depth_at(mid_uv, g);
            if i < count {
                if below {
                    hi_uv = mid_uv;
                    hi_layer = mid_layer;
                } else {
                    lo_uv = mid_uv;
                    lo_layer = mid_layer;
                }
            }
            i += 1u;
            if i >= count {
                break;
            }
        }
        return ParallaxResult(hi_uv, hi_layer, f32(steps + draw.refine_steps));
    }
    return ParallaxResult(cur_uv, cur_layer, f32(steps));
}

// Least depth (less BOUND_MARGIN) over the cell of 2^level texels under `uv` and its eight
// neighbours: level `level - 1` of the height map's maximum mipmap (relief_core::texture::bounds,
// whose `HeightBounds::at` is the CPU's twin of this fetch).
fn height_bound(uv: vec2<f32>, level: u32) -> f32 {
    let j = level - 1u;
    let dims = vec2<i32>(textureDimensions(height_bounds, j));
    let size = vec2<f32>(textureDimensions(height_map));
    let t = fract(uv) * size / exp2(f32(level));
    let c = min(vec2<i32>(floor(t)), dims - 1);
    let b = textureLoad(height_bounds, c, i32(j)).rg;
    return select(1.0 - b.g, b.r, has_flag(SPEC_MATERIAL_FLAGS, MAT_HEIGHT_IS_DEPTH)) - BOUND_MARGIN;
}

struct SkipPlan {
    level: u32,
    most: f32,
}

// The bounds' level the march reads and how many layers one bound covers beyond where it is
// fetched, so that no skipped layer leaves the 3 × 3 block of cells the bound is over (with
// the sampler's reach).
fn skip_plan(step_texels: f32, lod: f32, levels: u32) -> SkipPlan {
    // A sample at mip level k blends texels up to about 1.5 · 2^k away from its point.
    let reach = 2.0 * exp2(ceil(max(lod, 0.0)));
    let want = ceil(log2(max(SKIP_LAYERS * step_texels + reach, 2.0)));
    let level = clamp(u32(want), 1u, max(levels, 1u));
    let cell = exp2(f32(level));
    let most = max(floor((cell - reach) / max(step_texels, 1e-6)), 1.0);
    return SkipPlan(level, most);
}

// Parallax occlusion mapping with empty-space skipping: layers above the bound are crossed in
// one step without sampling, so it stops at occlusion's layer and interpolates as occlusion.
fn parallax_maxmip(uv: vec2<f32>, v: vec3<f32>, g: UvGrad) -> ParallaxResult {
    let layers = layer_count(v.z);
    let layer_depth = 1.0 / layers;
    let full = v.xy * (draw_fs.height_scale / max(v.z, 1e-3));
    let delta = full * layer_depth;
    let size = vec2<f32>(textureDimensions(height_map));
    let step = abs(delta * size);
    let plan = skip_plan(max(step.x, step.y), g.height_lod, textureNumLevels(height_bounds));
    var i = 0.0;
    var cur_layer = 0.0;
    var cur_uv = uv;
    var cur_depth = 0.0;
    var prev_depth = 0.0;
    var last = 1.0;
    var steps = 0u;
    // The bound fetched last and the last layer it covers: one fetch serves every layer
    // within `plan.most` of where it was taken.
    var bound = 0.0;
    var covered = -1.0;
    // Where the layer above a hit was skipped, and so never sampled, one more pass reads it,
    // inside the loop: a fetch after it would cost every block of pixels a pass, this costs
    // one only where the block's last pixel to stop needs it.
    var rereading = false;
    loop {
        let d = depth_at(select(cur_uv, cur_uv + delta, rereading), g);
        if rereading {
            prev_depth = d;
            break;
        }
        cur_depth = d;
        if cur_layer >= cur_depth || steps >= MAX_PARALLAX_STEPS || cur_layer >= 1.0 {
            if steps == 0u || last <= 1.0 {
                break;
            }
            rereading = true;
        } else {
            if i >= covered {
                bound = height_bound(cur_uv, plan.level);
                covered = i + plan.most;
            }
            // Layers above the bound cannot hit; every layer skipped is one the bound covers.
            let n = clamp(ceil((bound - cur_layer) / layer_depth), 1.0, covered - i + 1.0);
            prev_depth = cur_depth;
            i += n;
            last = n;
            cur_layer = i * layer_depth;
            cur_uv = uv - i * delta;
            steps += 1u;
        }
    }
    if steps == 0u {
        return ParallaxResult(cur_uv, cur_layer, 0.0);
    }
    let prev_uv = cur_uv + delta;
    let after = cur_depth - cur_layer;
    let before = prev_depth - cur_layer + layer_depth;
    let denom = after - before;
    let w = select(0.0, after / denom, abs(denom) > 1e-6);
    return ParallaxResult(mix(cur_uv, prev_uv, w), mix(cur_layer, cur_layer - layer_depth, w), f32(steps));
}

// A cone map's stored value (G, beside the height in R) to the cone's ratio: horizontal UV per
// unit of depth. Stored as a square root, so that narrow cones get most of the 8 bits.
fn decode_cone(stored: f32) -> f32 {
    return stored * stored * CONE_MAX;
}

// Depth (x), stored cone (y) and stored local bound (z) from a cone map bound as the height
// map: one fetch for all three.
fn cone_at(uv: vec2<f32>, g: UvGrad) -> vec3<f32> {
    var texel: vec4<f32>;
    if SPEC_ANISOTROPIC {
        texel = textureSampleGrad(height_map, material_sampler, uv, g.dx, g.dy);
    } else {
        texel = textureSampleLevel(height_map, material_sampler, uv, g.height_lod);
    }
    return vec3<f32>(texel_depth(texel.r), texel.g, texel.b);
}

// Cone step mapping (relief_core::shading::cone explains the bounds): one fetch where the
// local bound shows the course's offset is within CONE_EXACT_TEXELS of the hit; elsewhere,
// from each point above the surface as far down the ray as the empty cone under it reaches,
// never less than CONE_MIN_STEP of a layer, then occlusion's linear step between the last
// point above the surface and the first below.
fn parallax_cone(uv: vec2<f32>, v: vec3<f32>, g: UvGrad) -> ParallaxResult {
    let full = v.xy * (draw_fs.height_scale / max(v.z, 1e-3));
    let slope = length(full);
    let min_step = CONE_MIN_STEP / layer_count(v.z);
    let dims = textureDimensions(height_map);
    let texels = f32(max(dims.x, dims.y));
    var d = 0.0;
    var depth = 0.0;
    var prev_d = 0.0;
    var prev_depth = 0.0;
    var steps = 0u;
    var exact = false;
    // The first fetch is the loop's: a software rasteriser runs a loop's body at least once
    // for every pixel, so a fetch before the loop would make two the least any pixel pays.
    // It also runs every branch of the body for every pixel, so the body is kept to the
    // step; the last step's arithmetic waits until after the loop.
    loop {
        let t = cone_at(uv - full * d, g);
        depth = t.x;
        exact = steps == 0u && offset_is_exact(t, slope, texels);
        if exact || d >= t.x || steps >= MAX_PARALLAX_STEPS {
            break;
        }
        prev_d = d;
        prev_depth = t.x;
        let cone = decode_cone(t.y);
        d = min(d + max(cone * (t.x - d) / (cone + slope), min_step), 1.0);
        steps += 1u;
    }
    if exact || steps == 0u {
        return ParallaxResult(uv - full * depth, depth, 0.0);
    }
    // Between the last point above the surface and the first at or below it, where the ray
    // meets the straight line through the two sampled depths.
    let after = depth - d;
    let before = prev_depth - prev_d;
    let denom = after - before;
    let w = select(0.0, after / denom, abs(denom) > 1e-6);
    let hit = d + (prev_d - d) * w;
    return ParallaxResult(uv - full * hit, hit, f32(steps));
}

// Whether a ray of horizontal `slope` (UV per unit depth) starting above the cone-map sample
// `t` meets the surface within CONE_EXACT_TEXELS and CONE_EXACT_DEPTH of depth t.x's offset,
// by the local bound b in B: the hit lies in [D·b/(b + s), D·b/(b − s)], a span of
// 2·D·b·s / (b² − s²), compared here multiplied out (no division in the loop).
fn offset_is_exact(t: vec3<f32>, slope: f32, texels: f32) -> bool {
    let b = decode_cone(t.z);
    let room = b * b - slope * slope;
    let span = 2.0 * t.x * b * slope;
    return b > slope
        && slope * t.x * b * texels <= CONE_LOCAL_REACH * (b - slope)
        && slope * span * texels <= CONE_EXACT_TEXELS * room
        && span <= CONE_EXACT_DEPTH * room;
}

fn parallax_uv(uv: vec2<f32>, v: vec3<f32>, g: UvGrad) -> ParallaxResult {
    switch SPEC_PARALLAX {
        case PARALLAX_OFFSET: { return parallax_offset(uv, v, g); }
        case PARALLAX_OFFSET_LIMITED: { return parallax_offset_limited(uv, v, g); }
        case PARALLAX_STEEP, PARALLAX_OCCLUSION, PARALLAX_RELIEF: { return parallax_march(uv, v, g, SPEC_PARALLAX); }
        case PARALLAX_MAX_MIP: { return parallax_maxmip(uv, v, g); }
        case PARALLAX_CONE: { return parallax_cone(uv, v, g); }
        default: { return ParallaxResult(uv, 0.0, 0.0); }
    }
}

// SHADOW_SHARPNESS: how fast the self-shadow darkens with the light ray's penetration below
// the surface (8: a ray 1/8 of the full depth below it, at the start of the march, is fully
// shadowed).
// Self-shadowing: march from the displaced point towards the light. Soft: the deepest
// penetration of the light ray below the surface, weighted towards the start, darkens
// gradually instead of switching. 1 = lit, 0 = fully shadowed.
fn parallax_shadow(uv: vec2<f32>, depth: f32, l: vec3<f32>, g: UvGrad) -> f32 {
    if l.z <= 0.0 {
        return 0.0;
    }
    if depth <= 1e-4 {
        return 1.0;
    }
    // Layers as thick as the view march's: a hit near the surface, as most are, is a step or
    // two from leaving the height field.
    let steps = max(ceil(layer_count(l.z) * depth), 1.0);
    let layer_depth = depth / steps;
    let delta = l.xy / l.z * draw_fs.height_scale * layer_depth;
    // Step i of the ray (1, 2, ...) is r = steps − i layers below the top, at depth
    // r · layer_depth, and its penetration weighs r / steps. Counting r down keeps the march to
    // one counter, and r reaches 0 exactly, where the ray leaves the height field.
    let weight = SHADOW_SHARPNESS / steps;
    let most = layer_depth * weight;
    var cur_uv = uv + delta;
    var r = steps - 1.0;
    var worst = 0.0;
    // The count bounds the loop whatever r holds: a NaN light or depth would make the tests
    // on r never end it, and the shaders are compiled without wgpu's own loop bounding.
    var taken = 0u;
    // Tested at the bottom (see the top of this file). A ray that starts at or above the
    // surface (one step, r = 0) still reads one depth, as it would with the test at the top,
    // and its weight 0 keeps nothing of it.
    loop {
        // Nothing stands above the top: a float map's height over 1 shadows as the top does.
        let d = max(depth_at(cur_uv, g), 0.0);
        // Nothing is kept where the ray is above the surface: the term is then ≤ 0 ≤ worst.
        worst = max(worst, (r * layer_depth - d) * r * weight);
        cur_uv += delta;
        r -= 1.0;
        taken += 1u;
        // A step darkens by at most its layer's depth times its weight, r² · most, and both
        // fall along the ray: once that is no more than the worst so far, or the worst is
        // total, the answer is final. r = 0 gives 0 and ends the ray at the top.
        if min(r * r * most, 1.0) <= worst || r < 0.0 || taken >= MAX_PARALLAX_STEPS {
            break;
        }
    }
    return 1.0 - clamp(worst, 0.0, 1.0);
}
