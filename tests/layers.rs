//! Coarse-to-fine layers: the first layer is today's frame, finer layers paint only where the
//! colour mips at their scale and the coarser layer's differ; GPU = CPU twin (Generate and the
//! mips pass); thresholds 0 and 1 keep every cell and none.

mod common;

use common::renderer;
use painterly::cpu::GBufferImages;
use painterly::cpu::MipImage;
use painterly::cpu::generate::{
    Sample, detailed, layered_strokes, owner, sample_point_in, stroke_hash,
};
use painterly::cpu::mips::next_level;
use painterly::frame::types::LayerParams;
use painterly::render::{Frame, Object};
use painterly::scene::camera::OrbitCamera;
use painterly::scene::mesh::shapes::Builtin;
use painterly::{FrameOutput, Readback, RenderSettings};

fn settings(layers: u32) -> RenderSettings {
    RenderSettings {
        width: 320,
        height: 200,
        cell: 8,
        layers,
        // The screen grid's layers, which the CPU twin follows cell by cell.
        anchor: painterly::settings::effects::Anchor::Screen,
        ..RenderSettings::default()
    }
}

/// The knot seen from yaw 20, pitch 15.
fn render(s: &RenderSettings) -> FrameOutput {
    common::render(&common::builtin_scene_from(Builtin::Knot, s, 20.0, 15.0), s)
}

fn per_layer(f: &FrameOutput) -> Vec<usize> {
    let strokes = f.strokes.as_ref().unwrap();
    f.layers
        .iter()
        .map(|l| {
            strokes
                .iter()
                .filter(|s| s.id >= l.id_base && s.id < l.id_base + l.candidates)
                .count()
        })
        .collect()
}

/// The cells of a screen-anchor layer whose sample is on the object (a threshold of 0 keeps
/// exactly these).
fn covered_cells(f: &FrameOutput, layer: &painterly::frame::types::LayerParams) -> usize {
    let g = f.gbuffer.as_ref().unwrap();
    (0..layer.candidates)
        .filter(|&i| {
            let h = stroke_hash(&f.params, layer.id_base + i);
            let s = sample_point_in(&f.params, g, (layer.grid_w, layer.cell), i, h);
            owner(g, s.px) != 0
        })
        .count()
}

#[test]
fn the_first_layer_is_todays_frame_and_finer_layers_add_detail() {
    let one = render(&settings(1));
    let three = render(&settings(3));
    assert!(one.layers.is_empty() && three.layers.len() == 3);
    assert!(three.generate.is_some_and(|v| v.layers));
    let counts = per_layer(&three);
    eprintln!(
        "layers: {counts:?} strokes (one layer: {})",
        one.args.instance_count
    );
    // Layer 0: the same strokes as the single-layer frame, first in the buffer.
    let strokes = three.strokes.as_ref().unwrap();
    assert_eq!(&strokes[..counts[0]], &one.strokes.as_ref().unwrap()[..]);
    // Finer layers: smaller strokes, fewer than their grids' covered cells.
    let l = &three.layers;
    assert_eq!((l[0].cell, l[1].cell, l[2].cell), (8, 4, 2));
    assert!(counts[1] > 0 && counts[2] > 0);
    for (k, layer) in l.iter().enumerate().skip(1) {
        let covered = covered_cells(&three, layer);
        eprintln!(
            "layer {k}: {} of {covered} covered cells have detail",
            counts[k]
        );
        assert!(
            counts[k] < covered,
            "layer {k} paints only where detail needs it"
        );
    }
    // The whole picture with at most 60 % of the strokes of one layer at the finest cell
    // (54 % on the knot: its highlight and terminator are the detail).
    let fine = render(&RenderSettings {
        cell: 2,
        ..settings(1)
    });
    let total: usize = counts.iter().sum();
    eprintln!(
        "three layers {total} strokes, one layer at cell 2: {}",
        fine.args.instance_count
    );
    assert!(total * 10 < fine.args.instance_count as usize * 6);
    common::assert_finite("layers", strokes);
}

#[test]
fn layered_strokes_match_the_cpu_twin() {
    for s in [
        settings(3),
        RenderSettings {
            layer_threshold: 0.1,
            ..settings(4)
        },
    ] {
        let f = render(&s);
        let twin = |dt: f32| {
            let mut layers = f.layers.clone();
            for l in &mut layers {
                l.threshold += dt;
            }
            layered_strokes(
                &f.params,
                f.generate.as_ref().unwrap(),
                f.gbuffer.as_ref().unwrap(),
                &f.styles,
                &layers,
            )
            .0
        };
        let cpu = twin(0.0);
        let gpu = f.strokes.as_ref().unwrap();
        // The detail test compares a colour difference with the threshold: a cell within a
        // last bit of it may fall either way (the GPU fuses multiply-adds). Every stroke the
        // two disagree on must be such a cell: kept by the twin at threshold - 1e-5, dropped
        // at + 1e-5. The rest match stroke for stroke.
        let ids = |v: &[painterly::frame::types::Stroke]| -> std::collections::HashSet<u32> {
            v.iter().map(|s| s.id).collect()
        };
        let (g, c) = (ids(gpu), ids(&cpu));
        let (below, above) = (ids(&twin(-1e-5)), ids(&twin(1e-5)));
        let borderline: Vec<u32> = g.symmetric_difference(&c).copied().collect();
        for id in &borderline {
            assert!(
                below.contains(id) && !above.contains(id),
                "stroke {id}: GPU and CPU disagree, and it is not at the threshold"
            );
        }
        eprintln!(
            "{} strokes; {} at the threshold, kept by one side only",
            gpu.len(),
            borderline.len()
        );
        assert!(borderline.len() * 200 <= gpu.len(), "{borderline:?}");
        let common_gpu: Vec<_> = gpu.iter().filter(|s| c.contains(&s.id)).copied().collect();
        let common_cpu: Vec<_> = cpu.iter().filter(|s| g.contains(&s.id)).copied().collect();
        common::assert_strokes_match_within(&common_gpu, &common_cpu, 0.0);
        assert_eq!(f.args.instance_count as usize, gpu.len());
    }
}

#[test]
fn the_mips_pass_matches_its_cpu_twin() {
    let f = render(&settings(3));
    let g = f.gbuffer.as_ref().unwrap();
    assert!(!g.mips.is_empty());
    let mut above = MipImage {
        width: g.width,
        height: g.height,
        texels: g.color.clone(),
    };
    for (k, gpu) in g.mips.iter().enumerate() {
        let cpu = next_level(&above);
        assert_eq!((cpu.width, cpu.height), (gpu.width, gpu.height));
        let worst = cpu
            .texels
            .iter()
            .zip(&gpu.texels)
            .flat_map(|(a, b)| (0..4).map(move |c| (a[c] - b[c]).abs()))
            .fold(0.0f32, f32::max);
        eprintln!("mip {}: worst difference {worst}", k + 1);
        // One 8-bit step: the texture stores each value to the nearest 1/255.
        assert!(worst <= 1.0 / 255.0 + 1e-6, "mip {}: {worst}", k + 1);
        above = gpu.clone();
    }
}

#[test]
fn threshold_zero_keeps_every_cell_and_one_keeps_none() {
    let zero = render(&RenderSettings {
        layer_threshold: 0.0,
        ..settings(2)
    });
    let one = render(&RenderSettings {
        layer_threshold: 1.0,
        ..settings(2)
    });
    let (z, o) = (per_layer(&zero), per_layer(&one));
    eprintln!("threshold 0: {z:?}, threshold 1: {o:?}");
    // Threshold 0: every covered cell of the finer grid; 1 is past any difference here.
    assert_eq!(z[1], covered_cells(&zero, &zero.layers[1]));
    assert_eq!(o[1], 0);
    assert_eq!(z[0], o[0], "the coarsest layer has no test");
}

#[test]
fn surface_anchored_layers_match_the_cpu_twin() {
    use painterly::cpu::surface::{SurfaceObject, layered_strokes as surface_layered};
    let s = RenderSettings {
        anchor: painterly::settings::effects::Anchor::Surface,
        seeds: 60_000,
        ..settings(3)
    };
    let mesh = Builtin::Knot.mesh().prepare().unwrap();
    let handle = renderer().upload_mesh(&mesh).unwrap();
    let camera = OrbitCamera::fit(&mesh.bounds, 20.0, 15.0, 35.0, 320.0 / 200.0);
    let objects = [Object::new(&handle)];
    let f = renderer()
        .render_frame(&Frame::orbit(&objects, &camera, &s), Readback::ALL)
        .unwrap();
    let one = renderer()
        .render_frame(
            &Frame::orbit(
                &objects,
                &camera,
                &RenderSettings {
                    layers: 1,
                    ..s.clone()
                },
            ),
            Readback::ALL,
        )
        .unwrap();
    let v = f.generate.unwrap();
    assert!(v.layers && v.surface.is_some());
    assert_eq!((f.layers.len(), f.surface.len()), (3, 3));
    let counts = per_layer(&f);
    eprintln!(
        "surface layers: {counts:?} (one layer: {})",
        one.args.instance_count
    );
    // Layer 0 is the single-layer frame; finer layers add strokes only where detail needs it.
    let strokes = f.strokes.as_ref().unwrap();
    assert_eq!(&strokes[..counts[0]], &one.strokes.as_ref().unwrap()[..]);
    assert!(counts[1] > 0 && counts[2] > 0);
    let seeds = handle
        .seeds(&renderer().gpu.device, s.seeds, s.seed, None)
        .unwrap()
        .0;
    let dispatches = SurfaceObject::dispatches(
        &f.surface,
        &f.surface_runs,
        &seeds.set.seeds,
        seeds.seed_maps(),
        &mesh,
    );
    let (cpu, _) = surface_layered(
        &f.params,
        &v,
        f.gbuffer.as_ref().unwrap(),
        &f.styles,
        &dispatches,
        &f.layers,
    );
    let ids = |l: &[painterly::frame::types::Stroke]| -> std::collections::HashSet<u32> {
        l.iter().map(|s| s.id).collect()
    };
    let (a, b) = (ids(strokes), ids(&cpu));
    let differ = a.symmetric_difference(&b).count();
    eprintln!("{differ} of {} ids differ from the CPU twin", a.len());
    assert!(differ as f64 <= 0.005 * a.len() as f64);
}

/// A 64 x 16 G-buffer of one colour per pixel column (`column(x)`), fully covered, with its
/// mips down to 8-pixel texels.
fn columns(column: impl Fn(u32) -> [f32; 3]) -> GBufferImages {
    let (width, height) = (64, 16);
    let color: Vec<[f32; 4]> = (0..width * height)
        .map(|i| {
            let c = column(i % width);
            [c[0], c[1], c[2], 1.0]
        })
        .collect();
    let mut mips = vec![next_level(&MipImage {
        width,
        height,
        texels: color.clone(),
    })];
    for _ in 1..3 {
        let below = next_level(mips.last().unwrap());
        mips.push(below);
    }
    GBufferImages {
        width,
        height,
        color,
        direction: vec![],
        depth: vec![],
        object: vec![],
        mips,
        painted: vec![],
    }
}

/// The columns whose pixels a layer at mips 2 against 3 (4- against 8-pixel texels) keeps.
fn kept_columns(g: &GBufferImages, threshold: f32) -> Vec<u32> {
    let layer = LayerParams {
        index: 1,
        fine_level: 2,
        coarse_level: 3,
        threshold,
        ..Default::default()
    };
    (0..g.width)
        .filter(|&x| {
            let s = Sample {
                px: (x, 8),
                pos: [x as f32 + 0.5, 8.5],
                object: 1,
                paint: [1.0; 4],
            };
            detailed(g, &layer, &s)
        })
        .collect()
}

#[test]
fn the_detail_test_finds_every_edge_and_ignores_smooth_shading() {
    let (dark, light) = ([0.2, 0.1, 0.1], [0.9, 0.8, 0.7]);
    // An edge on an 8-pixel texel boundary (x = 32): the texel above any 4-pixel texel there
    // has its colour, so comparing the texels above a pixel would never see it.
    let on_boundary = columns(|x| if x < 32 { dark } else { light });
    let kept = kept_columns(&on_boundary, 0.04);
    eprintln!("edge at 32: columns {kept:?} kept");
    assert!(kept.contains(&31) && kept.contains(&32), "{kept:?}");
    // A band about the reach of a coarser stroke (8 px either side), not the whole image.
    assert!(kept.iter().all(|&x| (20..44).contains(&x)), "{kept:?}");
    // An edge inside a texel (x = 36) is found as well.
    let inside = kept_columns(&columns(|x| if x < 36 { dark } else { light }), 0.04);
    assert!(inside.contains(&35) && inside.contains(&36), "{inside:?}");
    // A linear ramp of shading (0.004 a pixel, a quarter of the range over the image) has no
    // detail away from the image's edges, where the interpolation has one side only.
    let ramp = columns(|x| [0.3 + 0.004 * x as f32; 3]);
    let kept = kept_columns(&ramp, 0.02);
    assert!(kept.iter().all(|&x| !(8..56).contains(&x)), "{kept:?}");
    // Flat colour: nothing at any threshold above 0, everything at 0.
    let flat = columns(|_| light);
    assert!(kept_columns(&flat, 1e-4).is_empty());
    assert_eq!(kept_columns(&flat, 0.0).len(), 64);
}
