//! Pictures: the rendered PNG and SVG are read back and checked against the geometry they
//! show, and bad requests fail clearly.

mod common;

use glam::{DVec2, DVec3};
use plotters::style::RGBColor;
use std::process::Command;
use swingtwist::Joint;
use swingtwist::plot::{Figure, Format, Layer, Panel, PlotSpec, View, marks, palette, render};
use swingtwist::sampling::fibonacci_direction;

fn spec(views: &[View], layers: &[Layer]) -> PlotSpec {
    PlotSpec { views: views.to_vec(), layers: layers.to_vec(), ..Default::default() }
}

fn png(joints: &[&Joint], spec: &PlotSpec) -> (image::RgbImage, Figure) {
    let (bytes, figure) = render(joints, spec, Format::Png).expect("renders");
    let image = image::load_from_memory(&bytes).expect("a PNG").to_rgb8();
    assert_eq!((image.width(), image.height()), (figure.width, figure.height));
    (image, figure)
}

fn svg(joints: &[&Joint], spec: &PlotSpec) -> (String, Figure) {
    let (bytes, figure) = render(joints, spec, Format::Svg).expect("renders");
    (String::from_utf8(bytes).expect("SVG is text"), figure)
}

fn colour_at(image: &image::RgbImage, p: (f64, f64)) -> RGBColor {
    let px = image.get_pixel(p.0.round() as u32, p.1.round() as u32).0;
    RGBColor(px[0], px[1], px[2])
}

/// Signed great-circle margin of a limb direction against the joint's swing limit.
fn swing_margin(joint: &Joint, d: DVec3) -> f64 {
    let param = joint.parametrization;
    joint.swing.query(param, param.swing_from_direction(d), d).map_or(f64::INFINITY, |q| q.margin)
}

/// Directions a few pixels clear of the rim and of every boundary line: the pixel there shows
/// the region's shading and nothing else.
fn clear_directions(panel: &Panel, margin_of: impl Fn(DVec3) -> f64) -> Vec<(DVec3, f64)> {
    (0..4000)
        .map(|m| fibonacci_direction(m, 4000))
        .filter(|&d| d.dot(panel.view.toward_viewer()) > 0.35)
        .map(|d| (d, margin_of(d)))
        .filter(|(_, m)| m.abs() > 0.06)
        .collect()
}

fn euler_ellipse() -> Joint {
    common::joint(
        "name = \"euler ellipse\"\nparametrization = \"euler-xy\"\n[swing]\nshape = \"ellipse\"\n\
         radii_deg = [70.0, 40.0]\n[twist]\nmin_deg = -30.0\nmax_deg = 30.0\n",
    )
}

fn square_cap() -> Joint {
    let s = 40f64.to_radians().sin() / 2f64.sqrt();
    let c = 40f64.to_radians().cos();
    common::joint(&format!(
        "name = \"square cap\"\nparametrization = \"axis-angle\"\n[swing]\nshape = \"spherical-polygon\"\n\
         vertices = [[{s}, {s}, {c}], [-{s}, {s}, {c}], [-{s}, -{s}, {c}], [{s}, -{s}, {c}]]\n"
    ))
}

#[test]
fn png_shades_inside_and_outside_directions_in_every_view() {
    let joints = [
        common::preset("paper-shoulder"),
        common::preset("paper-shoulder-polygon"),
        common::preset("paper-hip"),
        euler_ellipse(),
    ];
    for joint in &joints {
        let (image, figure) = png(&[joint], &spec(&View::ALL, &[Layer::Boundary]));
        assert_eq!(figure.panels.len(), 4);
        let (mut inside, mut outside) = (0, 0);
        for panel in &figure.panels {
            for (d, margin) in clear_directions(panel, |d| swing_margin(joint, d)) {
                let expected = if margin > 0.0 { palette::INSIDE } else { palette::OUTSIDE };
                let at = panel.pixel(d).unwrap();
                assert_eq!(
                    colour_at(&image, at),
                    expected,
                    "{}: {:?} view, d = {d}, margin {margin}",
                    joint.name,
                    panel.view
                );
                if margin > 0.0 { inside += 1 } else { outside += 1 }
            }
        }
        assert!(inside > 100 && outside > 100, "{}: {inside} inside, {outside} outside checked", joint.name);
    }
}

#[test]
fn png_marks_singular_points_where_they_project_and_not_behind() {
    let white = RGBColor(255, 255, 255);
    let views = [View::Front, View::Side, View::Rear];
    // Axis-angle: −z is behind the front view (whose centre it would hit), on the side view's
    // rim, at the rear view's centre.
    let (image, figure) = png(&[&common::preset("paper-shoulder")], &spec(&views, &[Layer::Singularities]));
    let [front, side, rear] = [0, 1, 2].map(|i| figure.panels[i]);
    assert_eq!(front.pixel(DVec3::NEG_Z), None);
    assert_eq!(colour_at(&image, front.at(DVec2::ZERO)), white);
    assert_eq!(colour_at(&image, side.pixel(DVec3::NEG_Z).unwrap()), palette::SINGULAR);
    assert_eq!(colour_at(&image, rear.pixel(DVec3::NEG_Z).unwrap()), palette::SINGULAR);
    assert_eq!(colour_at(&image, rear.at(DVec2::new(0.5, 0.5))), white);
    // Euler-xy: ±x on the front and rear rims; −x at the side view's centre, +x behind it.
    let (image, figure) = png(&[&common::preset("paper-hip")], &spec(&views, &[Layer::Singularities]));
    let [front, side, rear] = [0, 1, 2].map(|i| figure.panels[i]);
    for panel in [front, rear] {
        for d in [DVec3::X, DVec3::NEG_X] {
            assert_eq!(colour_at(&image, panel.pixel(d).unwrap()), palette::SINGULAR, "{:?} {d}", panel.view);
        }
        assert_eq!(colour_at(&image, panel.at(DVec2::ZERO)), white);
    }
    assert_eq!(side.pixel(DVec3::X), None);
    assert_eq!(colour_at(&image, side.pixel(DVec3::NEG_X).unwrap()), palette::SINGULAR);
    // The other side, seen from +x: +x at its centre, −x behind it.
    let (image, figure) = png(&[&common::preset("paper-hip")], &spec(&[View::OtherSide], &[Layer::Singularities]));
    let other = figure.panels[0];
    assert_eq!(other.pixel(DVec3::NEG_X), None);
    assert_eq!(other.pixel(DVec3::X), Some(other.at(DVec2::ZERO)));
    assert_eq!(colour_at(&image, other.pixel(DVec3::X).unwrap()), palette::SINGULAR);
}

/// The point lists of the SVG polylines stroked in `colour`.
fn polylines(svg: &str, colour: RGBColor) -> Vec<Vec<(i32, i32)>> {
    let stroke = format!("stroke=\"#{:02X}{:02X}{:02X}\"", colour.0, colour.1, colour.2);
    svg.lines()
        .filter(|l| l.starts_with("<polyline") && l.contains(&stroke))
        .map(|l| {
            let points = l.split("points=\"").nth(1).unwrap().split('"').next().unwrap();
            points
                .split_whitespace()
                .map(|p| {
                    let (x, y) = p.split_once(',').unwrap();
                    (x.parse().unwrap(), y.parse().unwrap())
                })
                .collect()
        })
        .collect()
}

#[test]
fn svg_boundary_path_has_its_points_on_the_sphere() {
    let polygon = common::joint(
        "name = \"p\"\nparametrization = \"axis-angle\"\n[swing]\nshape = \"polygon\"\n\
         vertices_deg = [[-30.0, -20.0], [40.0, -20.0], [10.0, 0.0], [40.0, 35.0], [-30.0, 35.0]]\n",
    );
    let cap = square_cap();
    let cap_points: usize = {
        let v = match &cap.swing {
            swingtwist::limits::SwingLimit::SphericalPolygon(p) => p.vertices().to_vec(),
            _ => unreachable!(),
        };
        (0..4).map(|i| marks::edge_steps(swingtwist::swing_twist::great_circle_angle(v[i], v[(i + 1) % 4]))).sum()
    };
    let polygon_points: usize = [(70.0, 0.0), (30.0, 20.0), (30.0, 35.0), (70.0, 0.0), (0.0, 55.0)]
        .map(|(a, b): (f64, f64)| marks::edge_steps(a.hypot(b).to_radians()))
        .iter()
        .sum();
    for (joint, expected) in [
        (common::preset("paper-shoulder"), marks::ELLIPSE_SEGMENTS + 1),
        (cap, cap_points + 1),
        (polygon, polygon_points + 1),
    ] {
        let (svg, figure) = svg(&[&joint], &spec(&[View::Front], &[Layer::Boundary]));
        let panel = figure.panels[0];
        let lines = polylines(&svg, palette::BOUNDARY);
        assert_eq!(lines.len(), 1, "{}: one closed boundary in the front view", joint.name);
        assert_eq!(lines[0].len(), expected, "{}: boundary points", joint.name);
        let boundary = marks::boundary_loop(&joint.swing, joint.parametrization).unwrap();
        assert_eq!(boundary.len(), expected);
        for (&(x, y), &d) in lines[0].iter().zip(&boundary) {
            assert!(swing_margin(&joint, d).abs() < 1e-9, "{}: {d} is not on the boundary", joint.name);
            let (px, py) = panel.pixel(d).unwrap();
            assert!(
                (x as f64 - px).abs() <= 0.5 + 1e-9 && (y as f64 - py).abs() <= 0.5 + 1e-9,
                "{}: ({x}, {y}) vs ({px}, {py})",
                joint.name
            );
            let r = (x as f64 - panel.centre.0).hypot(y as f64 - panel.centre.1);
            assert!(r <= panel.radius + 1.0, "{}: ({x}, {y}) off the disc", joint.name);
        }
    }
}

#[test]
fn hidden_parts_of_the_boundary_are_not_drawn() {
    let joint = common::preset("paper-shoulder");
    let (svg, figure) = svg(&[&joint], &spec(&[View::Side, View::Rear], &[Layer::Boundary]));
    let lines = polylines(&svg, palette::BOUNDARY);
    let boundary = marks::boundary_loop(&joint.swing, joint.parametrization).unwrap();
    // The shoulder's ellipse reaches 80° from +z: all of it in front of the rear view's rim.
    assert!(View::Rear.visible_pieces(&boundary).is_empty());
    let side = figure.panels[0];
    assert!(side.pixel(DVec3::NEG_X).is_some() && side.pixel(DVec3::X).is_none());
    let expected = View::Side.visible_pieces(&boundary);
    assert!(!expected.is_empty());
    assert_eq!(lines.len(), expected.len(), "only the side view draws the boundary");
    for line in &lines {
        for &(x, y) in line {
            assert!(x < figure.panels[1].centre.0 as i32 - figure.panels[1].radius as i32, "drawn in the rear panel");
            let r = (x as f64 - side.centre.0).hypot(y as f64 - side.centre.1);
            assert!(r <= side.radius + 1.0);
        }
    }
    let hidden = boundary.iter().filter(|d| d.x > 1e-9).count();
    assert!(hidden > 0, "the side view hides part of the boundary");
    let drawn: usize = lines.iter().map(Vec::len).sum();
    assert!(drawn <= boundary.len() - hidden + 2 * lines.len());
    for piece in &expected {
        for p in &piece[1..piece.len() - 1] {
            let d = View::Side.unproject(*p).unwrap();
            assert!(d.x <= 1e-9, "a hidden point was drawn");
        }
    }
}

#[test]
fn compare_shows_both_regions_their_overlap_and_a_legend() {
    let (a, b) = (common::preset("paper-shoulder"), common::preset("paper-shoulder-polygon"));
    let s = spec(&[View::Front], &[Layer::Boundary, Layer::Singularities]);
    let (text, _) = svg(&[&a, &b], &s);
    assert!(!polylines(&text, palette::BOUNDARY).is_empty() && !polylines(&text, palette::BOUNDARY_B).is_empty());
    // The legend's words in order (a label too long for the figure's width is wrapped).
    let words: Vec<String> =
        svg_texts(&text).into_iter().flat_map(|t| t.3.split(' ').map(String::from).collect::<Vec<_>>()).collect();
    let legend = words.join(" ");
    for label in [format!("{} only", a.name), format!("{} only", b.name), "both".into()] {
        let label = label.replace('&', "&amp;");
        assert!(legend.contains(&label), "legend lacks `{label}`: {legend}");
    }
    let (image, figure) = png(&[&a, &b], &s);
    let panel = figure.panels[0];
    let mut seen = [0; 4];
    for (d, _) in clear_directions(&panel, |d| swing_margin(&a, d).abs().min(swing_margin(&b, d).abs())) {
        let (ina, inb) = (swing_margin(&a, d) > 0.0, swing_margin(&b, d) > 0.0);
        let (expected, k) = match (ina, inb) {
            (true, true) => (palette::INSIDE_BOTH, 0),
            (true, false) => (palette::INSIDE, 1),
            (false, true) => (palette::INSIDE_B, 2),
            (false, false) => (palette::OUTSIDE, 3),
        };
        assert_eq!(colour_at(&image, panel.pixel(d).unwrap()), expected, "d = {d}");
        seen[k] += 1;
    }
    assert!(seen.iter().all(|&n| n > 5), "every kind of region checked: {seen:?}");
}

#[test]
fn colour_layers_follow_the_twist_map_and_the_sampled_density() {
    // Constant twist: the allowed twist is the same wherever the swing is: the top colour.
    let joint = common::preset("paper-shoulder");
    let (image, figure) = png(&[&joint], &spec(&[View::Front], &[Layer::TwistMap]));
    let panel = figure.panels[0];
    for (d, margin) in clear_directions(&panel, |d| swing_margin(&joint, d)) {
        let expected = palette::colour_map(if margin > 0.0 { 1.0 } else { 0.0 });
        assert_eq!(colour_at(&image, panel.pixel(d).unwrap()), expected, "d = {d}");
    }
    // Sampled density: nothing valid outside the swing region; something inside it.
    let joint = common::preset("paper-shoulder-varying-twist");
    let s =
        PlotSpec { samples: 300_000, density_bands: 24, ..spec(&[View::Front], &[Layer::Boundary, Layer::Density]) };
    let (image, figure) = png(&[&joint], &s);
    let panel = figure.panels[0];
    let zero = palette::colour_map(0.0);
    let (mut inside, mut outside) = (0, 0);
    for (d, margin) in clear_directions(&panel, |d| swing_margin(&joint, d)) {
        if margin.abs() < 0.2 {
            continue; // a density cell may straddle the boundary
        }
        let colour = colour_at(&image, panel.pixel(d).unwrap());
        if margin > 0.0 {
            assert_ne!(colour, zero, "no valid samples drawn inside at {d}");
            inside += 1;
        } else {
            assert_eq!(colour, zero, "valid samples drawn outside at {d}");
            outside += 1;
        }
    }
    assert!(inside > 50 && outside > 50, "{inside} inside, {outside} outside");
}

/// The outside of the square cap (its vertices in the other order): a region larger than a
/// hemisphere, with a twist range.
fn square_cap_outside() -> Joint {
    let s = 40f64.to_radians().sin() / 2f64.sqrt();
    let c = 40f64.to_radians().cos();
    common::joint(&format!(
        "name = \"square cap outside\"\nparametrization = \"axis-angle\"\n[swing]\nshape = \"spherical-polygon\"\n\
         vertices = [[{s}, -{s}, {c}], [-{s}, -{s}, {c}], [-{s}, {s}, {c}], [{s}, {s}, {c}]]\n\
         [twist]\nmin_deg = -40.0\nmax_deg = 40.0\n"
    ))
}

/// The SVG's text elements: (x, y, font size, text).
fn svg_texts(svg: &str) -> Vec<(f64, f64, f64, String)> {
    let attribute = |tag: &str, name: &str| -> f64 {
        tag.split(&format!(" {name}=\""))
            .nth(1)
            .and_then(|r| r.split('"').next())
            .and_then(|v| v.parse().ok())
            .unwrap_or(f64::NAN)
    };
    svg.split("<text")
        .skip(1)
        .filter_map(|rest| {
            let (tag, body) = rest.split_once('>')?;
            let text = body.split("</text>").next()?.trim().to_string();
            Some((attribute(tag, "x"), attribute(tag, "y"), attribute(tag, "font-size"), text))
        })
        .collect()
}

/// With one view the legend wraps into rows and the colour bar's caption into lines, every
/// label inside the figure; an SVG drawn with --font embeds that font and names it.
#[test]
fn labels_fit_a_narrow_figure_and_svg_embeds_the_given_font() {
    let layers = [Layer::Boundary, Layer::ZeroTwist, Layer::TwistRange, Layer::Singularities, Layer::Density];
    let spec1 = PlotSpec { samples: 20_000, density_bands: 8, ..spec(&[View::Front], &layers) };
    let (text, figure) = svg(&[&common::preset("paper-shoulder-varying-twist")], &spec1);
    let below: Vec<_> = svg_texts(&text).into_iter().filter(|t| t.1 > 500.0).collect();
    assert!(below.len() >= 6, "{below:?}");
    for (x, _, size, label) in &below {
        // DejaVu Sans averages under 0.6 em a character.
        let right = x + 0.6 * size * label.chars().count() as f64;
        assert!(*x >= 0.0 && right <= figure.width as f64, "`{label}` at {x} runs to {right} of {}", figure.width);
    }
    // The legend's labels are the largest text below the panels; the caption's is its own size.
    let legend_size = below.iter().map(|t| t.2).fold(0.0, f64::max);
    let legend_rows: std::collections::BTreeSet<i64> =
        below.iter().filter(|t| t.2 == legend_size).map(|t| t.1 as i64).collect();
    assert!(legend_rows.len() >= 2, "the legend in one row: {below:?}");
    let caption_size = below.iter().find(|t| t.3.starts_with("valid fraction")).expect("a caption").2;
    assert!(below.iter().filter(|t| t.2 == caption_size).count() >= 2, "the caption on one line: {below:?}");
    assert!(figure.height > 500 + 48 + 64, "{} px tall", figure.height);

    let font = std::path::PathBuf::from("/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf");
    let bytes = std::fs::read(&font).expect("DejaVu Sans (scripts/test.sh installs it)");
    let (text, _) = svg(
        &[&common::preset("paper-shoulder")],
        &PlotSpec { font: Some(font), ..spec(&[View::Front], &[Layer::Boundary]) },
    );
    let data = text.split("base64,").nth(1).and_then(|r| r.split(')').next()).expect("an embedded font");
    assert_eq!(data.len(), bytes.len().div_ceil(3) * 4);
    assert!(data.starts_with("AAEAAA"), "a TrueType font's first bytes, 00 01 00 00: {}", &data[..8]);
    assert!(text.contains("font-family=\"swingtwist-labels, sans-serif\""));
    assert!(!text.contains("font-family=\"sans-serif\""));
}

/// The density layer's cells: equal areas, and compact everywhere, at the poles too (no cell
/// much taller than wide or wider than tall).
#[test]
fn density_cells_have_equal_areas_and_stay_compact() {
    for n in [2usize, 8, 4608] {
        let cells = marks::Cells::new(n);
        assert!(cells.len().abs_diff(n) <= 1, "{n}: {} cells", cells.len());
        let points = 400 * cells.len() as u32;
        // Per cell: directions counted, the colatitude range, the azimuth range.
        let mut seen = vec![(0u32, f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY); cells.len()];
        for m in 0..points {
            let d = fibonacci_direction(m, points);
            let c = &mut seen[cells.of(d)];
            let (theta, phi) = (d.z.clamp(-1.0, 1.0).acos(), d.y.atan2(d.x));
            *c = (c.0 + 1, c.1.min(theta), c.2.max(theta), c.3.min(phi), c.4.max(phi));
        }
        for (k, &(count, t0, t1, p0, p1)) in seen.iter().enumerate() {
            assert!((count as f64 - 400.0).abs() < 40.0, "{n} cells: cell {k} holds {count} of about 400");
            let (height, middle) = (t1 - t0, 0.5 * (t0 + t1));
            // The round polar caps are the first cell and the last.
            let polar = k == 0 || k == cells.len() - 1;
            if n > 8 && !polar {
                let width = (p1 - p0) * middle.sin();
                assert!(
                    (0.4..2.5).contains(&(width / height)),
                    "{n} cells: cell {k} is {width:.3} wide, {height:.3} tall"
                );
            }
        }
    }
}

#[test]
fn zero_twist_and_twist_arcs_follow_the_parametrization() {
    let presets =
        [common::preset("paper-shoulder"), common::preset("paper-hip"), common::preset("paper-shoulder-varying-twist")];
    for joint in presets.into_iter().chain([square_cap_outside()]) {
        let param = joint.parametrization;
        for m in 0..500 {
            let d = fibonacci_direction(m, 500);
            if param.singularity_distance(d) < 0.1 {
                continue;
            }
            let [x, y] = marks::zero_twist_frame(param, d);
            let rest = param.compose(swingtwist::SwingTwist { swing: param.swing_from_direction(d), twist: 0.0 });
            assert_close!((rest * DVec3::X - x).length(), 0.0, 1e-12);
            assert_close!(x.dot(d), 0.0, 1e-12);
            assert_close!((d.cross(x) - y).length(), 0.0, 1e-12);
        }
        let arcs = marks::twist_arcs(&joint, 0.16);
        assert!(arcs.len() >= 5, "{}: {} arcs", joint.name, arcs.len());
        for arc in arcs {
            let swing = param.swing_from_direction(arc.at);
            assert!(
                joint.swing.contains(joint.parametrization, swing, arc.at),
                "{}: an arc outside the region at {}",
                joint.name,
                arc.at
            );
            let range = joint.twist.range_at(arc.at).unwrap();
            let [x, y] = marks::zero_twist_frame(param, arc.at);
            assert_eq!(arc.arc.len(), marks::ARC_POINTS);
            for (k, p) in arc.arc.iter().enumerate() {
                assert_close!(swingtwist::swing_twist::great_circle_angle(arc.at, *p), 0.16, 1e-9);
                let tau = p.dot(y).atan2(p.dot(x));
                assert!(tau >= range.min - 1e-9 && tau <= range.max + 1e-9, "{}: arc point at {tau}", joint.name);
                if k == 0 {
                    assert_close!(tau, range.min, 1e-9);
                }
            }
            let last = arc.arc[marks::ARC_POINTS - 1];
            assert_close!(last.dot(y).atan2(last.dot(x)), range.max, 1e-9);
        }
    }
}

fn cli(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_swingtwist")).args(args).output().expect("the binary runs")
}

#[test]
fn cli_writes_pictures_and_refuses_bad_requests() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("shoulder.png");
    let ok = cli(&["plot", "--joint", "paper-shoulder", "-o", out.to_str().unwrap()]);
    assert!(ok.status.success(), "{}", String::from_utf8_lossy(&ok.stderr));
    let image = image::open(&out).unwrap();
    let (_, figure) = render(&[&common::preset("paper-shoulder")], &PlotSpec::default(), Format::Png).unwrap();
    assert_eq!((image.width(), image.height()), (figure.width, figure.height));
    let svg_out = dir.path().join("cmp.svg");
    // With --compare the default layers are those that apply to two joints.
    let ok = cli(&["plot", "--compare", "paper-shoulder", "paper-shoulder-polygon", "-o", svg_out.to_str().unwrap()]);
    assert!(ok.status.success(), "{}", String::from_utf8_lossy(&ok.stderr));
    assert!(std::fs::read_to_string(&svg_out).unwrap().starts_with("<svg"));

    let target = dir.path().join("bad.png");
    let t = target.to_str().unwrap();
    let jpg = dir.path().join("picture.jpg").to_string_lossy().into_owned();
    let missing = dir.path().join("missing/dir/p.png").to_string_lossy().into_owned();
    let clip = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/test_mocapbank.bvh");
    let rig = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/mocap-rig.toml");
    let cases: [(&[&str], &str); 10] = [
        (&["plot", "--trace", clip, "-o", t], "a BVH trace needs --rig RIG.toml and --trace-joint NAME"),
        (&["plot", "--trace", clip, "--rig", rig, "--trace-joint", "Neck", "-o", t], "does not rig `Neck`"),
        (&["plot", "--compare", "paper-shoulder", "paper-hip", "--trace", clip, "-o", t], "cannot be used with"),
        (&["plot", "--views", "front,top", "-o", t], "unknown view `top`; the views are front, side, rear"),
        (&["plot", "--layers", "boundary,shadow", "-o", t], "unknown layer `shadow`; the layers are boundary"),
        (&["plot", "--layers", "density,twist-map", "-o", t], "choose one"),
        (
            &["plot", "--compare", "paper-shoulder", "paper-hip", "--layers", "zero-twist", "-o", t],
            "layer `zero-twist` belongs to one joint",
        ),
        (&["plot", "--joint", "elbow", "-o", t], "no joint file or preset named `elbow`"),
        (&["plot", "-o", &jpg], "must end in .svg or .png"),
        (&["plot", "-o", &missing], "missing/dir/p.png"),
    ];
    for (args, message) in cases {
        let out = cli(args);
        assert!(!out.status.success(), "{args:?} should fail");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(stderr.contains(message), "{args:?}: `{stderr}` lacks `{message}`");
    }
    let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(left.len(), 2, "failed runs left files: {left:?}");
    // A BVH trace draws over the traced joint's limits in the rig.
    let traced = dir.path().join("trace.svg");
    let ok =
        cli(&["plot", "--trace", clip, "--rig", rig, "--trace-joint", "LeftShoulder", "-o", traced.to_str().unwrap()]);
    assert!(ok.status.success(), "{}", String::from_utf8_lossy(&ok.stderr));
    let text = std::fs::read_to_string(&traced).unwrap();
    let check = cli(&["motion", "check", clip, "--rig", rig]);
    let summary: serde_json::Value = serde_json::from_slice(&check.stdout).unwrap();
    let left = &summary["joints"][0];
    assert_eq!(left["bvh_joint"], "LeftShoulder");
    for (status, label) in [("valid", "valid frames ("), ("swing_out", "swing out ("), ("twist_out", "twist out (")] {
        let expected = format!("{label}{}", left["counts"][status]);
        assert!(text.contains(&expected), "the legend lacks `{expected}`");
    }
    assert!(text.contains("left shoulder (AAOS ranges"), "the traced joint's limits");
    std::fs::remove_file(&traced).unwrap();
    let font = cli(&["plot", "--font", dir.path().join("cmp.svg").to_str().unwrap(), "-o", t]);
    assert!(String::from_utf8_lossy(&font.stderr).contains("not a TrueType or OpenType font"));
}

#[test]
fn a_trace_is_drawn_valid_and_invalid_in_its_colours_with_the_worst_frame_ringed() {
    let shoulder = common::preset("paper-shoulder");
    // The limb swung about local x from 0° to 88° (the ellipse's radius there is 80°; the front
    // view sees up to 90°), and back to 40°: valid, then invalid, then valid again.
    let angles: Vec<f64> = (0..=176).chain((80..176).rev()).map(|k| f64::from(k) / 2.0).collect();
    let qs: Vec<[f64; 4]> = angles.iter().map(|a| common::rot(DVec3::X, *a)).collect();
    let trace = swingtwist::plot::Trace::new(&shoulder, &qs).unwrap();
    assert_eq!(trace.invalid, angles.iter().filter(|a| **a > 80.0).count());
    assert_eq!(angles[trace.worst], 88.0);
    let traced = PlotSpec { trace: Some(trace), ..spec(&[View::Front], &[Layer::Boundary]) };
    let (text, figure) = svg(&[&shoulder], &traced);
    let panel = figure.panels[0];
    let (valid, invalid) = (polylines(&text, palette::TRACE_VALID), polylines(&text, palette::TRACE_SWING_OUT));
    assert!(!valid.is_empty() && !invalid.is_empty(), "valid {} and invalid {} paths", valid.len(), invalid.len());
    // A path's points are frames' directions, each run in its colour (a run starts at the
    // frame before it, of the other colour).
    let frames_at = |p: (i32, i32)| -> Vec<bool> {
        let d: Vec<bool> = angles
            .iter()
            .zip(&qs)
            .filter_map(|(a, q)| {
                let at = panel.pixel(glam::DQuat::from_array(*q) * DVec3::Z)?;
                ((at.0 - p.0 as f64).abs() <= 1.0 && (at.1 - p.1 as f64).abs() <= 1.0).then_some(*a <= 80.0)
            })
            .collect();
        d
    };
    for (paths, inside) in [(&valid, true), (&invalid, false)] {
        for path in paths {
            for p in &path[1..] {
                let near = frames_at(*p);
                assert!(
                    near.contains(&inside),
                    "a point at {p:?} of a path drawn valid = {inside} lies on frames {near:?}"
                );
            }
        }
    }
    let ring = format!(
        "stroke=\"#{:02X}{:02X}{:02X}\"",
        palette::TRACE_WORST.0,
        palette::TRACE_WORST.1,
        palette::TRACE_WORST.2
    );
    let worst = panel.pixel(DVec3::new(0.0, -(88f64.to_radians().sin()), 88f64.to_radians().cos())).unwrap();
    let circle = text.lines().find(|l| l.starts_with("<circle") && l.contains(&ring)).expect("the worst frame's ring");
    let attr = |name: &str| {
        circle.split(&format!("{name}=\"")).nth(1).unwrap().split('"').next().unwrap().parse::<f64>().unwrap()
    };
    assert!((attr("cx") - worst.0).abs() <= 1.0 && (attr("cy") - worst.1).abs() <= 1.0, "{circle} vs {worst:?}");
    // One joint only.
    let both = PlotSpec { trace: traced.trace.clone(), ..spec(&[View::Front], &[Layer::Boundary]) };
    let polygon = common::preset("paper-shoulder-polygon");
    assert!(render(&[&shoulder, &polygon], &both, Format::Svg).is_err());
}

/// Twist-out frames (inside the allowed swing, their twist out of range), swing-out and
/// both-out frames are drawn in colours of their own, and the legend counts each.
#[test]
fn a_trace_tells_swing_out_twist_out_and_both_out_apart() {
    let shoulder = common::preset("paper-shoulder");
    // Swing 30° about x with twist 0 (valid), with twist 70° (twist out), swing 88° (swing
    // out), and swing 88° with twist 70° (both out), each for 20 frames.
    let pose = |swing: f64, twist: f64| {
        let q = glam::DQuat::from_axis_angle(DVec3::X, swing.to_radians())
            * glam::DQuat::from_rotation_z(twist.to_radians());
        q.to_array()
    };
    let mut qs = Vec::new();
    for (swing, twist) in [(30.0, 0.0), (30.0, 70.0), (88.0, 0.0), (88.0, 70.0)] {
        qs.extend((0..20).map(|k| pose(swing + f64::from(k) * 0.1, twist)));
    }
    let trace = swingtwist::plot::Trace::new(&shoulder, &qs).unwrap();
    assert_eq!(trace.counts, [20, 20, 20, 20]);
    let traced = PlotSpec { trace: Some(trace), ..spec(&[View::Front], &[Layer::Boundary]) };
    let (text, _) = svg(&[&shoulder], &traced);
    for colour in [palette::TRACE_VALID, palette::TRACE_SWING_OUT, palette::TRACE_TWIST_OUT, palette::TRACE_BOTH_OUT] {
        assert!(!polylines(&text, colour).is_empty(), "no path in {colour:?}");
    }
    for label in ["valid frames (20 of 80)", "swing out (20)", "twist out (20)", "both out (20)"] {
        assert!(text.contains(label), "the legend lacks `{label}`");
    }
}
