//! Motion clips (BVH): hand-built clips with known answers, the real clip of
//! ../shared/data/mocap (copied into tests/data), round trips through export, classify and
//! clamp on every device, and malformed clips and rigs.

mod common;

use common::cli::{p, run, run_err, run_ok, s, tmp};
use glam::{DQuat, DVec3};
use serde_json::Value;
use std::path::Path;
use swingtwist::motion::euler::ChannelOrder;
use swingtwist::motion::{BvhReader, Frames};
use swingtwist::{Joint, Status};

const CLIP: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/test_mocapbank.bvh");
const RIG: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/mocap-rig.toml");
/// The older form of rig, on the paper's joints: most frames out, for the clamp.
const TIGHT_RIG: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/paper-rig.toml");
const ORDERS: [[usize; 3]; 6] = [[0, 1, 2], [0, 2, 1], [1, 0, 2], [1, 2, 0], [2, 0, 1], [2, 1, 0]];
const DEVICES: [&str; 4] = ["reference", "cpu", "gpu", "auto"];

fn order_name(order: [usize; 3]) -> String {
    order.iter().map(|&a| ["X", "Y", "Z"][a]).collect()
}

/// A clip of a root (six channels) and one joint `Arm` (rotation channels in `order`, its child
/// along +z), one frame a row of `arm` angles (degrees, listed order); the root's values are
/// fixed and distinctive.
fn one_joint_clip(order: [usize; 3], arm: &[[f64; 3]]) -> String {
    let channels: Vec<String> = order.iter().map(|&a| format!("{}rotation", ["X", "Y", "Z"][a])).collect();
    let mut text = format!(
        "HIERARCHY\nROOT Hips\n{{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n  \
         JOINT Arm\n  {{\n    OFFSET 1 2 3\n    CHANNELS 3 {}\n    End Site\n    {{\n      OFFSET 0 0 10\n    }}\n  }}\n}}\n\
         MOTION\nFrames: {}\nFrame Time: 0.01\n",
        channels.join(" "),
        arm.len()
    );
    for (k, a) in arm.iter().enumerate() {
        text.push_str(&format!("{k}.25 -1.5 7 0.5 -0.25 3 {} {} {}\n", a[0], a[1], a[2]));
    }
    text
}

/// A rig of `Arm` with `limits`, reference +x (so that at rest q is the identity).
fn arm_rig(limits: &str) -> String {
    format!("[[joint]]\nbvh = \"Arm\"\nlimits = \"{limits}\"\nreference = [1.0, 0.0, 0.0]\n")
}

fn write(dir: &tempfile::TempDir, name: &str, text: &str) -> std::path::PathBuf {
    let path = p(dir, name);
    std::fs::write(&path, text).unwrap();
    path
}

fn angle(a: [f64; 4], b: [f64; 4]) -> f64 {
    swingtwist::swing_twist::orientation_angle(DQuat::from_array(a), DQuat::from_array(b))
}

/// Every frame's values of a clip.
fn frame_values(path: &Path) -> Vec<Vec<f64>> {
    let mut reader = BvhReader::open(path).unwrap();
    let per = reader.hierarchy().values_per_frame;
    let mut frames = Frames::default();
    let mut out = Vec::new();
    while reader.next_frames(1000, false, &mut frames).unwrap() {
        out.extend(frames.values.chunks_exact(per).map(<[f64]>::to_vec));
    }
    out
}

fn read_quats(path: &Path) -> Vec<[f64; 4]> {
    swingtwist::io::read_orientations(path).unwrap().0
}

#[test]
fn each_channel_order_gives_the_product_in_the_listed_order() {
    let dir = tmp();
    let angles = [[30.0, -50.0, 120.0], [-170.0, 89.5, 10.0], [0.0, 0.0, 0.0], [45.0, 90.0, -30.0]];
    for order in ORDERS {
        let clip = write(&dir, "arm.bvh", &one_joint_clip(order, &angles));
        let rig = write(&dir, "rig.toml", &arm_rig("paper-shoulder"));
        let out = p(&dir, "q.npy");
        run_ok(&["motion", "export", s(&clip), "--rig", s(&rig), "--joint", "Arm", "-o", s(&out)]);
        let qs = read_quats(&out);
        assert_eq!(qs.len(), angles.len());
        let axis = |k: usize| [DVec3::X, DVec3::Y, DVec3::Z][k];
        for (q, a) in qs.iter().zip(&angles) {
            // The limit frame is the BVH frame here (limb +z, reference +x): q = R.
            let expected =
                (0..3).fold(DQuat::IDENTITY, |r, k| r * DQuat::from_axis_angle(axis(order[k]), a[k].to_radians()));
            let off = angle(*q, expected.to_array());
            assert!(off < 1e-12, "{}: {a:?} gave {q:?}, {off:e} rad from R = R1·R2·R3", order_name(order));
        }
        // And back: each frame's angles from its rotation, nearest the frame's own values.
        let o = ChannelOrder(order);
        for a in &angles {
            let r = o.rotation(*a);
            let back = o.angles(r, *a);
            let off = angle(o.rotation(back).to_array(), r.to_array());
            assert!(off < 1e-12, "{}: {a:?} back as {back:?}, {off:e} rad off", order_name(order));
            if a[1].abs() < 89.0 {
                for k in 0..3 {
                    assert!((back[k] - a[k]).abs() < 1e-9, "{}: {a:?} back as {back:?}", order_name(order));
                }
            }
        }
    }
}

#[test]
fn euler_angles_follow_the_previous_frame_across_turns() {
    let o = ChannelOrder([2, 0, 1]);
    let mut previous = [170.0, 20.0, -175.0];
    // A rotation turning steadily through ±180° in the first and third channels.
    for k in 0..200 {
        let t = k as f64;
        let a = [170.0 + 2.0 * t, 20.0 + 0.1 * t, -175.0 - 3.0 * t];
        let got = o.angles(o.rotation(a), previous);
        for c in 0..3 {
            assert!((got[c] - a[c]).abs() < 1e-9, "step {k}: {got:?} where the continuous curve is at {a:?}");
        }
        previous = got;
    }
}

#[test]
fn at_gimbal_lock_the_first_angle_stays_and_the_rotation_is_kept() {
    for order in ORDERS {
        let o = ChannelOrder(order);
        // The middle angle through ±90°, where only the outer angles' sum or difference counts.
        for middle in [90.0, -90.0, 89.99999999, -90.00000001] {
            let previous = [33.0, middle, -12.0];
            let r = o.rotation([40.0, middle, 25.0]);
            let got = o.angles(r, previous);
            let off = angle(o.rotation(got).to_array(), r.to_array());
            assert!(off < 1e-9, "{} at {middle}: {got:?} is {off:e} rad off", order_name(order));
            assert!(
                (got[0] - 33.0).abs() < 1e-6,
                "{} at {middle}: the first angle moved to {}",
                order_name(order),
                got[0]
            );
        }
    }
}

#[test]
fn check_of_a_clip_of_the_stress_families_agrees_with_classify() {
    let dir = tmp();
    for (order, limits) in
        [([2, 0, 1], "paper-shoulder"), ([0, 1, 2], "paper-hip"), ([2, 1, 0], "paper-shoulder-polygon")]
    {
        let joint = Joint::load(limits).unwrap();
        let o = ChannelOrder(order);
        let mut qs = Vec::new();
        let mut angles = Vec::new();
        for family in swingtwist::stress::families(&joint, 300, 7) {
            for q in family.quats {
                let q = DQuat::from_array(q);
                // A clip holds rotations: no bad values, and scales a normalization keeps.
                if !(q.length().is_finite() && q.length() > 1e-6) {
                    continue;
                }
                let q = q.normalize();
                angles.push(o.angles(q, [0.0; 3]));
                qs.push(q.to_array());
            }
        }
        let clip = write(&dir, "families.bvh", &one_joint_clip(order, &angles));
        let rig = write(&dir, "rig.toml", &arm_rig(limits));
        let table = p(&dir, "frames.csv");
        let summary =
            run_ok(&["motion", "check", s(&clip), "--rig", s(&rig), "--per-frame", s(&table), "--device", "reference"]);
        let rows: Vec<Vec<String>> = std::fs::read_to_string(&table)
            .unwrap()
            .lines()
            .skip(1)
            .map(|l| l.split(',').map(String::from).collect())
            .collect();
        assert_eq!(rows.len(), qs.len());
        let mut counts = [0usize; 5];
        let mut compared = 0;
        for (k, (q, row)) in qs.iter().zip(&rows).enumerate() {
            let c = joint.classify(*q);
            counts[c.status as usize] += 1;
            // Rows within rounding of a bound may fall either side after the trip through
            // degrees, and a singular row's twist moves by rounding over the distance to the
            // singular direction.
            if c.swing_margin.abs() < 1e-9 || c.twist_margin.abs() < 1e-9 || c.singular {
                continue;
            }
            compared += 1;
            assert_eq!(
                row[2],
                (c.status as u8).to_string(),
                "{limits} frame {k}: {q:?} is {c:?}, the check says {row:?}"
            );
        }
        assert!(compared > qs.len() * 9 / 10, "{limits}: only {compared} of {} rows compared", qs.len());
        let j = &summary["joints"][0];
        for status in Status::ALL {
            let n = j["counts"][status.name()].as_u64().unwrap() as usize;
            assert!(
                n.abs_diff(counts[status as usize]) <= qs.len() - compared,
                "{limits} {}: {n} vs {counts:?}",
                status.name()
            );
        }
        assert!(
            counts[Status::Valid as usize] > 0 && counts[Status::Valid as usize] < qs.len(),
            "{limits}: {counts:?}"
        );
    }
}

/// The per-frame table as (frame, joint, status, swing margin, twist margin, singular).
fn table(path: &Path) -> Vec<(usize, String, u8, f64, f64, u8)> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            (
                f[0].parse().unwrap(),
                f[1].into(),
                f[2].parse().unwrap(),
                f[3].parse().unwrap(),
                f[4].parse().unwrap(),
                f[5].parse().unwrap(),
            )
        })
        .collect()
}

#[test]
fn the_real_clip_checks_as_its_export_classifies_on_every_device() {
    let dir = tmp();
    let (_, joints) = swingtwist::motion::open(Path::new(CLIP), Path::new(RIG)).unwrap();
    assert_eq!(joints.len(), 4);
    for device in DEVICES {
        let per_frame = p(&dir, &format!("{device}.csv"));
        let summary =
            run_ok(&["motion", "check", CLIP, "--rig", RIG, "--per-frame", s(&per_frame), "--device", device]);
        assert_eq!(summary["frames"], 455);
        assert_eq!(summary["frame_time"], 0.033333);
        for key in ["input", "rig", "output", "device", "adapter", "elapsed_s", "cpu_path"] {
            assert!(summary.get(key).is_some(), "{device}: no `{key}` in {summary}");
        }
        let rows = table(&per_frame);
        assert_eq!(rows.len(), 455 * 4);
        for (k, joint) in joints.iter().enumerate() {
            let q = p(&dir, "q.npy");
            run_ok(&["motion", "export", CLIP, "--rig", RIG, "--joint", &joint.bvh, "-o", s(&q)]);
            let archive = p(&dir, "c.npz");
            run_ok(&[
                "classify",
                "--joint",
                &joint.limits_name,
                "--input",
                s(&q),
                "--output",
                s(&archive),
                "--device",
                device,
            ]);
            let npz = common::cli::read_npz(&archive);
            let field = |name: &str| {
                npz.iter().find(|(n, _)| n.trim_end_matches(".npy") == name).map(|(_, a)| a.2.clone()).unwrap()
            };
            let (status, swing, twist) =
                (field("status"), common::cli::f64s(&field("swing_margin")), common::cli::f64s(&field("twist_margin")));
            let mine: Vec<_> = rows.iter().filter(|r| r.1 == joint.bvh).collect();
            assert_eq!(mine.len(), 455);
            let mut worst = (f64::INFINITY, 0);
            for (f, r) in mine.iter().enumerate() {
                assert_eq!(r.0, f);
                assert_eq!(r.2, status[f], "{device} {} frame {f}", joint.bvh);
                assert!(
                    common::cli::same(r.3, swing[f]) && common::cli::same(r.4, twist[f]),
                    "{device} {} frame {f}: {r:?}",
                    joint.bvh
                );
                if swing[f] < worst.0 {
                    worst = (swing[f], f);
                }
            }
            let j = &summary["joints"][k];
            assert_eq!(j["bvh_joint"], joint.bvh.as_str());
            // serde_json's default parsing may be an ulp off the shortest form printed.
            assert_close!(j["worst_swing_margin"].as_f64().unwrap(), worst.0, 1e-15);
            assert_eq!(j["worst_swing_frame"], worst.1);
            let valid = status.iter().filter(|&&c| c == 0).count();
            assert_eq!(j["counts"]["valid"], valid);
            let first_invalid = status.iter().position(|&c| c != 0);
            assert_eq!(j["first_invalid_frame"], serde_json::json!(first_invalid));
            let longest = status.split(|&c| c == 0).map(<[u8]>::len).max().unwrap();
            assert_eq!(j["longest_invalid_run"], longest);
        }
    }
}

#[test]
fn a_clamped_clip_checks_valid_on_every_device_and_keeps_the_rest() {
    let dir = tmp();
    let out = p(&dir, "clamped.bvh");
    let before = run_ok(&["motion", "check", CLIP, "--rig", TIGHT_RIG, "--device", "reference"]);
    let clamped = run_ok(&["motion", "clamp", CLIP, "--rig", TIGHT_RIG, "-o", s(&out), "--device", "cpu"]);
    for (j, b) in clamped["joints"].as_array().unwrap().iter().zip(before["joints"].as_array().unwrap()) {
        assert_eq!(j["changed"], 455 - b["counts"]["valid"].as_u64().unwrap(), "{j}");
        assert!(j["largest_correction"].as_f64().unwrap() >= -b["worst_swing_margin"].as_f64().unwrap().min(0.0));
    }
    assert!(clamped["joints"][0]["changed"].as_u64().unwrap() > 0);
    for device in DEVICES {
        let after = run_ok(&["motion", "check", s(&out), "--rig", TIGHT_RIG, "--device", device]);
        for j in after["joints"].as_array().unwrap() {
            assert_eq!(j["counts"]["valid"], 455, "{device}: {j}");
            assert_eq!(j["first_invalid_frame"], Value::Null);
        }
    }
    // The header byte for byte; unrigged channels and valid frames' values unchanged; every
    // changed rotation is the clamp of the original's orientation.
    let (original, written) = (std::fs::read_to_string(CLIP).unwrap(), std::fs::read_to_string(&out).unwrap());
    let header_end = original.find("Frame Time:").unwrap();
    assert_eq!(original[..header_end], written[..header_end]);
    let (a, b) = (frame_values(Path::new(CLIP)), frame_values(&out));
    assert_eq!(a.len(), b.len());
    let (_, joints) = swingtwist::motion::open(Path::new(CLIP), Path::new(TIGHT_RIG)).unwrap();
    let rigged: Vec<usize> = joints.iter().flat_map(|j| j.value_index).collect();
    for (f, (x, y)) in a.iter().zip(&b).enumerate() {
        for c in (0..x.len()).filter(|c| !rigged.contains(c)) {
            assert_eq!(x[c], y[c], "frame {f}, channel {c}: an unrigged channel changed");
        }
        for j in &joints {
            let q = j.orientation(x);
            if j.limits.status_only(q) == Status::Valid {
                assert_eq!(j.values(x), j.values(y), "frame {f}: {}'s valid frame changed", j.bvh);
            } else {
                // Written with the clip's 2 decimals: within three times the rounding of three
                // channels (half a unit in the last place each) of the clamp, the clamp moved
                // inward by the least step that the rounding leaves valid.
                let rounding = 3f64.sqrt() * 0.5e-2f64.to_radians();
                let off = angle(j.orientation(y), j.limits.clamp(q));
                assert!(off < 3.0 * rounding, "frame {f}: {} written {off:e} rad from its clamp", j.bvh);
            }
        }
    }
    // Continuity: where a frame or the one before it was rewritten, no channel jumps (the
    // original has a 360° wrap, in a joint the clamp leaves alone).
    for j in &joints {
        for c in j.value_index {
            for f in 1..a.len() {
                let rewritten = a[f][c] != b[f][c] || a[f - 1][c] != b[f - 1][c];
                let step = (b[f][c] - b[f - 1][c]).abs();
                assert!(!rewritten || step < 90.0, "{} channel {c}: a step of {step}° into frame {f}", j.bvh);
            }
        }
    }
    // A rewritten value is written with the decimals of the one it replaces (2 in this clip).
    let motion_lines = |text: &str| -> Vec<Vec<String>> {
        let start = text.find("Frame Time:").unwrap();
        text[start..].lines().skip(1).map(|l| l.split_whitespace().map(str::to_string).collect()).collect()
    };
    let decimals = |token: &str| token.split_once('.').map_or(0, |(_, f)| f.len());
    let (was, now) = (motion_lines(&original), motion_lines(&written));
    let mut rewritten = 0;
    for (x, y) in was.iter().zip(&now) {
        for (a, b) in x.iter().zip(y).filter(|(a, b)| a != b) {
            assert_eq!(decimals(b), decimals(a), "`{a}` rewritten as `{b}`");
            rewritten += 1;
        }
    }
    assert!(rewritten > 0);
}

#[test]
fn valid_lines_are_copied_as_written() {
    let dir = tmp();
    // Three frames: the first and last inside the shoulder's limits, the middle far outside.
    let mut text = one_joint_clip([2, 0, 1], &[[5.0, 10.0, 0.0], [0.0, 150.0, 0.0], [1.0, 2.0, 3.0]]);
    text = text.replace("0.25 -1.5 7 0.5 -0.25 3 5 10 0", "0.25   -1.50 7.000 0.5 -0.25 3 5.0 10.00 0");
    let clip = write(&dir, "arm.bvh", &text);
    let rig = write(&dir, "rig.toml", &arm_rig("paper-shoulder"));
    let out = p(&dir, "out.bvh");
    let summary = run_ok(&["motion", "clamp", s(&clip), "--rig", s(&rig), "-o", s(&out)]);
    assert_eq!(summary["joints"][0]["changed"], 1);
    let written = std::fs::read_to_string(&out).unwrap();
    let lines: Vec<&str> = written.lines().collect();
    let n = lines.len();
    assert_eq!(lines[n - 3], "0.25   -1.50 7.000 0.5 -0.25 3 5.0 10.00 0");
    assert_eq!(lines[n - 1], "2.25 -1.5 7 0.5 -0.25 3 1 2 3");
    assert!(lines[n - 2].starts_with("1.25 -1.5 7 0.5 -0.25 3 "), "{}", lines[n - 2]);
    // A clip with CRLF line ends reads the same and keeps them.
    let crlf = write(&dir, "crlf.bvh", &text.replace('\n', "\r\n"));
    let out = p(&dir, "crlf-out.bvh");
    let summary = run_ok(&["motion", "clamp", s(&crlf), "--rig", s(&rig), "-o", s(&out)]);
    assert_eq!(summary["joints"][0]["changed"], 1);
    assert_eq!(std::fs::read_to_string(&out).unwrap(), written.replace('\n', "\r\n"));
}

fn assert_says(err: &str, path: &Path, line: usize, words: &[&str]) {
    let at = format!("{}: line {line}", path.display());
    assert!(err.contains(&at), "`{at}` not in: {err}");
    for w in words {
        assert!(err.contains(w), "`{w}` not in: {err}");
    }
}

#[test]
fn malformed_clips_are_refused_with_their_line_and_nothing_written() {
    let dir = tmp();
    let good = one_joint_clip([2, 0, 1], &[[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]]);
    let rig = write(&dir, "rig.toml", &arm_rig("paper-shoulder"));
    let frame_line = good.lines().count() - 1;
    let cases: Vec<(String, usize, Vec<&str>)> = vec![
        (
            good.replacen("    }\n  }\n}\n", "    }\n  }\n", 1),
            15,
            vec!["`MOTION` before the `}` that closes joint `Hips` (line 2)", "do not balance"],
        ),
        (good.replace("End Site", "End Sight"), 10, vec!["`Sight`", "`Site`"]),
        (good.replacen("}\nMOTION", "}\n}\nMOTION", 1), 16, vec!["a `}` too many"]),
        (good.replace("JOINT Arm", "BONE Arm"), 6, vec!["`BONE`"]),
        (
            good.replace("Zrotation Xrotation Yrotation", "Zrotation Xrotation Wrotation"),
            5,
            vec!["unknown channel `Wrotation`"],
        ),
        (good.replace("4 5 6\n", "4 5\n"), frame_line + 1, vec!["too few", "take 9"]),
        (good.replace("4 5 6\n", "4 5 6 7\n"), frame_line + 1, vec!["too many"]),
        (good.replace("4 5 6\n", "4 x 6\n"), frame_line + 1, vec!["`x` is not a number"]),
        (good.replace("Frames: 2", "Frames: 3"), frame_line + 1, vec!["ends after 2 frame lines", "says 3"]),
        (good.replace("Frames: 2", "Frames: 1"), frame_line + 1, vec!["more frame lines", "(1)"]),
        (good.replace("Frame Time: 0.01", "Frame Time: 0"), 18, vec!["above 0"]),
    ];
    for (text, line, words) in cases {
        let clip = write(&dir, "bad.bvh", &text);
        for args in [
            vec!["motion", "check", s(&clip), "--rig", s(&rig)],
            vec!["motion", "clamp", s(&clip), "--rig", s(&rig), "-o", s(&p(&dir, "out.bvh"))],
            vec!["motion", "export", s(&clip), "--rig", s(&rig), "--joint", "Arm", "-o", s(&p(&dir, "out.npy"))],
        ] {
            let err = run_err(&args);
            assert_says(&err, &clip, line, &words);
        }
        assert!(!p(&dir, "out.bvh").exists() && !p(&dir, "out.npy").exists(), "an output was left behind");
        let leftovers: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .filter_map(|e| e.ok())
            .filter(|e| e.file_name().to_string_lossy().ends_with(".partial"))
            .collect();
        assert!(leftovers.is_empty(), "{leftovers:?}");
    }
}

#[test]
fn malformed_rigs_are_refused_with_their_key_and_line() {
    let dir = tmp();
    let mut clip_text = one_joint_clip([2, 0, 1], &[[1.0, 2.0, 3.0]]);
    // A joint with two rotation channels only, and one whose child sits at its origin.
    clip_text = clip_text.replace(
        "    End Site\n    {\n      OFFSET 0 0 10\n    }\n",
        "    JOINT Hand\n    {\n      OFFSET 0 0 10\n      CHANNELS 2 Xrotation Yrotation\n      End Site\n      {\n        OFFSET 0 0 0\n      }\n    }\n",
    );
    clip_text = clip_text.replace("-0.25 3 1 2 3", "-0.25 3 1 2 3 4 5");
    let clip = write(&dir, "clip.bvh", &clip_text);
    let cases = [
        (
            "[[joint]]\nbvh = \"Elbow\"\nlimits = \"paper-shoulder\"\nreference = [1.0, 0.0, 0.0]\n",
            2,
            "joint.bvh",
            "no joint `Elbow`",
        ),
        (
            "[[joint]]\nbvh = \"Hand\"\nlimits = \"paper-shoulder\"\nreference = [1.0, 0.0, 0.0]\nlimb = [0.0, 0.0, 1.0]\n",
            2,
            "joint.bvh",
            "XY",
        ),
        (
            "[[joint]]\nbvh = \"Arm\"\nlimits = \"paper-shoulder\"\nreference = [0.0, 0.0, 0.0]\n",
            4,
            "joint.reference",
            "zero",
        ),
        (
            "[[joint]]\nbvh = \"Arm\"\nlimits = \"paper-shoulder\"\nreference = [0.0, 0.0, 2.0]\n",
            4,
            "joint.reference",
            "0.000° from the limb (its first child's OFFSET, the default of `limb`)",
        ),
        (
            "[[joint]]\nbvh = \"Arm\"\nlimits = \"paper-shoulder\"\nreference = [1.0, 0.0, 0.0]\ncenter = [3.0, 0.0, 0.0]\n",
            5,
            "joint.center",
            "`center` is 0.000° from `reference`",
        ),
        (
            "[[joint]]\nbvh = \"Arm\"\nlimits = \"paper-shoulder\"\nreference = [1.0, 0.0]\n",
            4,
            "joint.reference",
            "expected 3 numbers",
        ),
        (
            "[[joint]]\nbvh = \"Arm\"\nlimits = \"elbow.toml\"\nreference = [1.0, 0.0, 0.0]\n",
            3,
            "joint.limits",
            "no preset or joint file `elbow.toml`",
        ),
        (
            "[[joint]]\nbvh = \"Arm\"\nlimits = \"paper-shoulder\"\nreference = [1.0, 0.0, 0.0]\ntwist = 3\n",
            5,
            "twist",
            "unknown field",
        ),
        (
            "[[joint]]\nbvh = \"Arm\"\nlimits = \"paper-shoulder\"\nreference = [1.0, 0.0, 0.0]\n[[joint]]\nbvh = \"Arm\"\nlimits = \"paper-hip\"\nreference = [1.0, 0.0, 0.0]\n",
            6,
            "joint.bvh",
            "rigged twice",
        ),
    ];
    for (text, line, key, words) in cases {
        let rig = write(&dir, "rig.toml", text);
        let err = run_err(&["motion", "check", s(&clip), "--rig", s(&rig)]);
        assert!(err.contains(&format!("{}: line {line}: `{key}`", rig.display())), "{text}\n{err}");
        assert!(err.contains(words), "`{words}` not in {err}");
    }
    // A joint without a child offset needs its limb given.
    let rig = write(
        &dir,
        "rig.toml",
        "[[joint]]\nbvh = \"Hand\"\nlimits = \"paper-shoulder\"\nreference = [1.0, 0.0, 0.0]\n",
    );
    let clip2 = write(
        &dir,
        "clip2.bvh",
        &clip_text
            .replace("CHANNELS 2 Xrotation Yrotation", "CHANNELS 3 Xrotation Yrotation Zrotation")
            .replace("3 4 5\n", "3 4 5 6\n"),
    );
    let err = run_err(&["motion", "check", s(&clip2), "--rig", s(&rig)]);
    assert!(err.contains("give `limb`"), "{err}");
    // A joint file relative to the rig.
    std::fs::create_dir(p(&dir, "limits")).unwrap();
    std::fs::write(
        p(&dir, "limits/cone.toml"),
        "name = \"cone\"\nparametrization = \"axis-angle\"\n[swing]\nshape = \"ellipse\"\nradii_deg = [40.0, 40.0]\n",
    )
    .unwrap();
    let rig = write(
        &dir,
        "rig.toml",
        "[[joint]]\nbvh = \"Arm\"\nlimits = \"limits/cone.toml\"\nreference = [1.0, 0.0, 0.0]\n",
    );
    let out = run(&["motion", "check", s(&clip), "--rig", s(&rig)]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
}
