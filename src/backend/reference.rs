//! The f64 reference as a backend: every row by the reference's own evaluation, on all threads.

use super::Backend;
use super::ops::Op;
use crate::Result;
use crate::finish::Precision;
use crate::gpu::Timings;
use crate::joint::Joint;
use crate::sampling::Sampler;
use crate::tally::{Comparison, Tallies};
use rayon::prelude::*;
use std::ops::{Deref, Range};

/// The f64 reference on all threads.
pub(crate) struct Reference;

impl Backend for Reference {
    fn device_name(&self) -> &'static str {
        "reference"
    }

    fn run<O: Op, C: Deref<Target = [[f64; 4]]>>(
        &self,
        joint: &Joint,
        chunks: impl Iterator<Item = Result<C>>,
        precision: Precision,
        mut sink: impl FnMut(Vec<O::Host>) -> Result<()>,
    ) -> Result<Timings> {
        for chunk in chunks {
            let chunk = chunk?;
            sink(chunk.par_iter().with_min_len(256).map(|q| O::reference(joint, *q, precision)).collect())?;
        }
        Ok(Timings::default())
    }

    fn tally(
        &self,
        joint: &Joint,
        sampler: Sampler,
        seed: u64,
        range: Range<u64>,
        progress: &(dyn Fn(u64) + Sync),
    ) -> Result<Tallies> {
        Ok(crate::volume::tally_cpu(joint, sampler, seed, range, progress))
    }

    fn compare(&self, a: &Joint, b: &Joint, sampler: Sampler, seed: u64, range: Range<u64>) -> Result<Comparison> {
        Ok(crate::volume::compare_cpu(a, b, sampler, seed, range))
    }
}
