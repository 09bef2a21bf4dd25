//! A ball-and-socket joint model and the f64 reference evaluation of orientations against it.

use crate::limits::{SwingLimit, TwistLimit};
use crate::swing_twist::{Parametrization, SwingTwist, limb_direction, normalize_quat};
use crate::{Error, Result};
use glam::{DQuat, DVec3};
use rayon::prelude::*;

/// A point this far outside a limit (radians) still counts as on its boundary, so that clamped
/// outputs, which land on the boundary up to rounding, classify as valid.
pub const BOUNDARY_TOLERANCE: f64 = 1e-12;

/// Orientations whose limb direction lies within this angle (radians) of a singular direction
/// of the parametrization are flagged `singular`.
pub const SINGULAR_BAND: f64 = 1e-6;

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
    const INVALID: Classification = Classification {
        status: Status::InvalidInput,
        singular: false,
        swing_margin: f64::NAN,
        twist_margin: f64::NAN,
    };
}

/// Everything the evaluation of one normalized orientation needs.
struct Evaluation {
    q: DQuat,
    parts: SwingTwist,
    direction: DVec3,
    swing: Option<crate::limits::SwingQuery>,
    classification: Classification,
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
        let joint = Joint { name: name.into(), parametrization, swing, twist };
        // Sample and bound the boundary now, and check its certificate, rather than on the
        // first query.
        joint.swing.prepare(parametrization);
        joint
    }

    /// Parses a joint definition in the TOML format of the README; `source_name` (a path or
    /// preset name) labels errors.
    pub fn from_toml(source: &str, source_name: &str) -> Result<Joint> {
        crate::joint_file::parse(source, source_name)
    }

    /// A preset by name, or else a joint file at that path.
    pub fn load(name_or_path: &str) -> Result<Joint> {
        if let Some(source) = crate::presets::source(name_or_path) {
            return Joint::from_toml(source, &format!("preset `{name_or_path}`"));
        }
        let path = std::path::Path::new(name_or_path);
        if !path.exists() {
            return Err(Error::UnknownJoint { name: name_or_path.into(), presets: crate::presets::names().join(", ") });
        }
        let source = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        Joint::from_toml(&source, name_or_path)
    }

    fn evaluate(&self, raw: [f64; 4]) -> Option<Evaluation> {
        let q = normalize_quat(raw)?;
        let param = self.parametrization;
        let parts = param.decompose(q);
        let direction = limb_direction(q);
        let swing = self.swing.query(param, parts.swing, direction);
        let swing_margin = swing.map_or(f64::INFINITY, |s| s.margin);
        let twist_margin = self.twist.range_at(direction).map_or(f64::INFINITY, |r| r.margin(parts.twist));
        let status = match (swing_margin >= -BOUNDARY_TOLERANCE, twist_margin >= -BOUNDARY_TOLERANCE) {
            (true, true) => Status::Valid,
            (false, true) => Status::SwingOut,
            (true, false) => Status::TwistOut,
            (false, false) => Status::BothOut,
        };
        let singular = param.singularity_distance(direction) < SINGULAR_BAND;
        let classification = Classification { status, singular, swing_margin, twist_margin };
        Some(Evaluation { q, parts, direction, swing, classification })
    }

    /// Classifies one `[x, y, z, w]` quaternion (any nonzero scale).
    pub fn classify(&self, q: [f64; 4]) -> Classification {
        self.evaluate(q).map_or(Classification::INVALID, |e| e.classification)
    }

    /// The status alone, without margins: the swing by its shape's direct inside test (no
    /// nearest-point search), the twist by its range. It equals `classify(q).status` except
    /// within [`BOUNDARY_TOLERANCE`] outside a swing boundary, where classify counts a point as
    /// on the boundary.
    pub fn status_only(&self, q: [f64; 4]) -> Status {
        let Some(q) = normalize_quat(q) else { return Status::InvalidInput };
        let param = self.parametrization;
        let parts = param.decompose(q);
        let direction = limb_direction(q);
        let swing_in = self.swing.contains(parts.swing, direction);
        let twist_in = self.twist.range_at(direction).is_none_or(|r| r.margin(parts.twist) >= -BOUNDARY_TOLERANCE);
        match (swing_in, twist_in) {
            (true, true) => Status::Valid,
            (false, true) => Status::SwingOut,
            (true, false) => Status::TwistOut,
            (false, false) => Status::BothOut,
        }
    }

    /// [`Self::status_only`] with the singular flag, margins NaN.
    pub fn status_classification(&self, q: [f64; 4]) -> Classification {
        let status = self.status_only(q);
        if status == Status::InvalidInput {
            return Classification::INVALID;
        }
        let d = limb_direction(normalize_quat(q).expect("a usable quaternion"));
        let singular = self.parametrization.singularity_distance(d) < SINGULAR_BAND;
        Classification { status, singular, swing_margin: f64::NAN, twist_margin: f64::NAN }
    }

    /// The nearest valid orientation in swing-twist space.
    ///
    /// A valid input comes back bit for bit. Otherwise the limb direction moves to the nearest
    /// point of the allowed swing region in great-circle angle, the twist is kept relative to
    /// the zero twist of the new swing and then set to the nearer bound if outside the range
    /// in force there; the result is a unit quaternion in the input's hemisphere (q·result ≥ 0).
    /// Invalid input (zero, NaN, infinite) gives `[NaN; 4]`.
    ///
    /// At a singular direction the twist is undefined: clamp keeps the twist that
    /// [`Parametrization::decompose`] reports there. Within [`SINGULAR_BAND`] of one, the
    /// reported twist changes quickly with q, and so does the clamped orientation.
    pub fn clamp(&self, q: [f64; 4]) -> [f64; 4] {
        self.classify_and_clamp(q).1
    }

    /// [`Self::classify`] and [`Self::clamp`] of one quaternion, sharing the work.
    pub fn classify_and_clamp(&self, q: [f64; 4]) -> (Classification, [f64; 4]) {
        let Some(e) = self.evaluate(q) else { return (Classification::INVALID, [f64::NAN; 4]) };
        if e.classification.status == Status::Valid {
            return (e.classification, q);
        }
        let param = self.parametrization;
        let (swing, direction) = match e.swing {
            Some(s) if s.margin < -BOUNDARY_TOLERANCE => (param.swing_from_direction(s.nearest.point), s.nearest.point),
            _ => (e.parts.swing, e.direction),
        };
        let twist = self.twist.range_at(direction).map_or(e.parts.twist, |r| r.clamp(e.parts.twist));
        let out = param.compose(SwingTwist { swing, twist });
        let out = if out.dot(e.q) < 0.0 { -out } else { out };
        (e.classification, out.to_array())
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
}
