//! The status of an axis-angle joint with an ellipse and a constant (or no) twist, in f32 and
//! without atan2: the screen that decides almost every row of status-only work before the f64
//! lanes see it. A row it cannot vouch for is marked [`UNSURE`] and goes to the f64 lanes, so
//! that the statuses stay the reference's.
//!
//! With sin2 = x² + y², cos2 = z² + w², n = sin2 + cos2 and C = xw − yz, the swing angle θ has
//! cos θ = (cos2 − sin2)/n, and u = C²/(sin2·cos2) is the squared x-component of the swing axis.
//! The reference's test (θ·ux·k1)² + (θ·uy·k2)² ≤ 1 (k the tolerant inverse radii) is θ² ≤ ρ with
//! ρ = 1/(u·k1² + (1 − u)·k2²), that is cos θ ≥ cos √ρ, or D = (cos2 − sin2) − n·cos √ρ ≥ 0:
//! one division and a series (cos √ρ is entire in ρ), no square root, no normalization (D is
//! homogeneous). The design note's tan²(R(u)/2) in u has a pole near [0, 1] for elongated
//! ellipses; cos √ρ has none.

use super::twist_arc::TwistArc;
use crate::lane::{AtLevel, Lane};
use crate::limits::{SwingLimit, TwistLimit};
use crate::{Joint, Parametrization};
use std::f64::consts::PI;

/// The code of a row the screen leaves to the f64 lanes (statuses are 0–3).
pub const UNSURE: u8 = 0xff;

/// cos² of the half swing angle, as a share of |q|², below which a row is left to the lanes:
/// the limb within 0.063 rad of the singular −z (the lanes hand rows back from 0.05 rad,
/// the singular flag is set within 1e-6).
const NEAR_SINGULAR_COS2: f32 = 1e-3;

/// |q|² outside which a row is left to the lanes: inside it, sin2·cos2 ≤ |q|⁴/4 stays within
/// f32's range.
const NORM_RANGE: std::ops::RangeInclusive<f32> = 1e-18..=1e18;

/// Terms after the first of the series of cos √ρ (0 ≤ ρ ≤ π²): to ρ⁹, the next term under
/// 4e-9.
const COS_SQRT_TERMS: u32 = 9;

/// The smallest tolerant radius the screen takes (rad): below it the inner cone θ < r/2 is too
/// thin for the band's argument (see [`EllipseCosine::band`]).
const SMALLEST_RADIUS: f64 = 0.01;

/// An axis-angle ellipse with a constant or no twist range, prepared for the f32 screen.
#[derive(Clone, Copy)]
pub struct EllipseCosine {
    /// k1², k2²: the squared tolerant inverse radii.
    k_squared: [f32; 2],
    /// |D| ≤ band·n leaves a row to the lanes.
    band: f32,
    /// The twist's arc, or `None` for no twist limit.
    twist: Option<TwistArc>,
}

/// A row of four components, f32 or f64.
pub trait Row: Copy + Sync {
    /// Its components rounded to f32.
    fn f32s(self) -> [f32; 4];
    /// Its components as f64.
    fn f64s(self) -> [f64; 4];
}

impl Row for [f32; 4] {
    #[inline(always)]
    fn f32s(self) -> [f32; 4] {
        self
    }
    #[inline(always)]
    fn f64s(self) -> [f64; 4] {
        self.map(f64::from)
    }
}

impl Row for [f64; 4] {
    #[inline(always)]
    fn f32s(self) -> [f32; 4] {
        self.map(|c| c as f32)
    }
    #[inline(always)]
    fn f64s(self) -> [f64; 4] {
        self
    }
}

impl EllipseCosine {
    /// The screen for `joint`, when it is an axis-angle ellipse with no twist limit or a
    /// constant one that a [`TwistArc`] tests, and its radii are not below
    /// [`SMALLEST_RADIUS`].
    pub fn new(joint: &Joint) -> Option<EllipseCosine> {
        let SwingLimit::Ellipse(e) = &joint.swing else { return None };
        if joint.parametrization != Parametrization::AxisAngle {
            return None;
        }
        let twist = match &joint.twist {
            TwistLimit::Unlimited => None,
            TwistLimit::Constant(r) if r.is_full() => None,
            TwistLimit::Constant(r) => Some(TwistArc::new(joint.parametrization, [r.min, r.max])?),
            TwistLimit::Varying(_) => return None,
        };
        let k = e.tolerant_inverse_radii();
        let radii = k.map(|k| 1.0 / k);
        let band = Self::band(radii)?;
        Some(EllipseCosine { k_squared: k.map(|k| (k * k) as f32), band: band as f32, twist })
    }

    /// The band, as a share of n, that holds every error of D: the f32 arithmetic (some 16 ε
    /// on D), the series and its rounding (1e-6), and the error of u, 6ε/sin θ, through
    /// |dG/du| ≤ ½·ρ²·|k1² − k2²| (G = cos √ρ; |dG/dρ| ≤ ½), taken where sin θ is smallest on
    /// the rows the band must decide: θ from r_min/2 (below it D > (cos(r_min/2) − cos r_min)·n
    /// whatever u, and that must exceed four bands) to the near-singular cut; all times four.
    /// Rounding an f64 input to f32 moves θ by about 1e-7 rad, which the same terms cover.
    fn band(radii: [f64; 2]) -> Option<f64> {
        let (smallest, largest) = (radii[0].min(radii[1]), radii[0].max(radii[1]).min(PI));
        if smallest < SMALLEST_RADIUS {
            return None;
        }
        let eps = f32::EPSILON as f64;
        let near_singular = 2.0 * (NEAR_SINGULAR_COS2 as f64).sqrt().asin();
        let sin_least = (0.5 * smallest).sin().min(near_singular.sin());
        let slope = 0.5 * largest.powi(4) * (1.0 / (radii[0] * radii[0]) - 1.0 / (radii[1] * radii[1])).abs();
        let band = 4.0 * (16.0 * eps + 1e-6 + slope * (8.0 * eps / sin_least + 4.0 * eps));
        (4.0 * band < (0.5 * smallest).cos() - smallest.cos()).then_some(band)
    }

    /// Status codes of `rows` into `codes` ([`UNSURE`] where the lanes must decide),
    /// branch-free so that the loop vectorizes at the caller's target features.
    #[inline(always)]
    pub fn screen<R: Row>(&self, rows: &[R], codes: &mut [u8]) {
        match &self.twist {
            Some(arc) => self.screen_with(arc, rows, codes),
            None => self.screen_with(&FreeTwist, rows, codes),
        }
    }

    #[inline(always)]
    fn screen_with<T: TwistTest, R: Row>(&self, twist: &T, rows: &[R], codes: &mut [u8]) {
        for (row, code) in rows.iter().zip(codes.iter_mut()) {
            *code = self.code(twist, row.f32s());
        }
    }

    /// One row's code.
    #[inline(always)]
    fn code<T: TwistTest>(&self, twist: &T, [x, y, z, w]: [f32; 4]) -> u8 {
        let (sin2, cos2) = (x * x + y * y, z * z + w * w);
        let n = sin2 + cos2;
        let c = x * w - y * z;
        let u = (c * c / (sin2 * cos2).max(f32::MIN_POSITIVE)).min(1.0);
        let [k1, k2] = self.k_squared;
        let rho = (1.0 / (k2 + u * (k1 - k2))).min((PI * PI) as f32);
        let d = (cos2 - sin2) - n * cos_sqrt(rho);
        let usable = NORM_RANGE.contains(&n);
        let (twist_in, near_end) = twist.contains(z, w);
        let unsure = !usable | (cos2 < NEAR_SINGULAR_COS2 * n) | (d.abs() <= self.band * n) | near_end;
        let status = (d < 0.0) as u8 | ((!twist_in) as u8) << 1;
        if unsure { UNSURE } else { status }
    }
}

/// The twist's part of the screen: whether (z, w)'s twist is inside, and whether it is too
/// near an end to tell. (A trait, not a closure: a closure would not inherit the caller's
/// target features.)
trait TwistTest {
    fn contains(&self, z: f32, w: f32) -> (bool, bool);
}

impl TwistTest for TwistArc {
    #[inline(always)]
    fn contains(&self, z: f32, w: f32) -> (bool, bool) {
        self.contains_f32(z, w)
    }
}

/// No twist limit.
struct FreeTwist;

impl TwistTest for FreeTwist {
    #[inline(always)]
    fn contains(&self, _: f32, _: f32) -> (bool, bool) {
        (true, false)
    }
}

/// The f32 screen of a block as work for [`Level::run`] (its lanes type unused: the screen's
/// loop is vectorized by the compiler at the level's target features).
pub struct Screen<'a, R> {
    pub test: &'a EllipseCosine,
    pub rows: &'a [R],
    pub codes: &'a mut [u8],
}

impl<R: Row> AtLevel for Screen<'_, R> {
    type Output = ();
    #[inline(always)]
    fn run<L: Lane>(self) {
        self.test.screen(self.rows, self.codes)
    }
}

/// cos √ρ for 0 ≤ ρ ≤ π² by its series to ρ⁹ (the next term is under 4e-9), nested so that
/// each step is one multiplication by a constant: 1 − ρ/(1·2)·(1 − ρ/(3·4)·(1 − …)).
#[inline(always)]
pub fn cos_sqrt(rho: f32) -> f32 {
    let mut g = 1.0f32;
    let mut k = COS_SQRT_TERMS;
    while k > 0 {
        let inverse = 1.0 / ((2 * k) * (2 * k - 1)) as f32;
        g = 1.0 - rho * inverse * g;
        k -= 1;
    }
    g
}
