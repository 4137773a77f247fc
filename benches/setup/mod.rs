//! What the benchmarks share: which scenes to run, when two tracers agree, where a summary
//! goes, and the machine and the date it names. (The on-CPU clock is `kdrt_support::clock`.)

// Each benchmark that declares `mod setup;` uses part of this.
#![allow(dead_code)]

use kdrt_cli::workload;
pub use kdrt_support::stats::median;
use std::path::PathBuf;

/// The least fraction of a run's rays on which two tracers must agree (two kd-trees, or kdrt
/// and Embree, differ in the last bits of a distance and on rays grazing an edge).
pub const MIN_AGREEMENT: f64 = 0.999;
/// Two hits agree when their distances differ by at most this times the larger one (as in
/// `tests/c/parity.c`).
pub const T_AGREEMENT_RELATIVE: f32 = 1e-4;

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

/// The machine, as every summary records it (`kdrt_support::machine::describe`: CPU model,
/// clock, logical cores, vector instruction sets, system).
pub fn machine() -> String {
    kdrt_support::machine::describe()
}

/// The current date and time in UTC, from `date`.
pub fn now() -> String {
    let output = std::process::Command::new("date").args(["-u", "+%Y-%m-%d %H:%M UTC"]).output();
    output.map_or("unknown date".into(), |o| String::from_utf8_lossy(&o.stdout).trim().to_string())
}

/// True when criterion measures (`cargo bench`), false in its test or list modes
/// (`cargo test --benches`, `-- --list`), where the summary is skipped.
pub fn measuring() -> bool {
    let args: Vec<String> = std::env::args().collect();
    let has = |flag: &str| args.iter().any(|a| a == flag);
    has("--bench") && !has("--test") && !has("--list")
}

/// Writes the Markdown `table` to summary `file` (see [`summary_path`]) and says where, or
/// why it could not.
pub fn write_summary(file: &str, table: &str) {
    let path = summary_path(file);
    let written = path.parent().map_or(Ok(()), std::fs::create_dir_all).and_then(|_| std::fs::write(&path, table));
    match written {
        Ok(()) => println!("Summary written to {}", path.display()),
        Err(e) => eprintln!("cannot write {}: {e}", path.display()),
    }
}

/// Runs criterion's groups: `groups` once for each of `items`, with criterion configured from
/// the command line, then criterion's final summary.
pub fn criterion_groups<T>(items: &[T], mut groups: impl FnMut(&mut criterion::Criterion, &T)) {
    let mut criterion = criterion::Criterion::default().configure_from_args();
    for item in items {
        groups(&mut criterion, item);
    }
    criterion.final_summary();
}

/// True when two outcomes agree: both miss, or both hit at distances within
/// [`T_AGREEMENT_RELATIVE`] (occlusion hits are both `-inf`).
pub fn agree(a: Option<f32>, b: Option<f32>) -> bool {
    match (a, b) {
        (None, None) => true,
        (Some(a), Some(b)) => a == b || (a - b).abs() <= T_AGREEMENT_RELATIVE * a.abs().max(b.abs()),
        _ => false,
    }
}

/// Fraction of rays on which `a` and `b` agree (1 for no rays).
pub fn agreement(a: &[Option<f32>], b: &[Option<f32>]) -> f64 {
    let agreeing = a.iter().zip(b).filter(|&(&a, &b)| agree(a, b)).count();
    if a.is_empty() { 1.0 } else { agreeing as f64 / a.len() as f64 }
}

/// Seconds of `work` on the on-CPU clock (`kdrt_support::clock::timed_on_cpu`: the wall time less the
/// time the thread waited for a CPU; the wall time where the system does not say), with its
/// result.
pub fn on_cpu_seconds<T>(work: impl FnOnce() -> T) -> (T, f64) {
    let (result, wall, on_cpu) = workload::timed_on_cpu(work);
    (result, on_cpu.unwrap_or(wall).as_secs_f64())
}

/// The on-CPU seconds of one timed pass, which returns the hits it found; panics, naming `what`,
/// unless they are the `expected` hits of the untimed check pass, so a pass that went wrong
/// cannot give a figure.
pub fn checked_pass_seconds(what: &str, expected: usize, pass: impl FnOnce() -> usize) -> f64 {
    let (hits, seconds) = on_cpu_seconds(pass);
    assert_eq!(hits, expected, "{what}: a timed pass found other hits than the check pass");
    seconds
}

/// The times of contenders measured side by side: `seconds[contender][round]`.
pub struct Rounds {
    seconds: Vec<Vec<f64>>,
}

/// Runs `contenders` in `rounds` rounds, each running every contender once, the order rotated
/// by one from round to round, so that no contender always runs first or always after the same
/// other one. A contender returns the seconds its timed span took (see [`on_cpu_seconds`]). A
/// ratio is then read within each round, where both contenders met the same machine, and
/// summarised by its median over the rounds.
pub fn alternating(rounds: usize, contenders: &mut [&mut dyn FnMut() -> f64]) -> Rounds {
    assert!(rounds > 0 && !contenders.is_empty(), "at least one round of one contender");
    let n = contenders.len();
    let mut seconds = vec![Vec::with_capacity(rounds); n];
    for round in 0..rounds {
        for k in 0..n {
            let i = (round + k) % n;
            seconds[i].push(contenders[i]());
        }
    }
    Rounds { seconds }
}

impl Rounds {
    /// Contender `i`'s median time, in seconds.
    pub fn median_seconds(&self, i: usize) -> f64 {
        median(self.seconds[i].clone())
    }

    /// Contender `i`'s shortest time, in seconds.
    pub fn best_seconds(&self, i: usize) -> f64 {
        self.seconds[i].iter().copied().fold(f64::INFINITY, f64::min)
    }

    /// Contender `i`'s speed over contender `j`'s in each round, sorted.
    pub fn ratios(&self, i: usize, j: usize) -> Vec<f64> {
        let mut ratios: Vec<f64> = self.seconds[j].iter().zip(&self.seconds[i]).map(|(tj, ti)| tj / ti).collect();
        ratios.sort_by(f64::total_cmp);
        ratios
    }

    /// The median over the rounds of contender `i`'s speed over contender `j`'s.
    pub fn median_ratio(&self, i: usize, j: usize) -> f64 {
        median(self.ratios(i, j))
    }
}
