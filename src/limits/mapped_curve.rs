//! Nearest point, in great-circle angle, of a curve drawn in the swing-parameter plane and
//! mapped onto the sphere of limb directions: the boundary of ellipse and parameter-plane
//! polygon limits.
//!
//! Both swing maps are 1-Lipschitz from the parameter plane (Euclidean) to the sphere
//! (great-circle angle): axis-angle stretches radially by 1 and tangentially by sin θ/θ ≤ 1;
//! euler-xy has |∂d/∂α| = cos β ≤ 1 and |∂d/∂β| = 1, orthogonal. The search measures the chord
//! |d − b(t)| = 2 sin(g/2), which orders points as the angle g does, is cheaper, and is
//! 1-Lipschitz along the curve too (chord ≤ arc ≤ parameter length). That bounds the chord from
//! below over each sample interval. The search samples the curve, keeps every interval whose
//! bound does not exceed the best chord found (the global minimum lies in one of them), and
//! refines the kept intervals, most promising first, by golden-section search with a fixed
//! number of steps, dropping a bracket as soon as the bound shows it holds nothing better.
//! Golden-section search converges within its bracket; it finds the minimum of the interval
//! where the chord is unimodal there, which fine sampling makes the case except near centres of
//! curvature, where the chord is nearly flat and every local minimum is nearly as good.

use crate::swing_twist::{Parametrization, great_circle_angle};
use glam::DVec3;

/// Largest parameter-plane length between two samples of a curve.
pub const SAMPLE_SPACING: f64 = 6.0 * std::f64::consts::PI / 180.0;

/// Golden-section steps per kept interval: shrink any interval below 1e-16 of the curve.
const GOLDEN_STEPS: usize = 80;

/// A point of a swing boundary and its great-circle angle from the query direction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoundaryPoint {
    /// Great-circle angle from the query direction, radians, ≥ 0.
    pub distance: f64,
    /// The boundary point, a unit limb direction.
    pub point: DVec3,
}

impl BoundaryPoint {
    /// The nearer of two candidates (the first on ties).
    pub fn nearer(self, other: BoundaryPoint) -> BoundaryPoint {
        if other.distance < self.distance { other } else { self }
    }
}

/// The nearest point found so far by a search, measured by chord length.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChordSearch {
    chord: f64,
    point: DVec3,
}

impl ChordSearch {
    /// Nothing found yet.
    pub const START: ChordSearch = ChordSearch { chord: f64::INFINITY, point: DVec3::ZERO };

    fn nearer(self, other: ChordSearch) -> ChordSearch {
        if other.chord < self.chord { other } else { self }
    }

    /// The result, with its great-circle angle from `d`.
    pub fn finish(self, d: DVec3) -> BoundaryPoint {
        BoundaryPoint { distance: great_circle_angle(d, self.point), point: self.point }
    }
}

/// A curve piece t ∈ [0, 1] → swing parameters (radians), with `speed` an upper bound of
/// |dp/dt| in the parameter plane.
pub struct ParamCurve<F: Fn(f64) -> [f64; 2]> {
    /// The curve.
    pub at: F,
    /// Upper bound of the parameter-plane speed |dp/dt|.
    pub speed: f64,
}

impl<F: Fn(f64) -> [f64; 2]> ParamCurve<F> {
    /// Samples needed so that consecutive samples are at most [`SAMPLE_SPACING`] apart.
    fn sample_count(&self) -> usize {
        ((self.speed / SAMPLE_SPACING).ceil() as usize).max(2)
    }

    fn eval(&self, param: Parametrization, d: DVec3, t: f64) -> ChordSearch {
        let point = param.swing_direction((self.at)(t));
        ChordSearch { chord: (d - point).length(), point }
    }

    /// Continues a search for the point nearest to the unit direction `d` over this curve;
    /// `best` is what earlier curves of the same boundary gave.
    pub fn search(&self, param: Parametrization, d: DVec3, best: ChordSearch) -> ChordSearch {
        let n = self.sample_count();
        let step = 1.0 / n as f64;
        let reach = self.speed * step;
        let samples: Vec<(f64, ChordSearch)> = (0..=n)
            .map(|i| {
                let t = i as f64 * step;
                (t, self.eval(param, d, t))
            })
            .collect();
        let mut best = samples.iter().map(|s| s.1).fold(best, ChordSearch::nearer);
        let mut kept: Vec<(f64, f64, f64)> = samples
            .windows(2)
            .map(|w| (0.5 * (w[0].1.chord + w[1].1.chord - reach), w[0].0, w[1].0))
            .filter(|&(bound, _, _)| bound <= best.chord)
            .collect();
        kept.sort_by(|a, b| a.0.total_cmp(&b.0));
        for (bound, t0, t1) in kept {
            if bound <= best.chord {
                best = self.golden_section(param, d, t0, t1, best);
            }
        }
        best
    }

    /// The point of this curve nearest to the unit direction `d`.
    pub fn nearest(&self, param: Parametrization, d: DVec3) -> BoundaryPoint {
        self.search(param, d, ChordSearch::START).finish(d)
    }

    /// Golden-section search for the minimum over [lo, hi]; returns the better of it and
    /// `best`, and stops early once the bracket provably holds nothing better than `best`.
    fn golden_section(
        &self,
        param: Parametrization,
        d: DVec3,
        mut lo: f64,
        mut hi: f64,
        best: ChordSearch,
    ) -> ChordSearch {
        const INV_PHI: f64 = 0.618_033_988_749_894_9;
        let mut x1 = hi - INV_PHI * (hi - lo);
        let mut x2 = lo + INV_PHI * (hi - lo);
        let (mut f1, mut f2) = (self.eval(param, d, x1), self.eval(param, d, x2));
        for _ in 0..GOLDEN_STEPS {
            // Every point of the bracket lies within hi − lo of x1 and of x2.
            if f1.chord.min(f2.chord) - self.speed * (hi - lo) > best.chord {
                return best;
            }
            if f1.chord <= f2.chord {
                hi = x2;
                (x2, f2) = (x1, f1);
                x1 = hi - INV_PHI * (hi - lo);
                f1 = self.eval(param, d, x1);
            } else {
                lo = x1;
                (x1, f1) = (x2, f2);
                x2 = lo + INV_PHI * (hi - lo);
                f2 = self.eval(param, d, x2);
            }
        }
        best.nearer(f1).nearer(f2)
    }

    /// ∮ ω along the curve, ω the primitive of the sphere's area element (Green's theorem):
    /// the midpoint rule on chords, with one Richardson step for O(h⁴) error.
    pub fn area_integral(&self, param: Parametrization, pieces: usize) -> f64 {
        (4.0 * self.chord_integral(param, 2 * pieces) - self.chord_integral(param, pieces)) / 3.0
    }

    fn chord_integral(&self, param: Parametrization, pieces: usize) -> f64 {
        let mut sum = 0.0;
        let mut prev = (self.at)(0.0);
        for i in 1..=pieces {
            let next = (self.at)(i as f64 / pieces as f64);
            let mid = [0.5 * (prev[0] + next[0]), 0.5 * (prev[1] + next[1])];
            let step = [next[0] - prev[0], next[1] - prev[1]];
            sum += area_primitive(param, mid, step);
            prev = next;
        }
        sum
    }
}

/// The 1-form ω with dω = the sphere's area element pulled back to the parameter plane,
/// applied to `step` at `p`: axis-angle ω = (1 − cos ρ) dφ (polar coordinates ρ, φ of s),
/// euler-xy ω = −sin β dα (β clamped to ±π/2, where the region is clipped).
fn area_primitive(param: Parametrization, p: [f64; 2], step: [f64; 2]) -> f64 {
    match param {
        Parametrization::AxisAngle => {
            let rho = p[0].hypot(p[1]);
            // (1 − cos ρ)/ρ² written without cancellation; its limit at ρ = 0 is 1/2.
            let k = if rho > 0.0 { 2.0 * ((0.5 * rho).sin() / rho).powi(2) } else { 0.5 };
            k * (p[0] * step[1] - p[1] * step[0])
        }
        Parametrization::EulerXy => {
            let beta = p[1].clamp(-std::f64::consts::FRAC_PI_2, std::f64::consts::FRAC_PI_2);
            -beta.sin() * step[0]
        }
    }
}

/// Chords per curve for area integrals (relative error below 1e-12 after extrapolation).
pub const AREA_PIECES: usize = 4096;
