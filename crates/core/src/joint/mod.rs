//! A ball-and-socket joint model and the f64 reference evaluation of orientations against it.

pub mod clamp;
pub mod file;
pub mod gradient;
pub mod summary;

use crate::anatomy::Anatomy;
use crate::limits::{Aim, SwingLimit, TwistLimit};
use crate::swing_twist::{Parametrization, SwingTwist, limb_direction, normalize_quat};
use glam::{DQuat, DVec3};
use rayon::prelude::*;

pub use crate::limits::BOUNDARY_TOLERANCE;

/// Orientations whose limb direction lies within this angle (radians) of a singular direction
/// of the parametrization are flagged `singular`.
pub const SINGULAR_BAND: f64 = 1e-6;

/// tan²([`SINGULAR_BAND`]), for the flag's test without atan2 (a test checks it).
const SINGULAR_TAN_SQUARED: f64 = 1.000_000_000_000_666_6e-12;

/// A joint: a swing parametrization and limits on swing and twist.
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    /// Human-readable name.
    pub name: String,
    /// How swing is parametrized; parameter-plane limits and the twist depend on it.
    pub parametrization: Parametrization,
    /// The allowed limb directions.
    pub swing: SwingLimit,
    /// The allowed twist.
    pub twist: TwistLimit,
    /// Where the limits sit on a body (joint files' `[anatomy]`), if they say.
    pub anatomy: Option<Anatomy>,
}

/// The outcome of classifying one orientation; the codes are those of the `status` array.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum Status {
    /// Inside both limits.
    Valid = 0,
    /// Swing outside, twist inside.
    SwingOut = 1,
    /// Twist outside, swing inside.
    TwistOut = 2,
    /// Both outside.
    BothOut = 3,
    /// A zero, NaN or infinite quaternion.
    InvalidInput = 4,
}

impl Status {
    /// All statuses, in code order.
    pub const ALL: [Status; 5] =
        [Status::Valid, Status::SwingOut, Status::TwistOut, Status::BothOut, Status::InvalidInput];

    /// The snake-case name used in reports.
    pub fn name(self) -> &'static str {
        match self {
            Status::Valid => "valid",
            Status::SwingOut => "swing_out",
            Status::TwistOut => "twist_out",
            Status::BothOut => "both_out",
            Status::InvalidInput => "invalid",
        }
    }
}

/// Classification of one orientation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Classification {
    /// Which limits it violates.
    pub status: Status,
    /// Limb direction within [`SINGULAR_BAND`] of a singularity of the parametrization.
    pub singular: bool,
    /// Great-circle angle from the limb direction to the swing boundary, radians, positive
    /// inside; +∞ when the swing is unlimited, NaN for invalid input.
    pub swing_margin: f64,
    /// Angle from the twist to the nearer twist bound, radians, positive inside; +∞ when the
    /// twist is unlimited, NaN for invalid input.
    pub twist_margin: f64,
}

impl Classification {
    /// What invalid input (zero, NaN, infinite) classifies as.
    pub const INVALID: Classification = Classification {
        status: Status::InvalidInput,
        singular: false,
        swing_margin: f64::NAN,
        twist_margin: f64::NAN,
    };

    /// Its status code, one byte a row: the status's number, with [`SINGULAR_BIT`] set when
    /// singular.
    pub fn code(&self) -> u8 {
        self.status as u8 | if self.singular { SINGULAR_BIT } else { 0 }
    }

    /// The status-only classification (margins NaN) of a status code.
    pub fn of_code(code: u8) -> Classification {
        let status = Status::ALL[(code & !SINGULAR_BIT) as usize];
        Classification { status, singular: code & SINGULAR_BIT != 0, swing_margin: f64::NAN, twist_margin: f64::NAN }
    }
}

/// The bit of a status code ([`Classification::code`]) that carries the singular flag.
pub const SINGULAR_BIT: u8 = 8;

/// What an evaluation must find besides the status.
#[derive(Clone, Copy, PartialEq, Eq)]
pub(crate) enum Find {
    /// Both margins, the swing's nearest point found as `Aim` asks.
    Margins(Aim),
    /// A clamp's target: the nearest boundary point of a swing not allowed, not its distance
    /// (the swing margin is NaN, unless a spherical polygon's side needed it; an allowed
    /// swing is not searched where the shape has a direct test).
    ClampTarget,
}

/// Everything the evaluation of one normalized orientation needs.
pub(crate) struct Evaluation {
    pub(crate) q: DQuat,
    pub(crate) parts: SwingTwist,
    pub(crate) direction: DVec3,
    /// The swing's query; `None` when the swing is unlimited, or allowed and not searched
    /// ([`Find::ClampTarget`]).
    pub(crate) swing: Option<crate::limits::SwingQuery>,
    pub(crate) classification: Classification,
}

/// The status of swing and twist verdicts.
fn status_of(swing_ok: bool, twist_ok: bool) -> Status {
    Status::of_verdicts(swing_ok, twist_ok)
}

impl Status {
    /// The status of the swing's and the twist's verdicts (true: allowed).
    pub fn of_verdicts(swing_ok: bool, twist_ok: bool) -> Status {
        match (swing_ok, twist_ok) {
            (true, true) => Status::Valid,
            (false, true) => Status::SwingOut,
            (true, false) => Status::TwistOut,
            (false, false) => Status::BothOut,
        }
    }
}

impl Joint {
    /// A joint from parts. Parameter-plane polygons must have been built for the same
    /// parametrization (their domain depends on it); see [`crate::limits::ParamPolygon::new`].
    pub fn new(
        name: impl Into<String>,
        parametrization: Parametrization,
        swing: SwingLimit,
        twist: TwistLimit,
    ) -> Self {
        let joint = Joint { name: name.into(), parametrization, swing, twist, anatomy: None };
        // Sample and bound the boundary now, and check its certificate, rather than on the
        // first query.
        joint.swing.prepare(parametrization);
        joint
    }

    /// The joint with its place on a body.
    pub fn with_anatomy(self, anatomy: Anatomy) -> Joint {
        Joint { anatomy: Some(anatomy), ..self }
    }

    /// The neutral posture's orientation: the limb inferior with zero twist where the joint
    /// has an anatomy, else zero swing and zero twist (the identity).
    pub fn neutral(&self) -> DQuat {
        self.anatomy.map_or(DQuat::IDENTITY, |a| a.neutral(self.parametrization))
    }

    /// The same limits for the other side of the body: reflected through the limit frame's
    /// xz-plane (y ↦ −y), which maps an orientation q = (x, y, z, w) to (−x, y, −z, w), its
    /// swing parameters (p1, p2) to (−p1, p2) and its twist τ to −τ, in both
    /// parametrizations. A rig whose vectors for this side are the mirror images of the other
    /// side's (the same anatomical directions) then gives mirrored motions the same statuses.
    pub fn mirrored(&self) -> Joint {
        let param = self.parametrization;
        let joint =
            Joint::new(format!("{} (mirrored)", self.name), param, self.swing.mirrored(param), self.twist.mirrored());
        Joint { anatomy: self.anatomy.map(|a| a.mirrored()), ..joint }
    }

    /// The evaluation of a raw quaternion, the swing's nearest-point search started at `seed`
    /// where one is given and carried as `find` asks (see [`SwingLimit::query_from`]); `None`
    /// for invalid input.
    pub(crate) fn evaluate(&self, raw: [f64; 4], seed: Option<crate::limits::Place>, find: Find) -> Option<Evaluation> {
        let q = normalize_quat(raw)?;
        let param = self.parametrization;
        let parts = param.decompose(q);
        let direction = limb_direction(q);
        let (swing, swing_margin) = match find {
            // The direct test decides as the search would (`SwingLimit::contains`), at a
            // fraction of its cost.
            Find::ClampTarget
                if !self.swing.decides_by_search()
                    && self.swing.contains(self.parametrization, parts.swing, direction) =>
            {
                (None, if matches!(self.swing, SwingLimit::Unlimited) { f64::INFINITY } else { f64::NAN })
            }
            _ => {
                let aim = if let Find::Margins(aim) = find { aim } else { Aim::Target };
                let swing = self.swing.query_from(param, parts.swing, direction, seed, aim);
                (swing, swing.map_or(f64::INFINITY, |s| s.margin))
            }
        };
        let twist_margin = self.twist.range_at(direction).map_or(f64::INFINITY, |r| r.margin(parts.twist));
        let status = status_of(swing.is_none_or(|s| s.allowed), twist_margin >= -BOUNDARY_TOLERANCE);
        let singular = param.within_singular(direction, SINGULAR_TAN_SQUARED);
        let classification = Classification { status, singular, swing_margin, twist_margin };
        Some(Evaluation { q, parts, direction, swing, classification })
    }

    /// The twist margin of the unit quaternion `q` (radians, +∞ with no twist limit): the
    /// reference's, without the swing's search.
    pub fn twist_margin_of(&self, q: DQuat) -> f64 {
        let tau = self.parametrization.decompose(q).twist;
        self.twist.range_at(limb_direction(q)).map_or(f64::INFINITY, |r| r.margin(tau))
    }

    /// Classifies one `[x, y, z, w]` quaternion (any nonzero scale).
    pub fn classify(&self, q: [f64; 4]) -> Classification {
        self.evaluate(q, None, Find::Margins(Aim::Distance)).map_or(Classification::INVALID, |e| e.classification)
    }

    /// The status alone, without margins: the swing by its shape's direct test (no
    /// nearest-point search, except a spherical polygon's), the twist by its range. The same
    /// tests as classify's, so the same status.
    pub fn status_only(&self, q: [f64; 4]) -> Status {
        let Some(q) = normalize_quat(q) else { return Status::InvalidInput };
        let param = self.parametrization;
        let parts = param.decompose(q);
        let direction = limb_direction(q);
        let swing_in = self.swing.contains(self.parametrization, parts.swing, direction);
        let twist_in = self.twist.range_at(direction).is_none_or(|r| r.margin(parts.twist) >= -BOUNDARY_TOLERANCE);
        status_of(swing_in, twist_in)
    }

    /// [`Self::status_only`] with the singular flag, margins NaN.
    pub fn status_classification(&self, q: [f64; 4]) -> Classification {
        let status = self.status_only(q);
        if status == Status::InvalidInput {
            return Classification::INVALID;
        }
        let d = limb_direction(normalize_quat(q).expect("a usable quaternion"));
        let singular = self.parametrization.within_singular(d, SINGULAR_TAN_SQUARED);
        Classification { status, singular, swing_margin: f64::NAN, twist_margin: f64::NAN }
    }

    /// Classifies a slice of quaternions in parallel.
    pub fn classify_all(&self, qs: &[[f64; 4]]) -> Vec<Classification> {
        qs.par_iter().with_min_len(256).map(|&q| self.classify(q)).collect()
    }

    /// Clamps a slice of quaternions in parallel.
    pub fn clamp_all(&self, qs: &[[f64; 4]]) -> Vec<[f64; 4]> {
        qs.par_iter().with_min_len(256).map(|&q| self.clamp(q)).collect()
    }

    /// Area of the allowed region of limb directions, steradians.
    pub fn swing_area(&self) -> f64 {
        self.swing.area(self.parametrization)
    }

    /// What may not be what the author meant: a singular direction inside the allowed swing
    /// (where the twist is undefined); a spherical polygon's inside larger than a hemisphere
    /// that holds neither zero swing nor the neutral limb (its vertices perhaps in the wrong
    /// order); every degree value small enough to be radians; a varying twist's sample
    /// outside the swing region; a neutral posture the limits do not allow.
    pub fn warnings(&self) -> Vec<String> {
        let param = self.parametrization;
        let mut warnings = Vec::new();
        for &d in param.singular_directions() {
            let swing = param.swing_from_direction(d);
            if self.swing.query(param, swing, d).is_none_or(|q| q.margin >= 0.0) {
                warnings.push(format!(
                    "the allowed swing region contains the {} singular direction {:?}, where the twist is undefined",
                    param.name(),
                    d.to_array()
                ));
            }
        }
        let allowed = |d: DVec3| self.swing.contains(param, param.swing_from_direction(d), d);
        let neutral = limb_direction(self.neutral());
        if matches!(self.swing, SwingLimit::SphericalPolygon(_))
            && self.swing_area() > 2.0 * std::f64::consts::PI
            && !allowed(DVec3::Z)
            && !allowed(neutral)
        {
            warnings.push(
                "the inside is larger than a hemisphere and holds neither zero swing (+z) nor the neutral limb: if you \
                 meant the smaller region, list the vertices in the opposite order (the inside lies on the left)"
                    .into(),
            );
        }
        let degrees = self.degree_values();
        if degrees.iter().any(|v| *v != 0.0) && degrees.iter().all(|v| v.abs() <= std::f64::consts::PI + 1e-9) {
            warnings.push(format!(
                "every angle is at most {:.3}°, below π: they look like radians, but joint files take degrees \
                 (`_deg` keys); multiply by 57.2958",
                degrees.iter().fold(0.0_f64, |m, v| m.max(v.abs()))
            ));
        }
        if let TwistLimit::Varying(v) = &self.twist {
            for (k, sample) in v.samples().iter().enumerate() {
                if !allowed(sample.direction) {
                    warnings.push(format!(
                        "twist sample {} (direction {:?}) lies outside the swing region: no allowed orientation takes \
                         its range, which acts only through the interpolation",
                        k + 1,
                        sample.direction.to_array()
                    ));
                }
            }
        }
        if self.anatomy.is_some() && self.status_only(self.neutral().to_array()) != Status::Valid {
            warnings.push(format!(
                "the neutral posture (the limb inferior, zero twist) is {:?} by these limits: a standing body at rest \
                 would be out of range",
                self.status_only(self.neutral().to_array())
            ));
        }
        warnings
    }

    /// Every limit angle a joint file writes in degrees, in degrees (radii, parameter-plane
    /// vertices, twist bounds; not spherical directions).
    fn degree_values(&self) -> Vec<f64> {
        let mut out = Vec::new();
        match &self.swing {
            SwingLimit::Ellipse(e) => out.extend(e.radii()),
            SwingLimit::Polygon(p) => out.extend(p.vertices().flatten()),
            SwingLimit::Unlimited | SwingLimit::SphericalPolygon(_) => {}
        }
        match &self.twist {
            TwistLimit::Constant(r) => out.extend([r.min, r.max]),
            TwistLimit::Varying(v) => out.extend(v.samples().iter().flat_map(|s| [s.range.min, s.range.max])),
            TwistLimit::Unlimited => {}
        }
        out.into_iter().map(f64::to_degrees).collect()
    }
}
