//! The data of the paper's Figure 1 (render time against the size of the structure) and
//! Figure 5 (render time against the number of bins), measured on one scene.

use super::measure::{Row, measure};
use crate::configs::{NamedConfig, bin_sweep};
use crate::workset::{Clock, FrameRays, LoadedScene};
use kdrt::BuildConfig;

/// A measured curve: one row per tree, in the order of the swept parameter.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Sweep {
    /// Scene name.
    pub scene: String,
    /// The image size of the frame traced through each tree.
    pub width: u32,
    /// See `width`.
    pub height: u32,
    /// What was swept, for captions: `max_depth`, `bins`.
    pub parameter: String,
    /// The swept value of each row (a depth cap, a number of bins).
    pub values: Vec<u32>,
    /// One row per value.
    pub rows: Vec<Row>,
}

/// Figure 1: the default builder with `max_depth` from 1 to the automatic limit, which caps
/// the node count at `2^(depth + 1) - 1`.
pub fn figure1(
    clock: Clock,
    scene: &LoadedScene,
    rays: &FrameRays,
    size: (u32, u32),
    passes: usize,
) -> Result<Sweep, String> {
    let base = BuildConfig::default();
    let limit = base.depth_limit(scene.mesh.triangle_count());
    let configs: Vec<(u32, NamedConfig)> = (1..=limit)
        .map(|depth| {
            let config = BuildConfig { max_depth: Some(depth), ..base };
            (depth, NamedConfig::new(format!("max_depth={depth}"), config))
        })
        .collect();
    run(clock, scene, rays, size, passes, "max_depth", configs)
}

/// Figure 5: the binned builder with 2^1 to 2^10 bins; the error says why when the library has
/// no binned builder.
pub fn figure5(
    clock: Clock,
    scene: &LoadedScene,
    rays: &FrameRays,
    size: (u32, u32),
    passes: usize,
) -> Result<Sweep, String> {
    run(clock, scene, rays, size, passes, "bins", bin_sweep()?)
}

fn run(
    clock: Clock,
    scene: &LoadedScene,
    rays: &FrameRays,
    (width, height): (u32, u32),
    passes: usize,
    parameter: &str,
    configs: Vec<(u32, NamedConfig)>,
) -> Result<Sweep, String> {
    let mut sweep = Sweep { scene: scene.name.clone(), width, height, parameter: parameter.into(), ..Sweep::default() };
    for (value, named) in configs {
        sweep.rows.push(measure(clock, scene, &named, rays, passes)?);
        sweep.values.push(value);
    }
    Ok(sweep)
}
