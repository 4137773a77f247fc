//! The SVG plots of `kdrt trade` (plotters, SVG backend): each builder's frame time split into
//! build and trace, and the paper's Figures 1 and 5.

use super::figures::Sweep;
use super::measure::Row;
use plotters::coord::Shift;
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::prelude::*;
use std::path::Path;

/// File name of the frame-time plot.
pub const FRAME_TIME_SVG: &str = "frame_time.svg";
/// File name of Figure 1.
pub const FIGURE1_SVG: &str = "figure1.svg";
/// File name of Figure 5.
pub const FIGURE5_SVG: &str = "figure5.svg";

/// Pixel size of the line plots.
const LINE_SIZE: (u32, u32) = (800, 500);
/// Height of the frame-time plot; its width grows with the number of scenes.
const BAR_HEIGHT: u32 = 480;
/// Width per scene group of the frame-time plot.
const BAR_GROUP_WIDTH: u32 = 190;
/// Smallest width of the frame-time plot's bars area (its caption must fit).
const MIN_BAR_WIDTH: u32 = 600;
/// Width of the frame-time plot's legend, right of the bars.
const LEGEND_WIDTH: u32 = 190;
/// Pixel row of the legend's first entry.
const LEGEND_TOP: i32 = 50;
/// Pixel rows per legend entry.
const LEGEND_STEP: i32 = 20;
/// Share of a scene's slot taken by its bars.
const GROUP_FILL: f64 = 0.8;
/// How strongly the build part of a bar is drawn, against the trace part's full colour.
const BUILD_SHADE: f64 = 0.35;
/// Font of captions and labels.
const FONT: &str = "sans-serif";
/// Milliseconds per second.
const MS: f64 = 1e3;

/// Turns a plotters error into the tool's message, naming the file.
fn failed<E: std::fmt::Display>(path: &Path) -> impl Fn(E) -> String + '_ {
    move |e| format!("{}: {e}", path.display())
}

/// The scene names and configuration names of `rows`, each once, in order of appearance.
fn groups(rows: &[Row]) -> (Vec<String>, Vec<String>) {
    let (mut scenes, mut configs): (Vec<String>, Vec<String>) = (Vec::new(), Vec::new());
    for row in rows {
        if !scenes.contains(&row.scene) {
            scenes.push(row.scene.clone());
        }
        if !configs.contains(&row.config) {
            configs.push(row.config.clone());
        }
    }
    (scenes, configs)
}

/// Bars of every builder's frame time per scene, relative to the slowest frame of the scene,
/// split into build (light) and trace (full colour); the legend on the right.
pub fn frame_time(path: &Path, rows: &[Row]) -> Result<(), String> {
    let (scenes, configs) = groups(rows);
    let width = LEGEND_WIDTH + (BAR_GROUP_WIDTH * scenes.len().max(1) as u32).max(MIN_BAR_WIDTH);
    let root = SVGBackend::new(path, (width, BAR_HEIGHT)).into_drawing_area();
    root.fill(&WHITE).map_err(failed(path))?;
    let (plot, legend) = root.split_horizontally(width - LEGEND_WIDTH);
    let mut chart = ChartBuilder::on(&plot)
        .caption("Frame time: build (light) + trace (full), relative to each scene's slowest", (FONT, 16))
        .margin(12)
        .x_label_area_size(30)
        .y_label_area_size(50)
        .build_cartesian_2d(0.0..scenes.len().max(1) as f64, 0.0..1.02)
        .map_err(failed(path))?;
    let label = |x: &f64| {
        let centre = (x.fract() - 0.5).abs() < 1e-6;
        if centre { scenes.get(x.floor() as usize).cloned().unwrap_or_default() } else { String::new() }
    };
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(2 * scenes.len() + 1)
        .x_label_formatter(&label)
        .y_desc("frame time / slowest frame")
        .draw()
        .map_err(failed(path))?;
    let bar = GROUP_FILL / configs.len().max(1) as f64;
    for (j, config) in configs.iter().enumerate() {
        let colour = Palette99::pick(j).to_rgba();
        let mut bars = Vec::new();
        for (i, scene) in scenes.iter().enumerate() {
            let slowest = rows.iter().filter(|r| &r.scene == scene).map(Row::frame_seconds).fold(0.0, f64::max);
            let Some(row) = rows.iter().find(|r| &r.scene == scene && &r.config == config) else { continue };
            let x0 = i as f64 + (1.0 - GROUP_FILL) / 2.0 + j as f64 * bar;
            let x1 = x0 + bar * 0.9;
            let build = row.build_seconds / slowest;
            let frame = row.frame_seconds() / slowest;
            bars.push(Rectangle::new([(x0, 0.0), (x1, build)], colour.mix(BUILD_SHADE).filled()));
            bars.push(Rectangle::new([(x0, build), (x1, frame)], colour.filled()));
        }
        chart.draw_series(bars).map_err(failed(path))?;
        let y = LEGEND_TOP + LEGEND_STEP * j as i32;
        legend.draw(&Rectangle::new([(8, y), (22, y + 12)], colour.filled())).map_err(failed(path))?;
        legend.draw(&Text::new(config.as_str(), (28, y), (FONT, 13))).map_err(failed(path))?;
    }
    root.present().map_err(failed(path))
}

/// One named line of a plot, in data coordinates.
struct Line {
    name: String,
    colour: RGBColor,
    points: Vec<(f64, f64)>,
}

/// The smallest and largest of `values`, widened by `factor` on a log scale.
fn log_bounds(values: impl Iterator<Item = f64>, factor: f64) -> (f64, f64) {
    let (lo, hi) = values.filter(|v| *v > 0.0).fold((f64::INFINITY, 0.0f64), |(lo, hi), v| (lo.min(v), hi.max(v)));
    if hi <= 0.0 { (0.1, 10.0) } else { (lo / factor, hi * factor) }
}

/// Figure 1: frame trace time and build time against the number of nodes (log-log), with the
/// paper's mark at half the triangle count.
pub fn figure1(path: &Path, sweep: &Sweep) -> Result<(), String> {
    let triangles = sweep.rows.first().map_or(0, |r| r.triangles) as f64;
    let nodes = |r: &Row| r.stats.nodes as f64;
    let lines = [
        Line {
            name: "trace (one frame)".into(),
            colour: BLUE,
            points: sweep.rows.iter().map(|r| (nodes(r), r.trace_seconds() * MS)).collect(),
        },
        Line {
            name: "build".into(),
            colour: RED,
            points: sweep.rows.iter().map(|r| (nodes(r), r.build_seconds * MS)).collect(),
        },
    ];
    let x = log_bounds(lines[0].points.iter().map(|p| p.0).chain([triangles / 2.0]), 1.5);
    let y = log_bounds(lines.iter().flat_map(|l| l.points.iter().map(|p| p.1)), 1.5);
    let caption = format!(
        "Figure 1 on {}: time against tree size ({}x{} frame, depth capped 1..{})",
        sweep.scene,
        sweep.width,
        sweep.height,
        sweep.values.last().copied().unwrap_or(0)
    );
    let root = SVGBackend::new(path, LINE_SIZE).into_drawing_area();
    root.fill(&WHITE).map_err(failed(path))?;
    let marker = (triangles / 2.0, "nodes = triangles / 2");
    let axes = Axes { x, y, x_desc: "nodes", y_desc: "milliseconds" };
    line_panel(&root, &caption, &axes, (y.0..y.1).log_scale(), &lines, Some(marker)).map_err(failed(path))?;
    root.present().map_err(failed(path))
}

/// Figure 5: frame trace time (top) and build time (bottom) against the number of bins.
pub fn figure5(path: &Path, sweep: &Sweep) -> Result<(), String> {
    let bins: Vec<f64> = sweep.values.iter().map(|&b| b as f64).collect();
    let series = |name: &str, colour, time: &dyn Fn(&Row) -> f64| Line {
        name: name.into(),
        colour,
        points: bins.iter().zip(&sweep.rows).map(|(&b, r)| (b, time(r) * MS)).collect(),
    };
    let trace = series("trace (one frame)", BLUE, &Row::trace_seconds);
    let build = series("build", RED, &|r: &Row| r.build_seconds);
    let x = log_bounds(bins.iter().copied(), 1.2);
    let root = SVGBackend::new(path, (LINE_SIZE.0, LINE_SIZE.1 * 3 / 2)).into_drawing_area();
    root.fill(&WHITE).map_err(failed(path))?;
    let (top, bottom) = root.split_vertically(LINE_SIZE.1 * 3 / 4);
    let caption =
        format!("Figure 5 on {}: trace time against bins ({}x{} frame)", sweep.scene, sweep.width, sweep.height);
    for (area, caption, line) in [(&top, caption, trace), (&bottom, "Build time against bins".to_string(), build)] {
        let hi = line.points.iter().map(|p| p.1).fold(0.0, f64::max) * 1.1;
        let axes = Axes { x, y: (0.0, hi.max(1e-3)), x_desc: "bins", y_desc: "milliseconds" };
        line_panel(area, &caption, &axes, 0.0..axes.y.1, &[line], None).map_err(failed(path))?;
    }
    root.present().map_err(failed(path))
}

/// The ranges and titles of a panel's axes; x is always logarithmic.
struct Axes {
    x: (f64, f64),
    y: (f64, f64),
    x_desc: &'static str,
    y_desc: &'static str,
}

/// Draws `lines` (with points) on a log-x panel with the y axis `y_range`, and a grey vertical
/// marker line at `marker`.
fn line_panel<Y>(
    area: &DrawingArea<SVGBackend, Shift>,
    caption: &str,
    axes: &Axes,
    y_range: Y,
    lines: &[Line],
    marker: Option<(f64, &str)>,
) -> Result<(), String>
where
    Y: AsRangedCoord<Value = f64>,
    Y::CoordDescType: ValueFormatter<f64>,
{
    let text = |e: DrawingAreaErrorKind<_>| e.to_string();
    let mut chart = ChartBuilder::on(area)
        .caption(caption, (FONT, 18))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d((axes.x.0..axes.x.1).log_scale(), y_range)
        .map_err(text)?;
    chart.configure_mesh().x_desc(axes.x_desc).y_desc(axes.y_desc).draw().map_err(text)?;
    if let Some((at, name)) = marker {
        let grey = RGBColor(90, 90, 90);
        chart
            .draw_series(LineSeries::new([(at, axes.y.0), (at, axes.y.1)], grey.stroke_width(2)))
            .map_err(text)?
            .label(name)
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 16, y)], grey));
    }
    for line in lines {
        let colour = line.colour;
        chart
            .draw_series(LineSeries::new(line.points.iter().copied(), colour.stroke_width(2)))
            .map_err(text)?
            .label(line.name.as_str())
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 16, y)], colour.stroke_width(2)));
        chart.draw_series(line.points.iter().map(|&p| Circle::new(p, 3, colour.filled()))).map_err(text)?;
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(text)?;
    Ok(())
}
