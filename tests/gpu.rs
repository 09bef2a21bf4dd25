//! The GPU path against the f64 reference, on whatever adapter wgpu finds (lavapipe in CI).
//! These tests fail, never skip, when no adapter can be created. Run them in release mode
//! (scripts/test.sh does).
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

use glam::{DQuat, DVec3};
use rayon::prelude::*;
use std::sync::OnceLock;
use swingtwist::gpu::layout::ClassifyRow;
use swingtwist::gpu::{Gpu, RunOptions};
use swingtwist::swing_twist::{great_circle_angle, limb_direction, normalize_quat, orientation_angle};
use swingtwist::{Joint, Status};

const BAND: f64 = 1e-5;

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

/// What a comparison found.
#[derive(Default, Debug)]
struct Report {
    samples: usize,
    in_band: usize,
    in_band_disagreements: usize,
    singular: usize,
    worst_swing: f64,
    worst_twist: f64,
    worst_clamp: f64,
    non_unique_clamps: usize,
    failures: Vec<String>,
}

impl Report {
    fn merge(mut self, other: Report) -> Report {
        self.samples += other.samples;
        self.in_band += other.in_band;
        self.in_band_disagreements += other.in_band_disagreements;
        self.singular += other.singular;
        self.worst_swing = self.worst_swing.max(other.worst_swing);
        self.worst_twist = self.worst_twist.max(other.worst_twist);
        self.worst_clamp = self.worst_clamp.max(other.worst_clamp);
        self.non_unique_clamps += other.non_unique_clamps;
        self.failures.extend(other.failures.into_iter().take(8));
        self.failures.truncate(8);
        self
    }

    fn fail(&mut self, message: String) {
        if self.failures.len() < 8 {
            self.failures.push(message);
        }
    }

    fn assert_clean(&self, what: &str) {
        println!("{what}: {self:?}");
        assert!(
            self.failures.is_empty(),
            "{what}: {} failures, e.g.\n{}",
            self.failures.len(),
            self.failures.join("\n")
        );
    }
}

fn margin_ok(reference: f64, gpu: f64) -> Option<f64> {
    if reference.is_nan() || gpu.is_nan() {
        return (reference.is_nan() && gpu.is_nan()).then_some(0.0);
    }
    if reference.is_infinite() || gpu.is_infinite() {
        return (reference == gpu).then_some(0.0);
    }
    let diff = (reference - gpu).abs();
    (diff <= BAND).then_some(diff)
}

/// Compares one row of GPU output with the reference.
fn compare_row(joint: &Joint, q32: [f32; 4], row: &ClassifyRow, clamped: Option<[f32; 4]>) -> Report {
    let mut r = Report { samples: 1, ..Report::default() };
    let q = q32.map(f64::from);
    let (c, clamp_ref) = joint.classify_and_clamp(q);
    let g = match row.to_classification() {
        Ok(g) => g,
        Err(e) => {
            r.fail(format!("{q:?}: {e}"));
            return r;
        }
    };
    if (c.status == Status::InvalidInput) != (g.status == Status::InvalidInput) {
        r.fail(format!("{q:?}: reference {c:?}, GPU {g:?}"));
        return r;
    }
    let in_band = c.swing_margin.abs() <= BAND || c.twist_margin.abs() <= BAND;
    if in_band {
        r.in_band = 1;
        r.in_band_disagreements = (c.status != g.status) as usize;
    } else if c.status != g.status {
        r.fail(format!("{q:?}: status {:?} on the GPU, {:?} in the reference ({c:?} vs {g:?})", g.status, c.status));
    }
    match margin_ok(c.swing_margin, g.swing_margin) {
        Some(d) => r.worst_swing = d,
        None => {
            r.fail(format!("{q:?}: swing margin {} on the GPU, {} in the reference", g.swing_margin, c.swing_margin))
        }
    }
    r.singular = c.singular as usize;
    if !c.singular {
        match margin_ok(c.twist_margin, g.twist_margin) {
            Some(d) => r.worst_twist = d,
            None => r.fail(format!(
                "{q:?}: twist margin {} on the GPU, {} in the reference",
                g.twist_margin, c.twist_margin
            )),
        }
    }
    if let Some(out) = clamped {
        compare_clamp(joint, q, &c, clamp_ref, out.map(f64::from), &mut r);
    }
    r
}

fn compare_clamp(
    joint: &Joint,
    q: [f64; 4],
    c: &swingtwist::Classification,
    reference: [f64; 4],
    gpu: [f64; 4],
    r: &mut Report,
) {
    if c.status == Status::InvalidInput {
        if !gpu.iter().all(|v| v.is_nan()) {
            r.fail(format!("{q:?}: invalid input clamped to {gpu:?}"));
        }
        return;
    }
    let (Some(a), Some(b)) = (normalize_quat(reference), normalize_quat(gpu)) else {
        r.fail(format!("{q:?}: clamp gave {gpu:?}"));
        return;
    };
    let angle = orientation_angle(a, b);
    if angle <= BAND {
        r.worst_clamp = angle;
        return;
    }
    // Not within the band: the GPU must have found a second nearest valid orientation, at a
    // second nearest swing boundary point or, with the swing inside, at the other twist bound
    // when the twist lies halfway between them.
    let input = normalize_quat(q).unwrap();
    let d = limb_direction(input);
    let optimum = (-c.swing_margin).max(0.0);
    let reached = great_circle_angle(d, limb_direction(b));
    let after = joint.classify(gpu);
    let valid = after.swing_margin >= -BAND && (after.singular || after.twist_margin >= -BAND);
    let second_boundary_point = c.swing_margin < 0.0 && reached <= optimum + BAND;
    let twist_tie = c.swing_margin >= 0.0
        && reached <= BAND
        && (orientation_angle(input, a) - orientation_angle(input, b)).abs() <= BAND;
    if valid && (second_boundary_point || twist_tie) {
        r.non_unique_clamps = 1;
    } else {
        r.fail(format!(
            "{q:?}: clamp {gpu:?} is {angle:e} from the reference {reference:?}; limb moved {reached:e} (optimum {optimum:e}), result {after:?}"
        ));
    }
}

fn compare(joint: &Joint, qs: &[[f32; 4]], rows: &[ClassifyRow], clamped: Option<&[[f32; 4]]>) -> Report {
    assert_eq!(rows.len(), qs.len());
    (0..qs.len())
        .into_par_iter()
        .map(|i| compare_row(joint, qs[i], &rows[i], clamped.map(|c| c[i])))
        .reduce(Report::default, Report::merge)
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

#[test]
fn haar_random_orientations_agree_with_the_reference() {
    let total = haar_samples();
    let chunk = 1 << 20;
    for (seed, (name, j)) in models().into_iter().enumerate() {
        let mut report = Report::default();
        let mut start = 0;
        while start < total {
            let n = chunk.min(total - start);
            let qs = haar_chunk(seed as u64 + 100, start as u64, n);
            let rows = run_classify(&j, &qs, RunOptions::default());
            let clamped = run_clamp(&j, &qs, RunOptions::default());
            report = report.merge(compare(&j, &qs, &rows, Some(&clamped)));
            start += n;
        }
        report.assert_clean(name);
        assert_eq!(report.samples, total);
        assert!(
            (report.in_band_disagreements as f64) < 1e-5 * total as f64,
            "{name}: {} in-band disagreements",
            report.in_band_disagreements
        );
    }
}

/// Orientations whose limb lies `offset` rad inside (positive) or outside the swing boundary,
/// with random twists: from random directions, along the great circle through the nearest
/// boundary point, which meets the boundary at right angles.
fn boundary_hugging(j: &Joint, rng: &mut common::Rng, count: usize, offsets: &[f64]) -> Vec<[f32; 4]> {
    let param = j.parametrization;
    let mut out = Vec::new();
    while out.len() < count {
        let q = rng.quat();
        let d = limb_direction(q);
        let st = param.decompose(q);
        let Some(s) = j.swing.query(param, st.swing, d) else { return out };
        let b = s.nearest.point;
        let axis = d.cross(b);
        if axis.length() < 1e-6 || s.margin.abs() < 1e-9 {
            continue;
        }
        // Rotating d towards b by its distance lands on b; further goes inside when d is out.
        let inward = if s.margin < 0.0 { 1.0 } else { -1.0 };
        let axis = axis.normalize() * inward;
        for &offset in offsets {
            let p = DQuat::from_axis_angle(axis, offset) * b;
            let swing = DQuat::from_rotation_arc(DVec3::Z, p);
            let twisted = swing * DQuat::from_rotation_z(rng.range(-3.1, 3.1));
            out.push(twisted.to_array().map(|c| c as f32));
        }
    }
    out
}

#[test]
fn adversarial_orientations_agree_with_the_reference() {
    let mut rng = common::Rng::new(7);
    for (name, j) in models() {
        let mut sets: Vec<(&str, Vec<[f32; 4]>)> = Vec::new();
        sets.push(("boundary ±1e-7", boundary_hugging(&j, &mut rng, 40_000, &[1e-7, -1e-7, 3e-7, -3e-7])));
        // Twist bounds ±1e-7 and twist near ±180°, at random swings.
        let mut twists = Vec::new();
        for _ in 0..20_000 {
            let q = rng.quat();
            let base =
                j.parametrization.compose(swingtwist::SwingTwist { twist: 0.0, ..j.parametrization.decompose(q) });
            let range = j.twist.range_at(limb_direction(q));
            let mut taus = vec![std::f64::consts::PI - 1e-7, -std::f64::consts::PI + 1e-7, std::f64::consts::PI];
            if let Some(r) = range {
                // Both sides of both bounds, and halfway round from them (equally near both).
                let halfway = swingtwist::swing_twist::wrap_angle(0.5 * (r.min + r.max) + std::f64::consts::PI);
                taus.extend([r.min + 1e-7, r.min - 1e-7, r.max + 1e-7, r.max - 1e-7, halfway]);
            }
            for tau in taus {
                twists.push((base * DQuat::from_rotation_z(tau)).to_array().map(|c| c as f32));
            }
        }
        sets.push(("twist bounds, halfway between them, ±180°", twists));
        // Near each singular direction, approached along many directions, at many distances.
        let mut singular = Vec::new();
        for &s in j.parametrization.singular_directions() {
            for exp in 1..=9 {
                for _ in 0..2000 {
                    let tilt_axis = s.cross(rng.direction()).normalize();
                    let dir = DQuat::from_axis_angle(tilt_axis, 10f64.powi(-exp)) * s;
                    let q = DQuat::from_rotation_arc(DVec3::Z, dir) * DQuat::from_rotation_z(rng.range(-3.1, 3.1));
                    singular.push(q.to_array().map(|c| c as f32));
                }
            }
        }
        sets.push(("near singularities", singular));
        // Scales, sign flips, and bad values.
        let mut scaled = Vec::new();
        for _ in 0..5000 {
            let q = rng.quat().to_array();
            for scale in [1e-30, 1e-20, 1e-5, 1.0, 3.0, 1e10, 1e30] {
                scaled.push(q.map(|c| (c * scale) as f32));
                scaled.push(q.map(|c| (-c * scale) as f32));
            }
        }
        for bad in [
            [0.0; 4],
            [f32::NAN, 0.0, 0.0, 1.0],
            [0.0, f32::INFINITY, 0.0, 1.0],
            [0.0, 0.0, f32::NEG_INFINITY, 0.0],
            [f32::NAN; 4],
        ] {
            scaled.push(bad);
        }
        sets.push(("scales, ±q, NaN, infinities, zero", scaled));
        for (set, qs) in sets {
            let options = RunOptions { poison: true, ..RunOptions::default() };
            let rows = run_classify(&j, &qs, options);
            let clamped = run_clamp(&j, &qs, options);
            compare(&j, &qs, &rows, Some(&clamped)).assert_clean(&format!("{name}, {set}"));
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
        report.assert_clean(&format!("size {n}"));
        if n <= 257 {
            let clamped = run_clamp(&j, &qs, options);
            assert_eq!(clamped.len(), n);
            assert!(clamped.iter().all(|q| q.iter().all(|c| c.to_bits() != u32::MAX)), "unwritten clamp output");
            compare(&j, &qs, &rows, Some(&clamped)).assert_clean(&format!("clamp size {n}"));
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
