//! A spherical polygon for the lanes: the reference's own search
//! ([`SphericalPolygon::nearest_lanes`], closed-form feet on great arcs, no iteration), and its
//! inward tangents: at a vertex the angle's bisector (prepared per vertex, as the reference's
//! `inward_at` gives it), on an edge the geodesic from the input continued. A lane whose
//! nearest point lies on an edge within [`NEAR_VERTEX`] of a vertex (where the reference
//! takes the vertex's bisector), or whose input is too near the boundary point to give a
//! direction, is handed back when it needs an inward step. The side alone (status-only work)
//! is found by counting crossings instead (see [`Crossings`]), without the search.

use super::model::{SwingHit, SwingKernel, Want};
use glam::DVec3;
use swingtwist_core::Joint;
use swingtwist_core::limits::{BOUNDARY_TOLERANCE, BoundaryPoint, Place, SphericalPolygon, SwingLimit};
use swingtwist_core::simd::{Lane, V3};

/// cos of 1.1e-6 rad: beside a vertex (the reference's test is 1e-6, by an arccosine).
const NEAR_VERTEX: f64 = 1.0 - 6.05e-13;

/// A spherical polygon prepared for the lanes.
pub struct PolygonSwing<'a> {
    polygon: &'a SphericalPolygon,
    /// Each vertex's and its successor's coordinates, by edge.
    starts: [Vec<f64>; 3],
    ends: [Vec<f64>; 3],
    /// Each vertex's inward bisector; zero where it has none (the reference would fall back
    /// to another rule).
    bisectors: [Vec<f64>; 3],
    /// The side by crossings, where an exterior point clear of every edge and vertex was found.
    crossings: Option<Crossings>,
}

/// The side of a direction d by the parity of the edges that the great arc from d to a fixed
/// exterior point x crosses (odd: inside). Arcs a→b and d→x cross exactly when
/// sign(a, d, b) = sign(b, x, a) = sign(d, b, x) = sign(x, a, d), sign(p, q, r) = sign((p × q)·r)
/// (S2's crossing rule): with an edge's unit normal n = a × b/|a × b| and a vertex's unit plane
/// m = x × v/|x × v| through x, that is −sign(n·d) = sign(n·x) = −sign(m_b·d) = sign(m_a·d),
/// four dot products a edge, no square root, no search. A lane within [`CROSSING_BAND`] of an
/// edge's great circle, or of a vertex's plane through x (or at ±x), is left to the search:
/// elsewhere the boundary is farther than the tolerance and the parity is the reference's side.
struct Crossings {
    /// Each edge's unit normal.
    normals: Vec<DVec3>,
    /// ±1: the side of each edge's great circle that x lies on.
    sides: Vec<f64>,
    /// Each vertex's unit plane through x.
    planes: Vec<DVec3>,
}

/// |n·d| (the sine of the distance to a great circle) below which the crossing test leaves a
/// lane to the search: far above the rounding of the dot products (some 1e-15) and the boundary
/// tolerance (1e-12).
const CROSSING_BAND: f64 = 1e-9;

/// How far (|n·x|, and sin of the angle to each vertex) the exterior point must be from every
/// edge's great circle and every vertex.
const EXTERIOR_CLEARANCE: f64 = 1e-3;

impl Crossings {
    /// The crossing test of `polygon`: x the candidate (the vertices' mean reversed, the axes,
    /// and a spiral of directions) that the reference finds outside and farthest from every
    /// edge's great circle and vertex, or `None` when none is clear of them by
    /// [`EXTERIOR_CLEARANCE`].
    fn new(polygon: &SphericalPolygon) -> Option<Crossings> {
        let (v, normals) = (polygon.vertices(), polygon.edge_normals());
        let mean: DVec3 = v.iter().copied().sum();
        let spiral = (0..64).map(|k| {
            let z = 1.0 - (2 * k + 1) as f64 / 64.0;
            let phi = k as f64 * 2.399_963_229_728_653;
            DVec3::new((1.0 - z * z).sqrt() * phi.cos(), (1.0 - z * z).sqrt() * phi.sin(), z)
        });
        let axes = [DVec3::X, DVec3::Y, DVec3::Z, -DVec3::X, -DVec3::Y, -DVec3::Z];
        let clearance = |x: DVec3| {
            let edges = normals.iter().map(|n| n.dot(x).abs());
            let vertices = v.iter().map(|p| p.cross(x).length());
            edges.chain(vertices).fold(f64::INFINITY, f64::min)
        };
        let x = std::iter::once(-mean)
            .filter(|m| m.length() > 1e-6)
            .chain(axes)
            .chain(spiral)
            .map(DVec3::normalize)
            .filter(|&x| !polygon.nearest_lanes(swingtwist_core::simd::V3::new(x.x, x.y, x.z)).inside)
            .map(|x| (clearance(x), x))
            .filter(|&(c, _)| c > EXTERIOR_CLEARANCE)
            .max_by(|a, b| a.0.total_cmp(&b.0))?
            .1;
        Some(Crossings {
            normals: normals.to_vec(),
            sides: normals.iter().map(|n| n.dot(x).signum()).collect(),
            planes: v.iter().map(|p| x.cross(*p).normalize()).collect(),
        })
    }

    /// Whether each lane's unit direction `d` is inside, and the lanes left to the search.
    #[inline(always)]
    fn side<L: Lane>(&self, d: V3<L>) -> (L::Mask, L::Mask) {
        // No closures: in the fast path's kernels they would not inherit its target features.
        let (zero, band) = (L::splat(0.0), L::splat(CROSSING_BAND));
        let n = self.normals.len();
        let first = V3::splat(self.planes[0]).dot(d);
        let mut at_a = first;
        let mut inside = zero.lt(zero);
        let mut unsure = at_a.abs().lt(band);
        for i in 0..n {
            let at_b = if i + 1 == n { first } else { V3::splat(self.planes[i + 1]).dot(d) };
            let across = V3::splat(self.normals[i]).dot(d);
            let side = L::splat(self.sides[i]);
            let crosses = (across * side).lt(zero) & (at_b * side).lt(zero) & (at_a * side).gt(zero);
            inside = (inside & !crosses) | (!inside & crosses);
            unsure = unsure | across.abs().lt(band) | at_b.abs().lt(band);
            at_a = at_b;
        }
        (inside, unsure)
    }
}

impl<'a> PolygonSwing<'a> {
    /// The lanes for `joint`'s spherical polygon, or `None` when it has none.
    pub fn new(joint: &'a Joint) -> Option<PolygonSwing<'a>> {
        let SwingLimit::SphericalPolygon(polygon) = &joint.swing else { return None };
        let v = polygon.vertices();
        let n = v.len();
        let column = |k: usize, shift: usize| (0..n).map(|i| v[(i + shift) % n][k]).collect::<Vec<f64>>();
        let inward: Vec<Option<glam::DVec3>> = (0..n)
            .map(|k| {
                let at = BoundaryPoint { distance: 0.0, point: v[k], place: Place::Vertex(k) };
                joint.vertex_inward(&at)
            })
            .collect();
        let bisector = |k: usize| inward.iter().map(|b| b.map_or(0.0, |b| b[k])).collect::<Vec<f64>>();
        Some(PolygonSwing {
            polygon,
            starts: [column(0, 0), column(1, 0), column(2, 0)],
            ends: [column(0, 1), column(1, 1), column(2, 1)],
            bisectors: [bisector(0), bisector(1), bisector(2)],
            crossings: Crossings::new(polygon),
        })
    }
}

/// The vector of three tables' entries at each lane's index.
#[inline(always)]
fn gather3<L: Lane>(tables: &[Vec<f64>; 3], index: L) -> V3<L> {
    V3::new(L::gather(&tables[0], index), L::gather(&tables[1], index), L::gather(&tables[2], index))
}

impl SwingKernel for PolygonSwing<'_> {
    #[inline(always)]
    fn query<L: Lane>(&self, _: [L; 2], d: V3<L>, ok: L::Mask, want: Want) -> SwingHit<L> {
        if let Some(crossings) = self.crossings.as_ref().filter(|_| want == Want::Side) {
            let (inside, unsure) = crossings.side(d);
            return SwingHit { failed: ok & unsure, ..SwingHit::side(inside, d) };
        }
        // The side by the nearest feature: every want is met by the whole search.
        let hit = self.polygon.nearest_lanes(d);
        let inside = hit.inside | hit.distance.le(L::splat(BOUNDARY_TOLERANCE));
        SwingHit {
            inside,
            point: hit.point,
            distance: hit.distance,
            feature: hit.feature,
            parameter: L::splat(0.0),
            failed: ok & !ok,
        }
    }

    #[inline(always)]
    fn inward<L: Lane>(&self, hit: &SwingHit<L>, _: [L; 2], from: V3<L>) -> (V3<L>, L::Mask) {
        let zero = L::splat(0.0);
        let p = hit.point;
        let at_vertex = hit.feature.lt(zero);
        let vertex = (-hit.feature - L::splat(1.0)).max(zero);
        let edge = hit.feature.max(zero);
        let bisector = gather3(&self.bisectors, vertex);
        let has_bisector = bisector.dot(bisector).gt(zero);
        // On an edge: beside either end the reference takes that vertex's bisector.
        let near = L::splat(NEAR_VERTEX);
        let beside_end = gather3(&self.starts, edge).dot(p).gt(near) | gather3(&self.ends, edge).dot(p).gt(near);
        let onward = p.scale(from.dot(p)) - from;
        let length = onward.length();
        let onward = onward.scale(L::splat(1.0) / length);
        let untold = (!at_vertex & (beside_end | !length.gt(L::splat(1e-9)))) | (at_vertex & !has_bisector);
        (V3::select(at_vertex, bisector, onward), untold)
    }
}
