//! Globographic pictures of joint limits, after the figures of Baerlocher & Boulic: the swing
//! boundary on the sphere with its inside shaded, zero-twist arrows, singular points, twist
//! ranges as arcs, and optionally a colour layer (the sampled valid density or the twist map),
//! in orthographic views side by side, as SVG or PNG.

mod legend;
pub mod marks;
mod render;
mod trace;
pub mod view;

pub use trace::Trace;
pub use view::View;

use crate::{Error, Joint, Result};
use glam::{DVec2, DVec3};
use plotters::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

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
    /// A trace's invalid frames.
    pub const TRACE_INVALID: RGBColor = RGBColor(215, 0, 0);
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
    load_font(spec.font.as_deref())?;
    let (w, h) = render::figure_size(joints, spec);
    match format {
        Format::Svg => {
            let mut svg = String::new();
            let figure = {
                let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
                let figure = render::draw(&root, joints, spec, progress)?;
                root.present().map_err(render::plot_error)?;
                figure
            };
            let svg = match &spec.font {
                Some(path) => with_font(svg, &std::fs::read(path).map_err(|e| Error::io(path, e))?),
                None => svg,
            };
            Ok((svg.into_bytes(), figure))
        }
        Format::Png => {
            let mut pixels = vec![0u8; (w * h * 3) as usize];
            let figure = {
                let root = BitMapBackend::with_buffer(&mut pixels, (w, h)).into_drawing_area();
                let figure = render::draw(&root, joints, spec, progress)?;
                root.present().map_err(render::plot_error)?;
                figure
            };
            let image = image::RgbImage::from_raw(w, h, pixels).expect("buffer sized for the figure");
            let mut png = std::io::Cursor::new(Vec::new());
            image.write_to(&mut png, image::ImageFormat::Png).map_err(render::plot_error)?;
            Ok((png.into_inner(), figure))
        }
    }
}

/// The font-family an SVG's labels name when a font is given.
const SVG_FONT_FAMILY: &str = "swingtwist-labels";

/// The SVG with `font` embedded (a data URL in an @font-face rule) and named first in every
/// label's font-family, so that a viewer draws the labels in it as the PNG does.
fn with_font(svg: String, font: &[u8]) -> String {
    let mime = if font.starts_with(b"OTTO") { "font/otf" } else { "font/ttf" };
    let face = format!(
        "<defs><style>@font-face{{font-family:\"{SVG_FONT_FAMILY}\";src:url(data:{mime};base64,{});}}</style></defs>",
        base64(font)
    );
    let svg = svg.replace("font-family=\"sans-serif\"", &format!("font-family=\"{SVG_FONT_FAMILY}, sans-serif\""));
    match svg.find("<svg").and_then(|start| svg[start..].find('>').map(|end| start + end + 1)) {
        Some(at) => format!("{}{face}{}", &svg[..at], &svg[at..]),
        None => svg,
    }
}

/// Standard base64 with padding (RFC 4648).
fn base64(bytes: &[u8]) -> String {
    const DIGITS: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for group in bytes.chunks(3) {
        let word = group.iter().enumerate().fold(0u32, |w, (i, &b)| w | (b as u32) << (16 - 8 * i));
        for k in 0..4 {
            out.push(if k <= group.len() { DIGITS[(word >> (18 - 6 * k) & 63) as usize] as char } else { '=' });
        }
    }
    out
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

/// Where the label font is looked for when none is given: DejaVu Sans as Debian
/// (`fonts-dejavu-core`), Fedora and Arch install it.
const FONT_PATHS: [&str; 3] = [
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/dejavu-sans-fonts/DejaVuSans.ttf",
    "/usr/share/fonts/TTF/DejaVuSans.ttf",
];

/// Registers the label font with plotters once per distinct path (it keeps fonts for the life
/// of the process, so each file is read once and kept).
fn load_font(font: Option<&Path>) -> Result<()> {
    static LOADED: Mutex<Option<PathBuf>> = Mutex::new(None);
    let path = match font {
        Some(p) => p.to_path_buf(),
        None => match FONT_PATHS.iter().map(Path::new).find(|p| p.exists()) {
            Some(p) => p.to_path_buf(),
            None => {
                return Err(Error::Plot(format!(
                    "no font for the labels: install DejaVu Sans (Debian/Ubuntu: apt-get install \
                     fonts-dejavu-core; looked in {}) or pass --font FILE.ttf",
                    FONT_PATHS.join(", ")
                )));
            }
        },
    };
    let mut loaded = LOADED.lock().unwrap_or_else(|e| e.into_inner());
    if loaded.as_deref() == Some(path.as_path()) {
        return Ok(());
    }
    let bytes = std::fs::read(&path).map_err(|e| Error::io(&path, e))?;
    let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
    plotters::style::register_font("sans-serif", FontStyle::Normal, bytes)
        .map_err(|_| Error::Plot(format!("{}: not a TrueType or OpenType font", path.display())))?;
    *loaded = Some(path);
    Ok(())
}
