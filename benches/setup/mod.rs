//! What the benchmarks share: which scenes to run and where a summary goes.

// Each benchmark that declares `mod setup;` uses part of this.
#![allow(dead_code)]

use kdrt::workload;
use std::path::PathBuf;

/// The environment variable holding a comma-separated list of scenes to benchmark.
pub const SCENES_VARIABLE: &str = "KDRT_BENCH_SCENES";

/// The scenes to benchmark: those [`SCENES_VARIABLE`] names when it is set (panics on a name
/// that is not a shared scene), else `defaults`.
pub fn scenes(defaults: &[&str]) -> Vec<String> {
    let Ok(list) = std::env::var(SCENES_VARIABLE) else {
        return defaults.iter().map(|s| s.to_string()).collect();
    };
    let names: Vec<String> = list.split(',').map(str::trim).filter(|s| !s.is_empty()).map(String::from).collect();
    for name in &names {
        let known = workload::SCENE_NAMES.contains(&name.as_str());
        assert!(known, "{SCENES_VARIABLE}: unknown scene {name:?}; scenes: {:?}", workload::SCENE_NAMES);
    }
    names
}

/// Where summary `file` is written: under `target/` (or `CARGO_TARGET_DIR`).
pub fn summary_path(file: &str) -> PathBuf {
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target"), PathBuf::from);
    target.join(file)
}
