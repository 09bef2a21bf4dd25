//! Clamping on the f64 reference: the nearest valid orientation in swing-twist space, as f64 or
//! as f32 values, every result valid by the reference's own test.
//!
//! The limb moves to the nearest point of the allowed swing region in great-circle angle, the
//! twist (kept relative to the zero twist of the new swing) to the nearer bound of the range in
//! force there. That target lies on the boundary up to rounding; where rounding leaves it
//! outside (in f64, rarely, near an euler-xy singularity; in f32, about half the time), it is
//! moved inward, the limb along the geodesic it arrived by and the twist off its bound, by the
//! least step of a doubling sequence (from 1e-15 rad in f64, 2^-25 rad ≈ 3e-8 in f32) whose
//! result classifies valid. An allowed limb or twist within rounding of the boundary that f32
//! rounding leaves outside (an input that is valid in f64 only) moves the same way, off its
//! nearest boundary point and off its nearer twist bound.

use crate::joint::{Classification, Evaluation, Find, Joint, Status};
use crate::limits::{Aim, BoundaryPoint, Place, TwistRange};
use crate::swing_twist::{compose_hemisphere, orientation_angle, wrap_angle};
use glam::{DQuat, DVec3};
use std::cell::OnceCell;

/// First inward step of an f64 output, radians.
const F64_STEP: f64 = 1e-15;
/// First inward step of an f32 output: 2^-25 rad, half f32's resolution of a unit vector
/// (smaller steps are mostly undone by the rounding that follows them, and cost the lanes
/// speed: BENCHMARKS.md has the comparison with 2^-27).
pub const F32_STEP: f64 = 2.980_232_238_769_531_2e-8;
/// No inward step is larger (a result that needs more would be a defect, and panics).
const LARGEST_STEP: f64 = 1e-2;

/// Where a clamp goes, and how to move it inward.
struct Target {
    /// The input, normalized (its hemisphere is the output's).
    input: DQuat,
    /// The new limb direction.
    direction: DVec3,
    /// Its swing parameters (the input's, when the swing was allowed).
    swing: [f64; 2],
    /// What the limb's inward direction is found from.
    inward_from: InwardFrom,
    /// The unit tangent at `direction` along which the limb moves inward, if any: found on
    /// the first inward step (most clamps take none).
    inward: OnceCell<Option<DVec3>>,
    /// The input's twist.
    twist: f64,
    /// Whether an allowed twist within a step of a bound moves off it too (see
    /// [`Joint::nudged`]).
    nudge_twist: bool,
}

/// Where a target's inward direction comes from.
enum InwardFrom {
    /// The swing moved to this boundary point, from the input's limb direction.
    Boundary(BoundaryPoint, DVec3),
    /// The swing was allowed: away from a singular direction, where the limb lies near one.
    Allowed,
    /// The swing was allowed but lies so near the boundary that rounding may leave it
    /// outside: along the inward tangent at its nearest boundary point.
    Nearest,
}

/// Within this distance of the boundary (rad) rounding to f32 can leave an allowed limb
/// outside.
const ROUNDING_REACH: f64 = 1e-6;

/// What a clamp gives per row: the input's status and singular flag, and the clamped
/// orientation (in f64, or in f32 for float32 output).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Clamped<T = f64> {
    /// The input's status.
    pub status: Status,
    /// Whether the input lies within [`crate::SINGULAR_BAND`] of a singular direction.
    pub singular: bool,
    /// The clamped orientation `[x, y, z, w]`: the input itself where it was valid, NaN where
    /// it was no rotation.
    pub q: [T; 4],
}

impl Clamped {
    /// The clamp of an input that is no rotation (zero, NaN or infinite).
    pub const INVALID: Clamped = Clamped { status: Status::InvalidInput, singular: false, q: [f64::NAN; 4] };
}

impl Joint {
    /// The nearest valid orientation in swing-twist space.
    ///
    /// A valid input comes back bit for bit. Otherwise the limb direction moves to the nearest
    /// point of the allowed swing region in great-circle angle, the twist is kept relative to
    /// the zero twist of the new swing and then set to the nearer bound if outside the range
    /// in force there; the result is a unit quaternion in the input's hemisphere (q·result ≥ 0)
    /// that classifies valid, and clamping it again returns it unchanged. Invalid input (zero,
    /// NaN, infinite) gives `[NaN; 4]`.
    ///
    /// At a singular direction the twist is undefined: clamp keeps the twist that
    /// [`crate::Parametrization::decompose`] reports there. Within [`crate::SINGULAR_BAND`] of
    /// one, the reported twist changes quickly with q, and so does the clamped orientation.
    pub fn clamp(&self, q: [f64; 4]) -> [f64; 4] {
        self.classify_and_clamp(q).1
    }

    /// [`Self::classify`] and [`Self::clamp`] of one quaternion, sharing the work.
    pub fn classify_and_clamp(&self, q: [f64; 4]) -> (Classification, [f64; 4]) {
        match self.evaluate(q, None, Find::Margins(Aim::Point)) {
            Some(e) => (e.classification, self.clamp_evaluated(&e, q)),
            None => (Classification::INVALID, [f64::NAN; 4]),
        }
    }

    /// [`Self::clamp`], with the input's status and singular flag, and the nearest-point
    /// search started at `seed` (the boundary point an f32 device found): the same result,
    /// from an almost exact start. No margin is computed: an allowed swing is not searched.
    pub fn clamp_from(&self, q: [f64; 4], seed: Option<Place>) -> Clamped {
        match self.evaluate(q, seed, Find::ClampTarget) {
            Some(e) => Clamped {
                status: e.classification.status,
                singular: e.classification.singular,
                q: self.clamp_evaluated(&e, q),
            },
            None => Clamped::INVALID,
        }
    }

    /// The f64 clamp of the raw input `q` whose evaluation is `e`.
    fn clamp_evaluated(&self, e: &Evaluation, q: [f64; 4]) -> [f64; 4] {
        if e.classification.status == Status::Valid {
            return q;
        }
        self.settle(&self.target(e), F64_STEP, |out| (self.status_only(out) == Status::Valid).then_some(out))
    }

    /// The clamp of `q` as f32 values (the input is usually the f32 values themselves), with
    /// the input's status and singular flag: the f64 clamp rounded to f32 and, where the
    /// rounding lands outside, moved inward by the least step that makes the f32 values
    /// classify valid. A valid input comes back as its own f32 values; invalid input gives NaN.
    /// `seed` as in [`Self::clamp_from`].
    pub fn clamp_f32(&self, q: [f64; 4], seed: Option<Place>) -> Clamped<f32> {
        let Some(e) = self.evaluate(q, seed, Find::ClampTarget) else {
            return Clamped { status: Status::InvalidInput, singular: false, q: [f32::NAN; 4] };
        };
        let (status, singular) = (e.classification.status, e.classification.singular);
        let rounded = q.map(|c| c as f32);
        if status == Status::Valid && self.status_only(rounded.map(f64::from)) == Status::Valid {
            return Clamped { status, singular, q: rounded };
        }
        let out = self.settle(&self.target(&e), F32_STEP, |out| {
            // Rounding may tip an output a quarter turn away out of the input's hemisphere.
            let r = out.map(|c| c as f32);
            let r = if DQuat::from_array(r.map(f64::from)).dot(e.q) < 0.0 { r.map(|c| -c) } else { r };
            (self.status_only(r.map(f64::from)) == Status::Valid).then_some(r)
        });
        Clamped { status, singular, q: out }
    }

    /// The f64 clamp of `q` in the form a file stores it (for example a BVH joint's Euler
    /// angles in degrees): `accept` turns a candidate into that form, or refuses one whose form
    /// would not classify valid; the first of the clamp and its inward steps (from 1e-15 rad,
    /// doubling up to 1e-2 rad, as the f64 clamp's own) that it takes. `None` for a valid or
    /// invalid input (a valid one needs no clamp), and where it takes none.
    pub fn clamp_through<T>(&self, q: [f64; 4], accept: impl Fn([f64; 4]) -> Option<T>) -> Option<T> {
        let e = self.evaluate(q, None, Find::ClampTarget)?;
        if e.classification.status == Status::Valid {
            return None;
        }
        self.try_settle(&self.target(&e), F64_STEP, accept)
    }

    /// The clamp target of an invalid (or, for f32 output, rounded-invalid) evaluation.
    fn target(&self, e: &Evaluation) -> Target {
        let param = self.parametrization;
        let (direction, swing, inward_from) = match e.swing {
            Some(s) if !s.allowed => {
                let b = s.nearest.point;
                (b, param.swing_from_direction(b), InwardFrom::Boundary(s.nearest, e.direction))
            }
            _ => (e.direction, e.parts.swing, InwardFrom::Allowed),
        };
        Target {
            input: e.q,
            direction,
            swing,
            inward_from,
            inward: OnceCell::new(),
            twist: e.parts.twist,
            nudge_twist: false,
        }
    }

    /// The same target that also moves the twist off its nearer bound and, for a target whose
    /// swing was allowed, the limb off its nearest boundary point: what an output needs when
    /// rounding to f32 leaves an allowed limb or twist (within rounding of the boundary)
    /// outside, which the target's own steps do not move. `None` where there is nothing more
    /// to move (a limb already stepped off the boundary, and no twist limit there).
    fn nudged(&self, t: &Target) -> Option<Target> {
        let inward_from = match &t.inward_from {
            InwardFrom::Allowed => InwardFrom::Nearest,
            InwardFrom::Boundary(b, from) if self.twist.range_at(t.direction).is_some() => {
                InwardFrom::Boundary(*b, *from)
            }
            InwardFrom::Boundary(..) | InwardFrom::Nearest => return None,
        };
        Some(Target {
            input: t.input,
            direction: t.direction,
            swing: t.swing,
            inward_from,
            inward: OnceCell::new(),
            twist: t.twist,
            nudge_twist: true,
        })
    }

    /// The target's inward direction.
    fn inward(&self, t: &Target) -> Option<DVec3> {
        *t.inward.get_or_init(|| match &t.inward_from {
            InwardFrom::Boundary(b, from) => Some(self.inward_at(b, Some(*from))),
            InwardFrom::Allowed => self.away_from_singular(t.swing, t.direction),
            InwardFrom::Nearest => {
                let s = self.swing.query_from(self.parametrization, t.swing, t.direction, None, Aim::Point)?;
                // The limb lies inside (within rounding): the geodesic from it through its
                // nearest point leads out, so the boundary's own inward side is taken.
                (s.nearest.distance < ROUNDING_REACH).then(|| self.inward_at(&s.nearest, None))
            }
        })
    }

    /// For an allowed swing whose limb lies near a singular direction, a unit tangent that
    /// leads away from it and stays inside (towards the swing parameters' centre: a smaller
    /// axis-angle, a smaller euler-xy |β|): the only way to steady a twist that rounding would
    /// move by about ε/δ (f32 output), should the twist's own inward step not suffice.
    fn away_from_singular(&self, swing: [f64; 2], d: DVec3) -> Option<DVec3> {
        let param = self.parametrization;
        if param.singularity_distance(d) > 1e-3 {
            return None;
        }
        let nearer_centre = match param {
            crate::Parametrization::AxisAngle => swing.map(|c| c * (1.0 - 1e-6)),
            crate::Parametrization::EulerXy => [swing[0], swing[1] * (1.0 - 1e-6)],
        };
        let toward = param.swing_direction(nearer_centre);
        self.swing
            .contains(param, nearer_centre, toward)
            .then(|| (toward - d * toward.dot(d)).try_normalize())
            .flatten()
    }

    /// A unit tangent at the boundary point `b` pointing into the region: for a limb `from`
    /// outside it, where given, along the geodesic from it continued.
    fn inward_at(&self, b: &BoundaryPoint, from: Option<DVec3>) -> DVec3 {
        let p = b.point;
        // Parameter-plane boundaries: towards the image of a point just inside, which holds at
        // corners (where the geodesic may leave a wedge) and near euler-xy's singular points
        // (where the region is a cusp at the scale of a probe on the sphere).
        let param = self.parametrization;
        let beside = self.swing.inside_near(param, b.place).map(|s| param.swing_direction(s));
        if let Some(v) = beside.map(|q| q - p * q.dot(p)).filter(|v| v.length() > 1e-12) {
            return v.normalize();
        }
        // Spherical polygons: at (or beside) a vertex, its angle's bisector, which stays
        // inside where the geodesic continued may miss a sharp wedge; elsewhere the geodesic
        // continued, or where `from` is too near to tell, the normal, to the side a probe
        // finds inside.
        if let Some(bisector) = self.vertex_inward(b) {
            return bisector;
        }
        let onward = from.map_or(DVec3::ZERO, |from| p * from.dot(p) - from);
        if onward.length() > 1e-9 {
            return onward.normalize();
        }
        let Some(normal) = self.swing.tangent(param, b.place).and_then(|t| p.cross(t).try_normalize()) else {
            return onward.try_normalize().unwrap_or(DVec3::ZERO);
        };
        if self.probe_inside(p, normal) { normal } else { -normal }
    }

    /// Whether the limb 1e-7 rad from `p` along the unit tangent `v` is allowed.
    fn probe_inside(&self, p: DVec3, v: DVec3) -> bool {
        let probe = (p + v * 1e-7).normalize();
        self.swing.contains(self.parametrization, self.parametrization.swing_from_direction(probe), probe)
    }

    /// At (or within 1e-6 rad of) a spherical polygon's vertex, the unit tangent along its
    /// angle's bisector into the region: `inward_at`'s rule there.
    pub fn vertex_inward(&self, b: &BoundaryPoint) -> Option<DVec3> {
        let bisector = self.vertex_bisector(b)?;
        Some(if self.probe_inside(b.point, bisector) { bisector } else { -bisector })
    }

    /// The unit tangent bisecting a spherical polygon's angle at the vertex that `b` is (or
    /// lies within 1e-6 rad of).
    fn vertex_bisector(&self, b: &BoundaryPoint) -> Option<DVec3> {
        let crate::limits::SwingLimit::SphericalPolygon(polygon) = &self.swing else { return None };
        let v = polygon.vertices();
        let n = v.len();
        let k = match b.place {
            Place::Vertex(k) => k,
            Place::Edge(i) => [i, (i + 1) % n].into_iter().find(|&k| v[k].angle_between(b.point) < 1e-6)?,
            _ => return None,
        };
        let p = v[k];
        let towards = |q: DVec3| (q - p * q.dot(p)).try_normalize();
        let (prev, next) = (towards(v[(k + n - 1) % n])?, towards(v[(k + 1) % n])?);
        (prev + next).try_normalize().or_else(|| p.cross(next).try_normalize())
    }

    /// The target moved inward by `step` radians, in the input's hemisphere.
    fn moved_inward(&self, t: &Target, step: f64) -> [f64; 4] {
        let param = self.parametrization;
        let inward = if step > 0.0 { self.inward(t) } else { None };
        let (swing, direction) = match inward {
            Some(v) => {
                let d = (t.direction * step.cos() + v * step.sin()).normalize();
                (param.swing_from_direction(d), d)
            }
            _ => (t.swing, t.direction),
        };
        let twist = match self.twist.range_at(direction) {
            None => t.twist,
            Some(r) if r.margin(t.twist) >= if t.nudge_twist { step } else { 0.0 } => t.twist,
            Some(r) => {
                let bound = nearer_bound(&r, t.twist);
                let room = 0.5 * (r.max - r.min);
                let inward = if bound == r.min { step.min(room) } else { -step.min(room) };
                wrap_angle(bound + inward)
            }
        };
        compose_hemisphere(param, swing, twist, t.input.to_array())
    }

    /// The first that `accept` takes of the target and its inward steps (`first`, 2·`first`,
    /// 4·`first`, … up to [`LARGEST_STEP`]). Where the target itself is refused and a nudged
    /// target exists (an allowed limb or twist that rounding leaves outside: it moves them off
    /// the boundary too), the nudged target's steps are tried as well and the result nearer
    /// the exact target is taken: a plain target's larger steps may land inside by rounding's
    /// luck, farther, and near a singular point the nudged one may turn the twist far.
    fn settle<T>(&self, target: &Target, first: f64, accept: impl Fn([f64; 4]) -> Option<T>) -> T {
        self.try_settle(target, first, accept)
            .unwrap_or_else(|| panic!("clamp of {:?} found no valid result", target.input))
    }

    /// [`Self::settle`], `None` where `accept` takes no step up to [`LARGEST_STEP`].
    fn try_settle<T>(&self, target: &Target, first: f64, accept: impl Fn([f64; 4]) -> Option<T>) -> Option<T> {
        let exact = self.moved_inward(target, 0.0);
        if let Some(out) = accept(exact) {
            return Some(out);
        }
        let plain = self.doubling(target, first, &accept);
        let nudged = self.nudged(target).and_then(|t| self.doubling(&t, first, &accept));
        let exact = DQuat::from_array(exact);
        let off = |candidate: &[f64; 4]| orientation_angle(exact, DQuat::from_array(*candidate));
        match (plain, nudged) {
            (Some(p), Some(n)) => Some(if off(&n.0) < off(&p.0) { n.1 } else { p.1 }),
            (Some((_, out)), None) | (None, Some((_, out))) => Some(out),
            (None, None) => None,
        }
    }

    /// The first of the target's inward steps (`first`, doubling, up to [`LARGEST_STEP`]) that
    /// `accept` takes, with the candidate it took.
    fn doubling<T>(
        &self,
        target: &Target,
        first: f64,
        accept: &impl Fn([f64; 4]) -> Option<T>,
    ) -> Option<([f64; 4], T)> {
        let mut step = first;
        loop {
            let candidate = self.moved_inward(target, step.min(LARGEST_STEP));
            if let Some(out) = accept(candidate) {
                return Some((candidate, out));
            }
            if step >= LARGEST_STEP {
                return None;
            }
            step *= 2.0;
        }
    }
}

/// The bound of `r` nearer to `tau` (the one it lies beyond, when outside), as a twist.
fn nearer_bound(r: &TwistRange, tau: f64) -> f64 {
    let t = TwistRange::unwrapped(r.min, tau);
    if r.margin(tau) < 0.0 {
        r.clamp(tau)
    } else if t - r.min <= r.max - t {
        r.min
    } else {
        TwistRange::as_twist(r.max)
    }
}
