// Stage: classify a chunk of orientations with the margins' gradients.
#import gradient

struct GradientRow {
    word: u32,
    unused: u32,
    swing_margin: f32,
    twist_margin: f32,
    swing_gradient: vec4<f32>,
    twist_gradient: vec4<f32>,
}

@group(0) @binding(3) var<storage, read> orientations: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read_write> rows: array<GradientRow>;

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if (i >= arrayLength(&orientations)) {
        return;
    }
    let e = evaluate(orientations[i]);
    if (e.status == STATUS_INVALID) {
        rows[i] = GradientRow(STATUS_INVALID, 0u, e.swing_margin, e.twist_margin, vec4<f32>(not_a_number()), vec4<f32>(not_a_number()));
        return;
    }
    let word = e.status | select(0u, WORD_SINGULAR, e.singular) | select(0u, WORD_CORNER, e.corner);
    rows[i] = GradientRow(word, 0u, e.swing_margin, e.twist_margin, vec4<f32>(swing_gradient(e), 0.0), vec4<f32>(twist_gradient(e), 0.0));
}
