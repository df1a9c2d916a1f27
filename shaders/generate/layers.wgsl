// Generate's coarse-to-fine layers (LAYERS): a finer layer keeps a candidate only where the
// colour mips at its scale and the coarser layer's differ.

@group(0) @binding(15) var<uniform> layer: LayerParams;

// The colour of mip `level` at the centre of pixel `px`: the bilinear mean of the four texels
// around it, weighted by their coverage too (a silhouette's background texels left out), so a
// linear ramp of shading reads the same at every level.
fn color_between(px: vec2<u32>, level: u32) -> vec3<f32> {
    let size = vec2<i32>(textureDimensions(color_tex, i32(level)));
    let at = (vec2<f32>(px) + 0.5) / f32(1u << level) - 0.5;
    let base = vec2<i32>(floor(at));
    let f = at - floor(at);
    var sum = vec3<f32>(0.0);
    var weight = 0.0;
    for (var k = 0; k < 4; k = k + 1) {
        let o = vec2<i32>(k & 1, k >> 1u);
        let t = base + o;
        if (any(t < vec2<i32>(0)) || any(t >= size)) {
            continue;
        }
        let texel = textureLoad(color_tex, t, i32(level));
        let w = mix(1.0 - f.x, f.x, f32(o.x)) * mix(1.0 - f.y, f.y, f32(o.y)) * texel.a;
        sum = sum + texel.rgb * w;
        weight = weight + w;
    }
    return sum / max(weight, 1e-6);
}

// Whether a finer layer's cell has detail: the colour at its stroke scale (mip fine_level)
// and at the coarser layer's (coarse_level), both interpolated at the sample's pixel, differ
// by at least the threshold in some channel: a band-pass of the image, zero on flat colour and
// on smooth shading, wide as the coarser strokes reach across an edge, wherever the edge falls
// against the texels. A threshold of 0 keeps every cell; the coarsest layer covers the object
// without a test.
fn detailed(s: Sample) -> bool {
#if OBJECT_LAYERS
    // An object of fewer layers keeps to the coarsest ones.
    if (layer.index >= style_of(s.object).layers) {
        return false;
    }
#endif
    if (layer.index == 0u) {
        return true;
    }
    let d = abs(color_between(s.px, layer.fine_level) - color_between(s.px, layer.coarse_level));
    return max(d.r, max(d.g, d.b)) >= layer.threshold;
}
