//! Drawing a figure with plotters: one panel per view, side by side, the legend and the colour
//! bar below (`legend`).

use super::legend::{CAPTION_LINE, COLOUR_BAR_HEIGHT, draw_colour_bar, draw_legend, legend_height, wrap};
use super::marks::{self, DensityMap};
use super::view::View;
use super::{Figure, Layer, Panel, PlotSpec, palette};
use glam::{DVec2, DVec3};
use plotters::coord::Shift;
use plotters::prelude::*;
use rayon::prelude::*;
use std::f64::consts::TAU;
use swingtwist_core::{Error, Result};
use swingtwist_core::{Joint, Status};

const PANEL_WIDTH: u32 = 460;
const PANEL_HEIGHT: u32 = 500;
const MARGIN: u32 = 8;
const X_LABEL_AREA: u32 = 36;
const Y_LABEL_AREA: u32 = 44;
/// The plotted square spans screen coordinates ±EXTENT: the unit disc and a little room.
const EXTENT: f64 = 1.1;
/// Colour-layer values are drawn in this many steps, which keeps SVG output compact.
const COLOUR_STEPS: f64 = 64.0;
const SINGULAR_RADIUS: i32 = 6;
/// Twist-range arcs' radius on the sphere (rad).
pub(super) const TWIST_ARC_RADIUS: f64 = 0.16;

/// A colour layer: its value at a direction, drawn from 0 to `top` across the colour map.
pub(super) struct ColourField<'a> {
    pub(super) caption: String,
    pub(super) top: f64,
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

/// Draws the figure on `root` (already sized by [`figure_size`]).
pub(super) fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    joints: &[&Joint],
    spec: &PlotSpec,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<Figure> {
    root.fill(&WHITE).map_err(plot_error)?;
    let (width, height) = root.dim_in_pixel();
    let (top, bottom) = root.split_vertically(PANEL_HEIGHT);
    let field = colour_field(joints[0], spec, progress);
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

fn colour_field<'a>(joint: &'a Joint, spec: &PlotSpec, progress: &(dyn Fn(u64) + Sync)) -> Option<ColourField<'a>> {
    let (caption, top, value): (String, f64, Box<dyn Fn(DVec3) -> f64 + Sync + 'a>) = match spec.colour_layer()? {
        Layer::TwistMap => {
            let rows = crate::twist_map::twist_map(joint, 20_000);
            let top = rows.iter().map(|r| r.allowed / TAU).fold(0.0, f64::max);
            let value = move |d| crate::twist_map::twist_map_row(joint, d).allowed / TAU;
            (colour_caption(Layer::TwistMap, spec), top, Box::new(value))
        }
        layer => {
            let map = DensityMap::sample(joint, spec.samples, spec.seed, spec.density_bands, progress);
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
    if let Some(trace) = &spec.trace {
        draw_trace(root, panel, trace)?;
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

/// A trace on one panel: a segment between consecutive visible frames, in the later frame's
/// status colour, and a ring at the worst frame.
fn draw_trace<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, panel: &Panel, trace: &super::Trace) -> Result<()> {
    let colour = palette::trace;
    let d = &trace.directions;
    // Runs of one colour drawn as one path each: an SVG of a long clip stays small.
    let mut run: Vec<(i32, i32)> = Vec::new();
    let mut run_status = Status::Valid;
    let flush = |run: &mut Vec<(i32, i32)>, status: Status| -> Result<()> {
        if run.len() > 1 {
            root.draw(&PathElement::new(std::mem::take(run), colour(status).stroke_width(2))).map_err(plot_error)?;
        }
        run.clear();
        Ok(())
    };
    for k in 1..d.len() {
        let (Some(a), Some(b)) = (panel.pixel(d[k - 1]), panel.pixel(d[k])) else {
            flush(&mut run, run_status)?;
            continue;
        };
        if trace.statuses[k] != run_status || run.is_empty() {
            flush(&mut run, run_status)?;
            run_status = trace.statuses[k];
            run.push(px(a));
        }
        run.push(px(b));
    }
    flush(&mut run, run_status)?;
    if d.len() == 1
        && let Some(a) = panel.pixel(d[0])
    {
        root.draw(&Circle::new(px(a), 3, colour(trace.statuses[0]).filled())).map_err(plot_error)?;
    }
    if let Some(w) = panel.pixel(d[trace.worst]) {
        root.draw(&Circle::new(px(w), 7, palette::TRACE_WORST.stroke_width(2))).map_err(plot_error)?;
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
    let inside = |j: &Joint| j.swing.contains(j.parametrization, j.parametrization.swing_from_direction(d), d);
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
