//! The adapter and device of a run, and the stages' pipelines, built once.

use super::{CHUNK_TIMEOUT, Gpu, Stage, chunk_rows, entry, shaders};
use crate::shader_abi::{self, JointData};
use swingtwist_core::{Error, Result};
use wgpu::util::DeviceExt;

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

    /// The best hardware adapter (discrete, integrated or virtual GPU), `None` when there is
    /// none (a software one such as lavapipe runs on the CPU's own cores, slower than the fast
    /// CPU path), an error when one is there but gives no device.
    pub fn hardware() -> Result<Option<Gpu>> {
        match pick_adapter(None, true) {
            Ok(adapter) => Gpu::on_adapter(adapter, None).map(Some),
            Err(_) => Ok(None),
        }
    }

    /// As [`Self::new`], asking the device for `limits` instead of everything the adapter
    /// offers; limits the adapter cannot give are an error naming the adapter.
    pub fn with_limits(adapter: Option<&str>, limits: Option<wgpu::Limits>) -> Result<Gpu> {
        let env_filter = std::env::var("WGPU_ADAPTER_NAME").ok();
        Gpu::on_adapter(pick_adapter(adapter.or(env_filter.as_deref()), false)?, limits)
    }

    fn on_adapter(adapter: wgpu::Adapter, limits: Option<wgpu::Limits>) -> Result<Gpu> {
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
            #[cfg(feature = "test-hooks")]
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
    /// checks catch a wrong device (tests/planted_faults.rs); with the `test-hooks` feature.
    #[cfg(feature = "test-hooks")]
    pub fn with_planted_faults(mut self, faults: &[(&str, &str)]) -> Gpu {
        self.faults = faults.iter().map(|&(text, replacement)| (text.into(), replacement.into())).collect();
        self.pipelines.get_mut().expect("the pipeline cache").clear();
        self
    }

    /// A stage's pipeline for a joint variant, compiled the first time it is asked for.
    pub(super) fn pipeline(&self, stage: Stage, variant: shader_abi::Variant) -> Result<wgpu::ComputePipeline> {
        if let Some(pipeline) = self.pipelines.lock().expect("the pipeline cache").get(&(stage, variant)) {
            return Ok(pipeline.clone());
        }
        #[cfg_attr(not(feature = "test-hooks"), allow(unused_mut))]
        let mut source = shaders::assemble(stage.name(), &variant)?;
        #[cfg(feature = "test-hooks")]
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

    /// The joint's limits, vertices and twist samples on the device (bindings 0, 1, 2).
    /// A joint stage's bind group: the joint's three buffers (bindings 0 to 2), then the
    /// stage's input and output (3 and 4), each bound whole or to `size` bytes.
    pub(super) fn joint_bind_group(
        &self,
        stage: Stage,
        layout: &wgpu::BindGroupLayout,
        [limits, vertices, samples]: &[wgpu::Buffer; 3],
        (input, input_size): (&wgpu::Buffer, Option<u64>),
        (output, output_size): (&wgpu::Buffer, Option<u64>),
    ) -> wgpu::BindGroup {
        self.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some(stage.name()),
            layout,
            entries: &[
                entry(0, limits, None),
                entry(1, vertices, None),
                entry(2, samples, None),
                entry(3, input, input_size),
                entry(4, output, output_size),
            ],
        })
    }

    /// Maps the first `bytes` of `readback` once `submission` is done, hands them to `read`,
    /// and unmaps: the one readback of every stage.
    pub(super) fn read_mapped<R>(
        &self,
        readback: &wgpu::Buffer,
        bytes: u64,
        submission: wgpu::SubmissionIndex,
        read: impl FnOnce(&[u8]) -> R,
    ) -> Result<R> {
        let (sender, receiver) = std::sync::mpsc::channel();
        readback.slice(..bytes).map_async(wgpu::MapMode::Read, move |r| drop(sender.send(r)));
        self.wait(submission)?;
        receiver
            .recv_timeout(CHUNK_TIMEOUT)
            .map_err(|_| gpu_error("the readback buffer was never mapped (device lost?)"))?
            .map_err(|e| gpu_error(format!("reading results back failed: {e}")))?;
        let result = {
            let view = readback
                .slice(..bytes)
                .get_mapped_range()
                .map_err(|e| gpu_error(format!("reading results back failed: {e}")))?;
            read(&view)
        };
        readback.unmap();
        Ok(result)
    }

    pub(super) fn joint_buffers(&self, data: &JointData) -> [wgpu::Buffer; 3] {
        let init = |label: &str, contents: &[u8], usage: wgpu::BufferUsages| {
            self.device.create_buffer_init(&wgpu::util::BufferInitDescriptor { label: Some(label), contents, usage })
        };
        [
            init("limits", bytemuck::bytes_of(&data.limits), wgpu::BufferUsages::UNIFORM),
            init("swing data", bytemuck::cast_slice(&data.swing_data), wgpu::BufferUsages::STORAGE),
            init("twist samples", bytemuck::cast_slice(&data.samples), wgpu::BufferUsages::STORAGE),
        ]
    }

    pub(super) fn wait(&self, submission: wgpu::SubmissionIndex) -> Result<()> {
        self.device
            .poll(wgpu::PollType::Wait { submission_index: Some(submission), timeout: Some(CHUNK_TIMEOUT) })
            .map(drop)
            .map_err(|e| gpu_error(format!("the device did not finish a chunk: {e}")))
    }
}

/// The best adapter whose name contains `filter` (case-insensitive): a discrete GPU before an
/// integrated, a virtual, then a software one; only hardware ones where `hardware_only`.
fn pick_adapter(filter: Option<&str>, hardware_only: bool) -> Result<wgpu::Adapter> {
    let filter = filter.map(str::to_lowercase);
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
    let hardware = |a: &wgpu::Adapter| rank(a) <= 2;
    adapters
        .into_iter()
        .filter(|a| filter.as_ref().is_none_or(|f| a.get_info().name.to_lowercase().contains(f)))
        .filter(|a| !hardware_only || hardware(a))
        .min_by_key(rank)
        .ok_or_else(|| match &filter {
            Some(f) => gpu_error(format!("no adapter's name contains `{f}`; the adapters are: {}", names.join(", "))),
            None => gpu_error(format!("no hardware GPU adapter (the adapters are: {})", names.join(", "))),
        })
}
