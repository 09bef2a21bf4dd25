//! Twin of shaders/shared/gradient.wgsl: the margins' gradients (the reference's `gradient`
//! module in f32). At a smooth boundary point the gradient is the boundary's inward normal
//! carried along the geodesic to the limb, accurate at any distance; at a corner it is the
//! direction from the corner, which f32 resolves only some 1e-4 rad away.

use super::evaluate::Evaluation;
use super::joint::{Kernel, SWING_ELLIPSE, SWING_POLYGON, SWING_SPHERICAL_POLYGON, TWIST_CONSTANT, TWIST_UNLIMITED};
use super::math::sin_cos;
use super::quat::{quat_conj, quat_rotate};
use super::swing_twist::{AXIS_ANGLE, swing_from_direction, wrap_angle};
use glam::{Vec3, Vec4, Vec4Swizzles};

/// ∂f/∂δ for a function of the limb with gradient `gradient` on the sphere: z × (R_qᵀ ∇f).
fn local_gradient(q: Vec4, gradient: Vec3) -> Vec3 {
    let w = quat_rotate(quat_conj(q), gradient);
    Vec3::new(-w.y, w.x, 0.0)
}

/// ∂τ/∂δ of the unit quaternion q (the reference's `twist_derivative`).
pub fn twist_derivative(q: Vec4, param: u32) -> Vec3 {
    let (x, y, z, w) = (q.x, q.y, q.z, q.w);
    let mut out = [0.0f32; 3];
    for (k, o) in out.iter_mut().enumerate() {
        let mut delta = [0.0f32; 3];
        delta[k] = 1.0;
        let [dx, dy, dz] = delta;
        let qx = 0.5 * (w * dx + y * dz - z * dy);
        let qy = 0.5 * (w * dy + z * dx - x * dz);
        let qz = 0.5 * (w * dz + x * dy - y * dx);
        let qw = -0.5 * (x * dx + y * dy + z * dz);
        *o = if param == AXIS_ANGLE {
            2.0 * (w * qz - z * qw) / (z * z + w * w)
        } else {
            let (a, b, c, d) = (w - y, z - x, y + w, -(x + z));
            let (da, db, dc, dd) = (qw - qy, qz - qx, qy + qw, -(qx + qz));
            (a * db - b * da) / (a * a + b * b) - (c * dd - d * dc) / (c * c + d * d)
        };
    }
    Vec3::from_array(out)
}

impl Kernel<'_> {
    /// Whether the limb direction `d` is allowed by a parameter-plane boundary.
    fn curve_allows(&self, d: Vec3) -> bool {
        let p = swing_from_direction(d, self.parametrization());
        if self.limits.kind[1] == SWING_ELLIPSE { self.ellipse_contains(p) } else { self.polygon_contains(p) }
    }

    pub fn swing_gradient(&self, e: &Evaluation) -> Vec3 {
        let shape = self.limits.kind[1];
        if shape != SWING_ELLIPSE && shape != SWING_POLYGON && shape != SWING_SPHERICAL_POLYGON {
            return Vec3::ZERO;
        }
        let (d, b) = (e.direction, e.nearest);
        let g = e.swing_margin.abs();
        let sign = if e.swing_ok { 1.0 } else { -1.0 };
        let (sg, cg) = sin_cos(g);
        let gradient = if e.place.corner {
            let u = (d - b * d.dot(b)).normalize_or_zero();
            (-b * sg + u * cg) * sign
        } else {
            let inward = if shape == SWING_SPHERICAL_POLYGON {
                self.sphere_edge(e.place.piece / 2).xyz()
            } else {
                let tangent = if shape == SWING_ELLIPSE {
                    self.ellipse_frame(e.place.t).b1
                } else {
                    self.piece_frame(&self.piece(e.place.piece), e.place.t).b1
                };
                let normal = b.cross(tangent).normalize_or_zero();
                if self.curve_allows((b + normal * 1e-3).normalize()) { normal } else { -normal }
            };
            inward * cg - b * (sign * sg)
        };
        local_gradient(e.q, gradient)
    }

    pub fn twist_gradient(&self, e: &Evaluation) -> Vec3 {
        let kind = self.limits.kind[2];
        if kind == TWIST_UNLIMITED || !e.twist_margin.is_finite() {
            return Vec3::ZERO;
        }
        let range = self.twist_range_at(e.direction);
        let tau = e.parts.twist;
        let inside = tau >= range.min && tau <= range.max;
        let to_min = if inside { tau - range.min } else { wrap_angle(tau - range.min).abs() };
        let to_max = if inside { range.max - tau } else { wrap_angle(tau - range.max).abs() };
        let at_min = to_min <= to_max;
        let sign = if at_min { 1.0 } else { -1.0 };
        let dtau = twist_derivative(e.q, self.parametrization());
        let dbound = if kind == TWIST_CONSTANT {
            Vec3::ZERO
        } else {
            let [dmin, dmax] = self.twist_range_gradient(e.direction);
            local_gradient(e.q, if at_min { dmin } else { dmax })
        };
        (dtau - dbound) * sign
    }
}
