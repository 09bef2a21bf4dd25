//! `swingtwist fit`: a joint file fitted to recorded orientations.

use super::args::{FitShapeArg, ParametrizationArg, TwistArg};
use super::extension;
use anyhow::{Result, anyhow, bail};
use serde_json::json;
use std::path::Path;
use std::time::Instant;
use swingtwist::Parametrization;
use swingtwist::fit::{FitOptions, FitShape, FitTwist, exact_volume_fraction};
use swingtwist::sampling::SO3_VOLUME;
use swingtwist::sampling::Sampler;

/// What to fit, as the command line gives it.
pub struct Request {
    pub shape: FitShapeArg,
    pub parametrization: ParametrizationArg,
    pub coverage: f64,
    pub twist: TwistArg,
    pub max_vertices: usize,
    pub name: String,
}

/// Samples of the volume fraction where it has no closed form.
const VOLUME_SAMPLES: u64 = 4_000_000;

/// Fits `input` and writes the joint file `output`.
pub fn run(input: &Path, request: Request, output: &Path) -> Result<()> {
    let started = Instant::now();
    if extension(output) != "toml" {
        bail!("-o {}: fit writes a joint file; give a path ending in .toml", output.display());
    }
    if !(request.coverage > 0.0 && request.coverage <= 1.0) {
        bail!(
            "--coverage {}: the share of the orientations to hold must be above 0 and at most 1 (1 holds them all)",
            request.coverage
        );
    }
    if request.max_vertices < 3 {
        bail!("--max-vertices {}: a polygon needs at least 3 vertices", request.max_vertices);
    }
    let options = FitOptions {
        name: request.name,
        shape: match request.shape {
            FitShapeArg::Ellipse => FitShape::Ellipse,
            FitShapeArg::Polygon => FitShape::Polygon,
            FitShapeArg::SphericalPolygon => FitShape::SphericalPolygon,
        },
        parametrization: match request.parametrization {
            ParametrizationArg::AxisAngle => Parametrization::AxisAngle,
            ParametrizationArg::EulerXy => Parametrization::EulerXy,
        },
        coverage: request.coverage,
        twist: match request.twist {
            TwistArg::Constant => FitTwist::Constant,
            TwistArg::Varying => FitTwist::Varying,
        },
        max_vertices: request.max_vertices,
    };
    let (orientations, format) = swingtwist::io::read_orientations(input)?;
    let fitted = swingtwist::fit::fit(&orientations, &options).map_err(|e| match e {
        swingtwist::Error::FitRow { row, value } => anyhow!(
            "{}: {}: the orientation {value:?} is not a rotation (zero, NaN or infinite): remove the row or correct it",
            input.display(),
            swingtwist::io::row_place(input, format, row)
        ),
        other => anyhow!("{}: {other}", input.display()),
    })?;
    swingtwist::io::write_text(output, &fitted.toml)?;
    let joint = &fitted.joint;
    let (fraction, how) = match exact_volume_fraction(joint) {
        Some(f) => (f, "exact".to_string()),
        None => {
            let tallies = swingtwist::volume::tally_cpu(joint, Sampler::Random, 0, 0..VOLUME_SAMPLES, |_| {});
            let valid: u64 = tallies.iter().map(|t| t[0]).sum();
            (valid as f64 / VOLUME_SAMPLES as f64, format!("{VOLUME_SAMPLES} random samples"))
        }
    };
    let rows = orientations.len();
    let summary = json!({
        "input": input.display().to_string(),
        "output": output.display().to_string(),
        "joint": joint.name,
        "parametrization": joint.parametrization.name(),
        "method": fitted.method,
        "rows": rows,
        "kept": fitted.kept,
        "held": fitted.held,
        "held_share": fitted.held as f64 / rows as f64,
        "swing_area_sr": joint.swing_area(),
        "swing_area_fraction": joint.swing_area() / (4.0 * std::f64::consts::PI),
        "volume_fraction": fraction,
        "volume": fraction * SO3_VOLUME,
        "volume_fraction_from": how,
        "hull_area_ratio": fitted.hull_ratio,
        "warnings": fitted.warnings.iter().cloned().chain(joint.warnings()).collect::<Vec<String>>(),
        "elapsed_s": started.elapsed().as_secs_f64(),
    });
    println!("{summary}");
    Ok(())
}
