//! A motion's trace over the views: the limb direction of each orientation in order, as a path
//! coloured by whether the frame is valid, with its worst frame marked.

use crate::joint::Status;
use crate::{Error, Joint, Result};
use glam::{DQuat, DVec3};
use rayon::prelude::*;

/// The orientations of a motion, as a plot draws them.
#[derive(Clone, Debug, PartialEq)]
pub struct Trace {
    /// Each frame's limb direction (q · z).
    pub directions: Vec<DVec3>,
    /// Whether each frame is valid.
    pub valid: Vec<bool>,
    /// The frame of the least margin (swing or twist, whichever is less).
    pub worst: usize,
    /// Frames that are not valid.
    pub invalid: usize,
}

impl Trace {
    /// The trace of `orientations` (`[x, y, z, w]`, one a frame) against `joint`, classified
    /// by the f64 reference.
    pub fn new(joint: &Joint, orientations: &[[f64; 4]]) -> Result<Trace> {
        if orientations.is_empty() {
            return Err(Error::Plot("the trace has no orientations".into()));
        }
        let rows: Vec<(DVec3, bool, f64)> = orientations
            .par_iter()
            .map(|q| {
                let c = joint.classify(*q);
                let d = DQuat::from_array(*q).normalize() * DVec3::Z;
                (d, c.status == Status::Valid, c.swing_margin.min(c.twist_margin))
            })
            .collect();
        if let Some(k) = rows.iter().position(|r| !r.0.is_finite()) {
            return Err(Error::Plot(format!("trace orientation {k} is not a rotation: {:?}", orientations[k])));
        }
        let worst = (0..rows.len()).min_by(|&a, &b| rows[a].2.total_cmp(&rows[b].2)).expect("not empty");
        let invalid = rows.iter().filter(|r| !r.1).count();
        Ok(Trace {
            directions: rows.iter().map(|r| r.0).collect(),
            valid: rows.iter().map(|r| r.1).collect(),
            worst,
            invalid,
        })
    }
}
