//! What a picture shows, as unit directions on the sphere: the swing boundary, zero-twist
//! arrows, twist-range arcs and the sampled density of valid orientations. Drawing is in
//! `render`; everything here is plain geometry, testable without pixels.

pub use crate::limits::outline::{EDGE_STEP, ELLIPSE_SEGMENTS, boundary_loop, edge_steps};

use crate::Joint;
use crate::limits::outline::slerp;
use crate::sampling::{Sampler, fibonacci_direction};
use crate::swing_twist::{Parametrization, limb_direction};
use glam::{DQuat, DVec3};
use rayon::prelude::*;
use std::f64::consts::{PI, TAU};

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
            let sum: DVec3 = ring.iter().copied().sum();
            let centre = if sum.length() > 1e-9 { sum.normalize() } else { DVec3::Z };
            let inside = |d: DVec3| joint.swing.contains(param.swing_from_direction(d), d);
            let centre = if inside(centre) { centre } else { DVec3::Z };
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

/// Valid fraction of sampled orientations binned by limb direction, over equal-area cells:
/// `bands` bands of equal height in z, each split into `2·bands` sectors.
#[derive(Clone, Debug, PartialEq)]
pub struct DensityMap {
    bands: usize,
    valid: Vec<u64>,
    total: Vec<u64>,
}

impl DensityMap {
    /// Samples `samples` Haar-random orientations (the `random` sampler of `volume`, seed
    /// `seed`) and classifies each by status alone.
    pub fn sample(joint: &Joint, samples: u64, seed: u64, bands: usize) -> DensityMap {
        let cells = 2 * bands * bands;
        let empty = || (vec![0u64; cells], vec![0u64; cells]);
        const CHUNK: u64 = 1 << 16;
        let (valid, total) = (0..samples.div_ceil(CHUNK))
            .into_par_iter()
            .fold(empty, |(mut valid, mut total), chunk| {
                for i in chunk * CHUNK..((chunk + 1) * CHUNK).min(samples) {
                    let q: DQuat = Sampler::Random.sample(seed, i);
                    let cell = Self::cell_of(bands, limb_direction(q));
                    total[cell] += 1;
                    valid[cell] += (joint.status_only(q.to_array()) == crate::Status::Valid) as u64;
                }
                (valid, total)
            })
            .reduce(empty, |(mut v1, mut t1), (v2, t2)| {
                v1.iter_mut().zip(&v2).for_each(|(a, b)| *a += b);
                t1.iter_mut().zip(&t2).for_each(|(a, b)| *a += b);
                (v1, t1)
            });
        DensityMap { bands, valid, total }
    }

    fn cell_of(bands: usize, d: DVec3) -> usize {
        let band = (((d.z + 1.0) * 0.5 * bands as f64) as usize).min(bands - 1);
        let sectors = 2 * bands;
        let turn = (d.y.atan2(d.x) + PI) / TAU;
        let sector = ((turn * sectors as f64) as usize).min(sectors - 1);
        band * sectors + sector
    }

    /// The valid fraction in the cell holding direction `d` (0 for an empty cell).
    pub fn fraction_at(&self, d: DVec3) -> f64 {
        let cell = Self::cell_of(self.bands, d);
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
