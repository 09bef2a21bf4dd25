//! What the commands print: status counts and the run's own keys in one JSON object on
//! standard output, and the stress report's table.

use serde_json::{Value, json};
use std::time::Instant;
use swingtwist::Joint;
use swingtwist::evaluator::Evaluator;

/// Adds what every run reports (`device`, `adapter`, `cpu_path`, `elapsed_s`) to `summary` and
/// prints it.
pub fn print_run(mut summary: Value, evaluator: &Evaluator, started: Instant) {
    evaluator.report_run(&mut summary, started);
    println!("{summary}");
}

/// A batch's summary: its counts, the joint, and the run's keys.
pub fn print_batch(mut summary: Value, joint: &Joint, evaluator: &Evaluator, started: Instant) {
    summary["joint"] = json!(joint.name);
    print_run(summary, evaluator, started);
}

/// The stress report (`stress`'s JSON) as a table.
pub fn print_stress_table(report: &Value) {
    println!(
        "joint: {}\ndevice: {} ({})\nband: {:e} rad\n",
        report["joint"].as_str().unwrap_or(""),
        report["device"].as_str().unwrap_or(""),
        report["adapter"].as_str().unwrap_or("f64 reference"),
        report["band"].as_f64().unwrap_or(0.0)
    );
    println!(
        "{:<44} {:>8} {:>17} {:>8} {:>9} {:>10} {:>10} {:>10} {:>8}",
        "family", "count", "agree outside", "in band", "disagree", "Δ swing", "Δ twist", "Δ clamp", "time s"
    );
    for row in report["families"].as_array().into_iter().flatten() {
        let n = |k: &str| row[k].as_u64().unwrap_or(0);
        let f = |k: &str| row[k].as_f64().unwrap_or(0.0);
        println!(
            "{:<44} {:>8} {:>17} {:>8} {:>9} {:>10.2e} {:>10.2e} {:>10.2e} {:>8.2}",
            row["family"].as_str().unwrap_or(""),
            n("count"),
            format!("{}/{}", n("outside_band_agree"), n("outside_band")),
            n("in_band"),
            n("in_band_disagreements"),
            f("max_swing_margin_diff"),
            f("max_twist_margin_diff"),
            f("max_clamp_diff"),
            f("total_s")
        );
        for example in row["examples"].as_array().into_iter().flatten() {
            println!("    fails: {}", example.as_str().unwrap_or(""));
        }
    }
}
