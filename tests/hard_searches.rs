//! The f32 curve searches (the ellipse's quarter Newton, the sampled search with its pruning,
//! bisection and work limit) of the twin and the GPU against the f64 reference, on the
//! nearest-point test's hard joints and hard directions, as the host finishes their rows:
//! classify margins within the agreement band, clamps of both precisions valid and nearest.
//! The twin runs alone (`Evaluator::on_twin`), so that every row takes its search; the GPU
//! (lavapipe in CI) fails, never skips, without an adapter.

mod common;

use common::Rng;
use common::hard_cases::{haar_directions, hard_directions, hard_joints};
use glam::{DQuat, DVec3};
use swingtwist::cpu::TwinFaults;
use swingtwist::evaluator::{Device, Evaluator};
use swingtwist::finish::Precision;
use swingtwist::stress::{compare_clamps, compare_with_reference, reference};

/// An orientation that points the limb along each direction, with a random twist about it.
fn orientations(directions: &[DVec3], rng: &mut Rng) -> Vec<[f64; 4]> {
    directions
        .iter()
        .map(|&d| {
            let twist = DQuat::from_rotation_z(rng.range(-std::f64::consts::PI, std::f64::consts::PI));
            (DQuat::from_rotation_arc(DVec3::Z, d) * twist).to_array()
        })
        .collect()
}

#[test]
fn the_f32_searches_agree_with_the_reference_on_the_hard_cases() {
    let devices = [
        ("the twin", Evaluator::on_twin(TwinFaults::default())),
        ("the GPU", Evaluator::new(Device::Gpu, None).expect("a GPU adapter (scripts/test.sh installs lavapipe)")),
    ];
    let mut rng = Rng::new(91);
    let mut joints = hard_joints();
    joints.push(common::preset("hip"));
    let mut failed = Vec::new();
    for joint in &joints {
        let mut directions = hard_directions(joint, &mut rng);
        directions.extend(haar_directions(rng.next_u64(), 20_000));
        let qs = orientations(&directions, &mut rng);
        let expected = reference(joint, &qs);
        for (device, evaluator) in &devices {
            let clamp = |precision| evaluator.clamp_slice(joint, &qs, precision).unwrap();
            let reports = [
                (
                    "classify",
                    compare_with_reference(joint, &qs, &expected, &evaluator.classify_slice(joint, &qs).unwrap(), None),
                ),
                ("f32 clamp", compare_clamps(joint, &qs, &expected, &clamp(Precision::F32), Precision::F32)),
                ("f64 clamp", compare_clamps(joint, &qs, &expected, &clamp(Precision::F64), Precision::F64)),
            ];
            for (what, report) in reports {
                if report.failures > 0 {
                    failed.push(format!(
                        "{}, {device}, {what}: {} of {} rows, first: {}",
                        joint.name,
                        report.failures,
                        qs.len(),
                        report.examples.first().map_or("", String::as_str)
                    ));
                }
            }
        }
    }
    assert!(failed.is_empty(), "disagreements with the reference:\n{}", failed.join("\n"));
}
