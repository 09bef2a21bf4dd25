//! The swing-and-twist decomposition q = q_swing ⊗ q_twist under the two swing parametrizations.
//!
//! Conventions (radians throughout this module): quaternions are `[x, y, z, w]`; q maps the
//! joint's local frame into its parent's; the limb points along local +z, so its direction is
//! d = q·z; q_twist rotates about local z by τ in (−π, π].

use glam::{DQuat, DVec3};
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// Limb directions closer than this (radians) to a singular direction are, to rounding,
/// exactly singular (a unit quaternion's limb direction carries errors of about 1e-16): there
/// the swing takes its conventional value and the twist is what remains.
pub const ROUNDING_SINGULARITY: f64 = 1e-14;

/// How the swing part is described by two numbers.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Parametrization {
    /// s = (sx, sy) = θ·axis with the axis in the local xy-plane, θ in [0, π]: the direct
    /// rotation taking z to d (exponential map). Singular only at d = −z.
    AxisAngle,
    /// q_swing = q_x(α) ⊗ q_y(β), β in [−π/2, π/2]: with the twist, the intrinsic XYZ Euler angles
    /// (α, β, τ) of q. Singular at d = ±x.
    EulerXy,
}

/// The swing parameters and twist of one orientation, radians.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SwingTwist {
    /// (sx, sy) for axis-angle, (α, β) for euler-xy.
    pub swing: [f64; 2],
    /// τ in (−π, π].
    pub twist: f64,
}

impl Parametrization {
    /// The name used in joint files and reports.
    pub fn name(self) -> &'static str {
        match self {
            Parametrization::AxisAngle => "axis-angle",
            Parametrization::EulerXy => "euler-xy",
        }
    }

    /// Splits a unit quaternion into swing parameters and twist.
    ///
    /// Both parametrizations are read straight off the quaternion's components with atan2 and
    /// hypot, which are scale-invariant and well-conditioned: every angle keeps full precision
    /// up to the singularity, where only the combination that is defined keeps it.
    ///
    /// At a singular direction the twist is not defined. Within [`ROUNDING_SINGULARITY`] of
    /// one, the swing is the conventional one of [`Self::swing_from_direction`] (axis-angle
    /// (π, 0), a half turn about x; euler-xy α = 0) and the twist is what remains of q.
    pub fn decompose(self, q: DQuat) -> SwingTwist {
        match self {
            Parametrization::AxisAngle => {
                let cos_half_swing = q.z.hypot(q.w);
                let sin_half_swing = q.x.hypot(q.y);
                if 2.0 * cos_half_swing.atan2(sin_half_swing) < ROUNDING_SINGULARITY {
                    let rest = self.swing_quat([PI, 0.0]).conjugate() * q;
                    return SwingTwist { swing: [PI, 0.0], twist: wrap_angle(2.0 * rest.z.atan2(rest.w)) };
                }
                // With a = qw + i·qz and b = qx + i·qy, q_swing ⊗ q_twist gives
                // a = cos(θ/2)·e^{iτ/2} and b = sin(θ/2)·e^{i(ψ − τ/2)}, ψ the swing axis angle.
                let half_twist = q.z.atan2(q.w);
                let theta = 2.0 * sin_half_swing.atan2(cos_half_swing);
                let psi = q.y.atan2(q.x) + half_twist;
                SwingTwist { swing: [theta * psi.cos(), theta * psi.sin()], twist: wrap_angle(2.0 * half_twist) }
            }
            Parametrization::EulerXy => {
                // Intrinsic XYZ by the direct method of Bernardes & Viollet (2022): with
                // a = w − y, b = z − x, c = y + w, d = −(x + z), β + π/2 = 2·atan2(|(c, d)|, |(a, b)|),
                // and θ± = atan2(b, a), atan2(d, c) give τ = θ+ − θ− and α = −(θ+ + θ−).
                let (a, b, c, d) = (q.w - q.y, q.z - q.x, q.y + q.w, -(q.x + q.z));
                let (ab, cd) = (a.hypot(b), c.hypot(d));
                let beta = 2.0 * cd.atan2(ab) - FRAC_PI_2;
                let (plus, minus) = (b.atan2(a), d.atan2(c));
                let (alpha, twist) = if 2.0 * ab.min(cd).atan2(ab.max(cd)) < ROUNDING_SINGULARITY {
                    // Only τ − α (β = −π/2) or τ + α (β = π/2) is defined: α = 0.
                    (0.0, if cd < ab { 2.0 * plus } else { -2.0 * minus })
                } else {
                    (-(plus + minus), plus - minus)
                };
                SwingTwist { swing: [wrap_angle(alpha), beta], twist: wrap_angle(twist) }
            }
        }
    }

    /// The orientation with these swing parameters and twist.
    pub fn compose(self, st: SwingTwist) -> DQuat {
        self.swing_quat(st.swing) * DQuat::from_rotation_z(st.twist)
    }

    /// The swing rotation for swing parameters.
    pub fn swing_quat(self, swing: [f64; 2]) -> DQuat {
        let [p1, p2] = swing;
        match self {
            Parametrization::AxisAngle => {
                let theta = p1.hypot(p2);
                let k = if theta > 0.0 { (0.5 * theta).sin() / theta } else { 0.5 };
                DQuat::from_xyzw(k * p1, k * p2, 0.0, (0.5 * theta).cos())
            }
            Parametrization::EulerXy => DQuat::from_rotation_x(p1) * DQuat::from_rotation_y(p2),
        }
    }

    /// The limb direction d = q_swing·z for swing parameters. For euler-xy, β beyond ±π/2 is
    /// taken as ±π/2, so that a parameter-plane curve crossing those lines maps onto the
    /// singular point, as the region it bounds does.
    pub fn swing_direction(self, swing: [f64; 2]) -> DVec3 {
        let [p1, p2] = swing;
        match self {
            Parametrization::AxisAngle => {
                let theta = p1.hypot(p2);
                let k = if theta > 0.0 { theta.sin() / theta } else { 1.0 };
                DVec3::new(k * p2, -k * p1, theta.cos())
            }
            Parametrization::EulerXy => {
                let (sa, ca) = p1.sin_cos();
                let (sb, cb) = p2.clamp(-FRAC_PI_2, FRAC_PI_2).sin_cos();
                DVec3::new(sb, -sa * cb, ca * cb)
            }
        }
    }

    /// The swing parameters of the swing that points the limb along the unit vector `d`.
    /// Within [`ROUNDING_SINGULARITY`] of a singular direction: axis-angle gives (π, 0), a half
    /// turn about x; euler-xy gives α = 0.
    pub fn swing_from_direction(self, d: DVec3) -> [f64; 2] {
        match self {
            Parametrization::AxisAngle => {
                let sin_theta = d.x.hypot(d.y);
                if sin_theta == 0.0 && d.z > 0.0 {
                    return [0.0, 0.0];
                }
                if sin_theta < ROUNDING_SINGULARITY && d.z < 0.0 {
                    return [PI, 0.0];
                }
                let theta = sin_theta.atan2(d.z);
                // d = (sin θ·a_y, −sin θ·a_x, cos θ) for the unit axis a.
                [-theta * d.y / sin_theta, theta * d.x / sin_theta]
            }
            Parametrization::EulerXy => {
                let cos_beta = d.y.hypot(d.z);
                let alpha = if cos_beta < ROUNDING_SINGULARITY { 0.0 } else { wrap_angle((-d.y).atan2(d.z)) };
                [alpha, d.x.atan2(cos_beta)]
            }
        }
    }

    /// Great-circle angle from the unit limb direction `d` to the nearest singular direction.
    pub fn singularity_distance(self, d: DVec3) -> f64 {
        match self {
            Parametrization::AxisAngle => d.x.hypot(d.y).atan2(-d.z),
            Parametrization::EulerXy => d.y.hypot(d.z).atan2(d.x.abs()),
        }
    }

    /// The singular limb directions.
    pub fn singular_directions(self) -> &'static [DVec3] {
        match self {
            Parametrization::AxisAngle => &[DVec3::NEG_Z],
            Parametrization::EulerXy => &[DVec3::X, DVec3::NEG_X],
        }
    }
}

/// Normalizes a raw `[x, y, z, w]` quaternion, or `None` when it is zero, NaN or infinite.
/// Scaling by the largest component first keeps every finite nonzero input representable,
/// from denormals to 1e308.
pub fn normalize_quat(q: [f64; 4]) -> Option<DQuat> {
    if !q.iter().all(|c| c.is_finite()) {
        return None;
    }
    let scale = q.iter().fold(0.0_f64, |m, c| m.max(c.abs()));
    if scale == 0.0 {
        return None;
    }
    let v = DQuat::from_array(q.map(|c| c / scale));
    Some(v * v.length().recip())
}

/// The limb direction d = q·z of a unit quaternion.
pub fn limb_direction(q: DQuat) -> DVec3 {
    q * DVec3::Z
}

/// Great-circle angle between two unit vectors, accurate at 0 and π alike.
pub fn great_circle_angle(a: DVec3, b: DVec3) -> f64 {
    a.cross(b).length().atan2(a.dot(b))
}

/// Geodesic angle between two orientations, insensitive to the sign of either quaternion.
pub fn orientation_angle(a: DQuat, b: DQuat) -> f64 {
    let r = a.conjugate() * b;
    2.0 * r.xyz().length().atan2(r.w.abs())
}

/// Wraps an angle into (−π, π].
pub fn wrap_angle(a: f64) -> f64 {
    let r = a.rem_euclid(TAU);
    if r > PI { r - TAU } else { r }
}
