//! A group of orientations (the lanes' width) against an ellipse whose single-root
//! certificate holds (either parametrization) and a constant or no twist range: the
//! reference's evaluation, clamp target, inward steps and validity test in lanes, with the
//! reference's own arithmetic (`crate::lane`), and its quarter-arc Newton in lock-step.
//!
//! What each lane gives is the reference's to the bit (statuses, and the validity of a clamped
//! output, which is the reference's test run on it) or to rounding (margins and clamped
//! orientations: the same root, found by the same safeguarded Newton iteration, its steps
//! taken together). A lane is handed back to the scalar reference where that does not hold:
//! input zero, NaN or infinite; a limb, a boundary point or an output within
//! [`NEAR_SINGULAR`] of a singular direction (where the reference decomposes by its special
//! cases); a query on a symmetry plane where F vanishes at an end; Newton not done within
//! [`NEWTON_STEPS`]; a float64 clamp not valid as it stands, or a float32 clamp still outside
//! after [`F32_STEPS`] inward steps (the reference then steps it further); a valid input whose
//! float32 values are not it.

use crate::Joint;
use crate::finish::Precision;
use crate::lane::{Lane, V3};
use crate::limits::curve::quarter::QuarterArc;
use crate::limits::curve::root::{BRACKET_DONE, NEWTON_DONE};
use crate::limits::curve::swing_map::{V2, frame_lanes};
use crate::limits::{BOUNDARY_TOLERANCE, Ellipse, SwingLimit, TwistLimit, TwistRange};
use crate::math;
use crate::swing_twist::{Parametrization, compose_hemisphere, limb_direction_lanes, normalize_lanes};

/// sin² of the distance from a singular direction within which lanes are handed back (0.05
/// rad): there the decomposition's rounding grows as 1/δ and the reference takes special cases.
const NEAR_SINGULAR: f64 = 0.05 * 0.05;

/// Newton steps a lane may take (from the tabulated start it takes two or three).
const NEWTON_STEPS: usize = 12;

/// An ellipse model prepared for the lanes.
pub struct EllipseLanes<'a> {
    param: Parametrization,
    /// 1/(r + ε), as the reference's test.
    tolerant: [f64; 2],
    radii: [f64; 2],
    arc: &'a QuarterArc,
    /// The twist range, when it limits anything.
    twist: Option<[f64; 2]>,
}

/// One group evaluated: the normalized input, its limb direction, parts and verdicts.
struct Evaluated<L: Lane> {
    q: [L; 4],
    d: V3<L>,
    swing: [L; 2],
    twist: L,
    swing_in: L::Mask,
    twist_margin: L,
    twist_in: L::Mask,
    /// Lanes the kernel vouches for.
    ok: L::Mask,
}

/// What a group gives besides its values: the verdicts, as bit i for lane i, and the lanes
/// handed back to the reference.
#[derive(Clone, Copy, Debug)]
pub struct Verdicts {
    pub swing_in: u32,
    pub twist_in: u32,
    pub handed_back: u32,
}

impl Verdicts {
    fn new<L: Lane>(e: &Evaluated<L>, handed_back: L::Mask) -> Verdicts {
        Verdicts { swing_in: L::bits(e.swing_in), twist_in: L::bits(e.twist_in), handed_back: L::bits(handed_back) }
    }

    /// Lane i's status code ([`crate::Status`] as u32).
    pub fn code(&self, i: usize) -> u32 {
        (self.swing_in >> i & 1 ^ 1) | (self.twist_in >> i & 1 ^ 1) << 1
    }
}

impl<'a> EllipseLanes<'a> {
    /// The lanes for `joint`, or `None` when its model has no lane-wise form.
    pub fn new(joint: &'a Joint) -> Option<EllipseLanes<'a>> {
        let SwingLimit::Ellipse(e) = &joint.swing else { return None };
        let arc = e.arc(joint.parametrization);
        if !arc.has_single_root() {
            return None;
        }
        let twist = match &joint.twist {
            TwistLimit::Unlimited => None,
            TwistLimit::Constant(r) if r.is_full() => None,
            TwistLimit::Constant(r) => Some([r.min, r.max]),
            TwistLimit::Varying(_) => return None,
        };
        Some(EllipseLanes {
            param: joint.parametrization,
            tolerant: e.tolerant_inverse_radii(),
            radii: e.radii(),
            arc,
            twist,
        })
    }

    /// The reference's evaluation up to the nearest-point search.
    #[inline(always)]
    fn evaluate<L: Lane>(&self, raw: [L; 4]) -> Evaluated<L> {
        let zero = L::splat(0.0);
        let scale = raw[0].abs().max(raw[1].abs()).max(raw[2].abs()).max(raw[3].abs());
        // Every component finite (x·0 is NaN for NaN and ±∞, and max may drop a NaN), and
        // not all zero.
        let finite = (raw[0] * zero + raw[1] * zero + raw[2] * zero + raw[3] * zero).eq(zero);
        let usable = finite & scale.gt(zero);
        let raw = [
            L::select(usable, raw[0], zero),
            L::select(usable, raw[1], zero),
            L::select(usable, raw[2], zero),
            L::select(usable, raw[3], L::splat(1.0)),
        ];
        let q = normalize_lanes(raw, L::select(usable, scale, L::splat(1.0)));
        let [dx, dy, dz] = limb_direction_lanes(q);
        let d = V3::new(dx, dy, dz);
        let ok = usable & !self.near_singular(d);
        let (swing, twist) = self.param.decompose_lanes(q);
        let swing_in = Ellipse::contains_lanes([L::splat(self.tolerant[0]), L::splat(self.tolerant[1])], swing);
        let twist_margin = match self.twist {
            Some([lo, hi]) => TwistRange::margin_lanes(L::splat(lo), L::splat(hi), twist),
            None => L::splat(f64::INFINITY),
        };
        let twist_in = twist_margin.ge(L::splat(-BOUNDARY_TOLERANCE));
        Evaluated { q, d, swing, twist, swing_in, twist_margin, twist_in, ok }
    }

    /// Lanes whose unit direction lies within [`NEAR_SINGULAR`] of a singular direction.
    #[inline(always)]
    fn near_singular<L: Lane>(&self, d: V3<L>) -> L::Mask {
        let near = L::splat(NEAR_SINGULAR);
        match self.param {
            Parametrization::AxisAngle => d.z.lt(L::splat(0.0)) & (d.x * d.x + d.y * d.y).lt(near),
            Parametrization::EulerXy => (d.y * d.y + d.z * d.z).lt(near),
        }
    }

    /// The ellipse's frame at quarter parameters t.
    #[inline(always)]
    fn frame<L: Lane>(&self, t: L) -> [V3<L>; 3] {
        let (s, c) = math::sin_cos(t);
        let (r1, r2) = (L::splat(self.radii[0]), L::splat(self.radii[1]));
        let p = V2 { x: r1 * c, y: r2 * s };
        frame_lanes(self.param, p, V2 { x: -(r1 * s), y: r2 * c }, V2 { x: -p.x, y: -p.y })
    }

    /// The nearest boundary point to each unit direction `d` of the `active` lanes (the
    /// reference's `QuarterArc::nearest` under its certificate), and the lanes it could not
    /// vouch for.
    #[inline(always)]
    fn nearest<L: Lane>(&self, d: V3<L>, active: L::Mask) -> (V3<L>, L::Mask) {
        let zero = L::splat(0.0);
        let (flip_x, flip_y) = (d.x.lt(zero), d.y.gt(zero));
        let q = V3::new(d.x.abs(), -(d.y.abs()), d.z);
        let [first, last] = self.arc.end_frames();
        let first: [V3<L>; 3] = [V3::splat(first.b), V3::splat(first.b1), V3::splat(first.b2)];
        let last: [V3<L>; 3] = [V3::splat(last.b), V3::splat(last.b1), V3::splat(last.b2)];
        let (f0, f1) = (q.dot(first[1]), q.dot(last[1]));
        let inside_start = L::select(f0.eq(zero), q.dot(first[2]), f0);
        let inside_end = L::select(f1.eq(zero), -q.dot(last[2]), f1);
        let (falls, risen) = (inside_start.gt(zero), inside_end.lt(zero));
        let degenerate = inside_start.eq(zero) | inside_end.eq(zero) | (!falls & !risen);
        let mut failed = active & degenerate;
        // F positive all along: the end; negative all along: the start.
        let mut point = V3::select(falls, last[0], first[0]);
        let mut searching = active & !degenerate & falls & risen;
        let (mut lo, mut hi) = (zero, L::splat(self.arc.end()));
        let start = self.arc.start_lanes(q);
        let mut t = L::select(start.gt(lo) & start.lt(hi), start, L::splat(0.5) * (lo + hi));
        for _ in 0..NEWTON_STEPS {
            if !L::any(searching) {
                break;
            }
            let [b, b1, b2] = self.frame(t);
            let (rate, slope) = (q.dot(b1), q.dot(b2));
            lo = L::select(searching & rate.gt(zero), t, lo);
            hi = L::select(searching & rate.lt(zero), t, hi);
            let exact = rate.eq(zero);
            let step = -rate / slope;
            let newton = t + step;
            // |step| ≤ NEWTON_DONE·min(−F′/|b′|², 1), the reference's test, without a division.
            let speed2 = b1.dot(b1);
            let room = (slope * slope).min(-slope * speed2);
            let converged = !exact & slope.lt(zero) & (rate.abs() * speed2).le(L::splat(NEWTON_DONE) * room);
            let s = newton.max(lo).min(hi) - t;
            // The point, carried to the root by its Taylor expansion (normalized below).
            let carried = b + b1.scale(s) + b2.scale(L::splat(0.5) * s * s);
            point = V3::select(searching & exact, b, V3::select(searching & converged, carried, point));
            searching = searching & !exact & !converged;
            let inside = slope.lt(zero) & newton.gt(lo) & newton.lt(hi);
            t = L::select(searching, L::select(inside, newton, L::splat(0.5) * (lo + hi)), t);
            // A bracket closed below rounding: the reference evaluates once more there.
            let closed = searching & (hi - lo).le(L::splat(BRACKET_DONE) * (L::splat(1.0) + t.abs()));
            failed = failed | closed;
            searching = searching & !closed;
        }
        failed = failed | searching;
        let point = point.scale(L::splat(1.0) / point.length());
        let point = V3::new(L::select(flip_x, -point.x, point.x), L::select(flip_y, -point.y, point.y), point.z);
        (point, failed)
    }

    /// At boundary points `b` with swing parameters `swing`, the unit tangent towards the
    /// image of the point 1e-6 in along the ellipse's inward normal (the reference's
    /// `inside_near`), and the lanes where it is too short to tell.
    #[inline(always)]
    fn inward<L: Lane>(&self, b: V3<L>, swing: [L; 2]) -> (V3<L>, L::Mask) {
        let (r1, r2) = (L::splat(self.radii[0]), L::splat(self.radii[1]));
        let n = [-(swing[0] / (r1 * r1)), -(swing[1] / (r2 * r2))];
        let k = L::splat(1e-6) / (n[0] * n[0] + n[1] * n[1]).sqrt();
        let inside = [swing[0] + n[0] * k, swing[1] + n[1] * k];
        let [x, y, z] = limb_direction_lanes(self.param.compose_lanes(inside, L::splat(0.0)));
        let q = V3::new(x, y, z);
        let v = q - b.scale(q.dot(b));
        let length = v.length();
        (v.scale(L::splat(1.0) / length), !length.gt(L::splat(1e-12)))
    }

    /// The twist range's width, radians.
    fn twist_room(&self) -> f64 {
        self.twist.map_or(0.0, |[lo, hi]| hi - lo)
    }

    /// Classifications of a group, and the lanes left to the reference.
    #[inline(always)]
    pub fn classify<L: Lane>(&self, raw: [L; 4]) -> ([L; 2], Verdicts) {
        let e = self.evaluate(raw);
        let (b, failed) = self.nearest(e.d, e.ok);
        let distance = math::atan2(e.d.cross(b).length(), e.d.dot(b));
        let swing_margin = L::select(e.swing_in, distance, -distance);
        ([swing_margin, e.twist_margin], Verdicts::new(&e, !e.ok | failed))
    }

    /// Status codes of a group, and the lanes left to the reference.
    #[inline(always)]
    pub fn status<L: Lane>(&self, raw: [L; 4]) -> Verdicts {
        let e = self.evaluate(raw);
        Verdicts::new(&e, !e.ok)
    }

    /// Clamps of a group to `precision` (an f64 output; f32 values for F32), its status codes,
    /// and the lanes left to the reference.
    #[inline(always)]
    pub fn clamp<L: Lane>(&self, raw: [L; 4], precision: Precision) -> ([L; 4], Verdicts) {
        let e = self.evaluate(raw);
        let valid = e.swing_in & e.twist_in;
        let (b, failed) = self.nearest(e.d, e.ok & !e.swing_in);
        let mut handed_back = !e.ok | failed | (!e.swing_in & self.near_singular(b));
        // The reference's target: the boundary point's swing, or the input's; the twist kept
        // if inside, else the nearer bound.
        let from_b = self.param.swing_from_direction_lanes([b.x, b.y, b.z]);
        let swing = [L::select(e.swing_in, e.swing[0], from_b[0]), L::select(e.swing_in, e.swing[1], from_b[1])];
        let twist = match self.twist {
            Some([lo, hi]) => TwistRange::clamp_lanes(L::splat(lo), L::splat(hi), e.twist),
            None => e.twist,
        };
        let out = compose_hemisphere(self.param, swing, twist, e.q);
        let out = match precision {
            // Valid as it stands, by the reference's own test, or left to the reference.
            Precision::F64 => {
                handed_back = handed_back | (!valid & !self.valid_as_is(out));
                out
            }
            Precision::F32 => {
                let mut result = rounded_in_hemisphere(out, e.q);
                let mut accepted = valid | self.valid_as_is(result);
                // The reference's inward steps where rounding landed outside: the limb along
                // the tangent towards a point just inside, the twist off its bound (the tangent
                // only when some lane needs it).
                let mut tangent = None;
                let mut step = F32_FIRST_STEP;
                for _ in 0..F32_STEPS {
                    if !L::any(!accepted & !handed_back) {
                        break;
                    }
                    let (inward, untold) = match tangent {
                        Some(t) => t,
                        None => *tangent.insert(self.inward(b, from_b)),
                    };
                    handed_back = handed_back | (!accepted & !e.swing_in & untold);
                    let (sine, cosine) = step.sin_cos();
                    let d = b.scale(L::splat(cosine)) + inward.scale(L::splat(sine));
                    let d = d.scale(L::splat(1.0) / d.length());
                    let moved = self.param.swing_from_direction_lanes([d.x, d.y, d.z]);
                    let swing =
                        [L::select(e.swing_in, e.swing[0], moved[0]), L::select(e.swing_in, e.swing[1], moved[1])];
                    let twist = match self.twist {
                        Some([lo, hi]) => {
                            let (lo, hi, shift) =
                                (L::splat(lo), L::splat(hi), L::splat(step.min(0.5 * self.twist_room())));
                            let bound = TwistRange::clamp_lanes(lo, hi, e.twist);
                            let off = L::select(bound.eq(lo), bound + shift, bound - shift);
                            L::select(e.twist_in, e.twist, math::wrap_angle(off))
                        }
                        None => e.twist,
                    };
                    let candidate = rounded_in_hemisphere(compose_hemisphere(self.param, swing, twist, e.q), e.q);
                    let taken = !accepted & self.valid_as_is(candidate);
                    result = select4(taken, candidate, result);
                    accepted = accepted | taken;
                    step *= 2.0;
                }
                handed_back = handed_back | !accepted;
                result
            }
        };
        // A valid input comes back as it is (f32 output: as its f32 values, when they are it).
        let kept = match precision {
            Precision::F64 => raw,
            Precision::F32 => {
                let exact = round_to_f32(raw[0]).eq(raw[0])
                    & round_to_f32(raw[1]).eq(raw[1])
                    & round_to_f32(raw[2]).eq(raw[2])
                    & round_to_f32(raw[3]).eq(raw[3]);
                handed_back = handed_back | (valid & !exact);
                raw
            }
        };
        (select4(valid, kept, out), Verdicts::new(&e, handed_back))
    }

    /// Whether the reference's test finds each lane of `out` valid, the kernel vouching for it.
    #[inline(always)]
    fn valid_as_is<L: Lane>(&self, out: [L; 4]) -> L::Mask {
        let check = self.evaluate(out);
        check.ok & check.swing_in & check.twist_in
    }
}

/// The first of the f32 clamp's inward steps (2^-27 rad, the reference's), and how many
/// doublings the lanes try before handing a lane back.
const F32_FIRST_STEP: f64 = 7.450_580_596_923_828e-9;
const F32_STEPS: usize = 14;

/// `q` rounded to f32 values, turned into the hemisphere of `input` (rounding may tip an
/// output a quarter turn away out of it).
#[inline(always)]
fn rounded_in_hemisphere<L: Lane>(q: [L; 4], input: [L; 4]) -> [L; 4] {
    let r = [round_to_f32(q[0]), round_to_f32(q[1]), round_to_f32(q[2]), round_to_f32(q[3])];
    let dot = r[0] * input[0] + r[1] * input[1] + r[2] * input[2] + r[3] * input[3];
    select4(dot.lt(L::splat(0.0)), [-r[0], -r[1], -r[2], -r[3]], r)
}

/// `a` where `m`, else `b`, for each component (written out: the kernels use no closures, which
/// would not inherit their target features).
#[inline(always)]
fn select4<L: Lane>(m: L::Mask, a: [L; 4], b: [L; 4]) -> [L; 4] {
    [L::select(m, a[0], b[0]), L::select(m, a[1], b[1]), L::select(m, a[2], b[2]), L::select(m, a[3], b[3])]
}

/// Each lane rounded to the nearest f32, as f64.
#[inline(always)]
fn round_to_f32<L: Lane>(x: L) -> L {
    let mut values = [0.0; crate::lane::MAX_WIDTH];
    x.store(&mut values[..L::WIDTH]);
    for v in &mut values {
        *v = *v as f32 as f64;
    }
    L::load(&values[..L::WIDTH])
}
