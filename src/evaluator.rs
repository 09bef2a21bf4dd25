//! Where batches run (the GPU, the fast f32 CPU path, or the f64 reference, both on all CPU
//! threads) and running them chunk by chunk from a reader to a sink.
//!
//! Why one file: each operation's one dispatch over the backends, in one place; a backend
//! interface that each backend implements in its own module would split it (not yet done).

use crate::Result;
use crate::cpu::{CpuTwin, TwinFaults};
use crate::fast::FastLanes;
use crate::finish::{self, Clamped, Precision};
use crate::gpu::{Gpu, RunOptions, Stage, Timings};
use crate::gradient::Gradients;
use crate::io::OrientationReader;
use crate::joint::{Classification, Joint};
use crate::layout::{ClampRow, ClassifyRow};
use rayon::prelude::*;

/// Which device to use.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Device {
    /// A GPU adapter when one can be created, else the fast CPU path.
    Auto,
    /// A GPU adapter, or an error.
    Gpu,
    /// The fast CPU path on all threads: the f64 lanes where the model has them (see
    /// [`crate::fast`]), else the f32 twin of the shaders, finished on the host.
    Cpu,
    /// The f64 reference on all threads.
    Reference,
}

/// What runs the batches.
enum Backend {
    Gpu(Box<Gpu>),
    /// The fast CPU path: the f64 lanes where the model has them unless `twin_alone` (tests and
    /// fuzzing), else the f32 twin, with `faults` planted in it (tests only).
    Twin {
        twin_alone: bool,
        faults: TwinFaults,
    },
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
            Device::Cpu => (Backend::Twin { twin_alone: false, faults: TwinFaults::default() }, None),
            Device::Reference => (Backend::Reference, None),
            Device::Gpu => (Backend::Gpu(Box::new(Gpu::new(adapter)?)), None),
            Device::Auto => match Gpu::new(adapter) {
                Ok(gpu) => (Backend::Gpu(Box::new(gpu)), None),
                Err(e) => (Backend::Twin { twin_alone: false, faults: TwinFaults::default() }, Some(e.to_string())),
            },
        };
        Ok(Evaluator { backend, fallback, options: RunOptions::default() })
    }

    /// An evaluator on a GPU already set up, with run options (chunk size, poisoning).
    pub fn with_gpu(gpu: Gpu, options: RunOptions) -> Evaluator {
        Evaluator { backend: Backend::Gpu(Box::new(gpu)), fallback: None, options }
    }

    /// The fast CPU path on its f32 twin alone (the f64 lanes not used), for the tests and the
    /// fuzzer to reach the twin on every model; `faults` planted in it for the test that the
    /// agreement checks catch a wrong twin (none: `TwinFaults::default()`).
    #[doc(hidden)]
    pub fn on_twin(faults: TwinFaults) -> Evaluator {
        Evaluator {
            backend: Backend::Twin { twin_alone: true, faults },
            fallback: None,
            options: RunOptions::default(),
        }
    }

    /// The GPU, when the batches run on one.
    pub fn gpu(&self) -> Option<&Gpu> {
        match &self.backend {
            Backend::Gpu(gpu) => Some(gpu),
            _ => None,
        }
    }

    /// Why `Device::Auto` fell back to the CPU, if it did.
    pub fn fallback_reason(&self) -> Option<&str> {
        self.fallback.as_deref()
    }

    /// "gpu", "cpu" (the fast CPU path) or "reference" (f64); "cpu (the twin alone)" for
    /// [`Self::on_twin`].
    pub fn device_name(&self) -> &'static str {
        match self.backend {
            Backend::Gpu(_) => "gpu",
            Backend::Twin { twin_alone: false, .. } => "cpu",
            Backend::Twin { twin_alone: true, .. } => "cpu (the twin alone)",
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
        self.run::<ClassifyOp>(joint, reader, Precision::F64, |rows| sink(&rows))
    }

    /// Classifies every quaternion of `reader` with the margins' gradients. These come from
    /// the f64 reference on every device: f32 resolves the direction to the nearest boundary
    /// point only to about δt·|b′|/sin g (a few 1e-6 rad), coarser than the gradients promise.
    pub fn classify_with_gradients(
        &self,
        joint: &Joint,
        reader: &mut OrientationReader,
        mut sink: impl FnMut(&[(Classification, Gradients)]) -> Result<()>,
    ) -> Result<Timings> {
        let rows = self.chunk_rows();
        while let Some(chunk) = reader.next_chunk(rows)? {
            sink(&gradients_on_all_threads(joint, &chunk))?;
        }
        Ok(Timings::default())
    }

    /// Clamps every quaternion of `reader` to `precision`, handing each input's status and
    /// clamped orientation to `sink` chunk by chunk.
    pub fn clamp(
        &self,
        joint: &Joint,
        reader: &mut OrientationReader,
        precision: Precision,
        mut sink: impl FnMut(&[Clamped]) -> Result<()>,
    ) -> Result<Timings> {
        if status_then_lanes(joint) {
            self.run::<StatusThenLanesClampOp>(joint, reader, precision, |rows| sink(&rows))
        } else {
            self.run::<ClampOp>(joint, reader, precision, |rows| sink(&rows))
        }
    }

    /// The status and singular flag of every quaternion of `reader`, no margins (NaN in the
    /// classifications handed to `sink`).
    pub fn status(
        &self,
        joint: &Joint,
        reader: &mut OrientationReader,
        mut sink: impl FnMut(&[Classification]) -> Result<()>,
    ) -> Result<Timings> {
        self.run::<StatusOp>(joint, reader, Precision::F64, |rows| sink(&rows))
    }

    /// Classifies the quaternions of a slice.
    pub fn classify_slice(&self, joint: &Joint, qs: &[[f64; 4]]) -> Result<Vec<Classification>> {
        self.run_slice::<ClassifyOp>(joint, qs, Precision::F64)
    }

    /// Classifies the quaternions of a slice with the margins' gradients (from the reference,
    /// as [`Self::classify_with_gradients`]).
    pub fn gradients_slice(&self, joint: &Joint, qs: &[[f64; 4]]) -> Result<Vec<(Classification, Gradients)>> {
        Ok(gradients_on_all_threads(joint, qs))
    }

    /// The device stage that a clamp of `joint` runs on an f32 device: the clamp stage, or the
    /// status stage where the model has f64 lanes, which clamp every row not valid as input.
    pub fn clamp_stage(joint: &Joint) -> Stage {
        if status_then_lanes(joint) { Stage::Status } else { Stage::Clamp }
    }

    /// Clamps the quaternions of a slice to `precision`.
    pub fn clamp_slice(&self, joint: &Joint, qs: &[[f64; 4]], precision: Precision) -> Result<Vec<[f64; 4]>> {
        let clamped = if status_then_lanes(joint) {
            self.run_slice::<StatusThenLanesClampOp>(joint, qs, precision)?
        } else {
            self.run_slice::<ClampOp>(joint, qs, precision)?
        };
        Ok(clamped.into_iter().map(|(_, _, q)| q).collect())
    }

    /// The statuses (and singular flags) of the quaternions of a slice.
    pub fn status_slice(&self, joint: &Joint, qs: &[[f64; 4]]) -> Result<Vec<Classification>> {
        self.run_slice::<StatusOp>(joint, qs, Precision::F64)
    }

    fn run_slice<O: Op>(&self, joint: &Joint, qs: &[[f64; 4]], precision: Precision) -> Result<Vec<O::Host>> {
        // Off the GPU the slice is one chunk, whose results are the output as they come: no
        // copy of the input, none of the results.
        if !matches!(self.backend, Backend::Gpu(_)) {
            let mut out = Vec::new();
            self.run_chunks::<O, _>(joint, std::iter::once(Ok(qs)), precision, |rows| {
                out = rows;
                Ok(())
            })?;
            return Ok(out);
        }
        let mut out = Vec::with_capacity(qs.len());
        self.run_chunks::<O, _>(joint, qs.chunks(self.chunk_rows()).map(Ok), precision, |rows| {
            out.extend(rows);
            Ok(())
        })?;
        Ok(out)
    }

    fn run<O: Op>(
        &self,
        joint: &Joint,
        reader: &mut OrientationReader,
        precision: Precision,
        sink: impl FnMut(Vec<O::Host>) -> Result<()>,
    ) -> Result<Timings> {
        let rows = self.chunk_rows();
        self.run_chunks::<O, _>(joint, std::iter::from_fn(|| reader.next_chunk(rows).transpose()), precision, sink)
    }

    fn run_chunks<O: Op, C: std::ops::Deref<Target = [[f64; 4]]>>(
        &self,
        joint: &Joint,
        chunks: impl Iterator<Item = Result<C>>,
        precision: Precision,
        mut sink: impl FnMut(Vec<O::Host>) -> Result<()>,
    ) -> Result<Timings> {
        // The device's rows finished on the host; the rows the device's values cannot give
        // are the reference's, from its f64 lanes where the model has them.
        let lanes = FastLanes::new(joint);
        let finish = |raw: &[[f64; 4]], rows: &[O::Device]| -> Vec<O::Host> {
            let Some(lanes) = &lanes else {
                return raw
                    .par_iter()
                    .zip(rows)
                    .with_min_len(256)
                    .map(|(q, row)| O::finish(joint, *q, row, precision))
                    .collect();
            };
            let as_is: Vec<Option<O::Host>> = raw
                .par_iter()
                .zip(rows)
                .with_min_len(256)
                .map(|(q, row)| O::finish_as_is(joint, *q, row, precision))
                .collect();
            let left: Vec<[f64; 4]> = as_is.iter().zip(raw).filter(|(h, _)| h.is_none()).map(|(_, q)| *q).collect();
            let mut done = O::on_lanes(lanes, &left, precision).into_iter();
            as_is.into_iter().map(|h| h.or_else(|| done.next()).expect("a lanes result for every row left")).collect()
        };
        match &self.backend {
            Backend::Reference => {
                for chunk in chunks {
                    let chunk = chunk?;
                    sink(chunk.par_iter().with_min_len(256).map(|q| O::reference(joint, *q, precision)).collect())?;
                }
                Ok(Timings::default())
            }
            Backend::Twin { twin_alone, faults } => {
                // The f64 lanes where the model has them: the reference's results, faster
                // than the f32 twin and its finishing.
                if let Some(lanes) = lanes.as_ref().filter(|_| !twin_alone) {
                    for chunk in chunks {
                        sink(O::on_lanes(lanes, &chunk?, precision))?;
                    }
                    return Ok(Timings::default());
                }
                let twin = CpuTwin::with_planted_faults(joint, *faults);
                for chunk in chunks {
                    let chunk = chunk?;
                    let rows = O::on_twin(&twin, &to_f32(&chunk));
                    sink(finish(&chunk, &rows))?;
                }
                Ok(Timings::default())
            }
            Backend::Gpu(gpu) => {
                // The f64 rows of the chunks in flight, in order, for finishing the device's.
                let raw = std::cell::RefCell::new(std::collections::VecDeque::new());
                let device_chunks = chunks.map(|c| {
                    c.map(|chunk| {
                        let device = to_f32(&chunk);
                        raw.borrow_mut().extend(chunk.iter().copied());
                        device
                    })
                });
                let sink = |rows: &[O::Device]| {
                    let taken: Vec<[f64; 4]> = raw.borrow_mut().drain(..rows.len()).collect();
                    sink(finish(&taken, rows))
                };
                gpu.run(O::STAGE, joint, device_chunks, sink, self.options)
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
    ) -> Result<crate::tally::Tallies> {
        match &self.backend {
            Backend::Gpu(gpu) => gpu.volume(joint, sampler, seed, range, progress),
            Backend::Twin { faults, .. } => {
                Ok(CpuTwin::with_planted_faults(joint, *faults).tally(sampler, seed, range, progress))
            }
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
    ) -> Result<crate::tally::Comparison> {
        let gpu = match &self.backend {
            Backend::Gpu(gpu) => gpu,
            Backend::Twin { faults, .. } => {
                let (a, b) = (CpuTwin::with_planted_faults(a, *faults), CpuTwin::with_planted_faults(b, *faults));
                return Ok(a.compare(&b, sampler, seed, range));
            }
            Backend::Reference => return Ok(crate::volume::compare_cpu(a, b, sampler, seed, range)),
        };
        // Blocks of 2^28 samples keep the two masks at 32 MiB each.
        let mut comparison = crate::tally::Comparison::default();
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

/// The reference's classifications with gradients of `qs`, on all threads.
fn gradients_on_all_threads(joint: &Joint, qs: &[[f64; 4]]) -> Vec<(Classification, Gradients)> {
    qs.par_iter().with_min_len(256).map(|q| joint.classify_with_gradients(*q)).collect()
}

/// An operation as every backend does it: the reference's, and the f32 devices' stage, row
/// and host finishing (see [`crate::finish`]).
trait Op {
    const STAGE: Stage;
    type Device: bytemuck::Pod + Send + Sync;
    type Host: Send;
    fn reference(joint: &Joint, q: [f64; 4], precision: Precision) -> Self::Host;
    fn on_twin(twin: &CpuTwin, chunk: &[[f32; 4]]) -> Vec<Self::Device>;
    fn on_lanes(lanes: &FastLanes, chunk: &[[f64; 4]], precision: Precision) -> Vec<Self::Host>;
    fn finish(joint: &Joint, q: [f64; 4], row: &Self::Device, precision: Precision) -> Self::Host;
    /// [`Self::finish`] where the device's row stands, `None` where the reference's result
    /// must be taken.
    fn finish_as_is(joint: &Joint, q: [f64; 4], row: &Self::Device, precision: Precision) -> Option<Self::Host>;
}

struct ClassifyOp;

impl Op for ClassifyOp {
    const STAGE: Stage = Stage::Classify;
    type Device = ClassifyRow;
    type Host = Classification;
    fn reference(joint: &Joint, q: [f64; 4], _: Precision) -> Classification {
        joint.classify(q)
    }
    fn on_twin(twin: &CpuTwin, chunk: &[[f32; 4]]) -> Vec<ClassifyRow> {
        twin.classify(chunk)
    }
    fn on_lanes(lanes: &FastLanes, chunk: &[[f64; 4]], _: Precision) -> Vec<Classification> {
        lanes.classify(chunk)
    }
    fn finish(joint: &Joint, q: [f64; 4], row: &ClassifyRow, _: Precision) -> Classification {
        finish::classify(joint, q, row)
    }
    fn finish_as_is(joint: &Joint, q: [f64; 4], row: &ClassifyRow, _: Precision) -> Option<Classification> {
        finish::classify_as_is(joint, q, row)
    }
}

struct ClampOp;

impl Op for ClampOp {
    const STAGE: Stage = Stage::Clamp;
    type Device = ClampRow;
    type Host = Clamped;
    fn reference(joint: &Joint, q: [f64; 4], precision: Precision) -> Clamped {
        finish::reference_clamp(joint, q, precision, None)
    }
    fn on_twin(twin: &CpuTwin, chunk: &[[f32; 4]]) -> Vec<ClampRow> {
        twin.clamp(chunk)
    }
    fn on_lanes(lanes: &FastLanes, chunk: &[[f64; 4]], precision: Precision) -> Vec<Clamped> {
        lanes.clamp(chunk, precision)
    }
    fn finish(joint: &Joint, q: [f64; 4], row: &ClampRow, precision: Precision) -> Clamped {
        finish::clamp(joint, q, row, precision)
    }
    fn finish_as_is(joint: &Joint, q: [f64; 4], row: &ClampRow, precision: Precision) -> Option<Clamped> {
        finish::clamp_as_is(joint, q, row, precision)
    }
}

/// Whether a clamp of `joint` on an f32 device runs the status stage there, not the clamp
/// stage: where the model has f64 lanes, every row not valid as input is the lanes' clamp.
/// A float64 clamp would only polish the device's point, and the lanes search from their own
/// start; of float32 clamps only a quarter of the device's points (`shoulder`; `hip` 3%) are
/// valid as rounded, and each must be tested (on lavapipe this way is 1.3× and 3× faster;
/// BENCHMARKS.md).
fn status_then_lanes(joint: &Joint) -> bool {
    FastLanes::new(joint).is_some()
}

/// A clamp whose device stage is the status test (see [`status_then_lanes`]).
struct StatusThenLanesClampOp;

/// [`ClampOp`]'s reference and lanes, the status stage's device rows.
impl Op for StatusThenLanesClampOp {
    const STAGE: Stage = Stage::Status;
    type Device = u32;
    type Host = Clamped;
    fn reference(joint: &Joint, q: [f64; 4], precision: Precision) -> Clamped {
        ClampOp::reference(joint, q, precision)
    }
    fn on_twin(twin: &CpuTwin, chunk: &[[f32; 4]]) -> Vec<u32> {
        StatusOp::on_twin(twin, chunk)
    }
    fn on_lanes(lanes: &FastLanes, chunk: &[[f64; 4]], precision: Precision) -> Vec<Clamped> {
        ClampOp::on_lanes(lanes, chunk, precision)
    }
    fn finish(joint: &Joint, q: [f64; 4], word: &u32, precision: Precision) -> Clamped {
        finish::clamp_from_word_as_is(q, *word, precision).unwrap_or_else(|| Self::reference(joint, q, precision))
    }
    fn finish_as_is(_: &Joint, q: [f64; 4], word: &u32, precision: Precision) -> Option<Clamped> {
        finish::clamp_from_word_as_is(q, *word, precision)
    }
}

struct StatusOp;

impl Op for StatusOp {
    const STAGE: Stage = Stage::Status;
    type Device = u32;
    type Host = Classification;
    fn reference(joint: &Joint, q: [f64; 4], _: Precision) -> Classification {
        joint.status_classification(q)
    }
    fn on_twin(twin: &CpuTwin, chunk: &[[f32; 4]]) -> Vec<u32> {
        twin.status(chunk)
    }
    fn on_lanes(lanes: &FastLanes, chunk: &[[f64; 4]], _: Precision) -> Vec<Classification> {
        lanes.status(chunk)
    }
    fn finish(joint: &Joint, q: [f64; 4], word: &u32, _: Precision) -> Classification {
        finish::status_word(joint, q, *word)
    }
    fn finish_as_is(_: &Joint, _: [f64; 4], word: &u32, _: Precision) -> Option<Classification> {
        finish::status_word_as_is(*word)
    }
}

/// The f32 quaternions the f32 devices evaluate: each scaled by the power of two that brings
/// its largest component into [1, 2) (exact), then rounded to f32. So every finite nonzero f64
/// quaternion keeps its orientation (f32 cannot hold 1e300 or 1e-300, and a GPU may flush its
/// denormals), and one whose mantissas fit f32, at any scale, reaches the device exactly
/// (rounding it would move the twist by about 6e-8/δ at δ rad from an euler-xy singularity).
/// Zero, NaN and infinite quaternions pass unchanged and stay invalid.
pub fn to_f32(chunk: &[[f64; 4]]) -> Vec<[f32; 4]> {
    chunk.par_iter().with_min_len(4096).map(|q| scaled_to_unit_exponent(*q).map(|c| c as f32)).collect()
}

/// q times 2^−e, 2^e ≤ its largest component < 2^(e+1); unchanged when zero or not finite.
fn scaled_to_unit_exponent(q: [f64; 4]) -> [f64; 4] {
    let largest = q.iter().fold(0.0_f64, |m, c| m.max(c.abs()));
    if !(largest.is_finite() && largest > 0.0) {
        return q;
    }
    // Subnormals first brought up (exactly) so that the exponent can be read off the bits.
    let (q, largest) = if largest < f64::MIN_POSITIVE {
        let up = 2f64.powi(600);
        (q.map(|c| c * up), largest * up)
    } else {
        (q, largest)
    };
    let e = ((largest.to_bits() >> 52) & 0x7ff) as i32 - 1023;
    // In two factors, each a normal power of two, whatever e.
    let (first, second) = (-e / 2, -e - (-e / 2));
    q.map(|c| c * 2f64.powi(first) * 2f64.powi(second))
}
