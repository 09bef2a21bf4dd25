//! Globographic pictures of joint limits, after the figures of Baerlocher & Boulic: the swing
//! boundary on the sphere with its inside shaded, zero-twist arrows, singular points, twist
//! ranges as arcs, and optionally a colour layer (the sampled valid density or the twist map),
//! in orthographic views side by side, as SVG or PNG.

mod encode;
mod legend;
pub mod marks;
mod render;
mod skeleton;
mod trace;
pub mod view;

pub use trace::Trace;
pub use view::View;

use glam::{DVec2, DVec3};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};
use swingtwist_core::{Error, Joint, Result};

/// One kind of mark in a picture.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Layer {
    /// The swing boundary curve, the allowed region shaded.
    Boundary,
    /// Arrows of the zero-twist reference (the rotated x axis) over the sphere.
    ZeroTwist,
    /// The parametrization's singular directions.
    Singularities,
    /// The twist range as arcs at a few directions.
    TwistRange,
    /// Colour: the valid fraction of sampled orientations by limb direction.
    Density,
    /// Colour: the allowed twist at each limb direction, as a fraction of a full turn.
    TwistMap,
}

impl Layer {
    /// Every layer.
    pub const ALL: [Layer; 6] =
        [Layer::Boundary, Layer::ZeroTwist, Layer::Singularities, Layer::TwistRange, Layer::Density, Layer::TwistMap];

    /// The layers drawn for one joint unless asked otherwise.
    pub const DEFAULT: [Layer; 4] = [Layer::Boundary, Layer::ZeroTwist, Layer::Singularities, Layer::TwistRange];

    /// The layers drawn unless asked otherwise for `joints` joints: with two, those that
    /// apply to both (the others belong to one joint).
    pub fn defaults(joints: usize) -> Vec<Layer> {
        Layer::DEFAULT.into_iter().filter(|l| joints < 2 || !l.per_joint()).collect()
    }

    /// The name used on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Layer::Boundary => "boundary",
            Layer::ZeroTwist => "zero-twist",
            Layer::Singularities => "singularities",
            Layer::TwistRange => "twist-range",
            Layer::Density => "density",
            Layer::TwistMap => "twist-map",
        }
    }

    /// The layer by its command-line name.
    pub fn from_name(name: &str) -> Option<Layer> {
        Layer::ALL.into_iter().find(|l| l.name() == name)
    }

    fn per_joint(self) -> bool {
        matches!(self, Layer::ZeroTwist | Layer::TwistRange | Layer::Density | Layer::TwistMap)
    }
}

/// What to draw.
#[derive(Clone, Debug, PartialEq)]
pub struct PlotSpec {
    /// Views, left to right.
    pub views: Vec<View>,
    /// Layers to draw.
    pub layers: Vec<Layer>,
    /// Orientations sampled for the density layer.
    pub samples: u64,
    /// Seed of the density layer's samples.
    pub seed: u64,
    /// The density layer has 2·density_bands² cells of equal area ([`marks::Cells`]).
    pub density_bands: usize,
    /// A TrueType font for the labels, instead of the system's DejaVu Sans.
    pub font: Option<PathBuf>,
    /// A motion to draw over the views (one joint only).
    pub trace: Option<Trace>,
}

impl Default for PlotSpec {
    fn default() -> Self {
        PlotSpec {
            views: View::DEFAULT.to_vec(),
            layers: Layer::DEFAULT.to_vec(),
            samples: 4_000_000,
            seed: 0,
            density_bands: 48,
            font: None,
            trace: None,
        }
    }
}

impl PlotSpec {
    fn has(&self, layer: Layer) -> bool {
        self.layers.contains(&layer)
    }

    fn colour_layer(&self) -> Option<Layer> {
        self.layers.iter().copied().find(|l| matches!(l, Layer::Density | Layer::TwistMap))
    }

    fn check(&self, joints: usize) -> Result<()> {
        let bad = |m: String| Err(Error::Plot(m));
        if self.views.is_empty() {
            return bad("no views: give at least one of front, side, rear, other-side".into());
        }
        if let Some(view) = self.views.iter().enumerate().find_map(|(k, v)| self.views[..k].contains(v).then_some(v)) {
            return bad(format!("view `{}` is listed twice: give each view once", view.name()));
        }
        if self.has(Layer::Density) && self.has(Layer::TwistMap) {
            return bad("density and twist-map are both colour layers: choose one".into());
        }
        if let Some(l) = self.layers.iter().find(|l| l.per_joint())
            && joints == 2
        {
            return bad(format!(
                "layer `{}` belongs to one joint and is not drawn when comparing two; \
                 use boundary and singularities with --compare",
                l.name()
            ));
        }
        if self.trace.is_some() && joints == 2 {
            return bad("a trace is drawn over one joint's limits, not when comparing two".into());
        }
        if self.has(Layer::Density) && (self.samples == 0 || self.density_bands == 0) {
            return bad("the density layer needs at least one sample and one band".into());
        }
        Ok(())
    }
}

/// The output format, by file extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Scalable vector graphics.
    Svg,
    /// A PNG bitmap (8-bit RGB).
    Png,
}

impl Format {
    /// The format for a path's extension (`.svg` or `.png`, any case).
    pub fn from_path(path: &Path) -> Result<Format> {
        match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
            Some("svg") => Ok(Format::Svg),
            Some("png") => Ok(Format::Png),
            _ => Err(Error::Plot(format!("{}: the output must end in .svg or .png", path.display()))),
        }
    }
}

/// Where a view's disc lies in a rendered figure.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Panel {
    /// The view drawn there.
    pub view: View,
    /// Pixel position of the disc's centre.
    pub centre: (f64, f64),
    /// The disc's radius, pixels.
    pub radius: f64,
}

impl Panel {
    /// Pixel position of screen coordinates (right, up) in the unit disc.
    pub fn at(&self, p: DVec2) -> (f64, f64) {
        (self.centre.0 + self.radius * p.x, self.centre.1 - self.radius * p.y)
    }

    /// Pixel position of a unit direction, or `None` when it is on the hidden hemisphere.
    pub fn pixel(&self, d: DVec3) -> Option<(f64, f64)> {
        self.view.sees(d).then(|| self.at(self.view.project(d)))
    }

    /// The visible direction shown at the centre of pixel (x, y), or `None` off the disc.
    pub fn direction_at_pixel(&self, x: i32, y: i32) -> Option<DVec3> {
        let p = DVec2::new(x as f64 + 0.5 - self.centre.0, self.centre.1 - (y as f64 + 0.5));
        self.view.unproject(p / self.radius)
    }
}

/// A rendered figure's layout.
#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    /// Width, pixels.
    pub width: u32,
    /// Height, pixels.
    pub height: u32,
    /// One panel per view, left to right.
    pub panels: Vec<Panel>,
}

/// The colours of the marks.
pub mod palette {
    use plotters::style::RGBColor;

    /// The inside of the (first) joint's swing region.
    pub const INSIDE: RGBColor = RGBColor(166, 206, 227);
    /// The inside of the second joint's region only, when comparing.
    pub const INSIDE_B: RGBColor = RGBColor(251, 180, 174);
    /// Inside both, when comparing.
    pub const INSIDE_BOTH: RGBColor = RGBColor(204, 190, 230);
    /// The visible sphere outside every region.
    pub const OUTSIDE: RGBColor = RGBColor(236, 236, 236);
    /// The (first) swing boundary.
    pub const BOUNDARY: RGBColor = RGBColor(31, 120, 180);
    /// The second swing boundary, when comparing.
    pub const BOUNDARY_B: RGBColor = RGBColor(227, 26, 28);
    /// The sphere's outline.
    pub const RIM: RGBColor = RGBColor(110, 110, 110);
    /// Zero-twist arrows.
    pub const ARROW: RGBColor = RGBColor(60, 60, 60);
    /// Twist-range arcs.
    pub const TWIST: RGBColor = RGBColor(230, 110, 0);
    /// Singular points.
    pub const SINGULAR: RGBColor = RGBColor(170, 0, 130);
    /// A trace's valid frames.
    pub const TRACE_VALID: RGBColor = RGBColor(0, 140, 60);
    /// A trace's frames whose swing is out.
    pub const TRACE_SWING_OUT: RGBColor = RGBColor(215, 0, 0);
    /// A trace's frames whose twist alone is out.
    pub const TRACE_TWIST_OUT: RGBColor = RGBColor(120, 70, 210);
    /// A trace's frames with both out.
    pub const TRACE_BOTH_OUT: RGBColor = RGBColor(100, 0, 0);

    /// A trace frame's colour by its status.
    pub fn trace(status: swingtwist_core::joint::Status) -> RGBColor {
        use swingtwist_core::joint::Status;
        match status {
            Status::Valid => TRACE_VALID,
            Status::SwingOut => TRACE_SWING_OUT,
            Status::TwistOut => TRACE_TWIST_OUT,
            Status::BothOut | Status::InvalidInput => TRACE_BOTH_OUT,
        }
    }
    /// The ring around a trace's worst frame.
    pub const TRACE_WORST: RGBColor = RGBColor(0, 0, 0);

    /// The colour of a colour-layer value in [0, 1] (viridis).
    pub fn colour_map(value: f64) -> RGBColor {
        use plotters::style::colors::colormaps::{ColorMap, ViridisRGB};
        ViridisRGB.get_color(value.clamp(0.0, 1.0))
    }
}

/// Renders the joints (one, or two to compare) into SVG or PNG bytes.
pub fn render(joints: &[&Joint], spec: &PlotSpec, format: Format) -> Result<(Vec<u8>, Figure)> {
    render_with_progress(joints, spec, format, &|_| {})
}

/// As [`render`], `progress` hearing of the density layer's samples as they are drawn.
pub fn render_with_progress(
    joints: &[&Joint],
    spec: &PlotSpec,
    format: Format,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<(Vec<u8>, Figure)> {
    if !(1..=2).contains(&joints.len()) {
        return Err(Error::Plot(format!("plot draws one joint or compares two, not {}", joints.len())));
    }
    spec.check(joints.len())?;
    encode::encode(&JointsFigure { joints, spec, progress }, format, spec.font.as_deref())
}

/// A rig drawn on its clip's skeleton at rest, as SVG or PNG bytes: in a front and a side view
/// of the body, the bones, and at each rigged joint the limb (the child's z), the centre of
/// the swing region (the parent's z), the zero-twist axes (the parent's and the child's x) and
/// the neutral limb. `body` is the body's up and forward at rest, `title` the picture's title.
pub fn render_rig(
    hierarchy: &crate::motion::Hierarchy,
    joints: &[crate::motion::RiggedJoint],
    body: &swingtwist_core::anatomy::BodyAxes,
    title: &str,
    format: Format,
    font: Option<&Path>,
) -> Result<Vec<u8>> {
    Ok(encode::encode(&RigFigure { hierarchy, joints, body, title }, format, font)?.0)
}

struct JointsFigure<'a> {
    joints: &'a [&'a Joint],
    spec: &'a PlotSpec,
    progress: &'a (dyn Fn(u64) + Sync),
}

impl encode::Drawing for JointsFigure<'_> {
    type Out = Figure;
    fn size(&self) -> (u32, u32) {
        render::figure_size(self.joints, self.spec)
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<Figure> {
        render::draw(root, self.joints, self.spec, self.progress)
    }
}

struct RigFigure<'a> {
    hierarchy: &'a crate::motion::Hierarchy,
    joints: &'a [crate::motion::RiggedJoint],
    body: &'a swingtwist_core::anatomy::BodyAxes,
    title: &'a str,
}

impl encode::Drawing for RigFigure<'_> {
    type Out = ();
    fn size(&self) -> (u32, u32) {
        skeleton::size()
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        skeleton::draw(root, self.hierarchy, self.joints, self.body, self.title)
    }
}

/// Renders to `path` (format by extension), written whole or not at all; `progress` hears of
/// the density layer's samples.
pub fn plot_to_file(
    joints: &[&Joint],
    spec: &PlotSpec,
    path: &Path,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<Figure> {
    let format = Format::from_path(path)?;
    let (bytes, figure) = render_with_progress(joints, spec, format, progress)?;
    crate::io::write_bytes(path, &bytes)?;
    Ok(figure)
}
