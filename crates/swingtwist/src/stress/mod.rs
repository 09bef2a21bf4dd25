//! Adversarial orientation families (`families`), and how a device's results agree with the
//! f64 reference on them (`agreement`): where a joint model or an implementation breaks.

mod agreement;
mod families;

pub use agreement::*;
pub use families::*;

use crate::evaluator::Evaluator;
use serde_json::{Value, json};
use std::time::Instant;
use swingtwist_core::{Joint, Result};
use swingtwist_devices::finish::Precision;

/// The stress report (`swingtwist stress --json`, one definition for every caller): each of
/// `families` (drawn by [`families`] with `samples` and `seed`) classified and clamped on
/// `evaluator` and compared with the reference; `progress` hears of each family's count. Its
/// `failures` count the results that disagree outside the band.
pub fn report(
    joint: &Joint,
    evaluator: &Evaluator,
    families: Vec<Family>,
    (samples, seed): (usize, u64),
    progress: impl Fn(u64),
) -> Result<Value> {
    let mut rows = Vec::new();
    let mut failures = 0;
    for family in families {
        let started = Instant::now();
        let classified = evaluator.classify_slice(joint, &family.quats)?;
        let clamped = evaluator.clamp_slice(joint, &family.quats, Precision::F64)?;
        let device_s = started.elapsed().as_secs_f64();
        let a = compare(joint, &family.quats, &classified, Some(&clamped));
        failures += a.failures;
        progress(a.samples as u64);
        rows.push(json!({
            "family": family.name, "samples": a.samples,
            "outside_band": a.outside_band, "outside_band_agree": a.outside_band_agree,
            "in_band": a.in_band, "in_band_disagreements": a.in_band_disagreements,
            "singular": a.singular, "max_swing_margin_diff": a.worst_swing_margin,
            "max_twist_margin_diff": a.worst_twist_margin, "max_clamp_diff": a.worst_clamp,
            "non_unique_clamps": a.non_unique_clamps, "failures": a.failures, "examples": a.examples,
            "device_s": device_s, "total_s": started.elapsed().as_secs_f64(),
        }));
    }
    Ok(json!({
        "joint": joint.name, "device": evaluator.device_name(), "adapter": evaluator.adapter_name(),
        "cpu_path": swingtwist_core::simd::CpuPath::active().name(),
        "band": BAND, "samples_per_family": samples, "seed": seed, "failures": failures, "families": rows,
    }))
}
