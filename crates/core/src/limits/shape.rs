//! What every swing shape answers, one signature each (as parry's `PointQuery`): whether a limb
//! is allowed, the boundary point nearest it, the boundary's tangent there, and the allowed
//! area. [`super::SwingLimit`] asks its shape through this trait; `Unlimited` has no shape.

use super::curve::root::Aim;
use super::{BoundaryPoint, Place};
use crate::swing_twist::Parametrization;
use glam::DVec3;

/// A swing limit's region of limb directions: an ellipse or a polygon in the swing-parameter
/// plane, or a spherical polygon. Every method takes the parametrization, which the
/// parameter-plane shapes need and a spherical polygon ignores.
pub trait SwingShape {
    /// Whether the limb direction `d`, whose swing parameters under `param` are `swing`, is
    /// allowed: inside, on the boundary, or within [`super::BOUNDARY_TOLERANCE`] outside it.
    fn contains(&self, param: Parametrization, swing: [f64; 2], d: DVec3) -> bool;

    /// The boundary point nearest the unit limb direction `d` (swing parameters `swing`),
    /// the search started at `seed` where a point believed near is known (from an f32 device)
    /// and carried as far as `aim` asks, and whether `d` is allowed ([`Self::contains`]).
    fn nearest(
        &self,
        param: Parametrization,
        swing: [f64; 2],
        d: DVec3,
        seed: Option<Place>,
        aim: Aim,
    ) -> (BoundaryPoint, bool);

    /// The boundary's tangent (not normalized) at `place`, a place [`Self::nearest`] returned;
    /// `None` at a corner or a vertex, where it has none.
    fn tangent(&self, param: Parametrization, place: Place) -> Option<DVec3>;

    /// The allowed region's area, steradians.
    fn area(&self, param: Parametrization) -> f64;
}
