//! The GPU batch evaluator: WGSL compute stages run through wgpu on any adapter, in chunks
//! that fit the adapter's limits, with upload, compute and readback of consecutive chunks
//! overlapped. It computes in f32 the function the f64 reference computes.

pub mod layout;
pub mod shaders;

use crate::joint::Joint;
use crate::{Error, Result};
use bytemuck::Pod;
use layout::{ClampRow, ClassifyRow, JointData};
use std::sync::mpsc;
use std::time::{Duration, Instant};
use wgpu::util::DeviceExt;

/// Invocations per workgroup in every stage (`@workgroup_size(64)`).
pub const WORKGROUP_SIZE: u32 = 64;

/// Rows per chunk unless the adapter allows fewer: 16 MiB of input per chunk, so that the
/// buffers in flight stay small beside the batch.
pub const DEFAULT_CHUNK_ROWS: usize = 1 << 20;

/// How long one chunk may take before the device is given up as hung.
const CHUNK_TIMEOUT: Duration = Duration::from_secs(300);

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

/// Status tallies of a volume run: `[randomization][status]` (random sampling uses row 0).
pub type Tallies = [[u64; 5]; crate::sampling::QMC_RANDOMIZATIONS as usize];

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
    pipelines: std::sync::Mutex<std::collections::HashMap<(Stage, layout::Variant), wgpu::ComputePipeline>>,
    /// Faults planted in the shaders, for tests of the checks ([`Gpu::with_planted_faults`]).
    faults: Vec<(String, String)>,
}

fn gpu_error(message: impl Into<String>) -> Error {
    Error::Gpu(message.into())
}

impl Gpu {
    /// The best adapter (a real GPU before a software one), or the first whose name contains
    /// `adapter` (case-insensitive); `WGPU_ADAPTER_NAME` in the environment acts as `adapter`
    /// when none is given.
    pub fn new(adapter: Option<&str>) -> Result<Gpu> {
        Gpu::with_limits(adapter, None)
    }

    /// As [`Self::new`], asking the device for `limits` instead of everything the adapter
    /// offers; limits the adapter cannot give are an error naming the adapter.
    pub fn with_limits(adapter: Option<&str>, limits: Option<wgpu::Limits>) -> Result<Gpu> {
        let env_filter = std::env::var("WGPU_ADAPTER_NAME").ok();
        let filter = adapter.or(env_filter.as_deref()).map(str::to_lowercase);
        let instance = wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
        let adapters = pollster::block_on(instance.enumerate_adapters(wgpu::Backends::all()));
        if adapters.is_empty() {
            return Err(gpu_error(
                "no GPU adapter found (on Debian or Ubuntu, `apt-get install mesa-vulkan-drivers` provides lavapipe, \
                 a software Vulkan adapter)",
            ));
        }
        let rank = |a: &wgpu::Adapter| match a.get_info().device_type {
            wgpu::DeviceType::DiscreteGpu => 0,
            wgpu::DeviceType::IntegratedGpu => 1,
            wgpu::DeviceType::VirtualGpu => 2,
            wgpu::DeviceType::Cpu => 3,
            wgpu::DeviceType::Other => 4,
        };
        let names: Vec<String> = adapters.iter().map(|a| a.get_info().name).collect();
        let adapter = adapters
            .into_iter()
            .filter(|a| filter.as_ref().is_none_or(|f| a.get_info().name.to_lowercase().contains(f)))
            .min_by_key(rank)
            .ok_or_else(|| {
                gpu_error(format!(
                    "no adapter's name contains `{}`; the adapters are: {}",
                    filter.as_deref().unwrap_or(""),
                    names.join(", ")
                ))
            })?;
        let info = adapter.get_info();
        let limits = limits.unwrap_or_else(|| adapter.limits());
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("swingtwist"),
            required_limits: limits.clone(),
            ..Default::default()
        }))
        .map_err(|e| gpu_error(format!("adapter {}: no device: {e}", info.name)))?;
        Ok(Gpu {
            pipelines: Default::default(),
            faults: Vec::new(),
            max_binding: limits.max_storage_buffer_binding_size,
            max_workgroups: limits.max_compute_workgroups_per_dimension,
            device,
            queue,
            info,
        })
    }

    /// This GPU with faults planted in its shaders: each `(text, replacement)` replaces every
    /// occurrence of `text` in every stage it builds. Only for the test that shows the agreement
    /// checks catch a wrong device (tests/planted_faults.rs).
    #[doc(hidden)]
    pub fn with_planted_faults(mut self, faults: &[(&str, &str)]) -> Gpu {
        self.faults = faults.iter().map(|&(text, replacement)| (text.into(), replacement.into())).collect();
        self.pipelines.get_mut().expect("the pipeline cache").clear();
        self
    }

    /// A stage's pipeline for a joint variant, compiled the first time it is asked for.
    fn pipeline(&self, stage: Stage, variant: layout::Variant) -> Result<wgpu::ComputePipeline> {
        if let Some(pipeline) = self.pipelines.lock().expect("the pipeline cache").get(&(stage, variant)) {
            return Ok(pipeline.clone());
        }
        let mut source = shaders::assemble(stage.name(), &variant)?;
        for (text, replacement) in &self.faults {
            source = source.replace(text.as_str(), replacement);
        }
        let scope = self.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let module = self.device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some(stage.name()),
            source: wgpu::ShaderSource::Wgsl(source.into()),
        });
        let pipeline = self.device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some(stage.name()),
            layout: None,
            module: &module,
            entry_point: Some("main"),
            compilation_options: Default::default(),
            cache: None,
        });
        if let Some(e) = pollster::block_on(scope.pop()) {
            return Err(gpu_error(format!("the {} stage failed to build: {e}", stage.name())));
        }
        self.pipelines.lock().expect("the pipeline cache").insert((stage, variant), pipeline.clone());
        Ok(pipeline)
    }

    /// The adapter's name, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
    pub fn adapter_name(&self) -> &str {
        &self.info.name
    }

    /// The most rows one dispatch takes: bounded by the storage binding size (16 bytes a row
    /// of input; stages with larger rows take fewer) and by the workgroups a dimension allows.
    pub fn max_chunk_rows(&self) -> usize {
        chunk_rows(self.max_binding, self.max_workgroups, 16)
    }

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

    /// The status words of chunks of orientations, no margins (see `layout::WORD_*`).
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
    pub(crate) fn run<Out: Pod>(
        &self,
        stage: Stage,
        joint: &Joint,
        chunks: impl IntoIterator<Item = Result<Vec<[f32; 4]>>>,
        mut sink: impl FnMut(&[Out]) -> Result<()>,
        options: RunOptions,
    ) -> Result<Timings> {
        let data = JointData::new(joint);
        let pipeline = &self.pipeline(stage, layout::Variant::of(&data.limits))?;
        let out_size = std::mem::size_of::<Out>() as u64;
        let largest = chunk_rows(self.max_binding, self.max_workgroups, out_size.max(16));
        let max_rows = options.chunk_rows.unwrap_or(DEFAULT_CHUNK_ROWS).min(largest).max(1);
        let [limits, vertices, samples] = self.joint_buffers(&data);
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
                if options.poison {
                    self.queue.write_buffer(&slot.output, 0, &vec![0xff; (rows * out_size) as usize]);
                }
                if options.serial {
                    self.wait(self.queue.submit([]))?;
                    timings.upload_s += started.elapsed().as_secs_f64();
                }
                let started = Instant::now();
                let bind_group = self.device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some(stage.name()),
                    layout: &layout,
                    entries: &[
                        entry(0, &limits, None),
                        entry(1, &vertices, None),
                        entry(2, &samples, None),
                        entry(3, &slot.input, Some(rows * 16)),
                        entry(4, &slot.output, Some(rows * out_size)),
                    ],
                });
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
        let (sender, receiver) = mpsc::channel();
        slot.readback.slice(..bytes).map_async(wgpu::MapMode::Read, move |r| drop(sender.send(r)));
        self.wait(submission)?;
        let mapped = receiver
            .recv_timeout(CHUNK_TIMEOUT)
            .map_err(|_| gpu_error("the readback buffer was never mapped (device lost?)"))?;
        mapped.map_err(|e| gpu_error(format!("reading results back failed: {e}")))?;
        let result = {
            let view = slot
                .readback
                .slice(..bytes)
                .get_mapped_range()
                .map_err(|e| gpu_error(format!("reading results back failed: {e}")))?;
            sink(bytemuck::cast_slice(&view))
        };
        slot.readback.unmap();
        timings.readback_s += started.elapsed().as_secs_f64();
        result
    }

    /// Samples `range` of the stream (`sampler`, `seed`), classifies every sample against
    /// `joint` and tallies statuses, all in the shader; `progress` hears of each dispatch's
    /// sample count.
    pub fn volume(
        &self,
        joint: &Joint,
        sampler: crate::sampling::Sampler,
        seed: u64,
        range: std::ops::Range<u64>,
        mut progress: impl FnMut(u64),
    ) -> Result<Tallies> {
        let mut total: Tallies = Default::default();
        self.over_stream(
            Stage::Volume,
            joint,
            sampler,
            seed,
            range,
            |_| 64 * 4,
            |_, n, words: &[u32]| {
                for (r, row) in total.iter_mut().enumerate() {
                    for (status, count) in row.iter_mut().enumerate() {
                        *count += words[8 * r + status] as u64;
                    }
                }
                progress(n);
            },
        )?;
        Ok(total)
    }

    /// One bit per sample of `range` (bit i of word i / 32, from the range's start, in
    /// dispatches of at most [`Self::max_dispatch_samples`]), set when the sample is valid
    /// against `joint`; `sink` receives each dispatch's first index and words.
    pub fn valid_mask(
        &self,
        joint: &Joint,
        sampler: crate::sampling::Sampler,
        seed: u64,
        range: std::ops::Range<u64>,
        mut sink: impl FnMut(u64, &[u32]),
    ) -> Result<()> {
        self.over_stream(
            Stage::Mask,
            joint,
            sampler,
            seed,
            range,
            |n| n.div_ceil(32) * 4,
            |first, _, words| sink(first, words),
        )
    }

    /// Samples per dispatch of the sampling stages (a multiple of 32).
    pub fn max_dispatch_samples(&self) -> u64 {
        self.max_workgroups as u64 * WORKGROUP_SIZE as u64
    }

    /// Runs a sampling stage over `range` in dispatches; `output_bytes(n)` sizes each
    /// dispatch's output buffer (cleared first), which `read(first, n, words)` then receives.
    #[allow(clippy::too_many_arguments)]
    fn over_stream(
        &self,
        stage: Stage,
        joint: &Joint,
        sampler: crate::sampling::Sampler,
        seed: u64,
        range: std::ops::Range<u64>,
        output_bytes: impl Fn(u64) -> u64,
        mut read: impl FnMut(u64, u64, &[u32]),
    ) -> Result<()> {
        let data = JointData::new(joint);
        let pipeline = &self.pipeline(stage, layout::Variant::of(&data.limits))?;
        let [limits, vertices, samples] = self.joint_buffers(&data);
        let params = self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("stream"),
            size: std::mem::size_of::<layout::StreamParams>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let per_dispatch = self.max_dispatch_samples() / 32 * 32;
        let layout = pipeline.get_bind_group_layout(0);
        let mut first = range.start;
        while first < range.end {
            let n = (range.end - first).min(per_dispatch);
            let bytes = output_bytes(n).max(4);
            let output = self.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(stage.name()),
                size: bytes,
                usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            });
            let bind_group = self.device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some(stage.name()),
                layout: &layout,
                entries: &[
                    entry(0, &limits, None),
                    entry(1, &vertices, None),
                    entry(2, &samples, None),
                    entry(3, &params, None),
                    entry(4, &output, None),
                ],
            });
            let (twists, directions) = sampler.grid_shape();
            let stream = layout::StreamParams {
                first: [first as u32, (first >> 32) as u32, seed as u32, (seed >> 32) as u32],
                counts: [n as u32, sampler.code(), twists, directions],
            };
            self.queue.write_buffer(&params, 0, bytemuck::bytes_of(&stream));
            let words: Vec<u32> =
                self.dispatch_and_read(pipeline, &bind_group, (n as u32).div_ceil(WORKGROUP_SIZE), &output, bytes)?;
            read(first, n, &words);
            first += n;
        }
        Ok(())
    }

    /// The quaternions of samples `first..first + n` of a stream, as the shaders draw them.
    pub fn samples(&self, sampler: crate::sampling::Sampler, seed: u64, first: u64, n: u32) -> Result<Vec<[f32; 4]>> {
        let pipeline = &self.pipeline(Stage::Sample, layout::Variant::default())?;
        let stream = layout::StreamParams {
            first: [first as u32, (first >> 32) as u32, seed as u32, (seed >> 32) as u32],
            counts: [n, sampler.code(), sampler.grid_shape().0, sampler.grid_shape().1],
        };
        let params = self.device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("stream"),
            contents: bytemuck::bytes_of(&stream),
            usage: wgpu::BufferUsages::UNIFORM,
        });
        let bytes = (n.max(1) as u64) * 16;
        let out = self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("samples"),
            size: bytes,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let layout = pipeline.get_bind_group_layout(0);
        let bind_group = self.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("sample"),
            layout: &layout,
            entries: &[entry(0, &params, None), entry(1, &out, None)],
        });
        let mut q: Vec<[f32; 4]> =
            self.dispatch_and_read(pipeline, &bind_group, n.div_ceil(WORKGROUP_SIZE), &out, bytes)?;
        q.truncate(n as usize);
        Ok(q)
    }

    /// Clears `output`, dispatches, and reads `bytes` of `output` back.
    fn dispatch_and_read<T: Pod>(
        &self,
        pipeline: &wgpu::ComputePipeline,
        bind_group: &wgpu::BindGroup,
        workgroups: u32,
        output: &wgpu::Buffer,
        bytes: u64,
    ) -> Result<Vec<T>> {
        let readback = self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size: bytes,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let mut encoder = self.device.create_command_encoder(&Default::default());
        encoder.clear_buffer(output, 0, None);
        {
            let mut pass = encoder.begin_compute_pass(&Default::default());
            pass.set_pipeline(pipeline);
            pass.set_bind_group(0, bind_group, &[]);
            pass.dispatch_workgroups(workgroups, 1, 1);
        }
        encoder.copy_buffer_to_buffer(output, 0, &readback, 0, bytes);
        let submission = self.queue.submit([encoder.finish()]);
        let (sender, receiver) = mpsc::channel();
        readback.slice(..).map_async(wgpu::MapMode::Read, move |r| drop(sender.send(r)));
        self.wait(submission)?;
        receiver
            .recv_timeout(CHUNK_TIMEOUT)
            .map_err(|_| gpu_error("the readback buffer was never mapped (device lost?)"))?
            .map_err(|e| gpu_error(format!("reading results back failed: {e}")))?;
        let view = readback
            .slice(..)
            .get_mapped_range()
            .map_err(|e| gpu_error(format!("reading results back failed: {e}")))?;
        Ok(bytemuck::cast_slice(&view).to_vec())
    }

    /// The joint's limits, vertices and twist samples on the device (bindings 0, 1, 2).
    fn joint_buffers(&self, data: &JointData) -> [wgpu::Buffer; 3] {
        let init = |label: &str, contents: &[u8], usage: wgpu::BufferUsages| {
            self.device.create_buffer_init(&wgpu::util::BufferInitDescriptor { label: Some(label), contents, usage })
        };
        [
            init("limits", bytemuck::bytes_of(&data.limits), wgpu::BufferUsages::UNIFORM),
            init("swing data", bytemuck::cast_slice(&data.swing_data), wgpu::BufferUsages::STORAGE),
            init("twist samples", bytemuck::cast_slice(&data.samples), wgpu::BufferUsages::STORAGE),
        ]
    }

    fn wait(&self, submission: wgpu::SubmissionIndex) -> Result<()> {
        self.device
            .poll(wgpu::PollType::Wait { submission_index: Some(submission), timeout: Some(CHUNK_TIMEOUT) })
            .map(drop)
            .map_err(|e| gpu_error(format!("the device did not finish a chunk: {e}")))
    }
}

/// Options of a run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RunOptions {
    /// Rows per dispatch, at most what the adapter allows ([`Gpu::max_chunk_rows`]); default
    /// [`DEFAULT_CHUNK_ROWS`].
    pub chunk_rows: Option<usize>,
    /// Fill output buffers with 0xFF bytes before each dispatch, so that a test can tell that
    /// every element was written.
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
