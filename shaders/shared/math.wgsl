// atan2 to about 1e-7 rad on every adapter: WGSL lets built-in atan2 be off by 4096 ULP, and
// software adapters use that room.

const ATAN_PI: f32 = 3.14159265358979;

// atan(z) for z in [0, 1]: shifted to |u| ≤ tan(π/8) about π/4 when large, then the Taylor
// series to u^15 (the first term left out is below 2e-8 there).
fn atan_unit(z: f32) -> f32 {
    let large = z > 0.41421356;
    let u = select(z, (z - 1.0) / (z + 1.0), large);
    let u2 = u * u;
    var p = -1.0 / 15.0;
    p = p * u2 + 1.0 / 13.0;
    p = p * u2 - 1.0 / 11.0;
    p = p * u2 + 1.0 / 9.0;
    p = p * u2 - 1.0 / 7.0;
    p = p * u2 + 1.0 / 5.0;
    p = p * u2 - 1.0 / 3.0;
    p = p * u2 + 1.0;
    return select(0.0, 0.25 * ATAN_PI, large) + u * p;
}

fn atan2_accurate(y: f32, x: f32) -> f32 {
    let ax = abs(x);
    let ay = abs(y);
    let big = max(ax, ay);
    if (big == 0.0) {
        return select(0.0, ATAN_PI, x < 0.0 || bitcast<u32>(x) == 0x80000000u) * select(1.0, -1.0, bitcast<u32>(y) >= 0x80000000u);
    }
    var a = atan_unit(min(ax, ay) / big);
    a = select(a, 0.5 * ATAN_PI - a, ay > ax);
    a = select(a, ATAN_PI - a, x < 0.0);
    return select(a, -a, y < 0.0);
}
