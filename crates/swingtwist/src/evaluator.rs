//! Where batches run (the GPU, the fast CPU path, or the f64 reference, both on all CPU
//! threads), chosen once: every operation runs through the chosen backend's
//! interface (`src/backend/`), chunk by chunk from a reader (or a slice) to a sink.

use crate::backend::ops::{ClampOp, ClassifyOp, Op, StatusOp, StatusThenLanesClampOp, status_then_lanes};
use crate::backend::{Backend, Cpu, GpuBackend, Reference, Stream};
use crate::io::OrientationReader;
use rayon::prelude::*;
use std::ops::Range;
use std::time::Instant;
use swingtwist_core::joint::gradient::Gradients;
use swingtwist_core::joint::{Classification, Joint};
use swingtwist_core::sampling::Sampler;
use swingtwist_core::simd::CpuPath;
use swingtwist_core::{Error, Result};
use swingtwist_devices::finish::{Clamped, Precision};
use swingtwist_devices::gpu::{Gpu, RunOptions, Stage, Timings};
use swingtwist_devices::tally::{Comparison, Tallies};
use swingtwist_devices::twin::NoHooks;
#[cfg(feature = "test-hooks")]
use swingtwist_devices::twin::TwinFaults;

pub use crate::backend::ops::to_f32;

/// Which device to use.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Device {
    /// A hardware GPU adapter when one can be created, else the fast CPU path; a software
    /// adapter (lavapipe) only when named (`adapter`, or `WGPU_ADAPTER_NAME`).
    Auto,
    /// A GPU adapter, or an error.
    Gpu,
    /// The fast CPU path on all threads: the f64 lanes where the model has them (see
    /// [`swingtwist_devices::kernels`]), else the f32 twin of the shaders, finished on the host.
    Cpu,
    /// The f64 reference on all threads.
    Reference,
}

impl Device {
    /// The names `--device` and Python's `device=` take, in [`Device`]'s order.
    pub const NAMES: [&'static str; 4] = ["auto", "gpu", "cpu", "reference"];
}

/// A device by its name (one of [`Device::NAMES`]), for the command line and Python alike.
impl std::str::FromStr for Device {
    type Err = Error;

    fn from_str(name: &str) -> Result<Device> {
        match name {
            "auto" => Ok(Device::Auto),
            "gpu" => Ok(Device::Gpu),
            "cpu" => Ok(Device::Cpu),
            "reference" => Ok(Device::Reference),
            other => Err(Error::UnknownName { what: "device", name: other.into(), names: Device::NAMES.join(", ") }),
        }
    }
}

/// The backend the batches run on.
enum Backends {
    Gpu(Box<GpuBackend>),
    Cpu(Cpu),
    /// The twin alone with faults planted: its own instance of the twin's code, so that
    /// `Cpu`'s has no fault's branch (with the `test-hooks` feature).
    #[cfg(feature = "test-hooks")]
    PlantedTwin(Cpu<TwinFaults>),
    Reference(Reference),
}

/// `$body` with `$b` bound to the chosen backend, whatever it is.
macro_rules! on_backend {
    ($self:expr, $b:ident => $body:expr) => {
        match &$self.backend {
            Backends::Gpu($b) => $body,
            Backends::Cpu($b) => $body,
            #[cfg(feature = "test-hooks")]
            Backends::PlantedTwin($b) => $body,
            Backends::Reference($b) => $body,
        }
    };
}

/// A chosen device, ready to run batches.
pub struct Evaluator {
    backend: Backends,
    fallback: Option<String>,
}

/// The fast CPU path as `Device::Cpu` chooses it.
const FAST_CPU: Cpu = Cpu { twin_alone: false, hooks: NoHooks };

impl Evaluator {
    /// Chooses the device; `adapter` picks a GPU adapter by a substring of its name.
    pub fn new(device: Device, adapter: Option<&str>) -> Result<Evaluator> {
        CpuPath::from_env()?;
        let gpu = |gpu| Backends::Gpu(Box::new(GpuBackend { gpu, options: RunOptions::default() }));
        let (backend, fallback) = match device {
            Device::Cpu => (Backends::Cpu(FAST_CPU), None),
            Device::Reference => (Backends::Reference(Reference), None),
            Device::Gpu => (gpu(Gpu::new(adapter)?), None),
            Device::Auto => {
                // A software adapter (lavapipe) runs on the CPU's own cores, slower than the
                // fast CPU path: it is taken only when asked for by name.
                let named = adapter.is_some() || std::env::var_os("WGPU_ADAPTER_NAME").is_some();
                match if named { Gpu::new(adapter).map(Some) } else { Gpu::hardware() } {
                    Ok(Some(g)) => (gpu(g), None),
                    Ok(None) => (Backends::Cpu(FAST_CPU), None),
                    Err(e) => (Backends::Cpu(FAST_CPU), Some(e.to_string())),
                }
            }
        };
        Ok(Evaluator { backend, fallback })
    }

    /// An evaluator on a GPU already set up, with run options (chunk size, serial phases).
    pub fn with_gpu(gpu: Gpu, options: RunOptions) -> Evaluator {
        Evaluator { backend: Backends::Gpu(Box::new(GpuBackend { gpu, options })), fallback: None }
    }

    /// The CPU on its f32 twin alone (the f64 SIMD kernels not used), for the tests and the
    /// fuzzer to reach the twin on every model.
    pub fn on_twin() -> Evaluator {
        Evaluator { backend: Backends::Cpu(Cpu { twin_alone: true, hooks: NoHooks }), fallback: None }
    }

    /// The twin alone with `faults` planted in it, for the test that the agreement checks
    /// catch a wrong twin (tests/planted_faults.rs); with the `test-hooks` feature.
    #[cfg(feature = "test-hooks")]
    pub fn on_planted_twin(faults: TwinFaults) -> Evaluator {
        Evaluator { backend: Backends::PlantedTwin(Cpu { twin_alone: true, hooks: faults }), fallback: None }
    }

    /// The GPU, when the batches run on one.
    pub fn gpu(&self) -> Option<&Gpu> {
        match &self.backend {
            Backends::Gpu(b) => Some(&b.gpu),
            _ => None,
        }
    }

    /// Why `Device::Auto` fell back to the CPU, if it did: the adapter named, or a hardware
    /// GPU, gave no device (none when there is simply no hardware GPU).
    pub fn fallback_reason(&self) -> Option<&str> {
        self.fallback.as_deref()
    }

    /// "gpu", "cpu" (the fast CPU path) or "reference" (f64); "cpu (the twin alone)" for
    /// [`Self::on_twin`].
    pub fn device_name(&self) -> &'static str {
        on_backend!(self, b => b.device_name())
    }

    /// The GPU adapter's name, when on the GPU.
    pub fn adapter_name(&self) -> Option<&str> {
        on_backend!(self, b => b.adapter_name())
    }

    /// Rows a chunk of a stream takes on this device: a batch handed over in chunks of this
    /// size keeps the device busy with a bounded working set.
    pub fn chunk_rows(&self) -> usize {
        on_backend!(self, b => b.chunk_rows())
    }

    /// Adds what every run reports to `summary`: `device`, `adapter`, `cpu_path` (the lanes'
    /// instruction set) and `elapsed_s` since `started`.
    pub fn report_run(&self, summary: &mut serde_json::Value, started: Instant) {
        summary["device"] = self.device_name().into();
        summary["adapter"] = self.adapter_name().into();
        summary["cpu_path"] = CpuPath::active().name().into();
        summary["elapsed_s"] = started.elapsed().as_secs_f64().into();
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

    /// The status codes ([`Classification::code`]) of every quaternion of `reader`, handed to
    /// `sink` chunk by chunk: [`Self::status`] in a byte a row. On the fast CPU path the rows
    /// stay in the file's float type, float32 rows screened in f32 as they were read.
    pub fn status_codes(
        &self,
        joint: &Joint,
        reader: &mut OrientationReader,
        mut sink: impl FnMut(&[u8]) -> Result<()>,
    ) -> Result<Timings> {
        on_backend!(self, b => b.status_codes(joint, reader, &mut sink))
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
        Ok(clamped.into_iter().map(|c| c.q).collect())
    }

    /// The statuses (and singular flags) of the quaternions of a slice.
    pub fn status_slice(&self, joint: &Joint, qs: &[[f64; 4]]) -> Result<Vec<Classification>> {
        self.run_slice::<StatusOp>(joint, qs, Precision::F64)
    }

    fn run_slice<O: Op>(&self, joint: &Joint, qs: &[[f64; 4]], precision: Precision) -> Result<Vec<O::Host>> {
        // A slice the backend takes whole is one chunk, whose results are the output as they
        // come: no copy of the input, none of the results.
        let rows = on_backend!(self, b => b.slice_chunk_rows());
        if qs.is_empty() {
            return Ok(Vec::new());
        }
        if qs.len() <= rows {
            let mut out = Vec::new();
            self.run_chunks::<O, _>(joint, std::iter::once(Ok(qs)), precision, |rows| {
                out = rows;
                Ok(())
            })?;
            return Ok(out);
        }
        let mut out = Vec::with_capacity(qs.len());
        self.run_chunks::<O, _>(joint, qs.chunks(rows).map(Ok), precision, |done| {
            out.extend(done);
            Ok(())
        })?;
        Ok(out)
    }

    /// [`Self::classify`] of rows handed over in `chunks` (slices of the caller's array, rows
    /// widened a chunk at a time, or a file's chunks read by the caller; [`Self::chunk_rows`]
    /// each keeps the device busy; an error ends the run with it), the results to `sink`
    /// chunk by chunk in order. On a GPU the chunks'
    /// uploads, runs and readbacks overlap, as for a reader.
    pub fn classify_chunks<C: std::ops::Deref<Target = [[f64; 4]]>>(
        &self,
        joint: &Joint,
        chunks: impl Iterator<Item = Result<C>>,
        mut sink: impl FnMut(&[Classification]) -> Result<()>,
    ) -> Result<Timings> {
        self.run_chunks::<ClassifyOp, C>(joint, chunks, Precision::F64, |rows| sink(&rows))
    }

    /// [`Self::status`] of rows in memory, as [`Self::classify_chunks`].
    pub fn status_chunks<C: std::ops::Deref<Target = [[f64; 4]]>>(
        &self,
        joint: &Joint,
        chunks: impl Iterator<Item = Result<C>>,
        mut sink: impl FnMut(&[Classification]) -> Result<()>,
    ) -> Result<Timings> {
        self.run_chunks::<StatusOp, C>(joint, chunks, Precision::F64, |rows| sink(&rows))
    }

    /// [`Self::clamp`] of rows in memory, as [`Self::classify_chunks`].
    pub fn clamp_chunks<C: std::ops::Deref<Target = [[f64; 4]]>>(
        &self,
        joint: &Joint,
        chunks: impl Iterator<Item = Result<C>>,
        precision: Precision,
        mut sink: impl FnMut(&[Clamped]) -> Result<()>,
    ) -> Result<Timings> {
        if status_then_lanes(joint) {
            self.run_chunks::<StatusThenLanesClampOp, C>(joint, chunks, precision, |rows| sink(&rows))
        } else {
            self.run_chunks::<ClampOp, C>(joint, chunks, precision, |rows| sink(&rows))
        }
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
        sink: impl FnMut(Vec<O::Host>) -> Result<()>,
    ) -> Result<Timings> {
        on_backend!(self, b => b.run::<O, C>(joint, chunks, precision, sink))
    }

    /// Samples `range` of the stream (`sampler`, `seed`) and tallies statuses against `joint`;
    /// `progress` hears of sample counts as they are done.
    pub fn volume(
        &self,
        joint: &Joint,
        sampler: Sampler,
        seed: u64,
        range: Range<u64>,
        progress: impl Fn(u64) + Sync,
    ) -> Result<Tallies> {
        on_backend!(self, b => b.tally(joint, &Stream { sampler, seed, range }, &progress))
    }

    /// Counts the samples of `range` valid in `a`, in `b`, in both; `progress` hears of sample
    /// counts as they are done.
    pub fn compare(
        &self,
        a: &Joint,
        b: &Joint,
        sampler: Sampler,
        seed: u64,
        range: Range<u64>,
        progress: impl Fn(u64) + Sync,
    ) -> Result<Comparison> {
        on_backend!(self, backend => backend.compare(a, b, &Stream { sampler, seed, range }, &progress))
    }
}

/// The reference's classifications with gradients of `qs`, on all threads.
fn gradients_on_all_threads(joint: &Joint, qs: &[[f64; 4]]) -> Vec<(Classification, Gradients)> {
    qs.par_iter().with_min_len(256).map(|q| joint.classify_with_gradients(*q)).collect()
}
