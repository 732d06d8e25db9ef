// Tangent frames and normal maps. CPU twins: relief_core::tangents (orthonormalize, bitangent)
// and relief_core::shading (decode_normal, mirrored_normal; normal_length and toksvig_shininess
// in specular_aa).

// Gram-Schmidt: removes from T its component along N, so that T, B, N are orthonormal even
// after interpolation or a shear from the model matrix.
fn orthonormalize(t: vec3<f32>, n: vec3<f32>) -> vec3<f32> {
    let o = t - dot(t, n) * n;
    let len2 = dot(o, o);
    if len2 < 1e-12 {
        // T parallel to N (a degenerate frame): any perpendicular keeps the map usable.
        let a = select(vec3<f32>(1.0, 0.0, 0.0), vec3<f32>(0.0, 1.0, 0.0), abs(n.x) > 0.9);
        return normalize(cross(n, cross(a, n)));
    }
    return o * inverseSqrt(len2);
}

// B = w · cross(N, T): derived, not stored, so mirrored UVs (w = −1) flip it.
fn bitangent(n: vec3<f32>, t: vec4<f32>) -> vec3<f32> {
    return t.w * cross(n, t.xyz);
}

// The tangent of the material's texture space, for maps sampled at uv' = A·uv + offset (A the UV
// transform's 2×2 linear part): a normal map's +x runs along dP/du', not along the mesh's
// dP/du. With T = dP/du and B = dP/dv = w·cross(N, T), dP/du' = T·(A⁻¹)₀₀ + B·(A⁻¹)₁₀, the
// first column of A⁻¹ = (a₁₁, −a₁₀)/det A. It keeps the length of the mesh's tangent (which
// carries the model's scale, as before), so the identity returns the tangent unchanged. A
// mirror (det A < 0) flips the handedness; a singular transform or a zero tangent is kept.
fn uv_tangent(n: vec3<f32>, t: vec4<f32>, a: mat2x2<f32>) -> vec4<f32> {
    // Selects, not early returns: the transform is a uniform, and lavapipe keeps memory per
    // frame for every branch a uniform steers.
    let det = determinant(a);
    let s = select(-1.0, 1.0, det >= 0.0);
    let b = t.w * cross(normalize(n), t.xyz);
    let d = s * (a[1].y * t.xyz - a[0].y * b);
    let len2 = dot(d, d);
    let turned = vec4<f32>(d * (length(t.xyz) * inverseSqrt(max(len2, 1e-30))), s * t.w);
    return select(turned, t, abs(det) < 1e-12 || len2 < 1e-24);
}

// A normal-map texel to a unit tangent-space normal: [0,1] → [−1,1], convention, encoding,
// strength.
fn decode_normal(texel: vec4<f32>, flags: u32, strength: f32) -> vec3<f32> {
    var xy = texel.xy * 2.0 - 1.0;
    if has_flag(flags, MAT_NORMAL_DIRECTX) {
        xy.y = -xy.y;
    }
    var z = texel.z * 2.0 - 1.0;
    if has_flag(flags, MAT_NORMAL_XY) {
        z = sqrt(max(1.0 - dot(xy, xy), 0.0));
    }
    let n = vec3<f32>(xy * strength, z);
    let len2 = dot(n, n);
    return select(vec3<f32>(0.0, 0.0, 1.0), n * inverseSqrt(len2), len2 > 1e-12);
}

// A map sampled with mirrored repeat shows every other copy reflected, whose slopes run the
// other way: the normal's x (y) turns over where floor(u) (floor(v)) is odd. A parallax march
// needs nothing of the kind: a reflected height field is still a height field.
fn mirrored_normal(n: vec3<f32>, uv: vec2<f32>, flags: u32) -> vec3<f32> {
    let odd = fract(uv * 0.5) >= vec2<f32>(0.5);
    let mirror = vec2<bool>(has_flag(flags, MAT_MIRROR_U), has_flag(flags, MAT_MIRROR_V));
    return vec3<f32>(select(n.xy, -n.xy, odd & mirror), n.z);
}

// Toksvig's |Na|: the length of the fetched texel's vector before strength, rounding allowance
// taken off, in [0, 1]. Normal-map mips keep their averages unnormalised, so a short vector says
// the texels under the pixel disagree. Two-channel maps reconstruct a unit z: always 1.
fn normal_length(texel: vec4<f32>, flags: u32) -> f32 {
    let xy = texel.xy * 2.0 - 1.0;
    var len = length(vec3<f32>(xy, texel.z * 2.0 - 1.0));
    if has_flag(flags, MAT_NORMAL_XY) {
        len = max(length(xy), 1.0);
    }
    return clamp(len / (1.0 - LENGTH_ALLOWANCE), 0.0, 1.0);
}

// Toksvig (2005): the exponent of a lobe widened by the normals' spread.
fn toksvig_shininess(shininess: f32, len: f32) -> f32 {
    let l = clamp(len, 0.0, 1.0);
    return l / max(l + shininess * (1.0 - l), 1e-6) * shininess;
}

// Scales the specular term so the widened lobe reflects the energy the sharp one did.
fn toksvig_scale(shininess: f32, widened: f32) -> f32 {
    return (2.0 + widened) / max(2.0 + shininess, 1e-6);
}
