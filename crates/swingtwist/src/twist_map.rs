//! Twist maps: over equal-area directions, whether the swing allows each and the twist range
//! there (the `twist-map` command and the pictures' colour layer).

use swingtwist_core::joint::Joint;

/// One direction of a twist map.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TwistMapRow {
    /// The limb direction.
    pub direction: glam::DVec3,
    /// Whether the swing limit allows it.
    pub swing_inside: bool,
    /// The twist range in force there (radians), `None` when the twist is unlimited.
    pub range: Option<swingtwist_core::limits::TwistRange>,
    /// The measure of allowed twists there, radians: 0 outside the swing region, 2π where the
    /// twist is unlimited.
    pub allowed: f64,
}

/// The allowed twist over `directions` Fibonacci-sphere directions (equal areas).
pub fn twist_map(joint: &Joint, directions: u32) -> Vec<TwistMapRow> {
    (0..directions)
        .map(|m| twist_map_row(joint, swingtwist_core::sampling::fibonacci_direction(m, directions)))
        .collect()
}

/// The allowed twist at the unit limb direction `d`.
pub fn twist_map_row(joint: &Joint, d: glam::DVec3) -> TwistMapRow {
    let swing_inside = joint.swing.contains(joint.parametrization, joint.parametrization.swing_from_direction(d), d);
    let range = joint.twist.range_at(d);
    let width =
        range.map_or(std::f64::consts::TAU, |r| if r.is_full() { std::f64::consts::TAU } else { r.max - r.min });
    TwistMapRow { direction: d, swing_inside, range, allowed: if swing_inside { width } else { 0.0 } }
}
