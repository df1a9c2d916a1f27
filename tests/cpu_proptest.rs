//! The CPU twin of Generate and Compact on random G-buffers, NaN and infinite texels included,
//! never produces a NaN or infinite stroke attribute, never writes past capacity, and keeps
//! strokes only on covered pixels, in every Generate variant.

use painterly::cpu::{self, GBufferImages};
use painterly::frame::types::{ObjectStyle, StrokeParams, WORKGROUP_SIZE};
use painterly::settings::effects::GenerateVariant;
use proptest::prelude::*;

fn special_f32() -> impl Strategy<Value = f32> {
    prop_oneof![
        4 => -2.0f32..2.0,
        1 => Just(f32::NAN),
        1 => Just(f32::INFINITY),
        1 => Just(f32::NEG_INFINITY),
        1 => Just(0.0f32),
        1 => Just(-0.0f32),
        1 => Just(1.0f32),
    ]
}

fn gbuffer() -> impl Strategy<Value = GBufferImages> {
    (1u32..24, 1u32..24).prop_flat_map(|(w, h)| {
        let n = (w * h) as usize;
        (
            proptest::collection::vec(any::<[u8; 4]>(), n),
            proptest::collection::vec([special_f32(), special_f32()], n),
            proptest::collection::vec(special_f32(), n),
        )
            .prop_map(move |(color, direction, depth)| GBufferImages {
                width: w,
                height: h,
                color: color.iter().map(|c| c.map(|b| b as f32 / 255.0)).collect(),
                direction,
                depth,
                object: Vec::new(),
                mips: Vec::new(),
                painted: Vec::new(),
            })
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]
    #[test]
    fn strokes_stay_finite(g in gbuffer(), cell in 1u32..6, seed in any::<u32>(), cap in 1u32..400,
                           size_var in 0.0f32..0.9, angle_var in 0.0f32..3.2, color_var in 0.0f32..1.0,
                           variant in proptest::sample::select(GenerateVariant::all()),
                           tensor_radius in 0u32..4, color_samples in 1u32..12) {
        let grid_w = g.width.div_ceil(cell);
        let grid_h = g.height.div_ceil(cell);
        let candidates = grid_w * grid_h;
        let p = StrokeParams {
            width: g.width, height: g.height, grid_w, grid_h, cell, candidates,
            capacity: cap.min(candidates), seed, num_blocks: candidates.div_ceil(WORKGROUP_SIZE),
            style: ObjectStyle { length_px: 12.0, width_ratio: 0.4, size_var, angle_var, color_var,
                fallback_angle: -0.5, conf_min_sq: 0.09, density: 1.0, opacity: 1.0, brush: 0, bleed: 1.0, relief: 0.5, ..Default::default() },
            depth_gamma: 1.0, depth_ref: 3.0,
            scale_min: 0.5, scale_max: 2.0, near: 0.5, far: 10.0, tensor_radius, color_samples,
            ..Default::default()
        };
        let (strokes, args) = cpu::strokes(&p, &variant, &g, &[]);
        prop_assert_eq!(strokes.len() as u32, args.instance_count);
        prop_assert!(args.instance_count <= p.capacity);
        for s in &strokes {
            let v = [s.center[0], s.center[1], s.half_size[0], s.half_size[1], s.angle, s.depth];
            prop_assert!(v.iter().all(|x| x.is_finite()), "{:?}", s);
            prop_assert!(s.half_size[0] > 0.0 && s.half_size[1] > 0.0);
            if variant.depth_scale {
                prop_assert!(s.depth >= p.near && s.depth <= p.far);
            } else {
                prop_assert_eq!(s.depth, 0.0);
            }
            let (x, y) = (s.center[0] as u32, s.center[1] as u32);
            prop_assert!(x < g.width && y < g.height);
            prop_assert!(g.color[g.index(x, y)][3] > 0.5);
        }
    }
}

/// Exactly axis-aligned directions put atan2 on its branch cut: (-c, +0) and (-c, -0) give
/// angles pi apart, which are the same line.
#[test]
fn axis_aligned_directions_on_the_branch_cut_are_one_line() {
    let angle = |dy: f32| {
        let g = GBufferImages {
            width: 1,
            height: 1,
            color: vec![[0.8, 0.4, 0.2, 1.0]],
            direction: vec![[-0.8, dy]],
            depth: vec![0.5],
            object: Vec::new(),
            mips: Vec::new(),
            painted: Vec::new(),
        };
        let p = StrokeParams {
            width: 1,
            height: 1,
            grid_w: 1,
            grid_h: 1,
            cell: 1,
            candidates: 1,
            capacity: 1,
            num_blocks: 1,
            style: ObjectStyle {
                length_px: 10.0,
                width_ratio: 0.5,
                conf_min_sq: 0.09,
                ..Default::default()
            },
            depth_gamma: 1.0,
            depth_ref: 1.0,
            scale_min: 0.5,
            scale_max: 2.0,
            near: 0.5,
            far: 10.0,
            ..Default::default()
        };
        cpu::strokes(&p, &GenerateVariant::full(), &g, &[]).0[0].angle
    };
    let (a, b) = (angle(0.0), angle(-0.0));
    assert!(a.is_finite() && b.is_finite());
    let d = (a - b).abs();
    assert!(
        d < 1e-6 || (d - std::f32::consts::PI).abs() < 1e-6,
        "{a} vs {b}"
    );
}
