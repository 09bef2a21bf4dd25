//! What a picture shows, as unit directions on the sphere: the swing boundary, zero-twist
//! arrows, twist-range arcs and the sampled density of valid orientations. Drawing is in
//! `render`; everything here is plain geometry, testable without pixels.

pub use swingtwist_core::limits::outline::{EDGE_STEP, ELLIPSE_SEGMENTS, boundary_loop, edge_steps};

use glam::{DQuat, DVec3};
use rayon::prelude::*;
use std::f64::consts::{PI, TAU};
use swingtwist_core::Joint;
use swingtwist_core::limits::outline::slerp;
use swingtwist_core::sampling::{Sampler, fibonacci_direction};
use swingtwist_core::swing_twist::{Parametrization, limb_direction};

/// The zero-twist reference at limb direction `d`: the rotated x axis of the swing that points
/// the limb along `d`, and the rotated y axis (d × x).
pub fn zero_twist_frame(param: Parametrization, d: DVec3) -> [DVec3; 2] {
    let swing = param.swing_quat(param.swing_from_direction(d));
    [swing * DVec3::X, swing * DVec3::Y]
}

/// A short arrow on the sphere, from `from` along a tangent, ending at `to`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Arrow {
    /// The limb direction the arrow starts at.
    pub from: DVec3,
    /// Where it ends (a unit vector).
    pub to: DVec3,
}

/// Zero-twist arrows over `count` near-uniform (Fibonacci) directions, leaving out those within
/// `keep_off` radians of a singular direction, where no zero twist is defined.
pub fn zero_twist_arrows(param: Parametrization, count: u32, length: f64, keep_off: f64) -> Vec<Arrow> {
    (0..count)
        .map(|m| fibonacci_direction(m, count))
        .filter(|&d| param.singularity_distance(d) > keep_off)
        .map(|d| Arrow { from: d, to: (d + length * zero_twist_frame(param, d)[0]).normalize() })
        .collect()
}

/// The twist range at one limb direction, drawn as an arc of the reference vector's tips.
#[derive(Clone, Debug, PartialEq)]
pub struct TwistArc {
    /// The limb direction.
    pub at: DVec3,
    /// Points of the arc, unit vectors, from the lower bound to the upper.
    pub arc: Vec<DVec3>,
}

/// Points per drawn twist arc.
pub const ARC_POINTS: usize = 49;

/// Twist-range arcs at a few directions: six spread along the swing boundary (just inside it),
/// the centre of the swing region, and halfway from the centre to every other boundary one.
/// Nothing where the twist is unlimited.
pub fn twist_arcs(joint: &Joint, radius: f64) -> Vec<TwistArc> {
    let param = joint.parametrization;
    let sites: Vec<DVec3> = match boundary_loop(&joint.swing, param) {
        None => vec![DVec3::Z, DVec3::X, DVec3::Y, DVec3::NEG_X, DVec3::NEG_Y],
        Some(line) => {
            let ring = &line[..line.len() - 1];
            let inside = |d: DVec3| joint.swing.contains(param, param.swing_from_direction(d), d);
            let centre = region_centre(joint, ring);
            let boundary: Vec<DVec3> =
                (0..6).map(|k| ring[k * ring.len() / 6]).map(|b| slerp(b, centre, 0.06)).collect();
            let halfway = boundary.iter().step_by(2).map(|&b| slerp(b, centre, 0.5));
            std::iter::once(centre).chain(boundary.iter().copied()).chain(halfway).filter(|&d| inside(d)).collect()
        }
    };
    sites
        .into_iter()
        .filter(|&d| param.singularity_distance(d) > 2.0 * radius)
        .filter_map(|d| {
            let range = joint.twist.range_at(d)?;
            let (lo, hi) = if range.is_full() { (-PI, PI) } else { (range.min, range.max) };
            let [x, y] = zero_twist_frame(param, d);
            let arc = (0..ARC_POINTS)
                .map(|k| {
                    let tau = lo + (hi - lo) * k as f64 / (ARC_POINTS - 1) as f64;
                    (d * radius.cos() + (x * tau.cos() + y * tau.sin()) * radius.sin()).normalize()
                })
                .collect();
            Some(TwistArc { at: d, arc })
        })
        .collect()
}

/// A direction deep inside the swing region: of the boundary's mean direction, its antipode
/// (the inside of a region larger than a hemisphere) and a spread of directions, the one
/// farthest inside.
fn region_centre(joint: &Joint, ring: &[DVec3]) -> DVec3 {
    let param = joint.parametrization;
    let sum: DVec3 = ring.iter().copied().sum();
    let mean = if sum.length() > 1e-9 { sum.normalize() } else { DVec3::Z };
    let spread = (0..256).map(|m| swingtwist_core::sampling::fibonacci_direction(m, 256));
    let margin =
        |d: DVec3| joint.swing.query(param, param.swing_from_direction(d), d).map_or(f64::INFINITY, |q| q.margin);
    [mean, -mean]
        .into_iter()
        .chain(spread)
        .map(|d| (margin(d), d))
        .fold((f64::NEG_INFINITY, DVec3::Z), |best, c| if c.0 > best.0 { c } else { best })
        .1
}

/// An equal-area partition of the sphere into compact cells (Leopardi's recursive zonal
/// partition, one level): a round cell at each pole and rings between them whose cells are
/// about as tall as wide, so that none becomes a sliver near the poles.
#[derive(Clone, Debug, PartialEq)]
pub struct Cells {
    /// Each ring's top, as z (the first is the north pole, z = 1); the last ring ends at −1.
    tops: Vec<f64>,
    /// Cells in each ring.
    counts: Vec<usize>,
    /// Cells before each ring.
    first: Vec<usize>,
}

impl Cells {
    /// About `n` cells (at least 2), of equal area.
    pub fn new(n: usize) -> Cells {
        let n = n.max(2);
        let area = 4.0 * PI / n as f64;
        let cap = 2.0 * (1.0 / (n as f64).sqrt()).asin();
        let collars = if n > 2 { ((PI - 2.0 * cap) / area.sqrt()).round().max(1.0) as usize } else { 0 };
        let height = if collars > 0 { (PI - 2.0 * cap) / collars as f64 } else { 0.0 };
        let mut counts = vec![1];
        let mut carry = 0.0;
        for i in 0..collars {
            let (top, bottom) = (cap + i as f64 * height, cap + (i + 1) as f64 * height);
            let ideal = TAU * (top.cos() - bottom.cos()) / area + carry;
            let count = (ideal.round() as usize).max(1);
            carry = ideal - count as f64;
            counts.push(count);
        }
        counts.push(1);
        // The rounding's carry keeps the total at n; the tops below make the areas equal
        // whatever it is.
        let n = counts.iter().sum::<usize>();
        let first: Vec<usize> =
            counts.iter().scan(0, |before, &c| Some(std::mem::replace(before, *before + c))).collect();
        // Equal areas: a cap holding c cells of n has cos θ = 1 − 2c/n.
        let tops = first.iter().map(|&c| 1.0 - 2.0 * c as f64 / n as f64).collect();
        Cells { tops, counts, first }
    }

    /// How many cells there are.
    pub fn len(&self) -> usize {
        self.first.last().unwrap_or(&0) + self.counts.last().unwrap_or(&0)
    }

    /// Whether there are none (never: at least two).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The cell holding the unit direction `d`.
    pub fn of(&self, d: DVec3) -> usize {
        let ring = self.tops.partition_point(|&top| top >= d.z).saturating_sub(1).min(self.counts.len() - 1);
        let turn = (d.y.atan2(d.x) + PI) / TAU;
        let sector = ((turn * self.counts[ring] as f64) as usize).min(self.counts[ring] - 1);
        self.first[ring] + sector
    }
}

/// Valid fraction of sampled orientations binned by limb direction, over the equal-area cells
/// of [`Cells`]: `2·bands²` of them.
#[derive(Clone, Debug, PartialEq)]
pub struct DensityMap {
    cells: Cells,
    valid: Vec<u64>,
    total: Vec<u64>,
}

impl DensityMap {
    /// How many cells a map of `bands` has.
    pub fn cells(bands: usize) -> usize {
        2 * bands * bands
    }

    /// Samples `samples` Haar-random orientations (the `random` sampler of `volume`, seed
    /// `seed`) and classifies each by status alone; `progress` hears of sample counts as they
    /// are done.
    pub fn sample(joint: &Joint, samples: u64, seed: u64, bands: usize, progress: &(dyn Fn(u64) + Sync)) -> DensityMap {
        let cells = Cells::new(Self::cells(bands));
        let empty = || (vec![0u64; cells.len()], vec![0u64; cells.len()]);
        const CHUNK: u64 = 1 << 16;
        let (valid, total) = (0..samples.div_ceil(CHUNK))
            .into_par_iter()
            .fold(empty, |(mut valid, mut total), chunk| {
                let (first, end) = (chunk * CHUNK, ((chunk + 1) * CHUNK).min(samples));
                for i in first..end {
                    let q: DQuat = Sampler::Random.sample(seed, i);
                    let cell = cells.of(limb_direction(q));
                    total[cell] += 1;
                    valid[cell] += (joint.status_only(q.to_array()) == swingtwist_core::Status::Valid) as u64;
                }
                progress(end - first);
                (valid, total)
            })
            .reduce(empty, |(mut v1, mut t1), (v2, t2)| {
                v1.iter_mut().zip(&v2).for_each(|(a, b)| *a += b);
                t1.iter_mut().zip(&t2).for_each(|(a, b)| *a += b);
                (v1, t1)
            });
        DensityMap { cells, valid, total }
    }

    /// The valid fraction in the cell holding direction `d` (0 for an empty cell).
    pub fn fraction_at(&self, d: DVec3) -> f64 {
        let cell = self.cells.of(d);
        if self.total[cell] == 0 { 0.0 } else { self.valid[cell] as f64 / self.total[cell] as f64 }
    }

    /// The largest valid fraction of any cell.
    pub fn largest_fraction(&self) -> f64 {
        self.valid
            .iter()
            .zip(&self.total)
            .filter(|(_, t)| **t > 0)
            .map(|(v, t)| *v as f64 / *t as f64)
            .fold(0.0, f64::max)
    }

    /// Mean samples per cell.
    pub fn samples_per_cell(&self) -> f64 {
        self.total.iter().sum::<u64>() as f64 / self.total.len() as f64
    }
}
