//! The f32 twin of every WGSL stage (what `--device cpu` runs where the f64 kernels cannot),
//! read from the same limit layout as the shaders and written to read like them (one file per
//! shared shader file), run over batches on all threads. It computes what the GPU computes, so the same agreement bands against the f64
//! reference hold for it, and the tests check it as they check the GPU.
//!
//! Batches are split into fixed blocks of rows, each written in place into the output: no
//! allocation per orientation or per block, and the thread pool is rayon's, made once.

mod curve;
pub mod ellipse_cosine;
mod evaluate;
mod joint;
pub mod math;
mod planted;
mod quat;
mod sampling;
mod spherical_polygon;
mod status_groups;
mod swing_twist;
mod twist;

use crate::shader_abi::{ClampRow, ClassifyRow, JointData, STATUS_VALID};
use crate::tally::Comparison;
use crate::tally::Tallies;
use glam::Vec4;
use joint::Bindings;
#[cfg(feature = "test-hooks")]
use joint::SearchWork;
#[cfg(feature = "test-hooks")]
pub use joint::{PieceRecord, SampleRecord};
#[cfg(feature = "test-hooks")]
pub use planted::{CountsWork, TwinFaults};
pub use planted::{NoHooks, TwinFault, TwinHooks};
use rayon::prelude::*;
use std::ops::Range;
#[cfg(feature = "test-hooks")]
use swingtwist_core::limits::curve::quarter::{TABLE_AZIMUTHS, TABLE_HEIGHTS};
use swingtwist_core::sampling::Sampler;
use swingtwist_core::simd::{AtCpuPath, CpuPath, Lane};

/// One curve search of [`CpuTwin::curve_searches`].
#[cfg(feature = "test-hooks")]
#[derive(Clone, Copy, Debug)]
pub struct CurveSearch {
    /// The nearest point found.
    pub point: [f32; 3],
    /// Where the point lies: its piece (0 on an ellipse), which with `t` seeds the host's
    /// search.
    pub piece: u32,
    /// Its parameter on the piece (the angle on the whole ellipse).
    pub t: f32,
    /// It ran out of work with parts of the curve unsettled (the host then takes the reference's).
    pub unsettled: bool,
    /// Frames (b, b′, b″ at a parameter) evaluated, by Newton and bisection.
    pub frames: u32,
    /// Curve sample records read, by the scans and the intervals' ends.
    pub samples: u32,
}

/// What [`CpuTwin::curve_records`] reads.
#[cfg(feature = "test-hooks")]
pub struct CurveRecords {
    /// Each piece's record.
    pub pieces: Vec<PieceRecord>,
    /// Each curve sample's record and its four vectors.
    pub samples: Vec<(SampleRecord, [glam::Vec3; 4])>,
    /// An ellipse's end records (b, b′, b″ at 0, then at its end); empty for a polygon.
    pub ends: Vec<glam::Vec3>,
    /// An ellipse's Newton start table; empty for a polygon.
    pub start_table: Vec<f32>,
}

/// Rows per parallel block.
const BLOCK: usize = 4096;

/// A joint's limits, laid out once for the twin, with what tests hook in ([`NoHooks`] in every
/// run).
pub struct CpuTwin<H: TwinHooks = NoHooks> {
    data: JointData,
    hooks: H,
}

impl CpuTwin {
    /// Lays out a joint's limits.
    pub fn new(joint: &swingtwist_core::Joint) -> CpuTwin {
        CpuTwin::with_hooks(joint, NoHooks)
    }
}

impl<H: TwinHooks> CpuTwin<H> {
    /// A twin with `hooks`: `TwinFaults` (feature `test-hooks`), deliberate errors for the
    /// test that the agreement checks catch them (its status stage then takes the scalar path,
    /// where the faults are).
    pub fn with_hooks(joint: &swingtwist_core::Joint, hooks: H) -> CpuTwin<H> {
        CpuTwin { data: JointData::new(joint), hooks }
    }

    fn bindings(&self) -> Bindings<'_, H> {
        Bindings::new(&self.data, self.hooks)
    }

    fn map<T: Send + Copy + Default>(
        &self,
        qs: &[[f32; 4]],
        one: impl Fn(&Bindings<'_, H>, Vec4) -> T + Sync,
    ) -> Vec<T> {
        let mut out = vec![T::default(); qs.len()];
        out.par_chunks_mut(BLOCK).zip(qs.par_chunks(BLOCK)).for_each(|(out, qs)| {
            let kernel = self.bindings();
            for (o, q) in out.iter_mut().zip(qs) {
                *o = one(&kernel, Vec4::from_array(*q));
            }
        });
        out
    }

    /// The classify stage: status, singular flag and margins per orientation.
    pub fn classify(&self, qs: &[[f32; 4]]) -> Vec<ClassifyRow> {
        self.map(qs, |k, q| k.classify_one(q))
    }

    /// The clamp stage.
    pub fn clamp(&self, qs: &[[f32; 4]]) -> Vec<ClampRow> {
        self.map(qs, |k, q| k.clamp_one(q))
    }

    /// The status stage: a status word per orientation (see `shader_abi::WORD_*`); eight at
    /// a time where the model and the group allow (see `status_groups.rs`).
    pub fn status(&self, qs: &[[f32; 4]]) -> Vec<u32> {
        let lanes = status_groups::LaneLimits::new(&self.bindings()).filter(|_| !self.hooks.plants_any());
        let Some(limits) = lanes else {
            return self.map(qs, |k, q| k.status_word(q));
        };
        let mut out = vec![0u32; qs.len()];
        out.par_chunks_mut(BLOCK).zip(qs.par_chunks(BLOCK)).for_each(|(out, qs)| {
            let kernel = self.bindings();
            let mut groups = out.chunks_exact_mut(status_groups::LANES).zip(qs.chunks_exact(status_groups::LANES));
            for (out, group) in &mut groups {
                let (out, group): (&mut [u32; status_groups::LANES], &[[f32; 4]; status_groups::LANES]) =
                    (out.try_into().expect("a full group"), group.try_into().expect("a full group"));
                if status_groups::group_fits(group) {
                    status_groups::status_group(&limits, group, out);
                } else {
                    for (o, q) in out.iter_mut().zip(group) {
                        *o = kernel.status_word(Vec4::from_array(*q));
                    }
                }
            }
            let tail = qs.len() / status_groups::LANES * status_groups::LANES;
            for (o, q) in out[tail..].iter_mut().zip(&qs[tail..]) {
                *o = kernel.status_word(Vec4::from_array(*q));
            }
        });
        out
    }

    /// The nearest point of the swing limit's curve to each unit direction, with what each
    /// search evaluated: for the tests that bound the twin's work, which no result shows. None
    /// where the swing limit has no curve (unlimited, spherical polygon).
    #[cfg(feature = "test-hooks")]
    pub fn curve_searches(&self, directions: &[[f32; 3]]) -> Option<Vec<CurveSearch>> {
        let kernel = Bindings::new(&self.data, CountsWork);
        if ![joint::SWING_ELLIPSE, joint::SWING_POLYGON].contains(&kernel.limits.kind[1]) {
            return None;
        }
        let search = |d: &[f32; 3]| {
            kernel.work.set(SearchWork::default());
            let hit = kernel.nearest_on_curve(glam::Vec3::from_array(*d));
            let work = kernel.work.get();
            CurveSearch {
                point: hit.point.to_array(),
                piece: hit.piece,
                t: hit.t,
                unsettled: hit.unsettled,
                frames: work.frames,
                samples: work.samples,
            }
        };
        Some(directions.iter().map(search).collect())
    }

    /// The swing curve's records as the twin reads them from the layout, for the test that it
    /// reads what the layout wrote: every piece, every sample with its boxes (B₂ low, high,
    /// B₃ low, high), and for an ellipse its six end records (b, b′, b″ at 0, then at its end)
    /// and its start table.
    #[cfg(feature = "test-hooks")]
    pub fn curve_records(&self) -> CurveRecords {
        let k = self.bindings();
        let [_, pieces, samples, _] = k.limits.counts;
        let ellipse = k.limits.kind[1] == joint::SWING_ELLIPSE;
        let table = TABLE_AZIMUTHS * TABLE_HEIGHTS;
        CurveRecords {
            pieces: (0..pieces).map(|i| k.piece(i)).collect(),
            samples: (0..samples).map(|i| (k.sample(i), k.sample_boxes(i))).collect(),
            ends: if ellipse { (0..6).map(|i| k.ellipse_end(i)).collect() } else { Vec::new() },
            start_table: if ellipse { (0..table as u32).map(|i| k.start_table(i)).collect() } else { Vec::new() },
        }
    }

    /// Samples `range` of the stream, classifies each sample by status alone and tallies.
    pub fn tally(&self, sampler: Sampler, seed: u64, range: Range<u64>, progress: impl Fn(u64) + Sync) -> Tallies {
        let lanes = status_groups::LaneLimits::new(&self.bindings());
        let blocks = (range.end - range.start).div_ceil(BLOCK as u64);
        (0..blocks)
            .into_par_iter()
            .fold(Tallies::default, |mut t, b| {
                let kernel = self.bindings();
                let start = range.start + b * BLOCK as u64;
                let end = (start + BLOCK as u64).min(range.end);
                let mut i = start;
                if let Some(limits) = &lanes {
                    let (mut group, mut words) = ([[0f32; 4]; status_groups::LANES], [0u32; status_groups::LANES]);
                    while i + status_groups::LANES as u64 <= end {
                        samples_f32(sampler, seed, i, &mut group);
                        if status_groups::group_fits(&group) {
                            status_groups::status_group(limits, &group, &mut words);
                        } else {
                            for (w, q) in words.iter_mut().zip(&group) {
                                *w = kernel.status_word(Vec4::from_array(*q));
                            }
                        }
                        for (l, w) in words.iter().enumerate() {
                            t[sampler.randomization(i + l as u64)][(w & 0xff) as usize] += 1;
                        }
                        i += status_groups::LANES as u64;
                    }
                }
                for i in i..end {
                    let q = sample_f32(sampler, seed, i);
                    t[sampler.randomization(i)][kernel.evaluate_status(q) as usize] += 1;
                }
                progress(end - start);
                t
            })
            .reduce(Tallies::default, crate::tally::add_tallies)
    }

    /// Counts the samples of `range` valid in `self`, in `other`, in both.
    pub fn compare(
        &self,
        other: &CpuTwin<H>,
        sampler: Sampler,
        seed: u64,
        range: Range<u64>,
        progress: impl Fn(u64) + Sync,
    ) -> Comparison {
        let blocks = (range.end - range.start).div_ceil(BLOCK as u64);
        (0..blocks)
            .into_par_iter()
            .fold(Comparison::default, |mut c, b| {
                let (ka, kb) = (self.bindings(), other.bindings());
                let start = range.start + b * BLOCK as u64;
                let end = (start + BLOCK as u64).min(range.end);
                for i in start..end {
                    let q = sample_f32(sampler, seed, i);
                    c.add(ka.evaluate_status(q) == STATUS_VALID, kb.evaluate_status(q) == STATUS_VALID);
                }
                progress(end - start);
                c
            })
            .reduce(Comparison::default, Comparison::merge)
    }
}

/// The f32 samples `first..first + out.len()` of a stream, as the GPU and [`CpuTwin::tally`]
/// draw them (the random and QMC samplers' through the vectorized generator), at the CPU path
/// [`CpuPath::active`].
pub fn samples_f32(sampler: Sampler, seed: u64, first: u64, out: &mut [[f32; 4]]) {
    CpuPath::active().run(Samples { sampler, seed, first, out })
}

/// [`samples_f32`] as work for [`CpuPath::run`].
struct Samples<'a> {
    sampler: Sampler,
    seed: u64,
    first: u64,
    out: &'a mut [[f32; 4]],
}

impl AtCpuPath for Samples<'_> {
    type Output = ();
    #[inline(always)]
    fn run<L: Lane>(self) {
        let (sampler, seed) = (self.sampler, self.seed);
        match sampler {
            // The sampler named, not passed on: a constant that folds out of the loop.
            Sampler::Random => return sampling::stream_samples(Sampler::Random, seed, self.first, self.out),
            Sampler::Qmc => return sampling::stream_samples(Sampler::Qmc, seed, self.first, self.out),
            Sampler::Grid { .. } => {}
        }
        for (l, q) in self.out.iter_mut().enumerate() {
            *q = sample_f32(sampler, seed, self.first + l as u64).to_array();
        }
    }
}

/// Sample `index` of the stream in f32, as the shader draws it (up to rounding): Shoemake's
/// map in f32 for the random and QMC samplers, the f64 grid rounded.
pub fn sample_f32(sampler: Sampler, seed: u64, index: u64) -> Vec4 {
    match sampler {
        Sampler::Grid { .. } => {
            let q = sampler.sample(seed, index);
            Vec4::new(q.x as f32, q.y as f32, q.z as f32, q.w as f32)
        }
        _ => Vec4::from_array(sampling::shoemake(sampler.point(seed, index))),
    }
}
