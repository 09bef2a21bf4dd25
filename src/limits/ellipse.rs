//! Grassia's swing ellipse: f(p) = (p1/r1)² + (p2/r2)² − 1 ≤ 0 over the swing parameters.

use super::mapped_curve::{AREA_PIECES, BoundaryPoint, ParamCurve};
use crate::swing_twist::Parametrization;
use crate::{Error, Result};
use glam::DVec3;
use std::f64::consts::{PI, TAU};

/// An ellipse in the swing-parameter plane, centred on the rest direction.
#[derive(Clone, Debug, PartialEq)]
pub struct Ellipse {
    radii: [f64; 2],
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
        Ok(Ellipse { radii })
    }

    /// The radii, radians.
    pub fn radii(&self) -> [f64; 2] {
        self.radii
    }

    /// Whether swing parameters lie inside or on the ellipse.
    pub fn contains(&self, swing: [f64; 2]) -> bool {
        let [u, v] = [swing[0] / self.radii[0], swing[1] / self.radii[1]];
        u * u + v * v <= 1.0
    }

    fn boundary(&self) -> ParamCurve<impl Fn(f64) -> [f64; 2] + '_> {
        ParamCurve {
            at: move |t: f64| {
                let (s, c) = (TAU * t).sin_cos();
                [self.radii[0] * c, self.radii[1] * s]
            },
            speed: TAU * self.radii[0].max(self.radii[1]),
        }
    }

    /// The boundary point nearest to the unit limb direction `d`.
    pub fn nearest_boundary(&self, param: Parametrization, d: DVec3) -> BoundaryPoint {
        self.boundary().nearest(param, d)
    }

    /// Area of the allowed region of limb directions, steradians.
    pub fn area(&self, param: Parametrization) -> f64 {
        self.boundary().area_integral(param, AREA_PIECES).abs()
    }
}
