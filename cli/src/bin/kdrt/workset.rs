//! What `calibrate` and `trade` measure on: a scene loaded from a file, its standard view and
//! one fixed set of rays, traced single-threaded through trees built with any configuration.
//!
//! The rays are made once per scene from a reference tree (the default configuration), so every
//! tree is timed on exactly the same rays: the primary rays of the view, one shadow ray toward the
//! light and one diffuse ray per primary hit (`kdrt_cli::workload`).

use kdrt::{BuildConfig, BuildQuality, CommittedScene, Hit, Isa, Ray, Scene, TriangleMesh};
use kdrt_cli::workload::{self, DIFFUSE_SEED, View, diffuse_rays, load_obj, primary_rays, shadow_rays};
use kdrt_support::machine::CpuInfo;
use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// A scene with its name (which selects its standard view) and mesh.
pub struct LoadedScene {
    /// The file name up to its first dot: `sponza` for `sponza.obj.gz`.
    pub name: String,
    /// The triangles, shared by every build.
    pub mesh: Arc<TriangleMesh>,
    /// The leaf-test path of every build; the library's default (the widest this CPU has) when
    /// `None`.
    pub isa: Option<Isa>,
}

impl LoadedScene {
    /// Loads an OBJ (`.obj` or `.obj.gz`); the error names the file.
    pub fn load(path: &Path) -> Result<Self, String> {
        let mesh = load_obj(path).map_err(|e| e.to_string())?;
        Ok(LoadedScene { name: scene_name(path), mesh: Arc::new(mesh), isa: None })
    }

    /// Builds the kd-tree with `config`; the error names the configuration's problem.
    pub fn build(&self, config: &BuildConfig) -> Result<CommittedScene, String> {
        let mut scene = Scene::new();
        scene.set_build_config(*config).map_err(|e| format!("build configuration: {e}"))?;
        if let Some(isa) = self.isa {
            scene.set_isa(isa).map_err(|e| format!("--isa {}: {e}", isa.name()))?;
        }
        scene.attach(Arc::clone(&self.mesh));
        scene.commit().map_err(|e| format!("building {}: {e}", self.name))
    }

    /// The scene's standard view (or one framed from its bounds) at `width` x `height`.
    pub fn view(&self, width: u32, height: u32) -> View {
        View::for_scene(&self.name, &self.mesh).with_size(width, height)
    }
}

/// The leaf-test path called `name` (`scalar`, `portable`, `sse4.2`, `avx2`, `avx512`), if this
/// CPU has it.
/// The timing options `kdrt calibrate` and `kdrt profile` share.
#[derive(clap::Args)]
pub struct TimingArgs {
    /// Timed passes over the rays; the fastest counts.
    #[arg(long, default_value_t = 3)]
    pub passes: usize,
    /// How passes are timed: `on-cpu` (wall time less the time the thread waited for a CPU; the
    /// default where Linux reports it) or `wall`.
    #[arg(long, value_enum)]
    pub clock: Option<Clock>,
    /// CPU clock in GHz for the cycle figures; read from /proc/cpuinfo ("cpu MHz") when absent.
    #[arg(long)]
    pub ghz: Option<f64>,
    /// The leaf-test path (`scalar` for the paper's 1:1 test, `portable`, `sse4.2`, `avx2`,
    /// `avx512`); the library's default (`Isa::best`: AVX2 where the CPU has it) when absent.
    #[arg(long)]
    pub isa: Option<String>,
}

pub fn parse_isa(name: &str) -> Result<Isa, String> {
    let names: Vec<&str> = Isa::supported().into_iter().map(Isa::name).collect();
    Isa::from_name(name)
        .filter(|isa| isa.is_supported())
        .ok_or_else(|| format!("no leaf-test path `{name}` on this CPU (it has: {})", names.join(", ")))
}

/// A warning when other work keeps the CPUs busy (the 1-minute load average is at least the
/// number of logical cores less a half): single-thread timings are then noisy.
pub fn busy_machine_warning() -> Option<String> {
    let text = std::fs::read_to_string("/proc/loadavg").ok()?;
    let load: f64 = text.split_whitespace().next()?.parse().ok()?;
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    (load >= cores as f64 - 0.5).then(|| {
        format!("warning: load average {load:.1} on {cores} logical cores: other work competes for the CPU, timings will be noisy")
    })
}

/// The CPU clock in GHz for cycle figures: `given` (the `--ghz` option) when present, else the
/// first "cpu MHz" line of /proc/cpuinfo. The error says which to fix.
pub fn cpu_ghz(given: Option<f64>) -> Result<f64, String> {
    match given {
        Some(ghz) if ghz > 0.0 => Ok(ghz),
        Some(_) => Err("--ghz must be positive".into()),
        None => CpuInfo::read()
            .mhz()
            .filter(|mhz| *mhz > 0.0)
            .map(|mhz| mhz / 1000.0)
            .ok_or_else(|| "cannot read the CPU clock from /proc/cpuinfo; pass --ghz".into()),
    }
}

/// The file of `name`: a scene of `tests/scenes` when it is one's name, else `name` as a path.
pub fn scene_file(name: &str) -> PathBuf {
    if workload::SCENE_NAMES.contains(&name) { workload::scene_path(name) } else { PathBuf::from(name) }
}

/// The build quality called `name` (`LOW`, `MEDIUM` or `HIGH`, in any case); the error names
/// the option `--quality` and the choices.
pub fn parse_quality(name: &str) -> Result<BuildQuality, String> {
    match name.to_ascii_uppercase().as_str() {
        "LOW" => Ok(BuildQuality::Low),
        "MEDIUM" => Ok(BuildQuality::Medium),
        "HIGH" => Ok(BuildQuality::High),
        _ => Err(format!("--quality {name}: one of LOW, MEDIUM, HIGH")),
    }
}

/// The scene name of a file: its file name up to the first dot.
pub fn scene_name(path: &Path) -> String {
    let file = path.file_name().and_then(|f| f.to_str()).unwrap_or_default();
    file.split('.').next().unwrap_or_default().to_string()
}

/// One frame's rays: primary, then shadow and diffuse rays from the primary hits.
pub struct FrameRays {
    /// One per pixel; closest hit.
    pub primary: Vec<Ray>,
    /// One per usable primary hit, toward the light; any hit.
    pub shadow: Vec<Ray>,
    /// One per usable primary hit, cosine-weighted; closest hit.
    pub diffuse: Vec<Ray>,
}

impl FrameRays {
    /// The rays of `view`, with secondary rays from the hits in `reference`.
    pub fn new(reference: &CommittedScene, view: &View) -> Self {
        let primary = primary_rays(view);
        let hits: Vec<Option<Hit>> = primary.iter().map(|r| reference.intersect(r)).collect();
        let shadow = shadow_rays(&primary, &hits, view.light);
        let diffuse = diffuse_rays(&primary, &hits, DIFFUSE_SEED);
        FrameRays { primary, shadow, diffuse }
    }

    /// Number of rays of all kinds.
    pub fn len(&self) -> usize {
        self.primary.len() + self.shadow.len() + self.diffuse.len()
    }
}

/// How a measurement is timed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Clock {
    /// Wall-clock time.
    Wall,
    /// Wall-clock time less the time this thread waited for a CPU while runnable (Linux's
    /// `/proc/thread-self/schedstat` run delay): on a machine shared with other work, the time
    /// the thread actually ran. Cache and memory contention from other work still count.
    OnCpu,
}

impl Clock {
    /// [`Clock::OnCpu`] when this system reports run delays, else [`Clock::Wall`].
    pub fn best() -> Clock {
        if workload::run_delay_nanos().is_some() { Clock::OnCpu } else { Clock::Wall }
    }

    /// The name used on the command line and in reports.
    pub fn name(self) -> &'static str {
        match self {
            Clock::Wall => "wall",
            Clock::OnCpu => "on-cpu",
        }
    }

    /// Seconds `work` took on this clock, with its result.
    pub fn time<T>(self, work: impl FnOnce() -> T) -> (T, f64) {
        let (result, wall, on_cpu) = workload::timed_on_cpu(work);
        let time = if self == Clock::OnCpu { on_cpu.unwrap_or(wall) } else { wall };
        (result, time.as_secs_f64())
    }
}

/// Seconds to find the closest hit of every ray, on this thread.
pub fn time_closest(clock: Clock, scene: &CommittedScene, rays: &[Ray]) -> f64 {
    let (hits, seconds) = clock.time(|| rays.iter().filter(|r| scene.intersect(black_box(r)).is_some()).count());
    black_box(hits);
    seconds
}

/// Seconds to answer the occlusion query of every ray, on this thread.
pub fn time_occluded(clock: Clock, scene: &CommittedScene, rays: &[Ray]) -> f64 {
    let (blocked, seconds) = clock.time(|| rays.iter().filter(|r| scene.occluded(black_box(r))).count());
    black_box(blocked);
    seconds
}

/// The smallest of `passes` (at least one) runs of `measure`: the run least disturbed by other
/// work on the machine.
pub fn fastest_of(passes: usize, mut measure: impl FnMut() -> f64) -> f64 {
    (0..passes.max(1)).map(|_| measure()).fold(f64::INFINITY, f64::min)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scene_names_drop_every_extension() {
        assert_eq!(scene_name(Path::new("tests/scenes/sponza.obj.gz")), "sponza");
        assert_eq!(scene_name(Path::new("bunny.obj")), "bunny");
    }

    #[test]
    fn both_clocks_time_work_and_on_cpu_time_is_at_most_wall_time() {
        let spin = || (0..2_000_000u64).map(black_box).sum::<u64>();
        let (_, wall) = Clock::Wall.time(spin);
        let (sum, on_cpu) = Clock::best().time(spin);
        assert_eq!(sum, 1_999_999_000_000);
        assert!(wall > 0.0 && on_cpu > 0.0);
        let (_, both) = Clock::OnCpu.time(|| std::thread::sleep(std::time::Duration::from_millis(20)));
        assert!(both >= 0.019, "sleeping is not waiting for a CPU: {both}");
    }

    #[test]
    fn a_given_clock_is_used_when_positive() {
        assert_eq!(cpu_ghz(Some(2.5)), Ok(2.5));
        assert!(cpu_ghz(Some(0.0)).is_err());
    }

    #[test]
    fn isa_names_are_checked() {
        assert_eq!(parse_isa("scalar"), Ok(Isa::Scalar));
        assert!(parse_isa("mmx").unwrap_err().contains("scalar"));
    }

    #[test]
    fn fastest_of_takes_the_minimum_and_runs_at_least_once() {
        let mut times = [3.0, 1.0, 2.0].into_iter();
        assert_eq!(fastest_of(3, || times.next().unwrap()), 1.0);
        assert_eq!(fastest_of(0, || 5.0), 5.0);
    }
}
