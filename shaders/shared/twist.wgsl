// Twist limits; the twin of src/limits/twist.rs.
#import swing_twist
#import joint

struct TwistRange {
    min: f32,
    max: f32,
}

fn circular_distance(a: f32, b: f32) -> f32 {
    let d = abs(wrap_angle(a - b));
    return d;
}

fn twist_range_at(d: vec3<f32>) -> TwistRange {
    if (JOINT_TWIST == TWIST_CONSTANT) {
        return TwistRange(limits.twist.x, limits.twist.y);
    }
    var wsum = 0.0;
    var lo = 0.0;
    var hi = 0.0;
    for (var i = 0u; i < limits.counts.x; i++) {
        let s = twist_samples[i];
        let angle = great_circle_angle(d, s.direction.xyz);
        if (angle < SAMPLE_SNAP) {
            return TwistRange(s.range.x, s.range.y);
        }
        let w = 1.0 / (angle * angle);
        wsum += w;
        lo += w * s.range.x;
        hi += w * s.range.y;
    }
    return TwistRange(lo / wsum, hi / wsum);
}

fn twist_is_full(r: TwistRange) -> bool {
    return r.max - r.min >= TAU - 1e-6;
}

fn twist_margin(tau: f32, r: TwistRange, unlimited: f32) -> f32 {
    if (twist_is_full(r)) {
        return unlimited;
    }
    if (tau >= r.min && tau <= r.max) {
        return min(tau - r.min, r.max - tau);
    }
    return -min(circular_distance(tau, r.min), circular_distance(tau, r.max));
}

fn twist_clamp(tau: f32, r: TwistRange) -> f32 {
    if (twist_is_full(r) || (tau >= r.min && tau <= r.max)) {
        return tau;
    }
    return select(r.max, r.min, circular_distance(tau, r.min) < circular_distance(tau, r.max));
}
