//! Korein's spherical polygon: great-arc edges, inside on the left, convex or concave.

use super::BOUNDARY_TOLERANCE;
use super::curve::root::Aim;
use super::curve::{BoundaryPoint, Place};
use super::shape::SwingShape;
use crate::math;
use crate::simd::{Lane, V3};
use crate::swing_twist::{Parametrization, great_circle_angle};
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
    /// Each edge's bounding planes, n × a and b × n: a point p of its great circle lies on
    /// the arc from a to b where it is on the positive side of both.
    bounds: Vec<[DVec3; 2]>,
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
        let bounds = (0..n).map(|i| arc_bounds(unit[i], unit[(i + 1) % n], normals[i])).collect();
        let polygon = SphericalPolygon { vertices: unit, normals, turning, bounds };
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

    /// [`SwingShape::nearest`] over any [`Lane`] (the reference is its one-lane case), the
    /// side without the boundary tolerance.
    ///
    /// The side is read off the nearest feature: the geodesic from `d` to its nearest boundary
    /// point meets the boundary nowhere else, so `d` is inside exactly when it lies on the
    /// inner side there: left of the edge's great circle for an edge point; for a vertex, left
    /// of both edges at a convex vertex and of either at a reflex one.
    ///
    /// Each feature's angle from `d` is known by its sine and cosine (an edge's foot: |n·d| and
    /// the foot's length; a vertex v: |d × v| and d·v), and two are compared without their
    /// arctangents (θ₁ < θ₂ ⟺ s₁c₂ < s₂c₁ on [0, π]): one atan2, for the nearest.
    #[inline(always)]
    pub fn nearest_lanes<L: Lane>(&self, d: V3<L>) -> PolygonHit<L> {
        // No closures: in the fast path's kernels they would not inherit its target features.
        let n = self.vertices.len();
        let first = sine_cosine(d, V3::splat(self.vertices[0]));
        let (mut at_a, mut best) = (first, first);
        let (mut point, mut feature) = (V3::splat(self.vertices[0]), L::splat(-1.0));
        for i in 0..n {
            let j = (i + 1) % n;
            let (a, b, normal) = (V3::splat(self.vertices[i]), V3::splat(self.vertices[j]), V3::splat(self.normals[i]));
            let [after_a, before_b] = self.bounds[i];
            let at_b = if j == 0 { first } else { sine_cosine(d, b) };
            let across = normal.dot(d);
            // Projected twice: near the edge's pole the first projection leaves a part along
            // the normal that is large beside the short foot (and would tilt the point).
            let once = d - normal.scale(across);
            let foot = once - normal.scale(normal.dot(once));
            let length = foot.length();
            let unit = foot.scale(L::splat(1.0) / length);
            let on_edge = length.gt(L::splat(1e-300)) & within_arc(V3::splat(after_a), V3::splat(before_b), foot);
            // The edge's candidate: its foot, else the nearer end (the first on ties); the
            // first edge's is taken as it is.
            let b_nearer = nearer(at_b, at_a);
            let end = (L::select(b_nearer, at_b.0, at_a.0), L::select(b_nearer, at_b.1, at_a.1));
            let candidate = (L::select(on_edge, across.abs(), end.0), L::select(on_edge, length, end.1));
            let taken = if i == 0 { L::splat(0.0).eq(L::splat(0.0)) } else { nearer(candidate, best) };
            let end_feature = L::select(b_nearer, L::splat(-(j as f64) - 1.0), L::splat(-(i as f64) - 1.0));
            point = V3::select(taken, V3::select(on_edge, unit, V3::select(b_nearer, b, a)), point);
            feature = L::select(taken, L::select(on_edge, L::splat(i as f64), end_feature), feature);
            best = (L::select(taken, candidate.0, best.0), L::select(taken, candidate.1, best.1));
            at_a = at_b;
        }
        // The side, by the nearest feature.
        let zero = L::splat(0.0);
        let mut left_before = V3::splat(self.normals[n - 1]).dot(d).ge(zero);
        let mut inside = zero.lt(zero);
        for k in 0..n {
            let left_after = V3::splat(self.normals[k]).dot(d).ge(zero);
            let at_vertex = if self.turning[k] >= 0.0 { left_before & left_after } else { left_before | left_after };
            inside = inside
                | (feature.eq(L::splat(k as f64)) & left_after)
                | (feature.eq(L::splat(-(k as f64) - 1.0)) & at_vertex);
            left_before = left_after;
        }
        PolygonHit { distance: math::atan2(best.0, best.1), point, feature, inside }
    }
}

/// A spherical polygon is a region of limb directions: it ignores the parametrization and the
/// swing parameters, and its search needs no seed. Places are an edge or a vertex.
impl SwingShape for SphericalPolygon {
    /// The side of the nearest feature ([`Self::nearest_lanes`]), or within
    /// [`BOUNDARY_TOLERANCE`] of the boundary.
    fn contains(&self, param: Parametrization, swing: [f64; 2], d: DVec3) -> bool {
        self.nearest(param, swing, d, None, Aim::Point).1
    }

    fn nearest(&self, _: Parametrization, _: [f64; 2], d: DVec3, _: Option<Place>, _: Aim) -> (BoundaryPoint, bool) {
        let hit = self.nearest_lanes(V3::new(d.x, d.y, d.z));
        let place = if hit.feature >= 0.0 {
            Place::Edge(hit.feature as usize)
        } else {
            Place::Vertex((-hit.feature - 1.0) as usize)
        };
        let point = DVec3::new(hit.point.x, hit.point.y, hit.point.z);
        (BoundaryPoint { distance: hit.distance, point, place }, hit.inside || hit.distance <= BOUNDARY_TOLERANCE)
    }

    fn tangent(&self, _: Parametrization, place: Place) -> Option<DVec3> {
        let Place::Edge(i) = place else { return None };
        Some(self.vertices[(i + 1) % self.vertices.len()] - self.vertices[i])
    }

    /// 2π minus the total turning (Gauss–Bonnet).
    fn area(&self, _: Parametrization) -> f64 {
        TAU - self.turning.iter().sum::<f64>()
    }
}

/// The nearest feature a spherical polygon's search found, per lane.
#[derive(Clone, Copy, Debug)]
pub struct PolygonHit<L: Lane> {
    /// Great-circle angle to it, radians.
    pub distance: L,
    /// The nearest boundary point, a unit vector.
    pub point: V3<L>,
    /// Edge i as i, vertex k as −(k + 1).
    pub feature: L,
    /// Whether the query lies on the inner side there.
    pub inside: L::Mask,
}

/// The sine and cosine of the angle between unit vectors `d` and `v`.
#[inline(always)]
fn sine_cosine<L: Lane>(d: V3<L>, v: V3<L>) -> (L, L) {
    (d.cross(v).length(), d.dot(v))
}

/// Whether the angle whose sine and cosine are (proportional to) `a` is smaller than `b`'s,
/// both in [0, π].
#[inline(always)]
fn nearer<L: Lane>(a: (L, L), b: (L, L)) -> L::Mask {
    (a.0 * b.1).lt(b.0 * a.1)
}

/// An arc's bounding planes (see `SphericalPolygon::bounds`).
fn arc_bounds(a: DVec3, b: DVec3, normal: DVec3) -> [DVec3; 2] {
    [normal.cross(a), b.cross(normal)]
}

/// Whether a unit vector `p` on the great circle with normal `normal` lies on the arc from `a`
/// to `b` (shorter than π), ends included.
fn on_arc(a: DVec3, b: DVec3, normal: DVec3, p: DVec3) -> bool {
    let [after_a, before_b] = arc_bounds(a, b, normal);
    within_arc::<f64>(V3::splat(after_a), V3::splat(before_b), V3::splat(p)) && p.dot(normal).abs() < 1e-12
}

/// Whether `p`, on an arc's great circle or projected onto it along the normal, lies within the
/// arc's bounding planes: the sign of a × p · n is that of p · (n × a), and of p × b · n that
/// of p · (b × n) (both planes contain the normal, so that its part in `p` changes neither).
#[inline(always)]
fn within_arc<L: Lane>(after_a: V3<L>, before_b: V3<L>, p: V3<L>) -> L::Mask {
    let zero = L::splat(0.0);
    p.dot(after_a).ge(zero) & p.dot(before_b).ge(zero)
}
