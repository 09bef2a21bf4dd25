//! Grassia's swing ellipse: f(p) = (p1/r1)² + (p2/r2)² − 1 ≤ 0 over the swing parameters.

use super::curve::area::{AREA_PIECES, area_integral};
use super::curve::piece::{Piece, PieceCurve};
use super::curve::quarter::QuarterArc;
use super::curve::root::Aim;
use super::curve::{BoundaryPoint, Place};
use super::shape::SwingShape;
use crate::simd::Lane;
use crate::swing_twist::Parametrization;
use crate::{Error, Result};
use glam::DVec3;
use std::f64::consts::PI;
use std::sync::OnceLock;

/// An ellipse in the swing-parameter plane, centred on the rest direction.
#[derive(Clone)]
pub struct Ellipse {
    radii: [f64; 2],
    /// The quarter arc prepared for each parametrization, on first use.
    arcs: [OnceLock<QuarterArc>; 2],
}

impl PartialEq for Ellipse {
    fn eq(&self, other: &Ellipse) -> bool {
        self.radii == other.radii
    }
}

impl std::fmt::Debug for Ellipse {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Ellipse").field("radii", &self.radii).finish()
    }
}

impl Ellipse {
    /// An ellipse with radii (radians) on the first and second swing parameter, each in (0, π).
    pub fn new(radii: [f64; 2]) -> Result<Self> {
        for r in radii {
            if !(r > 0.0 && r < PI) {
                return Err(Error::InvalidLimits(format!(
                    "ellipse radius {}° ({r} rad) is outside (0°, 180°)",
                    r.to_degrees()
                )));
            }
        }
        Ok(Ellipse { radii, arcs: Default::default() })
    }

    /// The radii, radians.
    pub fn radii(&self) -> [f64; 2] {
        self.radii
    }

    /// 1/(r + ε) for the radii r widened by the boundary tolerance ε, as
    /// [`SwingShape::contains`] tests against.
    pub fn tolerant_inverse_radii(&self) -> [f64; 2] {
        self.radii.map(|r| 1.0 / (r + super::BOUNDARY_TOLERANCE))
    }

    /// [`SwingShape::contains`] over any [`Lane`], given [`Self::tolerant_inverse_radii`].
    #[inline(always)]
    pub fn contains_lanes<L: Lane>([k1, k2]: [L; 2], [s1, s2]: [L; 2]) -> L::Mask {
        let (u, v) = (s1 * k1, s2 * k2);
        (u * u + v * v).le(L::splat(1.0))
    }

    /// The quarter arc under `param`, prepared (and its certificate checked) on first use.
    pub fn arc(&self, param: Parametrization) -> &QuarterArc {
        self.arcs[param as usize].get_or_init(|| QuarterArc::new(param, self.radii))
    }

    /// The f32 cosine status test of this ellipse under the axis-angle parametrization (see
    /// the twin's `ellipse_cosine` in swingtwist-devices), when its radii allow one (none below
    /// [`COSINE_SMALLEST_RADIUS`]).
    pub fn cosine_test(&self) -> Option<CosineTest> {
        let k = self.tolerant_inverse_radii();
        let band = cosine_band(k.map(|k| 1.0 / k))?;
        let widest = (1.0 / k[0].min(k[1])).min(PI);
        Some(CosineTest { k_squared: k.map(|k| k * k), band, outside_below: widest.cos() - COSINE_CLEARLY_OUTSIDE })
    }
}

/// An axis-angle ellipse's f32 cosine status test: θ ≤ R(u) tested as
/// D = (cos2 − sin2) − n·cos √ρ ≥ 0, ρ = 1/(u·k1² + (1 − u)·k2²).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CosineTest {
    /// k1², k2²: the squared tolerant inverse radii.
    pub k_squared: [f64; 2],
    /// |D| ≤ band·n leaves a row undecided.
    pub band: f64,
    /// cos θ below which the swing is outside whatever u (the widest radius' cosine, less
    /// [`COSINE_CLEARLY_OUTSIDE`]): a row near the singular −z is decided there.
    pub outside_below: f64,
}

/// How far below the widest radius' cosine a row's cos θ must lie for the cosine test to call
/// it outside near −z, where u is ill-conditioned: far above the test's f32 errors.
pub const COSINE_CLEARLY_OUTSIDE: f64 = 0.01;

/// cos² of the half swing angle, as a share of |q|², below which the cosine test leaves a row
/// undecided, unless clearly outside: the limb within 0.063 rad of the singular −z, where u is
/// ill-conditioned.
pub const COSINE_NEAR_SINGULAR: f64 = 1e-3;

/// The smallest tolerant radius the cosine test takes (rad): below it the inner cone θ < r/2
/// is too thin for its band's argument (see [`CosineTest::band`]).
pub const COSINE_SMALLEST_RADIUS: f64 = 0.01;

/// The band, as a share of n, that holds every error of the cosine test's D: the f32 arithmetic
/// (some 16 ε on D), the series and its rounding (1e-6), and the error of u, 6ε/sin θ, through
/// |dG/du| ≤ ½·ρ²·|k1² − k2²| (G = cos √ρ; |dG/dρ| ≤ ½), taken where sin θ is smallest on the
/// rows the band must decide: θ from r_min/2 (below it D > (cos(r_min/2) − cos r_min)·n
/// whatever u, and that must exceed four bands) to the near-singular cut; all times four.
/// Rounding an f64 input to f32 moves θ by about 1e-7 rad, which the same terms cover.
fn cosine_band(radii: [f64; 2]) -> Option<f64> {
    let (smallest, largest) = (radii[0].min(radii[1]), radii[0].max(radii[1]).min(PI));
    if smallest < COSINE_SMALLEST_RADIUS {
        return None;
    }
    let eps = f32::EPSILON as f64;
    let near_singular = 2.0 * COSINE_NEAR_SINGULAR.sqrt().asin();
    let sin_least = (0.5 * smallest).sin().min(near_singular.sin());
    let slope = 0.5 * largest.powi(4) * (1.0 / (radii[0] * radii[0]) - 1.0 / (radii[1] * radii[1])).abs();
    let band = 4.0 * (16.0 * eps + 1e-6 + slope * (8.0 * eps / sin_least + 4.0 * eps));
    (4.0 * band < (0.5 * smallest).cos() - smallest.cos()).then_some(band)
}

/// Places on the ellipse are its angle t (piece 0): the quarter arc's search starts from a
/// seed's t.
impl SwingShape for Ellipse {
    /// Inside the ellipse whose radii are [`BOUNDARY_TOLERANCE`](super::BOUNDARY_TOLERANCE)
    /// larger.
    fn contains(&self, _: Parametrization, swing: [f64; 2], _: DVec3) -> bool {
        Self::contains_lanes(self.tolerant_inverse_radii(), swing)
    }

    fn nearest(
        &self,
        param: Parametrization,
        swing: [f64; 2],
        d: DVec3,
        seed: Option<Place>,
        aim: Aim,
    ) -> (BoundaryPoint, bool) {
        let t = match seed {
            Some(Place::Curve { t, .. } | Place::Corner { t, .. }) => Some(t),
            _ => None,
        };
        let hit = self.arc(param).nearest(d, t, aim);
        let place = if hit.corner { Place::Corner { piece: 0, t: hit.t } } else { Place::Curve { piece: 0, t: hit.t } };
        (BoundaryPoint::found(d, hit.point, place, aim), self.contains(param, swing, d))
    }

    fn tangent(&self, param: Parametrization, place: Place) -> Option<DVec3> {
        match place {
            Place::Curve { t, .. } => Some(PieceCurve::Ellipse { radii: self.radii }.frame(param, t).b1),
            _ => None,
        }
    }

    fn area(&self, param: Parametrization) -> f64 {
        let whole = Piece { curve: PieceCurve::Ellipse { radii: self.radii }, span: [0.0, std::f64::consts::TAU] };
        area_integral(param, &whole, AREA_PIECES).abs()
    }
}
