//! The spherical polygon's nearest feature (one arctangent, features compared by sine and
//! cosine) against every feature measured on its own with libm's atan2, and its side against
//! the polygon's winding number about the query: on Haar-random directions and the hard ones
//! (at and 1e-7 beside each vertex, either side of each edge's midpoint, near the poles of each
//! edge's great circle, the axes, the vertices' antipodes), for a convex polygon, a concave
//! star and a region larger than a hemisphere.

mod common;

use common::{Rng, joint};
use glam::DVec3;
use swingtwist::Parametrization;
use swingtwist::limits::{Aim, Place, SwingLimit, SwingShape};

fn polygon(name: &str, vertices: &[DVec3]) -> swingtwist::Joint {
    let list: Vec<String> = vertices.iter().map(|v| format!("[{}, {}, {}]", v.x, v.y, v.z)).collect();
    joint(&format!(
        "name = \"{name}\"\nparametrization = \"axis-angle\"\n[swing]\nshape = \"spherical-polygon\"\nvertices = [{}]",
        list.join(", ")
    ))
}

/// A ring of `n` vertices about +z, at polar angles alternating between `polar` degrees.
fn ring(n: usize, polar: [f64; 2]) -> Vec<DVec3> {
    (0..n)
        .map(|i| {
            let p = polar[i % 2].to_radians();
            let a = std::f64::consts::TAU * i as f64 / n as f64;
            DVec3::new(p.sin() * a.cos(), p.sin() * a.sin(), p.cos())
        })
        .collect()
}

/// The distance to the boundary, each edge and vertex measured with libm.
fn brute_distance(vertices: &[DVec3], d: DVec3) -> f64 {
    let n = vertices.len();
    let angle = |a: DVec3, b: DVec3| a.cross(b).length().atan2(a.dot(b));
    (0..n)
        .map(|i| {
            let (a, b) = (vertices[i], vertices[(i + 1) % n]);
            let normal = a.cross(b).normalize();
            let foot = (d - normal * normal.dot(d)).normalize_or_zero();
            let on_arc = foot != DVec3::ZERO && a.cross(foot).dot(normal) >= 0.0 && foot.cross(b).dot(normal) >= 0.0;
            if on_arc {
                normal.dot(d).abs().atan2((d - normal * normal.dot(d)).length())
            } else {
                angle(d, a).min(angle(d, b))
            }
        })
        .fold(f64::INFINITY, f64::min)
}

/// The polygon's winding number about the axis through `d`: +1 where `d` is inside and its
/// antipode outside, −1 for the reverse, 0 where both lie on the same side.
fn winding(vertices: &[DVec3], d: DVec3) -> i32 {
    let n = vertices.len();
    let total: f64 = (0..n)
        .map(|i| {
            let (a, b) = (vertices[i], vertices[(i + 1) % n]);
            let (pa, pb) = (a - d * d.dot(a), b - d * d.dot(b));
            d.dot(pa.cross(pb)).atan2(pa.dot(pb))
        })
        .sum();
    (total / std::f64::consts::TAU).round() as i32
}

fn directions(vertices: &[DVec3], rng: &mut Rng) -> Vec<DVec3> {
    let n = vertices.len();
    let mut out: Vec<DVec3> = (0..200_000).map(|_| rng.direction()).collect();
    out.extend([DVec3::X, DVec3::Y, DVec3::Z, DVec3::NEG_X, DVec3::NEG_Y, DVec3::NEG_Z]);
    for i in 0..n {
        let (a, b) = (vertices[i], vertices[(i + 1) % n]);
        let normal = a.cross(b).normalize();
        let middle = (a + b).normalize();
        out.extend([a, -a, middle, (middle + normal * 1e-7).normalize(), (middle - normal * 1e-7).normalize()]);
        for _ in 0..20 {
            out.push((a + rng.direction() * 1e-7).normalize());
        }
        // Near the poles of the edge's great circle, where every point of it is about π/2
        // away and the foot is short: the foot must still be found on the edge.
        for pole in [normal, -normal] {
            for tilt in [1e-3, 1e-4, 1e-6, 1e-8] {
                for _ in 0..8 {
                    out.push((pole + rng.direction().cross(pole).normalize() * tilt).normalize());
                }
            }
        }
    }
    out
}

#[test]
fn nearest_feature_matches_every_feature_measured() {
    let mut rng = Rng::new(0x5e11);
    let large: Vec<DVec3> = ring(6, [110.0, 100.0]);
    for (name, vertices) in [
        ("convex octagon", ring(8, [50.0, 50.0])),
        ("concave star", ring(16, [60.0, 20.0])),
        ("past a hemisphere", large),
    ] {
        let j = polygon(name, &vertices);
        let SwingLimit::SphericalPolygon(p) = &j.swing else { unreachable!() };
        let (mut worst, mut sided) = (0.0f64, 0);
        for d in directions(&vertices, &mut rng) {
            let (hit, inside) = p.nearest(Parametrization::AxisAngle, [0.0; 2], d, None, Aim::Point);
            let expected = brute_distance(&vertices, d);
            let error = (hit.distance - expected).abs();
            assert!(error < 1e-12, "{name}, d = {d}: distance {} vs every feature's {expected}", hit.distance);
            // The point is a boundary point at that distance.
            let to_point = d.cross(hit.point).length().atan2(d.dot(hit.point));
            assert!((to_point - hit.distance).abs() < 1e-12, "{name}, d = {d}: point {} at {to_point}", hit.point);
            let on_boundary = match hit.place {
                Place::Vertex(k) => hit.point.distance(vertices[k].normalize()) < 1e-15,
                Place::Edge(i) => p.edge_normals()[i].dot(hit.point).abs() < 1e-12,
                other => panic!("{name}: place {other:?}"),
            };
            assert!(on_boundary, "{name}, d = {d}: {hit:?} is not on the boundary");
            worst = worst.max(error);
            let w = winding(&vertices, d);
            if w != 0 && hit.distance > 1e-9 {
                assert_eq!(inside, w == 1, "{name}, d = {d}: inside {inside}, winding {w}");
                sided += 1;
            }
        }
        assert!(sided > 20_000, "{name}: only {sided} sides checked");
        println!("{name}: worst distance error {worst:.2e}, {sided} sides checked by the winding number");
    }
}
