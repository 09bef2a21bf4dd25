//! Range-of-motion limits on the swing and the twist.

pub mod curve;
pub mod ellipse;
pub mod outline;
pub mod param_polygon;
pub mod spherical_polygon;
pub mod twist;

pub use ellipse::Ellipse;
pub use curve::{BoundaryPoint, Place};
pub use param_polygon::ParamPolygon;
pub use spherical_polygon::SphericalPolygon;
pub use twist::{TwistLimit, TwistRange, TwistSample, VaryingTwist};

use crate::swing_twist::Parametrization;
use glam::DVec3;
use std::f64::consts::PI;

/// The swing part of a joint's limits: the allowed region of limb directions.
#[derive(Clone, Debug, PartialEq)]
pub enum SwingLimit {
    /// Every direction.
    Unlimited,
    /// An ellipse in the swing-parameter plane (Grassia).
    Ellipse(Ellipse),
    /// A polygon in the swing-parameter plane (Maurel).
    Polygon(ParamPolygon),
    /// A spherical polygon of limb directions with great-arc edges (Korein).
    SphericalPolygon(SphericalPolygon),
}

/// Where a limb direction stands against a swing limit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SwingQuery {
    /// Great-circle angle to the boundary, radians: positive inside, negative outside.
    pub margin: f64,
    /// The nearest boundary point.
    pub nearest: BoundaryPoint,
}

impl SwingLimit {
    /// Signed margin and nearest boundary point for a limb direction `d` whose swing parameters
    /// under `param` are `swing`; `None` when the swing is unlimited.
    pub fn query(&self, param: Parametrization, swing: [f64; 2], d: DVec3) -> Option<SwingQuery> {
        let (nearest, inside) = match self {
            SwingLimit::Unlimited => return None,
            SwingLimit::Ellipse(e) => (e.nearest_boundary(param, d, None), e.contains(swing)),
            SwingLimit::Polygon(p) => (p.nearest_boundary(param, d, None), p.contains(swing)),
            SwingLimit::SphericalPolygon(p) => p.nearest_boundary(d),
        };
        let margin = if inside { nearest.distance } else { -nearest.distance };
        Some(SwingQuery { margin, nearest })
    }

    /// Prepares the nearest-point search under `param` (sampling and bounding the boundary,
    /// checking an ellipse's single-root certificate), which is otherwise done on first use.
    pub fn prepare(&self, param: Parametrization) {
        match self {
            SwingLimit::Ellipse(e) => drop(e.arc(param)),
            SwingLimit::Polygon(p) => drop(p.sampled(param)),
            SwingLimit::Unlimited | SwingLimit::SphericalPolygon(_) => {}
        }
    }

    /// Whether the unit limb direction `d`, with swing parameters `swing`, is allowed (on the
    /// boundary counts as inside), without the nearest-point search of [`Self::query`] where
    /// the shape has a direct test.
    pub fn contains(&self, swing: [f64; 2], d: DVec3) -> bool {
        match self {
            SwingLimit::Unlimited => true,
            SwingLimit::Ellipse(e) => e.contains(swing),
            SwingLimit::Polygon(p) => p.contains(swing),
            SwingLimit::SphericalPolygon(p) => p.nearest_boundary(d).1,
        }
    }

    /// Area of the allowed region of limb directions, steradians (4π when unlimited).
    pub fn area(&self, param: Parametrization) -> f64 {
        match self {
            SwingLimit::Unlimited => 4.0 * PI,
            SwingLimit::Ellipse(e) => e.area(param),
            SwingLimit::Polygon(p) => p.area(param),
            SwingLimit::SphericalPolygon(p) => p.area(),
        }
    }

    /// The shape's name as written in joint files.
    pub fn shape_name(&self) -> &'static str {
        match self {
            SwingLimit::Unlimited => "unlimited",
            SwingLimit::Ellipse(_) => "ellipse",
            SwingLimit::Polygon(_) => "polygon",
            SwingLimit::SphericalPolygon(_) => "spherical-polygon",
        }
    }
}
