//! The `swingtwist` command line.

use anyhow::{Result, bail};
use clap::{Parser, Subcommand};
use serde_json::{Value, json};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;
use swingtwist::io::{self, SourceFormat, npy::Dtype};
use swingtwist::limits::{SwingLimit, TwistLimit};
use swingtwist::{Classification, Joint, Status};

#[derive(Parser)]
#[command(name = "swingtwist", version, about = "Swing-twist range-of-motion limits for ball-and-socket joints")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Validate a joint definition and summarize its limits.
    Check {
        /// A joint file (TOML) or preset name.
        joint: String,
        /// Print the summary as JSON.
        #[arg(long)]
        json: bool,
    },
    /// List the built-in presets.
    Presets,
    /// Classify orientations against a joint's limits; writes an .npz of status, margins and
    /// singular flags, prints a JSON summary.
    Classify {
        #[command(flatten)]
        batch: BatchArgs,
        /// The .npz to write.
        #[arg(long)]
        output: PathBuf,
    },
    /// Clamp orientations to the nearest valid ones; writes .npy (input's dtype) or .csv.
    Clamp {
        #[command(flatten)]
        batch: BatchArgs,
        /// The .npy or .csv to write.
        #[arg(long)]
        output: PathBuf,
    },
}

/// What every batch command takes.
#[derive(clap::Args)]
struct BatchArgs {
    /// A joint file (TOML) or preset name.
    #[arg(long)]
    joint: String,
    /// Quaternions [x, y, z, w]: an .npy (N, 4) float32/float64 array, or CSV.
    #[arg(long)]
    input: PathBuf,
}

fn main() {
    if let Err(e) = run(Cli::parse()) {
        eprintln!("error: {e:#}");
        std::process::exit(1);
    }
}

fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Check { joint, json } => check(&joint, json),
        Command::Presets => {
            for name in swingtwist::presets::names() {
                let joint = Joint::load(name)?;
                println!("{name:24} {}", joint.name);
            }
            Ok(())
        }
        Command::Classify { batch, output } => classify(&batch, &output),
        Command::Clamp { batch, output } => clamp(&batch, &output),
    }
}

fn extension(path: &Path) -> String {
    path.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase()
}

fn status_counts(results: &[Classification]) -> Value {
    let mut counts = [0usize; 5];
    for c in results {
        counts[c.status as usize] += 1;
    }
    let mut summary = serde_json::Map::new();
    summary.insert("total".into(), json!(results.len()));
    for status in Status::ALL {
        summary.insert(status.name().into(), json!(counts[status as usize]));
    }
    summary.insert("singular".into(), json!(results.iter().filter(|c| c.singular).count()));
    Value::Object(summary)
}

fn print_summary(mut summary: Value, joint: &Joint, device: &str, started: Instant) {
    summary["joint"] = json!(joint.name);
    summary["device"] = json!(device);
    summary["elapsed_s"] = json!(started.elapsed().as_secs_f64());
    println!("{summary}");
}

/// The f64 reference evaluator on all CPU threads.
const REFERENCE_DEVICE: &str = "cpu-reference";

/// Rows per progress step.
const PROGRESS_CHUNK: usize = 1 << 18;

/// Applies `f` to `items` chunk by chunk, reporting progress on stderr when it is a terminal.
fn with_progress<T, U>(what: &str, items: &[T], f: impl Fn(&[T]) -> Vec<U>) -> Vec<U> {
    let show = std::io::stderr().is_terminal() && items.len() > PROGRESS_CHUNK;
    let mut out = Vec::with_capacity(items.len());
    for chunk in items.chunks(PROGRESS_CHUNK) {
        out.extend(f(chunk));
        if show {
            eprint!("\r{what}: {} / {} ({:.0}%)", out.len(), items.len(), 100.0 * out.len() as f64 / items.len() as f64);
        }
    }
    if show {
        eprintln!();
    }
    out
}

fn classify(batch: &BatchArgs, output: &Path) -> Result<()> {
    let started = Instant::now();
    if extension(output) != "npz" {
        bail!("--output {}: classify writes an .npz archive; give a path ending in .npz", output.display());
    }
    let joint = Joint::load(&batch.joint)?;
    let orientations = io::read_orientations(&batch.input)?;
    let results = with_progress("classify", &orientations.quats, |c| joint.classify_all(c));
    io::write_classification_npz(output, &results)?;
    print_summary(status_counts(&results), &joint, REFERENCE_DEVICE, started);
    Ok(())
}

fn clamp(batch: &BatchArgs, output: &Path) -> Result<()> {
    let started = Instant::now();
    let ext = extension(output);
    if ext != "npy" && ext != "csv" {
        bail!("--output {}: clamp writes .npy or .csv; give a path ending in one of them", output.display());
    }
    let joint = Joint::load(&batch.joint)?;
    let orientations = io::read_orientations(&batch.input)?;
    // The summary counts the input's statuses.
    let results = with_progress("classify", &orientations.quats, |c| joint.classify_all(c));
    let clamped = with_progress("clamp", &orientations.quats, |c| joint.clamp_all(c));
    if ext == "csv" {
        io::write_quats_csv(output, &clamped)?;
    } else {
        let dtype = match orientations.format {
            SourceFormat::Npy(dtype) => dtype,
            SourceFormat::Csv => Dtype::F64,
        };
        io::write_quats_npy(output, &clamped, dtype)?;
    }
    print_summary(status_counts(&results), &joint, REFERENCE_DEVICE, started);
    Ok(())
}

fn check(name: &str, as_json: bool) -> Result<()> {
    let joint = Joint::load(name)?;
    let param = joint.parametrization;
    let area = joint.swing_area();
    let params = match param {
        swingtwist::Parametrization::AxisAngle => ["sx", "sy"],
        swingtwist::Parametrization::EulerXy => ["alpha", "beta"],
    };
    let (swing, swing_text) = match &joint.swing {
        SwingLimit::Unlimited => (json!({"shape": "unlimited"}), "unlimited".to_string()),
        SwingLimit::Ellipse(e) => {
            let [r1, r2] = e.radii().map(f64::to_degrees);
            let text = format!("ellipse, radii {r1}° ({}) × {r2}° ({})", params[0], params[1]);
            (json!({"shape": "ellipse", "radii_deg": [r1, r2]}), text)
        }
        SwingLimit::Polygon(p) => {
            let n = p.vertices().count();
            let text = format!("polygon of {n} vertices in the ({}, {}) plane", params[0], params[1]);
            (json!({"shape": "polygon", "vertices": n}), text)
        }
        SwingLimit::SphericalPolygon(p) => {
            let n = p.vertices().len();
            (json!({"shape": "spherical-polygon", "vertices": n}), format!("spherical polygon of {n} vertices"))
        }
    };
    let (twist, twist_text) = match &joint.twist {
        TwistLimit::Unlimited => (json!({"kind": "unlimited"}), "unlimited".to_string()),
        TwistLimit::Constant(r) => {
            let (lo, hi) = (r.min.to_degrees(), r.max.to_degrees());
            let text = format!("constant, {lo}° to {hi}° ({:.3}° range)", hi - lo);
            (json!({"kind": "constant", "min_deg": lo, "max_deg": hi, "range_deg": hi - lo}), text)
        }
        TwistLimit::Varying(v) => {
            let widths: Vec<f64> = v.samples().iter().map(|s| (s.range.max - s.range.min).to_degrees()).collect();
            let lo = widths.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = widths.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let text = format!("varying with the swing, {} samples, ranges {lo:.3}° to {hi:.3}°", widths.len());
            (json!({"kind": "varying", "samples": widths.len(), "range_deg_min": lo, "range_deg_max": hi}), text)
        }
    };
    let mut warnings = Vec::new();
    for &d in param.singular_directions() {
        let swing_params = param.swing_from_direction(d);
        if joint.swing.query(param, swing_params, d).is_none_or(|q| q.margin >= 0.0) {
            warnings.push(format!(
                "the allowed swing region contains the {} singular direction {:?}, where the twist is undefined",
                param.name(),
                d.to_array()
            ));
        }
    }
    if matches!(joint.swing, SwingLimit::SphericalPolygon(_)) && area > 2.0 * std::f64::consts::PI {
        warnings.push(
            "the inside is larger than a hemisphere: if you meant the smaller region, list the vertices in the \
             opposite order (the inside lies on the left)"
                .into(),
        );
    }
    let fraction = area / (4.0 * std::f64::consts::PI);
    if as_json {
        let summary = json!({
            "name": joint.name, "parametrization": param.name(), "swing": swing,
            "swing_area_sr": area, "swing_area_fraction": fraction, "twist": twist, "warnings": warnings,
        });
        println!("{summary}");
        return Ok(());
    }
    println!("{}: a valid joint definition", joint.name);
    println!("  parametrization: {}", param.name());
    println!("  swing: {swing_text}");
    println!("  swing region area: {area:.6} sr ({:.3}% of the sphere)", 100.0 * fraction);
    println!("  twist: {twist_text}");
    for w in &warnings {
        println!("  warning: {w}");
    }
    Ok(())
}
