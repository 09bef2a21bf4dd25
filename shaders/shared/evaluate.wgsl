// Classification of one orientation; the twin of Joint::evaluate in src/joint.rs.
#import quat
#import swing_twist
#import joint
#import curve
#import spherical_polygon
#import twist

const BOUNDARY_TOLERANCE: f32 = 1e-12;
const SINGULAR_BAND: f32 = 1e-6;
const STATUS_VALID: u32 = 0u;
const STATUS_SWING_OUT: u32 = 1u;
const STATUS_TWIST_OUT: u32 = 2u;
const STATUS_BOTH_OUT: u32 = 3u;
const STATUS_INVALID: u32 = 4u;

struct Evaluation {
    status: u32,
    singular: bool,
    swing_margin: f32,
    twist_margin: f32,
    // For clamp: the unit quaternion, its parts, limb direction, nearest swing boundary point.
    q: vec4<f32>,
    parts: SwingTwist,
    direction: vec3<f32>,
    nearest: vec3<f32>,
}

fn infinity() -> f32 {
    return bitcast<f32>(0x7f800000u);
}

fn not_a_number() -> f32 {
    return bitcast<f32>(0x7fc00000u);
}

fn evaluate(raw: vec4<f32>) -> Evaluation {
    var e: Evaluation;
    if (!quat_is_usable(raw)) {
        e.status = STATUS_INVALID;
        e.singular = false;
        e.swing_margin = not_a_number();
        e.twist_margin = not_a_number();
        return e;
    }
    let scaled = quat_prescale(raw);
    let param = parametrization();
    e.q = normalize(scaled);
    e.parts = decompose(scaled, param);
    e.direction = normalize(quat_rotate(e.q, vec3<f32>(0.0, 0.0, 1.0)));
    e.nearest = e.direction;
    e.swing_margin = infinity();
    let shape = JOINT_SHAPE;
    if (shape == SWING_ELLIPSE || shape == SWING_POLYGON) {
        let found = nearest_on_curve(e.direction);
        e.nearest = found.point;
        let distance = great_circle_angle(e.direction, found.point);
        let inside = select(polygon_contains(e.parts.swing), ellipse_contains(e.parts.swing), shape == SWING_ELLIPSE);
        e.swing_margin = select(-distance, distance, inside);
    } else if (shape == SWING_SPHERICAL_POLYGON) {
        let found = spherical_polygon_nearest(e.direction);
        e.nearest = found.point;
        e.swing_margin = select(-found.distance, found.distance, found.inside);
    }
    e.twist_margin = infinity();
    if (JOINT_TWIST != TWIST_UNLIMITED) {
        e.twist_margin = twist_margin(e.parts.twist, twist_range_at(e.direction), infinity());
    }
    let swing_ok = e.swing_margin >= -BOUNDARY_TOLERANCE;
    let twist_ok = e.twist_margin >= -BOUNDARY_TOLERANCE;
    e.status = select(select(STATUS_BOTH_OUT, STATUS_SWING_OUT, twist_ok), select(STATUS_TWIST_OUT, STATUS_VALID, twist_ok), swing_ok);
    e.singular = singularity_distance(e.direction, param) < SINGULAR_BAND;
    return e;
}

// The status alone, the twin of Joint::status_only: the swing by its shape's direct test, no
// nearest-point search. It equals evaluate's status except within BOUNDARY_TOLERANCE outside
// a parameter-plane boundary.
fn evaluate_status(raw: vec4<f32>) -> u32 {
    if (!quat_is_usable(raw)) {
        return STATUS_INVALID;
    }
    let scaled = quat_prescale(raw);
    let param = parametrization();
    let parts = decompose(scaled, param);
    let direction = normalize(quat_rotate(normalize(scaled), vec3<f32>(0.0, 0.0, 1.0)));
    var swing_ok = true;
    let shape = JOINT_SHAPE;
    if (shape == SWING_ELLIPSE) {
        swing_ok = ellipse_contains(parts.swing);
    } else if (shape == SWING_POLYGON) {
        swing_ok = polygon_contains(parts.swing);
    } else if (shape == SWING_SPHERICAL_POLYGON) {
        swing_ok = spherical_polygon_nearest(direction).inside;
    }
    var twist_ok = true;
    if (JOINT_TWIST != TWIST_UNLIMITED) {
        twist_ok = twist_margin(parts.twist, twist_range_at(direction), infinity()) >= -BOUNDARY_TOLERANCE;
    }
    return select(select(STATUS_BOTH_OUT, STATUS_SWING_OUT, twist_ok), select(STATUS_TWIST_OUT, STATUS_VALID, twist_ok), swing_ok);
}
