//! Hand-computed orientations on each side of each boundary, margins, areas and statuses.

mod common;

use common::{joint, rot};
use glam::DVec3;
use std::f64::consts::{FRAC_PI_2, PI};
use swingtwist::limits::{Ellipse, SwingLimit, SwingShape, TwistLimit};
use swingtwist::{Joint, Parametrization, Status};

const DEG: f64 = PI / 180.0;

fn swing_only(parametrization: &str, swing: &str) -> Joint {
    joint(&format!("name = \"t\"\nparametrization = \"{parametrization}\"\n[swing]\n{swing}\n"))
}

/// Classifies and checks status and swing margin (degrees).
fn expect_swing(j: &Joint, q: [f64; 4], status: Status, margin_deg: f64) {
    let c = j.classify(q);
    assert_eq!(c.status, status, "{q:?}: {c:?}");
    assert_close!(c.swing_margin, margin_deg * DEG, 1e-9, "swing margin of {q:?}");
}

#[test]
fn axis_angle_ellipse_on_both_sides_of_both_axes() {
    let j = swing_only("axis-angle", "shape = \"ellipse\"\nradii_deg = [80.0, 50.0]");
    for sign in [1.0, -1.0] {
        expect_swing(&j, rot(DVec3::X * sign, 79.0), Status::Valid, 1.0);
        expect_swing(&j, rot(DVec3::X * sign, 81.0), Status::SwingOut, -1.0);
        expect_swing(&j, rot(DVec3::Y * sign, 49.0), Status::Valid, 1.0);
        expect_swing(&j, rot(DVec3::Y * sign, 51.0), Status::SwingOut, -1.0);
    }
    // Twist does not move the limb, so it does not change the swing status.
    let q = (glam::DQuat::from_array(rot(DVec3::X, 79.0)) * glam::DQuat::from_rotation_z(2.0)).to_array();
    expect_swing(&j, q, Status::Valid, 1.0);
}

#[test]
fn circular_cone_margin_is_radius_minus_polar_angle_in_every_direction() {
    let j = swing_only("axis-angle", "shape = \"ellipse\"\nradii_deg = [40.0, 40.0]");
    let mut rng = common::Rng::new(11);
    for _ in 0..500 {
        let theta = rng.range(0.0, 90.0);
        let azimuth = rng.range(0.0, 360.0) * DEG;
        let axis = DVec3::new(azimuth.cos(), azimuth.sin(), 0.0);
        let c = j.classify(rot(axis, theta));
        assert_close!(c.swing_margin, (40.0 - theta) * DEG, 1e-10, "θ = {theta}°");
        assert_eq!(c.status == Status::Valid, theta <= 40.0);
    }
}

#[test]
fn euler_xy_ellipse_on_both_sides_of_both_axes() {
    let j = swing_only("euler-xy", "shape = \"ellipse\"\nradii_deg = [80.0, 50.0]");
    for sign in [1.0, -1.0] {
        expect_swing(&j, rot(DVec3::X * sign, 79.0), Status::Valid, 1.0);
        expect_swing(&j, rot(DVec3::X * sign, 81.0), Status::SwingOut, -1.0);
        expect_swing(&j, rot(DVec3::Y * sign, 49.0), Status::Valid, 1.0);
        expect_swing(&j, rot(DVec3::Y * sign, 51.0), Status::SwingOut, -1.0);
    }
}

#[test]
fn euler_xy_ellipse_past_ninety_degrees_reaches_the_singular_point() {
    // β radius 120°: the region contains d = ±x, which is then inside.
    let j = swing_only("euler-xy", "shape = \"ellipse\"\nradii_deg = [60.0, 120.0]");
    let c = j.classify(rot(DVec3::Y, 90.0));
    assert_eq!(c.status, Status::Valid);
    assert!(c.singular);
    assert!(c.swing_margin > 0.0);
}

#[test]
fn parameter_polygon_square_under_axis_angle() {
    let j = swing_only(
        "axis-angle",
        "shape = \"polygon\"\nvertices_deg = [[-30.0, -30.0], [30.0, -30.0], [30.0, 30.0], [-30.0, 30.0]]",
    );
    expect_swing(&j, rot(DVec3::X, 29.0), Status::Valid, 1.0);
    expect_swing(&j, rot(DVec3::X, 31.0), Status::SwingOut, -1.0);
    expect_swing(&j, rot(DVec3::NEG_Y, 29.5), Status::Valid, 0.5);
    expect_swing(&j, rot(DVec3::NEG_Y, 30.5), Status::SwingOut, -0.5);
}

#[test]
fn parameter_polygon_box_under_euler_xy() {
    // α in [−20°, 40°], β in [−10°, 30°]. At β = 0 the α direction is isometric, and a line
    // β = const is a small circle about x, so these margins are exact.
    let j = swing_only(
        "euler-xy",
        "shape = \"polygon\"\nvertices_deg = [[-20.0, -10.0], [40.0, -10.0], [40.0, 30.0], [-20.0, 30.0]]",
    );
    expect_swing(&j, rot(DVec3::X, 39.0), Status::Valid, 1.0);
    expect_swing(&j, rot(DVec3::X, 41.0), Status::SwingOut, -1.0);
    expect_swing(&j, rot(DVec3::Y, 29.0), Status::Valid, 1.0);
    expect_swing(&j, rot(DVec3::Y, 31.0), Status::SwingOut, -1.0);
    expect_swing(&j, rot(DVec3::Y, -9.0), Status::Valid, 1.0);
    expect_swing(&j, rot(DVec3::Y, -11.0), Status::SwingOut, -1.0);
}

#[test]
fn concave_parameter_polygon_excludes_its_notch() {
    // An L: the square [0, 40]² without [20, 40]²; the notch corner (20°, 20°) is reflex.
    let j = swing_only(
        "euler-xy",
        "shape = \"polygon\"\nvertices_deg = [[-1.0, -1.0], [40.0, -1.0], [40.0, 20.0], [20.0, 20.0], [20.0, 40.0], [-1.0, 40.0]]",
    );
    let at = |a: f64, b: f64| {
        let d = Parametrization::EulerXy.swing_direction([a * DEG, b * DEG]);
        glam::DQuat::from_rotation_arc(DVec3::Z, d).to_array()
    };
    assert_eq!(j.classify(at(30.0, 10.0)).status, Status::Valid);
    assert_eq!(j.classify(at(10.0, 30.0)).status, Status::Valid);
    assert_eq!(j.classify(at(30.0, 30.0)).status, Status::SwingOut);
    assert_eq!(j.classify(at(19.0, 19.0)).status, Status::Valid);
    assert_eq!(j.classify(at(21.0, 21.0)).status, Status::SwingOut);
}

#[test]
fn spherical_triangle_octant_and_its_complement() {
    let octant =
        swing_only("axis-angle", "shape = \"spherical-polygon\"\nvertices = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]");
    let d = DVec3::ONE.normalize();
    let q = glam::DQuat::from_rotation_arc(DVec3::Z, d).to_array();
    let to_edge = (1.0 / 3f64.sqrt()).asin();
    let c = octant.classify(q);
    assert_eq!(c.status, Status::Valid);
    assert_close!(c.swing_margin, to_edge, 1e-12);
    assert_close!(octant.swing_area(), FRAC_PI_2, 1e-12);

    let complement =
        swing_only("axis-angle", "shape = \"spherical-polygon\"\nvertices = [[0, 0, 1], [0, 1, 0], [1, 0, 0]]");
    let c = complement.classify(q);
    assert_eq!(c.status, Status::SwingOut);
    assert_close!(c.swing_margin, -to_edge, 1e-12);
    assert_close!(complement.swing_area(), 3.5 * PI, 1e-12);
    // Antipodal to the octant's centre: inside the complement, nearest to the three vertices,
    // at π − acos(1/√3) = π/2 + the centre's distance to the edges.
    let c = complement.classify(glam::DQuat::from_rotation_arc(DVec3::Z, -d).to_array());
    assert_eq!(c.status, Status::Valid);
    assert_close!(c.swing_margin, FRAC_PI_2 + to_edge, 1e-12);
}

#[test]
fn spherical_polygon_sides_of_edges_and_vertices() {
    // A square cap of polar radius 30° about +z, counter-clockwise seen from outside.
    let s = 30f64.to_radians().sin() / 2f64.sqrt();
    let c = 30f64.to_radians().cos();
    let j = swing_only(
        "axis-angle",
        &format!(
            "shape = \"spherical-polygon\"\nvertices = [[{s}, {s}, {c}], [{m}, {s}, {c}], [{m}, {m}, {c}], [{s}, {m}, {c}]]",
            m = -s
        ),
    );
    // Polar angle of an edge's midpoint (0, −s, c)/|…|, where the meridian meets the edge
    // at right angles.
    let edge = (s / c).atan();
    for axis in [DVec3::X, DVec3::Y, DVec3::NEG_X, DVec3::NEG_Y] {
        expect_swing(&j, rot(axis, edge.to_degrees() - 1.0), Status::Valid, 1.0);
        expect_swing(&j, rot(axis, edge.to_degrees() + 1.0), Status::SwingOut, -1.0);
    }
    // Beyond a corner along the diagonal: the nearest point is the vertex, 1° away.
    let diagonal = DVec3::new(1.0, -1.0, 0.0);
    expect_swing(&j, rot(diagonal, 31.0), Status::SwingOut, -1.0);
    assert_eq!(j.classify(rot(diagonal, 29.0)).status, Status::Valid);
}

#[test]
fn concave_spherical_polygon_reflex_vertex() {
    // An arrowhead about +z whose vertex at azimuth 180° is pulled in to 10° (reflex).
    let dir = |polar: f64, azimuth: f64| {
        let (p, a) = (polar.to_radians(), azimuth.to_radians());
        format!("[{}, {}, {}]", p.sin() * a.cos(), p.sin() * a.sin(), p.cos())
    };
    let vertices = [dir(40.0, 0.0), dir(40.0, 90.0), dir(10.0, 180.0), dir(40.0, 270.0)].join(", ");
    let j = swing_only("axis-angle", &format!("shape = \"spherical-polygon\"\nvertices = [{vertices}]"));
    // Along azimuth 180°: inside before the reflex vertex, outside past it, with margin the
    // distance to the vertex.
    let toward = DVec3::new(0.0, -1.0, 0.0); // rotation about −y tilts +z towards −x
    let c = j.classify(rot(toward, 9.0));
    assert_eq!(c.status, Status::Valid);
    assert!(c.swing_margin > 0.0 && c.swing_margin < 1.0 * DEG, "{c:?}");
    expect_swing(&j, rot(toward, 12.0), Status::SwingOut, -2.0);
    expect_swing(&j, rot(toward, 20.0), Status::SwingOut, -10.0);
}

#[test]
fn constant_twist_range_both_bounds_and_the_wrap() {
    let j = joint("name = \"t\"\nparametrization = \"axis-angle\"\n[twist]\nmin_deg = -50.0\nmax_deg = 55.0\n");
    let twist = |deg: f64| rot(DVec3::Z, deg);
    let expect = |q, status, margin_deg: f64| {
        let c = j.classify(q);
        assert_eq!(c.status, status, "{c:?}");
        assert_close!(c.twist_margin, margin_deg * DEG, 1e-12);
        assert_eq!(c.swing_margin, f64::INFINITY);
    };
    expect(twist(54.0), Status::Valid, 1.0);
    expect(twist(56.0), Status::TwistOut, -1.0);
    expect(twist(-49.0), Status::Valid, 1.0);
    expect(twist(-51.0), Status::TwistOut, -1.0);
    expect(twist(170.0), Status::TwistOut, -115.0); // nearer to 55° than to −50° (140° round)
    expect(twist(-160.0), Status::TwistOut, -110.0);
}

#[test]
fn twist_range_reaching_180_wraps() {
    let j = joint("name = \"t\"\nparametrization = \"axis-angle\"\n[twist]\nmin_deg = -180.0\nmax_deg = 0.0\n");
    assert_eq!(j.classify(rot(DVec3::Z, 180.0)).status, Status::Valid);
    let c = j.classify(rot(DVec3::Z, 179.0));
    assert_eq!(c.status, Status::TwistOut);
    assert_close!(c.twist_margin, -DEG, 1e-12);
    let full = joint("name = \"t\"\nparametrization = \"axis-angle\"\n[twist]\nmin_deg = -180.0\nmax_deg = 180.0\n");
    assert_eq!(full.classify(rot(DVec3::Z, 179.0)).twist_margin, f64::INFINITY);
}

#[test]
fn varying_twist_takes_sample_values_and_interpolates_between() {
    let j = joint(
        "name = \"t\"\nparametrization = \"axis-angle\"\n\
         [[twist.samples]]\nswing_deg = [0.0, 30.0]\nmin_deg = -20.0\nmax_deg = 20.0\n\
         [[twist.samples]]\ndirection = [0.0, 0.0, -1.0]\nmin_deg = -60.0\nmax_deg = 100.0\n",
    );
    let TwistLimit::Varying(v) = &j.twist else { panic!("varying expected") };
    let at_sample = Parametrization::AxisAngle.swing_direction([0.0, 30.0 * DEG]);
    let r = v.range_at(at_sample);
    assert_close!(r.min, -20.0 * DEG, 1e-15);
    assert_close!(r.max, 20.0 * DEG, 1e-15);
    // Midway along the great circle between the two samples: equal weights.
    let mid = (at_sample + DVec3::NEG_Z).normalize();
    let r = v.range_at(mid);
    assert_close!(r.min, -40.0 * DEG, 1e-12);
    assert_close!(r.max, 60.0 * DEG, 1e-12);
    // Continuity: close to a sample, close to its values.
    let near = (at_sample + DVec3::X * 1e-6).normalize();
    assert_close!(v.range_at(near).max, 20.0 * DEG, 1e-9);
    // Classification uses the range at the limb direction.
    let q = (glam::DQuat::from_rotation_arc(DVec3::Z, at_sample) * glam::DQuat::from_rotation_z(25.0 * DEG)).to_array();
    let c = j.classify(q);
    assert_eq!(c.status, Status::TwistOut);
    assert_close!(c.twist_margin, -5.0 * DEG, 1e-9);
}

#[test]
fn both_out_invalid_input_and_scale() {
    let j = common::preset("paper-shoulder");
    let q = (glam::DQuat::from_array(rot(DVec3::X, 100.0)) * glam::DQuat::from_rotation_z(1.5)).to_array();
    assert_eq!(j.classify(q).status, Status::BothOut);
    for bad in [[0.0; 4], [f64::NAN, 0.0, 0.0, 1.0], [0.0, f64::INFINITY, 0.0, 1.0], [0.0, 0.0, f64::NEG_INFINITY, 0.0]]
    {
        let c = j.classify(bad);
        assert_eq!(c.status, Status::InvalidInput, "{bad:?}");
        assert!(c.swing_margin.is_nan() && c.twist_margin.is_nan());
        assert!(j.clamp(bad).iter().all(|v| v.is_nan()));
    }
    let unit = rot(DVec3::new(1.0, 2.0, 0.5), 40.0);
    let reference = j.classify(unit);
    for scale in [1e-300, 1e-30, 1e-3, 7.0, 1e30, 1e300, f64::MIN_POSITIVE / 64.0] {
        let c = j.classify(unit.map(|v| v * scale));
        assert_eq!(c.status, reference.status);
        assert_close!(c.swing_margin, reference.swing_margin, 1e-12, "scale {scale:e}");
        assert_close!(c.twist_margin, reference.twist_margin, 1e-12, "scale {scale:e}");
    }
}

#[test]
fn singular_flag_within_the_band() {
    let aa = swing_only("axis-angle", "shape = \"ellipse\"\nradii_deg = [80.0, 50.0]");
    assert!(aa.classify(rot(DVec3::X, 180.0)).singular);
    assert!(aa.classify(rot(DVec3::X, 180.0 - 5e-7f64.to_degrees())).singular);
    assert!(!aa.classify(rot(DVec3::X, 180.0 - 2e-6f64.to_degrees())).singular);
    assert!(!aa.classify(rot(DVec3::Y, 90.0)).singular);
    let eu = swing_only("euler-xy", "shape = \"ellipse\"\nradii_deg = [80.0, 50.0]");
    assert!(eu.classify(rot(DVec3::Y, 90.0)).singular);
    assert!(eu.classify(rot(DVec3::Y, -90.0)).singular);
    assert!(!eu.classify(rot(DVec3::Y, 90.0 - 2e-6f64.to_degrees())).singular);
    assert!(!eu.classify(rot(DVec3::X, 180.0)).singular);
}

#[test]
fn q_and_minus_q_classify_the_same() {
    let mut rng = common::Rng::new(12);
    for name in swingtwist::presets::names() {
        let j = common::preset(name);
        for _ in 0..300 {
            let q = rng.quat();
            let (a, b) = (j.classify(q.to_array()), j.classify((-q).to_array()));
            assert_eq!(a.status, b.status);
            assert_eq!(a.singular, b.singular);
            assert_close!(a.swing_margin, b.swing_margin, 1e-12, "{name} {q:?}");
            assert_close!(a.twist_margin, b.twist_margin, 1e-12, "{name} {q:?}");
        }
    }
}

#[test]
fn swing_areas_match_closed_forms() {
    let cone = Ellipse::new([0.7, 0.7]).unwrap();
    assert_close!(cone.area(Parametrization::AxisAngle), 2.0 * PI * (1.0 - 0.7f64.cos()), 1e-9);
    // Axis-angle ellipse: A = ∫ (1 − cos r(φ)) dφ, by the trapezoid rule (spectral here).
    let (r1, r2) = (80.0 * DEG, 50.0 * DEG);
    let n = 100_000;
    let closed: f64 = (0..n)
        .map(|i| {
            let phi = std::f64::consts::TAU * i as f64 / n as f64;
            let r = (phi.cos().powi(2) / (r1 * r1) + phi.sin().powi(2) / (r2 * r2)).powf(-0.5);
            1.0 - r.cos()
        })
        .sum::<f64>()
        * std::f64::consts::TAU
        / n as f64;
    assert_close!(Ellipse::new([r1, r2]).unwrap().area(Parametrization::AxisAngle), closed, 1e-8);
    // Euler-xy box: (α1 − α0)(sin β1 − sin β0).
    let j = swing_only(
        "euler-xy",
        "shape = \"polygon\"\nvertices_deg = [[-20.0, -10.0], [40.0, -10.0], [40.0, 30.0], [-20.0, 30.0]]",
    );
    assert_close!(j.swing_area(), 60.0 * DEG * ((30.0 * DEG).sin() + (10.0 * DEG).sin()), 1e-8);
    assert_eq!(SwingLimit::Unlimited.area(Parametrization::AxisAngle), 4.0 * PI);
}

#[test]
fn status_names_are_the_reports_names() {
    let names: Vec<&str> = Status::ALL.iter().map(|s| s.name()).collect();
    assert_eq!(names, ["valid", "swing_out", "twist_out", "both_out", "invalid"]);
}

#[test]
fn classify_all_and_clamp_all_are_the_rows_one_by_one() {
    let j = common::preset("paper-shoulder");
    let qs: Vec<[f64; 4]> = (0..1000).map(|i| common::haar(5, i).to_array()).collect();
    let (classified, clamped) = (j.classify_all(&qs), j.clamp_all(&qs));
    assert_eq!((classified.len(), clamped.len()), (qs.len(), qs.len()));
    for ((q, c), clamp) in qs.iter().zip(&classified).zip(&clamped) {
        assert_eq!(*c, j.classify(*q), "{q:?}");
        assert_eq!(clamp.map(f64::to_bits), j.clamp(*q).map(f64::to_bits), "{q:?}");
    }
}

#[test]
fn points_within_the_boundary_tolerance_of_a_polygon_edge_count_as_on_it() {
    use swingtwist::limits::BOUNDARY_TOLERANCE;
    for spec in ["paper-hip", "concave"] {
        let j = if spec == "paper-hip" {
            common::preset("paper-hip")
        } else {
            joint(
                "name = \"c\"\nparametrization = \"axis-angle\"\n[swing]\nshape = \"polygon\"\nvertices_deg = [[40, 0], [10, 10], [0, 40], [-10, 10], [-40, 0], [-10, -10], [0, -40], [10, -10]]",
            )
        };
        let SwingLimit::Polygon(p) = &j.swing else { unreachable!() };
        let v: Vec<glam::DVec2> = p.vertices().map(glam::DVec2::from_array).collect();
        for (i, &a) in v.iter().enumerate() {
            let b = v[(i + 1) % v.len()];
            let normal = (b - a).perp().normalize();
            for t in [0.25, 0.5, 0.75] {
                let on = a + (b - a) * t;
                let outward = if p.contains(Parametrization::AxisAngle, (on + normal * 1e-6).to_array(), glam::DVec3::Z)
                {
                    -normal
                } else {
                    normal
                };
                let at = |d: f64| p.contains(Parametrization::AxisAngle, (on + outward * d).to_array(), glam::DVec3::Z);
                assert!(at(0.5 * BOUNDARY_TOLERANCE), "{spec}, edge {i} at {t}: just outside, within the tolerance");
                assert!(!at(10.0 * BOUNDARY_TOLERANCE), "{spec}, edge {i} at {t}: beyond the tolerance");
                assert!(at(-1e-9), "{spec}, edge {i} at {t}: inside");
            }
        }
    }
}

#[test]
fn polygon_boundary_points_are_corners_at_vertices_and_curves_between() {
    use swingtwist::limits::{Aim, Place};
    let mut checked = [0, 0];
    for j in [
        common::preset("paper-hip"),
        joint(
            "name = \"c\"\nparametrization = \"axis-angle\"\n[swing]\nshape = \"polygon\"\nvertices_deg = [[40, 0], [10, 10], [0, 40], [-10, 10], [-40, 0], [-10, -10], [0, -40], [10, -10]]",
        ),
    ] {
        let SwingLimit::Polygon(p) = &j.swing else { unreachable!() };
        let param = j.parametrization;
        let v: Vec<glam::DVec2> = p.vertices().map(glam::DVec2::from_array).collect();
        for (i, &a) in v.iter().enumerate() {
            let b = v[(i + 1) % v.len()];
            let normal = (b - a).perp().normalize();
            let mid = 0.5 * (a + b);
            let outward = if p.contains(Parametrization::AxisAngle, (mid + normal * 1e-6).to_array(), glam::DVec3::Z) {
                -normal
            } else {
                normal
            };
            // Just outside an edge's middle: the nearest point is inside that edge.
            let d = param.swing_direction((mid + outward * 1e-3).to_array());
            let hit = p.nearest(param, param.swing_from_direction(d), d, None, Aim::Point).0;
            assert!(
                matches!(hit.place, Place::Curve { piece, t } if piece == i && t > 0.0 && t < 1.0),
                "{}: edge {i}: {:?}",
                j.name,
                hit.place
            );
            checked[0] += 1;
            // Beyond a vertex, along the edge it ends: where the vertex is the nearest point,
            // it is a corner.
            let d = param.swing_direction((b + (b - a).normalize() * 2e-2).to_array());
            let hit = p.nearest(param, param.swing_from_direction(d), d, None, Aim::Point).0;
            if hit.point.distance(param.swing_direction(b.to_array())) < 1e-9 {
                assert!(
                    matches!(hit.place, Place::Corner { .. }),
                    "{}: vertex {}: {:?}",
                    j.name,
                    (i + 1) % v.len(),
                    hit.place
                );
                checked[1] += 1;
            }
        }
    }
    assert!(checked[0] >= 14 && checked[1] >= 4, "edges and corners checked: {checked:?}");
}

#[test]
fn slerp_runs_along_the_great_arc() {
    use swingtwist::limits::outline::slerp;
    use swingtwist::swing_twist::great_circle_angle;
    let mut rng = common::Rng::new(3);
    for _ in 0..200 {
        let (a, b) = (rng.direction(), rng.direction());
        let angle = great_circle_angle(a, b);
        for t in [0.0, 0.1, 0.5, 0.9, 1.0] {
            let p = slerp(a, b, t);
            assert_close!(great_circle_angle(a, p), t * angle, 1e-9);
            assert_close!(great_circle_angle(p, b), (1.0 - t) * angle, 1e-9);
        }
    }
}
