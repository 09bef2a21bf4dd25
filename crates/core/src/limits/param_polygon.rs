//! Maurel's planar polygon in the swing-parameter plane, convex or concave.

use super::curve::area::{AREA_PIECES, area_integral};
use super::curve::piece::{Piece, PieceCurve};
use super::curve::root::Aim;
use super::curve::sampled::SampledCurve;
use super::curve::{BoundaryPoint, Place};
use super::shape::SwingShape;
use super::{BOUNDARY_TOLERANCE, INSIDE_STEP};
use crate::simd::Lane;
use crate::swing_twist::Parametrization;
use crate::{Error, Result};
use glam::{DVec2, DVec3};
use std::f64::consts::{FRAC_PI_2, PI};
use std::sync::OnceLock;

/// A simple polygon in the swing-parameter plane (radians); its inside is the bounded region.
#[derive(Clone)]
pub struct ParamPolygon {
    vertices: Vec<DVec2>,
    /// For each edge, 2·[`BOUNDARY_TOLERANCE`]·|b − a|: where |(b − a) × (p − a)| exceeds it,
    /// p lies farther than twice the tolerance from the edge's line (rounding is below 1e-14
    /// of that), so [`Self::contains_lanes`] need not measure its distance to the edge.
    far_from_line: Vec<f64>,
    /// Tables by vertex (edge i runs from vertex i to `next[i]`), for [`Self::inside_near_lanes`].
    corners: Corners,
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
        let far_from_line =
            (0..n).map(|i| 2.0 * BOUNDARY_TOLERANCE * (vertices[(i + 1) % n] - vertices[i]).length()).collect();
        let corners = Corners::new(&vertices);
        Ok(ParamPolygon { vertices, far_from_line, corners, curves: Default::default() })
    }

    /// The vertices, radians.
    pub fn vertices(&self) -> impl Iterator<Item = [f64; 2]> + '_ {
        self.vertices.iter().map(|v| v.to_array())
    }

    fn edges(&self) -> impl Iterator<Item = (DVec2, DVec2)> + '_ {
        let n = self.vertices.len();
        (0..n).map(move |i| (self.vertices[i], self.vertices[(i + 1) % n]))
    }

    /// [`SwingShape::contains`] for each lane's swing parameters.
    #[inline(always)]
    pub fn contains_lanes<L: Lane>(&self, [x, y]: [L; 2]) -> L::Mask {
        // No closures: in the fast path's kernels they would not inherit its target features.
        let mut inside = x.lt(x);
        let mut near = inside;
        let n = self.vertices.len();
        for (i, &far) in self.far_from_line.iter().enumerate() {
            let (a, b) = (self.vertices[i], self.vertices[(i + 1) % n]);
            let (ax, ay, bx, by) = (L::splat(a.x), L::splat(a.y), L::splat(b.x), L::splat(b.y));
            let (above_a, above_b) = (y.lt(ay), y.lt(by));
            let crosses = (above_a & !above_b) | (!above_a & above_b);
            if L::any(crosses) {
                let at = ax + (y - ay) / (by - ay) * (bx - ax);
                let flip = crosses & x.lt(at);
                inside = (inside & !flip) | (!inside & flip);
            }
            let (abx, aby) = (L::splat(b.x - a.x), L::splat(b.y - a.y));
            let (px, py) = (x - ax, y - ay);
            let beside = (abx * py - aby * px).abs().le(L::splat(far));
            if L::any(beside) {
                let t = (px * abx + py * aby) / L::splat((b - a).length_squared());
                let t = t.max(L::splat(0.0)).min(L::splat(1.0));
                let (ex, ey) = (x - (ax + abx * t), y - (ay + aby * t));
                near = near | (beside & (ex * ex + ey * ey).sqrt().le(L::splat(BOUNDARY_TOLERANCE)));
            }
        }
        inside | near
    }

    /// Swing parameters about 1e-6 rad inside the polygon beside the point at t on edge
    /// `piece` ([`super::SwingLimit::inside_near`]'s rule: along the edge's normal, or within
    /// two steps of a vertex along its angle's bisector, to the side the polygon contains),
    /// and the lanes where there is no such direction; for each lane.
    #[inline(always)]
    pub fn inside_near_lanes<L: Lane>(&self, param: Parametrization, piece: L, t: L) -> ([L; 2], L::Mask) {
        let c = &self.corners;
        let next = L::gather(&c.next, piece);
        let (a, b) = ([L::gather(&c.x, piece), L::gather(&c.y, piece)], [L::gather(&c.x, next), L::gather(&c.y, next)]);
        let rest = L::splat(1.0) - t;
        let at = [a[0] * rest + b[0] * t, a[1] * rest + b[1] * t];
        let (from_a, from_b) = ([at[0] - a[0], at[1] - a[1]], [at[0] - b[0], at[1] - b[1]]);
        let nearer_a = (from_a[0] * from_a[0] + from_a[1] * from_a[1])
            .sqrt()
            .le((from_b[0] * from_b[0] + from_b[1] * from_b[1]).sqrt());
        // Within two steps of a vertex, the normal might cross the next edge: take the
        // vertex's bisector from there.
        let k = L::select(nearer_a, piece, next);
        let v = [L::select(nearer_a, a[0], b[0]), L::select(nearer_a, a[1], b[1])];
        let (ex, ey) = (v[0] - at[0], v[1] - at[1]);
        let close = (ex * ex + ey * ey).sqrt().lt(L::splat(2.0 * INSIDE_STEP));
        let u = [
            L::select(close, L::gather(&c.bisector[0], k), L::gather(&c.normal[0], piece)),
            L::select(close, L::gather(&c.bisector[1], k), L::gather(&c.normal[1], piece)),
        ];
        let untold =
            L::select(close, L::gather(&c.bisector_missing, k), L::gather(&c.normal_missing, piece)).gt(L::splat(0.0));
        let plus = super::step_inside(param, at, u);
        let minus = super::step_inside(param, at, [-u[0], -u[1]]);
        let contained = self.contains_lanes(plus);
        ([L::select(contained, plus[0], minus[0]), L::select(contained, plus[1], minus[1])], untold)
    }

    /// The edges as curve pieces, t ∈ [0, 1] each.
    pub fn pieces(&self) -> Vec<Piece> {
        self.edges().map(|(a, b)| Piece { curve: PieceCurve::Segment { a, b }, span: [0.0, 1.0] }).collect()
    }

    /// The edges sampled and bounded under `param`, prepared on first use.
    pub fn sampled(&self, param: Parametrization) -> &SampledCurve {
        self.curves[param as usize].get_or_init(|| SampledCurve::new(param, &self.pieces()))
    }
}

/// Places on the polygon are an edge (its piece) and the parameter t along it; the sampled
/// boundary's search starts from a seed's edge and t.
impl SwingShape for ParamPolygon {
    /// Inside (even-odd rule), on an edge, or within [`BOUNDARY_TOLERANCE`] of one.
    fn contains(&self, _: Parametrization, swing: [f64; 2], _: DVec3) -> bool {
        self.contains_lanes(swing)
    }

    fn nearest(
        &self,
        param: Parametrization,
        swing: [f64; 2],
        d: DVec3,
        seed: Option<Place>,
        aim: Aim,
    ) -> (BoundaryPoint, bool) {
        let at = match seed {
            Some(Place::Curve { piece, t } | Place::Corner { piece, t }) => Some((piece, t)),
            _ => None,
        };
        let hit = self.sampled(param).nearest(d, at, aim);
        let place = if hit.t == 0.0 || hit.t == 1.0 {
            Place::Corner { piece: hit.piece, t: hit.t }
        } else {
            Place::Curve { piece: hit.piece, t: hit.t }
        };
        (BoundaryPoint::found(d, hit.point, place, aim), self.contains(param, swing, d))
    }

    fn tangent(&self, param: Parametrization, place: Place) -> Option<DVec3> {
        let Place::Curve { piece, t } = place else { return None };
        let n = self.vertices.len();
        let curve = PieceCurve::Segment { a: self.vertices[piece % n], b: self.vertices[(piece + 1) % n] };
        Some(curve.frame(param, t).b1)
    }

    fn area(&self, param: Parametrization) -> f64 {
        let chords = AREA_PIECES / self.vertices.len() + 64;
        self.pieces().iter().map(|piece| area_integral(param, piece, chords)).sum::<f64>().abs()
    }
}

/// A polygon's vertices and their directions inward, as tables the lanes gather from.
#[derive(Clone, Debug)]
struct Corners {
    x: Vec<f64>,
    y: Vec<f64>,
    /// The next vertex's index.
    next: Vec<f64>,
    /// The unit bisector of the angle at each vertex, and 1 where it has none (else 0).
    bisector: [Vec<f64>; 2],
    bisector_missing: Vec<f64>,
    /// Each edge's unit normal (b − a turned a quarter left), and 1 where it has none.
    normal: [Vec<f64>; 2],
    normal_missing: Vec<f64>,
}

impl Corners {
    fn new(v: &[DVec2]) -> Corners {
        let n = v.len();
        let bisector: Vec<Option<DVec2>> = (0..n)
            .map(|k| ((v[(k + n - 1) % n] - v[k]).normalize() + (v[(k + 1) % n] - v[k]).normalize()).try_normalize())
            .collect();
        let normal: Vec<Option<DVec2>> = (0..n).map(|i| (v[(i + 1) % n] - v[i]).perp().try_normalize()).collect();
        let part = |u: &[Option<DVec2>], k: usize| u.iter().map(|w| w.map_or(0.0, |w| w[k])).collect::<Vec<f64>>();
        let missing = |u: &[Option<DVec2>]| u.iter().map(|w| if w.is_some() { 0.0 } else { 1.0 }).collect();
        Corners {
            x: v.iter().map(|p| p.x).collect(),
            y: v.iter().map(|p| p.y).collect(),
            next: (0..n).map(|i| ((i + 1) % n) as f64).collect(),
            bisector: [part(&bisector, 0), part(&bisector, 1)],
            bisector_missing: missing(&bisector),
            normal: [part(&normal, 0), part(&normal, 1)],
            normal_missing: missing(&normal),
        }
    }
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
