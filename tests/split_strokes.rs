//! A stroke buffer larger than one storage binding: Generate writes the strokes past the first
//! binding's through a second binding of the same buffer (`SPLIT_STROKES`). On a device whose
//! binding limit is made small on purpose, a frame with more strokes than one binding holds
//! must come out exactly as on the full device, stroke for stroke and byte for byte.

mod common;

use common::renderer;
use painterly::settings::effects::Anchor;
use painterly::settings::scene_file::SceneSpec;
use painterly::{Readback, Renderer};

/// A renderer on the same adapter with storage bindings of at most `binding` bytes.
fn small_binding_renderer(binding: u64) -> Renderer {
    pollster::block_on(async {
        let instance = wgpu::Instance::new(wgpu::InstanceDescriptor {
            backends: wgpu::Backends::PRIMARY,
            ..wgpu::InstanceDescriptor::new_without_display_handle_from_env()
        });
        let adapter = instance
            .request_adapter(&wgpu::RequestAdapterOptions::default())
            .await
            .expect("a GPU adapter (install mesa-vulkan-drivers)");
        let (device, queue) = adapter
            .request_device(&wgpu::DeviceDescriptor {
                label: Some("test.small_binding"),
                required_limits: wgpu::Limits {
                    max_storage_buffer_binding_size: binding,
                    ..adapter.limits()
                },
                // Timed, as the benchmark's renderer is (where the adapter can).
                required_features: adapter.features() & wgpu::Features::TIMESTAMP_QUERY,
                ..Default::default()
            })
            .await
            .expect("a device");
        Renderer::new(&device, &queue)
    })
}

#[test]
fn strokes_past_one_binding_match_the_full_device() {
    // 1 MiB: 32,768 strokes a binding, 65,536 in two. (The surface anchor binds each
    // object's seeds, 16 B each, within the same limit, and keeps fewer strokes than seeds:
    // it reaches a second stroke binding only with several objects.)
    let small = small_binding_renderer(1 << 20);
    let anchor = Anchor::Screen;
    let mut spec = SceneSpec::builtin("knot").unwrap();
    spec.settings.width = 640;
    spec.settings.height = 360;
    spec.settings.cell = 1;
    spec.settings.anchor = anchor;
    let scene = spec.build().unwrap().0;
    let s = &spec.settings;
    let split = small.render(&scene, s, Readback::ALL).unwrap();
    let whole = renderer().render(&scene, s, Readback::ALL).unwrap();
    assert_eq!(
        (split.layout.split, split.layout.capacity),
        (32_768, 65_536),
        "{anchor:?}"
    );
    assert!(split.layout.split_strokes() && !whole.layout.split_strokes());
    assert!(split.generate.unwrap().split_strokes);
    let drawn = split.args.instance_count;
    assert!(
        drawn > 32_768 && split.args.kept <= 65_536,
        "{anchor:?}: {drawn} strokes do not reach the second binding"
    );
    assert_eq!(split.args, whole.args, "{anchor:?}");
    let (a, b) = (split.strokes.unwrap(), whole.strokes.unwrap());
    assert_eq!(a.len(), drawn as usize);
    assert!(
        a == b,
        "{anchor:?}: the strokes differ (first at {:?})",
        a.iter().zip(&b).position(|(x, y)| x != y)
    );
    assert!(
        split.image == whole.image,
        "{anchor:?}: the pictures differ"
    );
}

/// Seeds past one storage binding are a clear error that says how many fit, not a validation
/// panic.
#[test]
fn seeds_past_one_binding_are_a_clear_error() {
    let small = small_binding_renderer(1 << 20);
    let mut spec = SceneSpec::builtin("knot").unwrap();
    spec.settings.width = 320;
    spec.settings.height = 180;
    spec.settings.anchor = Anchor::Surface;
    spec.settings.seeds = 100_000;
    let scene = spec.build().unwrap().0;
    let Err(e) = small.render(&scene, &spec.settings, Readback::NONE) else {
        panic!("100,000 seeds (1.6 MB) bound through a 1 MiB binding");
    };
    let msg = format!("{e:#}");
    assert!(
        msg.contains("the seeds") && msg.contains("use at most --seeds 65536"),
        "{msg}"
    );
}

/// `painterly bench`'s sweep reaches frames whose strokes take two bindings (4K at cell 1 on
/// llvmpipe): it times them without the floors and the atomic variant (which bind the
/// stroke buffer once) instead of stopping, and keeps them where one binding holds the strokes.
#[test]
fn the_sweep_times_split_frames_without_its_extra_passes() {
    use painterly::measure::sweep;
    let small = small_binding_renderer(1 << 20);
    // 320x180 at cells 16, 4 and 1: 57,600 strokes at cell 1 need the second binding.
    let configs: Vec<_> = sweep::configs(true, 4096)
        .into_iter()
        .filter(|c| c.coverage == 0.5)
        .collect();
    let mut harness = painterly::measure::harness::Harness::new(&small, false, 1, |_| {});
    let rows = sweep::run(&mut harness, &configs).unwrap();
    let compute: Vec<_> = rows
        .iter()
        .filter(|r| r.pipeline == painterly::settings::Pipeline::Compute)
        .collect();
    assert_eq!(compute.len(), 3);
    if !small.gpu().timestamps {
        eprintln!("skipping the per-pass checks: the adapter has no timestamp queries");
        return;
    }
    for r in compute {
        let split = r.candidates > 32_768;
        assert!(r.pass("paint").is_some() && r.visible > 0, "{:?}", r.config);
        for extra in ["floor.load", "atomic.emit", "floor.paint"] {
            assert_eq!(
                r.pass(extra).is_none(),
                split,
                "{extra} at {} candidates",
                r.candidates
            );
        }
    }
    let table = sweep::table(&rows);
    assert!(table.contains("| 57600 |"), "{table}");
}
