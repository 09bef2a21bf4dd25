//! `swingtwist motion check | clamp | export`: a BVH clip's rigged joints against their limits,
//! streamed a chunk of frames at a time.

use super::args::{DeviceArgs, MotionCommand};
use super::progress::Progress;
use super::report::print_run;
use super::{evaluator, extension};
use anyhow::{Result, bail};
use glam::DVec3;
use serde_json::json;
use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;
use swingtwist::anatomy::BodyAxes;
use swingtwist::io::{QuatWriter, TextWriter, npy::Dtype};
use swingtwist::motion::{self, BvhReader, BvhWriter, Clamper, Frames, JointRecord};

/// Runs one `motion` command.
pub fn run(command: &MotionCommand) -> Result<()> {
    match command {
        MotionCommand::Check { clip, rig, per_frame, device } => check(clip, rig, per_frame.as_deref(), device),
        MotionCommand::Clamp { clip, rig, output, device } => clamp(clip, rig, output, device),
        MotionCommand::Export { clip, rig, joint, output } => export(clip, rig, joint, output),
        MotionCommand::Rig { clip, output } => propose(clip, output),
        MotionCommand::Plot { clip, rig, output, font } => plot_rig(clip, rig, output, font.as_deref()),
    }
}

use swingtwist::motion::open;

fn check(clip: &Path, rig: &Path, per_frame: Option<&Path>, device: &DeviceArgs) -> Result<()> {
    let started = Instant::now();
    if let Some(path) = per_frame.filter(|p| extension(p) != "csv") {
        bail!("--per-frame {}: the per-frame table is CSV; give a path ending in .csv", path.display());
    }
    let (mut reader, joints) = open(clip, rig)?;
    let evaluator = evaluator(device)?;
    let mut table = per_frame.map(TextWriter::create).transpose()?;
    if let Some(t) = &mut table {
        t.write_str(&format!("{}\n", motion::PER_FRAME_COLUMNS.join(",")))?;
    }
    let per = reader.hierarchy().values_per_frame;
    let progress = Progress::new("motion check", reader.hierarchy().frames as u64);
    let mut records = vec![JointRecord::default(); joints.len()];
    let mut frames = Frames::default();
    let mut text = String::new();
    while reader.next_frames(motion::CHUNK_FRAMES, false, &mut frames)? {
        let classes = motion::classify_chunk(&evaluator, &joints, &frames, per)?;
        for (record, rows) in records.iter_mut().zip(&classes) {
            for (f, c) in rows.iter().enumerate() {
                record.add(frames.first + f, c);
            }
        }
        if let Some(t) = &mut table {
            text.clear();
            let qs: Vec<Vec<[f64; 4]>> = joints.iter().map(|j| motion::orientations(j, &frames, per)).collect();
            for f in 0..frames.count {
                for ((joint, rows), qs) in joints.iter().zip(&classes).zip(&qs) {
                    let c = &rows[f];
                    let [swing, twist] = joint.from_neutral(qs[f]);
                    let _ = writeln!(
                        text,
                        "{},{},{},{},{},{},{swing},{twist}",
                        frames.first + f,
                        joint.bvh,
                        c.status as u8,
                        c.swing_margin,
                        c.twist_margin,
                        u8::from(c.singular)
                    );
                }
            }
            t.write_str(&text)?;
        }
        progress.advance(frames.count as u64);
    }
    if let Some(t) = table {
        t.commit()?;
    }
    let h = reader.hierarchy();
    let joints_json: Vec<_> = joints
        .iter()
        .zip(&records)
        .map(|(j, r)| {
            let mut v = r.json();
            v["bvh_joint"] = json!(j.bvh);
            v["joint"] = json!(j.limits.name);
            v["limits"] = json!(j.limits_name);
            v
        })
        .collect();
    let summary = json!({
        "input": clip.display().to_string(),
        "rig": rig.display().to_string(),
        "output": per_frame.map(|p| p.display().to_string()),
        "frames": h.frames,
        "frame_time": h.frame_time,
        "joints": joints_json,
    });
    print_run(summary, &evaluator, started);
    Ok(())
}

fn clamp(clip: &Path, rig: &Path, output: &Path, device: &DeviceArgs) -> Result<()> {
    let started = Instant::now();
    if extension(output) != "bvh" {
        bail!("-o {}: motion clamp writes a BVH clip; give a path ending in .bvh", output.display());
    }
    let (mut reader, joints) = open(clip, rig)?;
    let evaluator = evaluator(device)?;
    let mut writer = BvhWriter::create(output, reader.hierarchy())?;
    let per = reader.hierarchy().values_per_frame;
    let progress = Progress::new("motion clamp", reader.hierarchy().frames as u64);
    let mut clamper = Clamper::new(joints);
    let mut frames = Frames::default();
    while reader.next_frames(motion::CHUNK_FRAMES, true, &mut frames)? {
        let changed = clamper.clamp_chunk(&evaluator, &mut frames, per)?;
        writer.write(&frames, &changed, per)?;
        progress.advance(frames.count as u64);
    }
    writer.commit()?;
    let h = reader.hierarchy();
    let joints_json: Vec<_> = clamper
        .joints()
        .iter()
        .zip(&clamper.corrections)
        .map(|(j, c)| {
            let mut v = json!({"bvh_joint": j.bvh, "joint": j.limits.name, "limits": j.limits_name});
            c.report(&mut v);
            v
        })
        .collect();
    let summary = json!({
        "input": clip.display().to_string(),
        "rig": rig.display().to_string(),
        "output": output.display().to_string(),
        "frames": h.frames,
        "frame_time": h.frame_time,
        "joints": joints_json,
    });
    print_run(summary, &evaluator, started);
    Ok(())
}

fn propose(clip: &Path, output: &Path) -> Result<()> {
    if extension(output) != "toml" {
        bail!("-o {}: motion rig writes a rig file (TOML); give a path ending in .toml", output.display());
    }
    let reader = BvhReader::open(clip)?;
    let proposal = motion::propose::propose(reader.hierarchy(), &clip.display().to_string())?;
    let mut writer = TextWriter::create(output)?;
    writer.write_str(&proposal.rig)?;
    writer.commit()?;
    let joints: Vec<_> = proposal
        .joints
        .iter()
        .map(|j| {
            json!({
                "bvh_joint": j.bvh, "role": j.role.name(), "side": j.side.name(), "limits": j.limits,
                "parent": j.parent, "child": j.child, "found_by": j.found_by, "rest_angle_deg": j.rest_angle_deg,
            })
        })
        .collect();
    let summary = json!({
        "input": clip.display().to_string(),
        "output": output.display().to_string(),
        "up": proposal.body.up.to_array(),
        "forward": proposal.body.forward.to_array(),
        "joints": joints,
        "notes": proposal.notes,
    });
    println!("{summary}");
    Ok(())
}

fn plot_rig(clip: &Path, rig: &Path, output: &Path, font: Option<&Path>) -> Result<()> {
    let format = swingtwist::plot::Format::from_path(output)?;
    let (reader, joints) = open(clip, rig)?;
    let hierarchy = reader.hierarchy();
    // The body's axes as `motion rig` finds them, or else the BVH convention (y up, z forward).
    let (body, axes_from) = match motion::propose::propose(hierarchy, &clip.display().to_string()) {
        Ok(p) => (p.body, "found from the skeleton"),
        Err(_) => (BodyAxes { up: DVec3::Y, forward: DVec3::Z }, "assumed: y up, z forward"),
    };
    let title = format!("{} on {} at rest", rig.display(), clip.display());
    let bytes = swingtwist::plot::render_rig(hierarchy, &joints, &body, &title, format, font)?;
    swingtwist::io::write_bytes(output, &bytes)?;
    let summary = json!({
        "input": clip.display().to_string(),
        "rig": rig.display().to_string(),
        "output": output.display().to_string(),
        "bvh_joints": joints.iter().map(|j| j.bvh.clone()).collect::<Vec<_>>(),
        "up": body.up.to_array(),
        "forward": body.forward.to_array(),
        "axes": axes_from,
    });
    println!("{summary}");
    Ok(())
}

fn export(clip: &Path, rig: &Path, name: &str, output: &Path) -> Result<()> {
    let started = Instant::now();
    let ext = extension(output);
    if ext != "npy" && ext != "csv" {
        bail!("-o {}: motion export writes .npy or .csv; give a path ending in one of them", output.display());
    }
    let (mut reader, joints) = open(clip, rig)?;
    let Some(joint) = joints.iter().find(|j| j.bvh == name) else {
        let rigged: Vec<&str> = joints.iter().map(|j| j.bvh.as_str()).collect();
        bail!("--joint {name}: the rig does not rig `{name}` (it rigs {})", rigged.join(", "));
    };
    let h = reader.hierarchy();
    let per = h.values_per_frame;
    let mut writer = if ext == "csv" {
        QuatWriter::csv(output, Dtype::F64)?
    } else {
        QuatWriter::npy(output, Dtype::F64, h.frames)?
    };
    let mut frames = Frames::default();
    while reader.next_frames(motion::CHUNK_FRAMES, false, &mut frames)? {
        writer.write(&motion::orientations(joint, &frames, per))?;
    }
    writer.commit()?;
    let summary = json!({
        "input": clip.display().to_string(),
        "rig": rig.display().to_string(),
        "output": output.display().to_string(),
        "bvh_joint": joint.bvh,
        "joint": joint.limits.name,
        "limits": joint.limits_name,
        "frames": reader.hierarchy().frames,
        "elapsed_s": started.elapsed().as_secs_f64(),
    });
    println!("{summary}");
    Ok(())
}
