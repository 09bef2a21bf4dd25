//! Grassia's swing ellipse: f(p) = (p1/r1)² + (p2/r2)² − 1 ≤ 0 over the swing parameters.

use super::curve::area::{AREA_PIECES, area_integral};
use super::curve::piece::{Piece, PieceCurve};
use super::curve::quarter::QuarterArc;
use super::curve::root::Aim;
use super::curve::{BoundaryPoint, Place};
use crate::lane::Lane;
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

    /// Whether swing parameters lie inside or on the ellipse, or within
    /// [`BOUNDARY_TOLERANCE`](super::BOUNDARY_TOLERANCE) outside it (inside the ellipse whose
    /// radii are that much larger).
    pub fn contains(&self, swing: [f64; 2]) -> bool {
        Self::contains_lanes(self.tolerant_inverse_radii(), swing)
    }

    /// 1/(r + ε) for the radii r widened by the boundary tolerance ε, as [`Self::contains`]
    /// tests against.
    pub fn tolerant_inverse_radii(&self) -> [f64; 2] {
        self.radii.map(|r| 1.0 / (r + super::BOUNDARY_TOLERANCE))
    }

    /// [`Self::contains`] over any [`Lane`], given [`Self::tolerant_inverse_radii`].
    #[inline(always)]
    pub fn contains_lanes<L: Lane>([k1, k2]: [L; 2], [s1, s2]: [L; 2]) -> L::Mask {
        let (u, v) = (s1 * k1, s2 * k2);
        (u * u + v * v).le(L::splat(1.0))
    }

    /// The quarter arc under `param`, prepared (and its certificate checked) on first use.
    pub fn arc(&self, param: Parametrization) -> &QuarterArc {
        self.arcs[param as usize].get_or_init(|| QuarterArc::new(param, self.radii))
    }

    /// The boundary point nearest to the unit limb direction `d`; `seed`, the ellipse angle
    /// of a point believed near it, starts the search.
    pub fn nearest_boundary(&self, param: Parametrization, d: DVec3, seed: Option<f64>, aim: Aim) -> BoundaryPoint {
        let hit = self.arc(param).nearest(d, seed, aim);
        let place = if hit.corner { Place::Corner { piece: 0, t: hit.t } } else { Place::Curve { piece: 0, t: hit.t } };
        BoundaryPoint::found(d, hit.point, place, aim)
    }

    /// The boundary's tangent at ellipse angle t (not normalized).
    pub fn tangent(&self, param: Parametrization, t: f64) -> DVec3 {
        PieceCurve::Ellipse { radii: self.radii }.frame(param, t).b1
    }

    /// Area of the allowed region of limb directions, steradians.
    pub fn area(&self, param: Parametrization) -> f64 {
        let whole = Piece { curve: PieceCurve::Ellipse { radii: self.radii }, span: [0.0, std::f64::consts::TAU] };
        area_integral(param, &whole, AREA_PIECES).abs()
    }
}
