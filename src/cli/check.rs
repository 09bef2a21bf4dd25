//! `swingtwist check` (a joint definition validated and summarized) and `swingtwist presets`.

use anyhow::Result;
use serde_json::json;
use swingtwist::Joint;
use swingtwist::limits::{SwingLimit, TwistLimit};

/// Lists the presets.
pub fn presets() -> Result<()> {
    for name in swingtwist::presets::names() {
        let joint = Joint::load(name)?;
        println!("{name:24} {}", joint.name);
    }
    Ok(())
}

/// Validates joint `name` and summarizes its limits.
pub fn run(name: &str, as_json: bool) -> Result<()> {
    let joint = Joint::load(name)?;
    let param = joint.parametrization;
    let area = joint.swing_area();
    let params = match param {
        swingtwist::Parametrization::AxisAngle => ["sx", "sy"],
        swingtwist::Parametrization::EulerXy => ["alpha", "beta"],
    };
    let (swing, swing_text) = match &joint.swing {
        SwingLimit::Unlimited => (json!({"shape": "unlimited"}), "unlimited".to_string()),
        SwingLimit::Ellipse(e) => {
            let [r1, r2] = e.radii().map(swingtwist::numbers::degrees);
            let text = format!("ellipse, radii {r1}° ({}) × {r2}° ({})", params[0], params[1]);
            (json!({"shape": "ellipse", "radii_deg": [r1, r2]}), text)
        }
        SwingLimit::Polygon(p) => {
            let n = p.vertices().count();
            let text = format!("polygon of {n} vertices in the ({}, {}) plane", params[0], params[1]);
            (json!({"shape": "polygon", "vertices": n}), text)
        }
        SwingLimit::SphericalPolygon(p) => {
            let n = p.vertices().len();
            (json!({"shape": "spherical-polygon", "vertices": n}), format!("spherical polygon of {n} vertices"))
        }
    };
    let (twist, twist_text) = match &joint.twist {
        TwistLimit::Unlimited => (json!({"kind": "unlimited"}), "unlimited".to_string()),
        TwistLimit::Constant(r) => {
            let (lo, hi) = (swingtwist::numbers::degrees(r.min), swingtwist::numbers::degrees(r.max));
            let text = format!("constant, {lo}° to {hi}° ({:.3}° range)", hi - lo);
            (json!({"kind": "constant", "min_deg": lo, "max_deg": hi, "range_deg": hi - lo}), text)
        }
        TwistLimit::Varying(v) => {
            let widths: Vec<f64> =
                v.samples().iter().map(|s| swingtwist::numbers::degrees(s.range.max - s.range.min)).collect();
            let lo = widths.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = widths.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let samples = match widths.len() {
                1 => "1 sample".to_string(),
                n => format!("{n} samples"),
            };
            let text = format!("varying with the swing, {samples}, ranges {lo:.3}° to {hi:.3}°");
            (json!({"kind": "varying", "samples": widths.len(), "range_deg_min": lo, "range_deg_max": hi}), text)
        }
    };
    let warnings = joint.warnings();
    let fraction = area / (4.0 * std::f64::consts::PI);
    if as_json {
        let summary = json!({
            "name": joint.name, "parametrization": param.name(), "swing": swing,
            "swing_area_sr": area, "swing_area_fraction": fraction, "twist": twist, "warnings": warnings,
        });
        println!("{summary}");
        return Ok(());
    }
    println!("{}: a valid joint definition", joint.name);
    println!("  parametrization: {}", param.name());
    println!("  swing: {swing_text}");
    println!("  swing region area: {area:.6} sr ({:.3}% of the sphere)", 100.0 * fraction);
    println!("  twist: {twist_text}");
    for w in &warnings {
        println!("  warning: {w}");
    }
    Ok(())
}
