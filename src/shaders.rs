//! WGSL sources, composed exactly as the pipelines compile them. Each pass's file is prefixed
//! with `shared.wgsl` (and Compact's with `scan.wgsl`); `tests/shader_validation.rs`
//! validates every entry of [`ALL`] with naga, so a broken shader fails without a GPU.

pub const SHARED: &str = include_str!("../shaders/shared.wgsl");

macro_rules! compose {
    ($($file:literal),+) => {
        concat!($(include_str!(concat!("../shaders/", $file)), "\n"),+)
    };
}

pub const GBUFFER: &str = compose!("shared.wgsl", "gbuffer.wgsl");
pub const GENERATE: &str = compose!("shared.wgsl", "generate.wgsl");
pub const COMPACT: &str = compose!("shared.wgsl", "scan.wgsl", "compact.wgsl");
pub const PAINT: &str = compose!("shared.wgsl", "paint.wgsl");
pub const BASELINE: &str = compose!("shared.wgsl", "baseline.wgsl");
pub const BENCH: &str = compose!("shared.wgsl", "generate.wgsl", "bench.wgsl");
pub const BENCH_PAINT: &str = compose!("shared.wgsl", "paint.wgsl", "bench_paint.wgsl");

/// Every composed module, by the name of its pass.
pub const ALL: &[(&str, &str)] = &[
    ("gbuffer", GBUFFER),
    ("generate", GENERATE),
    ("compact", COMPACT),
    ("paint", PAINT),
    ("baseline", BASELINE),
    ("bench", BENCH),
    ("bench_paint", BENCH_PAINT),
];
