//! CPU twin of Generate (`shaders/generate/`), every variant: the `#if` blocks of the shader are the
//! `if variant...` branches here.

use super::GBufferImages;
use super::hash::{pcg, signed_float, unit_float};
use crate::frame::types::{LayerParams, ObjectStyle, Stroke, StrokeParams, WORKGROUP_SIZE};
use crate::settings::effects::{DirectionRead, DirectionSampling, GenerateVariant};

/// `MAX_DIRECTION_SQ` of `shaders/generate/candidates.wgsl`.
pub const MAX_DIRECTION_SQ: f32 = 4.0;
/// `MIN_GRADIENT_SQ` of `shaders/generate/isophotes.wgsl`.
pub const MIN_GRADIENT_SQ: f32 = 1e-6;

/// The hash every random attribute of stroke `id` derives from (seeded).
pub fn stroke_hash(p: &StrokeParams, id: u32) -> u32 {
    pcg(id.wrapping_add(pcg(p.seed)))
}

/// `Sample` of the shader: the pixel under the centre and the centre.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// The pixel under the stroke centre.
    pub px: (u32, u32),
    /// The stroke centre in pixels, inside that pixel.
    pub pos: [f32; 2],
    /// The stroke's object ([`owner`]): only its texels are sampled.
    pub object: u32,
    /// The painted maps at a seed (`MAPS`): density, size, opacity and colour-variance
    /// scales; ones elsewhere.
    pub paint: [f32; 4],
}

/// Where candidate `id` samples the G-buffer: its cell's pixel, the jittered centre and the
/// object there.
pub fn sample_point(p: &StrokeParams, g: &GBufferImages, id: u32, h: u32) -> Sample {
    sample_point_in(p, g, (p.grid_w, p.cell), id, h)
}

/// [`sample_point`] on a grid of `grid_w` columns of `cell` pixels (a layer's).
pub fn sample_point_in(
    p: &StrokeParams,
    g: &GBufferImages,
    (grid_w, cell): (u32, u32),
    id: u32,
    h: u32,
) -> Sample {
    let origin = ((id % grid_w) * cell, (id / grid_w) * cell);
    let span = (cell.min(p.width - origin.0), cell.min(p.height - origin.1));
    let h1 = pcg(h);
    let h2 = pcg(h1);
    let fixed = ((h1 >> 16) * span.0, (h2 >> 16) * span.1);
    let px = (origin.0 + (fixed.0 >> 16), origin.1 + (fixed.1 >> 16));
    let frac = |f: u32| (f & 0xffff) as f32 * (1.0 / 65536.0);
    Sample {
        px,
        pos: [px.0 as f32 + frac(fixed.0), px.1 as f32 + frac(fixed.1)],
        object: owner(g, px),
        // The painted maps under the sample, where the G-buffer has them (`MAPS`, screen).
        paint: match g.painted.is_empty() {
            true => [1.0; 4],
            false => g.painted[g.index(px.0, px.1)],
        },
    }
}

/// `owner` of the shader: the object id at pixel `(x, y)` where the G-buffer has ids, else 1
/// where it is covered; 0 is the background.
pub fn owner(g: &GBufferImages, (x, y): (u32, u32)) -> u32 {
    let i = g.index(x, y);
    if g.object.is_empty() {
        (g.color[i][3] > 0.5) as u32
    } else {
        g.object[i]
    }
}

/// Whether pixel `(x, y)` shows `object`.
pub fn covered(g: &GBufferImages, px: (u32, u32), object: u32) -> bool {
    owner(g, px) == object
}

fn covered_at(g: &GBufferImages, (x, y): (i32, i32), object: u32) -> bool {
    x >= 0
        && y >= 0
        && x < g.width as i32
        && y < g.height as i32
        && covered(g, (x as u32, y as u32), object)
}

/// `style_of` of the shader: the object's entry of `styles` with object ids, else the frame's.
pub fn style_of(
    p: &StrokeParams,
    v: &GenerateVariant,
    styles: &[ObjectStyle],
    object: u32,
) -> ObjectStyle {
    if v.object_ids {
        styles[object as usize - 1]
    } else {
        p.style
    }
}

/// The linear view depth of depth-buffer value `d` (Generate's `linear_depth`).
pub fn linear_depth(p: &StrokeParams, d: f32) -> f32 {
    p.near * p.far / (p.far - d * (p.far - p.near))
}

/// WGSL `pack4x8unorm`.
pub fn pack4x8unorm(v: [f32; 4]) -> u32 {
    v.iter().enumerate().fold(0, |acc, (i, &c)| {
        acc | (((0.5 + 255.0 * c.clamp(0.0, 1.0)).floor() as u32) << (8 * i))
    })
}

fn add2(a: [f32; 2], b: [f32; 2]) -> [f32; 2] {
    [a[0] + b[0], a[1] + b[1]]
}

/// The disc of radius r in the shader's loop order: rows top to bottom, columns left to right.
fn disc(r: i32) -> impl Iterator<Item = (i32, i32)> {
    (-r..=r)
        .flat_map(move |dy| (-r..=r).map(move |dx| (dx, dy)))
        .filter(move |(dx, dy)| dx * dx + dy * dy <= r * r)
}

/// The bilinear mean of `texel` over the four texels around `s.pos`, covered texels only
/// (the bilinear paths of `sample_direction` and `bilinear_color` in the shader).
fn bilinear_covered<const N: usize>(
    g: &GBufferImages,
    s: &Sample,
    texel: impl Fn((i32, i32)) -> [f32; N],
) -> [f32; N] {
    let q = [s.pos[0] - 0.5, s.pos[1] - 0.5];
    let base = (q[0].floor() as i32, q[1].floor() as i32);
    let f = [q[0] - q[0].floor(), q[1] - q[1].floor()];
    let (mut sum, mut weight) = ([0.0f32; N], 0.0f32);
    for k in 0..4 {
        let o = (k & 1, k >> 1);
        let t = (base.0 + o.0, base.1 + o.1);
        if covered_at(g, t, s.object) {
            let wx = if o.0 == 1 { f[0] } else { 1.0 - f[0] };
            let wy = if o.1 == 1 { f[1] } else { 1.0 - f[1] };
            let w = wx * wy;
            let d = texel(t);
            for c in 0..N {
                sum[c] += w * d[c];
            }
            weight += w;
        }
    }
    sum.map(|x| x / weight)
}

/// `sample_direction` of the shader.
pub fn sample_direction(
    p: &StrokeParams,
    g: &GBufferImages,
    sampling: DirectionSampling,
    s: &Sample,
) -> [f32; 2] {
    let texel = |(x, y): (i32, i32)| g.direction[g.index(x as u32, y as u32)];
    let c = (s.px.0 as i32, s.px.1 as i32);
    match sampling {
        DirectionSampling::Nearest => texel(c),
        DirectionSampling::Bilinear => bilinear_covered(g, s, texel),
        DirectionSampling::Tensor => {
            let (mut sum, mut n) = ([0.0f32; 2], 0.0f32);
            for (dx, dy) in disc(p.tensor_radius as i32) {
                let t = (c.0 + dx, c.1 + dy);
                if covered_at(g, t, s.object) {
                    sum = add2(sum, texel(t));
                    n += 1.0;
                }
            }
            [sum[0] / n, sum[1] / n]
        }
    }
}

fn luminance(g: &GBufferImages, (x, y): (i32, i32)) -> f32 {
    let x = x.clamp(0, g.width as i32 - 1) as u32;
    let y = y.clamp(0, g.height as i32 - 1) as u32;
    let c = g.color[g.index(x, y)];
    c[0] * 0.2126 + c[1] * 0.7152 + c[2] * 0.0722
}

/// `image_direction` of the shader.
pub fn image_direction(p: &StrokeParams, g: &GBufferImages, tensor: bool, s: &Sample) -> [f32; 2] {
    let r = if tensor { p.tensor_radius as i32 } else { 0 };
    let c = (s.px.0 as i32, s.px.1 as i32);
    let (mut j, mut n) = ([0.0f32; 3], 0.0f32);
    for (dx, dy) in disc(r) {
        let t = (c.0 + dx, c.1 + dy);
        if covered_at(g, t, s.object) {
            let gx = 0.5 * (luminance(g, (t.0 + 1, t.1)) - luminance(g, (t.0 - 1, t.1)));
            let gy = 0.5 * (luminance(g, (t.0, t.1 - 1)) - luminance(g, (t.0, t.1 + 1)));
            j = [j[0] + gx * gx, j[1] + gy * gy, j[2] + gx * gy];
            n += 1.0;
        }
    }
    let trace = j[0] + j[1];
    if trace.is_nan() || trace <= MIN_GRADIENT_SQ * n {
        return [0.0, 0.0];
    }
    [-(j[0] - j[1]) / trace, -(2.0 * j[2]) / trace]
}

/// `footprint_color` of the shader.
pub fn footprint_color(
    p: &StrokeParams,
    g: &GBufferImages,
    s: &Sample,
    angle: f32,
    half_len: f32,
    half_wid: f32,
) -> [f32; 3] {
    let along = [angle.cos(), -angle.sin()];
    let across = [-along[1], along[0]];
    let centre = g.color[g.index(s.px.0, s.px.1)];
    let mut sum = [centre[0], centre[1], centre[2]];
    let mut n = 1.0f32;
    let k = p.color_samples;
    for i in 1..k {
        let u = (i as f32 - 0.5) / (k - 1) as f32 * 2.0 - 1.0;
        let v = ((i - 1) as f32 * 0.618034 + 0.5).fract() * 2.0 - 1.0;
        let q = [
            s.pos[0] + along[0] * (u * half_len) + across[0] * (v * half_wid),
            s.pos[1] + along[1] * (u * half_len) + across[1] * (v * half_wid),
        ];
        let t = (q[0].floor() as i32, q[1].floor() as i32);
        if covered_at(g, t, s.object) {
            let c = g.color[g.index(t.0 as u32, t.1 as u32)];
            sum = [sum[0] + c[0], sum[1] + c[1], sum[2] + c[2]];
            n += 1.0;
        }
    }
    sum.map(|c| c / n)
}

/// The stroke Generate `emit` writes for candidate `id` (loop for loop as in the WGSL).
pub fn make_stroke(
    p: &StrokeParams,
    v: &GenerateVariant,
    g: &GBufferImages,
    styles: &[ObjectStyle],
    id: u32,
    h: u32,
    s: &Sample,
) -> Stroke {
    let mut st = style_of(p, v, styles, s.object);
    if v.maps {
        st.length_px *= s.paint[1];
        st.color_var *= s.paint[3];
    }
    let h3 = pcg(pcg(pcg(h)));
    let h4 = pcg(h3);
    let h5 = pcg(h4);
    let i = g.index(s.px.0, s.px.1);

    let (z, scale) = if v.depth_scale {
        let z_raw = linear_depth(p, g.depth[i]);
        let mut z = p.far;
        if z_raw > 0.0 {
            z = z_raw.clamp(p.near, p.far);
        }
        let raw_scale = (p.depth_ref / z).powf(p.depth_gamma);
        let mut scale = p.scale_min;
        if raw_scale >= p.scale_min {
            scale = raw_scale.min(p.scale_max);
        }
        (z, scale)
    } else {
        (0.0, 1.0)
    };

    let mut angle = st.fallback_angle + st.angle_var * signed_float(h3);
    let doubled = match v.direction {
        DirectionRead::Fixed => None,
        DirectionRead::Texture(sampling) => Some(sample_direction(p, g, sampling, s)),
        DirectionRead::Image { tensor } => Some(image_direction(p, g, tensor, s)),
    };
    if let Some(d) = doubled {
        let conf_sq = d[0] * d[0] + d[1] * d[1];
        if conf_sq >= st.conf_min_sq && conf_sq <= MAX_DIRECTION_SQ {
            let conf = conf_sq.sqrt().min(1.0);
            angle = 0.5 * d[1].atan2(d[0]) + st.angle_var * signed_float(h3) * (1.0 - conf);
        }
    }

    let len = st.length_px * scale * (1.0 + st.size_var * signed_float(h4)).max(0.1);
    let wid = len * st.width_ratio * (1.0 + st.size_var * signed_float(h5)).max(0.1);

    let mut rgb = if v.color_footprint {
        footprint_color(p, g, s, angle, 0.5 * len, 0.5 * wid)
    } else if v.surface.is_some() {
        bilinear_covered(g, s, |(x, y)| {
            let c = g.color[g.index(x as u32, y as u32)];
            [c[0], c[1], c[2]]
        })
    } else {
        let c = g.color[i];
        [c[0], c[1], c[2]]
    };
    if v.color_jitter {
        let h6 = pcg(h5);
        let h7 = pcg(h6);
        let h8 = pcg(h7);
        let jitter = [signed_float(h6), signed_float(h7), signed_float(h8)];
        rgb = std::array::from_fn(|c| rgb[c] + jitter[c] * st.color_var);
    }
    let rgb = rgb.map(|c| c.clamp(0.0, 1.0));

    Stroke {
        center: s.pos,
        half_size: [0.5 * len, 0.5 * wid],
        angle,
        depth: z,
        color: pack4x8unorm([rgb[0], rgb[1], rgb[2], 1.0]),
        id,
    }
}

/// `density_draw` of the shader: the draw a grid cell's density test compares with its
/// style's density.
pub fn density_draw(p: &StrokeParams, id: u32) -> f32 {
    unit_float(pcg(stroke_hash(p, id) ^ 0x9e37_79b9))
}

/// The `DENSITY` test of `candidate`: whether covered cell `s` keeps its stroke, by its
/// style's density times (`MAPS`) the painted one under it (always without the variant).
pub fn dense_enough(
    p: &StrokeParams,
    v: &GenerateVariant,
    styles: &[ObjectStyle],
    id: u32,
    s: &Sample,
) -> bool {
    let density = style_of(p, v, styles, s.object).density;
    let density = if v.maps {
        density * s.paint[0]
    } else {
        density
    };
    !v.density || density_draw(p, id) < density
}

/// The `MAPS` step of the screen anchor's `emit`: the stroke's alpha times the painted
/// opacity under its sample (nothing without the variant).
pub fn apply_painted_opacity(v: &GenerateVariant, stroke: &mut Stroke, s: &Sample) {
    if v.maps {
        stroke.color = scale_alpha(stroke.color, s.paint[2]);
    }
}

/// The `OPACITY` step of `emit`: the stroke's alpha times its style's opacity (nothing
/// without the variant).
pub fn apply_opacity(
    p: &StrokeParams,
    v: &GenerateVariant,
    styles: &[ObjectStyle],
    stroke: &mut Stroke,
    object: u32,
) {
    if v.opacity {
        stroke.color = scale_alpha(stroke.color, style_of(p, v, styles, object).opacity);
    }
}

/// A packed colour with its alpha byte times `k` (0..1), rounded as WGSL's `round` is (ties
/// to even): the `OPACITY` and `MAPS` steps of `emit`.
pub fn scale_alpha(color: u32, k: f32) -> u32 {
    let alpha = ((color >> 24) as f32 * k).round_ties_even() as u32;
    (color & 0x00ff_ffff) | (alpha << 24)
}

/// 1 if Generate `count` keeps candidate `id`, else 0.
pub fn keep_flag(
    p: &StrokeParams,
    v: &GenerateVariant,
    g: &GBufferImages,
    styles: &[ObjectStyle],
    id: u32,
) -> u32 {
    if id >= p.candidates {
        return 0;
    }
    let s = sample_point(p, g, id, stroke_hash(p, id));
    (s.object != 0 && dense_enough(p, v, styles, id, &s)) as u32
}

/// The `count` entry point: kept cells per block.
pub fn count(
    p: &StrokeParams,
    v: &GenerateVariant,
    g: &GBufferImages,
    styles: &[ObjectStyle],
) -> Vec<u32> {
    (0..p.num_blocks)
        .map(|block| {
            (0..WORKGROUP_SIZE)
                .map(|lane| keep_flag(p, v, g, styles, block * WORKGROUP_SIZE + lane))
                .sum()
        })
        .collect()
}

/// The `emit` entry point: each kept cell's stroke at its block offset plus its lane prefix,
/// dropped past the capacity. `drawn` is the clamped count, the length of the result.
pub fn emit(
    p: &StrokeParams,
    v: &GenerateVariant,
    g: &GBufferImages,
    styles: &[ObjectStyle],
    block_offsets: &[u32],
    drawn: u32,
) -> Vec<Stroke> {
    let mut out = vec![Stroke::default(); drawn as usize];
    for block in 0..p.num_blocks {
        let mut local = 0;
        for lane in 0..WORKGROUP_SIZE {
            let id = block * WORKGROUP_SIZE + lane;
            if keep_flag(p, v, g, styles, id) == 1 {
                let index = block_offsets[block as usize] + local;
                if index < p.capacity {
                    let h = stroke_hash(p, id);
                    let s = sample_point(p, g, id, h);
                    let mut stroke = make_stroke(p, v, g, styles, id, h, &s);
                    apply_painted_opacity(v, &mut stroke, &s);
                    apply_opacity(p, v, styles, &mut stroke, s.object);
                    out[index as usize] = stroke;
                }
                local += 1;
            }
        }
    }
    out
}

/// `color_between` of the shader: mip `level`'s coverage-weighted bilinear colour at the
/// centre of pixel `px`.
pub fn color_between(g: &GBufferImages, px: (u32, u32), level: u32) -> [f32; 3] {
    let (w, h) = g.level_size(level);
    let scale = (1u32 << level) as f32;
    let at = [
        (px.0 as f32 + 0.5) / scale - 0.5,
        (px.1 as f32 + 0.5) / scale - 0.5,
    ];
    let base = [at[0].floor() as i64, at[1].floor() as i64];
    let f = [at[0] - at[0].floor(), at[1] - at[1].floor()];
    let mut sum = [0.0f32; 3];
    let mut weight = 0.0f32;
    for k in 0..4i64 {
        let o = [k & 1, k >> 1];
        let t = [base[0] + o[0], base[1] + o[1]];
        if t[0] < 0 || t[1] < 0 || t[0] >= w as i64 || t[1] >= h as i64 {
            continue;
        }
        let texel = g.texel_at_level((t[0] as u32, t[1] as u32), level);
        let wx = if o[0] == 1 { f[0] } else { 1.0 - f[0] };
        let wy = if o[1] == 1 { f[1] } else { 1.0 - f[1] };
        let wt = wx * wy * texel[3];
        for c in 0..3 {
            sum[c] += texel[c] * wt;
        }
        weight += wt;
    }
    sum.map(|c| c / weight.max(1e-6))
}

/// The `OBJECT_LAYERS` test of `detailed`: whether `s`'s object paints layer `layer` (always
/// without the variant).
pub fn within_layers(
    p: &StrokeParams,
    v: &GenerateVariant,
    styles: &[ObjectStyle],
    layer: &LayerParams,
    s: &Sample,
) -> bool {
    !v.object_layers || layer.index < style_of(p, v, styles, s.object).layers
}

/// `detailed` of the shader: whether a finer layer's cell has detail (the coarsest always):
/// the colours at its scale and the coarser layer's, both interpolated at the sample's pixel.
pub fn detailed(g: &GBufferImages, layer: &LayerParams, s: &Sample) -> bool {
    if layer.index == 0 {
        return true;
    }
    let fine = color_between(g, s.px, layer.fine_level);
    let coarse = color_between(g, s.px, layer.coarse_level);
    let d = (0..3)
        .map(|c| (fine[c] - coarse[c]).abs())
        .fold(0.0f32, f32::max);
    d >= layer.threshold
}

/// The frame's uniform and the objects' styles with every stroke length `scale` times as long:
/// a layer's, as the shader multiplies `length_px * layer.length_scale` (1 leaves them exact).
pub(crate) fn scaled(
    p: &StrokeParams,
    styles: &[ObjectStyle],
    scale: f32,
) -> (StrokeParams, Vec<ObjectStyle>) {
    let lp = StrokeParams {
        style: ObjectStyle {
            length_px: p.style.length_px * scale,
            ..p.style
        },
        ..*p
    };
    let ls = styles
        .iter()
        .map(|st| ObjectStyle {
            length_px: st.length_px * scale,
            ..*st
        })
        .collect();
    (lp, ls)
}

/// A layered frame (`LAYERS`): each layer's count, one Compact over all blocks, each layer's
/// emit; the instance buffer and the draw arguments.
pub fn layered_strokes(
    p: &StrokeParams,
    v: &GenerateVariant,
    g: &GBufferImages,
    styles: &[ObjectStyle],
    layers: &[LayerParams],
) -> (Vec<Stroke>, super::DrawArgs) {
    let candidate = |layer: &LayerParams, local: u32| -> Option<(u32, Sample)> {
        if local >= layer.candidates {
            return None;
        }
        let id = layer.id_base + local;
        let s = sample_point_in(p, g, (layer.grid_w, layer.cell), local, stroke_hash(p, id));
        (s.object != 0
            && within_layers(p, v, styles, layer, &s)
            && detailed(g, layer, &s)
            && dense_enough(p, v, styles, id, &s))
        .then_some((id, s))
    };
    let mut counts = vec![0u32; p.num_blocks.max(1) as usize];
    for layer in layers {
        for block in 0..layer.num_blocks {
            counts[(layer.block_base + block) as usize] = (0..WORKGROUP_SIZE)
                .filter(|lane| candidate(layer, block * WORKGROUP_SIZE + lane).is_some())
                .count() as u32;
        }
    }
    let (offsets, args) = super::compact::scan(p, &counts);
    let mut out = vec![Stroke::default(); args.instance_count as usize];
    for layer in layers {
        let (lp, ls) = scaled(p, styles, layer.length_scale);
        for block in 0..layer.num_blocks {
            let mut local = 0;
            for lane in 0..WORKGROUP_SIZE {
                if let Some((id, s)) = candidate(layer, block * WORKGROUP_SIZE + lane) {
                    let index = offsets[(layer.block_base + block) as usize] + local;
                    if index < p.capacity {
                        let mut stroke = make_stroke(&lp, v, g, &ls, id, stroke_hash(p, id), &s);
                        apply_painted_opacity(v, &mut stroke, &s);
                        apply_opacity(p, v, styles, &mut stroke, s.object);
                        out[index as usize] = stroke;
                    }
                    local += 1;
                }
            }
        }
    }
    (out, args)
}

/// `trusted_dir` of the shader: a doubled-angle value as a unit direction (pixels, y down)
/// continuing `prev`, or `None` where it is not trusted.
fn trusted_dir(doubled: [f32; 2], prev: [f32; 2], st: &ObjectStyle) -> Option<[f32; 2]> {
    let conf_sq = doubled[0] * doubled[0] + doubled[1] * doubled[1];
    if !(conf_sq >= st.conf_min_sq && conf_sq <= MAX_DIRECTION_SQ) {
        return None;
    }
    let a = 0.5 * doubled[1].atan2(doubled[0]);
    let d = [a.cos(), -a.sin()];
    Some(if d[0] * prev[0] + d[1] * prev[1] < 0.0 {
        [-d[0], -d[1]]
    } else {
        d
    })
}

/// `on_object` of the shader.
fn on_object(p: &StrokeParams, g: &GBufferImages, q: [f32; 2], object: u32) -> bool {
    q[0] >= 0.0
        && q[1] >= 0.0
        && q[0] < p.width as f32
        && q[1] < p.height as f32
        && covered(g, (q[0] as u32, q[1] as u32), object)
}

/// `drawn_points` of the shader: the control points of a trace of `k` steps (`points`, the
/// last repeated past point `k`) that its ribbon is drawn through, as a mask (bit i: point
/// i). The first, then each time the farthest point whose chord from the last one drawn passes
/// within `tolerance` pixels of every point between, up to point `k`; every point with a
/// tolerance of 0 (or one that is not a number).
pub fn drawn_points(points: &[[f32; 2]], k: u32, tolerance: f32) -> u32 {
    let k = k.min(points.len().saturating_sub(1) as u32);
    if tolerance.is_nan() || tolerance <= 0.0 {
        return (2u32 << k) - 1;
    }
    let holds = |a: usize, c: usize| {
        let p = points[a];
        let d = [points[c][0] - p[0], points[c][1] - p[1]];
        let dd = d[0] * d[0] + d[1] * d[1];
        points[a + 1..c].iter().all(|q| {
            let q = [q[0] - p[0], q[1] - p[1]];
            let t = if dd > 0.0 {
                ((q[0] * d[0] + q[1] * d[1]) / dd).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let e = [q[0] - d[0] * t, q[1] - d[1] * t];
            (e[0] * e[0] + e[1] * e[1]).sqrt() <= tolerance
        })
    };
    let (mut mask, mut a) = (1u32, 0usize);
    while a < k as usize {
        let mut c = a + 1;
        while c < k as usize && holds(a, c + 1) {
            c += 1;
        }
        mask |= 1 << c;
        a = c;
    }
    mask
}

/// `trace` of the shader: the control points of a curve stroke (`curve_points` of them) from
/// its centre sample `s` (whose `object` is the stroke's).
pub fn trace(
    p: &StrokeParams,
    v: &GenerateVariant,
    g: &GBufferImages,
    styles: &[ObjectStyle],
    stroke: &Stroke,
    s: &Sample,
) -> Vec<[f32; 2]> {
    let n = p.curve_points;
    let m = n - 1;
    let st = style_of(p, v, styles, s.object);
    let step = 2.0 * stroke.half_size[0] * p.curve_length / m as f32;
    let b = stroke.color.to_le_bytes();
    let color = [b[0], b[1], b[2]].map(|c| c as f32 / 255.0);
    let along = [stroke.angle.cos(), -stroke.angle.sin()];
    let nb = m / 2;
    let mut sides: [Vec<[f32; 2]>; 2] = [Vec::new(), Vec::new()];
    for (side, points) in sides.iter_mut().enumerate() {
        let mut q0 = s.pos;
        let mut d = if side == 0 {
            [-along[0], -along[1]]
        } else {
            along
        };
        let steps = if side == 0 { nb } else { m - nb };
        for _ in 0..steps {
            let at = Sample {
                px: (q0[0] as u32, q0[1] as u32),
                pos: q0,
                object: s.object,
                paint: s.paint,
            };
            let field = match v.direction {
                DirectionRead::Fixed => Some(d),
                DirectionRead::Texture(sampling) => {
                    trusted_dir(sample_direction(p, g, sampling, &at), d, &st)
                }
                DirectionRead::Image { tensor } => {
                    trusted_dir(image_direction(p, g, tensor, &at), d, &st)
                }
            };
            let Some(nd) = field else { break };
            let q = [q0[0] + nd[0] * step, q0[1] + nd[1] * step];
            if !on_object(p, g, q, s.object) {
                break;
            }
            let c = g.color[g.index(q[0] as u32, q[1] as u32)];
            let diff = (0..3)
                .map(|k| (c[k] - color[k]).abs())
                .fold(0.0f32, f32::max);
            if diff > p.curve_threshold {
                break;
            }
            q0 = q;
            d = nd;
            points.push(q);
        }
    }
    let [back, fwd] = sides;
    let mut out: Vec<[f32; 2]> = back.into_iter().rev().collect();
    out.push(s.pos);
    out.extend(fwd);
    let last = *out.last().expect("the centre is a point");
    out.resize(n as usize, last);
    out
}
