//! Per-pass GPU time from timestamp queries, or wall time where the adapter has none.

use super::{Gpu, GpuError, read_buffer};

/// How a frame was timed.
#[derive(Clone, Debug, PartialEq)]
pub enum Timings {
    /// Milliseconds per pass, from timestamp queries.
    Gpu(Vec<(&'static str, f64)>),
    /// Milliseconds of the whole frame, submit to completion, measured on the CPU.
    Wall(f64),
}

impl Timings {
    /// Total milliseconds.
    pub fn total_ms(&self) -> f64 {
        match self {
            Timings::Gpu(passes) => passes.iter().map(|(_, ms)| ms).sum(),
            Timings::Wall(ms) => *ms,
        }
    }

    /// The milliseconds of one pass, if timed per pass.
    pub fn pass_ms(&self, name: &str) -> Option<f64> {
        match self {
            Timings::Gpu(passes) => passes.iter().find(|(n, _)| *n == name).map(|(_, ms)| *ms),
            Timings::Wall(_) => None,
        }
    }
}

impl std::fmt::Display for Timings {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Timings::Gpu(passes) => {
                let parts: Vec<String> = passes
                    .iter()
                    .map(|(n, ms)| format!("{n} {ms:.2} ms"))
                    .collect();
                write!(
                    f,
                    "GPU timestamps: {} (total {:.2} ms)",
                    parts.join(", "),
                    self.total_ms()
                )
            }
            Timings::Wall(ms) => write!(
                f,
                "wall time {ms:.2} ms (this adapter has no timestamp queries)"
            ),
        }
    }
}

/// A begin/end timestamp pair for each named pass.
pub struct PassTimer {
    names: Vec<&'static str>,
    query_set: wgpu::QuerySet,
    resolve: wgpu::Buffer,
}

impl PassTimer {
    /// `None` where the device has no timestamp queries.
    pub fn new(gpu: &Gpu, names: &[&'static str]) -> Option<Self> {
        if !gpu.timestamps {
            return None;
        }
        let count = names.len() as u32 * 2;
        let query_set = gpu.device.create_query_set(&wgpu::QuerySetDescriptor {
            label: Some("painterly.timestamps"),
            ty: wgpu::QueryType::Timestamp,
            count,
        });
        let resolve = gpu.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("painterly.timestamps.resolve"),
            size: count as u64 * 8,
            usage: wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        Some(Self {
            names: names.to_vec(),
            query_set,
            resolve,
        })
    }

    fn index(&self, pass: &str) -> u32 {
        self.names
            .iter()
            .position(|n| *n == pass)
            .expect("pass is named in the timer") as u32
    }

    /// The timestamp writes of compute pass `pass`.
    pub fn compute(&self, pass: &str) -> wgpu::ComputePassTimestampWrites<'_> {
        let i = self.index(pass);
        wgpu::ComputePassTimestampWrites {
            query_set: &self.query_set,
            beginning_of_pass_write_index: Some(2 * i),
            end_of_pass_write_index: Some(2 * i + 1),
        }
    }

    /// The timestamp writes of render pass `pass`.
    pub fn render(&self, pass: &str) -> wgpu::RenderPassTimestampWrites<'_> {
        let i = self.index(pass);
        wgpu::RenderPassTimestampWrites {
            query_set: &self.query_set,
            beginning_of_pass_write_index: Some(2 * i),
            end_of_pass_write_index: Some(2 * i + 1),
        }
    }

    /// Records the resolve at the end of the frame's commands.
    pub fn resolve(&self, encoder: &mut wgpu::CommandEncoder) {
        encoder.resolve_query_set(
            &self.query_set,
            0..self.names.len() as u32 * 2,
            &self.resolve,
            0,
        );
    }

    /// Reads the resolved timestamps after the frame's submission.
    pub fn read(&self, gpu: &Gpu) -> Result<Timings, GpuError> {
        let bytes = read_buffer(gpu, &self.resolve, self.resolve.size())?;
        let ticks: Vec<u64> = bytemuck::pod_collect_to_vec(&bytes);
        let period_ns = gpu.queue.get_timestamp_period() as f64;
        Ok(Timings::Gpu(
            self.names
                .iter()
                .enumerate()
                .map(|(i, n)| {
                    (
                        *n,
                        ticks[2 * i + 1].saturating_sub(ticks[2 * i]) as f64 * period_ns * 1e-6,
                    )
                })
                .collect(),
        ))
    }
}
