//! Rigs that fit real people: the two-sided rig (the limit frame on the parent side, the
//! child's axes on the child side, so that zero twist can be set), `neutral_frame`, `mirror`,
//! the rig `motion rig` proposes from a clip (the MocapBank clip valid in at least 95% of
//! frames for each joint; T-pose and CMU-named skeletons; a skeleton found by its structure),
//! a mirrored clip giving the mirrored joints the same statuses on every device, and the rig
//! and clip errors that name the key or line and the fix.

mod common;

use common::cli::{p, run_err, run_ok, s, tmp};
use glam::{DQuat, DVec3};
use serde_json::Value;
use std::path::{Path, PathBuf};
use swingtwist::motion::BvhReader;
use swingtwist::motion::bvh::Channel;

const CLIP: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/test_mocapbank.bvh");
const DEVICES: [&str; 3] = ["reference", "cpu", "gpu"];
const MOCAP_JOINTS: [&str; 4] = ["LeftShoulder", "RightShoulder", "LeftHip", "RightHip"];

fn write(dir: &tempfile::TempDir, name: &str, text: &str) -> PathBuf {
    let path = p(dir, name);
    std::fs::write(&path, text).unwrap();
    path
}

/// A per-frame row: status, swing and twist margins, swing and twist from neutral (degrees).
#[derive(Clone, Debug)]
struct Row {
    status: u8,
    margins: [f64; 2],
    from_neutral: [f64; 2],
}

/// `motion check --per-frame` on `device`: the summary, and each joint's rows in frame order.
fn check(clip: &Path, rig: &Path, device: &str) -> (Value, Vec<(String, Vec<Row>)>) {
    let dir = tmp();
    let table = p(&dir, "frames.csv");
    let summary = run_ok(&["motion", "check", s(clip), "--rig", s(rig), "--per-frame", s(&table), "--device", device]);
    let text = std::fs::read_to_string(&table).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next().unwrap(), swingtwist::motion::PER_FRAME_COLUMNS.join(","));
    let mut joints: Vec<(String, Vec<Row>)> = Vec::new();
    for line in lines {
        let f: Vec<&str> = line.split(',').collect();
        let row = Row {
            status: f[2].parse().unwrap(),
            margins: [f[3].parse().unwrap(), f[4].parse().unwrap()],
            from_neutral: [f[6].parse().unwrap(), f[7].parse().unwrap()],
        };
        match joints.iter_mut().find(|(n, _)| n == f[1]) {
            Some((_, rows)) => rows.push(row),
            None => joints.push((f[1].to_string(), vec![row])),
        }
    }
    (summary, joints)
}

fn joint_summary<'a>(summary: &'a Value, bvh: &str) -> &'a Value {
    summary["joints"].as_array().unwrap().iter().find(|j| j["bvh_joint"] == bvh).unwrap()
}

fn proposed(dir: &tempfile::TempDir, clip: &Path, name: &str) -> (PathBuf, Value) {
    let rig = p(dir, name);
    let found = run_ok(&["motion", "rig", s(clip), "-o", s(&rig)]);
    (rig, found)
}

/// The proposed rig of the everyday MocapBank clip keeps each of its four joints valid in at
/// least 95% of frames, on every device; `motion clamp` changes only the frames that are out,
/// and its output checks valid.
#[test]
fn the_proposed_rig_finds_the_mocapbank_clip_mostly_valid() {
    let dir = tmp();
    let (rig, found) = proposed(&dir, Path::new(CLIP), "rig.toml");
    let names: Vec<&str> =
        found["joints"].as_array().unwrap().iter().map(|j| j["bvh_joint"].as_str().unwrap()).collect();
    assert_eq!(names, MOCAP_JOINTS, "{found}");
    let limits: Vec<&str> = found["joints"].as_array().unwrap().iter().map(|j| j["limits"].as_str().unwrap()).collect();
    assert_eq!(limits, ["left-shoulder", "right-shoulder", "left-hip", "right-hip"]);
    assert_eq!(found["up"], serde_json::json!([0.0, 1.0, 0.0]));
    assert_eq!(found["forward"], serde_json::json!([0.0, 0.0, 1.0]));
    assert!(found["notes"].to_string().contains("the upper arms hanging"), "{found}");
    let mut valid = Vec::new();
    for device in DEVICES {
        let (summary, _) = check(Path::new(CLIP), &rig, device);
        for bvh in MOCAP_JOINTS {
            let j = joint_summary(&summary, bvh);
            let share = j["counts"]["valid"].as_f64().unwrap() / 455.0;
            assert!(share >= 0.95, "{device}: {bvh} valid in {:.1}% of frames: {j}", 100.0 * share);
        }
        valid.push(MOCAP_JOINTS.map(|b| joint_summary(&summary, b)["counts"]["valid"].clone()));
    }
    assert!(valid.windows(2).all(|w| w[0] == w[1]), "devices differ: {valid:?}");
    let out = p(&dir, "clamped.bvh");
    let clamped = run_ok(&["motion", "clamp", CLIP, "--rig", s(&rig), "-o", s(&out), "--device", "cpu"]);
    let (before, rows) = check(Path::new(CLIP), &rig, "reference");
    for bvh in MOCAP_JOINTS {
        let changed = clamped["joints"].as_array().unwrap().iter().find(|j| j["bvh_joint"] == bvh).unwrap()["changed"]
            .as_u64()
            .unwrap();
        assert_eq!(changed, 455 - joint_summary(&before, bvh)["counts"]["valid"].as_u64().unwrap(), "{bvh}");
    }
    // Frame by frame: exactly the invalid frames' rotation channels changed.
    let (a, b) = (frame_values(Path::new(CLIP)), frame_values(&out));
    let (_, joints) = swingtwist::motion::open(Path::new(CLIP), &rig).unwrap();
    for (joint, (_, rows)) in joints.iter().zip(&rows) {
        for (f, row) in rows.iter().enumerate() {
            let moved = joint.values(&a[f]) != joint.values(&b[f]);
            assert_eq!(moved, row.status != 0, "{} frame {f}: status {}, moved {moved}", joint.bvh, row.status);
        }
    }
    let (after, _) = check(&out, &rig, "reference");
    for bvh in MOCAP_JOINTS {
        assert_eq!(joint_summary(&after, bvh)["counts"]["valid"], 455, "{bvh}");
    }
}

/// Every frame's values of a clip.
fn frame_values(path: &Path) -> Vec<Vec<f64>> {
    let mut reader = BvhReader::open(path).unwrap();
    let per = reader.hierarchy().values_per_frame;
    let mut frames = swingtwist::motion::Frames::default();
    let mut out = Vec::new();
    while reader.next_frames(1000, false, &mut frames).unwrap() {
        out.extend(frames.values.chunks_exact(per).map(<[f64]>::to_vec));
    }
    out
}

/// A number as written, negated as written (exact).
fn negated(token: &str) -> String {
    match token.strip_prefix('-') {
        Some(rest) => rest.to_string(),
        None => format!("-{token}"),
    }
}

/// The clip mirrored through the body's sagittal plane (x ↦ −x): offsets' and positions' x
/// negated, rotations about y and z negated (M·R·M with M = diag(−1, 1, 1)), Left and Right
/// swapped in the names, so that the new RightShoulder is the old LeftShoulder's mirror image.
fn mirrored_clip(text: &str, path: &Path) -> String {
    let reader = BvhReader::open(path).unwrap();
    let h = reader.hierarchy();
    let mut negate = vec![false; h.values_per_frame];
    for j in &h.joints {
        for (k, c) in j.channels.iter().enumerate() {
            negate[j.first_value + k] = matches!(c, Channel::Position(0) | Channel::Rotation(1) | Channel::Rotation(2));
        }
    }
    let header_lines = h.text.lines().count();
    let mut out = String::new();
    for (n, line) in text.lines().enumerate() {
        if n < header_lines {
            let indent = &line[..line.len() - line.trim_start().len()];
            let tokens: Vec<&str> = line.split_whitespace().collect();
            let mirrored = match tokens.first() {
                Some(&"OFFSET") => format!("{indent}OFFSET {} {} {}", negated(tokens[1]), tokens[2], tokens[3]),
                _ => line.replace("Left", "\u{0}").replace("Right", "Left").replace('\u{0}', "Right"),
            };
            out.push_str(&mirrored);
        } else {
            let values: Vec<String> = line
                .split_whitespace()
                .enumerate()
                .map(|(k, v)| if negate[k] { negated(v) } else { v.to_string() })
                .collect();
            out.push_str(&values.join(" "));
        }
        out.push('\n');
    }
    out
}

fn mirror_name(bvh: &str) -> String {
    if let Some(rest) = bvh.strip_prefix("Left") { format!("Right{rest}") } else { format!("Left{}", &bvh[5..]) }
}

/// The mirrored clip, rigged by its own proposed rig (which puts the mirror image of the left
/// shoulder on `right-shoulder`), gives each joint the statuses and margins of its mirror
/// image in the original, frame by frame, on every device.
#[test]
fn a_mirrored_clip_gives_the_mirrored_joints_the_same_statuses() {
    let dir = tmp();
    let original = Path::new(CLIP);
    let mirrored = write(&dir, "mirrored.bvh", &mirrored_clip(&std::fs::read_to_string(CLIP).unwrap(), original));
    let (rig, _) = proposed(&dir, original, "rig.toml");
    let (mirror_rig, found) = proposed(&dir, &mirrored, "mirror-rig.toml");
    let limits: Vec<&str> = found["joints"].as_array().unwrap().iter().map(|j| j["limits"].as_str().unwrap()).collect();
    assert_eq!(limits, ["left-shoulder", "right-shoulder", "left-hip", "right-hip"]);
    for device in DEVICES {
        let (_, a) = check(original, &rig, device);
        let (_, b) = check(&mirrored, &mirror_rig, device);
        for (bvh, rows) in &a {
            let other = mirror_name(bvh);
            let (_, twins) = b.iter().find(|(n, _)| *n == other).unwrap();
            for (f, (x, y)) in rows.iter().zip(twins).enumerate() {
                assert_eq!(x.status, y.status, "{device}: {bvh} frame {f} {x:?}, mirrored {other} {y:?}");
                for k in 0..2 {
                    assert_close!(x.margins[k], y.margins[k], 2e-6, "{device}: {bvh} frame {f}");
                    assert_close!(x.from_neutral[k], y.from_neutral[k], 1e-6, "{device}: {bvh} frame {f}");
                }
            }
        }
    }
}

/// `mirror = true` puts a joint file written for one side on the other: `left-shoulder`
/// mirrored on the right arm is `right-shoulder`.
#[test]
fn mirror_serves_the_other_side() {
    let dir = tmp();
    let (rig, _) = proposed(&dir, Path::new(CLIP), "rig.toml");
    let text = std::fs::read_to_string(&rig).unwrap();
    let swapped = text
        .replace("limits = \"right-shoulder\"", "limits = \"left-shoulder\"\nmirror = true")
        .replace("limits = \"right-hip\"", "limits = \"left-hip\"\nmirror = true");
    let mirrored = write(&dir, "mirror.toml", &swapped);
    let (a, rows_a) = check(Path::new(CLIP), &rig, "reference");
    let (b, rows_b) = check(Path::new(CLIP), &mirrored, "reference");
    assert_eq!(joint_summary(&b, "RightShoulder")["limits"], "left-shoulder (mirrored)");
    for ((name, x), (_, y)) in rows_a.iter().zip(&rows_b) {
        for (f, (x, y)) in x.iter().zip(y).enumerate() {
            assert_eq!(x.status, y.status, "{name} frame {f}");
            assert_close!(x.margins[0], y.margins[0], 1e-9, "{name} frame {f}");
            assert_close!(x.margins[1], y.margins[1], 1e-9, "{name} frame {f}");
        }
    }
    assert_eq!(joint_summary(&a, "RightHip")["counts"]["valid"], joint_summary(&b, "RightHip")["counts"]["valid"]);
}

/// The zero twist is the child's to set: turning `child.x` about the limb by φ shifts every
/// frame's twist by φ and leaves its swing as it was (with the older `reference`, one vector
/// for both sides, turning it only turned the frame about the limb on both sides).
#[test]
fn turning_the_childs_x_about_the_limb_shifts_the_twist() {
    let dir = tmp();
    let (rig, _) = proposed(&dir, Path::new(CLIP), "rig.toml");
    let text = std::fs::read_to_string(&rig).unwrap();
    let (_, joints) = swingtwist::motion::open(Path::new(CLIP), &rig).unwrap();
    let left = &joints[0];
    let [z, x] = [DVec3::Z, DVec3::X].map(|a| left.child_frame() * a);
    let turned = DQuat::from_axis_angle(z, 20f64.to_radians()) * x;
    let vector = |v: DVec3| format!("[{}, {}, {}]", v.x, v.y, v.z);
    let start = text.find("child = { z = [0.1021").unwrap();
    let end = start + text[start..].find('\n').unwrap();
    let edited = format!("{}child = {{ z = {}, x = {} }}{}", &text[..start], vector(z), vector(turned), &text[end..]);
    let turned_rig = write(&dir, "turned.toml", &edited);
    let (_, a) = check(Path::new(CLIP), &rig, "reference");
    let (_, b) = check(Path::new(CLIP), &turned_rig, "reference");
    let (rows_a, rows_b) = (&a[0].1, &b[0].1);
    let mut shifted = 0;
    for (f, (x, y)) in rows_a.iter().zip(rows_b).enumerate() {
        assert_close!(x.from_neutral[0], y.from_neutral[0], 1e-6, "frame {f}: the swing moved");
        let shift =
            swingtwist::swing_twist::wrap_angle((x.from_neutral[1] - y.from_neutral[1]).to_radians()).to_degrees();
        assert_close!(shift.abs(), 20.0, 1e-6, "frame {f}");
        shifted += 1;
    }
    assert_eq!(shifted, 455);
    assert_ne!(
        check(Path::new(CLIP), &rig, "reference").0["joints"][0]["counts"]["twist_out"],
        check(Path::new(CLIP), &turned_rig, "reference").0["joints"][0]["counts"]["twist_out"],
        "a 20° shift of the zero twist should change which frames are out"
    );
}

/// `neutral_frame = N`: frame N is the limits' neutral posture, zero swing and zero twist
/// from it; the per-frame table says so.
#[test]
fn a_neutral_frame_is_zero_swing_and_zero_twist_from_neutral() {
    let dir = tmp();
    let rig = write(
        &dir,
        "rig.toml",
        "[[joint]]\nbvh = \"LeftShoulder\"\nlimits = \"left-shoulder\"\nbody = { up = [0.0, 1.0, 0.0], forward = [0.0, 0.0, 1.0] }\nneutral_frame = 40\n\n\
         [[joint]]\nbvh = \"LeftHip\"\nlimits = \"left-hip\"\nparent = { z = [0.0, -1.0, 0.0], x = [1.0, 0.0, 0.0] }\nneutral_frame = 3\n",
    );
    let (_, rows) = check(Path::new(CLIP), &rig, "cpu");
    for (joint, frame) in [(0, 40), (1, 3)] {
        let row = &rows[joint].1[frame];
        assert!(row.from_neutral[0].abs() < 1e-6 && row.from_neutral[1].abs() < 1e-6, "{}: {row:?}", rows[joint].0);
        assert_eq!(row.status, 0);
    }
    let far = write(
        &dir,
        "far.toml",
        "[[joint]]\nbvh = \"LeftHip\"\nlimits = \"left-hip\"\nparent = { z = [0.0, -1.0, 0.0], x = [1.0, 0.0, 0.0] }\nneutral_frame = 455\n",
    );
    let err = run_err(&["motion", "check", CLIP, "--rig", s(&far)]);
    assert!(err.contains("line 5: `joint.neutral_frame`") && err.contains("past the clip's last frame (454"), "{err}");
}

/// A T-pose skeleton with Mixamo's names, and one with CMU's (where `LeftShoulder` is the
/// clavicle and `LeftArm` the upper arm): the proposal finds the upper arms and thighs, tells
/// the rest pose, and its neutral (the T-pose's arms lowered about the forward axis) is zero
/// swing and zero twist from each preset's neutral.
#[test]
fn t_pose_and_cmu_skeletons_are_rigged() {
    let dir = tmp();
    for (names, prefix, rest_x) in [
        (
            ["Hips", "Spine", "Neck", "Head", "Shoulder", "Arm", "ForeArm", "Hand", "UpLeg", "Leg", "Foot"],
            "mixamorig:",
            1.0,
        ),
        (["Hips", "Spine", "Neck", "Head", "Shoulder", "Arm", "ForeArm", "Hand", "UpLeg", "Leg", "Foot"], "", 0.6),
    ] {
        let clip_text = humanoid(&names, prefix, rest_x);
        let clip = write(&dir, "humanoid.bvh", &clip_text);
        let (rig, found) = proposed(&dir, &clip, "rig.toml");
        let bvh: Vec<&str> =
            found["joints"].as_array().unwrap().iter().map(|j| j["bvh_joint"].as_str().unwrap()).collect();
        let expected: Vec<String> =
            ["LeftArm", "RightArm", "LeftUpLeg", "RightUpLeg"].iter().map(|n| format!("{prefix}{n}")).collect();
        assert_eq!(bvh, expected, "{found}");
        let pose = if rest_x == 1.0 { "a T-pose" } else { "an A-pose" };
        assert!(found["notes"].to_string().contains(&format!("the upper arms {pose}")), "{found}");
        // Frame 0 is the rest pose; frame 1 lowers each arm to hang (about the forward axis).
        let (_, rows) = check(&clip, &rig, "reference");
        for (name, rows) in &rows {
            let neutral = &rows[1];
            assert!(
                neutral.from_neutral[0].abs() < 1e-5 && neutral.from_neutral[1].abs() < 1e-5,
                "{name}: {neutral:?}"
            );
            assert_eq!(neutral.status, 0, "{name}");
        }
    }
}

/// A humanoid BVH of two frames: the rest pose (arms out at `rest_x` of the way to
/// horizontal: 1 is a T-pose), then the arms lowered about the forward axis to hang. Y up,
/// z forward, +x the body's left; names from `names` (hips, spine, neck, head, clavicle,
/// upper arm, forearm, hand, thigh, shin, foot), Left/Right-prefixed after `prefix`.
fn humanoid(names: &[&str; 11], prefix: &str, rest_x: f64) -> String {
    let [hips, spine, neck, head, clavicle, arm, forearm, hand, thigh, shin, foot] = *names;
    let angle = rest_x * 90f64.to_radians();
    let (ax, ay) = (angle.sin(), -angle.cos());
    let mut out = format!(
        "HIERARCHY\nROOT {prefix}{hips}\n{{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
    );
    out += &format!(" JOINT {prefix}{spine}\n {{\n  OFFSET 0 10 0\n  CHANNELS 3 Zrotation Xrotation Yrotation\n");
    out += &format!("  JOINT {prefix}{neck}\n  {{\n   OFFSET 0 30 0\n   CHANNELS 3 Zrotation Xrotation Yrotation\n");
    out += &format!(
        "   JOINT {prefix}{head}\n   {{\n    OFFSET 0 8 0\n    CHANNELS 3 Zrotation Xrotation Yrotation\n    End Site\n    {{\n     OFFSET 0 15 0\n    }}\n   }}\n  }}\n"
    );
    for (side, s) in [("Left", 1.0), ("Right", -1.0)] {
        out += &format!(
            "  JOINT {prefix}{side}{clavicle}\n  {{\n   OFFSET {} 25 0\n   CHANNELS 3 Zrotation Xrotation Yrotation\n",
            s * 3.0
        );
        out += &format!(
            "   JOINT {prefix}{side}{arm}\n   {{\n    OFFSET {} 0 0\n    CHANNELS 3 Zrotation Xrotation Yrotation\n",
            s * 14.0
        );
        out += &format!(
            "    JOINT {prefix}{side}{forearm}\n    {{\n     OFFSET {} {} 0\n     CHANNELS 3 Zrotation Xrotation Yrotation\n",
            s * 28.0 * ax,
            28.0 * ay
        );
        out += &format!(
            "     JOINT {prefix}{side}{hand}\n     {{\n      OFFSET {} {} 0\n      CHANNELS 3 Zrotation Xrotation Yrotation\n      End Site\n      {{\n       OFFSET {} {} 0\n      }}\n     }}\n    }}\n   }}\n  }}\n",
            s * 25.0 * ax,
            25.0 * ay,
            s * 8.0 * ax,
            8.0 * ay
        );
    }
    out += " }\n";
    for (side, s) in [("Left", 1.0), ("Right", -1.0)] {
        out += &format!(
            " JOINT {prefix}{side}{thigh}\n {{\n  OFFSET {} -2 0\n  CHANNELS 3 Zrotation Xrotation Yrotation\n",
            s * 9.0
        );
        out += &format!(
            "  JOINT {prefix}{side}{shin}\n  {{\n   OFFSET 0 -45 0\n   CHANNELS 3 Zrotation Xrotation Yrotation\n"
        );
        out += &format!(
            "   JOINT {prefix}{side}{foot}\n   {{\n    OFFSET 0 -42 0\n    CHANNELS 3 Zrotation Xrotation Yrotation\n    End Site\n    {{\n     OFFSET 0 -6 15\n    }}\n   }}\n  }}\n }}\n"
        );
    }
    out += "}\nMOTION\nFrames: 2\nFrame Time: 0.033333\n";
    // Joints in file order: hips, spine, neck, head, (clavicle, arm, forearm, hand) × 2, (thigh, shin, foot) × 2.
    let lowered = -rest_x * 90.0;
    let frame = |arm_z: [f64; 2]| {
        let mut v = vec!["0".to_string(); 6 + 3 * 3];
        for z in arm_z {
            v.extend(["0".into(), "0".into(), "0".into()]);
            v.extend([format!("{z}"), "0".into(), "0".into()]);
            v.extend(std::iter::repeat_n("0".to_string(), 6));
        }
        v.extend(std::iter::repeat_n("0".to_string(), 18));
        v.join(" ")
    };
    out += &format!("{}\n{}\n", frame([0.0, 0.0]), frame([lowered, -lowered]));
    out
}

/// A skeleton whose joints have no names a person would give (j1, j2, …) is rigged by its
/// structure: the limbs are the longest chains, the sides where they lie.
#[test]
fn a_skeleton_without_telling_names_is_rigged_by_its_structure() {
    let dir = tmp();
    let names = ["j0", "j1", "j2", "j3", "c", "a", "f", "h", "t", "s", "k"];
    let mut text = humanoid(&names, "", 0.0);
    for (from, to) in [("Left", "p"), ("Right", "q")] {
        text = text.replace(from, to);
    }
    let clip = write(&dir, "plain.bvh", &text);
    let (rig, found) = proposed(&dir, &clip, "rig.toml");
    let bvh: Vec<&str> = found["joints"].as_array().unwrap().iter().map(|j| j["bvh_joint"].as_str().unwrap()).collect();
    assert_eq!(bvh, ["pa", "qa", "pt", "qt"], "{found}");
    let sides: Vec<&str> = found["joints"].as_array().unwrap().iter().map(|j| j["side"].as_str().unwrap()).collect();
    assert_eq!(sides, ["left", "right", "left", "right"]);
    assert!(found["notes"].to_string().contains("structure"), "{found}");
    let (summary, _) = check(&clip, &rig, "reference");
    for j in summary["joints"].as_array().unwrap() {
        assert_eq!(j["counts"]["valid"], 2, "{j}");
    }
}

/// Rig vectors within a degree of parallel are refused naming the keys as written; a
/// two-sided rig misses a side or mixes in the older keys; `body` needs anatomical limits.
#[test]
fn rig_errors_name_the_keys_written_and_the_fix() {
    let dir = tmp();
    // 0.2° from straight down, and from the left upper arm's rest direction (to LeftElbow).
    let tilted = |v: DVec3| {
        let (v, t) = (v.normalize(), 0.2f64.to_radians());
        let w = v * t.cos() + v.cross(DVec3::Z).normalize() * t.sin();
        format!("[{}, {}, {}]", w.x, w.y, w.z)
    };
    let near = tilted(DVec3::NEG_Y);
    let near_limb = tilted(DVec3::new(2.6153, -25.4187, 1.7231));
    let head = "[[joint]]\nbvh = \"LeftShoulder\"\nlimits = \"left-shoulder\"\n";
    let body = "body = { up = [0.0, 1.0, 0.0], forward = [0.0, 0.0, 1.0] }\n";
    let cases: Vec<(String, usize, &str, &str)> = vec![
        (format!("{head}{body}child = {{ x = {near_limb} }}\n"), 5, "joint.child.x", "0.200° from the limb (its first child's OFFSET, the default of `child.z`)"),
        (format!("{head}{body}child = {{ z = [0.0, -1.0, 0.0], x = {near} }}\n"), 5, "joint.child.x", "`child.x` is 0.200° from `child.z`"),
        (format!("{head}parent = {{ z = [0.0, -1.0, 0.0], x = {near} }}\nneutral_frame = 0\n"), 4, "joint.parent.x", "`parent.x` is 0.200° from `parent.z`"),
        (format!("{head}reference = {near_limb}\n"), 4, "joint.reference", "0.200° from the limb"),
        (format!("{head}{body}reference = [1.0, 0.0, 0.0]\n"), 4, "joint.body", "cannot be combined with `reference`"),
        (format!("{head}{body}"), 1, "joint.child", "`neutral_frame = N`"),
        (format!("{head}neutral_frame = 0\n"), 1, "joint.parent", "`body = { up = [...], forward = [...] }`"),
        (format!("{head}{body}limb = [0.0, -1.0, 0.0]\nneutral_frame = 0\n"), 5, "joint.limb", "child = { z = [...], x = [...] }"),
        ("[[joint]]\nbvh = \"LeftShoulder\"\nlimits = \"paper-shoulder\"\nbody = { up = [0.0, 1.0, 0.0], forward = [0.0, 0.0, 1.0] }\nneutral_frame = 0\n".into(), 4, "joint.body", "has none"),
        (format!("{head}body = {{ up = [0.0, 1.0, 0.0], forward = [0.0, 1.0, 0.001] }}\nneutral_frame = 0\n"), 4, "joint.body.forward", "`body.forward` is 0.057° from `body.up`"),
        ("[[joint]]\nbvh = \"LeftShoulder\"\nlimits = \"shoulder\"\nreference = [0.0, 0.0, 1.0]\n".into(), 3, "joint.limits", "now `paper-shoulder`"),
    ];
    for (text, line, key, words) in cases {
        let rig = write(&dir, "rig.toml", &text);
        let err = run_err(&["motion", "check", CLIP, "--rig", s(&rig)]);
        assert!(err.contains(&format!("{}: line {line}: `{key}`", rig.display())), "{text}\n{err}");
        assert!(err.contains(words), "`{words}` not in {err}");
    }
}

/// A clip that begins with a UTF-8 byte-order mark reads as without it (and clamps with its
/// header kept byte for byte); a file that is not BVH is named so at line 1.
#[test]
fn a_byte_order_mark_is_skipped_and_other_files_are_not_bvh() {
    let dir = tmp();
    let (rig, _) = proposed(&dir, Path::new(CLIP), "rig.toml");
    let text = std::fs::read_to_string(CLIP).unwrap();
    let marked = write(&dir, "marked.bvh", &format!("\u{feff}{text}"));
    let (a, _) = check(Path::new(CLIP), &rig, "reference");
    let (b, _) = check(&marked, &rig, "reference");
    assert_eq!(a["joints"], b["joints"]);
    let out = p(&dir, "out.bvh");
    run_ok(&["motion", "clamp", s(&marked), "--rig", s(&rig), "-o", s(&out)]);
    assert!(std::fs::read_to_string(&out).unwrap().starts_with("\u{feff}HIERARCHY"));
    let csv = write(&dir, "q.csv", "x,y,z,w\n0,0,0,1\n");
    let err = run_err(&["motion", "check", s(&csv), "--rig", s(&rig)]);
    assert!(err.contains(&format!("{}: line 1: not a BVH file: it begins `x,y,z,w`", csv.display())), "{err}");
    let binary = p(&dir, "q.npy");
    std::fs::write(&binary, [0x93u8, b'N', b'U', b'M', b'P', b'Y', 1, 0, 0xff, 0xfe]).unwrap();
    let err = run_err(&["motion", "check", s(&binary), "--rig", s(&rig)]);
    assert!(err.contains("line 1: not a BVH file: it is not text"), "{err}");
    let blank = write(&dir, "blank.bvh", "\n\n  HIERARCHY\n");
    let err = run_err(&["motion", "check", s(&blank), "--rig", s(&rig)]);
    assert!(err.contains("ends before its `Frame Time:` line"), "{err}");
}

/// `twist_from_neutral_deg` is the axial rotation a clinician reads: the rest pose (the neutral
/// carried to the rest direction) turned about its own limb towards the body's midline is
/// positive internal rotation on both sides, by the angle turned.
#[test]
fn a_turn_towards_the_midline_is_internal_rotation_on_both_sides() {
    let dir = tmp();
    let (rig, _) = proposed(&dir, Path::new(CLIP), "rig.toml");
    let (_, joints) = swingtwist::motion::open(Path::new(CLIP), &rig).unwrap();
    // The clip's body: up +y, forward +z, so its left is +x; each joint's frame is the root's.
    let forward = DVec3::Z;
    for joint in &joints {
        let limb = joint.child_frame() * DVec3::Z;
        let towards_left = if joint.bvh.starts_with("Left") { 1.0 } else { -1.0 };
        for degrees in [-30.0f64, 20.0] {
            let turn = DQuat::from_axis_angle(limb, degrees.to_radians());
            // Which way the front of the limb swings: medially is towards the other side.
            let medial = (turn * forward).x * -towards_left > 0.0;
            let q = joint.parent_frame().inverse() * turn * joint.child_frame();
            let [swing, twist] = joint.from_neutral(q.to_array());
            let rest = joint.from_neutral((joint.parent_frame().inverse() * joint.child_frame()).to_array());
            // The rig's axes are written to 9 decimals.
            assert!(rest[1].abs() < 1e-6, "{}: the rest pose turns {}°", joint.bvh, rest[1]);
            assert_close!(swing, rest[0], 1e-9, "{}: a turn about the limb moved it", joint.bvh);
            assert_close!(twist, if medial { degrees.abs() } else { -degrees.abs() }, 1e-6, "{} {degrees}°", joint.bvh);
        }
    }
}
