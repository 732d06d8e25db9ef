// The surface shader: Blinn-Phong/Phong lighting with optional normal and parallax mapping, in
// either of the course's two tangent-space strategies.

const DEBUG_NONE: u32 = 0u;
const DEBUG_NORMALS: u32 = 1u;
const DEBUG_TANGENTS: u32 = 2u;
const DEBUG_BITANGENTS: u32 = 3u;
const DEBUG_HANDEDNESS: u32 = 4u;
const DEBUG_UV: u32 = 5u;
const DEBUG_TBN: u32 = 6u;
const DEBUG_PARALLAX_OFFSET: u32 = 7u;
const DEBUG_PARALLAX_LAYERS: u32 = 8u;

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
    // Tangent-space strategy only: positions brought into tangent space per vertex.
    @location(4) t_frag: vec3<f32>,
    @location(5) t_view: vec3<f32>,
    // xyz: light position (w = 1) or direction towards the light (w = 0), in tangent space.
    @location(6) t_light0: vec4<f32>,
    @location(7) t_light1: vec4<f32>,
    @location(8) t_light2: vec4<f32>,
    @location(9) t_light3: vec4<f32>,
    @location(10) t_light4: vec4<f32>,
    @location(11) t_light5: vec4<f32>,
    @location(12) t_light6: vec4<f32>,
    @location(13) t_light7: vec4<f32>,
}

// World-space tangent frame of a vertex or fragment: columns T, B, N.
fn tangent_frame(n_in: vec3<f32>, t_in: vec4<f32>) -> mat3x3<f32> {
    let n = normalize(n_in);
    var t = normalize(t_in.xyz);
    if has_flag(frame.frame_flags, FRAME_GRAM_SCHMIDT) {
        t = orthonormalize(t, n);
    }
    let handedness = select(-1.0, 1.0, t_in.w >= 0.0);
    return mat3x3<f32>(t, bitangent(n, vec4<f32>(t, handedness)), n);
}

fn tangent_space_light(light: LightUniform, world_to_tangent: mat3x3<f32>) -> vec4<f32> {
    if light.kind == LIGHT_DIRECTIONAL {
        return vec4<f32>(world_to_tangent * -normalize(light.direction), 0.0);
    }
    return vec4<f32>(world_to_tangent * light.position, 1.0);
}

@vertex
fn vs_main(v: VertexIn) -> VertexOut {
    var out: VertexOut;
    let world = draw.model * vec4<f32>(v.position, 1.0);
    out.clip = frame.view_proj * world;
    out.world_pos = world.xyz;
    out.world_normal = draw.normal_matrix * v.normal;
    out.world_tangent = vec4<f32>((draw.model * vec4<f32>(v.tangent.xyz, 0.0)).xyz, v.tangent.w);
    out.uv = v.uv;
    if frame.tbn_mode == TBN_TANGENT {
        // The inverse of an orthonormal TBN is its transpose: one matrix per vertex instead of
        // a matrix-vector product per fragment.
        let to_tangent = transpose(tangent_frame(out.world_normal, out.world_tangent));
        out.t_frag = to_tangent * out.world_pos;
        out.t_view = to_tangent * frame.camera_position;
        let n = frame.light_count;
        if n > 0u { out.t_light0 = tangent_space_light(frame.lights[0], to_tangent); }
        if n > 1u { out.t_light1 = tangent_space_light(frame.lights[1], to_tangent); }
        if n > 2u { out.t_light2 = tangent_space_light(frame.lights[2], to_tangent); }
        if n > 3u { out.t_light3 = tangent_space_light(frame.lights[3], to_tangent); }
        if n > 4u { out.t_light4 = tangent_space_light(frame.lights[4], to_tangent); }
        if n > 5u { out.t_light5 = tangent_space_light(frame.lights[5], to_tangent); }
        if n > 6u { out.t_light6 = tangent_space_light(frame.lights[6], to_tangent); }
        if n > 7u { out.t_light7 = tangent_space_light(frame.lights[7], to_tangent); }
    }
    return out;
}

fn tangent_light(in: VertexOut, i: u32) -> vec4<f32> {
    switch i {
        case 0u: { return in.t_light0; }
        case 1u: { return in.t_light1; }
        case 2u: { return in.t_light2; }
        case 3u: { return in.t_light3; }
        case 4u: { return in.t_light4; }
        case 5u: { return in.t_light5; }
        case 6u: { return in.t_light6; }
        default: { return in.t_light7; }
    }
}

fn debug_color(v: vec3<f32>) -> vec3<f32> {
    return v * 0.5 + 0.5;
}

@fragment
fn fs_main(in: VertexOut, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    let uv = (draw.uv_transform * vec3<f32>(in.uv, 1.0)).xy;
    let back = !front && has_flag(draw.material_flags, MAT_DOUBLE_SIDED);
    var tbn = tangent_frame(in.world_normal, in.world_tangent);
    if back {
        tbn = mat3x3<f32>(tbn[0], -tbn[1], -tbn[2]);
    }

    var n_tangent = vec3<f32>(0.0, 0.0, 1.0);
    if has_flag(draw.material_flags, MAT_NORMAL_MAP) {
        n_tangent = decode_normal(textureSample(normal_map, material_sampler, uv), draw.material_flags, draw.normal_strength);
    }
    let albedo = draw.albedo.rgb * textureSample(albedo_map, material_sampler, uv).rgb;

    var color = draw.ambient * albedo;
    if frame.tbn_mode == TBN_TANGENT {
        // Everything already in tangent space; the frame's mirror for back faces flips y and z.
        var n = n_tangent;
        if back {
            n = vec3<f32>(n.x, -n.y, -n.z);
        }
        let v = normalize(in.t_view - in.t_frag);
        for (var i = 0u; i < frame.light_count; i++) {
            let tl = tangent_light(in, i);
            let l = select(normalize(tl.xyz), normalize(tl.xyz - in.t_frag), tl.w > 0.5);
            let light = frame.lights[i];
            color += shade_light(n, l, v, albedo, light, light_falloff(light, in.world_pos));
        }
    } else {
        let n = normalize(tbn * n_tangent);
        let v = normalize(frame.camera_position - in.world_pos);
        for (var i = 0u; i < frame.light_count; i++) {
            let light = frame.lights[i];
            let l = light_vector(light, in.world_pos).xyz;
            color += shade_light(n, l, v, albedo, light, light_falloff(light, in.world_pos));
        }
    }

    switch frame.debug_view {
        case DEBUG_NORMALS: { color = debug_color(normalize(tbn * n_tangent)); }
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
        default: {}
    }
    return vec4<f32>(output_transfer(color), 1.0);
}
