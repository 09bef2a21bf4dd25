//! The decomposition: round trips, Euler angles, sign invariance, singularities.

mod common;

use common::Rng;
use glam::{DQuat, DVec3};
use std::f64::consts::{FRAC_PI_2, PI};
use swingtwist::swing_twist::{limb_direction, orientation_angle, wrap_angle};
use swingtwist::{Parametrization, SwingTwist};

const PARAMS: [Parametrization; 2] = [Parametrization::AxisAngle, Parametrization::EulerXy];

/// Max |component| difference between q and the nearer of ±p.
fn sign_free_diff(q: DQuat, p: DQuat) -> f64 {
    let d1 = (q - p).to_array().iter().fold(0.0_f64, |m, c| m.max(c.abs()));
    let d2 = (q + p).to_array().iter().fold(0.0_f64, |m, c| m.max(c.abs()));
    d1.min(d2)
}

/// Orientations whose limb direction lies within `offset` rad of `target`, about random axes
/// and with random twists.
fn near(rng: &mut Rng, target: DVec3, offset: f64) -> DQuat {
    let tilt_axis = target.any_orthonormal_vector();
    let spin = DQuat::from_axis_angle(target, rng.range(0.0, std::f64::consts::TAU));
    let d = DQuat::from_axis_angle(spin * tilt_axis, offset) * target;
    DQuat::from_rotation_arc(DVec3::Z, d) * DQuat::from_rotation_z(rng.range(-PI, PI))
}

fn round_trip_cases(rng: &mut Rng) -> Vec<DQuat> {
    let mut cases: Vec<DQuat> = (0..20_000).map(|_| rng.quat()).collect();
    for target in [DVec3::Z, DVec3::NEG_Z, DVec3::X, DVec3::NEG_X] {
        for exp in 1..=15 {
            for _ in 0..40 {
                cases.push(near(rng, target, 10f64.powi(-exp)));
            }
        }
        cases.push(DQuat::from_rotation_arc(DVec3::Z, target));
    }
    cases.push(DQuat::from_xyzw(1.0, 0.0, 0.0, 0.0));
    cases.push(DQuat::from_xyzw(0.0, -1.0, 0.0, -0.0));
    cases
}

#[test]
fn compose_of_decompose_is_plus_or_minus_q_within_1e12() {
    let mut rng = Rng::new(1);
    let cases = round_trip_cases(&mut rng);
    for param in PARAMS {
        for &q in &cases {
            let st = param.decompose(q);
            let back = param.compose(st);
            let diff = sign_free_diff(q, back);
            assert!(diff <= 1e-12, "{param:?} q = {q:?}: {st:?} composes to {back:?}, off by {diff:e}");
            assert!(st.twist > -PI && st.twist <= PI, "twist {} outside (-π, π]", st.twist);
        }
    }
}

#[test]
fn axis_angle_swing_is_the_direct_rotation_to_the_limb() {
    let mut rng = Rng::new(2);
    for _ in 0..5000 {
        let q = rng.quat();
        let st = Parametrization::AxisAngle.decompose(q);
        let swing = Parametrization::AxisAngle.swing_quat(st.swing);
        assert_close!(swing.z, 0.0, 1e-15);
        let theta = st.swing[0].hypot(st.swing[1]);
        assert!((0.0..=PI + 1e-15).contains(&theta));
        let d = limb_direction(q);
        assert_close!(theta, d.angle_between(DVec3::Z), 1e-7, "θ is the angle from +z");
        let direct = DQuat::from_rotation_arc(DVec3::Z, d);
        assert!(orientation_angle(swing, direct) < 1e-9, "swing {swing:?} vs direct {direct:?}");
    }
}

#[test]
fn euler_xy_matches_scipy_intrinsic_xyz() {
    let text = include_str!("data/scipy_euler_xyz.csv");
    let mut rows = 0;
    for line in text.lines().filter(|l| !l.starts_with('#') && !l.starts_with('x')) {
        let v: Vec<f64> = line.split(',').map(|s| s.parse().unwrap()).collect();
        let q = DQuat::from_xyzw(v[0], v[1], v[2], v[3]).normalize();
        let st = Parametrization::EulerXy.decompose(q);
        assert_close!(st.swing[0], v[4], 1e-12, "alpha of {q:?}");
        assert_close!(st.swing[1], v[5], 1e-12, "beta of {q:?}");
        assert_close!(wrap_angle(st.twist - v[6]), 0.0, 1e-12, "tau of {q:?}");
        rows += 1;
    }
    assert_eq!(rows, 45);
}

#[test]
fn euler_xy_is_x_then_rotated_y_then_z() {
    let mut rng = Rng::new(3);
    for _ in 0..5000 {
        let (a, b, t) = (rng.range(-PI, PI), rng.range(-FRAC_PI_2 + 1e-3, FRAC_PI_2 - 1e-3), rng.range(-PI, PI));
        let q = DQuat::from_rotation_x(a) * DQuat::from_rotation_y(b) * DQuat::from_rotation_z(t);
        // glam's independent matrix-based Euler extraction (intrinsic XYZ).
        let (ga, gb, gt) = q.to_euler(glam::EulerRot::XYZ);
        let st = Parametrization::EulerXy.decompose(q);
        assert_close!(wrap_angle(st.swing[0] - a), 0.0, 1e-9);
        assert_close!(st.swing[1], b, 1e-9);
        assert_close!(wrap_angle(st.twist - t), 0.0, 1e-9);
        assert_close!(wrap_angle(st.swing[0] - ga), 0.0, 1e-9);
        assert_close!(st.swing[1], gb, 1e-9);
        assert_close!(wrap_angle(st.twist - gt), 0.0, 1e-9);
    }
}

#[test]
fn decomposition_is_the_same_for_q_and_minus_q() {
    let mut rng = Rng::new(4);
    let cases = round_trip_cases(&mut rng);
    for param in PARAMS {
        for &q in &cases {
            let (a, b) = (param.decompose(q), param.decompose(-q));
            let d = limb_direction(q);
            // Away from the singularities the parameters agree; near them only the orientation
            // they compose to is defined, and that is checked by the round trip.
            if param.singularity_distance(d) > 1e-6 {
                // α is an angle (±π are one); sx is not.
                let first = if param == Parametrization::EulerXy {
                    wrap_angle(a.swing[0] - b.swing[0])
                } else {
                    a.swing[0] - b.swing[0]
                };
                assert_close!(first, 0.0, 1e-12, "{param:?} {q:?}");
                assert_close!(a.swing[1], b.swing[1], 1e-12, "{param:?} {q:?}");
                assert_close!(wrap_angle(a.twist - b.twist), 0.0, 1e-12, "{param:?} {q:?}");
            }
        }
    }
}

#[test]
fn swing_direction_and_swing_from_direction_invert_each_other() {
    let mut rng = Rng::new(5);
    for param in PARAMS {
        for _ in 0..5000 {
            let q = rng.quat();
            let st = param.decompose(q);
            let d = limb_direction(q);
            assert!(param.swing_direction(st.swing).distance(d) < 1e-12);
            let back = param.swing_from_direction(d);
            let recomposed = param.compose(SwingTwist { swing: back, twist: st.twist });
            assert!(orientation_angle(recomposed, q) < 1e-9, "{param:?}: {q:?} vs {recomposed:?}");
        }
        // Directions on the diagonals |x| = |y| and |y| = |z|, in every octant, where a sum of
        // squares taken for a difference would vanish.
        for (a, b) in [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)] {
            for c in [-0.9f64, -0.5, 0.5, 0.9] {
                let s = (1.0 - c * c).sqrt() / std::f64::consts::SQRT_2;
                for d in [DVec3::new(a * s, b * s, c), DVec3::new(c, a * s, b * s)] {
                    let back = param.swing_direction(param.swing_from_direction(d));
                    assert!(back.distance(d) < 1e-12, "{param:?}: {d:?} comes back as {back:?}");
                }
            }
        }
    }
}

#[test]
fn twist_is_rotation_about_the_local_limb_axis() {
    for param in PARAMS {
        let base = param.compose(SwingTwist { swing: [0.3, -0.4], twist: 0.0 });
        for tau in [-3.0, -1.0, 0.0, 0.5, PI] {
            let q = base * DQuat::from_rotation_z(tau);
            let st = param.decompose(q);
            assert_close!(wrap_angle(st.twist - tau), 0.0, 1e-12);
            assert!(limb_direction(q).distance(limb_direction(base)) < 1e-12);
        }
    }
}

#[test]
fn singularity_distance_is_the_angle_to_the_singular_directions() {
    let mut rng = Rng::new(6);
    for _ in 0..2000 {
        let d = rng.direction();
        assert_close!(Parametrization::AxisAngle.singularity_distance(d), d.angle_between(DVec3::NEG_Z), 1e-7);
        let to_x = d.angle_between(DVec3::X).min(d.angle_between(DVec3::NEG_X));
        assert_close!(Parametrization::EulerXy.singularity_distance(d), to_x, 1e-7);
    }
    let q = DQuat::from_rotation_y(PI - 1e-9);
    assert_close!(Parametrization::AxisAngle.singularity_distance(limb_direction(q)), 1e-9, 1e-15);
}
