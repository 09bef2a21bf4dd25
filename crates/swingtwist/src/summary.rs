//! The summaries that commands report, one definition each for the command line and the Python
//! package: a batch's status counts (classify, clamp), a volume run's counts with what they were
//! counted over (joint fingerprint, sampler, seed, stream, ranges), which merge exactly across
//! shards (volume, merge), and a two-joint comparison (compare).

use serde_json::{Value, json};
use std::ops::Range;
use swingtwist_core::joint::{Joint, SINGULAR_BIT, Status};
use swingtwist_core::sampling::{QMC_RANDOMIZATIONS, SO3_VOLUME, Sampler, Shard};
use swingtwist_core::{Error, Result};
use swingtwist_devices::tally::{Comparison, Tallies, add_tallies};

/// The `counts` object of every summary that classifies: a count per status, by the status's
/// name (valid, swing_out, twist_out, both_out, invalid), whatever is counted (rows, samples,
/// frames).
pub fn status_counts_json<T: Copy + Into<u64>>(statuses: &[T; 5]) -> Value {
    Value::Object(Status::ALL.iter().map(|s| (s.name().to_string(), json!(statuses[*s as usize].into()))).collect())
}

/// Status counts of a batch of classifications: its summary's `rows`, `counts` and
/// `singular`, as the command line and the Python package report them.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct StatusCounts {
    statuses: [usize; 5],
    singular: usize,
}

impl StatusCounts {
    /// Adds rows by their statuses and singular flags.
    pub fn add(&mut self, results: impl Iterator<Item = (Status, bool)>) {
        for (status, singular) in results {
            self.statuses[status as usize] += 1;
            self.singular += singular as usize;
        }
    }

    /// Adds rows by their status codes ([`swingtwist_core::Classification::code`]), in runs of 255
    /// counted in bytes: such a count vectorizes, where counting in words does not.
    pub fn add_codes(&mut self, codes: &[u8]) {
        for run in codes.chunks(255) {
            let count = |test: &dyn Fn(u8) -> bool| run.iter().fold(0u8, |n, &c| n + test(c) as u8) as usize;
            for status in Status::ALL {
                self.statuses[status as usize] += count(&|c| c & !SINGULAR_BIT == status as u8);
            }
            self.singular += count(&|c| c & SINGULAR_BIT != 0);
        }
    }

    /// The counts of both.
    pub fn merge(mut self, other: StatusCounts) -> StatusCounts {
        for (a, b) in self.statuses.iter_mut().zip(other.statuses) {
            *a += b;
        }
        self.singular += other.singular;
        self
    }

    /// `rows`, `counts` ([`status_counts_json`]) and `singular`.
    pub fn json(&self) -> Value {
        let statuses = self.statuses.map(|n| n as u64);
        json!({
            "rows": self.statuses.iter().sum::<usize>(),
            "counts": status_counts_json(&statuses),
            "singular": self.singular,
        })
    }
}

/// What a clamp moved: the rows (or frames) it changed, and the rotations between each and its
/// clamp, for `changed`, `largest_correction` and `mean_correction`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Corrections {
    /// Rows whose clamp differs from them.
    pub changed: usize,
    /// The largest rotation between a row and its clamp (radians).
    pub largest: f64,
    /// The sum of those rotations (radians), for the mean.
    pub total: f64,
}

impl Corrections {
    /// Adds a row and its clamp; a row left as it was, or one with no clamp (an invalid
    /// input's NaN), adds nothing.
    pub fn add(&mut self, input: [f64; 4], output: [f64; 4]) {
        if input == output || output.iter().any(|c| c.is_nan()) {
            return;
        }
        let angle = swingtwist_core::swing_twist::orientation_angle(
            glam::DQuat::from_array(input).normalize(),
            glam::DQuat::from_array(output),
        );
        self.add_angle(angle);
    }

    /// Adds a change by a rotation of `angle` radians.
    pub fn add_angle(&mut self, angle: f64) {
        self.changed += 1;
        self.largest = self.largest.max(angle);
        self.total += angle;
    }

    /// The mean correction of the rows changed (0 when none).
    pub fn mean(&self) -> f64 {
        if self.changed == 0 { 0.0 } else { self.total / self.changed as f64 }
    }

    /// `changed`, `largest_correction` and `mean_correction` (radians) into `summary`.
    pub fn report(&self, summary: &mut Value) {
        summary["changed"] = json!(self.changed);
        summary["largest_correction"] = json!(self.largest);
        summary["mean_correction"] = json!(self.mean());
    }
}

/// A fingerprint of a joint's limits (CRC-32 of their GPU layout), so that merged shards are
/// known to come from the same model.
pub fn fingerprint(joint: &Joint) -> String {
    let data = swingtwist_devices::shader_abi::JointData::new(joint);
    let mut crc = crc32fast::Hasher::new();
    crc.update(&data.definition());
    crc.update(&[joint.parametrization as u8]);
    format!("{:08x}", crc.finalize())
}

/// What a grid run's report says of its accuracy (`accuracy`): a grid has no error bound, and
/// measured on the paper shoulder it missed by more than random sampling's standard error
/// (the README's "Sampling and volumes").
pub const GRID_ACCURACY: &str =
    "deterministic, but without an error bound and not more accurate than random sampling of the same size";

/// One run's (or a merge's) counts and what they were counted over.
#[derive(Clone, Debug, PartialEq)]
pub struct VolumeCounts {
    /// The joint's name.
    pub joint: String,
    /// See [`fingerprint`].
    pub fingerprint: String,
    /// The sampler.
    pub sampler: Sampler,
    /// The stream's seed.
    pub seed: u64,
    /// Samples in the whole stream (all shards).
    pub stream_samples: u64,
    /// The sample ranges counted here, disjoint.
    pub ranges: Vec<Range<u64>>,
    /// Status tallies per QMC randomization (row 0 for random sampling).
    pub tallies: Tallies,
}

impl VolumeCounts {
    /// The counts of one run of `joint` over `range` of a stream of `stream_samples` samples.
    pub fn of_run(
        joint: &Joint,
        sampler: Sampler,
        seed: u64,
        stream_samples: u64,
        range: Range<u64>,
        tallies: Tallies,
    ) -> VolumeCounts {
        VolumeCounts {
            joint: joint.name.clone(),
            fingerprint: fingerprint(joint),
            sampler,
            seed,
            stream_samples,
            ranges: vec![range],
            tallies,
        }
    }

    fn total(&self) -> [u64; 5] {
        let mut t = [0; 5];
        for row in &self.tallies {
            for (x, y) in t.iter_mut().zip(row) {
                *x += y;
            }
        }
        t
    }

    /// The report: counts, the valid fraction of SO(3) with a 95% interval, the volume.
    pub fn summary(&self) -> Value {
        let t = self.total();
        let samples: u64 = t.iter().sum();
        let valid = t[Status::Valid as usize];
        let n = samples as f64;
        let fraction = if samples > 0 { valid as f64 / n } else { f64::NAN };
        let ci95 = match self.sampler {
            Sampler::Random => wilson(valid as f64, n),
            Sampler::Qmc => randomization_interval(&self.tallies),
            Sampler::Grid { .. } => None,
        };
        let swing_inside = t[Status::Valid as usize] + t[Status::TwistOut as usize];
        let counts = status_counts_json(&t);
        json!({
            "joint": self.joint, "fingerprint": self.fingerprint, "sampler": self.sampler.name(), "seed": self.seed,
            "stream_samples": self.stream_samples,
            "ranges": self.ranges.iter().map(|r| [r.start, r.end]).collect::<Vec<_>>(),
            "samples": samples, "fraction": fraction, "ci95": ci95,
            "volume": fraction * SO3_VOLUME, "volume_ci95": ci95.map(|c| c.map(|x| x * SO3_VOLUME)),
            "swing_area_fraction": swing_inside as f64 / n,
            "counts": counts, "tallies": self.tallies[..self.sampler.randomizations()].to_vec(),
            "grid": matches!(self.sampler, Sampler::Grid { .. }).then(|| [self.sampler.grid_shape().0, self.sampler.grid_shape().1]),
            "accuracy": matches!(self.sampler, Sampler::Grid { .. }).then_some(GRID_ACCURACY),
        })
    }

    /// Reads back what [`Self::summary`] wrote.
    pub fn from_summary(v: &Value, source: &str) -> Result<VolumeCounts> {
        let bad = |what: &str| Error::VolumeResults(format!("{source}: not a swingtwist volume result ({what})"));
        let sampler = match v["sampler"].as_str() {
            Some("random") => Sampler::Random,
            Some("qmc") => Sampler::Qmc,
            Some("grid") => {
                let shape =
                    |k: usize| v["grid"][k].as_u64().and_then(|x| u32::try_from(x).ok()).ok_or_else(|| bad("grid"));
                Sampler::Grid { twists: shape(0)?, directions: shape(1)? }
            }
            _ => return Err(bad("sampler")),
        };
        let ranges = v["ranges"]
            .as_array()
            .ok_or_else(|| bad("ranges"))?
            .iter()
            .map(|r| Some(r[0].as_u64()?..r[1].as_u64()?))
            .collect::<Option<Vec<_>>>()
            .ok_or_else(|| bad("ranges"))?;
        // A row per randomization of the sampler (older versions wrote eight for every sampler,
        // the rows it does not have all zero).
        let rows = v["tallies"]
            .as_array()
            .filter(|rows| rows.len() == sampler.randomizations() || rows.len() == QMC_RANDOMIZATIONS as usize)
            .ok_or_else(|| bad("tallies"))?;
        let mut tallies: Tallies = Default::default();
        for (i, (row, values)) in tallies.iter_mut().zip(rows).enumerate() {
            let values = values.as_array().filter(|a| a.len() == 5).ok_or_else(|| bad("tallies"))?;
            for (x, y) in row.iter_mut().zip(values) {
                *x = y.as_u64().ok_or_else(|| bad("tallies"))?;
            }
            if i >= sampler.randomizations() && row.iter().any(|&x| x != 0) {
                return Err(bad("tallies of randomizations the sampler does not have"));
            }
        }
        Ok(VolumeCounts {
            joint: v["joint"].as_str().ok_or_else(|| bad("joint"))?.to_string(),
            fingerprint: v["fingerprint"].as_str().ok_or_else(|| bad("fingerprint"))?.to_string(),
            sampler,
            seed: v["seed"].as_u64().ok_or_else(|| bad("seed"))?,
            stream_samples: v["stream_samples"].as_u64().ok_or_else(|| bad("stream_samples"))?,
            ranges,
            tallies,
        })
    }

    /// Adds another part of the same stream; an error when the parts differ in joint, sampler,
    /// seed or stream, or overlap.
    pub fn merge(mut self, other: VolumeCounts) -> Result<VolumeCounts> {
        let same = self.fingerprint == other.fingerprint
            && self.sampler == other.sampler
            && self.seed == other.seed
            && self.stream_samples == other.stream_samples;
        if !same {
            return Err(Error::VolumeResults(format!(
                "cannot merge runs of different streams: {} ({}, {}, seed {}, {} samples) and {} ({}, {}, seed {}, {} samples)",
                self.joint,
                self.fingerprint,
                self.sampler.name(),
                self.seed,
                self.stream_samples,
                other.joint,
                other.fingerprint,
                other.sampler.name(),
                other.seed,
                other.stream_samples
            )));
        }
        for a in &self.ranges {
            for b in &other.ranges {
                if a.start < b.end && b.start < a.end {
                    return Err(Error::VolumeResults(format!(
                        "cannot merge runs that overlap: samples {a:?} and {b:?}"
                    )));
                }
            }
        }
        self.ranges.extend(other.ranges);
        self.ranges.sort_by_key(|r| r.start);
        self.tallies = add_tallies(self.tallies, other.tallies);
        Ok(self)
    }
}

/// Wilson's 95% interval for a binomial proportion.
fn wilson(k: f64, n: f64) -> Option<[f64; 2]> {
    if n == 0.0 {
        return None;
    }
    let z = 1.959_963_984_540_054;
    let p = k / n;
    let centre = (p + z * z / (2.0 * n)) / (1.0 + z * z / n);
    let half = z / (1.0 + z * z / n) * (p * (1.0 - p) / n + z * z / (4.0 * n * n)).sqrt();
    Some([centre - half, centre + half])
}

/// The mean of the randomizations' fractions ± t(7, 0.975) standard errors.
fn randomization_interval(tallies: &Tallies) -> Option<[f64; 2]> {
    let fractions: Vec<f64> = tallies
        .iter()
        .filter(|row| row.iter().sum::<u64>() > 0)
        .map(|row| row[Status::Valid as usize] as f64 / row.iter().sum::<u64>() as f64)
        .collect();
    let r = fractions.len() as f64;
    if fractions.len() < 2 {
        return None;
    }
    let mean = fractions.iter().sum::<f64>() / r;
    let var = fractions.iter().map(|f| (f - mean).powi(2)).sum::<f64>() / (r - 1.0);
    let t = 2.364_624_251_592_785; // Student's t, 7 degrees of freedom
    let half = t * (var / r).sqrt();
    Some([mean - half, mean + half])
}

/// A volume run's summary (`volume`): its counts' summary and the shard it ran.
pub fn volume_run(counts: &VolumeCounts, shard: Shard) -> Value {
    let mut summary = counts.summary();
    summary["shard"] = json!(shard.to_string());
    summary
}

/// Shards merged (`merge`): their counts' summary, and whether they cover the whole stream.
pub fn merged(counts: &VolumeCounts) -> Value {
    let mut summary = counts.summary();
    let covered: u64 = counts.ranges.iter().map(|r| r.end - r.start).sum();
    summary["complete"] = json!(covered == counts.stream_samples);
    summary
}

/// A comparison's summary (`compare`) of joints `[first, second]` over a stream: volumes
/// (rad³) of A∩B, A∖B, B∖A and the Jaccard index |A∩B|/|A∪B|.
pub fn comparison(c: &Comparison, [first, second]: [&Joint; 2], sampler: Sampler, seed: u64) -> Value {
    let n = c.samples as f64;
    let volume = |k: u64| k as f64 / n * SO3_VOLUME;
    let union = c.both + c.first_only + c.second_only;
    json!({
        "samples": c.samples,
        "overlap": {"both": c.both, "first_only": c.first_only, "second_only": c.second_only},
        "volume_both": volume(c.both), "volume_first_only": volume(c.first_only),
        "volume_second_only": volume(c.second_only),
        "volume_first": volume(c.both + c.first_only), "volume_second": volume(c.both + c.second_only),
        "jaccard": if union > 0 { c.both as f64 / union as f64 } else { f64::NAN },
        "first": first.name, "second": second.name, "sampler": sampler.name(), "seed": seed,
    })
}
