//! Range-of-motion limits on the swing and the twist.

pub mod curve;
pub mod ellipse;
pub mod outline;
pub mod param_polygon;
pub mod shape;
pub mod spherical_polygon;
pub mod twist;

pub use curve::root::Aim;
pub use curve::{BoundaryPoint, Place};
pub use ellipse::Ellipse;
pub use param_polygon::ParamPolygon;
pub use shape::SwingShape;
pub use spherical_polygon::SphericalPolygon;
pub use twist::{TwistLimit, TwistRange, TwistSample, VaryingTwist};

use crate::swing_twist::Parametrization;
use glam::DVec3;
use std::f64::consts::PI;

/// A point this little outside a limit (radians) still counts as on its boundary: in the swing
/// parameters for parameter-plane limits, on the sphere for spherical polygons, in the twist.
/// Statuses on every path use it (classify and status-only alike), so that boundary points
/// computed in f64, which land on the boundary up to rounding, are valid.
pub const BOUNDARY_TOLERANCE: f64 = 1e-12;

/// How far inside a parameter-plane boundary [`SwingLimit::inside_near`] goes, radians of the
/// swing parameters.
pub(crate) const INSIDE_STEP: f64 = 1e-6;

/// A step of [`INSIDE_STEP`] from swing parameters `at` along the unit vector `u`, shortened,
/// where it heads for the singular set (β = ±π/2, |s| = π), to half the way there; for each
/// lane.
#[inline(always)]
pub(crate) fn step_inside<L: crate::simd::Lane>(param: Parametrization, at: [L; 2], u: [L; 2]) -> [L; 2] {
    let (zero, half, step) = (L::splat(0.0), L::splat(0.5), L::splat(INSIDE_STEP));
    let room = match param {
        Parametrization::EulerXy => {
            let room = half * (L::splat(std::f64::consts::FRAC_PI_2) - at[1].abs()) / u[1].abs();
            L::select((u[1] * at[1]).gt(zero), room, step)
        }
        Parametrization::AxisAngle => {
            let room = half * (L::splat(PI) - (at[0] * at[0] + at[1] * at[1]).sqrt());
            L::select((u[0] * at[0] + u[1] * at[1]).gt(zero), room, step)
        }
    };
    let length = step.min(room);
    [at[0] + u[0] * length, at[1] + u[1] * length]
}

/// The swing part of a joint's limits: the allowed region of limb directions.
// One per joint: the ellipse carries its quarter arc's tables inline, and boxing it would
// only add an indirection to every query.
#[allow(clippy::large_enum_variant)]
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
    /// Great-circle angle to the boundary, radians: positive where the swing is allowed (inside,
    /// on the boundary, or within [`BOUNDARY_TOLERANCE`] of it), negative elsewhere.
    pub margin: f64,
    /// The nearest boundary point.
    pub nearest: BoundaryPoint,
    /// Whether the swing is allowed: the margin's sign.
    pub allowed: bool,
}

impl SwingLimit {
    /// Signed margin and nearest boundary point for a limb direction `d` whose swing parameters
    /// under `param` are `swing`; `None` when the swing is unlimited.
    pub fn query(&self, param: Parametrization, swing: [f64; 2], d: DVec3) -> Option<SwingQuery> {
        self.query_from(param, swing, d, None, Aim::Point)
    }

    /// [`Self::query`] with the search started at `seed`, a boundary point believed near the
    /// answer (from an f32 device), and carried as far as `aim` asks: the answer is the same,
    /// sooner.
    pub fn query_from(
        &self,
        param: Parametrization,
        swing: [f64; 2],
        d: DVec3,
        seed: Option<Place>,
        aim: Aim,
    ) -> Option<SwingQuery> {
        let (nearest, inside) = self.shape()?.nearest(param, swing, d, seed, aim);
        let margin = if inside { nearest.distance } else { -nearest.distance };
        Some(SwingQuery { margin, nearest, allowed: inside })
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

    /// Whether [`Self::contains`] is the nearest-point search itself (a spherical polygon's
    /// side comes from its nearest point), so that a search must run to decide the side.
    pub fn decides_by_search(&self) -> bool {
        matches!(self, SwingLimit::SphericalPolygon(_))
    }

    /// The region's shape; `None` when the swing is unlimited.
    pub fn shape(&self) -> Option<&dyn SwingShape> {
        match self {
            SwingLimit::Unlimited => None,
            SwingLimit::Ellipse(e) => Some(e),
            SwingLimit::Polygon(p) => Some(p),
            SwingLimit::SphericalPolygon(p) => Some(p),
        }
    }

    /// Whether the unit limb direction `d`, with swing parameters `swing` under `param`, is
    /// allowed (on the boundary and within [`BOUNDARY_TOLERANCE`] of it counts as inside): the
    /// sign of [`Self::query`]'s margin, without its nearest-point search where the shape has
    /// a direct test ([`SwingShape::contains`]); always for an unlimited swing.
    pub fn contains(&self, param: Parametrization, swing: [f64; 2], d: DVec3) -> bool {
        // Matched rather than through `shape`: the reference's status test, per row.
        match self {
            SwingLimit::Unlimited => true,
            SwingLimit::Ellipse(e) => e.contains(param, swing, d),
            SwingLimit::Polygon(p) => p.contains(param, swing, d),
            SwingLimit::SphericalPolygon(p) => p.contains(param, swing, d),
        }
    }

    /// The boundary's tangent (not normalized) at a place [`Self::query`] returned, or `None`
    /// at a corner or vertex, where it has none ([`SwingShape::tangent`]).
    pub fn tangent(&self, param: Parametrization, place: Place) -> Option<DVec3> {
        self.shape()?.tangent(param, place)
    }

    /// Swing parameters inside the region beside a point of a parameter-plane boundary (a
    /// place [`Self::query`] returned), about 1e-6 rad in, or less near an euler-xy singular
    /// line so as not to reach it: along the inward normal of a smooth piece, the bisector of a
    /// polygon vertex's edges, or, at the singular point ±x where a clipped euler-xy ellipse
    /// ends, along the ellipse's axis α = 0. `None` for spherical polygons.
    pub fn inside_near(&self, param: Parametrization, place: Place) -> Option<[f64; 2]> {
        use glam::DVec2;
        const STEP: f64 = INSIDE_STEP;
        let step = |at: DVec2, u: DVec2| DVec2::from_array(step_inside(param, at.to_array(), u.to_array()));
        match (self, place) {
            (SwingLimit::Ellipse(_), Place::Corner { t, .. }) => {
                Some([0.0, (std::f64::consts::FRAC_PI_2 - STEP).copysign(t.sin())])
            }
            (SwingLimit::Ellipse(e), Place::Curve { t, .. }) => {
                let [r1, r2] = e.radii();
                let at = DVec2::new(r1 * t.cos(), r2 * t.sin());
                let normal = -DVec2::new(t.cos() / r1, t.sin() / r2).normalize();
                Some(step(at, normal).to_array())
            }
            (SwingLimit::Polygon(p), Place::Curve { piece, t } | Place::Corner { piece, t }) => {
                let (inside, untold) = p.inside_near_lanes(param, piece as f64, t);
                (!untold).then_some(inside)
            }
            _ => None,
        }
    }

    /// Area of the allowed region of limb directions, steradians (4π when unlimited).
    pub fn area(&self, param: Parametrization) -> f64 {
        self.shape().map_or(4.0 * PI, |shape| shape.area(param))
    }

    /// The limit reflected through the limit frame's xz-plane (y ↦ −y; swing parameters
    /// (p1, p2) ↦ (−p1, p2) in both parametrizations), see [`crate::Joint::mirrored`]. An
    /// ellipse about the origin is its own reflection; a polygon's vertices are reflected and
    /// their order reversed, which keeps a spherical polygon's inside on the left.
    pub fn mirrored(&self, param: Parametrization) -> SwingLimit {
        let rebuilt = "a reflected valid polygon is valid";
        match self {
            SwingLimit::Unlimited | SwingLimit::Ellipse(_) => self.clone(),
            SwingLimit::Polygon(p) => {
                let mut vertices: Vec<[f64; 2]> = p.vertices().map(|[p1, p2]| [-p1, p2]).collect();
                vertices.reverse();
                SwingLimit::Polygon(ParamPolygon::new(&vertices, param).expect(rebuilt))
            }
            SwingLimit::SphericalPolygon(p) => {
                let vertices: Vec<[f64; 3]> = p.vertices().iter().rev().map(|v| [v.x, -v.y, v.z]).collect();
                SwingLimit::SphericalPolygon(SphericalPolygon::new(&vertices).expect(rebuilt))
            }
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
