// Nearest point of an ellipse or parameter-plane polygon boundary, mapped onto the sphere, by
// chord length, as the f64 reference (src/limits/mapped_curve.rs) does: every sample interval
// that the Lipschitz bound cannot rule out is refined. In f32 the chord is too flat at its
// minimum to place the point closer than about 1e-4, so each point found is then placed by
// bisection on the sign of the chord's derivative, which is well-conditioned there.
#import swing_twist
#import joint

const SAMPLE_SPACING: f32 = 0.104719755; // 6°
const GOLDEN_STEPS: u32 = 8u;            // into the basin; place_exactly does the rest
const INV_PHI: f32 = 0.618033988749895;

struct Nearest {
    chord: f32,
    point: vec3<f32>,
    piece: u32,
    t: f32,
}

fn nearer(a: Nearest, b: Nearest) -> Nearest {
    if (b.chord < a.chord) {
        return b;
    }
    return a;
}

// The ellipse is one closed piece; a polygon has one piece per edge.
fn piece_count() -> u32 {
    return select(limits.kind.w, 1u, limits.kind.y == SWING_ELLIPSE);
}

fn piece_ends(piece: u32) -> vec4<f32> {
    let n = limits.kind.w;
    return vec4<f32>(swing_vertices[piece].point.xy, swing_vertices[(piece + 1u) % n].point.xy);
}

// Upper bound of the parameter-plane speed |dp/dt|.
fn piece_speed(piece: u32) -> f32 {
    if (limits.kind.y == SWING_ELLIPSE) {
        return TAU * max(limits.swing.x, limits.swing.y);
    }
    let ends = piece_ends(piece);
    return distance(ends.xy, ends.zw);
}

fn piece_at(piece: u32, t: f32) -> vec2<f32> {
    if (limits.kind.y == SWING_ELLIPSE) {
        let a = TAU * t;
        return limits.swing.xy * vec2<f32>(cos(a), sin(a));
    }
    let ends = piece_ends(piece);
    return mix(ends.xy, ends.zw, t);
}

fn piece_eval(piece: u32, t: f32, d: vec3<f32>) -> Nearest {
    let b = swing_direction(piece_at(piece, t), parametrization());
    return Nearest(length(d - b), b, piece, t);
}

// dp/dt.
fn piece_velocity(piece: u32, t: f32) -> vec2<f32> {
    if (limits.kind.y == SWING_ELLIPSE) {
        let a = TAU * t;
        return TAU * limits.swing.xy * vec2<f32>(-sin(a), cos(a));
    }
    let ends = piece_ends(piece);
    return ends.zw - ends.xy;
}

// The derivative of swing_direction at p along v.
fn swing_direction_derivative(p: vec2<f32>, v: vec2<f32>, param: u32) -> vec3<f32> {
    if (param == AXIS_ANGLE) {
        let theta = length(p);
        let t2 = theta * theta;
        // k = sin θ/θ and m = (θ cos θ − sin θ)/θ³, by their series where they cancel.
        var k = 1.0 - t2 / 6.0;
        var m = -1.0 / 3.0 + t2 / 30.0;
        if (theta > 0.05) {
            k = sin(theta) / theta;
            m = (theta * cos(theta) - sin(theta)) / (t2 * theta);
        }
        let dk = m * dot(p, v);
        return vec3<f32>(dk * p.y + k * v.y, -(dk * p.x + k * v.x), -k * dot(p, v));
    }
    let beta = clamp(p.y, -HALF_PI, HALF_PI);
    let vb = select(v.y, 0.0, abs(p.y) >= HALF_PI);
    let sa = sin(p.x);
    let ca = cos(p.x);
    let sb = sin(beta);
    let cb = cos(beta);
    return vec3<f32>(cb * vb, -ca * cb * v.x + sa * sb * vb, -sa * cb * v.x - ca * sb * vb);
}

// d/dt of d·b(t): positive where the chord shrinks.
fn approach_rate(piece: u32, t: f32, d: vec3<f32>) -> f32 {
    let v = piece_velocity(piece, t);
    return dot(d, swing_direction_derivative(piece_at(piece, t), v, parametrization()));
}

// Bisection on the approach rate about a found point, within one sample interval each side
// (ellipse: periodic; polygon edge: within the edge).
fn place_exactly(found: Nearest, d: vec3<f32>) -> Nearest {
    let h = 1.0 / f32(piece_samples(piece_speed(found.piece)));
    var lo = found.t - h;
    var hi = found.t + h;
    if (limits.kind.y != SWING_ELLIPSE) {
        lo = max(lo, 0.0);
        hi = min(hi, 1.0);
    }
    if (!(approach_rate(found.piece, lo, d) > 0.0 && approach_rate(found.piece, hi, d) < 0.0)) {
        return found;
    }
    for (var step = 0u; step < 22u; step++) {
        let mid = 0.5 * (lo + hi);
        if (approach_rate(found.piece, mid, d) > 0.0) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let placed = piece_eval(found.piece, 0.5 * (lo + hi), d);
    if (placed.chord <= found.chord + 1e-6) {
        return placed;
    }
    return found;
}

fn piece_samples(speed: f32) -> u32 {
    return max(2u, u32(ceil(speed / SAMPLE_SPACING)));
}

fn golden_section(piece: u32, d: vec3<f32>, lo_in: f32, hi_in: f32, best_in: Nearest, speed: f32) -> Nearest {
    var lo = lo_in;
    var hi = hi_in;
    var best = best_in;
    var x1 = hi - INV_PHI * (hi - lo);
    var x2 = lo + INV_PHI * (hi - lo);
    var f1 = piece_eval(piece, x1, d);
    var f2 = piece_eval(piece, x2, d);
    for (var step = 0u; step < GOLDEN_STEPS; step++) {
        if (min(f1.chord, f2.chord) - speed * (hi - lo) > best.chord) {
            return best;
        }
        if (f1.chord <= f2.chord) {
            hi = x2;
            x2 = x1;
            f2 = f1;
            x1 = hi - INV_PHI * (hi - lo);
            f1 = piece_eval(piece, x1, d);
        } else {
            lo = x1;
            x1 = x2;
            f1 = f2;
            x2 = lo + INV_PHI * (hi - lo);
            f2 = piece_eval(piece, x2, d);
        }
    }
    return nearer(nearer(best, f1), f2);
}

// The nearest point of this piece over [lo, hi], placed exactly, or `best` if nearer. The
// search starts from the interval's own ends, so that a minimum on this piece next to a
// vertex is placed even when the vertex itself, reached along the other piece, is the best so
// far.
fn refine_interval(piece: u32, d: vec3<f32>, lo: f32, hi: f32, best: Nearest, speed: f32) -> Nearest {
    let ends = nearer(piece_eval(piece, lo, d), piece_eval(piece, hi, d));
    return nearer(best, place_exactly(golden_section(piece, d, lo, hi, ends, speed), d));
}

// As the reference: sample every piece for the best sample, then refine every sample interval
// whose Lipschitz lower bound does not exceed the best chord so far (the global minimum lies
// in one of them).
fn nearest_on_curve(d: vec3<f32>) -> Nearest {
    var best = Nearest(1e30, d, 0u, 0.0);
    let pieces = piece_count();
    for (var p = 0u; p < pieces; p++) {
        let n = piece_samples(piece_speed(p));
        for (var i = 0u; i <= n; i++) {
            best = nearer(best, piece_eval(p, f32(i) / f32(n), d));
        }
    }
    best = place_exactly(best, d);
    for (var p = 0u; p < pieces; p++) {
        let speed = piece_speed(p);
        let n = piece_samples(speed);
        let reach = speed / f32(n);
        var previous = piece_eval(p, 0.0, d);
        for (var i = 1u; i <= n; i++) {
            let current = piece_eval(p, f32(i) / f32(n), d);
            if (0.5 * (previous.chord + current.chord - reach) <= best.chord) {
                best = refine_interval(p, d, f32(i - 1u) / f32(n), f32(i) / f32(n), best, speed);
            }
            previous = current;
        }
    }
    return best;
}

fn ellipse_contains(swing: vec2<f32>) -> bool {
    let u = swing / limits.swing.xy;
    return dot(u, u) <= 1.0;
}

// Even-odd rule.
fn polygon_contains(p: vec2<f32>) -> bool {
    let n = limits.kind.w;
    var inside = false;
    for (var i = 0u; i < n; i++) {
        let a = swing_vertices[i].point.xy;
        let b = swing_vertices[(i + 1u) % n].point.xy;
        if ((a.y > p.y) != (b.y > p.y)) {
            let x = a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x);
            if (p.x < x) {
                inside = !inside;
            }
        }
    }
    return inside;
}
