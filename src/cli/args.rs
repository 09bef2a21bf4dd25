//! The command line's arguments: every command, and the argument groups commands share.

use super::values::{parse_count, parse_layer, parse_seed, parse_view};
use clap::builder::TypedValueParser;
use clap::{Parser, Subcommand};
use std::path::PathBuf;
use swingtwist::evaluator::Device;
use swingtwist::sampling::SAMPLER_NAMES;

#[derive(Parser)]
#[command(name = "swingtwist", version, about = "Swing-twist range-of-motion limits for ball-and-socket joints")]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand)]
pub enum Command {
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
        #[arg(long, short)]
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
    /// Orientations per second for each limit model and operation: the f64 reference on one
    /// thread, the fast CPU path on one thread and on all, and the GPU (upload, compute and
    /// readback apart).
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
    /// Sample SO(3) on the chosen device and report the fraction and volume a joint allows
    /// (JSON).
    Volume {
        /// A joint file (TOML) or preset name.
        #[arg(long, default_value = "left-shoulder")]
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
        #[arg(long, default_value = "left-shoulder")]
        joint: String,
        /// Directions on the Fibonacci sphere (equal areas).
        #[arg(long, default_value_t = 2000, value_parser = parse_count::<u32>)]
        directions: u32,
        /// csv (one row a direction) or json (rows and a summary) [default: by the output's
        /// extension, .json or .csv; csv on standard output]
        #[arg(long, value_enum)]
        format: Option<MapFormat>,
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
        /// A joint file (TOML) or preset name [default: left-shoulder; with a BVH trace, the
        /// traced joint's limits in the rig].
        #[arg(long, conflicts_with = "compare")]
        joint: Option<String>,
        /// Draw two joints' boundaries in one picture, in two colours.
        #[arg(long, num_args = 2, value_names = ["A", "B"])]
        compare: Option<Vec<String>>,
        /// The picture to write: .svg or .png.
        #[arg(long, short)]
        output: PathBuf,
        /// Views side by side, comma-separated: front (x/y), side (z/y), rear (−x/y),
        /// other-side (−z/y, seen from +x).
        #[arg(long, value_delimiter = ',', default_value = "front,side,rear", value_parser = parse_view)]
        views: Vec<swingtwist::plot::View>,
        /// Layers, comma-separated: boundary, zero-twist, singularities, twist-range, and at
        /// most one colour layer, density (sampled valid fraction) or twist-map [default:
        /// boundary,zero-twist,singularities,twist-range; with --compare: boundary,singularities]
        #[arg(long, value_delimiter = ',', value_parser = parse_layer)]
        layers: Option<Vec<swingtwist::plot::Layer>>,
        /// Orientations sampled for the density layer.
        #[arg(long, default_value_t = 4_000_000, value_parser = parse_count::<u64>)]
        samples: u64,
        /// Seed of the density layer's samples.
        #[arg(long, default_value_t = 0, allow_hyphen_values = true, value_parser = parse_seed)]
        seed: u64,
        /// A TrueType font for the labels (default: the system's DejaVu Sans).
        #[arg(long)]
        font: Option<PathBuf>,
        /// Draw a motion over the views: orientations (.npy or CSV, one a frame, as `motion
        /// export` writes them) or a BVH clip (with --rig and --trace-joint); valid and
        /// invalid frames in two colours, the worst frame ringed.
        #[arg(long, conflicts_with = "compare")]
        trace: Option<PathBuf>,
        /// The rig of a BVH trace.
        #[arg(long, requires = "trace")]
        rig: Option<PathBuf>,
        /// The rigged BVH joint to trace.
        #[arg(long, requires = "rig")]
        trace_joint: Option<String>,
    },
    /// Adversarial orientation families, run on the device and compared with the f64
    /// reference, family by family; exits 1 when anything outside the bands disagrees.
    Stress {
        /// A joint file (TOML) or preset name.
        #[arg(long, default_value = "left-shoulder")]
        joint: String,
        /// Orientations per family.
        #[arg(long, default_value_t = 50_000, value_parser = parse_count::<usize>)]
        samples: usize,
        /// Seed of the families' random parts.
        #[arg(long, default_value_t = 0, allow_hyphen_values = true, value_parser = parse_seed)]
        seed: u64,
        /// Print the table as JSON.
        #[arg(long)]
        json: bool,
        #[command(flatten)]
        device: DeviceArgs,
    },
    /// Motion-capture clips (BVH) against joint limits: check, clamp or export the rigged
    /// joints' orientations frame by frame.
    Motion {
        #[command(subcommand)]
        command: MotionCommand,
    },
    /// Fit a joint file's limits to recorded orientations (as `motion export` writes them):
    /// the limits hold all of them, or the share --coverage nearest the inside.
    Fit {
        /// Orientations [x, y, z, w]: an .npy (N, 4) float32/float64 array, or CSV.
        #[arg(long)]
        input: PathBuf,
        /// The swing region: an ellipse or a polygon in the swing-parameter plane, or a
        /// spherical polygon of limb directions.
        #[arg(long, value_enum)]
        shape: FitShapeArg,
        /// The swing parametrization.
        #[arg(long, value_enum, default_value_t = ParametrizationArg::AxisAngle)]
        parametrization: ParametrizationArg,
        /// The share of the orientations the limits hold, in (0, 1]: the farthest outside
        /// the fit are dropped.
        #[arg(long, default_value_t = 1.0)]
        coverage: f64,
        /// A constant twist range, or ranges varying with the limb direction.
        #[arg(long, value_enum, default_value_t = TwistArg::Constant)]
        twist: TwistArg,
        /// Polygons' vertices (the radial hull's sectors).
        #[arg(long, default_value_t = 16)]
        max_vertices: usize,
        /// The fitted joint's name.
        #[arg(long, default_value = "fitted")]
        name: String,
        /// The joint file (TOML) to write.
        #[arg(long, short)]
        output: PathBuf,
    },
    /// Clamp orientations to the nearest valid ones; writes .npy (input's dtype) or .csv.
    Clamp {
        #[command(flatten)]
        batch: BatchArgs,
        /// The .npy or .csv to write, or `-` for CSV on standard output (the summary then
        /// goes to standard error).
        #[arg(long, short)]
        output: PathBuf,
    },
}

/// `swingtwist motion …`: a BVH clip and a rig (README, "Motion clips").
#[derive(Subcommand)]
pub enum MotionCommand {
    /// Each rigged joint's statuses over the clip, worst margins and invalid runs (JSON).
    Check {
        /// The BVH clip.
        clip: PathBuf,
        /// The rig file (TOML): which BVH joints carry which limits.
        #[arg(long)]
        rig: PathBuf,
        /// Also write one CSV row per frame and rigged joint: frame, joint, status,
        /// swing_margin, twist_margin, singular, swing_from_neutral_deg,
        /// twist_from_neutral_deg.
        #[arg(long, value_name = "OUT.csv")]
        per_frame: Option<PathBuf>,
        #[command(flatten)]
        device: DeviceArgs,
    },
    /// Propose a rig for a clip: its shoulders and hips found by name or by the skeleton's
    /// structure, on the anatomical presets, the neutral posture from the rest pose (JSON of
    /// what was found and assumed; the rig written to -o).
    Rig {
        /// The BVH clip.
        clip: PathBuf,
        /// The rig file (TOML) to write.
        #[arg(long, short)]
        output: PathBuf,
    },
    /// Draw a rig on its clip's skeleton at rest (SVG or PNG): each rigged joint's limb,
    /// centre, zero-twist axes and neutral limb, in a front and a side view.
    Plot {
        /// The BVH clip.
        clip: PathBuf,
        /// The rig file (TOML).
        #[arg(long)]
        rig: PathBuf,
        /// The picture to write: .svg or .png.
        #[arg(long, short)]
        output: PathBuf,
        /// A TrueType font for the labels (default: the system's DejaVu Sans).
        #[arg(long)]
        font: Option<PathBuf>,
    },
    /// The clip with each rigged joint's invalid frames clamped, in its own channel order.
    Clamp {
        /// The BVH clip.
        clip: PathBuf,
        /// The rig file (TOML).
        #[arg(long)]
        rig: PathBuf,
        /// The BVH clip to write.
        #[arg(long, short)]
        output: PathBuf,
        #[command(flatten)]
        device: DeviceArgs,
    },
    /// One rigged joint's orientation in its limit's terms, every frame, as an (N, 4) float64
    /// .npy or CSV (for classify, clamp, plot and fit).
    Export {
        /// The BVH clip.
        clip: PathBuf,
        /// The rig file (TOML).
        #[arg(long)]
        rig: PathBuf,
        /// The rigged BVH joint to export.
        #[arg(long)]
        joint: String,
        /// The .npy or .csv to write, or `-` for CSV on standard output (the summary then
        /// goes to standard error).
        #[arg(long, short)]
        output: PathBuf,
    },
}

/// What every batch command takes.
#[derive(clap::Args)]
pub struct BatchArgs {
    /// A joint file (TOML) or preset name.
    #[arg(long)]
    pub joint: String,
    /// Quaternions [x, y, z, w]: an .npy (N, 4) float32/float64 array, or CSV.
    #[arg(long)]
    pub input: PathBuf,
    #[command(flatten)]
    pub device: DeviceArgs,
}

/// Where a batch runs.
#[derive(clap::Args)]
pub struct DeviceArgs {
    /// Where to run: a GPU adapter when one can be created (else the CPU, said on stderr),
    /// the GPU (an error when there is none), the fast CPU path (f64 lanes where the model
    /// has them, else the shaders' f32 twin; all threads), or the f64 reference (all threads).
    #[arg(long, default_value = "auto", value_parser = clap::builder::PossibleValuesParser::new(Device::NAMES).map(|name| name.parse::<Device>().expect("a device name")))]
    pub device: Device,
    /// Pick the GPU adapter whose name contains this (case-insensitive), e.g. llvmpipe.
    #[arg(long)]
    pub adapter: Option<String>,
}

/// Which sample stream a sampling command draws.
#[derive(clap::Args)]
pub struct StreamArgs {
    /// Samples in the whole stream (all shards together).
    #[arg(long, default_value_t = 10_000_000, value_parser = parse_count::<u64>)]
    pub samples: u64,
    /// Haar-random samples; randomized quasi-Monte Carlo (Owen-scrambled Sobol, 8
    /// randomizations); or a deterministic grid (Fibonacci directions × twists).
    #[arg(long, default_value = "random", value_parser = clap::builder::PossibleValuesParser::new(SAMPLER_NAMES))]
    pub sampler: String,
    /// The stream's seed.
    #[arg(long, default_value_t = 0, allow_hyphen_values = true, value_parser = parse_seed)]
    pub seed: u64,
}

#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum MapFormat {
    Csv,
    Json,
}

#[derive(Clone, Copy, clap::ValueEnum)]
pub enum FitShapeArg {
    Ellipse,
    Polygon,
    SphericalPolygon,
}

#[derive(Clone, Copy, clap::ValueEnum)]
pub enum ParametrizationArg {
    AxisAngle,
    EulerXy,
}

#[derive(Clone, Copy, clap::ValueEnum)]
pub enum TwistArg {
    Constant,
    Varying,
}
