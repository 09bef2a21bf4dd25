// The margins' gradients (the reference's gradient module in f32; the twin of
// src/cpu/gradient.rs): at a smooth boundary point the inward normal carried along the
// geodesic to the limb, at a corner the direction from the corner.
#import evaluate

// ∂f/∂δ for a function of the limb with gradient `g` on the sphere: z × (R_qᵀ ∇f).
fn local_gradient(q: vec4<f32>, g: vec3<f32>) -> vec3<f32> {
    let w = quat_rotate(quat_conj(q), g);
    return vec3<f32>(-w.y, w.x, 0.0);
}

// ∂τ/∂δ of the unit quaternion q.
fn twist_derivative(q: vec4<f32>, param: u32) -> vec3<f32> {
    var out: vec3<f32>;
    for (var k = 0u; k < 3u; k++) {
        var delta = vec3<f32>(0.0);
        delta[k] = 1.0;
        let dq = 0.5 * vec4<f32>(q.w * delta + cross(q.xyz, delta), -dot(q.xyz, delta));
        if (param == AXIS_ANGLE) {
            out[k] = 2.0 * (q.w * dq.z - q.z * dq.w) / (q.z * q.z + q.w * q.w);
        } else {
            let a = q.w - q.y;
            let b = q.z - q.x;
            let c = q.y + q.w;
            let d = -(q.x + q.z);
            let da = dq.w - dq.y;
            let db = dq.z - dq.x;
            let dc = dq.y + dq.w;
            let dd = -(dq.x + dq.z);
            out[k] = (a * db - b * da) / (a * a + b * b) - (c * dd - d * dc) / (c * c + d * d);
        }
    }
    return out;
}

// Whether the limb direction d is allowed by a parameter-plane boundary.
fn curve_allows(d: vec3<f32>) -> bool {
    let p = swing_from_direction(d, parametrization());
    if (JOINT_SHAPE == SWING_ELLIPSE) {
        return ellipse_contains(p);
    }
    return polygon_contains(p);
}

fn swing_gradient(e: Evaluation) -> vec3<f32> {
    if (JOINT_SHAPE == SWING_UNLIMITED) {
        return vec3<f32>(0.0);
    }
    let d = e.direction;
    let b = e.nearest;
    let g = abs(e.swing_margin);
    let sign = select(-1.0, 1.0, e.swing_ok);
    let sc = sin_cos(g);
    var gradient: vec3<f32>;
    if (e.corner) {
        let toward = d - b * dot(d, b);
        let u = select(vec3<f32>(0.0), normalize(toward), dot(toward, toward) > 0.0);
        gradient = (-b * sc.x + u * sc.y) * sign;
    } else {
        var inward: vec3<f32>;
        if (JOINT_SHAPE == SWING_SPHERICAL_POLYGON) {
            inward = sphere_edge(e.piece / 2u).xyz;
        } else {
            var tangent: vec3<f32>;
            if (JOINT_SHAPE == SWING_ELLIPSE) {
                tangent = ellipse_frame(e.t).b1;
            } else {
                tangent = piece_frame(piece_record(e.piece), e.t).b1;
            }
            let normal = normalize(cross(b, tangent));
            inward = select(-normal, normal, curve_allows(normalize(b + normal * 1e-3)));
        }
        gradient = inward * sc.y - b * (sign * sc.x);
    }
    return local_gradient(e.q, gradient);
}

fn twist_gradient(e: Evaluation) -> vec3<f32> {
    if (JOINT_TWIST == TWIST_UNLIMITED || !(abs(e.twist_margin) < infinity())) {
        return vec3<f32>(0.0);
    }
    let range = twist_range_at(e.direction);
    let tau = e.parts.twist;
    let inside = tau >= range.min && tau <= range.max;
    let to_min = select(abs(wrap_angle(tau - range.min)), tau - range.min, inside);
    let to_max = select(abs(wrap_angle(tau - range.max)), range.max - tau, inside);
    let at_min = to_min <= to_max;
    let dtau = twist_derivative(e.q, parametrization());
    var dbound = vec3<f32>(0.0);
    if (JOINT_TWIST == TWIST_VARYING) {
        let g = twist_range_gradient(e.direction);
        dbound = local_gradient(e.q, select(g.dmax, g.dmin, at_min));
    }
    return (dtau - dbound) * select(-1.0, 1.0, at_min);
}
