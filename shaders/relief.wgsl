// Relief (the `impasto` effect, src/render/passes/relief.rs): lights the paint's relief once a
// pixel. The paint pass painted into this pass's own canvas and wrote each stroke's height (its
// brush mask, scaled to the stroke's size) into the height target, blended as its colour is;
// this pass turns the height's screen gradient into a normal and writes the painting to the
// frame's target multiplied by how that normal faces the scene's light against how the flat one
// does, in proportion to how much paint covers the pixel (the painting's alpha): exactly 1 where
// the paint is flat or absent.

@group(0) @binding(0) var<uniform> frame: FrameUniforms;
@group(0) @binding(1) var height: texture_2d<f32>;
@group(0) @binding(2) var height_sampler: sampler;
@group(0) @binding(3) var painted: texture_2d<f32>;

struct ReliefOut {
    @builtin(position) clip: vec4<f32>,
}

@vertex
fn relief_vs(@builtin(vertex_index) i: u32) -> ReliefOut {
    var out: ReliefOut;
    out.clip = fullscreen_triangle(i);
    return out;
}

@fragment
fn relief_fs(in: ReliefOut) -> @location(0) vec4<f32> {
    let p = floor(in.clip.xy);
    let c = textureLoad(painted, vec2<u32>(p), 0);
    // The painting's alpha is the strokes' cover (paint's canvas starts transparent and the
    // underpainting leaves its alpha alone); the frame's target is opaque, as without impasto.
    let covered = c.a;
    // Central differences, y up (view space: x right, y up, z to the viewer), from two
    // gathers of 2x2 texels (w top left, z top right, x bottom left, y bottom right; clamped at
    // the image's edge): the pixel's upper left block holds its left and upper neighbours, its
    // lower right block its right and lower ones.
    let size = vec2<f32>(textureDimensions(height));
    let ul = textureGather(0, height, height_sampler, p / size);
    let lr = textureGather(0, height, height_sampler, (p + 1.0) / size);
    let slope = 0.5 * vec2<f32>(lr.z - ul.x, ul.z - lr.x) * frame.paint.y;
    let n = normalize(vec3<f32>(-slope, 1.0));
    let l = frame.light_dir.xyz;
    let lit = (0.5 + 0.5 * dot(n, l)) / max(0.5 + 0.5 * l.z, 0.05);
    let factor = mix(1.0, clamp(lit, 0.5, 1.5), covered);
    return vec4<f32>(clamp(c.rgb * factor, vec3<f32>(0.0), vec3<f32>(1.0)), 1.0);
}
