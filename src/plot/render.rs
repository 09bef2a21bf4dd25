//! Drawing a figure with plotters: one panel per view, side by side, a legend strip below.

use super::marks::{self, DensityMap};
use super::view::View;
use super::{Figure, Layer, Panel, PlotSpec, palette};
use crate::Joint;
use crate::{Error, Result};
use glam::{DVec2, DVec3};
use plotters::coord::Shift;
use plotters::prelude::*;
use rayon::prelude::*;
use std::f64::consts::TAU;

const PANEL_WIDTH: u32 = 460;
const PANEL_HEIGHT: u32 = 500;
/// A legend row's height, and the room above the first and below the last.
const LEGEND_ROW: u32 = 24;
const LEGEND_PAD: u32 = 12;
/// The colour bar with its value labels, and each line of its caption.
const COLOUR_BAR_HEIGHT: u32 = 44;
const CAPTION_LINE: u32 = 18;
/// Text widths are estimated before drawing, so that the figure can be sized to hold every
/// label: DejaVu Sans averages about 0.55 em a character; this leaves room.
const CHAR_WIDTH: f64 = 0.62;
const LEGEND_FONT: f64 = 15.0;
const CAPTION_FONT: f64 = 14.0;
const MARGIN: u32 = 8;
const X_LABEL_AREA: u32 = 36;
const Y_LABEL_AREA: u32 = 44;
/// The plotted square spans screen coordinates ±EXTENT: the unit disc and a little room.
const EXTENT: f64 = 1.1;
/// Colour-layer values are drawn in this many steps, which keeps SVG output compact.
const COLOUR_STEPS: f64 = 64.0;
const SINGULAR_RADIUS: i32 = 6;
/// Twist-range arcs' radius on the sphere (rad).
const TWIST_ARC_RADIUS: f64 = 0.16;

/// A colour layer: its value at a direction, drawn from 0 to `top` across the colour map.
struct ColourField<'a> {
    caption: String,
    top: f64,
    value: Box<dyn Fn(DVec3) -> f64 + Sync + 'a>,
}

impl ColourField<'_> {
    fn colour(&self, d: DVec3) -> RGBColor {
        palette::colour_map(((self.value)(d) / self.top * COLOUR_STEPS).round() / COLOUR_STEPS)
    }
}

pub(super) fn plot_error(e: impl std::fmt::Display) -> Error {
    Error::Plot(e.to_string())
}

/// The size in pixels of a figure for this request: its panels side by side, and below them
/// the legend and the colour bar, their text wrapped to the figure's width.
pub(super) fn figure_size(joints: &[&Joint], spec: &PlotSpec) -> (u32, u32) {
    let width = PANEL_WIDTH * spec.views.len() as u32;
    let colour = match spec.colour_layer() {
        Some(layer) => COLOUR_BAR_HEIGHT + CAPTION_LINE * wrap(&colour_caption(layer, spec), width).len() as u32,
        None => 0,
    };
    (width, PANEL_HEIGHT + legend_height(joints, spec, width) + colour)
}

fn text_width(text: &str, size: f64) -> i32 {
    (text.chars().count() as f64 * size * CHAR_WIDTH).ceil() as i32
}

/// `text` in lines that fit `width` pixels (with the colour bar's margins) at the caption's size.
fn wrap(text: &str, width: u32) -> Vec<String> {
    wrap_to(text, width as i32 - 32, CAPTION_FONT)
}

/// `text` in lines of at most `room` pixels at font size `size` (a word longer than that on a
/// line of its own).
fn wrap_to(text: &str, room: i32, size: f64) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    for word in text.split(' ') {
        match lines.last_mut() {
            Some(line) if text_width(&format!("{line} {word}"), size) <= room => {
                line.push(' ');
                line.push_str(word);
            }
            _ => lines.push(word.to_string()),
        }
    }
    lines
}

/// Draws the figure on `root` (already sized by [`figure_size`]).
pub(super) fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    joints: &[&Joint],
    spec: &PlotSpec,
) -> Result<Figure> {
    root.fill(&WHITE).map_err(plot_error)?;
    let (width, height) = root.dim_in_pixel();
    let (top, bottom) = root.split_vertically(PANEL_HEIGHT);
    let field = colour_field(joints[0], spec);
    let legend_height = legend_height(joints, spec, width);
    let mut panels = Vec::new();
    for (area, &view) in top.split_evenly((1, spec.views.len())).iter().zip(&spec.views) {
        let panel = draw_axes(area, view)?;
        draw_panel(root, &panel, joints, spec, field.as_ref())?;
        panels.push(panel);
    }
    let (legend, bar) = bottom.split_vertically(legend_height);
    draw_legend(&legend, joints, spec)?;
    if let Some(field) = &field {
        draw_colour_bar(&bar, field)?;
    }
    Ok(Figure { width, height, panels })
}

fn colour_field<'a>(joint: &'a Joint, spec: &PlotSpec) -> Option<ColourField<'a>> {
    let (caption, top, value): (String, f64, Box<dyn Fn(DVec3) -> f64 + Sync + 'a>) = match spec.colour_layer()? {
        Layer::TwistMap => {
            let rows = crate::volume::twist_map(joint, 20_000);
            let top = rows.iter().map(|r| r.allowed / TAU).fold(0.0, f64::max);
            let value = move |d| crate::volume::twist_map_row(joint, d).allowed / TAU;
            (colour_caption(Layer::TwistMap, spec), top, Box::new(value))
        }
        layer => {
            let map = DensityMap::sample(joint, spec.samples, spec.seed, spec.density_bands);
            (colour_caption(layer, spec), map.largest_fraction(), Box::new(move |d| map.fraction_at(d)))
        }
    };
    Some(ColourField { caption, top: if top > 0.0 { top } else { 1.0 }, value })
}

fn colour_caption(layer: Layer, spec: &PlotSpec) -> String {
    match layer {
        Layer::TwistMap => "allowed twist as a fraction of a full turn, by limb direction".into(),
        _ => format!(
            "valid fraction of {} sampled orientations by limb direction (~{:.0} per cell)",
            spec.samples,
            spec.samples as f64 / DensityMap::cells(spec.density_bands) as f64
        ),
    }
}

/// Titles a panel and draws its axes; returns where its disc lies in pixels.
fn draw_axes<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, view: View) -> Result<Panel> {
    let area = area.titled(&view.title(), ("sans-serif", 20)).map_err(plot_error)?;
    let (w, h) = area.dim_in_pixel();
    let plot_w = w.saturating_sub(2 * MARGIN + Y_LABEL_AREA).max(1) as f64;
    let plot_h = h.saturating_sub(2 * MARGIN + X_LABEL_AREA).max(1) as f64;
    let y_extent = EXTENT * plot_h / plot_w;
    let mut chart = ChartBuilder::on(&area)
        .margin(MARGIN)
        .x_label_area_size(X_LABEL_AREA)
        .y_label_area_size(Y_LABEL_AREA)
        .build_cartesian_2d(-EXTENT..EXTENT, -y_extent..y_extent)
        .map_err(plot_error)?;
    let [right, up] = view.axis_names();
    chart
        .configure_mesh()
        .disable_mesh()
        .x_labels(5)
        .y_labels(5)
        .x_desc(right)
        .y_desc(up)
        .label_style(("sans-serif", 13))
        .axis_desc_style(("sans-serif", 15))
        .draw()
        .map_err(plot_error)?;
    let (xs, ys) = chart.plotting_area().get_pixel_range();
    let scale = (xs.end - xs.start) as f64 / (2.0 * EXTENT);
    let centre = ((xs.start + xs.end) as f64 / 2.0, (ys.start + ys.end) as f64 / 2.0);
    Ok(Panel { view, centre, radius: scale })
}

fn px(p: (f64, f64)) -> (i32, i32) {
    (p.0.round() as i32, p.1.round() as i32)
}

fn draw_panel<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    panel: &Panel,
    joints: &[&Joint],
    spec: &PlotSpec,
    field: Option<&ColourField>,
) -> Result<()> {
    let view = panel.view;
    if spec.has(Layer::Boundary) || field.is_some() {
        for (y, x0, x1, colour) in shade_runs(panel, joints, field) {
            root.draw(&Rectangle::new([(x0, y), (x1, y + 1)], colour.filled())).map_err(plot_error)?;
        }
    }
    let rim: Vec<(i32, i32)> = (0..=360).map(|k| px(panel.at(DVec2::from_angle(k as f64 * TAU / 360.0)))).collect();
    root.draw(&PathElement::new(rim, palette::RIM.stroke_width(1))).map_err(plot_error)?;
    if spec.has(Layer::Boundary) {
        for (joint, colour) in joints.iter().zip([palette::BOUNDARY, palette::BOUNDARY_B]) {
            let Some(line) = marks::boundary_loop(&joint.swing, joint.parametrization) else { continue };
            for piece in view.visible_pieces(&line) {
                let points: Vec<(i32, i32)> = piece.into_iter().map(|p| px(panel.at(p))).collect();
                root.draw(&PathElement::new(points, colour.stroke_width(2))).map_err(plot_error)?;
            }
        }
    }
    let joint = joints[0];
    let param = joint.parametrization;
    if spec.has(Layer::ZeroTwist) {
        for arrow in marks::zero_twist_arrows(param, 400, 0.14, 0.12) {
            if !(view.sees(arrow.from) && view.sees(arrow.to)) {
                continue;
            }
            let (a, b) = (panel.at(view.project(arrow.from)), panel.at(view.project(arrow.to)));
            let along = DVec2::new(b.0 - a.0, b.1 - a.1);
            if along.length() < 2.0 {
                continue;
            }
            let head = along.normalize() * 4.0;
            let side = head.perp() * 0.6;
            let wing = |s: f64| px((b.0 - head.x + s * side.x, b.1 - head.y + s * side.y));
            let shaft = vec![px(a), px(b)];
            let tip = vec![wing(1.0), px(b), wing(-1.0)];
            root.draw(&PathElement::new(shaft, palette::ARROW.stroke_width(1))).map_err(plot_error)?;
            root.draw(&PathElement::new(tip, palette::ARROW.stroke_width(1))).map_err(plot_error)?;
        }
    }
    if spec.has(Layer::TwistRange) {
        for arc in marks::twist_arcs(joint, TWIST_ARC_RADIUS) {
            if !view.sees(arc.at) || !arc.arc.iter().all(|&p| view.sees(p)) {
                continue;
            }
            let centre = px(panel.at(view.project(arc.at)));
            let points: Vec<(i32, i32)> = arc.arc.iter().map(|&p| px(panel.at(view.project(p)))).collect();
            let spokes = vec![points[0], centre, points[points.len() - 1]];
            root.draw(&PathElement::new(points, palette::TWIST.stroke_width(2))).map_err(plot_error)?;
            root.draw(&PathElement::new(spokes, palette::TWIST.stroke_width(1))).map_err(plot_error)?;
            root.draw(&Circle::new(centre, 2, palette::TWIST.filled())).map_err(plot_error)?;
        }
    }
    if spec.has(Layer::Singularities) {
        for d in singular_directions(joints) {
            if view.sees(d) {
                let at = px(panel.at(view.project(d)));
                root.draw(&Circle::new(at, SINGULAR_RADIUS, palette::SINGULAR.filled())).map_err(plot_error)?;
            }
        }
    }
    Ok(())
}

/// The disc's pixels as horizontal runs of one colour: `(row, first, end, colour)`.
fn shade_runs(panel: &Panel, joints: &[&Joint], field: Option<&ColourField>) -> Vec<(i32, i32, i32, RGBColor)> {
    let r = panel.radius.ceil() as i32 + 1;
    let (cx, cy) = px(panel.centre);
    (cy - r..=cy + r)
        .into_par_iter()
        .flat_map_iter(|y| {
            let mut runs: Vec<(i32, i32, i32, RGBColor)> = Vec::new();
            for x in cx - r..=cx + r {
                let Some(d) = panel.direction_at_pixel(x, y) else { continue };
                let colour = match field {
                    Some(f) => f.colour(d),
                    None => inside_colour(joints, d),
                };
                match runs.last_mut() {
                    Some(last) if last.2 == x && last.3 == colour => last.2 = x + 1,
                    _ => runs.push((y, x, x + 1, colour)),
                }
            }
            runs
        })
        .collect()
}

/// The singular directions of the joints' parametrizations, each once.
fn singular_directions(joints: &[&Joint]) -> Vec<DVec3> {
    let mut all: Vec<DVec3> = Vec::new();
    for joint in joints {
        for &d in joint.parametrization.singular_directions() {
            if !all.contains(&d) {
                all.push(d);
            }
        }
    }
    all
}

fn inside_colour(joints: &[&Joint], d: DVec3) -> RGBColor {
    let inside = |j: &Joint| j.swing.contains(j.parametrization.swing_from_direction(d), d);
    match joints {
        [a] => {
            if inside(a) {
                palette::INSIDE
            } else {
                palette::OUTSIDE
            }
        }
        [a, b, ..] => match (inside(a), inside(b)) {
            (true, true) => palette::INSIDE_BOTH,
            (true, false) => palette::INSIDE,
            (false, true) => palette::INSIDE_B,
            (false, false) => palette::OUTSIDE,
        },
        [] => palette::OUTSIDE,
    }
}

/// A legend swatch: its fill (none for a line) and outline.
type Swatch = (Option<RGBColor>, RGBColor);
/// A legend entry: its swatch and label.
type LegendEntry = (Swatch, String);
/// A placed legend line: its swatch (none on a wrapped label's later lines), text, x and row.
type LegendLine = (Option<Swatch>, String, i32, u32);

fn legend_entries(joints: &[&Joint], spec: &PlotSpec) -> Vec<LegendEntry> {
    let mut entries: Vec<LegendEntry> = Vec::new();
    if spec.has(Layer::Boundary) {
        match joints {
            [a, b] => {
                entries.push(((Some(palette::INSIDE), palette::BOUNDARY), format!("{} only", a.name)));
                entries.push(((Some(palette::INSIDE_B), palette::BOUNDARY_B), format!("{} only", b.name)));
                entries.push(((Some(palette::INSIDE_BOTH), palette::INSIDE_BOTH), "both".into()));
            }
            _ => entries.push(((Some(palette::INSIDE), palette::BOUNDARY), format!("{}: allowed swing", joints[0].name))),
        }
    }
    if spec.has(Layer::ZeroTwist) {
        entries.push(((None, palette::ARROW), "zero twist (rotated x axis)".into()));
    }
    // Listed only where arcs are drawn (none without a twist limit).
    if spec.has(Layer::TwistRange) && !marks::twist_arcs(joints[0], TWIST_ARC_RADIUS).is_empty() {
        entries.push(((None, palette::TWIST), "twist range".into()));
    }
    if spec.has(Layer::Singularities) {
        let mut names: Vec<&str> = joints.iter().map(|j| j.parametrization.name()).collect();
        names.dedup();
        entries.push(((Some(palette::SINGULAR), palette::SINGULAR), format!("singular ({})", names.join(", "))));
    }
    entries
}

/// Where each legend entry goes, left to right in rows that fit `width`. A label too long for
/// a row of its own is wrapped over several rows, its swatch on the first.
fn legend_layout(entries: Vec<LegendEntry>, width: u32) -> Vec<LegendLine> {
    let right = width as i32 - 16;
    let (mut x, mut row) = (16, 0);
    let mut placed = Vec::new();
    for (swatch, label) in entries {
        let span = 22 + text_width(&label, LEGEND_FONT);
        if x > 16 && x + span > right {
            (x, row) = (16, row + 1);
        }
        if 16 + span <= right {
            placed.push((Some(swatch), label, x, row));
            x += span + 24;
            continue;
        }
        let lines = wrap_to(&label, right - 16 - 22, LEGEND_FONT);
        let last = lines.len() as u32 - 1;
        for (k, line) in lines.into_iter().enumerate() {
            placed.push(((k == 0).then_some(swatch), line, 16, row + k as u32));
        }
        (x, row) = (16, row + last + 1);
    }
    placed
}

fn legend_height(joints: &[&Joint], spec: &PlotSpec, width: u32) -> u32 {
    let rows = legend_layout(legend_entries(joints, spec), width).last().map_or(0, |line| line.3 + 1);
    2 * LEGEND_PAD + rows.max(1) * LEGEND_ROW
}

fn draw_legend<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, joints: &[&Joint], spec: &PlotSpec) -> Result<()> {
    let (width, _) = area.dim_in_pixel();
    for (swatch, label, x, row) in legend_layout(legend_entries(joints, spec), width) {
        let y = (LEGEND_PAD + row * LEGEND_ROW) as i32 + 4;
        if let Some((fill, outline)) = swatch {
            if let Some(fill) = fill {
                area.draw(&Rectangle::new([(x, y), (x + 16, y + 16)], fill.filled())).map_err(plot_error)?;
            }
            area.draw(&Rectangle::new([(x, y), (x + 16, y + 16)], outline.stroke_width(2))).map_err(plot_error)?;
        }
        let font = ("sans-serif", LEGEND_FONT).into_font().color(&BLACK);
        area.draw(&Text::new(label, (x + 22, y + 1), font)).map_err(plot_error)?;
    }
    Ok(())
}

fn draw_colour_bar<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, field: &ColourField) -> Result<()> {
    let (w, _) = area.dim_in_pixel();
    let (x0, x1, y0, y1) = (16, (w as i32 - 16).min(16 + 400), 4, 20);
    for x in x0..x1 {
        let value = (x - x0) as f64 / (x1 - x0 - 1) as f64;
        area.draw(&Rectangle::new([(x, y0), (x + 1, y1)], palette::colour_map(value).filled())).map_err(plot_error)?;
    }
    let font = ("sans-serif", 13).into_font().color(&BLACK);
    for value in [0.0, 0.5, 1.0] {
        let x = x0 + (value * (x1 - x0 - 1) as f64) as i32;
        let label = format!("{:.3}", value * field.top);
        area.draw(&Text::new(label, (x - 10, y1 + 3), font.clone())).map_err(plot_error)?;
    }
    for (k, line) in wrap(&field.caption, w).into_iter().enumerate() {
        let y = y1 + 22 + (k as u32 * CAPTION_LINE) as i32;
        let caption = Text::new(line, (x0, y), ("sans-serif", CAPTION_FONT).into_font().color(&BLACK));
        area.draw(&caption).map_err(plot_error)?;
    }
    Ok(())
}
