//! The `swingtwist` command line: its arguments ([`args`]), one file per command, and what the
//! commands share: the device choice, the sample stream, the reports ([`report`]) and the
//! progress bar ([`progress`]).

pub mod args;
mod bench;
mod check;
mod clamp;
mod classify;
mod compare;
mod fit;
mod memory_bound;
mod merge;
mod motion;
mod plot;
mod progress;
mod report;
mod stress;
mod twist_map;
mod values;
mod volume;

use anyhow::Result;
use args::{Cli, Command, DeviceArgs, StreamArgs};
use std::path::Path;
use swingtwist::evaluator::Evaluator;
use swingtwist::io::ArchiveContents;
use swingtwist::sampling::Sampler;

/// Runs one command.
pub fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Check { joint, json } => check::run(&joint, json),
        Command::Presets => check::presets(),
        Command::Classify { batch, output, status_only, gradients } => {
            let contents = match (status_only, gradients) {
                (true, _) => ArchiveContents::StatusOnly,
                (_, true) => ArchiveContents::Gradients,
                _ => ArchiveContents::Margins,
            };
            classify::run(&batch, &output, contents)
        }
        Command::Clamp { batch, output } => clamp::run(&batch, &output),
        Command::Motion { command } => motion::run(&command),
        Command::Fit { input, shape, parametrization, coverage, twist, max_vertices, name, output } => {
            fit::run(&input, fit::Request { shape, parametrization, coverage, twist, max_vertices, name }, &output)
        }
        Command::Bench { quick, json, adapter } => bench::run(quick, json, adapter.as_deref()),
        Command::Volume { joint, stream, shard, device } => volume::run(&joint, &stream, shard.as_deref(), &device),
        Command::Merge { files } => merge::run(&files),
        Command::TwistMap { joint, directions, format, output } => {
            twist_map::run(&joint, directions, format, output.as_deref())
        }
        Command::Compare { first, second, stream, device } => compare::run(&first, &second, &stream, &device),
        Command::Stress { joint, samples, seed, json, device } => stress::run(&joint, samples, seed, json, &device),
        Command::Plot { joint, compare, output, views, layers, samples, seed, font, trace, rig, trace_joint } => {
            let picture = plot::Picture { joint, compare, views, layers, samples, seed, font };
            plot::run(picture, &output, plot::TraceArgs { path: trace, rig, joint: trace_joint })
        }
    }
}

/// The evaluator for `--device` (and `--adapter`), saying on stderr when `auto` found no GPU.
fn evaluator(args: &DeviceArgs) -> Result<Evaluator> {
    let evaluator = Evaluator::new(args.device, args.adapter.as_deref())?;
    if let Some(reason) = evaluator.fallback_reason() {
        eprintln!("swingtwist: no GPU ({reason}); running on the CPU");
    }
    Ok(evaluator)
}

/// The sampler, and the stream's length: a grid has its own size, near the one asked for.
fn stream(args: &StreamArgs) -> Result<(Sampler, u64)> {
    let sampler = Sampler::named(&args.sampler, args.samples).map_err(|e| anyhow::anyhow!("--samples: {e}"))?;
    Ok((sampler, sampler.stream_samples(args.samples)))
}

fn extension(path: &Path) -> String {
    path.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase()
}
