// Stage: clamp a chunk of orientations to the nearest valid ones; the twin of Joint::clamp.
#import evaluate

@group(0) @binding(3) var<storage, read> orientations: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read_write> clamped: array<vec4<f32>>;

fn clamp_one(raw: vec4<f32>) -> vec4<f32> {
    let e = evaluate(raw);
    if (e.status == STATUS_VALID) {
        return raw;
    }
    if (e.status == STATUS_INVALID) {
        return vec4<f32>(not_a_number());
    }
    let param = parametrization();
    var swing = e.parts.swing;
    var direction = e.direction;
    if (e.swing_margin < -BOUNDARY_TOLERANCE) {
        direction = e.nearest;
        swing = swing_from_direction(direction, param);
    }
    var twist = e.parts.twist;
    if (JOINT_TWIST != TWIST_UNLIMITED) {
        twist = twist_clamp(twist, twist_range_at(direction));
    }
    let out = compose(SwingTwist(swing, twist), param);
    return select(out, -out, dot(out, e.q) < 0.0);
}

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if (i >= arrayLength(&orientations)) {
        return;
    }
    clamped[i] = clamp_one(orientations[i]);
}
