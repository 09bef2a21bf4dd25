//! Twin of shaders/shared/mapped_curve.wgsl: the nearest point of an ellipse or
//! parameter-plane polygon boundary, by chord length, refining every sample interval the
//! Lipschitz bound keeps, each found point placed by bisection on the chord's derivative.

use super::joint::{Kernel, SWING_ELLIPSE};
use super::swing_twist::{AXIS_ANGLE, HALF_PI, TAU, swing_direction};
use glam::{Vec2, Vec3, Vec4};

const SAMPLE_SPACING: f32 = 0.104_719_76; // 6°
const GOLDEN_STEPS: u32 = 8;
const INV_PHI: f32 = 0.618_034;

#[derive(Clone, Copy, Debug)]
pub struct Nearest {
    pub chord: f32,
    pub point: Vec3,
    piece: u32,
    t: f32,
}

#[inline]
fn nearer(a: Nearest, b: Nearest) -> Nearest {
    if b.chord < a.chord { b } else { a }
}

fn piece_samples(speed: f32) -> u32 {
    ((speed / SAMPLE_SPACING).ceil() as u32).max(2)
}

/// The derivative of swing_direction at p along v.
fn swing_direction_derivative(p: Vec2, v: Vec2, param: u32) -> Vec3 {
    if param == AXIS_ANGLE {
        let theta = p.length();
        let t2 = theta * theta;
        let (mut k, mut m) = (1.0 - t2 / 6.0, -1.0 / 3.0 + t2 / 30.0);
        if theta > 0.05 {
            k = theta.sin() / theta;
            m = (theta * theta.cos() - theta.sin()) / (t2 * theta);
        }
        let dk = m * p.dot(v);
        return Vec3::new(dk * p.y + k * v.y, -(dk * p.x + k * v.x), -k * p.dot(v));
    }
    let beta = p.y.clamp(-HALF_PI, HALF_PI);
    let vb = if p.y.abs() >= HALF_PI { 0.0 } else { v.y };
    let (sa, ca) = p.x.sin_cos();
    let (sb, cb) = beta.sin_cos();
    Vec3::new(cb * vb, -ca * cb * v.x + sa * sb * vb, -sa * cb * v.x - ca * sb * vb)
}

impl Kernel<'_> {
    /// The ellipse is one closed piece; a polygon has one piece per edge.
    fn piece_count(&self) -> u32 {
        if self.limits.kind[1] == SWING_ELLIPSE { 1 } else { self.limits.kind[3] }
    }

    fn piece_ends(&self, piece: u32) -> Vec4 {
        let n = self.limits.kind[3];
        let a = self.swing_vertices[piece as usize].point;
        let b = self.swing_vertices[((piece + 1) % n) as usize].point;
        Vec4::new(a[0], a[1], b[0], b[1])
    }

    fn piece_speed(&self, piece: u32) -> f32 {
        if self.limits.kind[1] == SWING_ELLIPSE {
            return TAU * self.limits.swing[0].max(self.limits.swing[1]);
        }
        let e = self.piece_ends(piece);
        Vec2::new(e.x, e.y).distance(Vec2::new(e.z, e.w))
    }

    fn piece_at(&self, piece: u32, t: f32) -> Vec2 {
        if self.limits.kind[1] == SWING_ELLIPSE {
            let (s, c) = (TAU * t).sin_cos();
            return Vec2::new(self.limits.swing[0] * c, self.limits.swing[1] * s);
        }
        let e = self.piece_ends(piece);
        Vec2::new(e.x, e.y).lerp(Vec2::new(e.z, e.w), t)
    }

    fn piece_eval(&self, piece: u32, t: f32, d: Vec3) -> Nearest {
        let b = swing_direction(self.piece_at(piece, t), self.parametrization());
        Nearest { chord: (d - b).length(), point: b, piece, t }
    }

    fn piece_velocity(&self, piece: u32, t: f32) -> Vec2 {
        if self.limits.kind[1] == SWING_ELLIPSE {
            let (s, c) = (TAU * t).sin_cos();
            return TAU * Vec2::new(-self.limits.swing[0] * s, self.limits.swing[1] * c);
        }
        let e = self.piece_ends(piece);
        Vec2::new(e.z - e.x, e.w - e.y)
    }

    /// d/dt of d·b(t): positive where the chord shrinks.
    fn approach_rate(&self, piece: u32, t: f32, d: Vec3) -> f32 {
        let v = self.piece_velocity(piece, t);
        d.dot(swing_direction_derivative(self.piece_at(piece, t), v, self.parametrization()))
    }

    fn place_exactly(&self, found: Nearest, d: Vec3) -> Nearest {
        let h = 1.0 / piece_samples(self.piece_speed(found.piece)) as f32;
        let (mut lo, mut hi) = (found.t - h, found.t + h);
        if self.limits.kind[1] != SWING_ELLIPSE {
            lo = lo.max(0.0);
            hi = hi.min(1.0);
        }
        if !(self.approach_rate(found.piece, lo, d) > 0.0 && self.approach_rate(found.piece, hi, d) < 0.0) {
            return found;
        }
        for _ in 0..22 {
            let mid = 0.5 * (lo + hi);
            if self.approach_rate(found.piece, mid, d) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let placed = self.piece_eval(found.piece, 0.5 * (lo + hi), d);
        if placed.chord <= found.chord + 1e-6 { placed } else { found }
    }

    fn golden_section(&self, piece: u32, d: Vec3, lo: f32, hi: f32, mut best: Nearest, speed: f32) -> Nearest {
        let (mut lo, mut hi) = (lo, hi);
        let mut x1 = hi - INV_PHI * (hi - lo);
        let mut x2 = lo + INV_PHI * (hi - lo);
        let mut f1 = self.piece_eval(piece, x1, d);
        let mut f2 = self.piece_eval(piece, x2, d);
        for _ in 0..GOLDEN_STEPS {
            if f1.chord.min(f2.chord) - speed * (hi - lo) > best.chord {
                return best;
            }
            if f1.chord <= f2.chord {
                hi = x2;
                x2 = x1;
                f2 = f1;
                x1 = hi - INV_PHI * (hi - lo);
                f1 = self.piece_eval(piece, x1, d);
            } else {
                lo = x1;
                x1 = x2;
                f1 = f2;
                x2 = lo + INV_PHI * (hi - lo);
                f2 = self.piece_eval(piece, x2, d);
            }
        }
        best = nearer(nearer(best, f1), f2);
        best
    }

    fn refine_interval(&self, piece: u32, d: Vec3, lo: f32, hi: f32, best: Nearest, speed: f32) -> Nearest {
        let ends = nearer(self.piece_eval(piece, lo, d), self.piece_eval(piece, hi, d));
        nearer(best, self.place_exactly(self.golden_section(piece, d, lo, hi, ends, speed), d))
    }

    pub fn nearest_on_curve(&self, d: Vec3) -> Nearest {
        let mut best = Nearest { chord: 1e30, point: d, piece: 0, t: 0.0 };
        let pieces = self.piece_count();
        for p in 0..pieces {
            let n = piece_samples(self.piece_speed(p));
            for i in 0..=n {
                best = nearer(best, self.piece_eval(p, i as f32 / n as f32, d));
            }
        }
        best = self.place_exactly(best, d);
        for p in 0..pieces {
            let speed = self.piece_speed(p);
            let n = piece_samples(speed);
            let reach = speed / n as f32;
            let mut previous = self.piece_eval(p, 0.0, d);
            for i in 1..=n {
                let current = self.piece_eval(p, i as f32 / n as f32, d);
                if 0.5 * (previous.chord + current.chord - reach) <= best.chord {
                    best = self.refine_interval(p, d, (i - 1) as f32 / n as f32, i as f32 / n as f32, best, speed);
                }
                previous = current;
            }
        }
        best
    }

    #[inline]
    pub fn ellipse_contains(&self, swing: Vec2) -> bool {
        let u = swing / Vec2::new(self.limits.swing[0], self.limits.swing[1]);
        u.dot(u) <= 1.0
    }

    /// Even-odd rule.
    pub fn polygon_contains(&self, p: Vec2) -> bool {
        let n = self.limits.kind[3] as usize;
        let mut inside = false;
        for i in 0..n {
            let a = self.swing_vertices[i].point;
            let b = self.swing_vertices[(i + 1) % n].point;
            if (a[1] > p.y) != (b[1] > p.y) {
                let x = a[0] + (p.y - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
                if p.x < x {
                    inside = !inside;
                }
            }
        }
        inside
    }
}
