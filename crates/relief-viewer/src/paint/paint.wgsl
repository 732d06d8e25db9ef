// egui's shapes: positions in points, premultiplied sRGB-encoded colours, one texture per draw.
//
// Deliberately minimal. On Mesa's software rasterisers every instruction of a fragment shader
// runs for every covered pixel, branches a uniform would skip included; egui's own shader
// carries a texel-exact filtering path (integer modulo, four loads) behind a uniform, and on
// llvmpipe that made an empty 1280×720 window cost more than the 3D view.

struct Screen {
    // Window size in points.
    size: vec2<f32>,
}

@group(0) @binding(0) var<uniform> screen: Screen;
@group(1) @binding(0) var shape_texture: texture_2d<f32>;
@group(1) @binding(1) var shape_sampler: sampler;

struct VertexOutput {
    @builtin(position) position: vec4<f32>,
    @location(0) uv: vec2<f32>,
    // Premultiplied, sRGB-encoded (egui's `Color32`), unpacked by the vertex fetch.
    @location(1) color: vec4<f32>,
}

@vertex
fn vs_main(
    @location(0) pos: vec2<f32>,
    @location(1) uv: vec2<f32>,
    @location(2) color: vec4<f32>,
) -> VertexOutput {
    var out: VertexOutput;
    out.position = vec4<f32>(2.0 * pos.x / screen.size.x - 1.0, 1.0 - 2.0 * pos.y / screen.size.y, 0.0, 1.0);
    out.uv = uv;
    out.color = color;
    return out;
}

// Into a plain UNORM target: egui's colours and textures are already encoded.
@fragment
fn fs_encoded(in: VertexOutput) -> @location(0) vec4<f32> {
    return in.color * textureSample(shape_texture, shape_sampler, in.uv);
}

// Into an sRGB target, which encodes on store: decode what egui blended in encoded space.
@fragment
fn fs_linear(in: VertexOutput) -> @location(0) vec4<f32> {
    let c = in.color * textureSample(shape_texture, shape_sampler, in.uv);
    let low = c.rgb / 12.92;
    let high = pow((c.rgb + 0.055) / 1.055, vec3<f32>(2.4));
    return vec4<f32>(select(high, low, c.rgb < vec3<f32>(0.04045)), c.a);
}
