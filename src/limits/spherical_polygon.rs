//! Korein's spherical polygon: great-arc edges, inside on the left, convex or concave.

use super::curve::{BoundaryPoint, Place};
use crate::swing_twist::great_circle_angle;
use crate::{Error, Result};
use glam::DVec3;
use std::f64::consts::{PI, TAU};

/// Consecutive vertices closer than this (radians) are "repeated"; closer than this to
/// antipodal, "antipodal".
const VERTEX_SEPARATION: f64 = 1e-9;

/// A spherical polygon over limb directions; the inside lies on the left when walking the
/// vertices in order (counter-clockwise seen from outside the sphere).
#[derive(Clone, Debug, PartialEq)]
pub struct SphericalPolygon {
    vertices: Vec<DVec3>,
    /// Unit normal of each edge's great circle, v_i × v_{i+1}: the left side is normal·x > 0.
    normals: Vec<DVec3>,
    /// Signed turning angle at each vertex, positive for a left (convex) turn.
    turning: Vec<f64>,
}

impl SphericalPolygon {
    /// A polygon from vertex directions (normalized here). Rejects fewer than three vertices,
    /// zero or non-finite vectors, repeated or antipodal consecutive vertices, edges that fold
    /// back, and self-intersection.
    pub fn new(vertices: &[[f64; 3]]) -> Result<Self> {
        let bad = |msg: String| Err(Error::InvalidLimits(msg));
        let n = vertices.len();
        if n < 3 {
            return bad(format!("a spherical polygon needs at least 3 vertices, got {n}"));
        }
        let mut unit = Vec::with_capacity(n);
        for (i, v) in vertices.iter().enumerate() {
            let v = DVec3::from_array(*v);
            let len = v.length();
            if !(len.is_finite() && len > 0.0) {
                return bad(format!("vertex {} is {v}, which has no direction", i + 1));
            }
            unit.push(v / len);
        }
        for i in 0..n {
            let j = (i + 1) % n;
            let angle = great_circle_angle(unit[i], unit[j]);
            if angle < VERTEX_SEPARATION {
                return bad(format!("vertices {} and {} are the same direction", i + 1, j + 1));
            }
            if angle > PI - VERTEX_SEPARATION {
                return bad(format!(
                    "vertices {} and {} are antipodal, so the great arc between them is undefined",
                    i + 1,
                    j + 1
                ));
            }
        }
        let normals: Vec<DVec3> = (0..n).map(|i| unit[i].cross(unit[(i + 1) % n]).normalize()).collect();
        let turning: Vec<f64> = (0..n)
            .map(|i| {
                let v = unit[i];
                let t_in = normals[(i + n - 1) % n].cross(v);
                let t_out = normals[i].cross(v);
                t_in.cross(t_out).dot(v).atan2(t_in.dot(t_out))
            })
            .collect();
        let polygon = SphericalPolygon { vertices: unit, normals, turning };
        polygon.check_simple()?;
        Ok(polygon)
    }

    fn check_simple(&self) -> Result<()> {
        let n = self.vertices.len();
        let label = |i: usize| format!("{}–{}", i + 1, (i + 1) % n + 1);
        for i in 0..n {
            if self.turning[i].abs() > PI - VERTEX_SEPARATION {
                return Err(Error::InvalidLimits(format!(
                    "the polygon folds back on itself at vertex {}: edges {} and {} overlap",
                    i + 1,
                    label((i + n - 1) % n),
                    label(i)
                )));
            }
        }
        for i in 0..n {
            for j in i + 2..n {
                if i == 0 && j == n - 1 {
                    continue;
                }
                if self.arcs_meet(i, j) {
                    return Err(Error::InvalidLimits(format!(
                        "the polygon intersects itself: edge {} meets edge {}",
                        label(i),
                        label(j)
                    )));
                }
            }
        }
        Ok(())
    }

    fn arc(&self, i: usize) -> (DVec3, DVec3, DVec3) {
        (self.vertices[i], self.vertices[(i + 1) % self.vertices.len()], self.normals[i])
    }

    /// Whether two non-adjacent edges share a point.
    fn arcs_meet(&self, i: usize, j: usize) -> bool {
        let (a, b, n1) = self.arc(i);
        let (c, d, n2) = self.arc(j);
        let line = n1.cross(n2);
        if line.length() < 1e-15 {
            // Same great circle: they meet when an end of one lies on the other.
            return on_arc(a, b, n1, c) || on_arc(a, b, n1, d) || on_arc(c, d, n2, a) || on_arc(c, d, n2, b);
        }
        let p = line.normalize();
        [p, -p].into_iter().any(|x| on_arc(a, b, n1, x) && on_arc(c, d, n2, x))
    }

    /// The vertices, unit vectors.
    pub fn vertices(&self) -> &[DVec3] {
        &self.vertices
    }

    /// Unit normal of each edge's great circle (edge i runs from vertex i to i + 1); the inside
    /// is on its positive side near the edge.
    pub fn edge_normals(&self) -> &[DVec3] {
        &self.normals
    }

    /// Signed turning angle at each vertex, positive at a convex (left) turn.
    pub fn turning_angles(&self) -> &[f64] {
        &self.turning
    }

    /// The nearest boundary point to the unit direction `d`, and whether `d` is inside.
    ///
    /// The side is read off the nearest feature: the geodesic from `d` to its nearest boundary
    /// point meets the boundary nowhere else, so `d` is inside exactly when it lies on the
    /// inner side there: left of the edge's great circle for an edge point; for a vertex, left
    /// of both edges at a convex vertex and of either at a reflex one.
    pub fn nearest_boundary(&self, d: DVec3) -> (BoundaryPoint, bool) {
        let n = self.vertices.len();
        let mut best = BoundaryPoint { distance: f64::INFINITY, point: d, place: Place::Vertex(0) };
        for i in 0..n {
            best = best.nearer(self.nearest_on_edge(i, d));
        }
        let left = |edge: usize| self.normals[edge].dot(d) >= 0.0;
        let inside = match best.place {
            Place::Vertex(i) => {
                let (before, after) = (left((i + n - 1) % n), left(i));
                if self.turning[i] >= 0.0 { before && after } else { before || after }
            }
            Place::Edge(i) => left(i),
            Place::Curve { .. } | Place::Corner { .. } => unreachable!("a spherical polygon has edges and vertices"),
        };
        (best, inside)
    }

    fn nearest_on_edge(&self, i: usize, d: DVec3) -> BoundaryPoint {
        let (a, b, normal) = self.arc(i);
        let foot = d - normal * normal.dot(d);
        if foot.length() > 1e-300 && on_arc(a, b, normal, foot.normalize()) {
            // The angle to the great circle, well-conditioned even where d is near its pole.
            let distance = normal.dot(d).abs().atan2(foot.length());
            return BoundaryPoint { distance, point: foot.normalize(), place: Place::Edge(i) };
        }
        let to_a = BoundaryPoint::measured(d, a, Place::Vertex(i));
        let to_b = BoundaryPoint::measured(d, b, Place::Vertex((i + 1) % self.vertices.len()));
        to_a.nearer(to_b)
    }

    /// Area of the inside, steradians: 2π minus the total turning (Gauss–Bonnet).
    pub fn area(&self) -> f64 {
        TAU - self.turning.iter().sum::<f64>()
    }
}

/// Whether a unit vector `p` on the great circle with normal `normal` lies on the arc from `a`
/// to `b` (shorter than π), ends included.
fn on_arc(a: DVec3, b: DVec3, normal: DVec3, p: DVec3) -> bool {
    a.cross(p).dot(normal) >= 0.0 && p.cross(b).dot(normal) >= 0.0 && p.dot(normal).abs() < 1e-12
}
