//! A rigged joint's record over a clip: statuses, worst margins and where they fall, the first
//! invalid frame and the longest run of invalid frames.

use serde_json::{Value, json};
use swingtwist_core::joint::{Classification, Status};

/// What `motion check` reports of one rigged joint, gathered frame by frame.
#[derive(Clone, Debug, Default)]
pub struct JointRecord {
    /// Frames seen.
    pub frames: usize,
    /// Frames of each status, in [`Status`] code order.
    pub statuses: [usize; 5],
    /// Frames flagged singular.
    pub singular: usize,
    /// The least swing margin (radians) and its frame.
    pub worst_swing: Option<(f64, usize)>,
    /// The least twist margin (radians) and its frame.
    pub worst_twist: Option<(f64, usize)>,
    /// The first frame that is not valid.
    pub first_invalid: Option<usize>,
    /// The longest run of consecutive frames that are not valid.
    pub longest_invalid_run: usize,
    /// The run of invalid frames ending at the last frame seen.
    current_run: usize,
}

/// The lesser of `worst` and (margin, frame); a NaN margin (none defined) leaves it.
fn least(worst: &mut Option<(f64, usize)>, margin: f64, frame: usize) {
    if !margin.is_nan() && worst.is_none_or(|(m, _)| margin < m) {
        *worst = Some((margin, frame));
    }
}

impl JointRecord {
    /// Adds the next frame, number `frame` (frames come in order).
    pub fn add(&mut self, frame: usize, c: &Classification) {
        self.frames += 1;
        self.statuses[c.status as usize] += 1;
        self.singular += usize::from(c.singular);
        least(&mut self.worst_swing, c.swing_margin, frame);
        least(&mut self.worst_twist, c.twist_margin, frame);
        if c.status == Status::Valid {
            self.current_run = 0;
        } else {
            self.first_invalid.get_or_insert(frame);
            self.current_run += 1;
            self.longest_invalid_run = self.longest_invalid_run.max(self.current_run);
        }
    }

    /// The record's keys of `motion check`'s JSON (README, "Motion clips").
    pub fn json(&self) -> Value {
        let mut out = serde_json::Map::new();
        out.insert("frames".into(), json!(self.frames));
        out.insert("counts".into(), crate::summary::status_counts_json(&self.statuses.map(|n| n as u64)));
        out.insert("singular".into(), json!(self.singular));
        out.insert("worst_swing_margin".into(), json!(self.worst_swing.map(|w| w.0)));
        out.insert("worst_swing_frame".into(), json!(self.worst_swing.map(|w| w.1)));
        out.insert("worst_twist_margin".into(), json!(self.worst_twist.map(|w| w.0)));
        out.insert("worst_twist_frame".into(), json!(self.worst_twist.map(|w| w.1)));
        out.insert("first_invalid_frame".into(), json!(self.first_invalid));
        out.insert("longest_invalid_run".into(), json!(self.longest_invalid_run));
        Value::Object(out)
    }
}
