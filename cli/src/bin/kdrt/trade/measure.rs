//! One row of the trade table: a scene built with one configuration, its tree's figures and the
//! speed of one frame's primary, shadow and diffuse rays through it.

use crate::configs::NamedConfig;
use crate::workset::{Clock, FrameRays, LoadedScene, fastest_of, time_closest, time_occluded};
use kdrt::{CommittedScene, SceneStats};

/// Builds are repeated until they took this many seconds in all (or [`MAX_BUILDS`] were made),
/// and the fastest counts: a build of the Cornell box takes microseconds and one sample is noise.
const BUILD_TIMING_SECONDS: f64 = 0.25;
/// The most builds timed per configuration.
const MAX_BUILDS: usize = 5;

/// Rays of one kind traced through one tree.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Trace {
    /// How many rays.
    pub rays: usize,
    /// Seconds for all of them on one thread (the fastest pass).
    pub seconds: f64,
}

impl Trace {
    /// Millions of rays per second (0 when there were no rays).
    pub fn mrays_per_second(&self) -> f64 {
        if self.rays == 0 || self.seconds <= 0.0 { 0.0 } else { self.rays as f64 / self.seconds / 1e6 }
    }
}

/// What one configuration costs and buys on one scene.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Row {
    /// Scene name.
    pub scene: String,
    /// Triangles in the tree.
    pub triangles: usize,
    /// Configuration name.
    pub config: String,
    /// Seconds of the fastest build.
    pub build_seconds: f64,
    /// The tree's figures (of the last build; every build of one input gives the same tree).
    pub stats: SceneStats,
    /// The normalised SAH cost of the tree (`SceneStats::sah_cost`), when known.
    pub sah_cost: Option<f64>,
    /// One frame's primary rays.
    pub primary: Trace,
    /// One frame's shadow rays.
    pub shadow: Trace,
    /// One frame's diffuse rays.
    pub diffuse: Trace,
}

impl Row {
    /// Seconds to trace one frame's rays of all three kinds.
    pub fn trace_seconds(&self) -> f64 {
        self.primary.seconds + self.shadow.seconds + self.diffuse.seconds
    }

    /// Seconds of a frame that rebuilds the tree: build plus trace.
    pub fn frame_seconds(&self) -> f64 {
        self.build_seconds + self.trace_seconds()
    }
}

/// Builds `scene` with `named` (timing the fastest of a few builds when they are quick) and
/// traces `rays` through the tree, the fastest of `passes` passes per kind.
pub fn measure(
    clock: Clock,
    scene: &LoadedScene,
    named: &NamedConfig,
    rays: &FrameRays,
    passes: usize,
) -> Result<Row, String> {
    let (tree, build_seconds) = timed_build(clock, scene, named)?;
    let stats = tree.stats();
    let closest =
        |r: &[kdrt::Ray]| Trace { rays: r.len(), seconds: fastest_of(passes, || time_closest(clock, &tree, r)) };
    let primary = closest(&rays.primary);
    let diffuse = closest(&rays.diffuse);
    let shadow =
        Trace { rays: rays.shadow.len(), seconds: fastest_of(passes, || time_occluded(clock, &tree, &rays.shadow)) };
    Ok(Row {
        scene: scene.name.clone(),
        triangles: stats.triangles,
        config: named.name.clone(),
        build_seconds,
        stats,
        sah_cost: Some(stats.sah_cost),
        primary,
        shadow,
        diffuse,
    })
}

/// The tree of `named` and the fastest build time, in seconds.
pub fn timed_build(clock: Clock, scene: &LoadedScene, named: &NamedConfig) -> Result<(CommittedScene, f64), String> {
    let (mut tree, mut fastest) = clock.time(|| scene.build(&named.config));
    let mut total = fastest;
    for _ in 1..MAX_BUILDS {
        if total >= BUILD_TIMING_SECONDS {
            break;
        }
        let (again, seconds) = clock.time(|| scene.build(&named.config));
        tree = again;
        total += seconds;
        fastest = fastest.min(seconds);
    }
    Ok((tree?, fastest))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_time_is_build_plus_the_three_kinds() {
        let row = Row {
            build_seconds: 1.0,
            primary: Trace { rays: 2_000_000, seconds: 0.5 },
            shadow: Trace { rays: 1_000_000, seconds: 0.25 },
            diffuse: Trace { rays: 0, seconds: 0.0 },
            ..Row::default()
        };
        assert_eq!(row.trace_seconds(), 0.75);
        assert_eq!(row.frame_seconds(), 1.75);
        assert_eq!(row.primary.mrays_per_second(), 4.0);
        assert_eq!(row.diffuse.mrays_per_second(), 0.0);
    }
}
