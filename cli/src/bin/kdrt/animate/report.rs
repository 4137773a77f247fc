//! What `kdrt animate`'s frames measured, and the tables it prints of them.

use super::DISTANCE_TOLERANCE;
use kdrt_support::stats::median;

/// What a frame took in one library.
#[derive(Clone, Copy, Default)]
pub(super) struct Frame {
    pub(super) build_ms: f64,
    pub(super) trace_ms: f64,
    /// Meshes kdrt rebuilt, of how many (kdrt only).
    pub(super) parts: Option<(u32, u32)>,
}

impl Frame {
    pub(super) fn fps(&self) -> f64 {
        1000.0 / (self.build_ms + self.trace_ms)
    }
}

/// What the frames measured: each library's frames, and how the libraries' first hits compare.
pub(super) struct Measured<'a> {
    pub(super) names: Vec<&'a str>,
    pub(super) frames: Vec<Vec<Frame>>,
    pub(super) disagreeing: usize,
    pub(super) ties: usize,
    /// Rays a frame.
    pub(super) rays: usize,
}

/// The table of the frames, a row each.
pub(super) fn print_frames(m: &Measured<'_>) {
    let mut header = String::from("| frame |");
    for n in &m.names {
        header += &format!(" {n} build ms | {n} trace ms | {n} fps |");
    }
    if m.names.len() == 2 {
        header += " kdrt/Embree fps |";
    }
    header += " kdrt meshes rebuilt |";
    println!("{header}");
    println!("|{}", "---:|".repeat(header.matches('|').count() - 1));
    for f in 0..m.frames[0].len() {
        let mut line = format!("| {f} |");
        for per_library in &m.frames {
            let x = per_library[f];
            line += &format!(" {:.1} | {:.1} | {:.1} |", x.build_ms, x.trace_ms, x.fps());
        }
        if m.frames.len() == 2 {
            line += &format!(" {:.2} |", m.frames[0][f].fps() / m.frames[1][f].fps());
        }
        let (rebuilt, parts) = m.frames[0][f].parts.unwrap_or_default();
        line += &format!(" {rebuilt} of {parts} |");
        println!("{line}");
    }
}

/// The medians over the frames after the first (which builds from scratch in both), and the
/// agreement of the libraries' answers.
pub(super) fn print_medians(m: &Measured<'_>) {
    let count = m.frames[0].len();
    let warm = if count > 1 { 1 } else { 0 };
    println!();
    for (i, n) in m.names.iter().enumerate() {
        let of = |f: fn(&Frame) -> f64| median(m.frames[i][warm..].iter().map(f).collect());
        println!(
            "{n}: median build {:.1} ms, trace {:.1} ms, {:.1} frames/s",
            of(|x| x.build_ms),
            of(|x| x.trace_ms),
            of(Frame::fps)
        );
    }
    if m.frames.len() == 2 {
        let ratios = m.frames[0][warm..].iter().zip(&m.frames[1][warm..]).map(|(k, e)| k.fps() / e.fps());
        println!("kdrt/Embree frames per second: {:.2} (median of the frames' ratios)", median(ratios.collect()));
        let total = m.rays * count;
        let share = |n: usize| 100.0 * n as f64 / total as f64;
        println!(
            "Rays whose first hit differs between the libraries (a hit and a miss, or distances apart by more than {DISTANCE_TOLERANCE:e} of either): {} of {total} ({:.3}%); rays that hit another triangle at the same distance: {} ({:.3}%)",
            m.disagreeing,
            share(m.disagreeing),
            m.ties,
            share(m.ties)
        );
    }
}
