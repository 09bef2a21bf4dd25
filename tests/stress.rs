//! The adversarial families sit where they say, and the agreement report catches what
//! disagrees. (tests/gpu.rs runs the families on the GPU.)

mod common;

use std::process::Command;
use swingtwist::stress::{Agreement, BAND, BOUNDARY_OFFSETS, compare, families};
use swingtwist::{Classification, Joint, Status};

fn family<'a>(all: &'a [swingtwist::stress::Family], name: &str) -> &'a [[f64; 4]] {
    &all.iter().find(|f| f.name == name).unwrap_or_else(|| panic!("no family `{name}`")).quats
}

#[test]
fn families_sit_at_their_stated_distances() {
    for name in ["paper-shoulder", "paper-shoulder-polygon", "paper-hip", "paper-shoulder-varying-twist"] {
        let joint = common::preset(name);
        let all = families(&joint, 4000, 3);
        for f in &all {
            assert!(f.quats.len() >= 3900, "{name}, {}: {} orientations", f.name, f.quats.len());
        }
        for offset in BOUNDARY_OFFSETS {
            // f32 rounding of the inputs moves them by up to ~1e-7 rad.
            let tolerance = 1.5e-7 + offset * 1e-3;
            // At a polygon's vertices the step along the bisector lands nearer to an edge.
            let (mut inside, mut outside, mut at_offset) = (0, 0, 0);
            let hugging = family(&all, &format!("swing boundary ±{offset:.0e}"));
            for &q in hugging {
                let m = joint.classify(q).swing_margin;
                assert!(m.abs() <= offset + tolerance, "{name}: swing margin {m:e} for offset {offset:e}");
                at_offset += ((m.abs() - offset).abs() <= tolerance) as usize;
                if m > 0.0 { inside += 1 } else { outside += 1 }
            }
            assert!(inside > 1000 && outside > 1000, "{name} ±{offset:e}: {inside} in, {outside} out");
            assert!(at_offset * 10 >= hugging.len() * 9, "{name} ±{offset:e}: {at_offset} at the offset");
            // Rounding to f32 moves the twist by about 6e-8/δ at δ rad from a singularity.
            for &q in family(&all, &format!("twist bounds ±{offset:.0e}")) {
                let c = joint.classify(q);
                let d = swingtwist::swing_twist::limb_direction(swingtwist::swing_twist::normalize_quat(q).unwrap());
                let slack = tolerance + 3e-7 / joint.parametrization.singularity_distance(d);
                assert!((c.twist_margin.abs() - offset).abs() <= slack, "{name}: twist margin {c:?}");
            }
        }
        let param = joint.parametrization;
        let mut nearest = f64::INFINITY;
        for &q in family(&all, "near singularities") {
            let d = swingtwist::swing_twist::limb_direction(swingtwist::swing_twist::normalize_quat(q).unwrap());
            let distance = param.singularity_distance(d);
            assert!(distance <= 0.1 + 1e-7, "{name}: {distance} from a singularity");
            nearest = nearest.min(distance);
        }
        assert!(nearest < 1e-6, "{name}: the nearest approach is {nearest:e}");
        let bad = family(&all, "scales, denormals, ±q, NaN, ∞, 0");
        let invalid = bad.iter().filter(|q| joint.classify(**q).status == Status::InvalidInput).count();
        assert_eq!(invalid, 5, "{name}: zero, NaN and the infinities");
        let largest = |q: &[f64; 4]| q.iter().fold(0.0_f64, |m, c| m.max(c.abs()));
        assert!(bad.iter().any(|q| largest(q) < 1e-300 && largest(q) > 0.0), "float64 denormals");
        assert!(bad.iter().any(|q| largest(q) > 1e299), "huge scales");
    }
    // Polygons get their vertices probed; an ellipse has none.
    assert!(families(&common::preset("paper-shoulder"), 100, 0).iter().all(|f| f.name != "polygon vertices"));
    assert!(families(&common::preset("paper-hip"), 100, 0).iter().any(|f| f.name == "polygon vertices"));
}

#[test]
fn compare_catches_disagreements_outside_the_band_and_counts_those_inside() {
    let joint = common::preset("paper-shoulder-polygon");
    let all = families(&joint, 2000, 5);
    let qs = family(&all, "swing boundary ±1e-3");
    let (classes, clamps): (Vec<Classification>, Vec<[f64; 4]>) =
        qs.iter().map(|&q| joint.classify_and_clamp(q)).unzip();
    let clean = compare(&joint, qs, &classes, Some(&clamps));
    assert_eq!((clean.failures, clean.samples, clean.outside_band_agree), (0, qs.len(), qs.len()));

    let flip = |s: Status| if s == Status::Valid { Status::SwingOut } else { Status::Valid };
    let mut wrong = classes.clone();
    wrong[3].status = flip(wrong[3].status);
    wrong[7].swing_margin += 3.0 * BAND;
    wrong[8].singular = !wrong[8].singular;
    let mut wrong_clamps = clamps.clone();
    wrong_clamps[11] = [0.0, 0.0, 0.0, 1.0];
    let report = compare(&joint, qs, &wrong, Some(&wrong_clamps));
    assert_eq!(report.failures, 4, "{report:?}");
    assert_eq!(report.outside_band_agree, qs.len() - 1);
    assert_eq!(report.examples.len(), 4);
    // The largest difference is over every row, the failing one included.
    assert!((report.worst_swing_margin - 3.0 * BAND).abs() < 1e-12, "{}", report.worst_swing_margin);

    // Inside the band a flipped status fails too (every device keeps the reference's
    // statuses), and is counted as an in-band disagreement.
    let near = family(&all, "swing boundary ±1e-7");
    let mut classes: Vec<Classification> = near.iter().map(|&q| joint.classify(q)).collect();
    classes[0].status = flip(classes[0].status);
    let report: Agreement = compare(&joint, near, &classes, None);
    assert_eq!((report.failures, report.in_band, report.in_band_disagreements), (1, near.len(), 1));
    // A margin off by more than the f32 resolution fails; within it, not.
    let mut classes: Vec<Classification> = near.iter().map(|&q| joint.classify(q)).collect();
    classes[1].swing_margin += 2.0 * swingtwist::stress::MARGIN_BAND;
    classes[2].swing_margin += 0.5 * swingtwist::stress::MARGIN_BAND;
    assert_eq!(compare(&joint, near, &classes, None).failures, 1);
}

#[test]
fn cli_stress_reports_every_family() {
    let out = Command::new(env!("CARGO_BIN_EXE_swingtwist"))
        .args(["stress", "--joint", "paper-hip", "--samples", "500", "--device", "cpu", "--json"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let rows = report["families"].as_array().unwrap();
    let joint: Joint = common::preset("paper-hip");
    assert_eq!(rows.len(), families(&joint, 500, 0).len());
    for row in rows {
        assert_eq!(row["failures"], 0, "{row}");
        let count = row["samples"].as_u64().unwrap();
        assert_eq!(count, row["outside_band"].as_u64().unwrap() + row["in_band"].as_u64().unwrap(), "{row}");
        assert!(row["total_s"].as_f64().unwrap() >= 0.0);
    }
    let text = Command::new(env!("CARGO_BIN_EXE_swingtwist"))
        .args(["stress", "--joint", "paper-shoulder", "--samples", "200", "--device", "cpu"])
        .output()
        .unwrap();
    let table = String::from_utf8_lossy(&text.stdout);
    assert!(table.contains("agree outside") && table.contains("Haar random (control)"), "{table}");
    let bad = Command::new(env!("CARGO_BIN_EXE_swingtwist")).args(["stress", "--samples", "0"]).output().unwrap();
    assert!(!bad.status.success() && String::from_utf8_lossy(&bad.stderr).contains("--samples 0"));
}

#[test]
fn the_stress_report_of_a_wrong_device_counts_its_failures_and_largest_differences() {
    use swingtwist::devices::twin::{TwinFault, TwinFaults};
    use swingtwist::evaluator::Evaluator;
    let joint = Joint::load("paper-shoulder").unwrap();
    let report = |evaluator: &Evaluator| {
        let families = swingtwist::stress::families(&joint, 300, 0);
        swingtwist::stress::report(&joint, evaluator, families, (300, 0), |_| {}).unwrap()
    };
    // The twin with a margin's sign flipped: the report counts its failures, family by family.
    let wrong = report(&Evaluator::on_planted_twin(TwinFaults::of(&[TwinFault::SwingMarginSign])));
    assert_eq!(wrong["device"], "cpu (the twin alone)");
    let failures = wrong["failures"].as_u64().unwrap();
    let rows = wrong["families"].as_array().unwrap();
    assert!(failures > 0 && failures == rows.iter().map(|r| r["failures"].as_u64().unwrap()).sum::<u64>());
    // The largest differences include the failing rows: a flipped sign moves a margin by twice
    // itself, far beyond the band.
    let worst = rows.iter().map(|r| r["max_swing_margin_diff"].as_f64().unwrap()).fold(0.0, f64::max);
    assert!(worst > 1e-3, "largest swing-margin difference {worst:e}");
    // The same rows pass on the clean twin alone, and the command exits 1 exactly when the
    // report has failures: the binary's status follows `failures`.
    assert_eq!(report(&Evaluator::on_twin())["failures"], 0);
    let clean = Command::new(env!("CARGO_BIN_EXE_swingtwist"))
        .args(["stress", "--joint", "paper-shoulder", "--samples", "300", "--json", "--device", "cpu"])
        .output()
        .unwrap();
    assert!(clean.status.success(), "{}", String::from_utf8_lossy(&clean.stderr));
    let printed: serde_json::Value = serde_json::from_slice(&clean.stdout).unwrap();
    assert_eq!(printed["failures"], 0);
}

#[test]
fn the_release_binary_has_no_test_hooks() {
    // Planted faults reach the twin only through the library's tests (Evaluator::on_planted_twin).
    let out = Command::new(env!("CARGO_BIN_EXE_swingtwist"))
        .args(["stress", "--joint", "paper-shoulder", "--samples", "10", "--planted-fault", "SwingMarginSign"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("unexpected argument '--planted-fault'"), "{stderr}");
    let help = Command::new(env!("CARGO_BIN_EXE_swingtwist")).args(["stress", "--help"]).output().unwrap();
    assert!(!String::from_utf8_lossy(&help.stdout).contains("planted"));
}
