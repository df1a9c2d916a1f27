//! The seed's vertex-shader approach (`--pipeline vertex`) renders every built-in scene, and
//! paints the same Gooch image as the compute pipeline: its mean colour over the object is
//! within 0.05 (per channel, 0..1 units) of the compute pipeline's. (The vertex
//! pipeline runs lighter by 0.015 to 0.035: its corner colours smear across silhouettes.)

mod common;

use common::*;
use painterly::Pipeline;
use painterly::scene::mesh::shapes::Builtin;

fn mean_over(image: &image::RgbaImage, mask: &[bool]) -> [f32; 3] {
    let mut sum = [0.0f64; 3];
    let mut n = 0usize;
    for (p, &m) in image.pixels().zip(mask) {
        if m {
            (0..3).for_each(|c| sum[c] += p[c] as f64 / 255.0);
            n += 1;
        }
    }
    sum.map(|v| (v / n.max(1) as f64) as f32)
}

#[test]
fn the_vertex_pipeline_paints_the_same_gooch_image() {
    for b in [Builtin::Sphere, Builtin::Torus, Builtin::Knot] {
        let s = settings(320, 240, 1);
        let scene = builtin_scene(b, &s);
        let compute = render(&scene, &s);
        let vertex = render(
            &scene,
            &painterly::RenderSettings {
                pipeline: Pipeline::Vertex,
                ..s.clone()
            },
        );
        let g = compute.gbuffer.as_ref().unwrap();
        let mask: Vec<bool> = g.color.iter().map(|c| c[3] == 1.0).collect();
        assert!(
            mask.iter().filter(|&&m| m).count() > 5000,
            "{b:?}: object too small"
        );
        let (a, v) = (
            mean_over(&compute.image, &mask),
            mean_over(&vertex.image, &mask),
        );
        eprintln!("{b:?}: mean over object compute {a:?} vertex {v:?}");
        for c in 0..3 {
            assert!(
                (a[c] - v[c]).abs() <= 0.05,
                "{b:?}: channel {c}: compute {a:?} vertex {v:?}"
            );
        }
        assert_eq!(
            vertex.args.instance_count, vertex.layout.candidates,
            "every quad is drawn"
        );
        assert_ne!(compute.image.as_raw(), vertex.image.as_raw());
        assert!(vertex.timings.pass_ms("generate.emit").is_none());
    }
}
