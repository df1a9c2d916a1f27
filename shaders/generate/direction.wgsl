// Generate's direction read from the G-buffer's direction attachment (DIRECTION_TEXTURE):
// nearest, bilinear (SAMPLE_BILINEAR) or the structure tensor over a disc (SAMPLE_TENSOR).

// The doubled-angle direction at the sample, read as the variant says.
fn sample_direction(s: Sample) -> vec2<f32> {
#if SAMPLE_BILINEAR
    // Bilinear over the four texels around the position, covered texels only, renormalised.
    // The texel under the centre is covered and weighs at least 1/4, so the sum is positive.
    var sum = vec2<f32>(0.0);
    var weight = 0.0;
    for (var k = 0u; k < 4u; k = k + 1u) {
        let tap = bilinear_tap(s, k);
        if (tap.covered) {
            sum = sum + tap.weight * textureLoad(direction_tex, tap.texel, 0).xy;
            weight = weight + tap.weight;
        }
    }
    return sum / weight;
#elif SAMPLE_TENSOR
    // The mean doubled-angle vector over a disc: its angle is the dominant orientation of the
    // structure tensor of the field, its length the coherence times the confidence.
    let r = i32(params.tensor_radius);
    let c = vec2<i32>(s.px);
    var sum = vec2<f32>(0.0);
    var n = 0.0;
    for (var dy = -r; dy <= r; dy = dy + 1) {
        for (var dx = -r; dx <= r; dx = dx + 1) {
            let t = c + vec2<i32>(dx, dy);
            if (dx * dx + dy * dy <= r * r && covered_at(t, s.object)) {
                sum = sum + textureLoad(direction_tex, vec2<u32>(t), 0).xy;
                n = n + 1.0;
            }
        }
    }
    return sum / n;
#else
    return textureLoad(direction_tex, s.px, 0).xy;
#endif
}
