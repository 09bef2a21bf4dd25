//! What the host does with an f32 device's rows (the GPU's or the CPU twin's) so that they keep
//! the reference's contract on every device:
//!
//! - statuses and singular flags are the reference's: a row whose margins (or, for status
//!   words, the device's own test) lie within the f32 error band of a bound
//!   ([`UNCERTAIN_MARGIN`] + [`UNCERTAIN_ROUNDING`]/δ, δ the limb's distance to a singular
//!   direction), or whose limb is near the singular band's edge, is decided again by the f64
//!   reference from the input itself; elsewhere the f32 arithmetic's verdict is certain;
//! - margins are the device's (within 1e-6 of the reference's), but for a twist range that
//!   varies with the swing, whose twist margin (and twist verdict) the host takes from the f64
//!   reference (the f32 interpolation over many samples errs by more), and except within 0.2
//!   rad of a singular direction, where the f32 twist is coarser, more than `FAR` (2.5 rad) from the
//!   nearest boundary point, where f32 cannot place that point, and where the device flags
//!   the row uncertain (its own band, or a nearest-point search stopped at its work limit):
//!   the reference gives those;
//! - a clamp's validity of its input is the reference's (the same rule), a valid input comes
//!   back bit for bit (float32 output: as its f32 values, where they are valid too), and every
//!   output classifies valid by the reference: for float64 output the device's result is
//!   polished in f64 (the reference's clamp, its search started at the device's boundary
//!   point, so that a few Newton steps suffice); for float32 output the
//!   device's result is kept where the reference finds it valid (and the limb moved at most
//!   `FAR`), and otherwise replaced by the
//!   reference's f32 clamp (the f64 clamp rounded, moved inward by the least step that makes
//!   it valid).
//!
//! The `_as_is` forms give a row where the device's values stand, and `None` where the
//! reference must: the evaluator then does those rows in the f64 lanes, where the model has
//! them, a chunk's worth at a time. A clamp of a model with lanes runs the device's status
//! stage instead of its clamp stage, and keeps only a valid input as it stands
//! ([`clamp_from_word_as_is`]): the lanes clamp every other row.

use crate::shader_abi::{
    ClampRow, ClassifyRow, STATUS_INVALID, STATUS_VALID, UNCERTAIN_MARGIN, UNCERTAIN_ROUNDING, UNCERTAIN_VARYING_TWIST,
    WORD_SINGULAR, WORD_SWING_MOVED, WORD_UNCERTAIN,
};
use glam::DQuat;
use swingtwist_core::limits::{BOUNDARY_TOLERANCE, Place, SwingLimit, TwistLimit};
use swingtwist_core::swing_twist::{Parametrization, great_circle_angle, limb_direction, normalize_quat};
use swingtwist_core::{Classification, Joint, SINGULAR_BAND, Status};

/// The precision of clamped output: float32 values (for float32 input) or float64.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Precision {
    /// f32 values, each exactly representable.
    F32,
    /// f64 values.
    F64,
}

/// Where f32 margins are too coarse for 1e-6: this near a singular direction (the twist's
/// rounding grows as 6e-8/δ at δ rad from it).
const COARSE: f64 = 0.2;

/// Beyond this angle (rad) from its nearest boundary point, f32 cannot place that point to
/// 1e-6: the chords 1 − cos θ that the search compares lie within f32 rounding of one another
/// over much of a boundary seen from near its antipode (θ near π), and the distance's error
/// grows as their rounding over sin θ. Such margins are the reference's, and a float32 clamp
/// that moves the limb this far is the reference's too. Only a small region (or the
/// complement of one) has such rows at all.
const FAR: f64 = 2.5;

/// sin δ, δ the unit quaternion's limb distance to the nearest singular direction (a lower
/// bound of δ, cheap: no trigonometry).
fn singular_sine(param: Parametrization, q: DQuat) -> f64 {
    let d = limb_direction(q);
    match param {
        Parametrization::AxisAngle if d.z < 0.0 => d.x.hypot(d.y),
        Parametrization::AxisAngle => 1.0,
        Parametrization::EulerXy => d.y.hypot(d.z),
    }
}

/// The error band of an f32 margin at a limb whose singular sine is `sine`.
fn band(sine: f64) -> f64 {
    UNCERTAIN_MARGIN + UNCERTAIN_ROUNDING / sine.max(1e-300)
}

/// Whether f32 margins cannot vouch for the status and singular flag of the unit quaternion
/// `q` (the input itself, in f64), so that the host decides the row with the reference.
pub fn uncertain(joint: &Joint, q: DQuat, swing_margin: f32, twist_margin: f32) -> bool {
    let sine = singular_sine(joint.parametrization, q);
    let band = band(sine);
    let twist_band = if varying(joint) { band + UNCERTAIN_VARYING_TWIST } else { band };
    sine < 2.0 * SINGULAR_BAND || (swing_margin.abs() as f64) < band || (twist_margin.abs() as f64) < twist_band
}

/// Whether the joint's twist range varies with the swing: its f32 margin, interpolated over
/// the samples, errs by more than 1e-6, so the host takes the twist margin (and the twist's
/// verdict) from the reference's f64 arithmetic instead.
fn varying(joint: &Joint) -> bool {
    matches!(joint.twist, TwistLimit::Varying(_))
}

fn status(code: u32) -> Status {
    Status::ALL[(code & 0xff).min(STATUS_INVALID) as usize]
}

/// A classify row, finished.
pub fn classify(joint: &Joint, raw: [f64; 4], row: &ClassifyRow) -> Classification {
    classify_as_is(joint, raw, row).unwrap_or_else(|| joint.classify(raw))
}

/// A classify row finished where the device's values stand, `None` where the reference's
/// classification must be taken.
pub fn classify_as_is(joint: &Joint, raw: [f64; 4], row: &ClassifyRow) -> Option<Classification> {
    let Some(q) = normalize_quat(raw) else { return Some(Classification::INVALID) };
    let coarse = singular_sine(joint.parametrization, q) < COARSE || (row.swing_margin.abs() as f64) > FAR;
    let flagged = row.status & WORD_UNCERTAIN != 0;
    if row.status == STATUS_INVALID || coarse || flagged || uncertain(joint, q, row.swing_margin, row.twist_margin) {
        return None;
    }
    // Not uncertain: the limb is over 2·SINGULAR_BAND from a singular direction.
    let (status, twist_margin) = if varying(joint) {
        let margin = joint.twist_margin_of(q);
        let swing_ok = matches!(status(row.status), Status::Valid | Status::TwistOut);
        (Status::of_verdicts(swing_ok, margin >= -BOUNDARY_TOLERANCE), margin)
    } else {
        (status(row.status), row.twist_margin as f64)
    };
    Some(Classification { status, singular: false, swing_margin: row.swing_margin as f64, twist_margin })
}

/// A status word, finished.
pub fn status_word(joint: &Joint, raw: [f64; 4], word: u32) -> Classification {
    status_word_as_is(word).unwrap_or_else(|| joint.status_classification(raw))
}

/// A status word finished where the device's verdict stands, `None` where the reference's
/// must be taken.
pub fn status_word_as_is(word: u32) -> Option<Classification> {
    if word & WORD_UNCERTAIN != 0 || word & 0xff == STATUS_INVALID {
        return None;
    }
    Some(Classification {
        status: status(word),
        singular: word & WORD_SINGULAR != 0,
        swing_margin: f64::NAN,
        twist_margin: f64::NAN,
    })
}

/// A clamp to `precision` finished from the input's status word alone: a valid input as it is,
/// where the device's verdict stands (float32 output: where its values are f32 values);
/// `None` where the reference's clamp must give it.
pub fn clamp_from_word_as_is(raw: [f64; 4], word: u32, precision: Precision) -> Option<Clamped> {
    status_word_as_is(word)
        .filter(|c| c.status == Status::Valid && (precision == Precision::F64 || is_f32(raw)))
        .map(|c| Clamped { status: Status::Valid, singular: c.singular, q: raw })
}

/// The boundary point a clamp row found, as a seed for the reference's search.
fn seed(joint: &Joint, row: &ClampRow) -> Option<Place> {
    if row.word & WORD_SWING_MOVED == 0 {
        return None;
    }
    match joint.swing {
        SwingLimit::Ellipse(_) => Some(Place::Curve { piece: 0, t: row.t as f64 }),
        SwingLimit::Polygon(_) => Some(Place::Curve { piece: row.piece as usize, t: row.t as f64 }),
        _ => None,
    }
}

pub use swingtwist_core::Clamped;

/// The reference's clamp of `raw` to `precision`, its search started at `seed`.
pub fn reference_clamp(joint: &Joint, raw: [f64; 4], precision: Precision, seed: Option<Place>) -> Clamped {
    match precision {
        Precision::F64 => joint.clamp_from(raw, seed),
        Precision::F32 => {
            let c = joint.clamp_f32(raw, seed);
            Clamped { status: c.status, singular: c.singular, q: c.q.map(f64::from) }
        }
    }
}

/// A clamp row, finished.
pub fn clamp(joint: &Joint, raw: [f64; 4], row: &ClampRow, precision: Precision) -> Clamped {
    clamp_as_is(joint, raw, row, precision).unwrap_or_else(|| {
        let c = reference_clamp(joint, raw, precision, seed(joint, row));
        // The device's status where certain (the reference's, then), else the reference's.
        if row.word & WORD_UNCERTAIN != 0 { c } else { Clamped { status: status(row.word & 0xff), ..c } }
    })
}

/// A clamp row finished where the input itself stands, or (float32 output) the device's
/// result where the reference finds it valid; `None` where the reference's clamp must give it.
pub fn clamp_as_is(joint: &Joint, raw: [f64; 4], row: &ClampRow, precision: Precision) -> Option<Clamped> {
    let code = row.word & 0xff;
    let Some(q) = normalize_quat(raw).filter(|_| code != STATUS_INVALID) else {
        return Some(Clamped::INVALID);
    };
    if row.word & WORD_UNCERTAIN != 0 {
        return None;
    }
    let singular = row.word & WORD_SINGULAR != 0;
    if code == STATUS_VALID {
        // As the reference's clamp_f32: the input's f32 values when they are valid too.
        return (precision == Precision::F64 || is_f32(raw)).then_some(Clamped {
            status: Status::Valid,
            singular,
            q: raw,
        });
    }
    if precision == Precision::F32 {
        let device = row.q.map(f64::from);
        let device = if DQuat::from_array(device).dot(q) < 0.0 { device.map(|c| -c) } else { device };
        let moved = great_circle_angle(limb_direction(q), limb_direction(DQuat::from_array(device).normalize()));
        if moved <= FAR && joint.status_only(device) == Status::Valid {
            return Some(Clamped { status: status(code), singular, q: device });
        }
    }
    None
}

/// Whether every component is an f32 value.
fn is_f32(q: [f64; 4]) -> bool {
    q.iter().all(|&v| (v as f32 as f64).to_bits() == v.to_bits())
}
