//! `swingtwist stress`: adversarial orientation families on a device against the reference.

use super::args::DeviceArgs;
use super::evaluator;
use anyhow::{Context, Result, bail};
use serde_json::{Value, json};
use std::io::IsTerminal;
use std::time::Instant;
use swingtwist::Joint;
use swingtwist::evaluator::Evaluator;
use swingtwist::finish::Precision;

/// Runs the stress families on the device and compares them with the reference.
pub fn run(
    joint: &str,
    samples: usize,
    seed: u64,
    json_out: bool,
    device: &DeviceArgs,
    planted_fault: Option<&str>,
) -> Result<()> {
    use swingtwist::cpu::{TwinFault, TwinFaults};
    use swingtwist::stress::{BAND, families};
    if samples == 0 {
        bail!("--samples 0: give at least one orientation per family");
    }
    let joint = Joint::load(joint)?;
    let evaluator = match planted_fault {
        None => evaluator(device)?,
        Some(name) => {
            let fault = TwinFault::named(name).with_context(|| {
                let names: Vec<String> = TwinFault::ALL.iter().map(|f| format!("{f:?}")).collect();
                format!("--planted-fault {name}: no such fault (one of {})", names.join(", "))
            })?;
            Evaluator::on_twin(TwinFaults::of(&[fault]))
        }
    };
    let mut rows = Vec::new();
    let mut failures = 0;
    for family in families(&joint, samples, seed) {
        let started = Instant::now();
        let classified = evaluator.classify_slice(&joint, &family.quats)?;
        let clamped = evaluator.clamp_slice(&joint, &family.quats, Precision::F64)?;
        let device_s = started.elapsed().as_secs_f64();
        let a = swingtwist::stress::compare(&joint, &family.quats, &classified, Some(&clamped));
        failures += a.failures;
        if !json_out && std::io::stderr().is_terminal() {
            eprintln!("{}: {} orientations, {:.2} s", family.name, a.samples, started.elapsed().as_secs_f64());
        }
        rows.push(json!({
            "family": family.name, "count": a.samples,
            "outside_band": a.outside_band, "outside_band_agree": a.outside_band_agree,
            "in_band": a.in_band, "in_band_disagreements": a.in_band_disagreements,
            "singular": a.singular, "max_swing_margin_diff": a.worst_swing_margin,
            "max_twist_margin_diff": a.worst_twist_margin, "max_clamp_diff": a.worst_clamp,
            "non_unique_clamps": a.non_unique_clamps, "failures": a.failures, "examples": a.examples,
            "device_s": device_s, "total_s": started.elapsed().as_secs_f64(),
        }));
    }
    let report = json!({
        "joint": joint.name, "device": evaluator.device_name(), "adapter": evaluator.adapter_name(),
        "band": BAND, "samples_per_family": samples, "seed": seed, "failures": failures, "families": rows,
    });
    if json_out {
        println!("{report}");
    } else {
        print_stress_table(&report);
    }
    if failures > 0 {
        bail!("{failures} results disagree with the reference outside the {BAND:e} rad band (examples above)");
    }
    Ok(())
}

fn print_stress_table(report: &Value) {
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
