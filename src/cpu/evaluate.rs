//! Twin of shaders/shared/evaluate.wgsl and of the classify, clamp and status stages.

use super::joint::{Kernel, SWING_ELLIPSE, SWING_POLYGON, SWING_SPHERICAL_POLYGON, TWIST_CONSTANT, TWIST_UNLIMITED};
use super::quat::{quat_is_usable, quat_prescale, quat_rotate};
use super::swing_twist::{
    SwingTwist, compose, decompose, great_circle_angle, singularity_distance, swing_from_direction,
};
use super::twist::{TwistRange, twist_clamp, twist_margin};
use crate::gpu::layout::ClassifyRow;
use glam::{Vec3, Vec4};

const BOUNDARY_TOLERANCE: f32 = 1e-12;
const SINGULAR_BAND: f32 = 1e-6;
pub const STATUS_VALID: u32 = 0;
const STATUS_SWING_OUT: u32 = 1;
const STATUS_TWIST_OUT: u32 = 2;
const STATUS_BOTH_OUT: u32 = 3;
const STATUS_INVALID: u32 = 4;

struct Evaluation {
    status: u32,
    singular: bool,
    swing_margin: f32,
    twist_margin: f32,
    q: Vec4,
    parts: SwingTwist,
    direction: Vec3,
    nearest: Vec3,
}

#[inline]
fn status_of(swing_ok: bool, twist_ok: bool) -> u32 {
    match (swing_ok, twist_ok) {
        (true, true) => STATUS_VALID,
        (false, true) => STATUS_SWING_OUT,
        (true, false) => STATUS_TWIST_OUT,
        (false, false) => STATUS_BOTH_OUT,
    }
}

impl Kernel<'_> {
    fn evaluate(&self, raw: Vec4) -> Option<Evaluation> {
        if !quat_is_usable(raw) {
            return None;
        }
        let scaled = quat_prescale(raw);
        let param = self.parametrization();
        let q = scaled.normalize();
        let parts = decompose(scaled, param);
        let direction = quat_rotate(q, Vec3::Z).normalize();
        let (mut nearest, mut swing_margin) = (direction, f32::INFINITY);
        let shape = self.limits.kind[1];
        if shape == SWING_ELLIPSE || shape == SWING_POLYGON {
            let found = self.nearest_on_curve(direction);
            nearest = found.point;
            let distance = great_circle_angle(direction, found.point);
            let inside = if shape == SWING_ELLIPSE {
                self.ellipse_contains(parts.swing)
            } else {
                self.polygon_contains(parts.swing)
            };
            swing_margin = if inside { distance } else { -distance };
        } else if shape == SWING_SPHERICAL_POLYGON {
            let found = self.spherical_polygon_nearest(direction);
            nearest = found.point;
            swing_margin = if found.inside { found.distance } else { -found.distance };
        }
        let mut twist_margin_here = f32::INFINITY;
        if self.limits.kind[2] != TWIST_UNLIMITED {
            twist_margin_here = twist_margin(parts.twist, self.twist_range_at(direction), f32::INFINITY);
        }
        let status = status_of(swing_margin >= -BOUNDARY_TOLERANCE, twist_margin_here >= -BOUNDARY_TOLERANCE);
        let singular = singularity_distance(direction, param) < SINGULAR_BAND;
        Some(Evaluation {
            status,
            singular,
            swing_margin,
            twist_margin: twist_margin_here,
            q,
            parts,
            direction,
            nearest,
        })
    }

    /// The classify stage's row.
    pub fn classify_one(&self, raw: Vec4) -> ClassifyRow {
        match self.evaluate(raw) {
            None => ClassifyRow { status: STATUS_INVALID, singular: 0, swing_margin: f32::NAN, twist_margin: f32::NAN },
            Some(e) => ClassifyRow {
                status: e.status,
                singular: e.singular as u32,
                swing_margin: e.swing_margin,
                twist_margin: e.twist_margin,
            },
        }
    }

    /// The clamp stage's output.
    pub fn clamp_one(&self, raw: Vec4) -> Vec4 {
        let Some(e) = self.evaluate(raw) else { return Vec4::NAN };
        if e.status == STATUS_VALID {
            return raw;
        }
        let param = self.parametrization();
        let (mut swing, mut direction) = (e.parts.swing, e.direction);
        if e.swing_margin < -BOUNDARY_TOLERANCE {
            direction = e.nearest;
            swing = swing_from_direction(direction, param);
        }
        let mut twist = e.parts.twist;
        if self.limits.kind[2] != TWIST_UNLIMITED {
            twist = twist_clamp(twist, self.twist_range_at(direction));
        }
        let out = compose(SwingTwist { swing, twist }, param);
        if out.dot(e.q) < 0.0 { -out } else { out }
    }

    /// The status alone: the swing by its shape's direct test.
    #[inline]
    pub fn evaluate_status(&self, raw: Vec4) -> u32 {
        if !quat_is_usable(raw) {
            return STATUS_INVALID;
        }
        let scaled = quat_prescale(raw);
        let param = self.parametrization();
        let parts = decompose(scaled, param);
        let direction = || quat_rotate(scaled.normalize(), Vec3::Z).normalize();
        let swing_ok = match self.limits.kind[1] {
            SWING_ELLIPSE => self.ellipse_contains(parts.swing),
            SWING_POLYGON => self.polygon_contains(parts.swing),
            SWING_SPHERICAL_POLYGON => self.spherical_polygon_nearest(direction()).inside,
            _ => true,
        };
        let range = match self.limits.kind[2] {
            TWIST_UNLIMITED => None,
            TWIST_CONSTANT => Some(TwistRange { min: self.limits.twist[0], max: self.limits.twist[1] }),
            _ => Some(self.twist_range_at(direction())),
        };
        let twist_ok = range.is_none_or(|r| twist_margin(parts.twist, r, f32::INFINITY) >= -BOUNDARY_TOLERANCE);
        status_of(swing_ok, twist_ok)
    }

    /// The status stage's word: status | singular << 8.
    pub fn status_one(&self, raw: Vec4) -> u32 {
        let status = self.evaluate_status(raw);
        if status == STATUS_INVALID {
            return status;
        }
        let d = quat_rotate(quat_prescale(raw).normalize(), Vec3::Z);
        status | ((singularity_distance(d, self.parametrization()) < SINGULAR_BAND) as u32) << 8
    }
}
