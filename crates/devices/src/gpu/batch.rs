//! Batches: a stage run over chunks of orientations, two chunks in flight so that upload,
//! compute and readback overlap.

use super::{DEFAULT_CHUNK_ROWS, Gpu, RunOptions, Stage, Timings, WORKGROUP_SIZE, chunk_rows};
use crate::shader_abi::{self, ClampRow, ClassifyRow, JointData};
use bytemuck::Pod;
use std::time::Instant;
use swingtwist_core::Result;
use swingtwist_core::joint::Joint;

impl Gpu {
    /// Classifies chunks of orientations, handing each chunk's rows to `sink` in order.
    pub fn classify(
        &self,
        joint: &Joint,
        chunks: impl IntoIterator<Item = Result<Vec<[f32; 4]>>>,
        sink: impl FnMut(&[ClassifyRow]) -> Result<()>,
        options: RunOptions,
    ) -> Result<Timings> {
        self.run(Stage::Classify, joint, chunks, sink, options)
    }

    /// Clamps chunks of orientations, handing each chunk's rows to `sink` in order.
    pub fn clamp(
        &self,
        joint: &Joint,
        chunks: impl IntoIterator<Item = Result<Vec<[f32; 4]>>>,
        sink: impl FnMut(&[ClampRow]) -> Result<()>,
        options: RunOptions,
    ) -> Result<Timings> {
        self.run(Stage::Clamp, joint, chunks, sink, options)
    }

    /// The status words of chunks of orientations, no margins (see `shader_abi::WORD_*`).
    pub fn status(
        &self,
        joint: &Joint,
        chunks: impl IntoIterator<Item = Result<Vec<[f32; 4]>>>,
        sink: impl FnMut(&[u32]) -> Result<()>,
        options: RunOptions,
    ) -> Result<Timings> {
        self.run(Stage::Status, joint, chunks, sink, options)
    }

    /// Runs a stage over chunks of orientations, handing each chunk's results to `sink` in
    /// order; `Out` must be the stage's output element ([`ClassifyRow`] or `[f32; 4]`).
    pub fn run<Out: Pod>(
        &self,
        stage: Stage,
        joint: &Joint,
        chunks: impl IntoIterator<Item = Result<Vec<[f32; 4]>>>,
        mut sink: impl FnMut(&[Out]) -> Result<()>,
        options: RunOptions,
    ) -> Result<Timings> {
        let data = JointData::new(joint);
        let pipeline = &self.pipeline(stage, shader_abi::Variant::of(&data.limits))?;
        let out_size = std::mem::size_of::<Out>() as u64;
        let largest = chunk_rows(self.max_binding, self.max_workgroups, out_size.max(16));
        let max_rows = options.chunk_rows.unwrap_or(DEFAULT_CHUNK_ROWS).min(largest).max(1);
        let joint_buffers = self.joint_buffers(&data);
        let slots: Vec<Slot> = (0..2).map(|_| Slot::new(&self.device, max_rows as u64, out_size)).collect();
        let layout = pipeline.get_bind_group_layout(0);
        let mut timings = Timings::default();
        let mut pending: Option<(usize, usize, wgpu::SubmissionIndex)> = None;
        let mut next_slot = 0;
        for chunk in chunks {
            let chunk = chunk?;
            for part in chunk.chunks(max_rows) {
                let started = Instant::now();
                let slot = &slots[next_slot];
                let rows = part.len() as u64;
                self.queue.write_buffer(&slot.input, 0, bytemuck::cast_slice(part));
                #[cfg(feature = "test-hooks")]
                if options.poison {
                    self.queue.write_buffer(&slot.output, 0, &vec![0xff; (rows * out_size) as usize]);
                }
                if options.serial {
                    self.wait(self.queue.submit([]))?;
                    timings.upload_s += started.elapsed().as_secs_f64();
                }
                let started = Instant::now();
                let bind_group = self.joint_bind_group(
                    stage,
                    &layout,
                    &joint_buffers,
                    (&slot.input, Some(rows * 16)),
                    (&slot.output, Some(rows * out_size)),
                );
                let mut encoder = self.device.create_command_encoder(&Default::default());
                {
                    let mut pass = encoder.begin_compute_pass(&Default::default());
                    pass.set_pipeline(pipeline);
                    pass.set_bind_group(0, &bind_group, &[]);
                    pass.dispatch_workgroups((rows as u32).div_ceil(WORKGROUP_SIZE), 1, 1);
                }
                encoder.copy_buffer_to_buffer(&slot.output, 0, &slot.readback, 0, rows * out_size);
                let submission = self.queue.submit([encoder.finish()]);
                if options.serial {
                    self.wait(submission.clone())?;
                    timings.compute_s += started.elapsed().as_secs_f64();
                } else {
                    timings.upload_s += started.elapsed().as_secs_f64();
                }
                if let Some(previous) = pending.take() {
                    self.read_back(&slots[previous.0], previous.1, previous.2, &mut sink, &mut timings)?;
                }
                pending = Some((next_slot, part.len(), submission));
                next_slot = 1 - next_slot;
            }
        }
        if let Some(previous) = pending.take() {
            self.read_back(&slots[previous.0], previous.1, previous.2, &mut sink, &mut timings)?;
        }
        Ok(timings)
    }

    fn read_back<Out: Pod>(
        &self,
        slot: &Slot,
        rows: usize,
        submission: wgpu::SubmissionIndex,
        sink: &mut impl FnMut(&[Out]) -> Result<()>,
        timings: &mut Timings,
    ) -> Result<()> {
        let started = Instant::now();
        let bytes = (rows * std::mem::size_of::<Out>()) as u64;
        let result = self.read_mapped(&slot.readback, bytes, submission, |view| sink(bytemuck::cast_slice(view)))?;
        timings.readback_s += started.elapsed().as_secs_f64();
        result
    }
}

/// Buffers for one chunk in flight.
struct Slot {
    input: wgpu::Buffer,
    output: wgpu::Buffer,
    readback: wgpu::Buffer,
}

impl Slot {
    fn new(device: &wgpu::Device, rows: u64, out_size: u64) -> Slot {
        let buffer = |label: &str, size: u64, usage: wgpu::BufferUsages| {
            device.create_buffer(&wgpu::BufferDescriptor { label: Some(label), size, usage, mapped_at_creation: false })
        };
        Slot {
            input: buffer("orientations", rows * 16, wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST),
            output: buffer(
                "results",
                rows * out_size,
                wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC | wgpu::BufferUsages::COPY_DST,
            ),
            readback: buffer("readback", rows * out_size, wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST),
        }
    }
}
