//! The Markdown report of `kdrt trade`: how it was measured, the table, where rebuilding each
//! frame pays, and the two figures of the paper.

use super::figures::Sweep;
use super::measure::Row;
use super::plots::{FIGURE1_SVG, FIGURE5_SVG, FRAME_TIME_SVG};
use std::fmt::Write;

/// Milliseconds with three significant digits (at least one decimal): `0.0123`, `4.56`, `789.0`.
fn ms(seconds: f64) -> String {
    let ms = seconds * MS;
    let decimals = if ms >= 100.0 || ms == 0.0 { 1 } else { (2.0 - ms.log10().floor()).max(1.0) as usize };
    format!("{ms:.decimals$}")
}

/// Bytes per MiB.
const MIB: f64 = 1024.0 * 1024.0;
/// Milliseconds per second.
const MS: f64 = 1e3;

/// Everything the report says.
#[derive(Clone, Debug)]
pub struct Report {
    /// `YYYY-MM-DD`.
    pub date: String,
    /// The CPU, cores and OS.
    pub machine: String,
    /// The command line that made it.
    pub command: String,
    /// Image size of the table's frames.
    pub width: u32,
    /// See `width`.
    pub height: u32,
    /// Trace passes per measurement (the fastest counts).
    pub passes: usize,
    /// How times were taken: `on-cpu` or `wall`.
    pub clock: String,
    /// The leaf-test path the trees were built for (`avx2`, ...).
    pub isa: String,
    /// Remarks on the run, e.g. that the machine was busy.
    pub notes: Vec<String>,
    /// Each configuration's name and what it is.
    pub configs: Vec<(String, String)>,
    /// One row per scene and configuration, scene after scene.
    pub rows: Vec<Row>,
    /// Figure 1's data, or why it is absent.
    pub figure1: Result<Sweep, String>,
    /// Figure 5's data, or why it is absent.
    pub figure5: Result<Sweep, String>,
}

/// The report as Markdown.
pub fn markdown(report: &Report) -> String {
    let mut out = String::new();
    header(&mut out, report);
    configurations(&mut out, &report.configs);
    table(&mut out, &report.rows);
    rebuild(&mut out, &report.rows);
    figure1(&mut out, &report.figure1);
    figure5(&mut out, &report.figure5);
    out
}

fn header(out: &mut String, r: &Report) {
    let _ = writeln!(out, "# Build time against trace speed: the trade, measured\n");
    let _ = writeln!(out, "Measured {} on {}, with `{}`.\n", r.date, r.machine, r.command);
    let _ = writeln!(
        out,
        "Every tree of a scene traces the same rays, on one thread: the scene's standard view at {}x{} \
         (primary rays), one shadow ray toward the light and one diffuse ray per primary hit. Trace times \
         are the fastest of {} pass(es); quick builds are repeated (up to 5 times) and the fastest counts. \
         A *frame* is one build plus the three kinds of rays: the cost of a frame of a dynamic scene that \
         rebuilds its tree every frame. Leaf test: `{}`. Clock: `{}`{}.\n",
        r.width,
        r.height,
        r.passes,
        r.isa,
        r.clock,
        if r.clock == "on-cpu" {
            " (wall time less the time the thread waited for a CPU, from Linux's schedstat: what the \
             thread ran, even when other work shares the machine)"
        } else {
            ""
        }
    );
    for note in &r.notes {
        let _ = writeln!(out, "> {note}\n");
    }
}

fn configurations(out: &mut String, configs: &[(String, String)]) {
    let _ = writeln!(out, "## Configurations\n\n| name | `BuildConfig` |\n|---|---|");
    for (name, description) in configs {
        let _ = writeln!(out, "| {name} | `{description}` |");
    }
    out.push('\n');
}

/// Columns of the main table.
const COLUMNS: [&str; 14] = [
    "scene",
    "triangles",
    "builder",
    "build ms",
    "nodes",
    "leaves",
    "depth",
    "memory MiB",
    "SAH cost",
    "primary Mrays/s",
    "shadow Mrays/s",
    "diffuse Mrays/s",
    "trace ms",
    "frame ms",
];

fn table(out: &mut String, rows: &[Row]) {
    let _ = writeln!(out, "## Results\n");
    let _ = writeln!(
        out,
        "Bold: the fastest trace and the fastest frame of each scene. *SAH cost*: the expected cost of a \
         ray through the root's box in units of one triangle test, under each build's own cost model (its \
         tt/tx and area exponent), as the library reports it (\"-\" where it does not): compare it only \
         between rows of the same tt/tx. *Memory*: nodes, references and leaf triangle data.\n"
    );
    let _ = writeln!(out, "| {} |", COLUMNS.join(" | "));
    let _ = writeln!(out, "|---|---:|---|{}", "---:|".repeat(COLUMNS.len() - 3));
    for row in rows {
        let scene = scene_rows(rows, &row.scene);
        let best_trace = fastest(&scene, Row::trace_seconds).is_some_and(|b| b.config == row.config);
        let best_frame = fastest(&scene, Row::frame_seconds).is_some_and(|b| b.config == row.config);
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {} | {} | {} | {:.2} | {} | {:.2} | {:.2} | {:.2} | {} | {} |",
            row.scene,
            row.triangles,
            row.config,
            ms(row.build_seconds),
            row.stats.nodes,
            row.stats.leaves,
            row.stats.depth,
            row.stats.bytes as f64 / MIB,
            row.sah_cost.map_or("-".to_string(), |c| format!("{c:.2}")),
            row.primary.mrays_per_second(),
            row.shadow.mrays_per_second(),
            row.diffuse.mrays_per_second(),
            bold_if(best_trace, ms(row.trace_seconds())),
            bold_if(best_frame, ms(row.frame_seconds())),
        );
    }
    let _ = writeln!(out, "\n![Frame time of each builder, split into build and trace]({FRAME_TIME_SVG})\n");
}

fn bold_if(bold: bool, text: String) -> String {
    if bold { format!("**{text}**") } else { text }
}

/// The rows of `scene`, in table order.
fn scene_rows<'a>(rows: &'a [Row], scene: &str) -> Vec<&'a Row> {
    rows.iter().filter(|r| r.scene == scene).collect()
}

/// The row with the smallest `key`.
fn fastest<'a>(rows: &[&'a Row], key: impl Fn(&Row) -> f64) -> Option<&'a Row> {
    rows.iter().copied().min_by(|a, b| key(a).total_cmp(&key(b)))
}

/// The scene names in table order, each once.
fn scenes(rows: &[Row]) -> Vec<&str> {
    let mut names: Vec<&str> = Vec::new();
    for row in rows {
        if !names.contains(&row.scene.as_str()) {
            names.push(&row.scene);
        }
    }
    names
}

/// Frames one tree must serve before `slow_build` (the faster trace) beats `fast_build` (the
/// faster frame): the smallest `K` with `build_s + K trace_s < build_f + K trace_f`; `None` when
/// it never does.
pub fn break_even_frames(fast_build: &Row, slow_build: &Row) -> Option<u64> {
    let extra_build = slow_build.build_seconds - fast_build.build_seconds;
    let saved_per_frame = fast_build.trace_seconds() - slow_build.trace_seconds();
    if saved_per_frame <= 0.0 {
        return None;
    }
    Some(((extra_build / saved_per_frame).floor() + 1.0).max(1.0) as u64)
}

fn rebuild(out: &mut String, rows: &[Row]) {
    let _ = writeln!(out, "## Where rebuilding each frame pays\n");
    let _ = writeln!(
        out,
        "*Dynamic*: the builder with the fastest frame when the tree is rebuilt every frame. *Static*: the \
         builder with the fastest trace, for a tree built once. *Pays after*: how many frames one tree must \
         serve before the static choice beats the dynamic one (its extra build time over its trace time saved \
         per frame).\n"
    );
    let _ =
        writeln!(out, "| scene | dynamic | frame ms | static | trace ms | pays after |\n|---|---|---:|---|---:|---:|");
    for scene in scenes(rows) {
        let rows = scene_rows(rows, scene);
        let (Some(dynamic), Some(fixed)) = (fastest(&rows, Row::frame_seconds), fastest(&rows, Row::trace_seconds))
        else {
            continue;
        };
        let pays = if dynamic.config == fixed.config {
            "1 frame (same builder)".to_string()
        } else {
            break_even_frames(dynamic, fixed).map_or("never".to_string(), |k| format!("{k} frames"))
        };
        let _ = writeln!(
            out,
            "| {scene} | {} | {} | {} | {} | {pays} |",
            dynamic.config,
            ms(dynamic.frame_seconds()),
            fixed.config,
            ms(fixed.trace_seconds())
        );
    }
    out.push('\n');
}

/// A table of a sweep: the swept value, the tree's size and the frame's times.
fn sweep_table(out: &mut String, sweep: &Sweep) {
    let _ = writeln!(
        out,
        "| {} | nodes | leaves | build ms | trace ms | primary Mrays/s | diffuse Mrays/s |\n|---:|---:|---:|---:|---:|---:|---:|",
        sweep.parameter
    );
    for (value, row) in sweep.values.iter().zip(&sweep.rows) {
        let _ = writeln!(
            out,
            "| {value} | {} | {} | {} | {} | {:.2} | {:.2} |",
            row.stats.nodes,
            row.stats.leaves,
            ms(row.build_seconds),
            ms(row.trace_seconds()),
            row.primary.mrays_per_second(),
            row.diffuse.mrays_per_second()
        );
    }
    out.push('\n');
}

fn figure1(out: &mut String, figure: &Result<Sweep, String>) {
    let _ = writeln!(out, "## Figure 1: render time against the size of the tree\n");
    match figure {
        Ok(sweep) => {
            let triangles = sweep.rows.first().map_or(0, |r| r.triangles);
            let _ = writeln!(
                out,
                "The paper's Figure 1 on {} ({triangles} triangles): the default builder with its depth capped \
                 at 1, 2, ... up to the automatic limit, which caps the node count; one frame at {}x{}. The paper \
                 found render time improving greatly until the nodes approach half the triangles (the dashed \
                 line).\n",
                sweep.scene, sweep.width, sweep.height
            );
            let _ = writeln!(out, "![Render time against nodes]({FIGURE1_SVG})\n");
            sweep_table(out, sweep);
        }
        Err(reason) => {
            let _ = writeln!(out, "Not drawn: {reason}.\n");
        }
    }
}

fn figure5(out: &mut String, figure: &Result<Sweep, String>) {
    let _ = writeln!(out, "## Figure 5: render time against the number of bins\n");
    match figure {
        Ok(sweep) => {
            let _ = writeln!(
                out,
                "The paper's Figure 5 on {}: the binned builder with 2^1 to 2^10 bins; one frame at {}x{}. The \
                 paper found no effect on run time from 32 bins on, and fewer bins building faster.\n",
                sweep.scene, sweep.width, sweep.height
            );
            let _ = writeln!(out, "![Render and build time against bins]({FIGURE5_SVG})\n");
            sweep_table(out, sweep);
        }
        Err(reason) => {
            let _ = writeln!(out, "Not drawn: {reason}.\n");
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::measure::Trace;
    use super::*;

    fn row(scene: &str, config: &str, build: f64, trace: f64) -> Row {
        let mut row = Row { scene: scene.into(), config: config.into(), build_seconds: build, ..Row::default() };
        row.primary = Trace { rays: 1000, seconds: trace };
        row
    }

    fn report() -> Report {
        Report {
            date: "2025-01-02".into(),
            machine: "a test machine".into(),
            command: "kdrt trade".into(),
            width: 64,
            height: 48,
            passes: 1,
            clock: "wall".into(),
            isa: "avx2".into(),
            notes: vec!["the machine was busy".into()],
            configs: vec![("LOW".into(), "fast".into()), ("HIGH".into(), "best".into())],
            rows: vec![
                row("box", "LOW", 0.125, 1.0),
                row("box", "HIGH", 0.5, 0.875),
                row("hall", "LOW", 1.0, 2.0),
                row("hall", "HIGH", 3.0, 1.0),
            ],
            figure1: Ok(Sweep {
                scene: "hall".into(),
                parameter: "max_depth".into(),
                values: vec![1, 2],
                rows: vec![row("hall", "max_depth=1", 0.1, 9.0), row("hall", "max_depth=2", 0.2, 5.0)],
                ..Sweep::default()
            }),
            figure5: Err("no binned builder".into()),
        }
    }

    #[test]
    fn the_table_has_one_line_per_row_with_the_best_in_bold() {
        let text = markdown(&report());
        let header = format!("| {} |", COLUMNS.join(" | "));
        let lines: Vec<&str> = text.lines().collect();
        let start = lines.iter().position(|l| *l == header).expect("table header");
        let body: Vec<&str> = lines[start + 2..].iter().take_while(|l| l.starts_with('|')).copied().collect();
        assert_eq!(body.len(), 4, "{text}");
        assert!(body.iter().all(|l| l.matches('|').count() == COLUMNS.len() + 1), "{body:?}");
        assert!(
            body[0].starts_with("| box | 0 | LOW | 125.0 |") && body[0].ends_with("| 1000.0 | **1125.0** |"),
            "{}",
            body[0]
        );
        assert!(body[3].ends_with("| **1000.0** | 4000.0 |"), "{}", body[3]);
        assert!(text.contains("Measured 2025-01-02 on a test machine, with `kdrt trade`."));
        assert!(text.contains("Leaf test: `avx2`. Clock: `wall`.") && text.contains("> the machine was busy\n"));
    }

    #[test]
    fn rebuilding_pays_where_the_extra_build_is_earned_back() {
        let text = markdown(&report());
        assert!(text.contains("| box | LOW | 1125.0 | HIGH | 875.0 | 4 frames |"), "{text}");
        assert!(text.contains("| hall | LOW | 3000.0 | HIGH | 1000.0 | 3 frames |"), "{text}");
        let (fast, slow) = (row("s", "a", 1.0, 2.0), row("s", "b", 2.0, 2.5));
        assert_eq!(break_even_frames(&fast, &slow), None);
    }

    #[test]
    fn milliseconds_keep_three_significant_digits() {
        assert_eq!(ms(0.0), "0.0");
        assert_eq!(ms(0.0000123), "0.0123");
        assert_eq!(ms(0.00456), "4.56");
        assert_eq!(ms(0.0456), "45.6");
        assert_eq!(ms(0.789), "789.0");
    }

    #[test]
    fn figures_are_linked_or_say_why_they_are_absent() {
        let text = markdown(&report());
        assert!(text.contains(&format!("({FIGURE1_SVG})")) && text.contains("| 2 | 0 | 0 | 200.0 | 5000.0 |"));
        assert!(!text.contains(FIGURE5_SVG));
        assert!(text.contains("Not drawn: no binned builder."));
    }
}
