//! Where batches run (the GPU, or the f64 reference on all CPU threads) and running them
//! chunk by chunk from a reader to a sink.

use crate::gpu::{Gpu, RunOptions, Timings};
use crate::io::OrientationReader;
use crate::joint::{Classification, Joint};
use crate::Result;

/// Which device to use.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Device {
    /// A GPU adapter when one can be created, else the CPU.
    Auto,
    /// A GPU adapter, or an error.
    Gpu,
    /// The CPU.
    Cpu,
}

/// Rows per chunk on the CPU.
const CPU_CHUNK_ROWS: usize = 1 << 18;

/// A chosen device, ready to run batches.
pub struct Evaluator {
    gpu: Option<Gpu>,
    fallback: Option<String>,
    options: RunOptions,
}

impl Evaluator {
    /// Chooses the device; `adapter` picks a GPU adapter by a substring of its name.
    pub fn new(device: Device, adapter: Option<&str>) -> Result<Evaluator> {
        let (gpu, fallback) = match device {
            Device::Cpu => (None, None),
            Device::Gpu => (Some(Gpu::new(adapter)?), None),
            Device::Auto => match Gpu::new(adapter) {
                Ok(gpu) => (Some(gpu), None),
                Err(e) => (None, Some(e.to_string())),
            },
        };
        Ok(Evaluator { gpu, fallback, options: RunOptions::default() })
    }

    /// An evaluator on a GPU already set up, with run options (chunk size, poisoning).
    pub fn with_gpu(gpu: Gpu, options: RunOptions) -> Evaluator {
        Evaluator { gpu: Some(gpu), fallback: None, options }
    }

    /// Why `Device::Auto` fell back to the CPU, if it did.
    pub fn fallback_reason(&self) -> Option<&str> {
        self.fallback.as_deref()
    }

    /// "gpu" or "cpu".
    pub fn device_name(&self) -> &'static str {
        if self.gpu.is_some() { "gpu" } else { "cpu" }
    }

    /// The GPU adapter's name, when on the GPU.
    pub fn adapter_name(&self) -> Option<&str> {
        self.gpu.as_ref().map(Gpu::adapter_name)
    }

    fn chunk_rows(&self) -> usize {
        match &self.gpu {
            Some(gpu) => self.options.chunk_rows.unwrap_or(crate::gpu::DEFAULT_CHUNK_ROWS).min(gpu.max_chunk_rows()),
            None => CPU_CHUNK_ROWS,
        }
    }

    /// Classifies every quaternion of `reader`, handing results to `sink` chunk by chunk.
    pub fn classify(
        &self,
        joint: &Joint,
        reader: &mut OrientationReader,
        mut sink: impl FnMut(&[Classification]) -> Result<()>,
    ) -> Result<Timings> {
        let rows = self.chunk_rows();
        match &self.gpu {
            None => {
                while let Some(chunk) = reader.next_chunk(rows)? {
                    sink(&joint.classify_all(&chunk))?;
                }
                Ok(Timings::default())
            }
            Some(gpu) => {
                let chunks = std::iter::from_fn(|| reader.next_chunk(rows).transpose()).map(|c| c.map(to_f32));
                let sink = |out: &[crate::gpu::layout::ClassifyRow]| {
                    let converted = out.iter().map(|r| r.to_classification()).collect::<Result<Vec<_>>>()?;
                    sink(&converted)
                };
                gpu.classify(joint, chunks, sink, self.options)
            }
        }
    }

    /// Clamps every quaternion of `reader`, handing results to `sink` chunk by chunk.
    pub fn clamp(
        &self,
        joint: &Joint,
        reader: &mut OrientationReader,
        mut sink: impl FnMut(&[[f64; 4]]) -> Result<()>,
    ) -> Result<Timings> {
        let rows = self.chunk_rows();
        match &self.gpu {
            None => {
                while let Some(chunk) = reader.next_chunk(rows)? {
                    sink(&joint.clamp_all(&chunk))?;
                }
                Ok(Timings::default())
            }
            Some(gpu) => {
                let chunks = std::iter::from_fn(|| reader.next_chunk(rows).transpose()).map(|c| c.map(to_f32));
                let sink = |out: &[[f32; 4]]| {
                    let converted: Vec<[f64; 4]> = out.iter().map(|q| q.map(f64::from)).collect();
                    sink(&converted)
                };
                gpu.clamp(joint, chunks, sink, self.options)
            }
        }
    }
}

/// The f32 quaternions the GPU evaluates.
pub fn to_f32(chunk: Vec<[f64; 4]>) -> Vec<[f32; 4]> {
    chunk.into_iter().map(|q| q.map(|c| c as f32)).collect()
}
