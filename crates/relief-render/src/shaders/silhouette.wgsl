// Curved relief mapping (Oliveira & Policarpo 2005): the layered marches under a surface that
// curves away from the ray by the mesh's per-vertex curvature, discarding fragments whose ray
// leaves the relief through its top. Every function here has a CPU twin of the same name in
// relief_core::shading::silhouette, whose module documentation derives the units.

struct CurvedResult {
    uv: vec2<f32>,
    // Depth of the hit below the curved surface (for self-shadowing).
    depth: f32,
    // Depth of the hit below the fragment's tangent plane, along the straight view ray (for
    // the hit's world position and the depth offset).
    ray_depth: f32,
    steps: f32,
    exits: bool,
}

// Curvature along T and B in world units from the model's: a surface offset along T scales by
// along_t and its drop along N by along_n.
fn world_curvature(k: vec2<f32>, along_t: f32, along_b: f32, along_n: f32) -> vec2<f32> {
    return vec2<f32>(k.x * along_n / max(along_t * along_t, 1e-12), k.y * along_n / max(along_b * along_b, 1e-12));
}

// The quadric's coefficients in march-depth units per UV².
fn silhouette_bend(k: vec2<f32>, world_per_uv: f32, height_scale: f32) -> vec2<f32> {
    if height_scale <= 0.0 {
        return vec2<f32>(0.0);
    }
    return k * (0.5 * world_per_uv / height_scale);
}

// How far the curved surface lies below the tangent plane at a UV offset from the fragment.
fn curve_depth(offset: vec2<f32>, bend: vec2<f32>) -> f32 {
    return dot(bend, offset * offset);
}

// parallax_march's arithmetic with the bend subtracted from the ray's depth wherever it meets
// the height field, so a zero bend gives its result exactly. The max-mip march is occlusion
// here: its bounds know nothing of the bend.
fn parallax_curved(uv: vec2<f32>, v: vec3<f32>, g: UvGrad, bend: vec2<f32>, method_in: u32) -> CurvedResult {
    let layers = layer_count(v.z);
    let layer_depth = 1.0 / layers;
    let full = v.xy * (draw_fs.height_scale / max(v.z, 1e-3));
    let delta = full * layer_depth;
    var cur_uv = uv;
    var cur_layer = 0.0;
    var cur_depth = 0.0;
    var prev_depth = 0.0;
    var cur_bend = 0.0;
    var prev_bend = 0.0;
    var steps = 0u;
    var exits = false;
    // Fetch first, decide after (see the top of parallax.wgsl).
    loop {
        cur_depth = depth_at(cur_uv, g);
        let rel = cur_layer - cur_bend;
        if rel >= cur_depth || steps >= MAX_PARALLAX_STEPS || rel >= 1.0 {
            break;
        }
        if rel < 0.0 {
            exits = true;
            break;
        }
        prev_depth = cur_depth;
        prev_bend = cur_bend;
        cur_uv -= delta;
        cur_layer += layer_depth;
        cur_bend = curve_depth(uv - cur_uv, bend);
        steps += 1u;
    }
    let method = select(method_in, PARALLAX_OCCLUSION, method_in == PARALLAX_MAX_MIP || method_in == PARALLAX_CONE);
    var hit_uv = cur_uv;
    var ray_depth = cur_layer;
    var taken = steps;
    if !exits && method == PARALLAX_OCCLUSION && steps > 0u {
        let prev_uv = cur_uv + delta;
        let after = cur_depth - cur_layer + cur_bend;
        let before = prev_depth - cur_layer + layer_depth + prev_bend;
        let denom = after - before;
        let w = select(0.0, after / denom, abs(denom) > 1e-6);
        hit_uv = mix(cur_uv, prev_uv, w);
        ray_depth = mix(cur_layer, cur_layer - layer_depth, w);
    }
    if !exits && method == PARALLAX_RELIEF && steps > 0u {
        var lo_uv = cur_uv + delta;
        var lo_layer = cur_layer - layer_depth;
        var hi_uv = cur_uv;
        var hi_layer = cur_layer;
        // Counted at the bottom, as parallax_march's search.
        let count = min(draw.refine_steps, MAX_REFINE_STEPS);
        var i = 0u;
        loop {
            let mid_uv = 0.5 * (lo_uv + hi_uv);
            let mid_layer = 0.5 * (lo_layer + hi_layer);
            let below = mid_layer - curve_depth(uv - mid_uv, bend) >= depth_at(mid_uv, g);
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
        hit_uv = hi_uv;
        ray_depth = hi_layer;
        taken = steps + draw.refine_steps;
    }
    return CurvedResult(hit_uv, ray_depth - curve_depth(uv - hit_uv, bend), ray_depth, f32(taken), exits);
}
