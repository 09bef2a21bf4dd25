//! What the commands print: status counts and the run's own keys in one JSON object on
//! standard output, and the stress report's table.

use serde_json::{Value, json};
use std::path::Path;
use std::time::Instant;
use swingtwist::Joint;
use swingtwist::evaluator::Evaluator;

/// Adds what every run reports (`device`, `adapter`, `cpu_path`, `elapsed_s`) to `summary` and
/// prints it.
pub fn print_run(mut summary: Value, evaluator: &Evaluator, started: Instant) {
    evaluator.report_run(&mut summary, started);
    println!("{summary}");
}

/// A batch's summary: its counts, the joint, the paths read and written, and the run's keys;
/// on standard error where the output went to standard output.
pub fn print_batch(
    mut summary: Value,
    joint: &Joint,
    [input, output]: [&Path; 2],
    evaluator: &Evaluator,
    started: Instant,
) {
    summary["joint"] = json!(joint.name);
    summary["input"] = json!(input.display().to_string());
    summary["output"] = json!(output.display().to_string());
    evaluator.report_run(&mut summary, started);
    if output == Path::new("-") {
        eprintln!("{summary}");
    } else {
        println!("{summary}");
    }
}

/// The stress report (`stress`'s JSON) as a table.
pub fn print_stress_table(report: &Value) {
    let device = report["device"].as_str().unwrap_or("");
    let place = match (report["adapter"].as_str(), device) {
        (Some(adapter), _) => adapter.to_string(),
        (None, "cpu") => format!("the fast CPU path, {}", report["cpu_path"].as_str().unwrap_or("")),
        (None, _) => "the f64 reference".to_string(),
    };
    println!(
        "joint: {}\ndevice: {device} ({place})\nband: {:e} rad\n",
        report["joint"].as_str().unwrap_or(""),
        report["band"].as_f64().unwrap_or(0.0)
    );
    println!(
        "{:<44} {:>8} {:>17} {:>8} {:>9} {:>10} {:>10} {:>10} {:>8}",
        "family", "count", "agree outside", "in band", "disagree", "Δ swing", "Δ twist", "Δ clamp", "time s"
    );
    for row in report["families"].as_array().into_iter().flatten() {
        let n = |k: &str| row[k].as_u64().unwrap_or(0);
        let f = |k: &str| row[k].as_f64().unwrap_or(0.0);
        // A difference of exactly zero as `0`, not `0.00e0`.
        let difference = |k: &str| if f(k) == 0.0 { "0".to_string() } else { format!("{:.2e}", f(k)) };
        println!(
            "{:<44} {:>8} {:>17} {:>8} {:>9} {:>10} {:>10} {:>10} {:>8.2}",
            row["family"].as_str().unwrap_or(""),
            n("samples"),
            format!("{}/{}", n("outside_band_agree"), n("outside_band")),
            n("in_band"),
            n("in_band_disagreements"),
            difference("max_swing_margin_diff"),
            difference("max_twist_margin_diff"),
            difference("max_clamp_diff"),
            f("total_s")
        );
        for example in row["examples"].as_array().into_iter().flatten() {
            println!("    fails: {}", example.as_str().unwrap_or(""));
        }
    }
}
