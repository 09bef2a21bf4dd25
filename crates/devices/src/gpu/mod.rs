//! The GPU batch evaluator: WGSL compute stages run through wgpu on any adapter, in chunks
//! that fit the adapter's limits, with upload, compute and readback of consecutive chunks
//! overlapped. It computes in f32 the function the f64 reference computes.

mod batch;
mod device;
pub mod shaders;
mod stream;

use crate::shader_abi;
use std::time::Duration;

/// Invocations per workgroup in every stage (`@workgroup_size(64)`).
pub const WORKGROUP_SIZE: u32 = 64;

/// Rows per chunk unless the adapter allows fewer: 16 MiB of input per chunk, so that the
/// buffers in flight stay small beside the batch.
pub const DEFAULT_CHUNK_ROWS: usize = 1 << 20;

/// How long one chunk may take before the device is given up as hung.
pub(super) const CHUNK_TIMEOUT: Duration = Duration::from_secs(300);

/// A compute stage.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Stage {
    /// Status, singular flag and margins per orientation.
    Classify,
    /// The clamped orientation.
    Clamp,
    /// Sample, classify and tally in the shader.
    Volume,
    /// Write sample quaternions (for checking the streams).
    Sample,
    /// Sample, classify, and set a bit per valid sample.
    Mask,
    /// Status and singular flag per orientation, no margins.
    Status,
}

impl Stage {
    /// The stage's WGSL file name, without `.wgsl`.
    pub fn name(self) -> &'static str {
        match self {
            Stage::Classify => "classify",
            Stage::Clamp => "clamp",
            Stage::Volume => "volume",
            Stage::Sample => "sample",
            Stage::Mask => "mask",
            Stage::Status => "status",
        }
    }
}

/// Time spent in each phase of a run, seconds.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Timings {
    /// Writing inputs to the GPU and submitting work (with [`RunOptions::serial`]: until the
    /// inputs are on the device).
    pub upload_s: f64,
    /// With [`RunOptions::serial`]: the dispatch and the copy to the readback buffer, waited
    /// for. Otherwise zero: compute overlaps the other phases.
    pub compute_s: f64,
    /// Waiting for results and mapping them back (with [`RunOptions::serial`]: the mapping
    /// alone), and handing them on.
    pub readback_s: f64,
}

/// An adapter, a device and both stages' pipelines, created once per run.
pub struct Gpu {
    device: wgpu::Device,
    queue: wgpu::Queue,
    info: wgpu::AdapterInfo,
    max_binding: u64,
    max_workgroups: u32,
    /// Each stage's pipeline per joint variant, built on first use and kept for the run.
    pipelines: std::sync::Mutex<std::collections::HashMap<(Stage, shader_abi::Variant), wgpu::ComputePipeline>>,
    /// Faults planted in the shaders, for tests of the checks (`Gpu::with_planted_faults`).
    #[cfg(feature = "test-hooks")]
    faults: Vec<(String, String)>,
}

/// Options of a run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RunOptions {
    /// Rows per dispatch, at most what the adapter allows ([`Gpu::max_chunk_rows`]); default
    /// [`DEFAULT_CHUNK_ROWS`].
    pub chunk_rows: Option<usize>,
    /// Fill output buffers with 0xFF bytes before each dispatch, so that a test can tell that
    /// every element was written (with the `test-hooks` feature).
    #[cfg(feature = "test-hooks")]
    pub poison: bool,
    /// Wait after each phase (upload, compute, readback) instead of overlapping chunks, so that
    /// [`Timings`] measure each phase alone (for benchmarks).
    pub serial: bool,
}

/// Rows per dispatch allowed by a storage binding size and a workgroup count per dimension,
/// for elements of `row_bytes`.
pub fn chunk_rows(max_binding: u64, max_workgroups: u32, row_bytes: u64) -> usize {
    let by_binding = max_binding / row_bytes;
    let by_dispatch = max_workgroups as u64 * WORKGROUP_SIZE as u64;
    by_binding.min(by_dispatch) as usize
}

fn entry<'a>(binding: u32, buffer: &'a wgpu::Buffer, size: Option<u64>) -> wgpu::BindGroupEntry<'a> {
    wgpu::BindGroupEntry {
        binding,
        resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
            buffer,
            offset: 0,
            size: size.and_then(wgpu::BufferSize::new),
        }),
    }
}
