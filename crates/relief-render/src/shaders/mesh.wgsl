// The surface shader: Blinn-Phong/Phong lighting with optional normal and parallax mapping, in
// either of the course's two tangent-space strategies.

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) uv: vec2<f32>,
    @location(3) tangent: vec4<f32>,
}

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world_pos: vec3<f32>,
    @location(1) world_normal: vec3<f32>,
    @location(2) world_tangent: vec4<f32>,
    @location(3) uv: vec2<f32>,
    // From the point towards the eye (to_eye: one direction for an orthographic camera), and
    // towards each light (from the point for point and spot lights, the light's direction for
    // directional ones), unnormalised, in the shading space: tangent space for the tangent
    // strategy, world space otherwise. Made per vertex: a difference of positions is affine
    // in the point, so interpolating it is exact, and the fragment stage neither subtracts nor
    // reads the lights' and camera's uniforms.
    @location(4) to_view: vec3<f32>,
    @location(5) to_light0: vec3<f32>,
    @location(6) to_light1: vec3<f32>,
    @location(7) to_light2: vec3<f32>,
    @location(8) to_light3: vec3<f32>,
    @location(9) to_light4: vec3<f32>,
    @location(10) to_light5: vec3<f32>,
    @location(11) to_light6: vec3<f32>,
    @location(12) to_light7: vec3<f32>,
    // The draw's scalars (see DrawScalars), constant over the draw.
    @location(13) @interpolate(flat) scalars_lit: vec4<f32>,
    @location(14) @interpolate(flat) scalars_relief: vec4<f32>,
    // What one of the vertex stages adds from a second vertex buffer (the interstage
    // locations are all taken but this one): the mesh's vertex colour and opacity (vs_colored,
    // MAT_VERTEX_COLORS), or its curvature along T and B in xy (vs_curved, MAT_SILHOUETTE).
    // vs_main leaves it white; the fragment stage reads it only under those flags.
    @location(15) extra: vec4<f32>,
}

// The per-draw values the fragment stage reads on every fragment. They reach it as flat inputs
// from the vertex stage, not from the draw's uniform buffer: Mesa's software rasterisers
// (llvmpipe, lavapipe) load a uniform afresh for every block of fragments, about 55
// instructions a value per 4×4 block, where a flat input costs next to nothing. Values read
// only on rarer paths (an albedo factor, emission, occlusion strength, relief's refine steps)
// stay in the uniform; a test keeps these out of the fragment stage's reads of `draw`.
struct DrawScalars {
    ambient: f32,
    specular_strength: f32,
    shininess: f32,
    normal_strength: f32,
    height_scale: f32,
    height_bias: f32,
    min_layers: f32,
    max_layers: f32,
}

// Set from the flat inputs at the start of every fragment entry point (begin_fragment).
var<private> draw_fs: DrawScalars;

fn begin_fragment(in: VertexOut) {
    let a = in.scalars_lit;
    let b = in.scalars_relief;
    draw_fs = DrawScalars(a.x, a.y, a.z, a.w, b.x, b.y, b.z, b.w);
}

// World-space tangent frame of a vertex or fragment: columns T, B, N.
fn tangent_frame(n_in: vec3<f32>, t_in: vec4<f32>) -> mat3x3<f32> {
    let n = normalize(n_in);
    var t = normalize(t_in.xyz);
    if has_flag(SPEC_FRAME_FLAGS, FRAME_GRAM_SCHMIDT) {
        t = orthonormalize(t, n);
    }
    let handedness = select(-1.0, 1.0, t_in.w >= 0.0);
    return mat3x3<f32>(t, bitangent(n, vec4<f32>(t, handedness)), n);
}

// From `p` towards the eye, not unit (the vertex stage's value is interpolated): the frame's
// eye is a position (w = 1) or an orthographic camera's direction (w = 0). The CPU's
// `relief_core::camera::towards_eye` is this, normalised.
fn to_eye(p: vec3<f32>) -> vec3<f32> {
    return frame.eye.xyz - p * frame.eye.w;
}

// Towards the light from `world_pos`, brought into the shading space by `to_space` (see
// VertexOut::to_light0).
fn towards_light(light: LightUniform, to_space: mat3x3<f32>, world_pos: vec3<f32>) -> vec3<f32> {
    if light.kind == LIGHT_DIRECTIONAL {
        return to_space * -light.direction;
    }
    return to_space * (light.position - world_pos);
}

@vertex
fn vs_main(v: VertexIn) -> VertexOut {
    return vertex(v);
}

fn vertex(v: VertexIn) -> VertexOut {
    var out: VertexOut;
    let world = draw.model * vec4<f32>(v.position, 1.0);
    out.clip = frame.view_proj * world;
    out.world_pos = world.xyz;
    out.world_normal = draw.normal_matrix * v.normal;
    out.extra = vec4<f32>(1.0);
    // The material's UV transform is applied here, once per vertex: the fragment stage gets the
    // interpolated coordinate the maps are sampled at (a computed coordinate per fragment costs
    // software samplers their fast path), and the tangent frame of that texture space.
    let mesh_tangent = vec4<f32>((draw.model * vec4<f32>(v.tangent.xyz, 0.0)).xyz, v.tangent.w);
    let uv_linear = mat2x2<f32>(draw.uv_transform[0].xy, draw.uv_transform[1].xy);
    out.world_tangent = uv_tangent(out.world_normal, mesh_tangent, uv_linear);
    out.uv = (draw.uv_transform * vec3<f32>(v.uv, 1.0)).xy;
    out.scalars_lit = vec4<f32>(draw.ambient, draw.specular_strength, draw.shininess, draw.normal_strength);
    out.scalars_relief = vec4<f32>(draw.height_scale, draw.height_bias, draw.min_layers, draw.max_layers);
    // The inverse of an orthonormal TBN is its transpose: one matrix per vertex instead of a
    // matrix-vector product per fragment. The world strategy keeps world space (identity).
    var to_space = mat3x3<f32>(vec3<f32>(1.0, 0.0, 0.0), vec3<f32>(0.0, 1.0, 0.0), vec3<f32>(0.0, 0.0, 1.0));
    if SPEC_TBN == TBN_TANGENT {
        to_space = transpose(tangent_frame(out.world_normal, out.world_tangent));
    }
    out.to_view = to_space * to_eye(out.world_pos);
    if SPEC_LIGHTS > 0u { out.to_light0 = towards_light(frame_light(0u), to_space, out.world_pos); }
    if SPEC_LIGHTS > 1u { out.to_light1 = towards_light(frame_light(1u), to_space, out.world_pos); }
    if SPEC_LIGHTS > 2u { out.to_light2 = towards_light(frame_light(2u), to_space, out.world_pos); }
    if SPEC_LIGHTS > 3u { out.to_light3 = towards_light(frame_light(3u), to_space, out.world_pos); }
    if SPEC_LIGHTS > 4u { out.to_light4 = towards_light(frame_light(4u), to_space, out.world_pos); }
    if SPEC_LIGHTS > 5u { out.to_light5 = towards_light(frame_light(5u), to_space, out.world_pos); }
    if SPEC_LIGHTS > 6u { out.to_light6 = towards_light(frame_light(6u), to_space, out.world_pos); }
    if SPEC_LIGHTS > 7u { out.to_light7 = towards_light(frame_light(7u), to_space, out.world_pos); }
    return out;
}

fn to_light(in: VertexOut, i: u32) -> vec3<f32> {
    switch i {
        case 0u: { return in.to_light0; }
        case 1u: { return in.to_light1; }
        case 2u: { return in.to_light2; }
        case 3u: { return in.to_light3; }
        case 4u: { return in.to_light4; }
        case 5u: { return in.to_light5; }
        case 6u: { return in.to_light6; }
        default: { return in.to_light7; }
    }
}

fn debug_color(v: vec3<f32>) -> vec3<f32> {
    return v * 0.5 + 0.5;
}

// The tangent frame seen from a back face: B and N flip, so tangent-space y and z do too.
fn mirror_yz(v: vec3<f32>) -> vec3<f32> {
    return vec3<f32>(v.x, -v.y, -v.z);
}

// Samples a material map at the shaded UV. UVs that vary smoothly across the screen (none or
// a single offset) take the hardware's own derivatives, the cheapest path on software
// rasterisers. A layered march's UVs jump where neighbouring pixels hit different layers, so
// their own derivatives would pick wrong mips along every step edge: they use the undisplaced
// UV's instead.
fn sample_material(map: texture_2d<f32>, uv: vec2<f32>, g: UvGrad) -> vec4<f32> {
    if !parallax_marches() {
        return textureSample(map, material_sampler, uv);
    }
    if SPEC_ANISOTROPIC {
        return textureSampleGrad(map, material_sampler, uv, g.dx, g.dy);
    }
    // The level the gradients would give this map, isotropically, made brilinear as the
    // march's (see brilinear_lod): an explicit whole level is the cheapest fetch there is.
    var lod = g.height_lod;
    if !has_flag(SPEC_MATERIAL_FLAGS, MAT_MAPS_AT_HEIGHT_SIZE) {
        lod = brilinear_lod(mip_level(g.dx, g.dy, vec2<f32>(textureDimensions(map))));
    }
    return textureSampleLevel(map, material_sampler, uv, lod);
}

struct Shaded {
    color: vec4<f32>,
    // World position of the point the parallax ray hit, for the depth-offset entry point.
    hit_world: vec3<f32>,
}

// What every light needs of the shaded point.
struct ShadePoint {
    in: VertexOut,
    n_world: vec3<f32>,
    n_tangent: vec3<f32>,
    v_world: vec3<f32>,
    v_tangent: vec3<f32>,
    world_to_tangent: mat3x3<f32>,
    // The polygon's normal, for the shadow lookup's normal offset.
    n_surface: vec3<f32>,
    uv: vec2<f32>,
    depth: f32,
    g: UvGrad,
    surface: BlinnPhongInputs,
    back: bool,
    hit_world: vec3<f32>,
}

// Light slot i's contribution at `at`; records its shadow-map visibility in `shadow_debug`
// for the shadow-map debug view.
fn light_contribution(i: u32, at: ShadePoint, shadow_debug: ptr<function, vec3<f32>>) -> vec3<f32> {
    let light = frame_light(i);
    // Unit and in the shading space; its length is the distance only in world space, so the
    // tangent strategy's falloff measures its own (below).
    let lv = light_vector_along(light, to_light(at.in, i));
    var n = at.n_world;
    var l = lv.xyz;
    var v = at.v_world;
    var l_tangent = at.world_to_tangent * l;
    if SPEC_TBN == TBN_TANGENT {
        if at.back {
            l = mirror_yz(l);
        }
        l_tangent = l;
        n = at.n_tangent;
        v = at.v_tangent;
    }
    var visibility = 1.0;
    if SPEC_SHADOWS && SPEC_PARALLAX != PARALLAX_NONE {
        visibility = parallax_shadow(at.uv, at.depth, l_tangent, at.g);
    }
    if casts_shadow(i) {
        let map = shadow_visibility(i, light, at.hit_world, at.in.world_pos, at.n_surface, floor(at.in.clip.xy));
        visibility = combine_shadows(visibility, map);
        let rank = countOneBits(SPEC_SHADOW_MAPS & ((1u << i) - 1u));
        *shadow_debug = select(*shadow_debug, vec3<f32>(map), vec3<u32>(rank) == vec3<u32>(0u, 1u, 2u));
    }
    var falloff = 1.0;
    // A point light without attenuation has nothing to fall off: no distance per fragment.
    if has_flag(SPEC_LIGHT_ATTENUATED, 1u << i) || light.kind == LIGHT_SPOT {
        if SPEC_TBN == TBN_TANGENT {
            // A tangent frame is orthonormal only with Gram-Schmidt: distances come from world
            // space.
            falloff = light_falloff(light, at.in.world_pos);
        } else {
            falloff = falloff_along(light, lv);
        }
    }
    let lit = falloff * visibility;
    var color = light.color;
    if has_flag(SPEC_LIGHT_WHITE, 1u << i) {
        color = vec3<f32>(1.0);
    }
    return shade_light(n, l, v, at.surface, color, lit);
}

fn shade(in: VertexOut, front: bool) -> Shaded {
    begin_fragment(in);
    // Already in the material's texture space (see vs_main).
    let uv0 = in.uv;
    let g = uv_grad(dpdx(uv0), dpdy(uv0));
    let back = !front && has_flag(SPEC_MATERIAL_FLAGS, MAT_DOUBLE_SIDED);
    var tbn = tangent_frame(in.world_normal, in.world_tangent);
    if back {
        tbn = mat3x3<f32>(tbn[0], -tbn[1], -tbn[2]);
    }
    let world_to_tangent = transpose(tbn);
    let tangent_mode = SPEC_TBN == TBN_TANGENT;
    // Towards the eye in the shading space (see VertexOut::to_view).
    let v_shading = normalize(in.to_view);
    var v_world = v_shading;
    var v_tangent = world_to_tangent * v_shading;
    if tangent_mode {
        // Needed in world space only for the hit point (shadow maps, depth offsets).
        v_world = normalize(to_eye(in.world_pos));
        v_tangent = v_shading;
        if back {
            v_tangent = mirror_yz(v_tangent);
        }
    }

    // World length of one UV unit, the local texture density: the hit's depth converts from UV
    // units to world units with it (so it follows the material's scale), and so does a curved
    // surface's bend.
    let world_per_uv = length(dpdx(in.world_pos)) / max(length(g.dx), 1e-8);
    var p = ParallaxResult(uv0, 0.0, 0.0);
    // Depth of the hit below the polygon along the view ray.
    var ray_depth = 0.0;
    if SPEC_PARALLAX != PARALLAX_NONE {
        if has_flag(SPEC_MATERIAL_FLAGS, MAT_SILHOUETTE) {
            // Seen from behind, a convex surface is a concave one.
            // The mesh's curvature along T and B in world units (see VertexOut::extra).
            let curvature = in.extra.xy;
            let k = select(curvature, -curvature, back);
            let c = parallax_curved(uv0, v_tangent, g, silhouette_bend(k, world_per_uv, draw_fs.height_scale), SPEC_PARALLAX);
            if c.exits {
                discard;
            }
            p = ParallaxResult(c.uv, c.depth, c.steps);
            ray_depth = c.ray_depth;
        } else {
            p = parallax_uv(uv0, v_tangent, g);
            ray_depth = p.depth;
        }
        let outside = any(p.uv < vec2<f32>(0.0)) || any(p.uv > vec2<f32>(1.0));
        if has_flag(SPEC_MATERIAL_FLAGS, MAT_EDGE_CLAMP) && outside {
            discard;
        }
    }
    let uv = p.uv;

    var n_tangent = vec3<f32>(0.0, 0.0, 1.0);
    var shininess = draw_fs.shininess;
    var specular_scale = 1.0;
    if SPEC_NORMAL_MAP {
        let texel = sample_material(normal_map, uv, g);
        let strength = select(draw_fs.normal_strength, 1.0, has_flag(SPEC_MATERIAL_FLAGS, MAT_UNIT_NORMAL_STRENGTH));
        n_tangent = decode_normal(texel, SPEC_MATERIAL_FLAGS, strength);
        if has_flag(SPEC_MATERIAL_FLAGS, MAT_MIRROR_U | MAT_MIRROR_V) {
            n_tangent = mirrored_normal(n_tangent, uv, SPEC_MATERIAL_FLAGS);
        }
        if has_flag(SPEC_MATERIAL_FLAGS, MAT_SPECULAR_AA) {
            // The filtered texel's length is the spread of the normals under the pixel.
            shininess = toksvig_shininess(draw_fs.shininess, normal_length(texel, SPEC_MATERIAL_FLAGS));
            specular_scale = toksvig_scale(draw_fs.shininess, shininess);
        }
    }
    let base = sample_material(albedo_map, uv, g);
    let coverage = base.a * draw.albedo.a * vertex_alpha(in);
    if has_flag(SPEC_MATERIAL_FLAGS, MAT_ALPHA_MASK) && alpha_masked(coverage, draw.alpha_cutoff) {
        discard;
    }
    var albedo = base.rgb;
    if !has_flag(SPEC_MATERIAL_FLAGS, MAT_WHITE_ALBEDO) {
        albedo *= draw.albedo.rgb;
    }
    if has_flag(SPEC_MATERIAL_FLAGS, MAT_VERTEX_COLORS) {
        albedo *= in.extra.rgb;
    }
    var specular = vec3<f32>(draw_fs.specular_strength);
    if has_flag(SPEC_MATERIAL_FLAGS, MAT_TINTED_SPECULAR) {
        specular = specular_colour(albedo, draw_fs.specular_strength, draw.specular_from_albedo);
    }
    let surface = BlinnPhongInputs(albedo, specular * specular_scale, shininess, SPEC_LIGHTING_MODEL);

    var occlusion = 1.0;
    if SPEC_OCCLUSION_MAP {
        occlusion = occlusion_factor(sample_material(occlusion_map, uv, g).r, draw.occlusion_strength);
    }
    var color = ambient_term(albedo, draw_fs.ambient, occlusion);
    // Without a normal map the frame's N is the normal, already unit: normalising it again is
    // a reciprocal square root per fragment for nothing.
    var n_world = tbn[2];
    if SPEC_NORMAL_MAP {
        n_world = normalize(tbn * n_tangent);
    }
    // The point the parallax ray hit (the polygon's own point without parallax): shadow maps
    // are looked up there, and fs_depth_offset writes its depth.
    let along = ray_depth * draw_fs.height_scale * world_per_uv / max(v_tangent.z, 1e-3);
    let hit_world = in.world_pos - v_world * along;
    let at = ShadePoint(in, n_world, n_tangent, v_world, v_tangent, world_to_tangent, tbn[2], uv, p.depth, g, surface, back, hit_world);
    var shadow_debug = vec3<f32>(1.0);
    // One call per slot with a constant index, not a loop: Mesa's GLSL compiler leaves naga's
    // loop form rolled once the shader can discard (every parallax material with clamped
    // edges), and a rolled loop fetches each light's uniforms per lane at a computed offset
    // and keeps every light kind's branches. Unrolled, each slot folds to its own light.
    if SPEC_LIGHTS > 0u { color += light_contribution(0u, at, &shadow_debug); }
    if SPEC_LIGHTS > 1u { color += light_contribution(1u, at, &shadow_debug); }
    if SPEC_LIGHTS > 2u { color += light_contribution(2u, at, &shadow_debug); }
    if SPEC_LIGHTS > 3u { color += light_contribution(3u, at, &shadow_debug); }
    if SPEC_LIGHTS > 4u { color += light_contribution(4u, at, &shadow_debug); }
    if SPEC_LIGHTS > 5u { color += light_contribution(5u, at, &shadow_debug); }
    if SPEC_LIGHTS > 6u { color += light_contribution(6u, at, &shadow_debug); }
    if SPEC_LIGHTS > 7u { color += light_contribution(7u, at, &shadow_debug); }
    var emission = vec3<f32>(0.0);
    if SPEC_EMISSIVE {
        emission = draw.emissive * sample_material(emissive_map, uv, g).rgb;
    }
    color += emission;
    if has_flag(SPEC_MATERIAL_FLAGS, MAT_UNLIT) {
        // No light reaches it: the lighting above is then dead code, which the compiler drops.
        color = albedo + emission;
    }

    switch SPEC_DEBUG {
        case DEBUG_NORMALS: { color = debug_color(n_world); }
        case DEBUG_TANGENTS: { color = debug_color(tbn[0]); }
        case DEBUG_BITANGENTS: { color = debug_color(tbn[1]); }
        case DEBUG_HANDEDNESS: {
            color = select(vec3<f32>(0.9, 0.1, 0.1), vec3<f32>(0.1, 0.8, 0.2), in.world_tangent.w >= 0.0);
        }
        case DEBUG_UV: { color = vec3<f32>(fract(uv), 0.0); }
        case DEBUG_TBN: {
            // Orthonormality error of the interpolated frame, ×4: black is a clean frame.
            let t = normalize(in.world_tangent.xyz);
            let n = normalize(in.world_normal);
            color = 4.0 * abs(vec3<f32>(dot(t, n), 1.0 - length(in.world_tangent.xyz), 1.0 - length(in.world_normal)));
        }
        case DEBUG_PARALLAX_OFFSET: { color = vec3<f32>(0.5 + 10.0 * (uv - uv0), 0.5); }
        case DEBUG_PARALLAX_LAYERS: {
            let t = clamp(p.steps / max(draw_fs.max_layers, 1.0), 0.0, 1.0);
            color = clamp(vec3<f32>(1.5 - abs(4.0 * t - 3.0), 1.5 - abs(4.0 * t - 2.0), 1.5 - abs(4.0 * t - 1.0)), vec3<f32>(0.0), vec3<f32>(1.0));
        }
        case DEBUG_SHADOW_MAP: { color = shadow_debug; }
        default: {}
    }
    var stored = output_transfer(color);
    if SPEC_DEBUG != DEBUG_NONE {
        // False colours mean their raw values: store them as computed, whatever the target.
        stored = select(color, srgb_to_linear(color), has_flag(SPEC_FRAME_FLAGS, FRAME_TARGET_SRGB));
    }

    // The pipeline blends a see-through material's colour over what is behind by this alpha;
    // every other pipeline ignores it.
    var alpha = 1.0;
    if has_flag(SPEC_MATERIAL_FLAGS, MAT_ALPHA_BLEND) {
        alpha = coverage;
    }
    return Shaded(vec4<f32>(stored, alpha), hit_world);
}

@fragment
fn fs_main(in: VertexOut, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    return shade(in, front).color;
}

struct DepthOut {
    @location(0) color: vec4<f32>,
    @builtin(frag_depth) depth: f32,
}

// Writes the depth of the displaced point so parallax relief intersects other geometry where
// the relief is, not where the flat polygon is. Costs early depth testing for these draws.
@fragment
fn fs_depth_offset(in: VertexOut, @builtin(front_facing) front: bool) -> DepthOut {
    return depth_out(shade(in, front));
}

fn depth_out(s: Shaded) -> DepthOut {
    let clip = frame.view_proj * vec4<f32>(s.hit_world, 1.0);
    return DepthOut(s.color, clamp(clip.z / clip.w, 0.0, 1.0));
}

// A curved silhouette's stages: the mesh's per-vertex curvature (a second vertex buffer, bound
// only for these pipelines) reaches the fragment in `extra`.
@vertex
fn vs_curved(v: VertexIn, @location(4) curvature: vec2<f32>) -> VertexOut {
    var o = vertex(v);
    // The lengths the model matrix gives unit T, B and N (N's through the inverse transpose).
    let n = normalize(v.normal);
    let t = normalize(v.tangent.xyz);
    let b = bitangent(n, vec4<f32>(t, select(-1.0, 1.0, v.tangent.w >= 0.0)));
    let along_t = length((draw.model * vec4<f32>(t, 0.0)).xyz);
    let along_b = length((draw.model * vec4<f32>(b, 0.0)).xyz);
    let along_n = 1.0 / max(length(draw.normal_matrix * n), 1e-12);
    o.extra = vec4<f32>(world_curvature(curvature, along_t, along_b, along_n), 0.0, 0.0);
    return o;
}

// Always writes the hit's depth: the clipped relief meets other geometry where it is.
@fragment
fn fs_curved(in: VertexOut, @builtin(front_facing) front: bool) -> DepthOut {
    return depth_out(shade(in, front));
}

// The vertex colour's opacity, which multiplies the material's: 1 without vertex colours (a
// curved silhouette's `extra` holds curvature).
fn vertex_alpha(in: VertexOut) -> f32 {
    return select(1.0, in.extra.a, has_flag(SPEC_MATERIAL_FLAGS, MAT_VERTEX_COLORS));
}

// A mesh with vertex colours: they come in a second vertex buffer, bound only for these
// pipelines, and multiply the albedo and its opacity (glTF's COLOR_0).
@vertex
fn vs_colored(v: VertexIn, @location(5) color: vec4<f32>) -> VertexOut {
    var o = vertex(v);
    o.extra = color;
    return o;
}
