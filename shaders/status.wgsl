// Stage: the status of each orientation of a chunk, without margins, and its singular flag:
// status | singular << 8.
#import evaluate

@group(0) @binding(3) var<storage, read> orientations: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read_write> statuses: array<u32>;

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if (i >= arrayLength(&orientations)) {
        return;
    }
    let raw = orientations[i];
    let status = evaluate_status(raw);
    var singular = 0u;
    if (status != STATUS_INVALID) {
        let q = normalize(quat_prescale(raw));
        singular = select(0u, 1u, singularity_distance(quat_rotate(q, vec3<f32>(0.0, 0.0, 1.0)), parametrization()) < SINGULAR_BAND);
    }
    statuses[i] = status | (singular << 8u);
}
