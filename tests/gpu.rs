//! The f32 paths against the f64 reference: the GPU, on whatever adapter wgpu finds (lavapipe
//! in CI), and the CPU twin of its shaders (`--device cpu`), checked by the same comparisons
//! against one reference run, with classify, clamp and status only. These tests fail, never
//! skip, when no adapter can be created. Run them in release mode (scripts/test.sh does).
//!
//! Bands: statuses agree exactly wherever the reference's margins are farther than 1e-5 rad
//! from zero; inside that band disagreements are counted and must stay under 1e-5 of the
//! samples. Margins agree within 1e-5 rad. Clamped outputs lie within 1e-5 rad of the
//! reference's wherever the nearest valid orientation is unique; where they do not, the test
//! requires the GPU's result to be valid (within 1e-5 rad) and as near (within 1e-5 rad: its
//! limb as near the input's, or, with the swing inside, its twist as near, the input's twist
//! lying halfway between its bounds), which shows a second nearest one at the resolution of
//! f32, and counts such rows.

mod common;

use rayon::prelude::*;
use std::sync::OnceLock;
use swingtwist::cpu::CpuTwin;
use swingtwist::gpu::layout::ClassifyRow;
use swingtwist::gpu::{Gpu, RunOptions};
use swingtwist::stress::{self, Agreement, BAND};
use swingtwist::{Classification, Joint};

fn gpu() -> &'static Gpu {
    static GPU: OnceLock<Gpu> = OnceLock::new();
    GPU.get_or_init(|| {
        Gpu::new(None).unwrap_or_else(|e| {
            panic!("the GPU tests need an adapter (scripts/test.sh installs lavapipe, mesa-vulkan-drivers): {e}")
        })
    })
}

fn run_classify(joint: &Joint, qs: &[[f32; 4]], options: RunOptions) -> Vec<ClassifyRow> {
    let mut out = Vec::with_capacity(qs.len());
    gpu()
        .classify(
            joint,
            [Ok(qs.to_vec())],
            |rows| {
                out.extend_from_slice(rows);
                Ok(())
            },
            options,
        )
        .expect("GPU classify");
    out
}

fn run_clamp(joint: &Joint, qs: &[[f32; 4]], options: RunOptions) -> Vec<[f32; 4]> {
    let mut out = Vec::with_capacity(qs.len());
    gpu()
        .clamp(
            joint,
            [Ok(qs.to_vec())],
            |rows| {
                out.extend_from_slice(rows);
                Ok(())
            },
            options,
        )
        .expect("GPU clamp");
    out
}

fn run_status(joint: &Joint, qs: &[[f32; 4]], options: RunOptions) -> Vec<u32> {
    let mut out = Vec::with_capacity(qs.len());
    gpu()
        .status(
            joint,
            [Ok(qs.to_vec())],
            |words| {
                out.extend_from_slice(words);
                Ok(())
            },
            options,
        )
        .expect("GPU status");
    out
}

/// The two f32 paths the reference checks: the GPU, and the CPU twin of its shaders.
#[derive(Clone, Copy, Debug)]
enum Path {
    Gpu,
    Twin,
}

const PATHS: [Path; 2] = [Path::Gpu, Path::Twin];

/// One path's outputs for f32 inputs: classifications, clamps, status-only classifications.
struct Outputs {
    classified: Vec<Classification>,
    clamped: Vec<[f64; 4]>,
    statuses: Vec<Classification>,
}

fn status_word(word: u32) -> Classification {
    ClassifyRow { status: word & 0xff, singular: word >> 8, swing_margin: f32::NAN, twist_margin: f32::NAN }
        .to_classification()
        .expect("a status the stages write")
}

fn run_path(path: Path, joint: &Joint, qs: &[[f32; 4]], options: RunOptions) -> Outputs {
    let (rows, clamped, words) = match path {
        Path::Gpu => (run_classify(joint, qs, options), run_clamp(joint, qs, options), run_status(joint, qs, options)),
        Path::Twin => {
            let twin = CpuTwin::new(joint);
            (twin.classify(qs), twin.clamp(qs), twin.status(qs))
        }
    };
    Outputs {
        classified: rows.iter().map(|r| r.to_classification().expect("a well-formed row")).collect(),
        clamped: clamped.iter().map(|q| q.map(f64::from)).collect(),
        statuses: words.into_iter().map(status_word).collect(),
    }
}

/// Each path's classify, clamp and status-only results for `qs`, against one reference run on
/// `reference_qs` (the values the paths read: `qs` itself, or what it was rounded from).
fn check_paths(
    joint: &Joint,
    paths: &[Path],
    reference_qs: &[[f64; 4]],
    qs: &[[f32; 4]],
    options: RunOptions,
) -> Vec<(Agreement, Agreement)> {
    let reference = stress::reference(joint, reference_qs);
    paths
        .iter()
        .map(|&path| {
            let out = run_path(path, joint, qs, options);
            let full =
                stress::compare_with_reference(joint, reference_qs, &reference, &out.classified, Some(&out.clamped));
            let status = stress::compare_statuses(joint, reference_qs, &reference, &out.statuses);
            (full, status)
        })
        .collect()
}

fn widen(qs: &[[f32; 4]]) -> Vec<[f64; 4]> {
    qs.iter().map(|q| q.map(f64::from)).collect()
}

/// The GPU's rows and clamps of f32 inputs against the reference on the same (f32) values.
fn compare(joint: &Joint, qs: &[[f32; 4]], rows: &[ClassifyRow], clamped: Option<&[[f32; 4]]>) -> Agreement {
    assert_eq!(rows.len(), qs.len());
    let classes: Vec<_> = rows.iter().map(|r| r.to_classification().expect("a well-formed GPU row")).collect();
    let clamped: Option<Vec<[f64; 4]>> = clamped.map(|c| c.iter().map(|q| q.map(f64::from)).collect());
    stress::compare(joint, &widen(qs), &classes, clamped.as_deref())
}

fn assert_clean(report: &Agreement, what: &str) {
    println!("{what}: {report:?}");
    assert!(report.failures == 0, "{what}: {} failures, e.g.\n{}", report.failures, report.examples.join("\n"));
}

fn joint(toml: &str) -> Joint {
    common::joint(toml)
}

/// Every swing model under both parametrizations, with both twist models among them.
fn models() -> Vec<(&'static str, Joint)> {
    let varying = "[[twist.samples]]\nswing_deg = [0.0, 0.0]\nmin_deg = -70.0\nmax_deg = 90.0\n\
                   [[twist.samples]]\nswing_deg = [40.0, 20.0]\nmin_deg = -30.0\nmax_deg = 40.0\n\
                   [[twist.samples]]\ndirection = [0.0, -1.0, 0.2]\nmin_deg = -100.0\nmax_deg = 10.0\n";
    let constant = "[twist]\nmin_deg = -50.0\nmax_deg = 55.0\n";
    let ellipse = "[swing]\nshape = \"ellipse\"\nradii_deg = [80.0, 50.0]\n";
    let polygon = "[swing]\nshape = \"polygon\"\nvertices_deg = [[30.0, 0.0], [20.0, 30.0], [0.0, 45.0], [-60.0, 45.0], [-120.0, 20.0], [-120.0, -15.0], [-60.0, -30.0], [0.0, -30.0], [20.0, -20.0]]\n";
    let spherical = "[swing]\nshape = \"spherical-polygon\"\nvertices = [[0.9962, 0.0, 0.0872], [0.809, 0.5878, 0.0], [0.3043, 0.9366, 0.1736], [-0.2676, 0.8236, 0.5], [-0.5721, 0.4156, 0.7071], [-0.8192, 0.0, 0.5736], [-0.7602, -0.5523, 0.342], [-0.1986, -0.6113, 0.766], [0.2985, -0.9187, 0.2588], [0.7967, -0.5789, 0.1736]]\n";
    let mut out = Vec::new();
    for (p, param) in [("aa", "axis-angle"), ("eu", "euler-xy")] {
        for (name, swing, twist) in
            [("ellipse", ellipse, constant), ("polygon", polygon, varying), ("spherical", spherical, constant)]
        {
            let label: &'static str = Box::leak(format!("{name} {p}").into_boxed_str());
            out.push((label, joint(&format!("name = \"{label}\"\nparametrization = \"{param}\"\n{swing}{twist}"))));
        }
    }
    out
}

fn haar_chunk(seed: u64, start: u64, n: usize) -> Vec<[f32; 4]> {
    (0..n as u64).into_par_iter().map(|i| common::haar(seed, start + i).to_array().map(|c| c as f32)).collect()
}

/// Samples per model; the issue asks for at least ten million.
fn haar_samples() -> usize {
    std::env::var("SWINGTWIST_GPU_SAMPLES").ok().and_then(|v| v.parse().ok()).unwrap_or(10_000_000)
}

/// Samples per model on the CPU twin: the first of the GPU's (its margins and clamps cost about
/// as much as the reference's on the CPU).
fn twin_haar_samples() -> usize {
    std::env::var("SWINGTWIST_TWIN_SAMPLES").ok().and_then(|v| v.parse().ok()).unwrap_or(2_000_000).min(haar_samples())
}

#[test]
fn haar_random_orientations_agree_with_the_reference() {
    let (total, twin_total) = (haar_samples(), twin_haar_samples());
    let chunk = 1 << 20;
    for (seed, (name, j)) in models().into_iter().enumerate() {
        let mut reports: [(Agreement, Agreement); 2] = Default::default();
        let mut start = 0;
        while start < total {
            let n = chunk.min(total - start);
            let qs = haar_chunk(seed as u64 + 100, start as u64, n);
            let paths: &[Path] = if start < twin_total { &PATHS } else { &PATHS[..1] };
            let found = check_paths(&j, paths, &widen(&qs), &qs, RunOptions::default());
            for (report, (full, status)) in reports.iter_mut().zip(found) {
                *report = (std::mem::take(&mut report.0).merge(full), std::mem::take(&mut report.1).merge(status));
            }
            start += n;
        }
        for ((path, (full, status)), expected) in
            PATHS.iter().zip(&reports).zip([total, twin_total.div_ceil(chunk) * chunk])
        {
            let what = format!("{name}, {path:?}");
            assert_clean(full, &what);
            assert_clean(status, &format!("{what}, status only"));
            assert_eq!(full.samples, expected.min(total), "{what}");
            for report in [full, status] {
                assert!(
                    (report.in_band_disagreements as f64) < 1e-5 * report.samples as f64,
                    "{what}: {} in-band disagreements",
                    report.in_band_disagreements
                );
            }
        }
    }
}

#[test]
fn adversarial_orientations_agree_with_the_reference() {
    for (name, j) in models() {
        let families = stress::families(&j, 20_000, 7);
        assert!(families.len() >= 8, "{name}: {} families", families.len());
        for family in families {
            // The reference reads the family's own values: f32-exact, or beyond f32's range.
            let qs = swingtwist::evaluator::to_f32(family.quats.clone());
            let options = RunOptions { poison: true, ..RunOptions::default() };
            for (path, (full, status)) in PATHS.iter().zip(check_paths(&j, &PATHS, &family.quats, &qs, options)) {
                let what = format!("{name}, {}, {path:?}", family.name);
                assert_clean(&full, &what);
                assert_clean(&status, &format!("{what}, status only"));
                assert_eq!(full.samples, family.quats.len());
            }
        }
    }
}

#[test]
fn q_and_minus_q_and_scale_give_the_same_gpu_results() {
    let mut rng = common::Rng::new(8);
    for (name, j) in models() {
        let unit: Vec<[f32; 4]> = (0..20_000).map(|_| rng.quat().to_array().map(|c| c as f32)).collect();
        let variants: Vec<Vec<[f32; 4]>> =
            [-1.0f32, 1e-30, -1e30].iter().map(|&k| unit.iter().map(|q| q.map(|c| c * k)).collect()).collect();
        let base = run_classify(&j, &unit, RunOptions::default());
        for v in &variants {
            let rows = run_classify(&j, v, RunOptions::default());
            for (a, b) in base.iter().zip(&rows) {
                assert_eq!(a.status, b.status, "{name}");
                assert!(
                    (a.swing_margin - b.swing_margin).abs() <= BAND as f32 || a.swing_margin == b.swing_margin,
                    "{name}: {a:?} {b:?}"
                );
                assert!(
                    (a.twist_margin - b.twist_margin).abs() <= BAND as f32 || a.twist_margin == b.twist_margin,
                    "{name}: {a:?} {b:?}"
                );
            }
        }
    }
}

#[test]
fn every_size_comes_back_whole_and_right() {
    // The spherical-polygon model has a fast reference; the largest size needs three
    // dispatches at the adapter's largest chunk (lavapipe: 2^23 rows fill one 128 MiB binding).
    let (_, j) = models().into_iter().find(|(n, _)| *n == "spherical aa").unwrap();
    let options = RunOptions { chunk_rows: Some(usize::MAX), poison: true, ..RunOptions::default() };
    for n in [0usize, 1, 255, 256, 257, (1 << 23) + 1] {
        let qs = haar_chunk(99, 0, n);
        let rows = run_classify(&j, &qs, options);
        assert_eq!(rows.len(), n);
        let report = compare(&j, &qs, &rows, None);
        assert_clean(&report, &format!("size {n}"));
        if n <= 257 {
            let clamped = run_clamp(&j, &qs, options);
            assert_eq!(clamped.len(), n);
            assert!(clamped.iter().all(|q| q.iter().all(|c| c.to_bits() != u32::MAX)), "unwritten clamp output");
            assert_clean(&compare(&j, &qs, &rows, Some(&clamped)), &format!("clamp size {n}"));
        }
    }
}

#[test]
fn chunks_are_sized_by_the_adapter_limits() {
    assert_eq!(swingtwist::gpu::chunk_rows(128 << 20, 65535, 16), 65535 * 64);
    assert_eq!(swingtwist::gpu::chunk_rows(1 << 20, 65535, 16), 1 << 16);
    assert!(gpu().max_chunk_rows() >= 1 << 16);
    // Chunk boundaries in the middle of a batch change nothing.
    let (_, j) = models().into_iter().find(|(n, _)| *n == "ellipse eu").unwrap();
    let qs = haar_chunk(5, 0, 10_000);
    let whole = run_classify(&j, &qs, RunOptions::default());
    let pieces = run_classify(&j, &qs, RunOptions { chunk_rows: Some(777), poison: true, ..RunOptions::default() });
    assert_eq!(whole, pieces);
}

#[test]
fn a_missing_adapter_is_a_clear_error() {
    let err = Gpu::new(Some("no-such-adapter-anywhere")).err().expect("no adapter by that name");
    let text = err.to_string();
    assert!(text.contains("no-such-adapter-anywhere") && text.contains("the adapters are"), "{text}");
}

#[test]
fn limits_the_adapter_cannot_give_are_a_clear_error() {
    let too_much = wgpu::Limits { max_storage_buffer_binding_size: u64::MAX, ..wgpu::Limits::default() };
    let err = Gpu::with_limits(None, Some(too_much)).err().expect("no adapter gives an unbounded binding");
    let text = err.to_string();
    assert!(text.starts_with("GPU: adapter ") && text.contains("no device"), "{text}");
}

#[test]
fn stress_command_runs_every_family_on_the_gpu() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_swingtwist"))
        .args(["stress", "--joint", "shoulder-polygon", "--samples", "5000", "--device", "gpu", "--json"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(report["device"], "gpu");
    assert_eq!(report["failures"], 0);
    let rows = report["families"].as_array().unwrap();
    assert!(rows.len() >= 9 && rows.iter().all(|r| r["count"].as_u64().unwrap() >= 4900), "{report}");
}
