//! `painterly bench scenes`: what real scenes cost. Three tables, each measured side by side in
//! one run (medians of GPU timestamps):
//! - **skinning** per 1,000 vertices: the skinning pass alone on spheres of 33k to 525k
//!   vertices bent by a two-joint rig (the slope is the price of a vertex);
//! - **per-object overhead**: 1, 10 and 100 spheres of about the same total triangle count in
//!   one frame (the G-buffer's and the whole frame's time);
//! - **texture sampling** against a flat colour: the knot with a 512x512 texture, with the
//!   `texture` effect on and off.

use std::fmt::Write as _;

use anyhow::Result;
use glam::{Mat4, Quat, Vec3};

use crate::measure::harness::{Csv, Outputs};
use crate::measure::report::{
    Col::{L, R},
    Table,
};
use crate::render::Readback;
use crate::render::Renderer;
use crate::render::{Frame, Object};
use crate::scene::camera::OrbitCamera;
use crate::scene::mesh::material::{AlbedoTexture, Wrap};
use crate::scene::mesh::rig::{Channel, Clip, Interpolation, Local, PaletteEntry, Property, Rig};
use crate::scene::mesh::{Bounds, Mesh, shapes};
use crate::settings::RenderSettings;

/// One skinning measurement.
#[derive(Clone, Debug)]
pub struct SkinRow {
    /// Vertices skinned.
    pub vertices: usize,
    /// Median milliseconds of the pass.
    pub ms: f64,
}

/// One frame configuration's medians.
#[derive(Clone, Debug)]
pub struct FrameRow {
    /// What was drawn.
    pub label: String,
    /// Objects in the frame.
    pub objects: usize,
    /// Triangles in the frame.
    pub triangles: usize,
    /// Median G-buffer milliseconds.
    pub gbuffer_ms: f64,
    /// Median milliseconds of the whole frame (sum of its passes).
    pub frame_ms: f64,
}

/// A sphere bent at its equator by a two-joint rig: the upper half follows a joint that turns
/// 40° about z over one second.
pub fn bent_sphere(segments: u32) -> Mesh {
    let mut m = shapes::uv_sphere(segments, segments / 2);
    let n = m.positions.len();
    m.joints = vec![[0, 1, 0, 0]; n];
    m.weights = m
        .positions
        .iter()
        .map(|p| {
            let w = (0.5 + p.y).clamp(0.0, 1.0);
            [1.0 - w, w, 0.0, 0.0]
        })
        .collect();
    let q = Quat::from_rotation_z(40f32.to_radians());
    m.rig = Some(Rig {
        parents: vec![None, Some(0)],
        nodes: vec![
            Local::Trs(Vec3::ZERO, Quat::IDENTITY, Vec3::ONE),
            Local::Trs(Vec3::ZERO, Quat::IDENTITY, Vec3::ONE),
        ],
        order: vec![0, 1],
        palette: vec![
            PaletteEntry {
                node: 0,
                inverse_bind: Mat4::IDENTITY,
            },
            PaletteEntry {
                node: 1,
                inverse_bind: Mat4::IDENTITY,
            },
        ],
        clips: vec![Clip {
            name: "bend".into(),
            channels: vec![Channel {
                node: 1,
                path: Property::Rotation,
                interpolation: Interpolation::Linear,
                times: vec![0.0, 1.0],
                values: vec![0.0, 0.0, 0.0, 1.0, q.x, q.y, q.z, q.w],
            }],
            duration: 1.0,
        }],
    });
    m
}

/// The skinning pass's median time at several vertex counts.
pub fn skinning(renderer: &Renderer, quick: bool, frames: usize) -> Result<Vec<SkinRow>> {
    let segments: &[u32] = if quick { &[64, 128] } else { &[256, 512, 1024] };
    let mut rows = Vec::new();
    for &seg in segments {
        let mesh = bent_sphere(seg).prepare_with(None)?;
        let handle = renderer.upload_mesh(&mesh)?;
        let mut t = renderer.time_skinning(&handle, 0.5, frames + 1)?;
        if t.len() > 1 {
            t.remove(0);
            rows.push(SkinRow {
                vertices: mesh.vertices.len(),
                ms: crate::measure::harness::median(&mut t),
            });
        }
    }
    Ok(rows)
}

/// Milliseconds per 1,000 vertices: the least-squares slope of the rows.
pub fn per_thousand(rows: &[SkinRow]) -> Option<f64> {
    if rows.len() < 2 {
        return None;
    }
    let n = rows.len() as f64;
    let (mx, my) = (
        rows.iter().map(|r| r.vertices as f64).sum::<f64>() / n,
        rows.iter().map(|r| r.ms).sum::<f64>() / n,
    );
    let sxy: f64 = rows
        .iter()
        .map(|r| (r.vertices as f64 - mx) * (r.ms - my))
        .sum();
    let sxx: f64 = rows.iter().map(|r| (r.vertices as f64 - mx).powi(2)).sum();
    (sxx > 0.0).then(|| 1000.0 * sxy / sxx)
}

fn settings(quick: bool) -> RenderSettings {
    RenderSettings {
        width: if quick { 320 } else { 1280 },
        height: if quick { 180 } else { 720 },
        ..RenderSettings::default()
    }
}

/// Medians of a set of frames, interleaved round by round.
fn timed(
    renderer: &Renderer,
    cases: &[(String, Vec<Object<'_>>, OrbitCamera, RenderSettings, usize)],
    frames: usize,
) -> Result<Vec<FrameRow>> {
    let mut times: Vec<Vec<(f64, f64)>> = vec![Vec::new(); cases.len()];
    for round in 0..=frames {
        for (i, (_, objects, camera, s, _)) in cases.iter().enumerate() {
            let f = renderer.render_frame(&Frame::orbit(objects, camera, s), Readback::NONE)?;
            if round > 0 {
                let g = f
                    .timings
                    .pass_ms(crate::render::passes::gbuffer::NAME)
                    .unwrap_or(f.timings.total_ms());
                times[i].push((g, f.timings.total_ms()));
            }
        }
    }
    Ok(cases
        .iter()
        .zip(times)
        .map(|((label, objects, _, _, triangles), t)| {
            let mut g: Vec<f64> = t.iter().map(|x| x.0).collect();
            let mut f: Vec<f64> = t.iter().map(|x| x.1).collect();
            FrameRow {
                label: label.clone(),
                objects: objects.len(),
                triangles: *triangles,
                gbuffer_ms: crate::measure::harness::median(&mut g),
                frame_ms: crate::measure::harness::median(&mut f),
            }
        })
        .collect())
}

/// 1, 10 and 100 spheres of about the same total triangle count, in a row across the frame.
pub fn objects(renderer: &Renderer, quick: bool, frames: usize) -> Result<Vec<FrameRow>> {
    let s = settings(quick);
    // Segments per sphere so that N spheres hold about 2 x 128 x 64 triangles together.
    let layouts: [(usize, u32); 3] = [(1, 128), (10, 40), (100, 13)];
    let meshes = layouts
        .iter()
        .map(|&(_, seg)| {
            renderer
                .upload_mesh(&shapes::uv_sphere(seg, seg / 2).prepare()?)
                .map_err(Into::into)
        })
        .collect::<Result<Vec<_>>>()?;
    let bounds = Bounds {
        min: Vec3::new(-5.0, -1.0, -1.0),
        max: Vec3::new(5.0, 1.0, 1.0),
    };
    let camera = OrbitCamera::fit(&bounds, 0.0, 10.0, 35.0, s.width as f32 / s.height as f32);
    let cases: Vec<_> = layouts
        .iter()
        .zip(&meshes)
        .map(|(&(n, _), mesh)| {
            // A grid of n spheres filling [-5, 5] x [-1, 1], each scaled to its cell.
            let cols = (n as f32 * 5.0).sqrt().ceil().max(1.0) as usize;
            let rows = n.div_ceil(cols);
            let cell = (10.0 / cols as f32).min(2.0 / rows as f32);
            let objects: Vec<Object> = (0..n)
                .map(|i| {
                    let (c, r) = (i % cols, i / cols);
                    let at = Vec3::new(
                        -5.0 + cell * (c as f32 + 0.5),
                        1.0 - cell * (r as f32 + 0.5),
                        0.0,
                    );
                    Object::new(mesh).with_transform(
                        Mat4::from_translation(at) * Mat4::from_scale(Vec3::splat(0.45 * cell)),
                    )
                })
                .collect();
            let triangles = n * mesh.index_count() as usize / 3;
            (
                format!("{n} object(s)"),
                objects,
                camera,
                s.clone(),
                triangles,
            )
        })
        .collect();
    timed(renderer, &cases, frames)
}

/// The knot with a 512x512 checker texture, the `texture` effect on and off.
pub fn texture(renderer: &Renderer, quick: bool, frames: usize) -> Result<Vec<FrameRow>> {
    let s = settings(quick);
    let mut mesh = shapes::Builtin::Knot.mesh();
    let n = mesh.positions.len();
    let checker = image::RgbaImage::from_fn(512, 512, |x, y| {
        if (x / 32 + y / 32) % 2 == 0 {
            image::Rgba([230, 200, 120, 255])
        } else {
            image::Rgba([90, 120, 200, 255])
        }
    });
    mesh.textures = vec![AlbedoTexture {
        image: checker,
        wrap: [Wrap::Repeat; 2],
        nearest: false,
    }];
    mesh.texture_of = vec![0; n];
    let prepared = mesh.prepare()?;
    let (yaw, pitch) = shapes::Builtin::Knot.view();
    let camera = OrbitCamera::fit(
        &prepared.bounds,
        yaw,
        pitch,
        35.0,
        s.width as f32 / s.height as f32,
    );
    let handle = renderer.upload_mesh(&prepared)?;
    let triangles = prepared.indices.len() / 3;
    let mut flat = s.clone();
    flat.effects.texture = false;
    let cases = vec![
        (
            "knot, texture".to_string(),
            vec![Object::new(&handle)],
            camera,
            s,
            triangles,
        ),
        (
            "knot, flat colour (texture off)".to_string(),
            vec![Object::new(&handle)],
            camera,
            flat,
            triangles,
        ),
    ];
    timed(renderer, &cases, frames)
}

/// The three tables as Markdown.
pub fn table(skin: &[SkinRow], objects: &[FrameRow], texture: &[FrameRow]) -> String {
    let mut skinning = Table::new(&[R("skinned vertices"), R("skin pass (ms)")]);
    for r in skin {
        skinning.row(vec![r.vertices.to_string(), format!("{:.3}", r.ms)]);
    }
    let mut t = skinning.markdown();
    match per_thousand(skin) {
        Some(k) => writeln!(
            t,
            "\nskinning: {k:.4} ms per 1,000 vertices (least-squares slope)\n"
        )
        .unwrap(),
        None => writeln!(t, "\nskinning: not timed (no timestamp queries)\n").unwrap(),
    }
    let mut frames = Table::new(&[
        L("frame"),
        R("objects"),
        R("triangles"),
        R("gbuffer (ms)"),
        R("frame (ms)"),
    ]);
    for r in objects.iter().chain(texture) {
        frames.row(vec![
            r.label.to_string(),
            r.objects.to_string(),
            r.triangles.to_string(),
            format!("{:.2}", r.gbuffer_ms),
            format!("{:.2}", r.frame_ms),
        ]);
    }
    t + &frames.markdown()
}

/// Writes scenes.csv and scenes.md into `dir`.
pub fn write_outputs(
    out: &mut Outputs<'_>,
    skin: &[SkinRow],
    objects: &[FrameRow],
    texture: &[FrameRow],
) -> Result<()> {
    let mut csv = Csv::new(&[
        "table",
        "label",
        "vertices_or_objects",
        "triangles",
        "gbuffer_ms",
        "frame_ms",
    ]);
    for r in skin {
        let ms = format!("{:.4}", r.ms);
        csv.row(&[&"skinning", &"skin pass", &r.vertices, &"", &ms, &""]);
    }
    for r in objects.iter().chain(texture) {
        let (g, f) = (format!("{:.4}", r.gbuffer_ms), format!("{:.4}", r.frame_ms));
        csv.row(&[&"frame", &r.label, &r.objects, &r.triangles, &g, &f]);
    }
    out.csv("scenes.csv", &csv)?;
    out.markdown("scenes.md", &table(skin, objects, texture))
}
