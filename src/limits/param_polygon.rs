//! Maurel's planar polygon in the swing-parameter plane, convex or concave.

use super::curve::area::{AREA_PIECES, area_integral};
use super::curve::piece::{Piece, PieceCurve};
use super::curve::root::Aim;
use super::curve::sampled::SampledCurve;
use super::curve::{BoundaryPoint, Place};
use crate::swing_twist::Parametrization;
use crate::{Error, Result};
use glam::{DVec2, DVec3};
use std::f64::consts::{FRAC_PI_2, PI};
use std::sync::OnceLock;

/// A simple polygon in the swing-parameter plane (radians); its inside is the bounded region.
#[derive(Clone)]
pub struct ParamPolygon {
    vertices: Vec<DVec2>,
    /// The edges sampled and bounded for each parametrization, on first use.
    curves: [OnceLock<SampledCurve>; 2],
}

impl PartialEq for ParamPolygon {
    fn eq(&self, other: &ParamPolygon) -> bool {
        self.vertices == other.vertices
    }
}

impl std::fmt::Debug for ParamPolygon {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ParamPolygon").field("vertices", &self.vertices).finish()
    }
}

impl ParamPolygon {
    /// A polygon from its vertices in order (either orientation), radians. Rejects fewer than
    /// three vertices, repeated consecutive vertices, self-intersection, and vertices outside
    /// the parametrization's domain (axis-angle |s| < π; euler-xy |α| ≤ π, |β| ≤ π/2).
    pub fn new(vertices: &[[f64; 2]], param: Parametrization) -> Result<Self> {
        let bad = |msg: String| Err(Error::InvalidLimits(msg));
        if vertices.len() < 3 {
            return bad(format!("a polygon needs at least 3 vertices, got {}", vertices.len()));
        }
        let vertices: Vec<DVec2> = vertices.iter().map(|&v| DVec2::from_array(v)).collect();
        for (i, v) in vertices.iter().enumerate() {
            let inside_domain = match param {
                Parametrization::AxisAngle => v.length() < PI,
                Parametrization::EulerXy => v.x.abs() <= PI && v.y.abs() <= FRAC_PI_2,
            };
            if !v.is_finite() || !inside_domain {
                let domain = match param {
                    Parametrization::AxisAngle => "axis-angle swings need |s| < 180°",
                    Parametrization::EulerXy => "euler-xy swings need |alpha| <= 180° and |beta| <= 90°",
                };
                return bad(format!(
                    "vertex {} ({:.6}°, {:.6}°) is outside the parameter domain: {domain}",
                    i + 1,
                    v.x.to_degrees(),
                    v.y.to_degrees()
                ));
            }
        }
        let n = vertices.len();
        for i in 0..n {
            if vertices[i].distance(vertices[(i + 1) % n]) < 1e-12 {
                return bad(format!("vertices {} and {} are the same point", i + 1, (i + 1) % n + 1));
            }
        }
        for i in 0..n {
            for j in i + 1..n {
                let adjacent = j == i + 1 || (i == 0 && j == n - 1);
                let (a, b) = (vertices[i], vertices[(i + 1) % n]);
                let (c, d) = (vertices[j], vertices[(j + 1) % n]);
                let crosses =
                    if adjacent { segments_overlap_at_shared_end(a, b, c, d) } else { segments_touch(a, b, c, d) };
                if crosses {
                    return bad(format!(
                        "the polygon intersects itself: edge {}–{} meets edge {}–{}",
                        i + 1,
                        (i + 1) % n + 1,
                        j + 1,
                        (j + 1) % n + 1
                    ));
                }
            }
        }
        Ok(ParamPolygon { vertices, curves: Default::default() })
    }

    /// The vertices, radians.
    pub fn vertices(&self) -> impl Iterator<Item = [f64; 2]> + '_ {
        self.vertices.iter().map(|v| v.to_array())
    }

    fn edges(&self) -> impl Iterator<Item = (DVec2, DVec2)> + '_ {
        let n = self.vertices.len();
        (0..n).map(move |i| (self.vertices[i], self.vertices[(i + 1) % n]))
    }

    /// Whether swing parameters lie inside the polygon (even-odd rule), on it, or within
    /// [`BOUNDARY_TOLERANCE`](super::BOUNDARY_TOLERANCE) of an edge.
    pub fn contains(&self, swing: [f64; 2]) -> bool {
        let p = DVec2::from_array(swing);
        let mut inside = false;
        for (a, b) in self.edges() {
            if (a.y > p.y) != (b.y > p.y) {
                let x = a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x);
                if p.x < x {
                    inside = !inside;
                }
            }
        }
        inside || self.edges().any(|(a, b)| segment_distance(p, a, b) <= super::BOUNDARY_TOLERANCE)
    }

    /// The edges as curve pieces, t ∈ [0, 1] each.
    pub fn pieces(&self) -> Vec<Piece> {
        self.edges().map(|(a, b)| Piece { curve: PieceCurve::Segment { a, b }, span: [0.0, 1.0] }).collect()
    }

    /// The edges sampled and bounded under `param`, prepared on first use.
    pub fn sampled(&self, param: Parametrization) -> &SampledCurve {
        self.curves[param as usize].get_or_init(|| SampledCurve::new(param, &self.pieces()))
    }

    /// The boundary point nearest to the unit limb direction `d`; `seed` (edge, t) is a point
    /// believed near it, searched first.
    pub fn nearest_boundary(
        &self,
        param: Parametrization,
        d: DVec3,
        seed: Option<(usize, f64)>,
        aim: Aim,
    ) -> BoundaryPoint {
        let hit = self.sampled(param).nearest(d, seed, aim);
        let place = if hit.t == 0.0 || hit.t == 1.0 {
            Place::Corner { piece: hit.piece, t: hit.t }
        } else {
            Place::Curve { piece: hit.piece, t: hit.t }
        };
        BoundaryPoint::measured(d, hit.point, place)
    }

    /// The tangent of edge `piece`'s image at t (not normalized).
    pub fn tangent(&self, param: Parametrization, piece: usize, t: f64) -> DVec3 {
        let n = self.vertices.len();
        let curve = PieceCurve::Segment { a: self.vertices[piece % n], b: self.vertices[(piece + 1) % n] };
        curve.frame(param, t).b1
    }

    /// Area of the allowed region of limb directions, steradians.
    pub fn area(&self, param: Parametrization) -> f64 {
        let chords = AREA_PIECES / self.vertices.len() + 64;
        self.pieces().iter().map(|piece| area_integral(param, piece, chords)).sum::<f64>().abs()
    }
}

/// Distance from p to the segment ab.
fn segment_distance(p: DVec2, a: DVec2, b: DVec2) -> f64 {
    let ab = b - a;
    let t = ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0);
    p.distance(a + ab * t)
}

fn orient(a: DVec2, b: DVec2, c: DVec2) -> f64 {
    (b - a).perp_dot(c - a)
}

fn on_segment(a: DVec2, b: DVec2, p: DVec2) -> bool {
    p.x >= a.x.min(b.x) && p.x <= a.x.max(b.x) && p.y >= a.y.min(b.y) && p.y <= a.y.max(b.y)
}

/// Whether closed segments ab and cd share a point.
fn segments_touch(a: DVec2, b: DVec2, c: DVec2, d: DVec2) -> bool {
    let (d1, d2) = (orient(c, d, a), orient(c, d, b));
    let (d3, d4) = (orient(a, b, c), orient(a, b, d));
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0)) && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0)) {
        return true;
    }
    (d1 == 0.0 && on_segment(c, d, a))
        || (d2 == 0.0 && on_segment(c, d, b))
        || (d3 == 0.0 && on_segment(a, b, c))
        || (d4 == 0.0 && on_segment(a, b, d))
}

/// For adjacent edges (sharing one end), whether they overlap along a line (the polygon folds
/// back on itself there).
fn segments_overlap_at_shared_end(a: DVec2, b: DVec2, c: DVec2, d: DVec2) -> bool {
    let (u, v) = (b - a, d - c);
    let parallel = u.perp_dot(v).abs() <= 1e-12 * u.length() * v.length();
    // Adjacent edges run a→b then b→c (or the closing pair); folding back means opposite
    // directions along the same line.
    parallel && u.dot(v) < 0.0
}
