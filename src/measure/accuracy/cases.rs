//! The rows `bench accuracy` measures: each knob's options on the torus, and the layers'
//! claim on the checker-textured torus.

use super::*;

/// The cases: each knob swept with the others at their defaults.
pub fn cases(quick: bool) -> Result<Vec<Case>> {
    let base = base_settings(quick)?;
    let mut out = Vec::new();
    let mut add = |knob: &'static str,
                   option: String,
                   truth: Truth,
                   noise_deg: f32,
                   f: &dyn Fn(&mut RenderSettings)| {
        let mut s = base.clone();
        f(&mut s);
        out.push(Case {
            knob,
            option,
            settings: s,
            truth,
            noise_deg,
            textured: false,
        });
    };
    let samplings: Vec<(String, DirectionSampling, u32)> = if quick {
        vec![
            ("nearest".into(), DirectionSampling::Nearest, 0),
            ("tensor r=2".into(), DirectionSampling::Tensor, 2),
        ]
    } else {
        let mut v = vec![
            ("nearest".into(), DirectionSampling::Nearest, 0),
            ("bilinear".into(), DirectionSampling::Bilinear, 0),
        ];
        for r in [1, 2, 4] {
            v.push((format!("tensor r={r}"), DirectionSampling::Tensor, r));
        }
        v
    };
    for (knob, source, truth, noise) in [
        (
            "direction (surface field)",
            DirectionSource::Surface,
            Truth::Tube,
            0.0,
        ),
        (NOISY, DirectionSource::Surface, Truth::Tube, NOISE_DEG),
        (
            "direction (UV field)",
            DirectionSource::Uv,
            Truth::Ring,
            0.0,
        ),
    ] {
        for (label, sampling, radius) in &samplings {
            if source == DirectionSource::Uv && label.contains("r=1") {
                continue;
            }
            add(knob, label.clone(), truth, noise, &|s| {
                s.effects.direction = source;
                s.accuracy.direction_sampling = *sampling;
                s.accuracy.tensor_radius = (*radius).max(1);
            });
        }
    }
    let samples: &[u32] = if quick { &[1, 4] } else { &[1, 4, 8, 16] };
    for &k in samples {
        let label = if k == 1 {
            "center".to_string()
        } else {
            format!("footprint k={k}")
        };
        add("colour", label, Truth::Tube, 0.0, &|s| {
            if k > 1 {
                s.accuracy.color_sampling = ColorSampling::Footprint;
                s.accuracy.color_samples = k;
            }
        });
    }
    let precisions: &[Precision] = if quick {
        &[Precision::U8, Precision::F32]
    } else {
        &[Precision::U8, Precision::F16, Precision::F32]
    };
    for &p in precisions {
        add(
            "precision",
            format!("{p:?}").to_lowercase(),
            Truth::Tube,
            0.0,
            &|s| {
                s.accuracy.precision = p;
            },
        );
    }
    let cells: &[u32] = if quick { &[5, 3] } else { &[8, 5, 3, 2] };
    for &c in cells {
        add("density", format!("cell {c}"), Truth::Tube, 0.0, &|s| {
            s.cell = c
        });
    }
    // Coarse-to-fine layers against one layer of the finest cell (the density rows): the
    // same colour error for fewer strokes is the claim.
    let layers: &[u32] = if quick { &[2] } else { &[2, 3, 4] };
    for &n in layers {
        add("layers", format!("{n} layers"), Truth::Tube, 0.0, &|s| {
            s.layers = n
        });
    }
    let thresholds: &[f32] = if quick { &[] } else { &[0.02, 0.08, 0.16] };
    for &t in thresholds {
        add(
            "layer threshold",
            format!("3 layers, {t}"),
            Truth::Tube,
            0.0,
            &|s| {
                s.layers = 3;
                s.layer_threshold = t;
            },
        );
    }
    let bleeds: &[f32] = if quick { &[0.0] } else { &[0.0, 0.5] };
    for &b in bleeds {
        add("bleed", format!("bleed {b}"), Truth::Tube, 0.0, &|s| {
            s.style.bleed = b
        });
    }
    curve_cases(&base, quick, &mut out);
    checker_cases(&base, quick, &mut out);
    Ok(out)
}

/// Curved strokes against the straight dabs of the same strokes (the colour rows' centre), and
/// the ribbons of 8 segments drawn through every point of their traces, then through the points
/// a tolerance needs (0.25 px the default): what the tolerance saves and costs.
fn curve_cases(base: &RenderSettings, quick: bool, out: &mut Vec<Case>) {
    if quick {
        return;
    }
    let rows = [4u32, 8].map(|n| {
        (
            "stroke shape",
            format!("curve, {n} segments"),
            n,
            base.curve_tolerance,
        )
    });
    let tolerances = [0.0f32, 0.25, 1.0].map(|t| {
        let option = format!("curve, 8 segments, tolerance {t} px");
        ("curve tolerance", option, 8, t)
    });
    for (knob, option, segments, tolerance) in rows.into_iter().chain(tolerances) {
        let mut s = base.clone();
        s.shape = crate::settings::StrokeShape::Curve;
        s.max_segments = segments;
        s.curve_tolerance = tolerance;
        out.push(Case::tube(knob, option, s, false));
    }
}

/// The claim of coarse-to-fine layers, where there is detail to find: the torus under a
/// checker texture, one layer at finer and finer cells against layers over a coarse cell, at
/// the same error measure; over the Gooch underpainting (the default) and on the bare
/// background, where the coarsest layer must cover the object by itself.
fn checker_cases(base: &RenderSettings, quick: bool, out: &mut Vec<Case>) {
    // (layers, cell, layer threshold; None: the default). Threshold 0 paints every finer cell:
    // a whole finer layer over the coarse one, against that finer layer alone.
    let checker: &[(u32, u32, Option<f32>)] = if quick {
        &[(1, 5, None), (3, 5, None)]
    } else {
        &[
            (1, 5, None),
            (1, 3, None),
            (1, 2, None),
            (2, 5, None),
            (3, 5, None),
            (4, 5, None),
            (2, 5, Some(0.0)),
        ]
    };
    let blank: &[(u32, u32, Option<f32>)] = if quick {
        &[(1, 5, None), (2, 8, None)]
    } else {
        &[
            (1, 5, None),
            (1, 8, None),
            (1, 3, None),
            (1, 2, None),
            (2, 8, None),
            (3, 8, None),
            (2, 10, None),
            (2, 12, None),
            (3, 12, None),
            (2, 5, None),
            (3, 5, None),
        ]
    };
    let groups = [(CHECKER, checker, true), (CHECKER_BLANK, blank, false)];
    for (knob, rows, underpainting) in groups {
        for &(layers, cell, threshold) in rows {
            let mut s = base.clone();
            s.layers = layers;
            s.cell = cell;
            s.effects.underpainting = underpainting;
            let mut option = if layers == 1 {
                format!("1 layer, cell {cell}")
            } else {
                format!("{layers} layers from cell {cell}")
            };
            if let Some(t) = threshold {
                s.layer_threshold = t;
                option = format!("{option}, threshold {t}");
            }
            out.push(Case::tube(knob, option, s, true));
        }
    }
}

pub(super) fn scene_of(case: &Case) -> Result<Scene> {
    let mut spec = SceneSpec::builtin("torus")?;
    spec.settings = case.settings.clone();
    let mut scene = spec.build()?.0;
    if case.textured {
        // A 16 x 4 checker of cream and dark red around the torus (its UVs), nearest texels.
        let image = image::RgbaImage::from_fn(64, 16, |x, y| {
            if (x / 4 + y / 4) % 2 == 0 {
                image::Rgba([235, 225, 200, 255])
            } else {
                image::Rgba([120, 30, 25, 255])
            }
        });
        let mut mesh = crate::scene::mesh::shapes::Builtin::Torus.mesh();
        mesh.texture_of = vec![0; mesh.positions.len()];
        mesh.textures = vec![crate::scene::mesh::material::AlbedoTexture {
            image,
            wrap: Default::default(),
            nearest: true,
        }];
        scene.mesh = mesh.prepare_with(case.settings.effects.mesh_directions())?;
    }
    if case.noise_deg > 0.0 {
        for (i, v) in scene.mesh.vertices.iter_mut().enumerate() {
            let turn =
                case.noise_deg.to_radians() * crate::hash::signed_float(crate::hash::pcg(i as u32));
            let n = Vec3::from(v.normal).normalize_or_zero();
            let d = Vec3::from_slice(&v.direction[..3]);
            let turned = glam::Quat::from_axis_angle(n, turn) * d;
            v.direction[..3].copy_from_slice(&turned.to_array());
        }
    }
    Ok(scene)
}
