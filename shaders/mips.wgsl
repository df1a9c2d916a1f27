// Colour mips (a layered frame only, src/render/passes/mips.rs): level k+1 of the G-buffer
// colour from level k, each texel the coverage-weighted mean colour of the 2x2 block above it
// (texels past an odd edge left out) and its mean coverage. The weights keep a silhouette's
// mip the object's own colour, so a finer layer's detail test does not fire on the background.
// CPU twin: src/cpu/mips.rs.

@group(0) @binding(0) var source: texture_2d<f32>;

struct MipOut {
    @builtin(position) clip: vec4<f32>,
}

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> MipOut {
    var out: MipOut;
    out.clip = fullscreen_triangle(i);
    return out;
}

@fragment
fn fs_main(in: MipOut) -> @location(0) vec4<f32> {
    let size = vec2<u32>(textureDimensions(source, 0));
    let base = vec2<u32>(in.clip.xy) * 2u;
    var sum = vec3<f32>(0.0);
    var coverage = 0.0;
    var n = 0.0;
    for (var k = 0u; k < 4u; k = k + 1u) {
        let t = base + vec2<u32>(k & 1u, k >> 1u);
        if (all(t < size)) {
            let texel = textureLoad(source, t, 0);
            sum = sum + texel.rgb * texel.a;
            coverage = coverage + texel.a;
            n = n + 1.0;
        }
    }
    var rgb = vec3<f32>(0.0);
    if (coverage > 0.0) {
        rgb = sum / coverage;
    }
    return vec4<f32>(rgb, coverage / max(n, 1.0));
}
