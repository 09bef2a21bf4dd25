//! Motion-capture clips (BVH) against joint limits: read a clip and a rig (which BVH joints
//! carry which limits, and how their frames map to the limits' frames), and check, clamp or
//! export each rigged joint's orientation frame by frame, streaming the frames in chunks.
//!
//! The conventions are the README's ("Motion clips"): a joint's rotation channels, in degrees,
//! give R = R_first · R_second · R_third in the order listed; its orientation in its limit's
//! terms is q = P⁻¹ · R · C, with P the limit frame on the parent's side and C the child's
//! axes at zero swing and twist (the rig gives both: [`rig`]).

pub mod bvh;
pub mod euler;
mod header;
mod limbs;
pub mod propose;
pub mod rig;
mod rig_sides;
pub mod summary;
pub mod writer;

pub use bvh::{BvhReader, Frames, Hierarchy};
pub use rig::{Rig, RiggedJoint};
pub use summary::JointRecord;
pub use writer::BvhWriter;

use crate::evaluator::Evaluator;
pub use crate::summary::Corrections;
use glam::DQuat;
use std::path::Path;
use swingtwist_core::Result;
use swingtwist_core::joint::{Classification, Status};
use swingtwist_core::swing_twist::orientation_angle;
use swingtwist_devices::finish::Precision;

/// The columns of `motion check --per-frame`.
pub const PER_FRAME_COLUMNS: [&str; 8] = [
    "frame",
    "bvh_joint",
    "status",
    "swing_margin",
    "twist_margin",
    "singular",
    "swing_from_neutral_deg",
    "twist_from_neutral_deg",
];

/// Frames read and evaluated at a time.
pub const CHUNK_FRAMES: usize = 1 << 16;

/// Opens a clip and binds a rig to it: the frames that the rig's `neutral_frame` keys name are
/// read first, by a reader of their own, so that the returned reader starts at frame 0.
pub fn open(clip: &Path, rig: &Path) -> Result<(BvhReader, Vec<RiggedJoint>)> {
    let rig = Rig::load(rig)?;
    let reader = BvhReader::open(clip)?;
    let wanted = rig.neutral_frames();
    let frames = if wanted.is_empty() { Vec::new() } else { frames_at(clip, &wanted)? };
    let joints = rig.bind(reader.hierarchy(), &frames)?;
    Ok((reader, joints))
}

/// The values of the frames numbered `wanted` (those the clip has), as `(frame, values)`.
pub fn frames_at(clip: &Path, wanted: &[usize]) -> Result<Vec<(usize, Vec<f64>)>> {
    let mut reader = BvhReader::open(clip)?;
    let per = reader.hierarchy().values_per_frame;
    let last = wanted.iter().copied().max().unwrap_or(0);
    let mut out = Vec::new();
    let mut frames = Frames::default();
    while out.len() < wanted.len() && reader.next_frames(CHUNK_FRAMES, false, &mut frames)? {
        for (k, values) in frames.values.chunks_exact(per).enumerate() {
            if wanted.contains(&(frames.first + k)) {
                out.push((frames.first + k, values.to_vec()));
            }
        }
        if frames.first + frames.count > last {
            break;
        }
    }
    Ok(out)
}

/// The orientations (q = P⁻¹ · R · C) of a rigged joint over a chunk of frames.
pub fn orientations(joint: &RiggedJoint, frames: &Frames, values_per_frame: usize) -> Vec<[f64; 4]> {
    frames.values.chunks_exact(values_per_frame).map(|f| joint.orientation(f)).collect()
}

/// Each rigged joint's classification of each frame of a chunk, on the evaluator's device.
pub fn classify_chunk(
    evaluator: &Evaluator,
    joints: &[RiggedJoint],
    frames: &Frames,
    values_per_frame: usize,
) -> Result<Vec<Vec<Classification>>> {
    joints.iter().map(|j| evaluator.classify_slice(&j.limits, &orientations(j, frames, values_per_frame))).collect()
}

/// Clamps rigged joints' rotations frame by frame, keeping each joint's last channel values
/// so that the Euler solution chosen stays nearest the previous frame's across chunks.
pub struct Clamper {
    joints: Vec<RiggedJoint>,
    previous: Vec<Option<[f64; 3]>>,
    /// Per joint, what the clamp changed.
    pub corrections: Vec<Corrections>,
}

impl Clamper {
    /// A clamper for these joints.
    pub fn new(joints: Vec<RiggedJoint>) -> Clamper {
        let n = joints.len();
        Clamper { joints, previous: vec![None; n], corrections: vec![Corrections::default(); n] }
    }

    /// The joints clamped.
    pub fn joints(&self) -> &[RiggedJoint] {
        &self.joints
    }

    /// Clamps a chunk in place: each rigged joint's rotation channels of each frame whose
    /// orientation is not valid are replaced by its clamp's, converted back to the joint's
    /// channel order nearest the previous frame's values; returns, per frame, whether it
    /// changed. Every replaced frame classifies valid from the values written (the clamp is
    /// moved inward where converting to degrees would leave it outside).
    pub fn clamp_chunk(
        &mut self,
        evaluator: &Evaluator,
        frames: &mut Frames,
        values_per_frame: usize,
    ) -> Result<Vec<bool>> {
        let mut changed = vec![false; frames.count];
        for (k, joint) in self.joints.iter().enumerate() {
            let qs = orientations(joint, frames, values_per_frame);
            let clamped = evaluator.clamp_slice(&joint.limits, &qs, Precision::F64)?;
            for (f, (q, c)) in qs.iter().zip(&clamped).enumerate() {
                let frame = &mut frames.values[f * values_per_frame..(f + 1) * values_per_frame];
                let original = joint.values(frame);
                let previous = self.previous[k].unwrap_or(original);
                if c == q {
                    self.previous[k] = Some(original);
                    continue;
                }
                let decimals = frames.lines.get(f).and_then(|line| channel_decimals(line, &joint.value_index));
                let written = written_clamp(joint, *q, *c, previous, decimals);
                for (i, v) in joint.value_index.iter().zip(written) {
                    frame[*i] = v;
                }
                let angle = orientation_angle(DQuat::from_array(*q), DQuat::from_array(joint.orientation(frame)));
                self.corrections[k].add_angle(angle);
                self.previous[k] = Some(written);
                changed[f] = true;
            }
        }
        Ok(changed)
    }
}

/// The channel values of the clamp `c` of `q`, nearest `previous`, that classify valid as
/// written: the device's clamp when its values do, else the reference's clamp moved inward by
/// the least step whose values do. With `decimals` (the frame's own precision), the values are
/// rounded to that many decimals, so that a clamped line reads as the clip's others do; where
/// no inward step survives that rounding, they keep every digit.
fn written_clamp(joint: &RiggedJoint, q: [f64; 4], c: [f64; 4], previous: [f64; 3], decimals: Option<u32>) -> [f64; 3] {
    let valid = |v: [f64; 3]| joint.limits.status_only(joint.orientation_of(v)) == Status::Valid;
    let settle = |round: &dyn Fn([f64; 3]) -> [f64; 3]| {
        let values = round(joint.channels(c, previous));
        if valid(values) {
            return Some(values);
        }
        joint.limits.clamp_through(q, |out| {
            let v = round(joint.channels(out, previous));
            valid(v).then_some(v)
        })
    };
    let rounded = decimals.and_then(|d| {
        let scale = 10f64.powi(d as i32);
        settle(&|v: [f64; 3]| v.map(|x| (x * scale).round() / scale))
    });
    rounded.or_else(|| settle(&|v| v)).unwrap_or_else(|| joint.channels(c, previous))
}

/// The most decimals among a frame line's values at `indices` (a rigged joint's rotation
/// channels); `None` where one is not plain decimal digits (an exponent form).
fn channel_decimals(line: &str, indices: &[usize; 3]) -> Option<u32> {
    let tokens: Vec<&str> = line.split_ascii_whitespace().collect();
    indices.iter().try_fold(0, |most, &i| {
        let token = tokens.get(i)?;
        if token.contains(['e', 'E']) {
            return None;
        }
        let decimals = token.split_once('.').map_or(0, |(_, fraction)| fraction.len() as u32);
        Some(most.max(decimals))
    })
}
