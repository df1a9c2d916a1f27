//! CPU-side benchmarks (criterion): mesh preparation of the Stanford bunny (from
//! ../shared/models, skipped with a note where absent), the knot's surface seeds made and read
//! back from the seed cache, and the CPU twin of Generate + Compact at three frame sizes.
//! `cargo bench --bench cpu`.

use std::path::Path;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use painterly::StrokeStyle;
use painterly::cpu::{self, GBufferImages};
use painterly::frame::layout::{DepthRange, DeviceLimits, FrameLayout};
use painterly::scene::mesh::load_obj;
use painterly::settings::effects::GenerateVariant;

fn mesh_preparation(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/models/stanford-bunny.obj");
    if !path.exists() {
        eprintln!("SKIPPED mesh preparation: {} is absent", path.display());
        return;
    }
    let mut group = c.benchmark_group("mesh");
    group.sample_size(10);
    group.bench_function("load + prepare stanford-bunny (35,947 vertices)", |b| {
        b.iter(|| load_obj(&path).unwrap().prepare().unwrap())
    });
    group.finish();
}

/// The default scene's seeds (the knot's 500,000): made, and read back from a seed cache.
fn surface_seeds(c: &mut Criterion) {
    use painterly::scene::mesh::seed_cache::SeedCache;
    use painterly::scene::mesh::shapes::Builtin;
    let m = Builtin::Knot.mesh();
    let dir = std::env::temp_dir().join(format!("painterly-bench-seeds-{}", std::process::id()));
    let cache = SeedCache::new(&dir);
    cache.seeds(&m.positions, &m.indices, 500_000, 1).unwrap();
    let mut group = c.benchmark_group("surface seeds, knot (49,152 triangles), 500,000");
    group.sample_size(10);
    group.bench_function("made", |b| {
        b.iter(|| painterly::scene::mesh::seeds::seeds(&m.positions, &m.indices, 500_000, 1))
    });
    group.bench_function("read back from the seed cache", |b| {
        b.iter(|| cache.seeds(&m.positions, &m.indices, 500_000, 1).unwrap())
    });
    group.finish();
    let _ = std::fs::remove_dir_all(&dir);
}

/// A G-buffer with a centred disc covering about half the frame, a smooth direction field and
/// depth rising towards the rim.
fn synthetic_gbuffer(width: u32, height: u32) -> GBufferImages {
    let n = (width * height) as usize;
    let (mut color, mut direction, mut depth) = (
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
    );
    let r = 0.4 * width.max(height) as f32;
    for y in 0..height {
        for x in 0..width {
            let (dx, dy) = (
                x as f32 - 0.5 * width as f32,
                y as f32 - 0.5 * height as f32,
            );
            let inside = dx * dx + dy * dy < r * r;
            color.push([0.78, 0.47, 0.31, if inside { 1.0 } else { 0.0 }]);
            let a = dy.atan2(dx);
            direction.push([(2.0 * a).cos() * 0.9, (2.0 * a).sin() * 0.9]);
            depth.push(if inside {
                0.3 + 0.5 * (dx * dx + dy * dy) / (r * r)
            } else {
                1.0
            });
        }
    }
    GBufferImages {
        width,
        height,
        color,
        direction,
        depth,
        object: Vec::new(),
        mips: Vec::new(),
        painted: Vec::new(),
    }
}

fn cpu_generate(c: &mut Criterion) {
    let limits = DeviceLimits {
        max_texture_dimension_2d: 8192,
        max_storage_buffer_binding_size: 128 << 20,
        max_buffer_size: 256 << 20,
        max_compute_workgroups_per_dimension: 65535,
        min_storage_buffer_offset_alignment: 256,
    };
    let depth = DepthRange {
        near: 1.0,
        far: 3.0,
        reference: 2.0,
    };
    let mut group = c.benchmark_group("cpu generate + compact (cell 3 px)");
    group.sample_size(10);
    for (w, h) in [(320, 180), (1280, 720), (1920, 1080)] {
        let g = synthetic_gbuffer(w, h);
        let layout = FrameLayout::new(w, h, 3, None, &limits).unwrap();
        let p = layout.stroke_params(&StrokeStyle::default(), &Default::default(), 1, &depth);
        group.bench_with_input(
            BenchmarkId::from_parameter(format!("{w}x{h} {} cells", layout.candidates)),
            &(),
            |b, _| b.iter(|| cpu::strokes(&p, &GenerateVariant::full(), &g, &[])),
        );
    }
    group.finish();
}

criterion_group! {
    name = benches;
    // The tables are the result; criterion's own plots would need a font registered with plotters.
    config = Criterion::default().without_plots();
    targets = mesh_preparation, surface_seeds, cpu_generate
}
criterion_main!(benches);
