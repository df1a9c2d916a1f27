//! CPU twin of the surface anchor's Generate (`seed_candidate`, `count`, `emit` of
//! `shaders/generate/surface.wgsl`), taking each object's uniform, seeds, vertices and
//! indices in binding order. The stroke itself is [`super::generate::make_stroke`], as on the GPU.

use super::GBufferImages;
use super::generate::{Sample, covered, linear_depth, make_stroke, stroke_hash};
use crate::frame::types::{
    DrawArgs, LayerParams, ObjectStyle, Stroke, StrokeParams, SurfaceParams, Vertex, WORKGROUP_SIZE,
};
use crate::scene::mesh::seeds::Seed;
use crate::settings::effects::GenerateVariant;
use glam::{Mat4, Vec2, Vec3, Vec4};

/// One object's inputs, in binding order (7 to 10, and the runs at 17).
#[derive(Clone, Copy)]
pub struct SurfaceObject<'a> {
    /// Its seeds, in their stored order (rank band, cluster, rank).
    pub seeds: &'a [Seed],
    /// Its vertices.
    pub vertices: &'a [Vertex],
    /// Its triangle indices.
    pub indices: &'a [u32],
    /// Its uniform.
    pub params: SurfaceParams,
    /// Its run table (`FrameOutput::surface_runs`).
    pub runs: &'a [[u32; 2]],
    /// Its painted maps, one per seed (binding 18, read where `params.maps` is 1:
    /// [`crate::render::GpuSeeds::maps`]).
    pub maps: Option<&'a [[f32; 4]]>,
}

impl<'a> SurfaceObject<'a> {
    /// Each dispatch of a frame whose objects all draw `mesh` with one seed set `seeds`: the
    /// frame's uniforms `surface` beside their run tables `runs` (`FrameOutput::surface` and
    /// `surface_runs`), with the seeds' painted maps `maps` and the mesh's vertices and
    /// indices.
    pub fn dispatches(
        surface: &[SurfaceParams],
        runs: &'a [Vec<[u32; 2]>],
        seeds: &'a [Seed],
        maps: Option<&'a [[f32; 4]]>,
        mesh: &'a crate::scene::mesh::PreparedMesh,
    ) -> Vec<Self> {
        surface
            .iter()
            .zip(runs)
            .map(|(&params, runs)| SurfaceObject {
                seeds,
                vertices: &mesh.vertices,
                indices: &mesh.indices,
                params,
                runs,
                maps,
            })
            .collect()
    }
}

/// `seed_index` of the shader: the seed thread `local` runs, from the run table `runs` of
/// `run_count` runs ([`crate::frame::cull::Runs::table`]).
pub fn seed_index(runs: &[[u32; 2]], run_count: u32, local: u32) -> u32 {
    let [mut lo, mut hi] = runs[(run_count + local / WORKGROUP_SIZE) as usize];
    while hi - lo > 1 {
        let mid = (lo + hi) / 2;
        if runs[mid as usize][0] <= local {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let run = runs[lo as usize];
    run[1] + (local - run[0])
}

/// A candidate seed: kept or not, its id, where it samples, its opacity.
#[derive(Clone, Copy, Debug)]
pub struct Candidate {
    /// Whether it yields a stroke.
    pub keep: bool,
    /// Its stroke id.
    pub id: u32,
    /// Where it samples the G-buffer.
    pub s: Sample,
    /// Its opacity (the level-of-detail fade).
    pub alpha: f32,
    /// The seed's view depth (the stroke's depth).
    pub z: f32,
}

/// `seed_candidate` of the shader, line for line.
#[allow(clippy::neg_cmp_op_on_partial_ord)] // reason: a NaN must fail each test, as in the WGSL
pub fn seed_candidate(
    p: &StrokeParams,
    g: &GBufferImages,
    o: &SurfaceObject<'_>,
    v: &GenerateVariant,
    layer: Option<&LayerParams>,
    local: u32,
) -> Candidate {
    let fade = v.surface.is_some_and(|s| s.fade);
    let maps = v.maps;
    let sp = &o.params;
    let mut c = Candidate {
        keep: false,
        id: sp.id_base,
        s: Sample {
            px: (0, 0),
            pos: [0.0, 0.0],
            object: 0,
            paint: [1.0; 4],
        },
        alpha: 0.0,
        z: 0.0,
    };
    if local >= sp.seed_count {
        return c;
    }
    let index = seed_index(o.runs, sp.run_count, local);
    c.id = sp.id_base + index;
    let seed = o.seeds[index as usize];
    let t = seed.triangle as usize * 3;
    let v = |k: usize| Vec3::from(o.vertices[o.indices[t + k] as usize].position);
    let (a, b, d) = (v(0), v(1), v(2));
    let pt = a + (b - a) * seed.bary[0] + (d - a) * seed.bary[1];
    let mvp = Mat4::from_cols_array_2d(&sp.mvp);
    let clip = mvp * pt.extend(1.0);
    if !(clip.w > 0.0) {
        return c;
    }
    let ndc = clip.truncate() / clip.w;
    let size = Vec2::new(p.width as f32, p.height as f32);
    let pos = Vec2::new((ndc.x + 1.0) * 0.5 * size.x, (1.0 - ndc.y) * 0.5 * size.y);
    if !(pos.x >= 0.0
        && pos.y >= 0.0
        && pos.x < size.x
        && pos.y < size.y
        && ndc.z >= 0.0
        && ndc.z <= 1.0)
    {
        return c;
    }
    c.s = Sample {
        px: (pos.x as u32, pos.y as u32),
        pos: pos.to_array(),
        object: if g.object.is_empty() { 1 } else { sp.object },
        paint: [1.0; 4],
    };
    if let (true, 1, Some(m)) = (maps, sp.maps, o.maps) {
        c.s.paint = m[index as usize];
    }
    let e1 = mvp * Vec4::from((b - a, 0.0));
    let e2 = mvp * Vec4::from((d - a, 0.0));
    let k = 0.5 * size / (clip.w * clip.w);
    let s1 = (e1.truncate().truncate() * clip.w - clip.truncate().truncate() * e1.w) * k;
    let s2 = (e2.truncate().truncate() * clip.w - clip.truncate().truncate() * e2.w) * k;
    let det = s1.x * s2.y - s1.y * s2.x;
    let es = sp.edge_scale;
    let area_density = ((b - a) * es).cross((d - a) * es).length() * (sp.density / (es * es));
    let keep_below = if maps {
        det.abs() / area_density * sp.inv_cell_sq * c.s.paint[0]
    } else {
        det.abs() / area_density * sp.inv_cell_sq
    };
    if !(seed.rank < keep_below) || !covered(g, c.s.px, c.s.object) {
        return c;
    }
    let grad = Vec2::new(e1.w * s2.y - e2.w * s1.y, e2.w * s1.x - e1.w * s2.x) / det;
    let z_surface = linear_depth(p, g.depth[g.index(c.s.px.0, c.s.px.1)]);
    let slack = z_surface * sp.depth_tolerance + grad.length();
    if !(clip.w <= z_surface + slack) {
        return c;
    }
    if let Some(l) = layer
        && !super::generate::detailed(g, l, &c.s)
    {
        return c;
    }
    c.keep = true;
    c.z = clip.w;
    c.alpha = if fade {
        ((keep_below - seed.rank) / (sp.fade_band * keep_below)).clamp(0.0, 1.0)
    } else {
        1.0
    };
    c
}

/// Count, Compact and emit over every object: the instance buffer and the draw arguments.
pub fn strokes(
    p: &StrokeParams,
    v: &GenerateVariant,
    g: &GBufferImages,
    styles: &[ObjectStyle],
    objects: &[SurfaceObject<'_>],
) -> (Vec<Stroke>, DrawArgs) {
    layered_strokes(p, v, g, styles, objects, &[])
}

/// [`strokes`] of a layered frame: `objects` holds one dispatch per (layer, object), layer
/// after layer (each with its layer's uniform, as `FrameOutput::surface` lists them), and
/// `layers` each layer's `LayerParams` (empty: one layer).
pub fn layered_strokes(
    p: &StrokeParams,
    v: &GenerateVariant,
    g: &GBufferImages,
    styles: &[ObjectStyle],
    objects: &[SurfaceObject<'_>],
    layers: &[LayerParams],
) -> (Vec<Stroke>, DrawArgs) {
    let per_layer = objects.len() / layers.len().max(1);
    let layer_of = |d: usize| layers.get(d / per_layer.max(1));
    let fade = v.surface.is_some_and(|s| s.fade);
    let mut counts = vec![0u32; p.num_blocks.max(1) as usize];
    for (d, o) in objects.iter().enumerate() {
        for block in 0..o.params.num_blocks {
            counts[(o.params.block_base + block) as usize] = (0..WORKGROUP_SIZE)
                .filter(|lane| {
                    seed_candidate(p, g, o, v, layer_of(d), block * WORKGROUP_SIZE + lane).keep
                })
                .count() as u32;
        }
    }
    let (offsets, args) = super::compact::scan(p, &counts);
    let mut out = vec![Stroke::default(); args.instance_count as usize];
    for (d, o) in objects.iter().enumerate() {
        let (lp, ls) =
            super::generate::scaled(p, styles, layer_of(d).map_or(1.0, |l| l.length_scale));
        for block in 0..o.params.num_blocks {
            let mut local = 0;
            for lane in 0..WORKGROUP_SIZE {
                let c = seed_candidate(p, g, o, v, layer_of(d), block * WORKGROUP_SIZE + lane);
                if c.keep {
                    let index = offsets[(o.params.block_base + block) as usize] + local;
                    if index < p.capacity {
                        let mut s = make_stroke(&lp, v, g, &ls, c.id, stroke_hash(p, c.id), &c.s);
                        s.depth = c.z;
                        if fade {
                            let a = (c.alpha * 255.0).round_ties_even() as u32;
                            s.color = (s.color & 0x00ff_ffff) | (a << 24);
                        }
                        if v.maps {
                            s.color = super::generate::scale_alpha(s.color, c.s.paint[2]);
                        }
                        super::generate::apply_opacity(p, v, styles, &mut s, c.s.object);
                        out[index as usize] = s;
                    }
                    local += 1;
                }
            }
        }
    }
    (out, args)
}
