//! A spherical polygon for the lanes: the reference's own search
//! ([`SphericalPolygon::nearest_lanes`], closed-form feet on great arcs, no iteration), and its
//! inward tangents: at a vertex the angle's bisector (prepared per vertex, as the reference's
//! `inward_at` gives it), on an edge the geodesic from the input continued. A lane whose
//! nearest point lies on an edge within [`NEAR_VERTEX`] of a vertex (where the reference
//! takes the vertex's bisector), or whose input is too near the boundary point to give a
//! direction, is handed back when it needs an inward step.

use super::kernel::{SwingHit, SwingLanes, Want};
use crate::Joint;
use crate::lane::{Lane, V3};
use crate::limits::{BOUNDARY_TOLERANCE, BoundaryPoint, Place, SphericalPolygon, SwingLimit};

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
        })
    }
}

/// The vector of three tables' entries at each lane's index.
#[inline(always)]
fn gather3<L: Lane>(tables: &[Vec<f64>; 3], index: L) -> V3<L> {
    V3::new(L::gather(&tables[0], index), L::gather(&tables[1], index), L::gather(&tables[2], index))
}

impl SwingLanes for PolygonSwing<'_> {
    #[inline(always)]
    fn query<L: Lane>(&self, _: [L; 2], d: V3<L>, ok: L::Mask, _: Want) -> SwingHit<L> {
        // The side needs the nearest feature, so every want is met by the whole search.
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
