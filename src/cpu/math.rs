//! Twin of shaders/shared/math.wgsl: atan2 to about 1e-7 rad.

pub const ATAN_PI: f32 = std::f32::consts::PI;

/// atan(z) for z in [0, 1]: shifted to |u| ≤ tan(π/8) about π/4 when large, then the Taylor
/// series to u^15. Branch-free (the shift is a select), so lane loops vectorize it.
#[inline(always)]
pub fn atan_unit(z: f32) -> f32 {
    let large = z > 0.414_213_57;
    let u = if large { (z - 1.0) / (z + 1.0) } else { z };
    let u2 = u * u;
    let mut p = -1.0 / 15.0;
    p = p * u2 + 1.0 / 13.0;
    p = p * u2 - 1.0 / 11.0;
    p = p * u2 + 1.0 / 9.0;
    p = p * u2 - 1.0 / 7.0;
    p = p * u2 + 1.0 / 5.0;
    p = p * u2 - 1.0 / 3.0;
    p = p * u2 + 1.0;
    (if large { 0.25 * ATAN_PI } else { 0.0 }) + u * p
}

#[inline]
pub fn atan2_accurate(y: f32, x: f32) -> f32 {
    let (ax, ay) = (x.abs(), y.abs());
    let big = ax.max(ay);
    if big == 0.0 {
        let a = if x < 0.0 || x.to_bits() == 0x8000_0000 { ATAN_PI } else { 0.0 };
        return if y.to_bits() >= 0x8000_0000 { -a } else { a };
    }
    let mut a = atan_unit(ax.min(ay) / big);
    if ay > ax {
        a = 0.5 * ATAN_PI - a;
    }
    if x < 0.0 {
        a = ATAN_PI - a;
    }
    if y < 0.0 { -a } else { a }
}
