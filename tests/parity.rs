//! Ray-by-ray parity of kdrt with Embree 3 on the five test scenes, through the C API.
//!
//! For each scene this test loads the mesh, traces the primary rays of its standard view with
//! kdrt's Rust API, derives shadow and diffuse rays from those hits, adds random rays up to at
//! least [`MIN_RAYS_PER_SCENE`], writes mesh and rays to a fresh folder under Cargo's
//! `target/tmp/`, and runs `tests/c/parity.c` (compiled once, linked against `libkdrt.a` and
//! Embree). The C program traces every ray through both `rtc*` and `kdrt*` calls and compares
//! them ray by ray (see its header comment for the rules and the file formats). The test passes
//! when, on every scene, at least [`MIN_AGREEMENT_PERCENT`] of the rays agree and no kdrt hit on a
//! disagreeing ray fails the C program's double-precision check.
//!
//! Each scene is checked at every build quality of [`QUALITIES`] (both engines build at it;
//! kdrt maps each to a builder preset), so every preset's tree is held to Embree's answers; and
//! on [`FORCED_ISA_SCENES`] once per instruction-set path of each library this CPU has (kdrt's
//! leaf tests, Embree's `isa=`), so parity holds whichever path Embree picks on a machine.
//!
//! Needs the system Embree 3 (`-lembree3`) and a C compiler. The folder of a failing scene is
//! kept for inspection (its path is printed); the others are removed.

use std::fs::{self, File};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

mod common;

use common::c_program::{Backend, CProgram, Executable};
use common::isa::{embree_isas, kdrt_isas};
use kdrt::{Hit, Ray, Scene, TriangleMesh};
use kdrt_cli::workload::{self, DIFFUSE_SEED, RANDOM_SEED, RayKind, SCENE_NAMES, View};

/// Every scene is checked on at least this many rays, all kinds together.
const MIN_RAYS_PER_SCENE: usize = 1_000_000;
/// Every scene gets at least this many random rays, however many the other kinds give.
const MIN_RANDOM_RAYS: usize = 100_000;
/// The pass threshold, as in `parity.c`: the percentage of a scene's rays that must agree.
const MIN_AGREEMENT_PERCENT: f64 = 99.99;

/// The C harness, relative to the crate root.
const HARNESS_SOURCE: &str = "tests/c/parity.c";
/// The C standard the harness is written in.
const HARNESS_C_STANDARD: &str = "c11";

/// First bytes of the mesh file (format in `parity.c`).
const MESH_MAGIC: &[u8; 8] = b"KDRTMSH1";
/// First bytes of the rays file (format in `parity.c`).
const RAYS_MAGIC: &[u8; 8] = b"KDRTRAY1";
/// Prefix of the harness's per-kind result lines.
const RESULT_PREFIX: &str = "PARITY";
/// Prefix of the harness's timing lines (build and trace seconds per engine).
const TIMING_PREFIX: &str = "TIMING";
/// The kind name of the harness's per-scene total line.
const TOTAL_KIND: &str = "total";

// ---- rays ------------------------------------------------------------------------------------

/// A scene's mesh and its rays, indexed by `RayKind as usize`.
struct Workload {
    mesh: TriangleMesh,
    rays: [Vec<Ray>; RayKind::ALL.len()],
}

/// Loads scene `name` and makes its four kinds of rays, primary hits from kdrt's Rust API.
fn workload(name: &str) -> Workload {
    let mesh = workload::load_scene(name).unwrap_or_else(|e| panic!("{e}"));
    let view = View::standard(name, &mesh).unwrap_or_else(|| panic!("{name} has no standard view"));
    let primary = workload::primary_rays(&view);
    let hits = trace_with_kdrt(&mesh, &primary);
    let shadow = workload::shadow_rays(&primary, &hits, view.light);
    let diffuse = workload::diffuse_rays(&primary, &hits, DIFFUSE_SEED);
    let traced = primary.len() + shadow.len() + diffuse.len();
    let random_count = MIN_RANDOM_RAYS.max(MIN_RAYS_PER_SCENE.saturating_sub(traced));
    let (min, max) = workload::mesh_bounds(&mesh).expect("a test scene has vertices");
    let random = workload::random_rays(min, max, random_count, RANDOM_SEED);
    Workload { mesh, rays: [primary, shadow, diffuse, random] }
}

/// The closest hit of every ray in `rays`, from kdrt's Rust API.
fn trace_with_kdrt(mesh: &TriangleMesh, rays: &[Ray]) -> Vec<Option<Hit>> {
    let mut scene = Scene::new();
    scene.attach(mesh.clone());
    let committed = scene.commit().unwrap_or_else(|e| panic!("kdrt commit failed: {e}"));
    rays.iter().map(|ray| committed.intersect(ray)).collect()
}

// ---- files -----------------------------------------------------------------------------------

/// Writes little-endian 4-byte words.
fn put_words(out: &mut impl Write, words: impl IntoIterator<Item = [u8; 4]>) -> io::Result<()> {
    words.into_iter().try_for_each(|word| out.write_all(&word))
}

/// A length as the files' `u32` count.
fn count(n: usize) -> [u8; 4] {
    u32::try_from(n).expect("counts fit in u32").to_le_bytes()
}

/// Writes `mesh` in the harness's mesh format.
fn write_mesh(path: &Path, mesh: &TriangleMesh) -> io::Result<()> {
    let mut out = BufWriter::new(File::create(path)?);
    out.write_all(MESH_MAGIC)?;
    put_words(&mut out, [count(mesh.positions.len()), count(mesh.triangle_count())])?;
    put_words(&mut out, mesh.positions.iter().flatten().map(|x| x.to_le_bytes()))?;
    put_words(&mut out, mesh.indices.iter().flatten().map(|i| i.to_le_bytes()))?;
    out.flush()
}

/// One ray as the harness's 9-word record: origin, tnear, direction, tfar, mask.
fn ray_words(ray: &Ray) -> [[u8; 4]; 9] {
    let (o, d) = (ray.origin, ray.direction);
    let floats = [o.x, o.y, o.z, ray.tnear, d.x, d.y, d.z, ray.tfar];
    let mut words = [ray.mask.to_le_bytes(); 9];
    for (word, x) in words.iter_mut().zip(floats) {
        *word = x.to_le_bytes();
    }
    words
}

/// Writes the rays of every kind, in `RayKind` order, in the harness's rays format.
fn write_rays(path: &Path, rays: &[Vec<Ray>]) -> io::Result<()> {
    let mut out = BufWriter::new(File::create(path)?);
    out.write_all(RAYS_MAGIC)?;
    put_words(&mut out, rays.iter().map(|kind| count(kind.len())))?;
    put_words(&mut out, rays.iter().flatten().flat_map(ray_words))?;
    out.flush()
}

/// A new, empty folder for this run under Cargo's `target/tmp/`.
fn fresh_dir(label: &str) -> PathBuf {
    kdrt_support::dirs::fresh_dir_in(Path::new(env!("CARGO_TARGET_TMPDIR")), &format!("parity-{label}"))
}

// ---- the C harness ---------------------------------------------------------------------------

/// One `PARITY` line of the harness: the counters of one scene and ray kind.
#[derive(Debug)]
struct Row {
    scene: String,
    kind: String,
    rays: u64,
    agree: u64,
    disagree: u64,
    kdrt_only: u64,
    embree_only: u64,
    t_diff: u64,
    false_kdrt: u64,
    unchecked: u64,
    checker_rejects_embree: u64,
}

impl Row {
    /// Parses `PARITY scene kind n1 .. n9`; `None` for any other line.
    fn parse(line: &str) -> Option<Row> {
        let mut fields = line.split_whitespace();
        if fields.next()? != RESULT_PREFIX {
            return None;
        }
        let (scene, kind) = (fields.next()?.to_owned(), fields.next()?.to_owned());
        let n: Vec<u64> = fields.map(|f| f.parse().ok()).collect::<Option<_>>()?;
        let [rays, agree, disagree, kdrt_only, embree_only, t_diff, false_kdrt, unchecked, rejects] = n[..] else {
            return None;
        };
        Some(Row {
            scene,
            kind,
            rays,
            agree,
            disagree,
            kdrt_only,
            embree_only,
            t_diff,
            false_kdrt,
            unchecked,
            checker_rejects_embree: rejects,
        })
    }

    fn agreement_percent(&self) -> f64 {
        if self.rays == 0 { 100.0 } else { 100.0 * self.agree as f64 / self.rays as f64 }
    }

    /// The test's own verdict on a total line (the harness's exit status says the same).
    fn passes(&self) -> bool {
        self.agreement_percent() >= MIN_AGREEMENT_PERCENT && self.false_kdrt == 0 && self.unchecked == 0
    }
}

/// What the harness said about one scene.
struct Report {
    rows: Vec<Row>,
    harness_passed: bool,
    output: String,
}

/// The build qualities checked (the harness's fourth argument; kdrt maps each to a builder
/// preset) and the scenes each is checked on: MEDIUM, the default, on all; LOW and HIGH on all
/// but the dragon, to keep the run short.
const QUALITIES: [(&str, &[&str]); 3] = [
    ("medium", &SCENE_NAMES),
    ("low", &["cornell_box", "bunny", "sponza", "sibenik"]),
    ("high", &["cornell_box", "bunny", "sponza", "sibenik"]),
];

/// The scenes on which each instruction-set path, forced through a device configuration
/// (`isa=NAME`; the runs above use each library's default), is checked at medium quality. A
/// path the CPU lacks is skipped with a note.
const FORCED_ISA_SCENES: [&str; 2] = ["cornell_box", "sponza"];

/// The two devices' configuration strings of one run (empty: the library's default).
#[derive(Clone, Copy, Default)]
struct Configs<'a> {
    kdrt: &'a str,
    embree: &'a str,
}

impl Configs<'_> {
    /// How the run is labelled: `kdrt:isa=avx2`, `embree:isa=avx`, or nothing for the defaults.
    fn label(&self) -> String {
        let part = |engine: &str, config: &str| (!config.is_empty()).then(|| format!("{engine}:{config}"));
        [part("kdrt", self.kdrt), part("embree", self.embree)].into_iter().flatten().collect::<Vec<_>>().join(",")
    }
}

/// Writes the workload of `name` to a fresh folder and runs the harness on it at `quality`
/// with the devices of `configs`, labelling its output `name/quality[/configs]`. The folder is
/// removed when the scene passes.
fn run_scene(harness: &Executable, name: &str, quality: &str, configs: Configs) -> Report {
    let workload = workload(name);
    let forced = configs.label();
    let label = if forced.is_empty() { format!("{name}/{quality}") } else { format!("{name}/{quality}/{forced}") };
    let dir = fresh_dir(&label.replace(['/', ':', ','], "-"));
    let (mesh_path, rays_path) = (dir.join("mesh.bin"), dir.join("rays.bin"));
    write_mesh(&mesh_path, &workload.mesh).unwrap_or_else(|e| panic!("{}: {e}", mesh_path.display()));
    write_rays(&rays_path, &workload.rays).unwrap_or_else(|e| panic!("{}: {e}", rays_path.display()));
    let output = harness.run_with_args(&[
        std::ffi::OsStr::new(&label),
        mesh_path.as_os_str(),
        rays_path.as_os_str(),
        quality.as_ref(),
        configs.kdrt.as_ref(),
        configs.embree.as_ref(),
    ]);
    let (stdout, stderr) = (output.stdout, output.stderr);
    let rows: Vec<Row> = stdout.lines().filter_map(Row::parse).collect();
    let harness_passed = output.status.success();
    if harness_passed {
        fs::remove_dir_all(&dir).ok();
    } else {
        eprintln!("{label}: harness exited with {}; inputs kept in {}", output.status, dir.display());
    }
    Report { rows, harness_passed, output: format!("{stdout}{stderr}") }
}

/// Prints every row as one table.
fn print_table(rows: &[&Row]) {
    println!(
        "{:<20} {:<8} {:>9} {:>9} {:>8} {:>9} {:>11} {:>7} {:>10} {:>9} {:>9} {:>9}",
        "scene",
        "kind",
        "rays",
        "agree",
        "disagree",
        "kdrt-only",
        "embree-only",
        "t-diff",
        "false-kdrt",
        "unchecked",
        "agree-%",
        "chk-rej-e"
    );
    for r in rows {
        println!(
            "{:<20} {:<8} {:>9} {:>9} {:>8} {:>9} {:>11} {:>7} {:>10} {:>9} {:>9.4} {:>9}",
            r.scene,
            r.kind,
            r.rays,
            r.agree,
            r.disagree,
            r.kdrt_only,
            r.embree_only,
            r.t_diff,
            r.false_kdrt,
            r.unchecked,
            r.agreement_percent(),
            r.checker_rejects_embree
        );
    }
}

#[test]
fn kdrt_agrees_with_embree_ray_by_ray_on_every_scene() {
    let harness =
        CProgram::new(HARNESS_SOURCE, Backend::KdrtAndEmbree).c_standard(HARNESS_C_STANDARD).optimised().build();
    let by_quality = QUALITIES
        .iter()
        .flat_map(|&(quality, scenes)| scenes.iter().map(move |&name| (name, quality, Configs::default())));
    let (kdrt_runs, embree_runs) = (kdrt_isas(), embree_isas());
    let forced = kdrt_runs
        .iter()
        .map(|run| Configs { kdrt: &run.config, embree: "" })
        .chain(embree_runs.iter().map(|run| Configs { kdrt: "", embree: &run.config }));
    let by_isa = forced.flat_map(|configs| FORCED_ISA_SCENES.iter().map(move |&name| (name, "medium", configs)));
    let reports: Vec<(String, Report)> = by_quality
        .chain(by_isa)
        .map(|(name, quality, configs)| {
            (format!("{name}/{quality} {}", configs.label()), run_scene(&harness, name, quality, configs))
        })
        .collect();
    harness.remove();

    print_table(&reports.iter().flat_map(|(_, report)| &report.rows).collect::<Vec<_>>());
    println!("{TIMING_PREFIX} scene engine build-s primary-s shadow-s diffuse-s random-s");
    for (_, report) in &reports {
        report.output.lines().filter(|l| l.starts_with(TIMING_PREFIX)).for_each(|l| println!("{l}"));
    }
    let mut failures = Vec::new();
    for (name, report) in &reports {
        let total = report.rows.iter().find(|r| r.kind == TOTAL_KIND);
        match total {
            Some(total) if total.rays >= MIN_RAYS_PER_SCENE as u64 && total.passes() && report.harness_passed => {}
            _ => failures.push(format!("{name}:\n{}", report.output)),
        }
    }
    assert!(failures.is_empty(), "parity failed on {} scene(s):\n{}", failures.len(), failures.join("\n"));
}
