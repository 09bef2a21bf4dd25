//! Clamp properties on random inputs: valid output, valid inputs unchanged, idempotence, and
//! no boundary point nearer than the clamped limb direction (dense boundary sampling).

mod common;

use common::{Rng, joint, preset};
use glam::{DQuat, DVec3};
use rayon::prelude::*;
use swingtwist::limits::SwingLimit;
use swingtwist::swing_twist::{great_circle_angle, limb_direction, normalize_quat, wrap_angle};
use swingtwist::{Joint, Status};

/// Boundary points per curve for the brute-force check: spacing about 3e-5 rad, so the sampled
/// minimum distance is within about 1e-10 of the true one.
const DENSE: usize = 200_000;

fn dense_boundary(j: &Joint) -> Vec<DVec3> {
    let param = j.parametrization;
    match &j.swing {
        SwingLimit::Unlimited => vec![],
        SwingLimit::Ellipse(e) => {
            let [r1, r2] = e.radii();
            (0..DENSE)
                .map(|i| {
                    let phi = std::f64::consts::TAU * i as f64 / DENSE as f64;
                    param.swing_direction([r1 * phi.cos(), r2 * phi.sin()])
                })
                .collect()
        }
        SwingLimit::Polygon(p) => {
            let v: Vec<[f64; 2]> = p.vertices().collect();
            let per_edge = DENSE / v.len();
            (0..v.len())
                .flat_map(|i| {
                    let (a, b) = (v[i], v[(i + 1) % v.len()]);
                    (0..per_edge).map(move |k| {
                        let t = k as f64 / per_edge as f64;
                        param.swing_direction([a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])])
                    })
                })
                .collect()
        }
        SwingLimit::SphericalPolygon(p) => {
            let v = p.vertices();
            let per_edge = DENSE / v.len();
            (0..v.len())
                .flat_map(|i| {
                    let (a, b) = (v[i], v[(i + 1) % v.len()]);
                    let angle = great_circle_angle(a, b);
                    let axis = a.cross(b).normalize();
                    (0..per_edge).map(move |k| DQuat::from_axis_angle(axis, angle * k as f64 / per_edge as f64) * a)
                })
                .collect()
        }
    }
}

fn joints() -> Vec<(String, Joint)> {
    let mut out: Vec<(String, Joint)> =
        swingtwist::presets::names().into_iter().map(|n| (n.to_string(), preset(n))).collect();
    let extra = [
        (
            "euler ellipse past 90°",
            "parametrization = \"euler-xy\"\n[swing]\nshape = \"ellipse\"\nradii_deg = [60.0, 120.0]\n[twist]\nmin_deg = -30.0\nmax_deg = 10.0",
        ),
        (
            "axis-angle L polygon",
            "parametrization = \"axis-angle\"\n[swing]\nshape = \"polygon\"\nvertices_deg = [[-10.0, -10.0], [60.0, -10.0], [60.0, 20.0], [20.0, 20.0], [20.0, 70.0], [-10.0, 70.0]]\n[twist]\nmin_deg = 0.0\nmax_deg = 90.0",
        ),
        (
            "large spherical polygon",
            "parametrization = \"euler-xy\"\n[swing]\nshape = \"spherical-polygon\"\nvertices = [[1, 0, 0.2], [0, 1, -0.5], [-1, 0, 0.1], [0, -1, -0.6], [0.2, -0.2, 0.3]]",
        ),
        ("twist only", "parametrization = \"axis-angle\"\n[twist]\nmin_deg = -10.0\nmax_deg = 170.0"),
    ];
    for (name, body) in extra {
        out.push((name.into(), joint(&format!("name = \"{name}\"\n{body}"))));
    }
    out
}

fn inputs(rng: &mut Rng, count: usize) -> Vec<[f64; 4]> {
    let mut qs: Vec<[f64; 4]> = (0..count).map(|_| rng.quat().to_array()).collect();
    // Some with non-unit scale and flipped sign.
    for q in qs.iter_mut().step_by(7) {
        *q = q.map(|c| -3.5 * c);
    }
    qs
}

#[test]
fn clamp_output_is_valid_nearest_and_idempotent() {
    let mut rng = Rng::new(21);
    for (name, j) in joints() {
        let boundary = dense_boundary(&j);
        let qs = inputs(&mut rng, 150);
        qs.par_iter().for_each(|&q| check_one(&name, &j, &boundary, q));
    }
}

/// Inputs valid in f64 only (limbs and twists on the boundary, to rounding), clamped to f32:
/// rounding may leave them outside, and the clamp moves them off the boundary until the f32
/// values classify valid (it once found no valid result for the shoulder's limb at 80° about x).
#[test]
fn f32_clamps_of_inputs_on_the_boundary_are_valid() {
    let shoulder = preset("paper-shoulder");
    let half = |deg: f64| 0.5 * deg.to_radians();
    let mut qs = vec![[half(80.0).sin(), 0.0, 0.0, half(80.0).cos()]];
    for k in 0..64 {
        // On the ellipse (80°, 50°) in the swing plane, at twist 0, and at each twist bound.
        let t = k as f64 * std::f64::consts::TAU / 64.0;
        let swing = [80f64.to_radians() * t.cos(), 50f64.to_radians() * t.sin()];
        for twist in [0.0, (-50f64).to_radians(), 55f64.to_radians()] {
            let st = swingtwist::SwingTwist { swing, twist };
            qs.push(shoulder.parametrization.compose(st).to_array());
        }
    }
    for q in qs {
        let swingtwist::Clamped { status, q: out, .. } = shoulder.clamp_f32(q, None);
        let out = out.map(f64::from);
        assert_eq!(shoulder.status_only(out), Status::Valid, "{q:?} ({status:?}) clamped to {out:?}");
        assert!(
            great_circle_angle(limb_direction(DQuat::from_array(q)), limb_direction(DQuat::from_array(out))) < 1e-5
        );
    }
}

/// `clamp_from`, the clamp alone (no margins: an allowed swing is not searched, a boundary
/// point's distance not measured), gives `classify_and_clamp`'s status, singular flag and
/// clamp to the bit, on random inputs and on the boundary (their clamps).
#[test]
fn clamp_alone_is_classify_and_clamp_to_the_bit() {
    let mut rng = Rng::new(22);
    for (name, j) in joints() {
        let mut qs = inputs(&mut rng, 400);
        let on_boundary: Vec<[f64; 4]> = qs.iter().map(|&q| j.clamp(q)).collect();
        qs.extend(on_boundary);
        qs.extend([[0.0; 4], [f64::NAN, 0.0, 0.0, 1.0]]);
        for q in qs {
            let (c, out) = j.classify_and_clamp(q);
            let swingtwist::Clamped { status, singular, q: alone } = j.clamp_from(q, None);
            assert_eq!((status, singular), (c.status, c.singular), "{name}: {q:?}");
            assert_eq!(
                alone.map(f64::to_bits),
                out.map(f64::to_bits),
                "{name}: {q:?} clamped alone to {alone:?}, with margins to {out:?}"
            );
        }
    }
}

fn check_one(name: &str, j: &Joint, boundary: &[DVec3], q: [f64; 4]) {
    let before = j.classify(q);
    let out = j.clamp(q);
    let after = j.classify(out);
    assert_eq!(after.status, Status::Valid, "{name}: clamp({q:?}) = {out:?} is {after:?}");
    assert_eq!(j.clamp(out), out, "{name}: clamp is not idempotent at {q:?}");
    if before.status == Status::Valid {
        assert_eq!(out, q, "{name}: a valid input changed");
        return;
    }
    let (qn, outn) = (normalize_quat(q).unwrap(), normalize_quat(out).unwrap());
    assert!(qn.dot(outn) >= 0.0, "{name}: the output left the input's hemisphere");
    let (d, d_out) = (limb_direction(qn), limb_direction(outn));
    let moved = great_circle_angle(d, d_out);
    if before.swing_margin >= 0.0 {
        assert!(moved < 1e-12, "{name}: swing inside but the limb moved by {moved:e}");
    } else {
        let nearest = boundary.iter().map(|&b| great_circle_angle(d, b)).fold(f64::INFINITY, f64::min);
        assert!(moved <= nearest + 1e-9, "{name}: {q:?} clamped {moved:e} away, boundary point {nearest:e} away");
        assert!(after.swing_margin.abs() < 1e-12, "{name}: clamped limb off the boundary by {:e}", after.swing_margin);
        assert_close!(moved, -before.swing_margin, 1e-12, "{name}: the limb moved by other than the margin");
    }
    // The twist relative to the new swing is kept, or set to the nearer bound.
    let param = j.parametrization;
    let (tau_in, tau_out) = (param.decompose(qn).twist, param.decompose(outn).twist);
    match j.twist.range_at(d_out) {
        None => assert_close!(wrap_angle(tau_out - tau_in), 0.0, 1e-9, "{name}: unlimited twist changed"),
        Some(r) if r.margin(tau_in) >= 0.0 => assert_close!(wrap_angle(tau_out - tau_in), 0.0, 1e-9, "{name}"),
        Some(r) => {
            let to_bound = |b: f64| wrap_angle(tau_in - b).abs();
            let bound = if to_bound(r.min) < to_bound(r.max) { r.min } else { r.max };
            assert_close!(
                wrap_angle(tau_out - bound),
                0.0,
                1e-9,
                "{name}: twist {tau_in} went to {tau_out}, not {bound}"
            );
        }
    }
}

#[test]
fn clamp_of_minus_q_is_the_same_orientation() {
    let mut rng = Rng::new(22);
    for (name, j) in joints() {
        for _ in 0..100 {
            let q = rng.quat();
            let (a, b) = (j.clamp(q.to_array()), j.clamp((-q).to_array()));
            let angle = swingtwist::swing_twist::orientation_angle(DQuat::from_array(a), DQuat::from_array(b));
            assert!(angle < 1e-12, "{name}: clamp(q) and clamp(−q) differ by {angle:e}");
        }
    }
}

#[test]
fn clamp_near_a_singularity_stays_valid() {
    // Limbs pointing backwards (d ≈ −z), where the axis-angle twist is undefined.
    let j = preset("paper-shoulder");
    let mut rng = Rng::new(23);
    for exp in 0..=12 {
        for _ in 0..20 {
            let tilt = DQuat::from_axis_angle(rng.direction().cross(DVec3::Z).normalize(), 10f64.powi(-exp));
            let q = DQuat::from_rotation_x(std::f64::consts::PI) * tilt * DQuat::from_rotation_z(rng.range(-3.0, 3.0));
            let out = j.clamp(q.to_array());
            assert_eq!(j.classify(out).status, Status::Valid, "{q:?} → {out:?}");
        }
    }
    let exact = j.clamp([1.0, 0.0, 0.0, 0.0]);
    assert_eq!(j.classify(exact).status, Status::Valid);
}
