//! `swingtwist plot`: a picture of one joint's limits, or of two compared.

use super::progress::Progress;
use anyhow::Result;
use std::path::{Path, PathBuf};
use swingtwist::Joint;
use swingtwist::plot::{Layer, PlotSpec, View};

/// Draws `joint`, or the two of `compare`, to `output`.
#[allow(clippy::too_many_arguments)]
pub fn run(
    joint: String,
    compare: Option<Vec<String>>,
    output: &Path,
    views: Vec<View>,
    layers: Option<Vec<Layer>>,
    samples: u64,
    seed: u64,
    font: Option<PathBuf>,
) -> Result<()> {
    let names = compare.unwrap_or_else(|| vec![joint]);
    let joints = names.iter().map(|n| Joint::load(n)).collect::<Result<Vec<_>, _>>()?;
    let layers = layers.unwrap_or_else(|| Layer::defaults(names.len()));
    let spec = PlotSpec { views, layers, samples, seed, font, ..Default::default() };
    let refs: Vec<&Joint> = joints.iter().collect();
    let has_density = spec.layers.contains(&Layer::Density);
    let progress = Progress::new("plot", if has_density { spec.samples } else { 0 });
    let figure = swingtwist::plot::plot_to_file(&refs, &spec, output, &|n| progress.advance(n))?;
    drop(progress);
    eprintln!("wrote {} ({} × {} px)", output.display(), figure.width, figure.height);
    Ok(())
}
