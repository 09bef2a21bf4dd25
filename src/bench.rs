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
    let sampling = sampling_rows(&gpu, quick, as_json)?;
    let summary = json!({
        "machine": machine(), "adapter": gpu.adapter_name(), "peak_rss_mib": peak_rss_mib(), "results": results,
        "sampling": sampling,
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

/// Volume sampling speed per sampler (CPU reference on all threads, GPU in-shader), and the
/// absolute error against the closed form of a cone against N for `random` and `qmc`.
fn sampling_rows(gpu: &Gpu, quick: bool, as_json: bool) -> Result<Value> {
    use swingtwist::sampling::Sampler;
    use swingtwist::volume::tally_cpu;
    let joint = Joint::load("shoulder")?;
    let (gpu_n, cpu_n) = if quick { (1_000_000, 100_000) } else { (10_000_000, 1_000_000) };
    let mut speed = Vec::new();
    for sampler in [Sampler::Random, Sampler::Qmc, Sampler::grid(gpu_n).expect("small grid")] {
        gpu.volume(&joint, sampler, 0, 0..4096, |_| {})?;
        let started = Instant::now();
        gpu.volume(&joint, sampler, 0, 0..gpu_n, |_| {})?;
        let gpu_rate = gpu_n as f64 / started.elapsed().as_secs_f64();
        let started = Instant::now();
        tally_cpu(&joint, sampler, 0, 0..cpu_n, |_| {});
        let cpu_rate = cpu_n as f64 / started.elapsed().as_secs_f64();
        if !as_json {
            println!(
                "volume {:6} (shoulder)  CPU reference, all threads {cpu_rate:>10.0}/s   GPU {gpu_rate:>10.0}/s",
                sampler.name()
            );
        }
        speed.push(json!({"sampler": sampler.name(), "cpu_all_threads_per_s": cpu_rate, "gpu_per_s": gpu_rate}));
    }
    let cone = Joint::from_toml(
        "name = \"cone 40°, twist 120°\"\nparametrization = \"axis-angle\"\n[swing]\nshape = \"ellipse\"\nradii_deg = [40.0, 40.0]\n[twist]\nmin_deg = -60.0\nmax_deg = 60.0\n",
        "bench cone",
    )?;
    let exact = (1.0 - 40f64.to_radians().cos()) / 2.0 / 3.0;
    let sizes: &[u64] = if quick { &[10_000, 100_000, 1_000_000] } else { &[10_000, 100_000, 1_000_000, 10_000_000] };
    let mut errors = Vec::new();
    for &n in sizes {
        let mut row = json!({"samples": n});
        for sampler in [Sampler::Random, Sampler::Qmc] {
            let t = gpu.volume(&cone, sampler, 1, 0..n, |_| {})?;
            let valid: u64 = t.iter().map(|r| r[0]).sum();
            row[sampler.name()] = json!((valid as f64 / n as f64 - exact).abs());
        }
        if !as_json {
            println!(
                "cone volume |error| at N = {n:>9}: random {:.2e}, qmc {:.2e}",
                row["random"].as_f64().unwrap_or(0.0),
                row["qmc"].as_f64().unwrap_or(0.0)
            );
        }
        errors.push(row);
    }
    Ok(json!({"speed": speed, "cone_error_vs_n": errors, "exact": exact}))
}
