//! Margin gradients for inverse-kinematics and physics solvers: the derivative of each margin
//! with respect to a small rotation δ applied in the joint's local frame, q′ = q ⊗ exp(δ/2).
//!
//! With d = q·z the limb, the rotation moves it by dd = R_q(δ × z), so a function f(d) has
//! ∂f/∂δ = z × (R_qᵀ ∇f). The swing margin is ± the distance g to the nearest boundary point
//! b, whose gradient on the sphere (the envelope theorem: b's own motion does not count) is the
//! unit tangent at d pointing away from b, −sin g·b + cos g·u with u the unit tangent at b
//! towards d (taken from the boundary's normal when d is within 1e-7 rad of it). The twist
//! margin is ±(τ − B) for the nearer bound B: τ's derivative comes from the decomposition's
//! formulas for the parametrization, B's (a swing-dependent range) through d.
//!
//! Where a margin is infinite (no limit) its gradient is zero; for invalid input NaN. A
//! gradient does not exist where the nearest boundary point is not unique (the medial axis:
//! the one of the point found is given), at a corner of the boundary approached from within
//! 1e-7 rad (the direction from the corner is then ill-conditioned), where the twist lies
//! exactly between its bounds or halfway round from them, and at singular directions, where
//! the twist's derivative grows without bound (1/δ at δ rad from one; NaN at one).

use crate::joint::{Classification, Evaluation, Find, Joint};
use crate::limits::{Aim, TwistLimit, TwistRange};
use crate::swing_twist::{Parametrization, wrap_angle};
use glam::{DQuat, DVec3};

/// ∂(swing margin)/∂δ and ∂(twist margin)/∂δ, in the joint's local frame, per radian.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gradients {
    /// Of the swing margin (its z component is zero: a twist does not move the limb).
    pub swing: [f64; 3],
    /// Of the twist margin.
    pub twist: [f64; 3],
}

impl Gradients {
    /// Those of invalid input.
    pub const INVALID: Gradients = Gradients { swing: [f64::NAN; 3], twist: [f64::NAN; 3] };
}

/// Below this distance from the boundary (rad) the direction to it is taken from the
/// boundary's normal.
const NEAR: f64 = 1e-7;

impl Joint {
    /// [`Self::classify`] and the margins' gradients (see the module's header).
    pub fn classify_with_gradients(&self, q: [f64; 4]) -> (Classification, Gradients) {
        let Some(e) = self.evaluate(q, None, Find::Margins(Aim::Point)) else {
            return (Classification::INVALID, Gradients::INVALID);
        };
        (e.classification, Gradients { swing: self.swing_gradient(&e), twist: self.twist_gradient(&e) })
    }

    fn swing_gradient(&self, e: &Evaluation) -> [f64; 3] {
        let Some(s) = e.swing else { return [0.0; 3] };
        let (d, b, g) = (e.direction, s.nearest.point, s.nearest.distance);
        let sign = if s.allowed { 1.0 } else { -1.0 };
        let toward_d = d - b * d.dot(b);
        let u = match self.swing.tangent(self.parametrization, s.nearest.place).and_then(|t| b.cross(t).try_normalize())
        {
            // Near a smooth point the direction to d is the normal, on d's side: inward where
            // the swing is allowed, outward where not.
            Some(normal) if g < NEAR => {
                let probe = (b + normal * 1e-6).normalize();
                let inward = if self.swing.contains(
                    self.parametrization,
                    self.parametrization.swing_from_direction(probe),
                    probe,
                ) {
                    normal
                } else {
                    -normal
                };
                inward * sign
            }
            _ => toward_d.try_normalize().unwrap_or(DVec3::ZERO),
        };
        let away = -b * g.sin() + u * g.cos();
        local_gradient(e.q, away * sign)
    }

    fn twist_gradient(&self, e: &Evaluation) -> [f64; 3] {
        let Some(range) = self.twist.range_at(e.direction) else { return [0.0; 3] };
        if range.is_full() {
            return [0.0; 3];
        }
        let tau = e.parts.twist;
        // The nearer bound, and the margin's sign against τ there (as TwistRange::margin).
        let t = TwistRange::unwrapped(range.min, tau);
        let inside = t <= range.max;
        let to_min = if inside { t - range.min } else { wrap_angle(tau - range.min).abs() };
        let to_max = if inside { range.max - t } else { wrap_angle(tau - range.max).abs() };
        let (at_min, sign) = if to_min <= to_max { (true, 1.0) } else { (false, -1.0) };
        let dtau = twist_derivative(self.parametrization, e.q);
        let dbound = match &self.twist {
            TwistLimit::Varying(v) => {
                let [dmin, dmax] = v.range_gradient(e.direction);
                local_gradient(e.q, if at_min { dmin } else { dmax })
            }
            _ => [0.0; 3],
        };
        std::array::from_fn(|k| sign * (dtau[k] - dbound[k]))
    }
}

/// ∂f/∂δ for a function of the limb with gradient `gradient` on the sphere: z × (R_qᵀ ∇f).
fn local_gradient(q: DQuat, gradient: DVec3) -> [f64; 3] {
    let w = q.conjugate() * gradient;
    [-w.y, w.x, 0.0]
}

/// ∂τ/∂δ of the unit quaternion q under the parametrization, from the formulas of
/// [`Parametrization::decompose`] away from its singular branch.
pub fn twist_derivative(param: Parametrization, q: DQuat) -> [f64; 3] {
    let (x, y, z, w) = (q.x, q.y, q.z, q.w);
    std::array::from_fn(|k| {
        let mut delta = [0.0; 3];
        delta[k] = 1.0;
        let [dx, dy, dz] = delta;
        // q ⊗ (δ/2, 1) − q.
        let qx = 0.5 * (w * dx + y * dz - z * dy);
        let qy = 0.5 * (w * dy + z * dx - x * dz);
        let qz = 0.5 * (w * dz + x * dy - y * dx);
        let qw = -0.5 * (x * dx + y * dy + z * dz);
        match param {
            // τ = 2·atan2(z, w).
            Parametrization::AxisAngle => 2.0 * (w * qz - z * qw) / (z * z + w * w),
            // τ = atan2(z − x, w − y) − atan2(−(x + z), y + w).
            Parametrization::EulerXy => {
                let (a, b, c, d) = (w - y, z - x, y + w, -(x + z));
                let (da, db, dc, dd) = (qw - qy, qz - qx, qy + qw, -(qx + qz));
                (a * db - b * da) / (a * a + b * b) - (c * dd - d * dc) / (c * c + d * d)
            }
        }
    })
}
