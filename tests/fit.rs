//! `fit`: fitted limits hold their inputs (all, or the coverage's share), the ellipse is the
//! smallest of its form, and the joint files written are accepted by `check`.

mod common;

use common::cli::{p, run_err, run_ok, s, tmp};
use glam::{DQuat, DVec3};
use swingtwist::fit::{FitOptions, FitShape, FitTwist, fit};
use swingtwist::{Joint, Parametrization, Status};

fn options(shape: FitShape, parametrization: Parametrization, twist: FitTwist, coverage: f64) -> FitOptions {
    FitOptions { name: "fitted".into(), shape, parametrization, coverage, twist, max_vertices: 12 }
}

/// Orientations a limb might take: directions in a lopsided cap about +z, twists that drift
/// with the direction.
fn motion(n: usize, seed: u64) -> Vec<[f64; 4]> {
    let mut rng = common::Rng::new(seed);
    (0..n)
        .map(|_| {
            let (a, r) = (rng.uniform() * std::f64::consts::TAU, rng.uniform().sqrt() * 1.1);
            let axis = DVec3::new(a.cos() * (1.0 + 0.5 * a.sin()), a.sin(), 0.0).normalize();
            let twist = 0.4 * a.cos() + 0.3 * (rng.uniform() - 0.5);
            (DQuat::from_axis_angle(axis, r * (0.6 + 0.4 * a.cos().abs())) * DQuat::from_rotation_z(twist)).to_array()
        })
        .collect()
}

#[test]
fn every_fit_holds_its_inputs_and_the_coverage_its_share() {
    let qs = motion(3000, 5);
    for shape in [FitShape::Ellipse, FitShape::Polygon, FitShape::SphericalPolygon] {
        for param in [Parametrization::AxisAngle, Parametrization::EulerXy] {
            for twist in [FitTwist::Constant, FitTwist::Varying] {
                let all = fit(&qs, &options(shape, param, twist, 1.0)).unwrap();
                let what = format!("{shape:?} {param:?} {twist:?}");
                assert_eq!((all.kept, all.held), (qs.len(), qs.len()), "{what}");
                let again = Joint::from_toml(&all.toml, "fitted").unwrap();
                assert!(qs.iter().all(|q| again.status_only(*q) == Status::Valid), "{what}: the file read back");
                assert_eq!(again.parametrization, param);
                let part = fit(&qs, &options(shape, param, twist, 0.9)).unwrap();
                assert_eq!(part.kept, 2700, "{what}");
                assert!(part.held >= part.kept && part.held < qs.len(), "{what}: {} held", part.held);
                assert!(
                    part.joint.swing_area() <= all.joint.swing_area() * (1.0 + 1e-9),
                    "{what}: dropping outliers grew the region"
                );
            }
        }
    }
}

#[test]
fn the_ellipse_is_the_smallest_that_holds_the_points() {
    // Points inside the ellipse of radii 50° × 20°, with its four extremes among them.
    let (a, b) = (50f64.to_radians(), 20f64.to_radians());
    let mut rng = common::Rng::new(3);
    let mut swings = vec![[a, 0.0], [-a, 0.0], [0.0, b], [0.0, -b]];
    for _ in 0..500 {
        let (t, r) = (rng.uniform() * std::f64::consts::TAU, rng.uniform().sqrt());
        swings.push([a * r * t.cos(), b * r * t.sin()]);
    }
    let qs: Vec<[f64; 4]> = swings.iter().map(|s| Parametrization::AxisAngle.swing_quat(*s).to_array()).collect();
    let fitted = fit(&qs, &options(FitShape::Ellipse, Parametrization::AxisAngle, FitTwist::Constant, 1.0)).unwrap();
    let swingtwist::limits::SwingLimit::Ellipse(e) = &fitted.joint.swing else { panic!("an ellipse") };
    let [fa, fb] = e.radii();
    assert_close!(fa, a, 1e-6 * a);
    assert_close!(fb, b, 1e-6 * b);
}

#[test]
fn the_command_writes_a_joint_file_that_check_accepts_and_refuses_bad_requests() {
    let dir = tmp();
    let input = p(&dir, "q.npy");
    common::cli::write_npy(&input, &motion(800, 9), swingtwist::io::npy::Dtype::F64);
    let out = p(&dir, "fitted.toml");
    let summary =
        run_ok(&["fit", "--input", s(&input), "--shape", "spherical-polygon", "--coverage", "0.95", "-o", s(&out)]);
    assert_eq!(summary["kept"], 760);
    assert!(summary["held_share"].as_f64().unwrap() >= 0.95);
    assert!(summary["method"].as_str().unwrap().contains("radial hull of 16 sectors"));
    let fraction = summary["volume_fraction"].as_f64().unwrap();
    let joint = Joint::load(s(&out)).unwrap();
    assert_close!(fraction, swingtwist::fit::exact_volume_fraction(&joint).unwrap(), 1e-15);
    let checked = run_ok(&["check", s(&out), "--json"]);
    assert_eq!(checked["warnings"].as_array().unwrap().len(), 0, "{checked}");
    for (args, message) in [
        (vec!["--shape", "ellipse", "--coverage", "0"], "coverage 0 is outside (0, 1]"),
        (vec!["--shape", "polygon", "--max-vertices", "2"], "at least 3 vertices"),
    ] {
        let bad = p(&dir, "bad.toml");
        let mut all = vec!["fit", "--input", s(&input), "-o", s(&bad)];
        all.extend(args);
        let err = run_err(&all);
        assert!(err.contains(message), "{err}");
        assert!(!bad.exists());
    }
}
