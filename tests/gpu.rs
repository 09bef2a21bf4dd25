//! The f32 paths against the f64 reference: the GPU, on whatever adapter wgpu finds (lavapipe
//! in CI), and the CPU twin of its shaders (`--device cpu`), their raw rows checked against
//! one reference run. These tests fail, never skip, when no adapter can be created. Run them
//! in release mode (scripts/test.sh does).
//!
//! What the raw rows must show (the host then finishes them; tests/contract.rs checks what the
//! user gets): margins within 1e-6 rad of the reference's (`stress::MARGIN_BAND`); every status
//! and singular flag the reference's, except on rows the host decides again (classify rows
//! whose margins lie in the f32 error band, status and clamp words marked uncertain), which
//! must be few; clamped orientations within 1e-5 rad of the reference's where the nearest
//! valid orientation is unique.
//!
//! The reference's results come from its f64 lanes where the model has them (`kernels`: the
//! reference's own arithmetic, its statuses to the bit and its margins and clamps to rounding,
//! which tests/contract.rs checks at every instruction-set level), so that ten million rows
//! per model fit CI's time.

mod common;

use common::device_rows::{self, DeviceRows, models};

use rayon::prelude::*;
use std::sync::{Mutex, MutexGuard, OnceLock};
use swingtwist::devices::finish::Precision;
use swingtwist::devices::gpu::{Gpu, RunOptions};
use swingtwist::devices::kernels::SimdKernels;
use swingtwist::devices::shader_abi::{ClampRow, ClassifyRow, WORD_SINGULAR, WORD_UNCERTAIN};
use swingtwist::devices::twin::CpuTwin;
use swingtwist::stress::{self, MARGIN_BAND};
use swingtwist::swing_twist::{normalize_quat, orientation_angle};
use swingtwist::{Classification, Joint, Status};

fn gpu() -> &'static Gpu {
    static GPU: OnceLock<Gpu> = OnceLock::new();
    GPU.get_or_init(|| {
        Gpu::new(None).unwrap_or_else(|e| {
            panic!("the GPU tests need an adapter (scripts/test.sh installs lavapipe, mesa-vulkan-drivers): {e}")
        })
    })
}

/// Held by every test for its whole run: the tests share one adapter and, in CI, two cores that
/// lavapipe and the reference's threads both fill, so that running them side by side is slower
/// than one after another (312 s side by side; run one by one, their times added up to 231 s).
fn one_at_a_time() -> MutexGuard<'static, ()> {
    static LOCK: Mutex<()> = Mutex::new(());
    LOCK.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

fn collect<T: bytemuck::Pod>(
    run: impl FnOnce(
        &mut dyn FnMut(&[T]) -> swingtwist::Result<()>,
    ) -> swingtwist::Result<swingtwist::devices::gpu::Timings>,
) -> Vec<T> {
    let mut out = Vec::new();
    run(&mut |rows| {
        out.extend_from_slice(rows);
        Ok(())
    })
    .expect("a GPU run");
    out
}

fn run_classify(joint: &Joint, qs: &[[f32; 4]], options: RunOptions) -> Vec<ClassifyRow> {
    collect(|sink| gpu().classify(joint, [Ok(qs.to_vec())], sink, options))
}

fn run_clamp(joint: &Joint, qs: &[[f32; 4]], options: RunOptions) -> Vec<ClampRow> {
    collect(|sink| gpu().clamp(joint, [Ok(qs.to_vec())], sink, options))
}

fn run_status(joint: &Joint, qs: &[[f32; 4]], options: RunOptions) -> Vec<u32> {
    collect(|sink| gpu().status(joint, [Ok(qs.to_vec())], sink, options))
}

/// The two f32 paths the reference checks: the GPU, and the CPU twin of its shaders.
#[derive(Clone, Copy, Debug)]
enum Path {
    Gpu,
    Twin,
}

const PATHS: [Path; 2] = [Path::Gpu, Path::Twin];

fn run_path(path: Path, joint: &Joint, qs: &[[f32; 4]], options: RunOptions) -> DeviceRows {
    match path {
        Path::Gpu => DeviceRows {
            classified: run_classify(joint, qs, options),
            clamped: run_clamp(joint, qs, options),
            words: run_status(joint, qs, options),
        },
        Path::Twin => {
            let twin = CpuTwin::new(joint);
            DeviceRows { classified: twin.classify(qs), clamped: twin.clamp(qs), words: twin.status(qs) }
        }
    }
}

/// What the raw rows of one path showed.
#[derive(Debug, Default)]
struct RowReport {
    samples: usize,
    /// Rows the host decides again: classify rows in the band, uncertain words.
    redecided: usize,
    worst_swing_margin: f64,
    worst_twist_margin: f64,
    worst_clamp: f64,
    non_unique_clamps: usize,
    failures: usize,
    examples: Vec<String>,
}

impl RowReport {
    fn merge(mut self, o: RowReport) -> RowReport {
        self.samples += o.samples;
        self.redecided += o.redecided;
        self.worst_swing_margin = self.worst_swing_margin.max(o.worst_swing_margin);
        self.worst_twist_margin = self.worst_twist_margin.max(o.worst_twist_margin);
        self.worst_clamp = self.worst_clamp.max(o.worst_clamp);
        self.non_unique_clamps += o.non_unique_clamps;
        self.failures += o.failures;
        self.examples.extend(o.examples);
        self.examples.truncate(8);
        self
    }

    fn fail(&mut self, message: String) {
        self.failures += 1;
        if self.examples.len() < 8 {
            self.examples.push(message);
        }
    }
}

fn check_row(
    joint: &Joint,
    q: [f64; 4],
    (c, reference): &(Classification, [f64; 4]),
    row: &ClassifyRow,
    word: u32,
    clamp: Option<&ClampRow>,
) -> RowReport {
    let mut r = RowReport { samples: 1, ..RowReport::default() };
    let Some(unit) = normalize_quat(q) else {
        let clamp_word = clamp.map_or(row.status, |c| c.word & 0xff);
        if row.status != Status::InvalidInput as u32 || word & 0xff != row.status || clamp_word != row.status {
            r.fail(format!("{q:?}: invalid input, rows {row:?} {word:#x} {clamp:?}"));
        }
        return r;
    };
    let in_band = swingtwist::devices::finish::uncertain(joint, unit, row.swing_margin, row.twist_margin);
    // The device's flag: in its own band, or its nearest-point search unsettled.
    let flagged = row.status & WORD_UNCERTAIN != 0;
    let redecide = in_band || flagged;
    r.redecided = redecide as usize;
    let row = &ClassifyRow { status: row.status & !WORD_UNCERTAIN, ..*row };
    // Margins, everywhere but where the device said its search stopped unsettled.
    let settled = !flagged || in_band;
    let (swing, twist) = (row.swing_margin as f64, row.twist_margin as f64);
    if settled && c.swing_margin.is_finite() {
        r.worst_swing_margin = (swing - c.swing_margin).abs();
        if r.worst_swing_margin > MARGIN_BAND {
            r.fail(format!("{q:?}: swing margin {swing} on the device, {} in the reference", c.swing_margin));
        }
    } else if settled && swing != c.swing_margin {
        r.fail(format!("{q:?}: swing margin {swing}, reference {}", c.swing_margin));
    }
    if c.twist_margin.is_finite() && !c.singular {
        r.worst_twist_margin = (twist - c.twist_margin).abs();
        if r.worst_twist_margin > MARGIN_BAND {
            r.fail(format!("{q:?}: twist margin {twist} on the device, {} in the reference", c.twist_margin));
        }
    }
    // Statuses: the reference's, or decided again on the host.
    let status = c.status as u32;
    if !redecide && (row.status != status || (row.singular != 0) != c.singular) {
        r.fail(format!("{q:?}: classify row {row:?}, reference {c:?}, not in the band"));
    }
    let sure = |w: u32| w & WORD_UNCERTAIN == 0;
    if sure(word) && (word & 0xff != status || (word & WORD_SINGULAR != 0) != c.singular) {
        r.fail(format!("{q:?}: status word {word:#x} not marked uncertain, reference {c:?}"));
    }
    r.redecided = (redecide || !sure(word)) as usize;
    let Some(clamp) = clamp else { return r };
    if sure(clamp.word) && clamp.word & 0xff != status {
        r.fail(format!("{q:?}: clamp word {:#x} not marked uncertain, reference {c:?}", clamp.word));
    }
    // The raw f32 clamp, where the device found the input invalid and was sure of it.
    if sure(clamp.word) && c.status != Status::Valid {
        let (Some(a), Some(b)) = (normalize_quat(*reference), normalize_quat(clamp.q.map(f64::from))) else {
            r.fail(format!("{q:?}: clamp row {clamp:?}"));
            return r;
        };
        let angle = orientation_angle(a, b);
        if angle <= 1e-5 {
            r.worst_clamp = angle;
        } else {
            // A second nearest valid orientation at f32 resolution: as near to the input.
            let near = (orientation_angle(unit, a) - orientation_angle(unit, b)).abs() <= 1e-5
                || (swingtwist::swing_twist::great_circle_angle(
                    swingtwist::swing_twist::limb_direction(unit),
                    swingtwist::swing_twist::limb_direction(b),
                ) <= (-c.swing_margin).max(0.0) + 1e-5);
            if near {
                r.non_unique_clamps = 1;
                if std::env::var("SWINGTWIST_SHOW_NON_UNIQUE").is_ok() {
                    eprintln!("non-unique: {q:?} raw {:?} reference {reference:?} angle {angle:e} {c:?}", clamp.q);
                }
            } else {
                r.fail(format!("{q:?}: raw clamp {:?} is {angle:e} from the reference {reference:?}", clamp.q));
            }
        }
    }
    r
}

fn check_paths(joint: &Joint, paths: &[Path], qs: &[[f32; 4]], options: RunOptions) -> Vec<RowReport> {
    let wide = widen(qs);
    let reference = reference(joint, &wide);
    paths
        .iter()
        .map(|&path| {
            let rows = run_path(path, joint, qs, options);
            assert_eq!((rows.classified.len(), rows.clamped.len(), rows.words.len()), (qs.len(), qs.len(), qs.len()));
            (0..qs.len())
                .into_par_iter()
                .with_min_len(256)
                .map(|i| {
                    check_row(joint, wide[i], &reference[i], &rows.classified[i], rows.words[i], Some(&rows.clamped[i]))
                })
                .reduce(RowReport::default, RowReport::merge)
        })
        .collect()
}

/// The reference's classifications and f64 clamps of `qs` (see the module's notes).
fn reference(joint: &Joint, qs: &[[f64; 4]]) -> Vec<(Classification, [f64; 4])> {
    match SimdKernels::new(joint) {
        Some(lanes) => {
            let clamped = lanes.clamp(qs, Precision::F64);
            lanes.classify(qs).into_iter().zip(clamped).map(|(c, clamped)| (c, clamped.q)).collect()
        }
        None => stress::reference(joint, qs),
    }
}

fn widen(qs: &[[f32; 4]]) -> Vec<[f64; 4]> {
    qs.iter().map(|q| q.map(f64::from)).collect()
}

fn assert_clean(report: &RowReport, what: &str) {
    println!("{what}: {report:?}");
    assert!(report.failures == 0, "{what}: {} failures, e.g.\n{}", report.failures, report.examples.join("\n"));
}

fn haar_chunk(seed: u64, start: u64, n: usize) -> Vec<[f32; 4]> {
    (0..n as u64).into_par_iter().map(|i| common::haar(seed, start + i).to_array().map(|c| c as f32)).collect()
}

/// Samples per model; the issue asks for at least ten million.
fn haar_samples() -> usize {
    std::env::var("SWINGTWIST_GPU_SAMPLES").ok().and_then(|v| v.parse().ok()).unwrap_or(10_000_000)
}

/// Samples per model on the CPU twin: the first of the GPU's.
fn twin_haar_samples() -> usize {
    std::env::var("SWINGTWIST_TWIN_SAMPLES").ok().and_then(|v| v.parse().ok()).unwrap_or(1 << 20).min(haar_samples())
}

#[test]
fn haar_random_orientations_agree_with_the_reference() {
    let _turn = one_at_a_time();
    let (total, twin_total) = (haar_samples(), twin_haar_samples());
    let chunk = 1 << 20;
    for (seed, (name, j)) in models().into_iter().enumerate() {
        let mut reports: [RowReport; 2] = Default::default();
        let mut start = 0;
        while start < total {
            let n = chunk.min(total - start);
            let qs = haar_chunk(seed as u64 + 100, start as u64, n);
            let paths: &[Path] = if start < twin_total { &PATHS } else { &PATHS[..1] };
            for (report, found) in reports.iter_mut().zip(check_paths(&j, paths, &qs, RunOptions::default())) {
                *report = std::mem::take(report).merge(found);
            }
            start += n;
        }
        for ((path, report), expected) in PATHS.iter().zip(&reports).zip([total, twin_total.div_ceil(chunk) * chunk]) {
            let what = format!("{name}, {path:?}");
            assert_clean(report, &what);
            assert_eq!(report.samples, expected.min(total), "{what}");
            // The host decides few rows again: the band is narrow.
            assert!(
                (report.redecided as f64) < 1e-3 * report.samples as f64,
                "{what}: {} rows decided again",
                report.redecided
            );
            assert!(
                (report.non_unique_clamps as f64) < 1e-4 * report.samples as f64,
                "{what}: {} non-unique clamps",
                report.non_unique_clamps
            );
        }
    }
}

#[test]
fn adversarial_orientations_agree_with_the_reference() {
    let _turn = one_at_a_time();
    for (name, j) in models() {
        let families = stress::families(&j, 10_000, 7);
        assert!(families.len() >= 8, "{name}: {} families", families.len());
        for family in families {
            // The families are f32-exact up to their scale; the devices read them raw.
            let qs = swingtwist::evaluator::to_f32(&family.quats);
            let options = RunOptions { poison: true, ..RunOptions::default() };
            for (path, report) in PATHS.iter().zip(check_paths(&j, &PATHS, &qs, options)) {
                let what = format!("{name}, {}, {path:?}", family.name);
                assert_clean(&report, &what);
                assert_eq!(report.samples, family.quats.len());
            }
        }
    }
}

#[test]
fn the_gpus_rows_keep_the_device_contract() {
    let _turn = one_at_a_time();
    for (name, j) in models() {
        device_rows::check(name, &j, &|qs| run_path(Path::Gpu, &j, qs, RunOptions::default()));
    }
}

#[test]
fn every_size_comes_back_whole_and_right() {
    let _turn = one_at_a_time();
    // The spherical-polygon model has a fast reference; the largest size needs several
    // dispatches at the adapter's largest chunk (its clamp rows are left out: classify and
    // status cover the dispatch logic they share).
    let (_, j) = models().into_iter().find(|(n, _)| *n == "spherical aa").unwrap();
    let options = RunOptions { chunk_rows: Some(usize::MAX), poison: true, ..RunOptions::default() };
    for n in [0usize, 1, 255, 256, 257, (1 << 23) + 1] {
        let qs = haar_chunk(99, 0, n);
        let wide = widen(&qs);
        let reference = reference(&j, &wide);
        let rows = run_classify(&j, &qs, options);
        assert_eq!(rows.len(), n);
        let words = run_status(&j, &qs, options);
        assert_eq!(words.len(), n);
        let clamped = if n <= 1 << 16 { run_clamp(&j, &qs, options) } else { Vec::new() };
        assert!(clamped.is_empty() || clamped.len() == n, "{} clamp rows for {n}", clamped.len());
        let report = (0..n)
            .into_par_iter()
            .map(|i| check_row(&j, wide[i], &reference[i], &rows[i], words[i], clamped.get(i)))
            .reduce(RowReport::default, RowReport::merge);
        assert!(clamped.iter().all(|r| r.word != u32::MAX), "unwritten clamp output");
        assert!(rows.iter().all(|r| r.status != u32::MAX) && words.iter().all(|w| *w != u32::MAX), "unwritten output");
        assert_clean(&report, &format!("size {n}"));
        assert_eq!(report.samples, n);
    }
}

#[test]
fn chunks_are_sized_by_the_adapter_limits() {
    let _turn = one_at_a_time();
    assert_eq!(swingtwist::devices::gpu::chunk_rows(128 << 20, 65535, 16), 65535 * 64);
    assert_eq!(swingtwist::devices::gpu::chunk_rows(1 << 20, 65535, 16), 1 << 16);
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
    let _turn = one_at_a_time();
    let err = Gpu::new(Some("no-such-adapter-anywhere")).err().expect("no adapter by that name");
    let text = err.to_string();
    assert!(text.contains("no-such-adapter-anywhere") && text.contains("the adapters are"), "{text}");
}

#[test]
fn limits_the_adapter_cannot_give_are_a_clear_error() {
    let _turn = one_at_a_time();
    let too_much = wgpu::Limits { max_storage_buffer_binding_size: u64::MAX, ..wgpu::Limits::default() };
    let err = Gpu::with_limits(None, Some(too_much)).err().expect("no adapter gives an unbounded binding");
    let text = err.to_string();
    assert!(text.starts_with("GPU: adapter ") && text.contains("no device"), "{text}");
}

#[test]
fn stress_command_runs_every_family_on_the_gpu() {
    let _turn = one_at_a_time();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_swingtwist"))
        .args(["stress", "--joint", "paper-shoulder-polygon", "--samples", "5000", "--device", "gpu", "--json"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(report["device"], "gpu");
    assert_eq!(report["failures"], 0);
    let rows = report["families"].as_array().unwrap();
    assert!(rows.len() >= 9 && rows.iter().all(|r| r["samples"].as_u64().unwrap() >= 4900), "{report}");
}

/// How far the twin's rows lay from the GPU's on one model.
#[derive(Debug, Default)]
struct TwinAgainstGpu {
    rows: usize,
    /// Rows where a stage's status differed with both devices certain of it.
    status_differs: usize,
    /// Rows where the singular flag differed with both devices certain of it.
    singular_differs: usize,
    worst_margin: f64,
    worst_clamp: f64,
    /// Rows whose clamps lay apart, each as near the input: a second nearest valid orientation.
    ties: usize,
    examples: Vec<String>,
}

/// The twin computes what the shaders compute: on the same f32 rows, each of its stages'
/// raw rows (classify, status, clamp) against the GPU's, for every model. A status or singular
/// flag that either device marks uncertain (a classify row's margin within the f32 error band,
/// an uncertain word) is the host's to decide again and may differ; every other must be equal,
/// margins within [`MARGIN_BAND`] of each other, valid inputs back bit for bit from both, and
/// the other clamps within 1e-5 rad of each other (each lies that close to the reference's
/// where the nearest valid orientation is unique; both are checked against it above) or, where
/// two valid orientations are as near the input, each at one of them.
#[test]
fn the_twins_rows_equal_the_gpus() {
    let _turn = one_at_a_time();
    let band = MARGIN_BAND as f32;
    for (seed, (name, j)) in models().into_iter().enumerate() {
        let mut qs = haar_chunk(seed as u64 + 500, 0, 1 << 17);
        for family in stress::families(&j, 2_000, 11) {
            qs.extend(swingtwist::evaluator::to_f32(&family.quats));
        }
        let (gpu, twin) =
            (run_path(Path::Gpu, &j, &qs, RunOptions::default()), run_path(Path::Twin, &j, &qs, RunOptions::default()));
        let mut found = TwinAgainstGpu { rows: qs.len(), ..Default::default() };
        let mut differs = |what: &str, i: usize, a: &dyn std::fmt::Debug, b: &dyn std::fmt::Debug| {
            if found.examples.len() < 6 {
                found.examples.push(format!("{what} of {:?}: GPU {a:?}, twin {b:?}", qs[i]));
            }
        };
        for (i, q) in qs.iter().enumerate() {
            let (a, b) = (&gpu.classified[i], &twin.classified[i]);
            let uncertain = |r: &ClassifyRow| {
                r.status & WORD_UNCERTAIN != 0 || r.swing_margin.abs() <= band || r.twist_margin.abs() <= band
            };
            if !uncertain(a) && !uncertain(b) {
                if a.status != b.status {
                    found.status_differs += 1;
                    differs("classify status", i, a, b);
                }
                if a.singular != b.singular {
                    found.singular_differs += 1;
                    differs("classify singular flag", i, a, b);
                }
            }
            for (x, y) in [(a.swing_margin, b.swing_margin), (a.twist_margin, b.twist_margin)] {
                if x.is_finite() && y.is_finite() {
                    found.worst_margin = found.worst_margin.max((x - y).abs() as f64);
                } else if x.to_bits() != y.to_bits() && !(x.is_nan() && y.is_nan()) {
                    found.worst_margin = f64::INFINITY;
                    differs("margin", i, a, b);
                }
            }
            let (a, b) = (gpu.words[i], twin.words[i]);
            if (a | b) & WORD_UNCERTAIN == 0 && a & !WORD_UNCERTAIN != b & !WORD_UNCERTAIN {
                found.status_differs += 1;
                differs("status word", i, &a, &b);
            }
            let (a, b) = (&gpu.clamped[i], &twin.clamped[i]);
            if (a.word | b.word) & WORD_UNCERTAIN != 0 {
                continue;
            }
            if a.word & (0xff | WORD_SINGULAR) != b.word & (0xff | WORD_SINGULAR) {
                found.status_differs += 1;
                differs("clamp word", i, a, b);
            } else if a.word & 0xff == swingtwist::devices::shader_abi::STATUS_VALID {
                if a.q.map(f32::to_bits) != b.q.map(f32::to_bits) {
                    found.worst_clamp = f64::INFINITY;
                    differs("valid input's clamp", i, a, b);
                }
            } else if let (Some(x), Some(y)) = (normalize_quat(a.q.map(f64::from)), normalize_quat(b.q.map(f64::from)))
            {
                let apart = orientation_angle(x, y);
                let input = normalize_quat(q.map(f64::from)).expect("a certain clamp has a rotation for input");
                if apart <= 1e-5 {
                    found.worst_clamp = found.worst_clamp.max(apart);
                } else if (orientation_angle(input, x) - orientation_angle(input, y)).abs() <= 1e-5 || {
                    // Both limbs on a nearest boundary point (the swing margin's distance away),
                    // as the checks against the reference accept.
                    use swingtwist::swing_twist::{great_circle_angle, limb_direction};
                    let optimum = (-gpu.classified[i].swing_margin as f64).max(0.0) + 1e-5;
                    let reached = |c| great_circle_angle(limb_direction(input), limb_direction(c));
                    gpu.classified[i].swing_margin < 0.0 && reached(x) <= optimum && reached(y) <= optimum
                } {
                    // Two nearest valid orientations (a twist halfway round from its range,
                    // two boundary points as near): each device took one.
                    found.ties += 1;
                } else {
                    found.worst_clamp = found.worst_clamp.max(apart);
                    differs("clamp", i, a, b);
                }
            }
        }
        eprintln!("{name}: twin against GPU: {found:?}");
        assert!(
            found.status_differs == 0 && found.singular_differs == 0,
            "{name}: the twin's statuses differ from the GPU's: {found:?}"
        );
        assert!(found.worst_margin <= MARGIN_BAND, "{name}: margins {:e} apart: {found:?}", found.worst_margin);
        assert!(found.worst_clamp <= 1e-5, "{name}: clamps {:e} rad apart: {found:?}", found.worst_clamp);
        assert!((found.ties as f64) < 1e-3 * found.rows as f64, "{name}: {} ties: {found:?}", found.ties);
    }
}
