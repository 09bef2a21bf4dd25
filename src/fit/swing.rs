//! Swing regions that hold given points: the smallest-area axis-aligned ellipse about the
//! origin of the parameter plane, and radial hulls (star-shaped polygons of K vertices about a
//! centre) in the parameter plane or on the sphere.

use glam::{DVec2, DVec3};
use std::f64::consts::{PI, TAU};

/// Relative room added around the points, so that rounding in the joint file's degrees leaves
/// every point inside.
pub const ROOM: f64 = 1e-9;

/// Radii (a, b) of the smallest-area ellipse x²/a² + y²/b² ≤ 1 holding `points`: for an
/// aspect k = b/a the least a is max √(x² + y²/k²), so the area is π·max(k x² + y²/k), a
/// convex function of k minimized by golden-section search over log k. Radii are kept at least
/// `least` (points all on an axis would give a flat ellipse).
pub fn ellipse(points: &[DVec2], least: f64) -> [f64; 2] {
    let area = |k: f64| points.iter().map(|p| k * p.x * p.x + p.y * p.y / k).fold(0.0, f64::max);
    let (mut lo, mut hi) = ((1e-4f64).ln(), (1e4f64).ln());
    let golden = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..200 {
        let (a, b) = (hi - golden * (hi - lo), lo + golden * (hi - lo));
        if area(a.exp()) <= area(b.exp()) {
            hi = b;
        } else {
            lo = a;
        }
    }
    let k = (0.5 * (lo + hi)).exp();
    let a = points.iter().map(|p| (p.x * p.x + p.y * p.y / (k * k)).sqrt()).fold(0.0, f64::max);
    [a.max(least) * (1.0 + ROOM), (k * a).max(least) * (1.0 + ROOM)]
}

/// A radial hull: `sectors` equal sectors about the origin, a vertex in each at its middle
/// angle, as far out as the farthest point in the sector (sectors with none take the radius
/// interpolated between the nearest that have one), then every radius scaled by the least
/// factor that puts each point inside the polygon. Vertices counter-clockwise, as (angle,
/// radius).
pub fn radial_hull(points: &[DVec2], sectors: usize, least: f64) -> Vec<(f64, f64)> {
    let width = TAU / sectors as f64;
    let sector = |p: DVec2| ((p.y.atan2(p.x).rem_euclid(TAU) / width) as usize).min(sectors - 1);
    let mut far = vec![f64::NAN; sectors];
    for p in points {
        let k = sector(*p);
        far[k] = if far[k].is_nan() { p.length() } else { far[k].max(p.length()) };
    }
    let filled: Vec<usize> = (0..sectors).filter(|&k| !far[k].is_nan()).collect();
    let radii: Vec<f64> = (0..sectors)
        .map(|k| {
            if !far[k].is_nan() {
                return far[k].max(least);
            }
            // The nearest filled sectors before and after, around the circle.
            let before = filled.iter().copied().rfind(|&f| f < k).unwrap_or(*filled.last().unwrap());
            let after = filled.iter().copied().find(|&f| f > k).unwrap_or(filled[0]);
            let (db, da) = ((k + sectors - before) % sectors, (after + sectors - k) % sectors);
            let t = db as f64 / (db + da) as f64;
            (far[before] * (1.0 - t) + far[after] * t).max(least)
        })
        .collect();
    let mut hull: Vec<(f64, f64)> = (0..sectors).map(|k| ((k as f64 + 0.5) * width, radii[k])).collect();
    let scale = points.iter().map(|p| p.length() / hull_radius(&hull, p.y.atan2(p.x))).fold(1.0, f64::max);
    for v in &mut hull {
        v.1 *= scale * (1.0 + ROOM);
    }
    hull
}

/// The radius at `angle` of a radial hull's boundary (its edges straight lines).
pub fn hull_radius(hull: &[(f64, f64)], angle: f64) -> f64 {
    let n = hull.len();
    let width = TAU / n as f64;
    // The edge from vertex k (at (k + 0.5)·width) to vertex k + 1 spans the angle.
    let t = (angle - 0.5 * width).rem_euclid(TAU);
    let k = ((t / width) as usize).min(n - 1);
    let at = |(a, r): (f64, f64)| DVec2::from_angle(a) * r;
    let (p, q) = (at(hull[k]), at(hull[(k + 1) % n]));
    // The ray r·u meets p + s(q − p): r = (p × (q − p)) / (u × (q − p)).
    let u = DVec2::from_angle(angle);
    let edge = q - p;
    p.perp_dot(edge) / u.perp_dot(edge)
}

/// A tangent frame at the unit direction `c`: e1 ⊥ c and e2 = c × e1.
pub fn tangent_frame(c: DVec3) -> (DVec3, DVec3) {
    let helper = if c.x.abs() < 0.9 { DVec3::X } else { DVec3::Y };
    let e1 = (helper - c * helper.dot(c)).normalize();
    (e1, c.cross(e1))
}

/// Directions on the sphere in the azimuthal equidistant map about `c`: the angle from `c`
/// as the radius.
pub fn azimuthal(c: DVec3, frame: (DVec3, DVec3), d: DVec3) -> DVec2 {
    let r = c.angle_between(d);
    let a = d.dot(frame.1).atan2(d.dot(frame.0));
    DVec2::from_angle(a) * r
}

/// The direction at (angle, radius) of the azimuthal equidistant map about `c`.
pub fn from_azimuthal(c: DVec3, frame: (DVec3, DVec3), (angle, radius): (f64, f64)) -> DVec3 {
    let toward = frame.0 * angle.cos() + frame.1 * angle.sin();
    (c * radius.cos() + toward * radius.sin()).normalize()
}

/// Whether a radius of the azimuthal map about a centre stays clear of the antipode.
pub fn below_antipode(radius: f64) -> bool {
    radius < PI - 1e-3
}
