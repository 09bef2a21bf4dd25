//! The mapped-curve searches' hard cases, shared by the reference's test against the
//! exhaustive oracle (`tests/nearest.rs`) and the twin's against the reference
//! (`tests/hard_searches.rs`): hard joints (tiny to nearly hemispherical ellipses under both
//! parametrizations, a concave star, a thin sliver, euler-xy regions through ±x) and hard
//! limb directions for each.

use super::{Rng, haar, joint};
use glam::{DQuat, DVec3};
use rayon::prelude::*;
use swingtwist::Joint;
use swingtwist::limits::SwingLimit;
use swingtwist::swing_twist::limb_direction;

pub fn ellipse(param: &str, radii: [f64; 2]) -> Joint {
    joint(&format!(
        "name = \"{param} ellipse {radii:?}\"\nparametrization = \"{param}\"\n[swing]\nshape = \"ellipse\"\nradii_deg = [{}, {}]",
        radii[0], radii[1]
    ))
}

pub fn polygon(param: &str, name: &str, vertices: &str) -> Joint {
    joint(&format!(
        "name = \"{param} {name}\"\nparametrization = \"{param}\"\n[swing]\nshape = \"polygon\"\nvertices_deg = {vertices}"
    ))
}

pub fn haar_directions(seed: u64, n: usize) -> Vec<DVec3> {
    (0..n as u64).into_par_iter().map(|i| limb_direction(haar(seed, i))).collect()
}

/// Ellipses whose single-root certificate holds and ones where it fails, radii from 0.5° to
/// 179°, under both parametrizations; a concave star and a thin sliver under each; euler-xy
/// regions through ±x.
pub fn hard_joints() -> Vec<Joint> {
    let mut joints = Vec::new();
    for param in ["axis-angle", "euler-xy"] {
        for radii in [
            [0.5, 0.5],
            [1.0, 1.0],
            [1.5, 1.5],
            [0.5, 3.0],
            [30.0, 30.0],
            [60.0, 50.0],
            [80.0, 50.0],
            [120.0, 60.0],
            [70.0, 40.0],
            [179.0, 179.0],
            [179.0, 20.0],
        ] {
            joints.push(ellipse(param, radii));
        }
        joints.push(polygon(
            param,
            "concave star",
            "[[40, 0], [10, 10], [0, 40], [-10, 10], [-40, 0], [-10, -10], [0, -40], [10, -10]]",
        ));
        joints.push(polygon(param, "thin sliver", "[[-50, -0.5], [50, -0.5], [50, 0.5], [-50, 0.5]]"));
    }
    for radii in [[60.0, 91.0], [100.0, 90.5], [30.0, 95.0], [120.0, 100.0], [60.0, 120.0]] {
        joints.push(ellipse("euler-xy", radii));
    }
    joints.push(polygon("euler-xy", "diamond", "[[180, 0], [0, 90], [-180, 0], [0, -90]]"));
    joints
}

/// The hard directions of a joint: the centre and its antipode, the six axes, the symmetry
/// planes and 1e-7 off them, the singular directions and near them, and (for polygons) circles
/// around every vertex's image.
pub fn hard_directions(j: &Joint, rng: &mut Rng) -> Vec<DVec3> {
    let param = j.parametrization;
    let mut out = vec![DVec3::X, DVec3::NEG_X, DVec3::Y, DVec3::NEG_Y, DVec3::Z, DVec3::NEG_Z];
    let tilt = |d: DVec3, angle: f64, rng: &mut Rng| {
        let axis = d.any_orthonormal_vector();
        let axis = DQuat::from_axis_angle(d, rng.range(0.0, std::f64::consts::TAU)) * axis;
        DQuat::from_axis_angle(axis, angle) * d
    };
    for base in [DVec3::Z, DVec3::NEG_Z, DVec3::X, DVec3::NEG_X] {
        for angle in [1e-9, 1e-7, 1e-4, 1e-2] {
            for _ in 0..16 {
                out.push(tilt(base, angle, rng));
            }
        }
    }
    // The planes x = 0 and y = 0 (the ellipse's symmetry planes), exactly and 1e-7 off.
    for k in 0..720 {
        let a = std::f64::consts::TAU * k as f64 / 720.0;
        for off in [0.0, 1e-7, -1e-7] {
            out.push(DVec3::new(off, a.sin(), a.cos()).normalize());
            out.push(DVec3::new(a.sin(), off, a.cos()).normalize());
        }
    }
    if let SwingLimit::Polygon(p) = &j.swing {
        for v in p.vertices() {
            let at = param.swing_direction(v);
            for angle in [1e-7, 1e-5, 1e-3, 3e-2] {
                for _ in 0..24 {
                    out.push(tilt(at, angle, rng));
                }
            }
        }
    }
    out.retain(|d| d.is_finite());
    out
}
