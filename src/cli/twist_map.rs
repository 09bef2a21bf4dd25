//! `swingtwist twist-map`: whether the swing allows each of many directions, and the twist
//! range there.

use super::args::MapFormat;
use super::extension;
use anyhow::{Result, bail};
use serde_json::{Value, json};
use std::path::Path;
use swingtwist::Joint;
use swingtwist::numbers::{degrees, shortest};

/// Writes the twist map of `joint` over `directions` directions.
pub fn run(joint: &str, directions: u32, format: Option<MapFormat>, output: Option<&Path>) -> Result<()> {
    if directions == 0 {
        bail!("--directions 0: give at least one direction");
    }
    let format = match (format, output.map(extension).as_deref()) {
        (Some(format), _) => format,
        (None, Some("json")) => MapFormat::Json,
        (None, None | Some("csv")) => MapFormat::Csv,
        (None, Some(_)) => {
            bail!("{}: give an output ending in .csv or .json, or --format", output.expect("an output").display())
        }
    };
    let joint = Joint::load(joint)?;
    let rows = swingtwist::twist_map::twist_map(&joint, directions);
    let deg = |r: Option<swingtwist::limits::TwistRange>, f: fn(&swingtwist::limits::TwistRange) -> f64| {
        r.map(|r| degrees(f(&r)))
    };
    let text = if format == MapFormat::Csv {
        let mut text = String::from("x,y,z,swing_inside,twist_min_deg,twist_max_deg,allowed_twist_deg\n");
        for r in &rows {
            let opt = |v: Option<f64>| v.map_or(String::new(), shortest);
            text.push_str(&format!(
                "{},{},{},{},{},{},{}\n",
                shortest(r.direction.x),
                shortest(r.direction.y),
                shortest(r.direction.z),
                r.swing_inside as u8,
                opt(deg(r.range, |r| r.min)),
                opt(deg(r.range, |r| r.max)),
                shortest(degrees(r.allowed))
            ));
        }
        text
    } else {
        // Equal-area directions: the mean allowed twist over 2π is the valid fraction of SO(3).
        let mean = rows.iter().map(|r| r.allowed).sum::<f64>() / rows.len() as f64;
        let json_rows: Vec<Value> = rows
            .iter()
            .map(|r| {
                json!({
                    "direction": r.direction.to_array(), "swing_inside": r.swing_inside,
                    "twist_min_deg": deg(r.range, |r| r.min), "twist_max_deg": deg(r.range, |r| r.max),
                    "allowed_twist_deg": degrees(r.allowed),
                })
            })
            .collect();
        let summary = json!({
            "joint": joint.name, "directions": directions, "fraction": mean / std::f64::consts::TAU,
            "map": json_rows,
        });
        format!("{summary}\n")
    };
    match output {
        Some(path) => swingtwist::io::write_text(path, &text)?,
        None => print!("{text}"),
    }
    Ok(())
}
