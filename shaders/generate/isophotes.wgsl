// Generate's direction from the picture itself (DIRECTION_IMAGE): the isophotes of the
// G-buffer colour's luminance.

fn luminance(p: vec2<i32>) -> f32 {
    let size = vec2<i32>(i32(params.width), i32(params.height));
    let q = clamp(p, vec2<i32>(0), size - vec2<i32>(1));
    return dot(textureLoad(color_tex, vec2<u32>(q), 0).rgb, vec3<f32>(0.2126, 0.7152, 0.0722));
}

// Below this mean squared luminance gradient (a quarter of an 8-bit step per pixel, squared)
// the image gives no direction.
const MIN_GRADIENT_SQ: f32 = 1e-6;

// The isophote direction as a doubled-angle vector scaled by its coherence: the luminance
// gradient's tensor (central differences, y up), averaged over covered texels of a disc of
// tensor_radius (SAMPLE_TENSOR) or taken at the centre, turned by 90 degrees.
fn image_direction(s: Sample) -> vec2<f32> {
#if SAMPLE_TENSOR
    let r = i32(params.tensor_radius);
#else
    let r = 0;
#endif
    let c = vec2<i32>(s.px);
    var j = vec3<f32>(0.0);
    var n = 0.0;
    for (var dy = -r; dy <= r; dy = dy + 1) {
        for (var dx = -r; dx <= r; dx = dx + 1) {
            let t = c + vec2<i32>(dx, dy);
            if (dx * dx + dy * dy <= r * r && covered_at(t, s.object)) {
                let gx = 0.5 * (luminance(t + vec2<i32>(1, 0)) - luminance(t - vec2<i32>(1, 0)));
                let gy = 0.5 * (luminance(t - vec2<i32>(0, 1)) - luminance(t + vec2<i32>(0, 1)));
                j = j + vec3<f32>(gx * gx, gy * gy, gx * gy);
                n = n + 1.0;
            }
        }
    }
    let trace = j.x + j.y;
    if (!(trace > MIN_GRADIENT_SQ * n)) {
        return vec2<f32>(0.0);
    }
    return -vec2<f32>(j.x - j.y, 2.0 * j.z) / trace;
}
