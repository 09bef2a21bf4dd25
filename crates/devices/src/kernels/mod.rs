//! The fast CPU path in f64, for the models whose every step has a lane-wise form (see
//! `model.rs`: certified ellipses, parameter-plane and spherical polygons, with any twist limit;
//! clamps with a constant or no twist range): 16
//! orientations at a time (two AVX-512 registers; 8 with AVX2) with the reference's own
//! arithmetic, so that the results are the reference's (statuses and validity to the bit,
//! margins and clamps to rounding), and the lanes the kernel cannot vouch for are done by the
//! scalar reference. The kernels are compiled for AVX-512, for AVX2 and for baseline x86-64
//! (or NEON and baseline aarch64), and the best the CPU runs is chosen at run time (the lanes'
//! arithmetic is unfused, so every path gives the same bits).

mod ellipse;
mod ellipse_cosine;
mod model;
mod param_polygon;
mod spherical_polygon;
mod twist_arc;

use crate::finish::{self, Clamped, Precision};
use crate::tally::{Comparison, Tallies};
use ellipse::EllipseSwing;
pub use ellipse_cosine::Row;
use ellipse_cosine::{EllipseCosine, Screen, UNSURE};
use model::{ModelKernel, SwingKernel};
use param_polygon::ParamPolygonSwing;
use rayon::prelude::*;
use spherical_polygon::PolygonSwing;
use std::ops::Range;
use swingtwist_core::sampling::Sampler;
use swingtwist_core::simd::{AtCpuPath, CpuPath, Lane, MAX_WIDTH};
use swingtwist_core::{Classification, Joint, SINGULAR_BIT, Status};

/// Orientations per parallel task.
const BLOCK: usize = 4096;

/// A joint whose model the lanes cover.
pub struct SimdKernels<'a> {
    joint: &'a Joint,
    model: Model<'a>,
    /// The f32 status screen, where the model has one.
    cosine: Option<EllipseCosine>,
}

/// The lanes of each model.
enum Model<'a> {
    Ellipse(ModelKernel<EllipseSwing<'a>>),
    ParamPolygon(ModelKernel<ParamPolygonSwing<'a>>),
    /// Boxed: its crossing tables make it the largest by far.
    SphericalPolygon(Box<ModelKernel<PolygonSwing<'a>>>),
}

/// One operation's results, as the lanes and the reference give them.
trait KernelOutput: Sized + Copy + Send {
    /// The results of a group of `L::WIDTH` orientations into `out`; the lanes the reference
    /// must do are left to the caller, marked in the returned bits.
    fn group<L: Lane, S: SwingKernel>(
        lanes: &ModelKernel<S>,
        precision: Precision,
        raw: [L; 4],
        out: &mut [Self],
    ) -> u32;
    /// The reference's result for one orientation.
    fn reference(joint: &Joint, precision: Precision, q: [f64; 4]) -> Self;
    /// A placeholder, overwritten before it is read.
    const EMPTY: Self;
}

/// The lanes of `x`.
#[inline(always)]
fn values<L: Lane>(x: L) -> [f64; MAX_WIDTH] {
    let mut out = [0.0; MAX_WIDTH];
    x.store(&mut out[..L::WIDTH]);
    out
}

impl KernelOutput for Classification {
    #[inline(always)]
    fn group<L: Lane, S: SwingKernel>(lanes: &ModelKernel<S>, _: Precision, raw: [L; 4], out: &mut [Self]) -> u32 {
        let ([swing, twist], verdicts) = lanes.classify(raw);
        let (swing, twist) = (values(swing), values(twist));
        for (i, o) in out.iter_mut().enumerate() {
            let status = Status::ALL[verdicts.code(i) as usize];
            *o = Classification { status, singular: false, swing_margin: swing[i], twist_margin: twist[i] };
        }
        verdicts.handed_back
    }
    fn reference(joint: &Joint, _: Precision, q: [f64; 4]) -> Self {
        joint.classify(q)
    }
    const EMPTY: Self = Classification::INVALID;
}

/// A status-only classification (margins NaN).
#[derive(Clone, Copy)]
struct StatusOnly(Classification);

impl KernelOutput for StatusOnly {
    #[inline(always)]
    fn group<L: Lane, S: SwingKernel>(lanes: &ModelKernel<S>, _: Precision, raw: [L; 4], out: &mut [Self]) -> u32 {
        let verdicts = lanes.status(raw);
        for (i, o) in out.iter_mut().enumerate() {
            let status = Status::ALL[verdicts.code(i) as usize];
            *o = StatusOnly(Classification { status, singular: false, swing_margin: f64::NAN, twist_margin: f64::NAN });
        }
        verdicts.handed_back
    }
    fn reference(joint: &Joint, _: Precision, q: [f64; 4]) -> Self {
        StatusOnly(joint.status_classification(q))
    }
    const EMPTY: Self = StatusOnly(Classification::INVALID);
}

/// A clamp's result.
#[derive(Clone, Copy)]
struct ClampResult(Clamped);

impl KernelOutput for ClampResult {
    #[inline(always)]
    fn group<L: Lane, S: SwingKernel>(
        lanes: &ModelKernel<S>,
        precision: Precision,
        raw: [L; 4],
        out: &mut [Self],
    ) -> u32 {
        let (q, verdicts) = lanes.clamp(raw, precision);
        let q = [values(q[0]), values(q[1]), values(q[2]), values(q[3])];
        for (i, o) in out.iter_mut().enumerate() {
            *o = ClampResult(Clamped {
                status: Status::ALL[verdicts.code(i) as usize],
                singular: false,
                q: [q[0][i], q[1][i], q[2][i], q[3][i]],
            });
        }
        verdicts.handed_back
    }
    fn reference(joint: &Joint, precision: Precision, q: [f64; 4]) -> Self {
        ClampResult(finish::reference_clamp(joint, q, precision, None))
    }
    const EMPTY: Self = ClampResult(Clamped::INVALID);
}

/// The results of a block: groups of `L::WIDTH` through the lanes (the last one padded with
/// the identity, so that every row gets the lanes' result whatever their width), the
/// handed-back lanes through the reference.
#[inline(always)]
fn block<K: KernelOutput, S: SwingKernel, L: Lane>(
    joint: &Joint,
    lanes: &ModelKernel<S>,
    precision: Precision,
    qs: &[[f64; 4]],
    out: &mut [K],
) {
    let width = L::WIDTH;
    let full = qs.len() / width * width;
    for (group, results) in qs[..full].chunks_exact(width).zip(out[..full].chunks_exact_mut(width)) {
        group_of::<K, S, L>(joint, lanes, precision, group, results);
    }
    if full < qs.len() {
        let mut group = [[0.0, 0.0, 0.0, 1.0]; MAX_WIDTH];
        let mut results = [K::EMPTY; MAX_WIDTH];
        let tail = qs.len() - full;
        group[..tail].copy_from_slice(&qs[full..]);
        group_of::<K, S, L>(joint, lanes, precision, &group[..width], &mut results[..width]);
        out[full..].copy_from_slice(&results[..tail]);
    }
}

/// The results of one group of `L::WIDTH` rows.
#[inline(always)]
fn group_of<K: KernelOutput, S: SwingKernel, L: Lane>(
    joint: &Joint,
    lanes: &ModelKernel<S>,
    precision: Precision,
    group: &[[f64; 4]],
    results: &mut [K],
) {
    let rows = group.as_flattened();
    // No closures here: they would not inherit the caller's target features.
    let raw = [
        L::load_strided(rows, 4),
        L::load_strided(&rows[1..], 4),
        L::load_strided(&rows[2..], 4),
        L::load_strided(&rows[3..], 4),
    ];
    let back = K::group(lanes, precision, raw, results);
    if back != 0 {
        for i in 0..L::WIDTH {
            if back >> i & 1 == 1 {
                results[i] = K::reference(joint, precision, group[i]);
            }
        }
    }
}

/// A block as work for [`CpuPath::run`].
struct Block<'a, K, S> {
    joint: &'a Joint,
    lanes: &'a ModelKernel<S>,
    precision: Precision,
    qs: &'a [[f64; 4]],
    out: &'a mut [K],
}

impl<K: KernelOutput, S: SwingKernel> AtCpuPath for Block<'_, K, S> {
    type Output = ();
    #[inline(always)]
    fn run<L: Lane>(self) {
        block::<K, S, L>(self.joint, self.lanes, self.precision, self.qs, self.out)
    }
}

impl<'a> SimdKernels<'a> {
    /// The lanes for `joint`, when its model has a lane-wise form.
    pub fn new(joint: &'a Joint) -> Option<SimdKernels<'a>> {
        let model = if let Some(swing) = EllipseSwing::new(joint) {
            Model::Ellipse(ModelKernel::new(joint, swing))
        } else if let Some(swing) = ParamPolygonSwing::new(joint) {
            Model::ParamPolygon(ModelKernel::new(joint, swing))
        } else {
            Model::SphericalPolygon(Box::new(ModelKernel::new(joint, PolygonSwing::new(joint)?)))
        };
        Some(SimdKernels { joint, model, cosine: EllipseCosine::new(joint) })
    }

    /// Whether [`Self::clamp`] runs in lanes (not with a twist range that varies with the
    /// swing, whose clamp is the reference's).
    pub fn clamps(&self) -> bool {
        match &self.model {
            Model::Ellipse(lanes) => lanes.clamps(),
            Model::ParamPolygon(lanes) => lanes.clamps(),
            Model::SphericalPolygon(lanes) => lanes.clamps(),
        }
    }

    fn run<K: KernelOutput>(&self, qs: &[[f64; 4]], precision: Precision, level: CpuPath) -> Vec<K> {
        let mut out = vec![K::EMPTY; qs.len()];
        out.par_chunks_mut(BLOCK)
            .zip(qs.par_chunks(BLOCK))
            .for_each(|(out, qs)| self.run_block(qs, precision, out, level));
        out
    }

    /// One block's results on this thread.
    fn run_block<K: KernelOutput>(&self, qs: &[[f64; 4]], precision: Precision, out: &mut [K], level: CpuPath) {
        let joint = self.joint;
        match &self.model {
            Model::Ellipse(lanes) => level.run(Block { joint, lanes, precision, qs, out }),
            Model::ParamPolygon(lanes) => level.run(Block { joint, lanes, precision, qs, out }),
            Model::SphericalPolygon(lanes) => level.run(Block { joint, lanes, precision, qs, out }),
        }
    }

    /// Classifies `qs` on all threads.
    pub fn classify(&self, qs: &[[f64; 4]]) -> Vec<Classification> {
        self.run(qs, Precision::F64, CpuPath::active())
    }

    /// Statuses and singular flags of `qs` (margins NaN) on all threads.
    pub fn status(&self, qs: &[[f64; 4]]) -> Vec<Classification> {
        self.status_at(qs, CpuPath::active())
    }

    /// [`Self::status`] compiled for `level` (which the CPU must run).
    pub fn status_at(&self, qs: &[[f64; 4]], level: CpuPath) -> Vec<Classification> {
        let mut codes = vec![0; qs.len()];
        self.status_codes_at(qs, &mut codes, level);
        codes.into_iter().map(Classification::of_code).collect()
    }

    /// The status codes ([`Classification::code`]) of `rows` into `codes`, on all threads.
    pub fn status_codes_on_all_threads<R: Row>(&self, rows: &[R], codes: &mut [u8]) {
        self.status_codes_at(rows, codes, CpuPath::active())
    }

    fn status_codes_at<R: Row>(&self, rows: &[R], codes: &mut [u8], level: CpuPath) {
        codes.par_chunks_mut(BLOCK).zip(rows.par_chunks(BLOCK)).for_each(|(codes, rows)| {
            self.status_codes(rows, codes, level);
        });
    }

    /// The status codes of a block of rows on this thread (the status, and the singular flag
    /// as [`SINGULAR_BIT`]): through the f32 screen where the model has one, the rows it
    /// leaves and every row of the other models through the f64 lanes.
    pub fn status_codes<R: Row>(&self, rows: &[R], codes: &mut [u8], level: CpuPath) {
        let Some(test) = &self.cosine else {
            let qs: Vec<[f64; 4]> = rows.iter().map(|r| r.f64s()).collect();
            return self.lanes_codes(&qs, codes, level);
        };
        level.run(Screen { test, rows, codes });
        let left: Vec<usize> = (0..rows.len()).filter(|&i| codes[i] == UNSURE).collect();
        if left.is_empty() {
            return;
        }
        let qs: Vec<[f64; 4]> = left.iter().map(|&i| rows[i].f64s()).collect();
        let mut decided = vec![0; qs.len()];
        self.lanes_codes(&qs, &mut decided, level);
        for (&i, code) in left.iter().zip(decided) {
            codes[i] = code;
        }
    }

    /// The status codes of `qs` through the f64 lanes.
    fn lanes_codes(&self, qs: &[[f64; 4]], codes: &mut [u8], level: CpuPath) {
        let mut statuses = vec![StatusOnly::EMPTY; qs.len()];
        self.run_block(qs, Precision::F64, &mut statuses, level);
        for (code, s) in codes.iter_mut().zip(&statuses) {
            *code = s.0.code();
        }
    }

    /// Clamps `qs` to `precision` on all threads.
    pub fn clamp(&self, qs: &[[f64; 4]], precision: Precision) -> Vec<Clamped> {
        self.run::<ClampResult>(qs, precision, CpuPath::active()).into_iter().map(|c| c.0).collect()
    }

    /// Tallies `range` of a sample stream by status alone, on all threads: the f32 samples that
    /// the GPU and the f32 twin draw, each with the reference's status (the twin's tally gives
    /// the same counts but for samples within its f32 band of a bound).
    pub fn tally(&self, sampler: Sampler, seed: u64, range: Range<u64>, progress: impl Fn(u64) + Sync) -> Tallies {
        let add = |t: &mut Tallies, first: u64, codes: &[Vec<u8>]| {
            for (k, code) in codes[0].iter().enumerate() {
                t[sampler.randomization(first + k as u64)][(code & !SINGULAR_BIT) as usize] += 1;
            }
        };
        over_stream(&[self], (sampler, seed, range), progress, add, crate::tally::add_tallies)
    }

    /// Counts the samples of `range` valid in `self`, in `other`, in both, as [`Self::tally`]
    /// draws and classifies them.
    pub fn compare(
        &self,
        other: &SimdKernels,
        (sampler, seed, range): (Sampler, u64, Range<u64>),
        progress: impl Fn(u64) + Sync,
    ) -> Comparison {
        let add = |c: &mut Comparison, _: u64, codes: &[Vec<u8>]| {
            for (a, b) in codes[0].iter().zip(&codes[1]) {
                c.add(a & !SINGULAR_BIT == Status::Valid as u8, b & !SINGULAR_BIT == Status::Valid as u8);
            }
        };
        over_stream(&[self, other], (sampler, seed, range), progress, add, Comparison::merge)
    }

    /// [`Self::classify`] compiled for `level` (which the CPU must run): for tests and the
    /// bench.
    pub fn classify_at(&self, qs: &[[f64; 4]], level: CpuPath) -> Vec<Classification> {
        self.run(qs, Precision::F64, level)
    }

    /// The f32 screen's codes for `rows` at `level` (which the CPU must run): statuses, and
    /// 0xff where it leaves a row to the f64 lanes; `None` where the model has no screen. For
    /// tests and the bench.
    pub fn screen_at<R: Row>(&self, rows: &[R], level: CpuPath) -> Option<Vec<u8>> {
        let test = self.cosine.as_ref()?;
        let mut codes = vec![0; rows.len()];
        level.run(Screen { test, rows, codes: &mut codes });
        Some(codes)
    }

    /// [`Self::clamp`] compiled for `level` (which the CPU must run).
    pub fn clamp_at(&self, qs: &[[f64; 4]], precision: Precision, level: CpuPath) -> Vec<Clamped> {
        self.run::<ClampResult>(qs, precision, level).into_iter().map(|c| c.0).collect()
    }
}

/// Blocks of a sample stream's f32 samples classified by status in each of `models`, on all
/// threads, folded by `add` (a block's first index and its statuses in each model) and the
/// threads' folds merged by `merge`.
fn over_stream<A: Default + Send>(
    models: &[&SimdKernels],
    (sampler, seed, range): (Sampler, u64, Range<u64>),
    progress: impl Fn(u64) + Sync,
    add: impl Fn(&mut A, u64, &[Vec<u8>]) + Sync,
    merge: impl Fn(A, A) -> A + Sync + Send,
) -> A {
    let level = CpuPath::active();
    let blocks = (range.end - range.start).div_ceil(BLOCK as u64);
    let buffers = || (A::default(), vec![[0f32; 4]; BLOCK], vec![Vec::new(); models.len()]);
    (0..blocks)
        .into_par_iter()
        .fold(buffers, |(mut acc, mut samples, mut codes), b| {
            let start = range.start + b * BLOCK as u64;
            let n = ((range.end - start) as usize).min(BLOCK);
            crate::twin::samples_f32(sampler, seed, start, &mut samples[..n]);
            for (model, out) in models.iter().zip(codes.iter_mut()) {
                out.resize(n, 0);
                model.status_codes(&samples[..n], out, level);
            }
            add(&mut acc, start, &codes);
            progress(n as u64);
            (acc, samples, codes)
        })
        .map(|(acc, ..)| acc)
        .reduce(A::default, merge)
}
