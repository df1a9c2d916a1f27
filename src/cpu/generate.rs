//! CPU twin of `shaders/generate.wgsl`.

use super::GBufferImages;
use super::hash::{pcg, signed_float};
use crate::types::{Stroke, StrokeParams, WORKGROUP_SIZE};

/// `MAX_DIRECTION_SQ` of `shaders/generate.wgsl`.
pub const MAX_DIRECTION_SQ: f32 = 4.0;

pub fn stroke_hash(p: &StrokeParams, id: u32) -> u32 {
    pcg(id.wrapping_add(pcg(p.seed)))
}

pub fn sample_pixel(p: &StrokeParams, id: u32, h: u32) -> (u32, u32) {
    let origin = ((id % p.grid_w) * p.cell, (id / p.grid_w) * p.cell);
    let span = (
        p.cell.min(p.width - origin.0),
        p.cell.min(p.height - origin.1),
    );
    let h1 = pcg(h);
    let h2 = pcg(h1);
    (origin.0 + h1 % span.0, origin.1 + h2 % span.1)
}

pub fn covered(g: &GBufferImages, (x, y): (u32, u32)) -> bool {
    g.color[g.index(x, y)][3] as f32 / 255.0 > 0.5
}

pub fn linear_depth(p: &StrokeParams, d: f32) -> f32 {
    p.near * p.far / (p.far - d * (p.far - p.near))
}

/// WGSL `pack4x8unorm`.
pub fn pack4x8unorm(v: [f32; 4]) -> u32 {
    v.iter().enumerate().fold(0, |acc, (i, &c)| {
        acc | (((0.5 + 255.0 * c.clamp(0.0, 1.0)).floor() as u32) << (8 * i))
    })
}

pub fn make_stroke(p: &StrokeParams, g: &GBufferImages, id: u32, h: u32, px: (u32, u32)) -> Stroke {
    let h3 = pcg(pcg(pcg(h)));
    let h4 = pcg(h3);
    let h5 = pcg(h4);
    let h6 = pcg(h5);
    let h7 = pcg(h6);
    let h8 = pcg(h7);

    let i = g.index(px.0, px.1);
    let texel = g.color[i].map(|c| c as f32 / 255.0);
    let doubled = g.direction[i];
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

    let conf_sq = doubled[0] * doubled[0] + doubled[1] * doubled[1];
    let angle = if conf_sq >= p.conf_min_sq && conf_sq <= MAX_DIRECTION_SQ {
        let conf = conf_sq.sqrt().min(1.0);
        0.5 * doubled[1].atan2(doubled[0]) + p.angle_var * signed_float(h3) * (1.0 - conf)
    } else {
        p.fallback_angle + p.angle_var * signed_float(h3)
    };

    let len = p.length_px * scale * (1.0 + p.size_var * signed_float(h4)).max(0.1);
    let wid = len * p.width_ratio * (1.0 + p.size_var * signed_float(h5)).max(0.1);

    let jitter = [signed_float(h6), signed_float(h7), signed_float(h8)].map(|r| r * p.color_var);
    let rgb: [f32; 3] = std::array::from_fn(|c| (texel[c] + jitter[c]).clamp(0.0, 1.0));

    Stroke {
        center: [px.0 as f32 + 0.5, px.1 as f32 + 0.5],
        half_size: [0.5 * len, 0.5 * wid],
        angle,
        depth: z,
        color: pack4x8unorm([rgb[0], rgb[1], rgb[2], 1.0]),
        id,
    }
}

pub fn keep_flag(p: &StrokeParams, g: &GBufferImages, id: u32) -> u32 {
    if id >= p.candidates {
        return 0;
    }
    covered(g, sample_pixel(p, id, stroke_hash(p, id))) as u32
}

/// The `count` entry point: kept cells per block.
pub fn count(p: &StrokeParams, g: &GBufferImages) -> Vec<u32> {
    (0..p.num_blocks)
        .map(|block| {
            (0..WORKGROUP_SIZE)
                .map(|lane| keep_flag(p, g, block * WORKGROUP_SIZE + lane))
                .sum()
        })
        .collect()
}

/// The `emit` entry point: each kept cell's stroke at its block offset plus its lane prefix,
/// dropped past the capacity. `drawn` is the clamped count, the length of the result.
pub fn emit(p: &StrokeParams, g: &GBufferImages, block_offsets: &[u32], drawn: u32) -> Vec<Stroke> {
    let mut out = vec![Stroke::default(); drawn as usize];
    for block in 0..p.num_blocks {
        let mut local = 0;
        for lane in 0..WORKGROUP_SIZE {
            let id = block * WORKGROUP_SIZE + lane;
            if keep_flag(p, g, id) == 1 {
                let index = block_offsets[block as usize] + local;
                if index < p.capacity {
                    let h = stroke_hash(p, id);
                    out[index as usize] = make_stroke(p, g, id, h, sample_pixel(p, id, h));
                }
                local += 1;
            }
        }
    }
    out
}
