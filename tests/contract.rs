//! The contract that every device keeps (README, "Clamp" and "Devices"), checked on the f64
//! reference, the fast CPU path and the GPU (lavapipe in CI; these tests fail, never skip,
//! without an adapter; `auto` is one of these), with float64 and float32 clamp output, for
//! every preset and the hard joints (small cones, euler-xy regions through ±x, ellipses whose
//! single-root certificate fails, a diamond polygon reaching ±x, a star-shaped spherical
//! polygon with sharp tips), on Haar-random orientations
//! and the stress families (boundary-hugging, vertices, twist bounds, singular directions,
//! scales, invalid values):
//!
//! - statuses and singular flags are the reference's, exactly (classify, status-only, and the
//!   input status clamp reports);
//! - margins within 1e-6 rad of the reference's;
//! - every clamped output classifies valid by the reference and by the device that produced
//!   it; float32 output is float32 values; valid input comes back bit for bit;
//! - clamp(clamp(q)) = clamp(q) bit for bit on the same device;
//! - the output lies in the input's hemisphere and agrees with the reference's clamp (1e-9
//!   rad for float64 output, 1e-6 for float32), or is a second nearest valid orientation.

mod common;

use common::joint;
use std::sync::OnceLock;
use swingtwist::devices::finish::Precision;
use swingtwist::evaluator::{Device, Evaluator};
use swingtwist::stress::{self, Agreement};
use swingtwist::{Joint, Status};

fn evaluator(device: Device) -> &'static Evaluator {
    static EVALUATORS: OnceLock<[Evaluator; 3]> = OnceLock::new();
    let all = EVALUATORS.get_or_init(|| {
        let make = |d| {
            Evaluator::new(d, None).unwrap_or_else(|e| {
                panic!("{d:?}: the contract tests need a GPU adapter (scripts/test.sh installs lavapipe): {e}")
            })
        };
        [make(Device::Reference), make(Device::Cpu), make(Device::Gpu)]
    });
    match device {
        Device::Reference => &all[0],
        Device::Cpu => &all[1],
        _ => &all[2],
    }
}

const DEVICES: [Device; 3] = [Device::Reference, Device::Cpu, Device::Gpu];

fn ellipse(param: &str, radii: [f64; 2], twist: [f64; 2]) -> (String, Joint) {
    let name = format!("{param} ellipse {radii:?}");
    let toml = format!(
        "name = \"{name}\"\nparametrization = \"{param}\"\n[swing]\nshape = \"ellipse\"\nradii_deg = [{}, {}]\n[twist]\nmin_deg = {}\nmax_deg = {}",
        radii[0], radii[1], twist[0], twist[1]
    );
    (name, joint(&toml))
}

/// The presets and the hard joints.
fn joints() -> Vec<(String, Joint)> {
    let mut out: Vec<(String, Joint)> =
        swingtwist::presets::names().into_iter().map(|n| (n.to_string(), common::preset(n))).collect();
    for r in [0.5, 1.0, 1.5] {
        out.push(ellipse("axis-angle", [r, r], [-70.0, 35.0]));
    }
    out.push(ellipse("axis-angle", [95.0, 40.0], [-70.0, 35.0]));
    // Constant twist ranges across ±180° (`max_deg` above 180).
    out.push(ellipse("axis-angle", [60.0, 40.0], [150.0, 230.0]));
    out.push(ellipse("euler-xy", [60.0, 75.0], [170.0, 300.0]));
    for radii in [
        [60.0, 91.0],
        [100.0, 90.5],
        [30.0, 95.0],
        [120.0, 100.0],
        [179.0, 179.0],
        [60.0, 50.0],
        [30.0, 30.0],
        [60.0, 75.0],
        [70.0, 40.0],
    ] {
        out.push(ellipse("euler-xy", radii, [-20.0, 100.0]));
    }
    // A parameter polygon with a reflex notch, for the lanes' sampled search at a concave
    // vertex.
    out.push((
        "notched polygon".into(),
        joint("name = \"notch\"\nparametrization = \"axis-angle\"\n[swing]\nshape = \"polygon\"\nvertices_deg = [[60, -40], [60, 40], [10, 5], [-50, 45], [-50, -45]]\n[twist]\nmin_deg = -50\nmax_deg = 55"),
    ));
    // A star of sharp convex tips and reflex notches (the bench's 32-vertex polygon).
    let star: Vec<String> = (0..32)
        .map(|i| {
            let polar = if i % 2 == 0 { 60f64 } else { 45f64 }.to_radians();
            let azimuth = std::f64::consts::TAU * i as f64 / 32.0;
            format!("[{}, {}, {}]", polar.sin() * azimuth.cos(), polar.sin() * azimuth.sin(), polar.cos())
        })
        .collect();
    out.push((
        "star of 32 vertices".into(),
        joint(&format!("name = \"star\"\nparametrization = \"axis-angle\"\n[swing]\nshape = \"spherical-polygon\"\nvertices = [{}]\n[twist]\nmin_deg = -50\nmax_deg = 55", star.join(", "))),
    ));
    out.push((
        "euler-xy diamond".into(),
        joint("name = \"diamond\"\nparametrization = \"euler-xy\"\n[swing]\nshape = \"polygon\"\nvertices_deg = [[180, 0], [0, 90], [-180, 0], [0, -90]]\n[twist]\nmin_deg = -30\nmax_deg = 30"),
    ));
    out
}

/// Haar-random orientations and the stress families.
fn inputs(j: &Joint, seed: u64) -> Vec<[f64; 4]> {
    let mut qs: Vec<[f64; 4]> = (0..4000).map(|i| common::haar(seed, i).to_array()).collect();
    for family in stress::families(j, 600, seed) {
        qs.extend(family.quats);
    }
    qs
}

fn assert_agrees(what: &str, report: &Agreement) {
    assert_eq!(
        report.failures,
        0,
        "{what}: {} failures of {}:\n{}",
        report.failures,
        report.samples,
        report.examples.join("\n")
    );
}

#[test]
fn every_device_keeps_the_contract() {
    for (k, (name, j)) in joints().iter().enumerate() {
        let qs = inputs(j, 40 + k as u64);
        let reference = stress::reference(j, &qs);
        for device in DEVICES {
            let e = evaluator(device);
            let what = |op: &str| format!("{name}, {device:?}, {op}");
            let classified = e.classify_slice(j, &qs).unwrap();
            let statuses = e.status_slice(j, &qs).unwrap();
            assert_agrees(&what("status-only"), &stress::compare_statuses(j, &qs, &reference, &statuses));
            for precision in [Precision::F64, Precision::F32] {
                let op = format!("clamp to {precision:?}");
                let clamped = e.clamp_slice(j, &qs, precision).unwrap();
                let report =
                    stress::compare_with_reference(j, &qs, &reference, &classified, Some((&clamped, precision)));
                assert_agrees(&what(&op), &report);
                // Where the model has f64 lanes that clamp, the GPU's clamps are the lanes' (README, GPU).
                if device == Device::Gpu
                    && swingtwist::devices::kernels::SimdKernels::new(j).is_some_and(|l| l.clamps())
                {
                    let on_cpu = evaluator(Device::Cpu).clamp_slice(j, &qs, precision).unwrap();
                    let differ =
                        clamped.iter().zip(&on_cpu).filter(|(a, b)| a.map(f64::to_bits) != b.map(f64::to_bits));
                    assert_eq!(differ.count(), 0, "{}: GPU and CPU clamps differ", what(&op));
                }
                if precision == Precision::F32 {
                    let bad = clamped.iter().find(|q| q.iter().any(|c| (*c as f32) as f64 != *c && !c.is_nan()));
                    assert!(bad.is_none(), "{}: {bad:?} is not float32 values", what(&op));
                }
                // Valid on the producing device, and a fixed point of its clamp, bit for bit.
                let usable: Vec<[f64; 4]> = clamped.iter().copied().filter(|q| !q[0].is_nan()).collect();
                let again = e.clamp_slice(j, &usable, precision).unwrap();
                let on_device = e.status_slice(j, &usable).unwrap();
                for ((q, twice), c) in usable.iter().zip(&again).zip(&on_device) {
                    assert_eq!(c.status, Status::Valid, "{}: output {q:?} classifies {c:?} on the device", what(&op));
                    assert_eq!(
                        q.map(f64::to_bits),
                        twice.map(f64::to_bits),
                        "{}: clamp moved its own output {q:?}",
                        what(&op)
                    );
                }
            }
        }
    }
}

/// The f64 lanes at every instruction-set level this CPU runs give the same bits, and the
/// reference's statuses, margins (to rounding) and valid clamps.
#[test]
fn the_lanes_agree_at_every_level() {
    use swingtwist::devices::kernels::SimdKernels;
    use swingtwist::simd::CpuPath;
    let levels = CpuPath::supported();
    let mut covered = 0;
    for (k, (name, j)) in joints().iter().enumerate() {
        let Some(lanes) = SimdKernels::new(j) else { continue };
        covered += 1;
        let qs = inputs(j, 90 + k as u64);
        let reference = stress::reference(j, &qs);
        let bits = |c: &swingtwist::Classification| (c.status, c.swing_margin.to_bits(), c.twist_margin.to_bits());
        let baseline = lanes.classify_at(&qs, CpuPath::Baseline);
        for &level in &levels {
            let classified = lanes.classify_at(&qs, level);
            assert!(
                classified.iter().map(bits).eq(baseline.iter().map(bits)),
                "{name}: {level:?} differs from the baseline"
            );
            for precision in [Precision::F64, Precision::F32] {
                let clamped: Vec<[f64; 4]> = lanes.clamp_at(&qs, precision, level).into_iter().map(|c| c.q).collect();
                let report =
                    stress::compare_with_reference(j, &qs, &reference, &classified, Some((&clamped, precision)));
                assert_agrees(&format!("{name}, lanes at {level:?}, clamp to {precision:?}"), &report);
            }
        }
        for (q, ((r, _), c)) in qs.iter().zip(reference.iter().zip(&baseline)) {
            let close = |a: f64, b: f64| a == b || (a - b).abs() <= 1e-12 || (a.is_nan() && b.is_nan());
            assert!(
                r.status == c.status && close(r.swing_margin, c.swing_margin) && close(r.twist_margin, c.twist_margin),
                "{name}: {q:?}: lanes {c:?}, reference {r:?}"
            );
        }
    }
    assert!(covered >= 3, "only {covered} joints have lanes");
}

/// The f32 status screen (axis-angle ellipses with a constant or no twist) decides almost
/// every row, and each row it decides as the reference does, at every level, for float32 and
/// float64 rows; the status-only lanes behind it give the reference's statuses and singular
/// flags.
#[test]
fn the_f32_screen_decides_as_the_reference() {
    use swingtwist::devices::kernels::SimdKernels;
    use swingtwist::simd::CpuPath;
    let free = joint(
        "name = \"free twist\"\nparametrization = \"axis-angle\"\n[swing]\nshape = \"ellipse\"\nradii_deg = [100.0, 20.0]\n",
    );
    let mut screened = 0;
    let mut cases: Vec<(String, Joint)> = joints();
    cases.push(("free twist".into(), free));
    cases.push(ellipse("axis-angle", [170.0, 10.0], [-170.0, 160.0]));
    cases.push(ellipse("axis-angle", [179.9, 179.9], [-1.0, 1.0]));
    for (k, (name, j)) in cases.iter().enumerate() {
        let Some(lanes) = SimdKernels::new(j) else { continue };
        let haar: Vec<[f64; 4]> = (0..20_000).map(|i| common::haar(700 + k as u64, i).to_array()).collect();
        let hard = inputs(j, 300 + k as u64);
        let as_f32: Vec<[f32; 4]> = hard.iter().map(|q| q.map(|c| c as f32)).collect();
        for &level in &CpuPath::supported() {
            let Some(codes) = lanes.screen_at(&haar, level) else { break };
            let unsure = codes.iter().filter(|&&c| c == 0xff).count();
            assert!(unsure * 200 < haar.len(), "{name} at {level:?}: {unsure} of {} Haar rows unsure", haar.len());
            let hard_f32 = lanes.screen_at(&as_f32, level).unwrap();
            let hard_f64 = lanes.screen_at(&hard, level).unwrap();
            let rows = haar.iter().zip(&codes).chain(hard.iter().zip(&hard_f64));
            let rows =
                rows.map(|(q, c)| (*q, *c)).chain(as_f32.iter().zip(&hard_f32).map(|(q, c)| (q.map(f64::from), *c)));
            for (q, code) in rows.filter(|(_, c)| *c != 0xff) {
                let r = j.status_classification(q);
                assert!(
                    r.status as u8 == code && !r.singular,
                    "{name} at {level:?}: {q:?}: screen {code}, reference {r:?}"
                );
            }
            assert!(hard_f64.contains(&0xff), "{name} at {level:?}: no boundary-hugging row left to the lanes");
            let statuses = lanes.status_at(&hard, level);
            for (q, s) in hard.iter().zip(&statuses) {
                let r = j.status_classification(*q);
                assert!(
                    (r.status, r.singular) == (s.status, s.singular),
                    "{name} at {level:?}: {q:?}: {s:?}, reference {r:?}"
                );
            }
        }
        screened += 1;
    }
    assert!(screened >= 6, "only {screened} joints have the screen");
}
