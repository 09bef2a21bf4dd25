//! `swingtwist bench`: orientations per second for classify and clamp, on the f64 reference
//! (one thread) and on the GPU, with the GPU's upload, compute and readback shown apart.

use anyhow::Result;
use serde_json::{Value, json};
use std::time::Instant;
use swingtwist::Joint;
use swingtwist::gpu::{Gpu, RunOptions, Timings};

/// The models measured: one preset per limit model.
const MODELS: [&str; 4] = ["shoulder", "hip", "shoulder-polygon", "shoulder-varying-twist"];

/// Haar-random unit quaternions (Shoemake), from a fixed SplitMix64 stream.
fn haar(n: usize) -> Vec<[f32; 4]> {
    let mut state = 0x5eed_u64;
    let mut next = move || {
        state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..n)
        .map(|_| {
            let (u1, u2, u3) = (next(), next(), next());
            let (a, b) = ((1.0 - u1).sqrt(), u1.sqrt());
            let tau = std::f64::consts::TAU;
            [a * (tau * u2).sin(), a * (tau * u2).cos(), b * (tau * u3).sin(), b * (tau * u3).cos()].map(|c| c as f32)
        })
        .collect()
}

fn machine() -> Value {
    let cpuinfo = std::fs::read_to_string("/proc/cpuinfo").unwrap_or_default();
    let model =
        cpuinfo.lines().find_map(|l| l.strip_prefix("model name")).map(|l| l.trim_start_matches([' ', '\t', ':']));
    json!({
        "cpu": model.unwrap_or("unknown"),
        "threads": std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1),
    })
}

fn peak_rss_mib() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let kib: f64 =
        status.lines().find_map(|l| l.strip_prefix("VmHWM:"))?.trim().trim_end_matches("kB").trim().parse().ok()?;
    Some(kib / 1024.0)
}

fn reference_rate(joint: &Joint, qs: &[[f32; 4]], clamp: bool) -> f64 {
    let started = Instant::now();
    let mut checksum = 0.0;
    for q in qs {
        let q = q.map(f64::from);
        checksum += if clamp { joint.clamp(q)[3] } else { joint.classify(q).swing_margin };
    }
    std::hint::black_box(checksum);
    qs.len() as f64 / started.elapsed().as_secs_f64()
}

fn gpu_row(gpu: &Gpu, joint: &Joint, qs: &[[f32; 4]], clamp: bool) -> Result<Value> {
    let started = Instant::now();
    let chunks = || qs.chunks(1 << 20).map(|c| Ok(c.to_vec()));
    let run = |options: RunOptions| -> Result<Timings> {
        Ok(if clamp {
            gpu.clamp(joint, chunks(), |_| Ok(()), options)?
        } else {
            gpu.classify(joint, chunks(), |_| Ok(()), options)?
        })
    };
    run(RunOptions::default())?;
    let total = started.elapsed().as_secs_f64();
    // Again with the phases one after the other, to time each alone.
    let timings = run(RunOptions { serial: true, ..RunOptions::default() })?;
    Ok(json!({
        "rows": qs.len(), "per_s": qs.len() as f64 / total, "total_s": total,
        "upload_s": timings.upload_s, "compute_s": timings.compute_s, "readback_s": timings.readback_s,
        "compute_per_s": qs.len() as f64 / timings.compute_s,
    }))
}

/// Runs the benchmark and prints a table, or JSON.
pub fn run(quick: bool, as_json: bool, adapter: Option<&str>) -> Result<()> {
    let (gpu_rows, reference_rows) = if quick { (200_000, 10_000) } else { (2_000_000, 100_000) };
    let gpu = Gpu::new(adapter)?;
    let qs = haar(gpu_rows);
    let mut results = Vec::new();
    for name in MODELS {
        let joint = Joint::load(name)?;
        // Small runs first, so that the timed ones include no driver warm-up.
        gpu.classify(&joint, [Ok(qs[..1024].to_vec())], |_| Ok(()), RunOptions::default())?;
        gpu.clamp(&joint, [Ok(qs[..1024].to_vec())], |_| Ok(()), RunOptions::default())?;
        for (op, clamp) in [("classify", false), ("clamp", true)] {
            let reference = reference_rate(&joint, &qs[..reference_rows], clamp);
            let on_gpu = gpu_row(&gpu, &joint, &qs, clamp)?;
            if !as_json {
                println!(
                    "{name:24} {op:8}  reference (1 thread) {:>9.0}/s   GPU {:>9.0}/s overlapped  (phases alone for {} rows: upload {:.3} s, compute {:.3} s = {:.0}/s, readback {:.3} s)",
                    reference,
                    on_gpu["per_s"].as_f64().unwrap_or(0.0),
                    gpu_rows,
                    on_gpu["upload_s"].as_f64().unwrap_or(0.0),
                    on_gpu["compute_s"].as_f64().unwrap_or(0.0),
                    on_gpu["compute_per_s"].as_f64().unwrap_or(0.0),
                    on_gpu["readback_s"].as_f64().unwrap_or(0.0),
                );
            }
            results.push(json!({"model": name, "op": op, "reference_1_thread_per_s": reference, "reference_rows": reference_rows, "gpu": on_gpu}));
        }
    }
    let summary = json!({
        "machine": machine(), "adapter": gpu.adapter_name(), "peak_rss_mib": peak_rss_mib(), "results": results,
    });
    if as_json {
        println!("{summary}");
    } else {
        println!(
            "machine: {}; adapter: {}; peak RSS {:.0} MiB",
            summary["machine"],
            gpu.adapter_name(),
            peak_rss_mib().unwrap_or(0.0)
        );
    }
    Ok(())
}
