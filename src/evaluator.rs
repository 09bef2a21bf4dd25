//! Where batches run (the GPU, the fast f32 CPU path, or the f64 reference, both on all CPU
//! threads) and running them chunk by chunk from a reader to a sink.

use crate::Result;
use crate::cpu::CpuTwin;
use crate::gpu::layout::ClassifyRow;
use crate::gpu::{Gpu, RunOptions, Stage, Timings};
use crate::io::OrientationReader;
use crate::joint::{Classification, Joint};

/// Which device to use.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Device {
    /// A GPU adapter when one can be created, else the fast CPU path.
    Auto,
    /// A GPU adapter, or an error.
    Gpu,
    /// The fast CPU path: the f32 twin of the shaders on all threads.
    Cpu,
    /// The f64 reference on all threads.
    Reference,
}

/// What runs the batches.
enum Backend {
    Gpu(Box<Gpu>),
    Twin,
    Reference,
}

/// Rows per chunk on the CPU.
const CPU_CHUNK_ROWS: usize = 1 << 18;

/// A chosen device, ready to run batches.
pub struct Evaluator {
    backend: Backend,
    fallback: Option<String>,
    options: RunOptions,
}

impl Evaluator {
    /// Chooses the device; `adapter` picks a GPU adapter by a substring of its name.
    pub fn new(device: Device, adapter: Option<&str>) -> Result<Evaluator> {
        let (backend, fallback) = match device {
            Device::Cpu => (Backend::Twin, None),
            Device::Reference => (Backend::Reference, None),
            Device::Gpu => (Backend::Gpu(Box::new(Gpu::new(adapter)?)), None),
            Device::Auto => match Gpu::new(adapter) {
                Ok(gpu) => (Backend::Gpu(Box::new(gpu)), None),
                Err(e) => (Backend::Twin, Some(e.to_string())),
            },
        };
        Ok(Evaluator { backend, fallback, options: RunOptions::default() })
    }

    /// An evaluator on a GPU already set up, with run options (chunk size, poisoning).
    pub fn with_gpu(gpu: Gpu, options: RunOptions) -> Evaluator {
        Evaluator { backend: Backend::Gpu(Box::new(gpu)), fallback: None, options }
    }

    /// Why `Device::Auto` fell back to the CPU, if it did.
    pub fn fallback_reason(&self) -> Option<&str> {
        self.fallback.as_deref()
    }

    /// "gpu", "cpu" (the fast f32 path) or "reference" (f64).
    pub fn device_name(&self) -> &'static str {
        match self.backend {
            Backend::Gpu(_) => "gpu",
            Backend::Twin => "cpu",
            Backend::Reference => "reference",
        }
    }

    /// The GPU adapter's name, when on the GPU.
    pub fn adapter_name(&self) -> Option<&str> {
        match &self.backend {
            Backend::Gpu(gpu) => Some(gpu.adapter_name()),
            _ => None,
        }
    }

    fn chunk_rows(&self) -> usize {
        match &self.backend {
            Backend::Gpu(gpu) => {
                self.options.chunk_rows.unwrap_or(crate::gpu::DEFAULT_CHUNK_ROWS).min(gpu.max_chunk_rows())
            }
            _ => CPU_CHUNK_ROWS,
        }
    }

    /// Classifies every quaternion of `reader`, handing results to `sink` chunk by chunk.
    pub fn classify(
        &self,
        joint: &Joint,
        reader: &mut OrientationReader,
        mut sink: impl FnMut(&[Classification]) -> Result<()>,
    ) -> Result<Timings> {
        self.run::<ClassifyOp>(joint, reader, |rows| sink(&rows))
    }

    /// Clamps every quaternion of `reader`, handing results to `sink` chunk by chunk.
    pub fn clamp(
        &self,
        joint: &Joint,
        reader: &mut OrientationReader,
        mut sink: impl FnMut(&[[f64; 4]]) -> Result<()>,
    ) -> Result<Timings> {
        self.run::<ClampOp>(joint, reader, |rows| sink(&rows))
    }

    /// The status and singular flag of every quaternion of `reader`, no margins (NaN in the
    /// classifications handed to `sink`).
    pub fn status(
        &self,
        joint: &Joint,
        reader: &mut OrientationReader,
        mut sink: impl FnMut(&[Classification]) -> Result<()>,
    ) -> Result<Timings> {
        self.run::<StatusOp>(joint, reader, |rows| sink(&rows))
    }

    /// Classifies the quaternions of a slice.
    pub fn classify_slice(&self, joint: &Joint, qs: &[[f64; 4]]) -> Result<Vec<Classification>> {
        self.run_slice::<ClassifyOp>(joint, qs)
    }

    /// Clamps the quaternions of a slice.
    pub fn clamp_slice(&self, joint: &Joint, qs: &[[f64; 4]]) -> Result<Vec<[f64; 4]>> {
        self.run_slice::<ClampOp>(joint, qs)
    }

    fn run_slice<O: Op>(&self, joint: &Joint, qs: &[[f64; 4]]) -> Result<Vec<O::Host>> {
        let mut out = Vec::with_capacity(qs.len());
        let chunks = qs.chunks(self.chunk_rows()).map(|c| Ok(c.to_vec()));
        self.run_chunks::<O>(joint, chunks, |rows| {
            out.extend(rows);
            Ok(())
        })?;
        Ok(out)
    }

    fn run<O: Op>(
        &self,
        joint: &Joint,
        reader: &mut OrientationReader,
        sink: impl FnMut(Vec<O::Host>) -> Result<()>,
    ) -> Result<Timings> {
        let rows = self.chunk_rows();
        self.run_chunks::<O>(joint, std::iter::from_fn(|| reader.next_chunk(rows).transpose()), sink)
    }

    fn run_chunks<O: Op>(
        &self,
        joint: &Joint,
        chunks: impl Iterator<Item = Result<Vec<[f64; 4]>>>,
        mut sink: impl FnMut(Vec<O::Host>) -> Result<()>,
    ) -> Result<Timings> {
        match &self.backend {
            Backend::Reference => {
                for chunk in chunks {
                    sink(O::on_reference(joint, &chunk?))?;
                }
                Ok(Timings::default())
            }
            Backend::Twin => {
                let twin = CpuTwin::new(joint);
                for chunk in chunks {
                    let out = O::on_twin(&twin, &to_f32(chunk?));
                    sink(out.iter().map(O::to_host).collect::<Result<Vec<_>>>()?)?;
                }
                Ok(Timings::default())
            }
            Backend::Gpu(gpu) => {
                let sink = |out: &[O::Gpu]| sink(out.iter().map(O::to_host).collect::<Result<Vec<_>>>()?);
                gpu.run(O::STAGE, joint, chunks.map(|c| c.map(to_f32)), sink, self.options)
            }
        }
    }
}

impl Evaluator {
    /// Samples `range` of the stream (`sampler`, `seed`) and tallies statuses against `joint`;
    /// `progress` hears of sample counts as they are done.
    pub fn volume(
        &self,
        joint: &Joint,
        sampler: crate::sampling::Sampler,
        seed: u64,
        range: std::ops::Range<u64>,
        progress: impl Fn(u64) + Sync,
    ) -> Result<crate::gpu::Tallies> {
        match &self.backend {
            Backend::Gpu(gpu) => gpu.volume(joint, sampler, seed, range, progress),
            Backend::Twin => Ok(CpuTwin::new(joint).tally(sampler, seed, range, progress)),
            Backend::Reference => Ok(crate::volume::tally_cpu(joint, sampler, seed, range, progress)),
        }
    }

    /// Counts the samples of `range` valid in `a`, in `b`, in both.
    pub fn compare(
        &self,
        a: &Joint,
        b: &Joint,
        sampler: crate::sampling::Sampler,
        seed: u64,
        range: std::ops::Range<u64>,
    ) -> Result<crate::volume::Comparison> {
        let gpu = match &self.backend {
            Backend::Gpu(gpu) => gpu,
            Backend::Twin => return Ok(CpuTwin::new(a).compare(&CpuTwin::new(b), sampler, seed, range)),
            Backend::Reference => return Ok(crate::volume::compare_cpu(a, b, sampler, seed, range)),
        };
        // Blocks of 2^28 samples keep the two masks at 32 MiB each.
        let mut comparison = crate::volume::Comparison::default();
        let mut start = range.start;
        while start < range.end {
            let end = range.end.min(start + (1 << 28));
            let mask = |joint: &Joint| -> Result<Vec<u32>> {
                let mut words = Vec::new();
                gpu.valid_mask(joint, sampler, seed, start..end, |_, w| words.extend_from_slice(w))?;
                Ok(words)
            };
            let (first, second) = (mask(a)?, mask(b)?);
            for (k, (x, y)) in first.iter().zip(&second).enumerate() {
                let count = (end - start - 32 * k as u64).min(32) as u32;
                comparison.add_words(*x, *y, count);
            }
            start = end;
        }
        Ok(comparison)
    }
}

/// An operation as every backend does it: the GPU stage and output element, the CPU twin's
/// (the same element) and the reference's.
trait Op {
    const STAGE: Stage;
    type Gpu: bytemuck::Pod;
    type Host;
    fn on_reference(joint: &Joint, chunk: &[[f64; 4]]) -> Vec<Self::Host>;
    fn on_twin(twin: &CpuTwin, chunk: &[[f32; 4]]) -> Vec<Self::Gpu>;
    fn to_host(out: &Self::Gpu) -> Result<Self::Host>;
}

struct ClassifyOp;

impl Op for ClassifyOp {
    const STAGE: Stage = Stage::Classify;
    type Gpu = ClassifyRow;
    type Host = Classification;
    fn on_reference(joint: &Joint, chunk: &[[f64; 4]]) -> Vec<Classification> {
        joint.classify_all(chunk)
    }
    fn on_twin(twin: &CpuTwin, chunk: &[[f32; 4]]) -> Vec<ClassifyRow> {
        twin.classify(chunk)
    }
    fn to_host(out: &ClassifyRow) -> Result<Classification> {
        out.to_classification()
    }
}

struct ClampOp;

impl Op for ClampOp {
    const STAGE: Stage = Stage::Clamp;
    type Gpu = [f32; 4];
    type Host = [f64; 4];
    fn on_reference(joint: &Joint, chunk: &[[f64; 4]]) -> Vec<[f64; 4]> {
        joint.clamp_all(chunk)
    }
    fn on_twin(twin: &CpuTwin, chunk: &[[f32; 4]]) -> Vec<[f32; 4]> {
        twin.clamp(chunk)
    }
    fn to_host(out: &[f32; 4]) -> Result<[f64; 4]> {
        Ok(out.map(f64::from))
    }
}

struct StatusOp;

impl Op for StatusOp {
    const STAGE: Stage = Stage::Status;
    type Gpu = u32;
    type Host = Classification;
    fn on_reference(joint: &Joint, chunk: &[[f64; 4]]) -> Vec<Classification> {
        use rayon::prelude::*;
        chunk.par_iter().with_min_len(256).map(|&q| joint.status_classification(q)).collect()
    }
    fn on_twin(twin: &CpuTwin, chunk: &[[f32; 4]]) -> Vec<u32> {
        twin.status(chunk)
    }
    fn to_host(out: &u32) -> Result<Classification> {
        ClassifyRow { status: out & 0xff, singular: out >> 8, swing_margin: f32::NAN, twist_margin: f32::NAN }
            .to_classification()
    }
}

/// The f32 quaternions the GPU evaluates. A quaternion whose largest component lies outside
/// [2^-60, 2^60] is normalized in f64 first, so that scales f32 cannot hold (float64 inputs of
/// 1e300 or 1e-300, denormals that a GPU may flush to zero) keep their orientation; others are
/// rounded as they are (the shader is scale-invariant), so f32-exact inputs reach it bit for
/// bit. Zero, NaN and infinite quaternions pass unchanged and stay invalid.
pub fn to_f32(chunk: Vec<[f64; 4]>) -> Vec<[f32; 4]> {
    const SAFE: std::ops::RangeInclusive<f64> = 8.673617379884035e-19..=1.152921504606847e18;
    chunk
        .into_iter()
        .map(|q| {
            let largest = q.iter().fold(0.0_f64, |m, c| m.max(c.abs()));
            let q = if SAFE.contains(&largest) {
                q
            } else {
                crate::swing_twist::normalize_quat(q).map_or(q, |u| u.to_array())
            };
            q.map(|c| c as f32)
        })
        .collect()
}
