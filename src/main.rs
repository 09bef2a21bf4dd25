//! The `swingtwist` command line.

mod bench;

use anyhow::{Context, Result, bail};
use clap::{Parser, Subcommand};
use serde_json::{Value, json};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;
use swingtwist::evaluator::{Device, Evaluator};
use swingtwist::finish::Precision;
use swingtwist::io::{ArchiveContents, ClassificationWriter, OrientationReader, QuatWriter, SourceFormat, npy::Dtype};
use swingtwist::limits::{SwingLimit, TwistLimit};
use swingtwist::sampling::Sampler;
use swingtwist::volume::VolumeCounts;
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
        /// Write only `status` and `singular`, skipping the margins (faster: no nearest-point
        /// search for ellipse and parameter-plane polygon limits).
        #[arg(long, conflicts_with = "gradients")]
        status_only: bool,
        /// Also write `swing_gradient` and `twist_gradient` (N, 3): each margin's derivative
        /// with respect to a small rotation in the joint's local frame (q' = q ⊗ exp(δ/2)).
        #[arg(long)]
        gradients: bool,
    },
    /// Orientations per second for classify and clamp: the f64 reference on one thread and
    /// the GPU (upload, compute and readback apart).
    Bench {
        /// Fewer rows, for a fast look.
        #[arg(long)]
        quick: bool,
        /// Print JSON.
        #[arg(long)]
        json: bool,
        /// Pick the GPU adapter whose name contains this.
        #[arg(long)]
        adapter: Option<String>,
    },
    /// Sample SO(3) in the shader and report the fraction and volume a joint allows (JSON).
    Volume {
        /// A joint file (TOML) or preset name.
        #[arg(long, default_value = "shoulder")]
        joint: String,
        #[command(flatten)]
        stream: StreamArgs,
        /// Run only shard K of N (K from 1 to N): a fixed slice of the stream, for `merge`.
        #[arg(long, value_name = "K/N")]
        shard: Option<String>,
        #[command(flatten)]
        device: DeviceArgs,
    },
    /// Over a grid of limb directions, the twist a joint allows at each (CSV or JSON).
    TwistMap {
        /// A joint file (TOML) or preset name.
        #[arg(long, default_value = "shoulder")]
        joint: String,
        /// Directions on the Fibonacci sphere (equal areas).
        #[arg(long, default_value_t = 2000)]
        directions: u32,
        /// csv (one row a direction) or json (rows and a summary).
        #[arg(long, value_enum, default_value_t = MapFormat::Csv)]
        format: MapFormat,
        /// Write here instead of standard output.
        #[arg(long, short)]
        output: Option<PathBuf>,
    },
    /// Volumes of A∩B, A∖B, B∖A and their Jaccard index, from one sample stream (JSON).
    Compare {
        /// The first joint (file or preset).
        first: String,
        /// The second joint (file or preset).
        second: String,
        #[command(flatten)]
        stream: StreamArgs,
        #[command(flatten)]
        device: DeviceArgs,
    },
    /// Combine the JSON results of `volume` shards of one stream, exactly.
    Merge {
        /// The shards' JSON outputs.
        #[arg(required = true)]
        files: Vec<PathBuf>,
    },
    /// Draw a joint's limits on the sphere (SVG or PNG): swing boundary, zero-twist arrows,
    /// singular points, twist ranges, and optionally a colour layer.
    Plot {
        /// A joint file (TOML) or preset name.
        #[arg(long, default_value = "shoulder", conflicts_with = "compare")]
        joint: String,
        /// Draw two joints' boundaries in one picture, in two colours.
        #[arg(long, num_args = 2, value_names = ["A", "B"])]
        compare: Option<Vec<String>>,
        /// The picture to write: .svg or .png.
        #[arg(long, short)]
        output: PathBuf,
        /// Views side by side, comma-separated: front (x/y), side (z/y), rear (−x/y).
        #[arg(long, value_delimiter = ',', default_value = "front,side,rear", value_parser = parse_view)]
        views: Vec<swingtwist::plot::View>,
        /// Layers, comma-separated: boundary, zero-twist, singularities, twist-range, and at
        /// most one colour layer, density (sampled valid fraction) or twist-map.
        #[arg(long, value_delimiter = ',', default_value = "boundary,zero-twist,singularities,twist-range", value_parser = parse_layer)]
        layers: Vec<swingtwist::plot::Layer>,
        /// Orientations sampled for the density layer.
        #[arg(long, default_value_t = 4_000_000)]
        samples: u64,
        /// Seed of the density layer's samples.
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// A TrueType font for the labels (default: the system's DejaVu Sans).
        #[arg(long)]
        font: Option<PathBuf>,
    },
    /// Adversarial orientation families, run on the device and compared with the f64
    /// reference, family by family; exits 1 when anything outside the bands disagrees.
    Stress {
        /// A joint file (TOML) or preset name.
        #[arg(long, default_value = "shoulder")]
        joint: String,
        /// Orientations per family.
        #[arg(long, default_value_t = 50_000)]
        samples: usize,
        /// Seed of the families' random parts.
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Print the table as JSON.
        #[arg(long)]
        json: bool,
        #[command(flatten)]
        device: DeviceArgs,
        /// Test only (tests/stress.rs): run the f32 twin alone with this fault planted (a
        /// `swingtwist::cpu::TwinFault` name), to show that stress catches it and exits 1.
        #[arg(long, hide = true)]
        planted_fault: Option<String>,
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
    #[command(flatten)]
    device: DeviceArgs,
}

/// Where a batch runs.
#[derive(clap::Args)]
struct DeviceArgs {
    /// Where to run: a GPU adapter when one can be created (else the CPU, said on stderr),
    /// the GPU (an error when there is none), the fast CPU path (f64 lanes where the model
    /// has them, else the shaders' f32 twin; all threads), or the f64 reference (all threads).
    #[arg(long, value_enum, default_value_t = DeviceArg::Auto)]
    device: DeviceArg,
    /// Pick the GPU adapter whose name contains this (case-insensitive), e.g. llvmpipe.
    #[arg(long)]
    adapter: Option<String>,
}

/// Which sample stream a sampling command draws.
#[derive(clap::Args)]
struct StreamArgs {
    /// Samples in the whole stream (all shards together).
    #[arg(long, default_value_t = 10_000_000)]
    samples: u64,
    /// Haar-random samples; randomized quasi-Monte Carlo (Owen-scrambled Sobol, 8
    /// randomizations); or a deterministic grid (Fibonacci directions × twists).
    #[arg(long, value_enum, default_value_t = SamplerArg::Random)]
    sampler: SamplerArg,
    /// The stream's seed.
    #[arg(long, default_value_t = 0)]
    seed: u64,
}

#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum MapFormat {
    Csv,
    Json,
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum SamplerArg {
    Random,
    Qmc,
    Grid,
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum DeviceArg {
    Auto,
    Gpu,
    Cpu,
    Reference,
}

/// Exit status of a run stopped by SIGINT, SIGTERM or SIGHUP (128 + SIGINT's number, as shells
/// report an interrupt).
const INTERRUPTED: i32 = 130;

fn main() {
    // On a signal, remove the outputs begun (an existing file at an output path is untouched
    // until the rename that completes it) and say so.
    let handler = ctrlc::set_handler(|| {
        let unwritten: Vec<String> =
            swingtwist::io::remove_partial_outputs().iter().map(|p| p.display().to_string()).collect();
        match unwritten.len() {
            0 => eprintln!("error: interrupted by a signal"),
            _ => eprintln!(
                "error: interrupted by a signal; {} not written (partial output removed; a file already there is unchanged)",
                unwritten.join(", ")
            ),
        }
        std::process::exit(INTERRUPTED);
    });
    if let Err(e) = handler {
        eprintln!("warning: interrupts will not clean up partial outputs: {e}");
    }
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
        Command::Classify { batch, output, status_only, gradients } => {
            let contents = match (status_only, gradients) {
                (true, _) => ArchiveContents::StatusOnly,
                (_, true) => ArchiveContents::Gradients,
                _ => ArchiveContents::Margins,
            };
            classify(&batch, &output, contents)
        }
        Command::Clamp { batch, output } => clamp(&batch, &output),
        Command::Bench { quick, json, adapter } => bench::run(quick, json, adapter.as_deref()),
        Command::Volume { joint, stream, shard, device } => volume(&joint, &stream, shard.as_deref(), &device),
        Command::Merge { files } => merge(&files),
        Command::TwistMap { joint, directions, format, output } => {
            twist_map(&joint, directions, format, output.as_deref())
        }
        Command::Compare { first, second, stream, device } => compare(&first, &second, &stream, &device),
        Command::Stress { joint, samples, seed, json, device, planted_fault } => {
            stress(&joint, samples, seed, json, &device, planted_fault.as_deref())
        }
        Command::Plot { joint, compare, output, views, layers, samples, seed, font } => {
            let names = compare.unwrap_or_else(|| vec![joint]);
            let joints = names.iter().map(|n| Joint::load(n)).collect::<Result<Vec<_>, _>>()?;
            let spec = swingtwist::plot::PlotSpec { views, layers, samples, seed, font, ..Default::default() };
            let refs: Vec<&Joint> = joints.iter().collect();
            let figure = swingtwist::plot::plot_to_file(&refs, &spec, &output)?;
            eprintln!("wrote {} ({} × {} px)", output.display(), figure.width, figure.height);
            Ok(())
        }
    }
}

fn parse_view(name: &str) -> Result<swingtwist::plot::View, String> {
    use swingtwist::plot::View;
    View::from_name(name).ok_or_else(|| {
        let names: Vec<&str> = View::ALL.iter().map(|v| v.name()).collect();
        format!("unknown view `{name}`; the views are {}", names.join(", "))
    })
}

fn parse_layer(name: &str) -> Result<swingtwist::plot::Layer, String> {
    use swingtwist::plot::Layer;
    Layer::from_name(name).ok_or_else(|| {
        let names: Vec<&str> = Layer::ALL.iter().map(|l| l.name()).collect();
        format!("unknown layer `{name}`; the layers are {}", names.join(", "))
    })
}

fn extension(path: &Path) -> String {
    path.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase()
}

/// Status counts of a stream of classifications.
#[derive(Default)]
struct Counts {
    statuses: [usize; 5],
    singular: usize,
}

impl Counts {
    fn add(&mut self, results: impl Iterator<Item = (Status, bool)>) {
        for (status, singular) in results {
            self.statuses[status as usize] += 1;
            self.singular += singular as usize;
        }
    }

    fn json(&self) -> Value {
        let mut summary = serde_json::Map::new();
        summary.insert("total".into(), json!(self.statuses.iter().sum::<usize>()));
        for status in Status::ALL {
            summary.insert(status.name().into(), json!(self.statuses[status as usize]));
        }
        summary.insert("singular".into(), json!(self.singular));
        Value::Object(summary)
    }
}

/// Progress on stderr, when it is a terminal and the run is long.
struct Progress {
    what: &'static str,
    total: usize,
    done: usize,
    shown: bool,
}

impl Progress {
    fn new(what: &'static str, total: usize) -> Self {
        Progress { what, total, done: 0, shown: std::io::stderr().is_terminal() && total >= 1 << 20 }
    }

    fn advance(&mut self, rows: usize) {
        self.done += rows;
        if self.shown {
            let percent = 100.0 * self.done as f64 / self.total.max(1) as f64;
            eprint!("\r{}: {} / {} ({percent:.0}%)", self.what, self.done, self.total);
            if self.done >= self.total {
                eprintln!();
            }
        }
    }
}

fn evaluator(args: &DeviceArgs) -> Result<Evaluator> {
    let device = match args.device {
        DeviceArg::Auto => Device::Auto,
        DeviceArg::Gpu => Device::Gpu,
        DeviceArg::Cpu => Device::Cpu,
        DeviceArg::Reference => Device::Reference,
    };
    let evaluator = Evaluator::new(device, args.adapter.as_deref())?;
    if let Some(reason) = evaluator.fallback_reason() {
        eprintln!("swingtwist: no GPU ({reason}); running on the CPU");
    }
    Ok(evaluator)
}

fn print_summary(mut summary: Value, joint: &Joint, evaluator: &Evaluator, started: Instant) {
    summary["joint"] = json!(joint.name);
    summary["device"] = json!(evaluator.device_name());
    summary["adapter"] = json!(evaluator.adapter_name());
    summary["elapsed_s"] = json!(started.elapsed().as_secs_f64());
    println!("{summary}");
}

fn classify(batch: &BatchArgs, output: &Path, contents: ArchiveContents) -> Result<()> {
    let started = Instant::now();
    if extension(output) != "npz" {
        bail!("--output {}: classify writes an .npz archive; give a path ending in .npz", output.display());
    }
    let joint = Joint::load(&batch.joint)?;
    let mut reader = OrientationReader::open(&batch.input)?;
    let evaluator = evaluator(&batch.device)?;
    let mut writer = ClassificationWriter::create(output, reader.rows(), contents)?;
    let mut progress = Progress::new("classify", reader.rows());
    let mut counts = Counts::default();
    let mut take = |chunk: &[Classification], gradients: Option<&[swingtwist::Gradients]>| {
        counts.add(chunk.iter().map(|c| (c.status, c.singular)));
        progress.advance(chunk.len());
        writer.write(chunk, gradients)
    };
    match contents {
        ArchiveContents::StatusOnly => evaluator.status(&joint, &mut reader, |chunk| take(chunk, None))?,
        ArchiveContents::Margins => evaluator.classify(&joint, &mut reader, |chunk| take(chunk, None))?,
        ArchiveContents::Gradients => evaluator.classify_with_gradients(&joint, &mut reader, |rows| {
            let (classes, gradients): (Vec<Classification>, Vec<swingtwist::Gradients>) = rows.iter().copied().unzip();
            take(&classes, Some(&gradients))
        })?,
    };
    writer.commit()?;
    print_summary(counts.json(), &joint, &evaluator, started);
    Ok(())
}

fn clamp(batch: &BatchArgs, output: &Path) -> Result<()> {
    let started = Instant::now();
    let ext = extension(output);
    if ext != "npy" && ext != "csv" {
        bail!("--output {}: clamp writes .npy or .csv; give a path ending in one of them", output.display());
    }
    let joint = Joint::load(&batch.joint)?;
    let mut reader = OrientationReader::open(&batch.input)?;
    let evaluator = evaluator(&batch.device)?;
    // float32 input gets float32 output, valid as float32 values; everything else float64.
    let precision = match reader.format() {
        SourceFormat::Npy(Dtype::F32) => Precision::F32,
        _ => Precision::F64,
    };
    let mut writer = match (ext.as_str(), reader.format()) {
        ("csv", _) => QuatWriter::csv(output)?,
        (_, SourceFormat::Npy(dtype)) => QuatWriter::npy(output, dtype, reader.rows())?,
        (_, SourceFormat::Csv) => QuatWriter::npy(output, Dtype::F64, reader.rows())?,
    };
    let mut progress = Progress::new("clamp", reader.rows());
    let mut counts = Counts::default();
    evaluator.clamp(&joint, &mut reader, precision, |rows| {
        progress.advance(rows.len());
        // The summary counts the input's statuses.
        counts.add(rows.iter().map(|(status, singular, _)| (*status, *singular)));
        let quats: Vec<[f64; 4]> = rows.iter().map(|(_, _, q)| *q).collect();
        writer.write(&quats)
    })?;
    writer.commit()?;
    print_summary(counts.json(), &joint, &evaluator, started);
    Ok(())
}

/// The sampler, and the stream's length: a grid has its own size, near the one asked for.
fn stream(args: &StreamArgs) -> Result<(Sampler, u64)> {
    let samples = args.samples;
    Ok(match args.sampler {
        SamplerArg::Random => (Sampler::Random, samples),
        SamplerArg::Qmc => (Sampler::Qmc, samples),
        SamplerArg::Grid => {
            let grid = Sampler::grid(samples)
                .ok_or_else(|| anyhow::anyhow!("--samples {samples}: a grid has at most 4294967295 points"))?;
            let (twists, directions) = grid.grid_shape();
            (grid, twists as u64 * directions as u64)
        }
    })
}

fn compare(first: &str, second: &str, stream_args: &StreamArgs, device: &DeviceArgs) -> Result<()> {
    let started = Instant::now();
    let (a, b) = (Joint::load(first)?, Joint::load(second)?);
    let (sampler, samples) = stream(stream_args)?;
    let seed = stream_args.seed;
    let evaluator = evaluator(device)?;
    let comparison = evaluator.compare(&a, &b, sampler, seed, 0..samples)?;
    let mut summary = comparison.summary();
    summary["first"] = json!(a.name);
    summary["second"] = json!(b.name);
    summary["sampler"] = json!(sampler.name());
    summary["seed"] = json!(seed);
    summary["elapsed_s"] = json!(started.elapsed().as_secs_f64());
    summary["device"] = json!(evaluator.device_name());
    summary["adapter"] = json!(evaluator.adapter_name());
    println!("{summary}");
    Ok(())
}

fn twist_map(joint: &str, directions: u32, format: MapFormat, output: Option<&Path>) -> Result<()> {
    if directions == 0 {
        bail!("--directions 0: give at least one direction");
    }
    let joint = Joint::load(joint)?;
    let rows = swingtwist::volume::twist_map(&joint, directions);
    let deg = |r: Option<swingtwist::limits::TwistRange>, f: fn(&swingtwist::limits::TwistRange) -> f64| {
        r.map(|r| f(&r).to_degrees())
    };
    let text = if format == MapFormat::Csv {
        let mut text = String::from("x,y,z,swing_inside,twist_min_deg,twist_max_deg,allowed_twist_deg\n");
        for r in &rows {
            let opt = |v: Option<f64>| v.map_or(String::new(), |v| v.to_string());
            text.push_str(&format!(
                "{},{},{},{},{},{},{}\n",
                r.direction.x,
                r.direction.y,
                r.direction.z,
                r.swing_inside as u8,
                opt(deg(r.range, |r| r.min)),
                opt(deg(r.range, |r| r.max)),
                r.allowed.to_degrees()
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
                    "allowed_twist_deg": r.allowed.to_degrees(),
                })
            })
            .collect();
        let summary = json!({
            "joint": joint.name, "directions": directions, "fraction": mean / std::f64::consts::TAU,
            "rows": json_rows,
        });
        format!("{summary}\n")
    };
    match output {
        Some(path) => swingtwist::io::write_text(path, &text)?,
        None => print!("{text}"),
    }
    Ok(())
}

fn parse_shard(shard: &str) -> Result<(u64, u64)> {
    let parsed = shard.split_once('/').and_then(|(k, n)| Some((k.trim().parse().ok()?, n.trim().parse().ok()?)));
    match parsed {
        Some((k, n)) if n >= 1 && (1..=n).contains(&k) => Ok((k, n)),
        _ => bail!("--shard {shard}: give K/N with 1 <= K <= N, e.g. 3/8"),
    }
}

fn volume(joint: &str, stream_args: &StreamArgs, shard: Option<&str>, device: &DeviceArgs) -> Result<()> {
    let started = Instant::now();
    let joint = Joint::load(joint)?;
    let (k, n) = shard.map(parse_shard).transpose()?.unwrap_or((1, 1));
    let (sampler, samples) = stream(stream_args)?;
    let seed = stream_args.seed;
    let range = swingtwist::sampling::shard_range(samples, k, n);
    let evaluator = evaluator(device)?;
    let total = range.end - range.start;
    let done = std::sync::atomic::AtomicU64::new(0);
    let show = std::io::stderr().is_terminal() && total >= 1 << 24;
    let tallies = evaluator.volume(&joint, sampler, seed, range.clone(), |step| {
        let before = done.fetch_add(step, std::sync::atomic::Ordering::Relaxed);
        let percent = |d: u64| d * 100 / total.max(1);
        if show && percent(before) != percent(before + step) {
            eprint!("\rvolume: {}%", percent(before + step));
        }
    })?;
    if show {
        eprintln!();
    }
    let counts = VolumeCounts {
        joint: joint.name.clone(),
        fingerprint: swingtwist::volume::fingerprint(&joint),
        sampler,
        seed,
        stream_samples: samples,
        ranges: vec![range],
        tallies,
    };
    let elapsed = started.elapsed().as_secs_f64();
    let mut summary = counts.summary();
    summary["shard"] = json!(format!("{k}/{n}"));
    summary["elapsed_s"] = json!(elapsed);
    summary["samples_per_s"] = json!(total as f64 / elapsed);
    summary["device"] = json!(evaluator.device_name());
    summary["adapter"] = json!(evaluator.adapter_name());
    println!("{summary}");
    Ok(())
}

fn merge(files: &[PathBuf]) -> Result<()> {
    let mut merged: Option<VolumeCounts> = None;
    for file in files {
        let text = std::fs::read_to_string(file).map_err(|e| swingtwist::Error::Io { path: file.clone(), error: e })?;
        let value: Value = serde_json::from_str(text.trim()).map_err(|e| {
            anyhow::anyhow!("{}: not JSON ({e}); give the output of `swingtwist volume`", file.display())
        })?;
        let counts = VolumeCounts::from_summary(&value, &file.display().to_string())?;
        merged = Some(match merged {
            None => counts,
            Some(m) => m.merge(counts).map_err(|e| anyhow::anyhow!("{}: {e}", file.display()))?,
        });
    }
    let merged = merged.expect("clap requires at least one file");
    let mut summary = merged.summary();
    let covered: u64 = merged.ranges.iter().map(|r| r.end - r.start).sum();
    summary["complete"] = json!(covered == merged.stream_samples);
    println!("{summary}");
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

fn stress(
    joint: &str,
    samples: usize,
    seed: u64,
    json_out: bool,
    device: &DeviceArgs,
    planted_fault: Option<&str>,
) -> Result<()> {
    use swingtwist::cpu::{TwinFault, TwinFaults};
    use swingtwist::stress::{BAND, families};
    if samples == 0 {
        bail!("--samples 0: give at least one orientation per family");
    }
    let joint = Joint::load(joint)?;
    let evaluator = match planted_fault {
        None => evaluator(device)?,
        Some(name) => {
            let fault = TwinFault::named(name).with_context(|| {
                let names: Vec<String> = TwinFault::ALL.iter().map(|f| format!("{f:?}")).collect();
                format!("--planted-fault {name}: no such fault (one of {})", names.join(", "))
            })?;
            Evaluator::on_twin(TwinFaults::of(&[fault]))
        }
    };
    let mut rows = Vec::new();
    let mut failures = 0;
    for family in families(&joint, samples, seed) {
        let started = Instant::now();
        let classified = evaluator.classify_slice(&joint, &family.quats)?;
        let clamped = evaluator.clamp_slice(&joint, &family.quats, Precision::F64)?;
        let device_s = started.elapsed().as_secs_f64();
        let a = swingtwist::stress::compare(&joint, &family.quats, &classified, Some(&clamped));
        failures += a.failures;
        if !json_out && std::io::stderr().is_terminal() {
            eprintln!("{}: {} orientations, {:.2} s", family.name, a.samples, started.elapsed().as_secs_f64());
        }
        rows.push(json!({
            "family": family.name, "count": a.samples,
            "outside_band": a.outside_band, "outside_band_agree": a.outside_band_agree,
            "in_band": a.in_band, "in_band_disagreements": a.in_band_disagreements,
            "singular": a.singular, "max_swing_margin_diff": a.worst_swing_margin,
            "max_twist_margin_diff": a.worst_twist_margin, "max_clamp_diff": a.worst_clamp,
            "non_unique_clamps": a.non_unique_clamps, "failures": a.failures, "examples": a.examples,
            "device_s": device_s, "total_s": started.elapsed().as_secs_f64(),
        }));
    }
    let report = json!({
        "joint": joint.name, "device": evaluator.device_name(), "adapter": evaluator.adapter_name(),
        "band": BAND, "samples_per_family": samples, "seed": seed, "failures": failures, "families": rows,
    });
    if json_out {
        println!("{report}");
    } else {
        print_stress_table(&report);
    }
    if failures > 0 {
        bail!("{failures} results disagree with the reference outside the {BAND:e} rad band (examples above)");
    }
    Ok(())
}

fn print_stress_table(report: &Value) {
    println!(
        "joint: {}\ndevice: {} ({})\nband: {:e} rad\n",
        report["joint"].as_str().unwrap_or(""),
        report["device"].as_str().unwrap_or(""),
        report["adapter"].as_str().unwrap_or("f64 reference"),
        report["band"].as_f64().unwrap_or(0.0)
    );
    println!(
        "{:<44} {:>8} {:>17} {:>8} {:>9} {:>10} {:>10} {:>10} {:>8}",
        "family", "count", "agree outside", "in band", "disagree", "Δ swing", "Δ twist", "Δ clamp", "time s"
    );
    for row in report["families"].as_array().into_iter().flatten() {
        let n = |k: &str| row[k].as_u64().unwrap_or(0);
        let f = |k: &str| row[k].as_f64().unwrap_or(0.0);
        println!(
            "{:<44} {:>8} {:>17} {:>8} {:>9} {:>10.2e} {:>10.2e} {:>10.2e} {:>8.2}",
            row["family"].as_str().unwrap_or(""),
            n("count"),
            format!("{}/{}", n("outside_band_agree"), n("outside_band")),
            n("in_band"),
            n("in_band_disagreements"),
            f("max_swing_margin_diff"),
            f("max_twist_margin_diff"),
            f("max_clamp_diff"),
            f("total_s")
        );
        for example in row["examples"].as_array().into_iter().flatten() {
            println!("    fails: {}", example.as_str().unwrap_or(""));
        }
    }
}
