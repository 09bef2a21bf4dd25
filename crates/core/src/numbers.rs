//! Numbers as people read them back: the shortest text that parses to the same f64, and angles
//! in degrees as short as the joint file's own.

/// The shortest decimal text that reads back to `x` exactly: plain digits, or an exponent
/// form where that is shorter (1e-320 rather than 324 digits).
/// Negative zero is written `0`: the sign of a zero means nothing in an orientation or an
/// angle, and `-0` in a file reads as a mistake.
pub fn shortest(x: f64) -> String {
    let x = if x == 0.0 { 0.0 } else { x };
    let (plain, exponent) = (format!("{x}"), format!("{x:e}"));
    if exponent.len() < plain.len() { exponent } else { plain }
}

/// [`shortest`] for a float32 value: the fewest digits that read back to the same f32 (a
/// float32 clamp's 0.70710677, not its widening's 0.7071067690849304).
pub fn shortest_f32(x: f32) -> String {
    let x = if x == 0.0 { 0.0 } else { x };
    let (plain, exponent) = (format!("{x}"), format!("{x:e}"));
    if exponent.len() < plain.len() { exponent } else { plain }
}

/// The angle `radians` in degrees, with the fewest significant digits whose conversion back
/// to radians gives `radians` again: 60 for a joint file's `60.0`, not 59.99999999999999.
pub fn degrees(radians: f64) -> f64 {
    let exact = radians.to_degrees();
    if !exact.is_finite() {
        return exact;
    }
    (0..17)
        .filter_map(|digits| format!("{exact:.digits$e}").parse::<f64>().ok())
        .find(|d| d.to_radians() == radians)
        .unwrap_or(exact)
}
