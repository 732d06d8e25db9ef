// The shadow pass's fragment stages, for the draws whose shadow is not their polygon's: the
// vertex stage is mesh.wgsl's `vs_main`, and most draws need no fragment stage at all.

// The shadow pass of a depth-offset material: the light sees the relief, not the polygon.
// The layer's light is slot 0 of the pass's frame (its kind read from the uniform, so one
// pipeline serves every light); the height field is marched along the ray from the light as
// the main pass marches the camera's, and the hit's depth is written, so the relief's
// displaced outline casts the shadow. Where the light sees the polygon from behind there is
// no relief to march: the polygon's own depth.
@fragment
fn fs_shadow_depth_offset(in: VertexOut) -> @builtin(frag_depth) f32 {
    begin_fragment(in);
    let light = frame.lights[0];
    let towards = light_vector(light, in.world_pos).xyz;
    let g = uv_grad(dpdx(in.uv), dpdy(in.uv));
    let v_tangent = transpose(tangent_frame(in.world_normal, in.world_tangent)) * towards;
    let p = parallax_uv(in.uv, v_tangent, g);
    let outside = any(p.uv < vec2<f32>(0.0)) || any(p.uv > vec2<f32>(1.0));
    let facing = v_tangent.z > 0.0;
    if has_flag(SPEC_MATERIAL_FLAGS, MAT_EDGE_CLAMP) && outside && facing {
        discard;
    }
    shadow_mask(select(in.uv, p.uv, facing), vertex_alpha(in));
    let world_per_uv = length(dpdx(in.world_pos)) / max(length(g.dx), 1e-8);
    let along = p.depth * draw_fs.height_scale * world_per_uv / max(v_tangent.z, 1e-3);
    let hit = select(in.world_pos, in.world_pos - towards * along, facing);
    let clip = frame.view_proj * vec4<f32>(hit, 1.0);
    return clamp(clip.z / clip.w, 0.0, 1.0);
}

// The shadow pass of a cut-out or a see-through material without a depth offset: where the
// camera sees through it, so does the light (a see-through one is cut at its cutoff, which
// DrawUniform::new makes one half when the material has none).
@fragment
fn fs_shadow_mask(in: VertexOut) {
    shadow_mask(in.uv, vertex_alpha(in));
}

fn shadow_mask(uv: vec2<f32>, vertex_alpha: f32) {
    if has_flag(SPEC_MATERIAL_FLAGS, MAT_ALPHA_MASK | MAT_ALPHA_BLEND) {
        let a = textureSample(albedo_map, material_sampler, uv).a;
        if alpha_masked(a * draw.albedo.a * vertex_alpha, draw.alpha_cutoff) {
            discard;
        }
    }
}
