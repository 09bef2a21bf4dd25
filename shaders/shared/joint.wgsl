// The joint's limits, laid out as src/gpu/layout.rs lays them out.

const SWING_UNLIMITED: u32 = 0u;
const SWING_ELLIPSE: u32 = 1u;
const SWING_POLYGON: u32 = 2u;
const SWING_SPHERICAL_POLYGON: u32 = 3u;
const TWIST_UNLIMITED: u32 = 0u;
const TWIST_CONSTANT: u32 = 1u;
const TWIST_VARYING: u32 = 2u;

struct JointLimits {
    // parametrization, swing shape, twist kind, swing vertex count
    kind: vec4<u32>,
    // twist sample count, unused ×3
    counts: vec4<u32>,
    // ellipse radii (rad), unused ×2
    swing: vec4<f32>,
    // constant twist min, max (rad), unused ×2
    twist: vec4<f32>,
}

// Parameter-plane polygons: point.xy = swing parameters. Spherical polygons: point.xyz = unit
// vertex, normal.xyz = unit normal of the edge to the next vertex, normal.w = turning angle.
struct SwingVertex {
    point: vec4<f32>,
    normal: vec4<f32>,
}

// direction.xyz = unit limb direction; range.xy = twist min, max (rad).
struct TwistSample {
    direction: vec4<f32>,
    range: vec4<f32>,
}

@group(0) @binding(0) var<uniform> limits: JointLimits;
@group(0) @binding(1) var<storage, read> swing_vertices: array<SwingVertex>;
@group(0) @binding(2) var<storage, read> twist_samples: array<TwistSample>;

fn parametrization() -> u32 {
    return limits.kind.x;
}
