//! Tx measured directly: the cost of one ray against one packed group of triangles
//! (`kdrt::simd::intersect_group`, the reference paper's 1:4 test of section 4 and its 8- and
//! 16-wide variants) on every leaf-test path this CPU has, and of the scalar reference
//! (`kdrt::geometry::Triangle::intersect_sheared`), in ns and CPU cycles per triangle
//! and per group. The paper: "Vectorized test takes 21 clock ticks/triangle if no intersection happens
//! and 46 in worst case (intersection), while scalar code takes typically 160-120" (Pentium 4).
//!
//! One sweep tests one ray (closest hit, `tfar` infinite) against [`TRIANGLES`] triangles, as
//! `TRIANGLES / W` groups of `W`, all in the L1 cache: the figures are the arithmetic of the test
//! and its loads from L1, without the cache misses of a real traversal. Three cases:
//! - `miss`: the ray passes beside every triangle, so every lane fails the inside test and the
//!   group returns before the division (the common miss in a traversal; a triangle behind the
//!   ray or past `tfar` passes the inside test and pays the division as a hit does);
//! - `hit-one`: one lane of each group is hit (a different lane in successive groups), the rest
//!   missed: the division and the selection of the hit lane, for the group;
//! - `hit-all`: every lane is hit, the paper's worst case: the division and the search for the
//!   closest of `W` lanes.
//!
//! The x86 paths are called through functions compiled with their instruction set enabled, as
//! the library's own entry points are, so the lane operations inline (without that each
//! intrinsic would be a call). Criterion's groups are `leaf/<case>` with benchmarks per path and
//! throughput in triangles; a summary table follows, each figure the fastest of [`BATCHES`]
//! batches, written to `target/criterion/kdrt-leaf.md`. The CPU clock is read from
//! /proc/cpuinfo ("cpu MHz") unless `KDRT_BENCH_GHZ` gives it.
//!
//! Run with `cargo bench --bench leaf`.

#![deny(unsafe_op_in_unsafe_fn)]
#![deny(clippy::undocumented_unsafe_blocks)]

mod setup;

use criterion::{Criterion, Throughput};
use glam::Vec3;
use kdrt::Ray;
use kdrt::geometry::LeafTriangle;
use kdrt::geometry::{ShearedRay, Triangle};
#[cfg(target_arch = "x86_64")]
use kdrt::simd::{Avx2, Avx512, Sse42};
use kdrt::simd::{Group, Isa, Lanes, Portable, intersect_group};
use kdrt_support::machine::CpuInfo;
use std::fmt::Write as _;
use std::hint::black_box;
use std::time::{Duration, Instant};

/// Triangles per sweep: a multiple of every width, and at 60 bytes a triangle (15 KB) well inside
/// the L1 data cache.
const TRIANGLES: usize = 256;
/// Timed batches per path and case in the summary; the fastest counts (the least disturbed by
/// other work on the machine).
const BATCHES: usize = 1000;
/// Wall time one summary batch aims at: short enough that most batches run undisturbed.
const BATCH_TARGET: Duration = Duration::from_micros(50);
/// Sweeps timed to size the batches.
const SIZING_SWEEPS: u32 = 1000;
/// Distance along the ray between successive triangles' planes.
const PLANE_STEP: f32 = 1e-3;
/// How far beside the ray a missed triangle lies, in triangle sizes.
const MISS_OFFSET: f32 = 3.0;
/// The paper's vectorised 1:4 test, cycles per triangle without a hit.
const PAPER_MISS_CYCLES: &str = "21";
/// The paper's vectorised 1:4 test, cycles per triangle with a hit (its worst case).
const PAPER_HIT_CYCLES: &str = "46";
/// The paper's scalar test, cycles per triangle.
const PAPER_SCALAR_CYCLES: &str = "120-160";
/// Environment variable giving the CPU clock in GHz.
const GHZ_VARIABLE: &str = "KDRT_BENCH_GHZ";
/// The summary file, under the target directory.
const SUMMARY_FILE: &str = "criterion/kdrt-leaf.md";
/// Nanoseconds per second.
const NS: f64 = 1e9;

/// Which triangles of a sweep the ray hits.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Case {
    Miss,
    HitOne,
    HitAll,
}

impl Case {
    const ALL: [Case; 3] = [Case::Miss, Case::HitOne, Case::HitAll];

    fn name(self) -> &'static str {
        match self {
            Case::Miss => "miss",
            Case::HitOne => "hit-one",
            Case::HitAll => "hit-all",
        }
    }

    /// True when triangle `index` of a sweep of groups of `width` is hit.
    fn hits(self, index: usize, width: usize) -> bool {
        match self {
            Case::Miss => false,
            Case::HitOne => index % width == (index / width) % width,
            Case::HitAll => true,
        }
    }

    /// The paper's cycles per triangle for this case on a path of `width`.
    fn paper(self, width: usize) -> &'static str {
        match (width, self) {
            (1, _) => PAPER_SCALAR_CYCLES,
            (_, Case::Miss) => PAPER_MISS_CYCLES,
            (_, Case::HitOne | Case::HitAll) => PAPER_HIT_CYCLES,
        }
    }
}

/// The ray of every sweep: from below the triangles' planes straight through them.
fn sweep_ray() -> Ray {
    Ray::new(Vec3::new(0.1, 0.05, -1.0), Vec3::Z)
}

/// Triangle `index` of a sweep: in the plane `z = index * PLANE_STEP`, around the ray when hit,
/// beside it (alternately in x and y, so different edge tests fail) when missed; sizes vary.
fn triangle(index: usize, hit: bool) -> LeafTriangle {
    let size = 1.0 + (index % 7) as f32 * 0.125;
    let beside = match (hit, index % 2) {
        (true, _) => Vec3::ZERO,
        (false, 0) => Vec3::new(MISS_OFFSET * size, 0.0, 0.0),
        (false, _) => Vec3::new(0.0, -MISS_OFFSET * size, 0.0),
    };
    let centre = Vec3::new(0.0, 0.0, index as f32 * PLANE_STEP) + beside;
    let triangle = Triangle::new(
        centre + Vec3::new(-size, -size, 0.0),
        centre + Vec3::new(size, -size, 0.0),
        centre + Vec3::new(0.0, size, 0.0),
    );
    LeafTriangle { triangle, geom_id: 0, prim_id: index as u32, mask: u32::MAX }
}

/// The triangles of one sweep for `case` on a path of `width`.
fn triangles(case: Case, width: usize) -> Vec<LeafTriangle> {
    (0..TRIANGLES).map(|i| triangle(i, case.hits(i, width))).collect()
}

/// Groups of the hit rays one sweep must report: a check that the set-up is what it says.
fn expected_hits(case: Case, width: usize) -> usize {
    match case {
        Case::Miss => 0,
        Case::HitOne | Case::HitAll => TRIANGLES / width,
    }
}

/// The scalar reference over every triangle, one test at a time as the scalar leaf loop runs
/// them, the ray prepared once as a leaf does; the number hit. Each triangle passes through
/// `black_box`: without it LLVM vectorises the sweep across triangles (four at a time, one
/// `divps`), which no leaf of a traversal does.
fn sweep_scalar(triangles: &[Triangle], ray: &Ray) -> usize {
    let prepared = ShearedRay::new(ray);
    let test = |t: &Triangle| t.intersect_sheared(&prepared, ray.tfar).is_some();
    triangles.iter().filter(|t| test(black_box(t))).count()
}

/// The 1:W test over every group, the ray splatted once as a leaf does; the number of groups hit.
#[inline(always)]
fn sweep_groups<L: Lanes<W>, const W: usize>(l: L, groups: &[Group<W>], ray: &Ray) -> usize {
    let lanes = ShearedRay::new(ray);
    let mut hit = 0;
    for g in groups {
        hit += usize::from(intersect_group::<L, W, false>(l, g, &lanes, ray.tfar).is_some());
    }
    hit
}

/// [`sweep_groups`] compiled for SSE4.2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "sse4.2")]
fn sweep_sse42(l: Sse42, groups: &[Group<4>], ray: &Ray) -> usize {
    sweep_groups(l, groups, ray)
}

/// [`sweep_groups`] compiled for AVX2 (no FMA, as the library's entry point).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn sweep_avx2(l: Avx2, groups: &[Group<8>], ray: &Ray) -> usize {
    sweep_groups(l, groups, ray)
}

/// [`sweep_groups`] compiled for AVX-512F.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn sweep_avx512(l: Avx512, groups: &[Group<16>], ray: &Ray) -> usize {
    sweep_groups(l, groups, ray)
}

/// The groups of `W` of `triangles`, in order.
fn pack<const W: usize>(triangles: &[LeafTriangle]) -> Vec<Group<W>> {
    triangles.chunks(W).map(Group::pack).collect()
}

/// Panics: `isa` was reported supported but its token cannot be made.
fn unsupported<T>(isa: Isa) -> T {
    panic!("{} was reported supported", isa.name())
}

/// A sweep of one ray over one case's triangles on one path.
type Sweep = Box<dyn Fn(&Ray) -> usize>;

/// The sweep of `case` on `isa` (which this CPU supports), or `None` for `hit-one` on the
/// scalar path, where it is `hit-all`.
fn sweep(isa: Isa, case: Case) -> Option<Sweep> {
    let width = isa.width();
    if width == 1 && case == Case::HitOne {
        return None;
    }
    let tris = triangles(case, width);
    let sweep: Sweep = match isa {
        Isa::Scalar => {
            let prepared: Vec<Triangle> = tris.iter().map(|t| t.triangle).collect();
            Box::new(move |ray| sweep_scalar(&prepared, ray))
        }
        Isa::Portable => {
            let groups = pack::<4>(&tris);
            Box::new(move |ray| sweep_groups(Portable, &groups, ray))
        }
        #[cfg(target_arch = "x86_64")]
        Isa::Sse42 => {
            let (token, groups) = (Sse42::detect().unwrap_or_else(|| unsupported(isa)), pack::<4>(&tris));
            // SAFETY: `token` comes from `Sse42::detect`, so the CPU has SSE4.2.
            Box::new(move |ray| unsafe { sweep_sse42(token, &groups, ray) })
        }
        #[cfg(target_arch = "x86_64")]
        Isa::Avx2 => {
            let (token, groups) = (Avx2::detect().unwrap_or_else(|| unsupported(isa)), pack::<8>(&tris));
            // SAFETY: `token` comes from `Avx2::detect`, so the CPU has AVX2.
            Box::new(move |ray| unsafe { sweep_avx2(token, &groups, ray) })
        }
        #[cfg(target_arch = "x86_64")]
        Isa::Avx512 => {
            let (token, groups) = (Avx512::detect().unwrap_or_else(|| unsupported(isa)), pack::<16>(&tris));
            // SAFETY: `token` comes from `Avx512::detect`, so the CPU has AVX-512F.
            Box::new(move |ray| unsafe { sweep_avx512(token, &groups, ray) })
        }
        #[cfg(not(target_arch = "x86_64"))]
        Isa::Sse42 | Isa::Avx2 | Isa::Avx512 => unsupported(isa),
    };
    let found = sweep(&sweep_ray());
    assert_eq!(
        found,
        expected_hits(case, width),
        "{} {}: the set-up is not what the case says",
        isa.name(),
        case.name()
    );
    Some(sweep)
}

/// Seconds of one sweep: the fastest of [`BATCHES`] batches sized to [`BATCH_TARGET`].
fn seconds_per_sweep(sweep: &Sweep) -> f64 {
    let ray = sweep_ray();
    let start = Instant::now();
    for _ in 0..SIZING_SWEEPS {
        black_box(sweep(black_box(&ray)));
    }
    let estimate = start.elapsed().as_secs_f64() / f64::from(SIZING_SWEEPS);
    let per_batch = (BATCH_TARGET.as_secs_f64() / estimate).ceil().max(1.0) as u32;
    let fastest = (0..BATCHES)
        .map(|_| {
            let start = Instant::now();
            for _ in 0..per_batch {
                black_box(sweep(black_box(&ray)));
            }
            start.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min);
    fastest / f64::from(per_batch)
}

/// The CPU clock in GHz: `KDRT_BENCH_GHZ`, else the first "cpu MHz" of /proc/cpuinfo.
fn cpu_ghz() -> Option<f64> {
    if let Some(value) = std::env::var_os(GHZ_VARIABLE) {
        let ghz = value.to_str().and_then(|s| s.parse::<f64>().ok()).filter(|g| *g > 0.0);
        return Some(ghz.unwrap_or_else(|| panic!("{GHZ_VARIABLE}: not a positive number: {value:?}")));
    }
    CpuInfo::read().mhz().map(|mhz| mhz / 1000.0)
}

/// The summary: one row per path and case, per group and per triangle, beside the paper.
fn summary(ghz: Option<f64>) -> String {
    let mut table = String::new();
    let clock =
        ghz.map_or("cycles not shown: no CPU clock (set KDRT_BENCH_GHZ)".into(), |g| format!("cycles at {g:.3} GHz"));
    let _ = writeln!(table, "Machine: {}; {clock}. Command: `cargo bench --bench leaf`.", setup::machine());
    let _ = writeln!(
        table,
        "One ray against {TRIANGLES} triangles in L1, fastest of {BATCHES} batches of about {} µs.\n",
        BATCH_TARGET.as_micros()
    );
    let _ = writeln!(
        table,
        "| path | width | case | ns/group | cycles/group | ns/triangle | cycles/triangle | paper cycles/triangle |"
    );
    let _ = writeln!(table, "|---|---:|---|---:|---:|---:|---:|---:|");
    for isa in Isa::supported() {
        for case in Case::ALL {
            let Some(sweep) = sweep(isa, case) else { continue };
            let per_sweep = seconds_per_sweep(&sweep) * NS;
            let width = isa.width();
            let per_group = per_sweep / (TRIANGLES / width) as f64;
            let per_triangle = per_sweep / TRIANGLES as f64;
            let cycles = |ns: f64| ghz.map_or("n/a".to_string(), |g| format!("{:.1}", ns * g));
            let _ = writeln!(
                table,
                "| {} | {width} | {} | {per_group:.2} | {} | {per_triangle:.2} | {} | {} |",
                isa.name(),
                case.name(),
                cycles(per_group),
                cycles(per_triangle),
                case.paper(width)
            );
        }
    }
    table
}

fn main() {
    let mut criterion = Criterion::default().configure_from_args();
    for case in Case::ALL {
        let mut group = criterion.benchmark_group(format!("leaf/{}", case.name()));
        group.throughput(Throughput::Elements(TRIANGLES as u64));
        for isa in Isa::supported() {
            let Some(sweep) = sweep(isa, case) else { continue };
            let ray = sweep_ray();
            group.bench_function(isa.name(), |b| b.iter(|| sweep(black_box(&ray))));
        }
        group.finish();
    }
    criterion.final_summary();
    let table = summary(cpu_ghz());
    println!("\n{table}");
    let path = setup::summary_path(SUMMARY_FILE);
    if let Some(parent) = path.parent() {
        let _ = std::fs::create_dir_all(parent);
    }
    match std::fs::write(&path, &table) {
        Ok(()) => println!("summary written to {}", path.display()),
        Err(e) => eprintln!("cannot write {}: {e}", path.display()),
    }
}
