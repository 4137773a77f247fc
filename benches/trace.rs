//! Single-threaded tracing throughput of kdrt and Embree 3 on the same rays, in the same run.
//!
//! For each scene (`sponza`, `sibenik`, `bunny`, `dragon`; `KDRT_BENCH_SCENES=sponza,bunny`
//! picks others) the benchmark builds the mesh in each library, outside any timed loop: kdrt
//! through its C API, exactly as a C program would, and Embree through `rtc*` (build quality
//! MEDIUM, no scene flags), each timed as the best of [`BUILD_PASSES`] builds; and kdrt once
//! more through its Rust API, for the primary hits the secondary rays start from and for the
//! summary's Rust API column. It then traces the four ray kinds of `kdrt::workload` (primary,
//! shadow as occlusion queries, diffuse, random) one ray at a time on the calling thread, each
//! copied into a fresh ray(hit) struct.
//!
//! Before any ray is timed, an untimed check pass traces every run with every tracer and
//! panics unless kdrt (C and Rust API) agrees with Embree on at least
//! [`setup::MIN_AGREEMENT`] of the rays, so a broken tracer cannot produce a fast figure; the
//! summary's timed passes must then find exactly as many hits as the check pass did.
//!
//! Then come criterion's groups (`<scene>/<kind>`, benchmarks `kdrt` and `embree`, throughput in
//! rays), and last a summary: the best of [`SUMMARY_PASSES`] full passes of each library on
//! each run, as a Markdown table printed and written to `target/criterion/kdrt-summary.md`.
//!
//! Run with `cargo bench --bench trace`.

#![deny(unsafe_op_in_unsafe_fn)]
#![deny(clippy::undocumented_unsafe_blocks)]

mod embree;
mod packets;
mod setup;

use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, Criterion, SamplingMode, Throughput};
use embree::{EmbreeScene, RTC_INVALID_GEOMETRY_ID};
use kdrt::capi::{
    KDRT_MAX_INSTANCE_LEVEL_COUNT, KDRTBufferType, KDRTDevice, KDRTError, KDRTFormat, KDRTGeometryType, KDRTHit,
    KDRTIntersectContext, KDRTRay, KDRTRayHit, KDRTScene, RawEnum, kdrtAttachGeometry, kdrtCommitGeometry,
    kdrtCommitScene, kdrtGetDeviceError, kdrtIntersect1, kdrtNewDevice, kdrtNewGeometry, kdrtNewScene, kdrtOccluded1,
    kdrtReleaseDevice, kdrtReleaseGeometry, kdrtReleaseScene, kdrtSetSharedGeometryBuffer,
};
use kdrt::workload::{self, DIFFUSE_SEED, RANDOM_SEED, RayKind, View};
use kdrt::{CommittedScene, Hit, Isa, Ray, Scene, TriangleMesh};
use std::fmt::Write as _;
use std::time::{Duration, Instant};

/// Scenes benchmarked when `KDRT_BENCH_SCENES` is not set.
const DEFAULT_SCENES: [&str; 4] = ["sponza", "sibenik", "bunny", "dragon"];
/// Environment variable naming the leaf-test path kdrt uses (`scalar`, `portable`, `sse4.2`,
/// `avx2`, `avx512`; the device config key `isa=`); unset, `Isa::best()`.
const ISA_VARIABLE: &str = "KDRT_BENCH_ISA";
/// Random rays per scene.
const RANDOM_RAY_COUNT: usize = 262_144;
/// Criterion samples per benchmark (its minimum).
const SAMPLE_SIZE: usize = 10;
/// Criterion warm-up per benchmark.
const WARM_UP: Duration = Duration::from_millis(200);
/// Full passes over the rays per criterion sample (flat sampling), as estimated from the check
/// pass: at least 2, or criterion warns that it cannot fit the samples in the time.
const PASSES_PER_SAMPLE: f64 = 2.0;
/// Shortest criterion measurement time.
const MIN_MEASUREMENT: Duration = Duration::from_millis(500);
/// The summary times each library on each run as the best of this many full passes.
const SUMMARY_PASSES: usize = 3;
/// Build times are the best of this many builds: the first build in the process pays for
/// faulting in fresh memory (2 to 4 times as long, measured on sponza).
const BUILD_PASSES: usize = 3;
/// The summary file, under the target directory.
const SUMMARY_FILE: &str = "criterion/kdrt-summary.md";
/// Bytes of one vertex or index triple in the shared buffers.
const ITEM_BYTES: usize = 12;

// ---- tracers -----------------------------------------------------------------------------

/// One ray query in one library. The ray comes in both layouts; each tracer reads its own.
trait Tracer {
    /// The hit distance of the closest hit, or `None` on a miss.
    fn intersect(&self, ray: &Ray, c_ray: &KDRTRay) -> Option<f32>;
    /// True when anything blocks the ray.
    fn occluded(&self, ray: &Ray, c_ray: &KDRTRay) -> bool;
}

/// A fresh ray-hit for `ray`: no hit yet (`geomID` and `instID` invalid), as Embree requires.
fn fresh_rayhit(ray: &KDRTRay) -> KDRTRayHit {
    let hit = KDRTHit {
        geomID: RTC_INVALID_GEOMETRY_ID,
        instID: [RTC_INVALID_GEOMETRY_ID; KDRT_MAX_INSTANCE_LEVEL_COUNT],
        ..KDRTHit::default()
    };
    KDRTRayHit { ray: *ray, hit }
}

/// What Embree's inline `rtcInitIntersectContext` writes: flags 0 (incoherent), no filter,
/// no instance.
fn fresh_context() -> KDRTIntersectContext {
    KDRTIntersectContext {
        flags: RawEnum(0),
        filter: None,
        instID: [RTC_INVALID_GEOMETRY_ID; KDRT_MAX_INSTANCE_LEVEL_COUNT],
    }
}

/// The hit distance a closest-hit query left in `rayhit`, or `None` when it hit nothing.
fn closest_t(rayhit: &KDRTRayHit) -> Option<f32> {
    (rayhit.hit.geomID != RTC_INVALID_GEOMETRY_ID).then_some(rayhit.ray.tfar)
}

/// True when an occlusion query marked `ray` blocked (`tfar = -inf`, Embree's convention).
fn is_blocked(ray: &KDRTRay) -> bool {
    ray.tfar == f32::NEG_INFINITY
}

/// `ray` in the C layout: time 0, every mask bit set, id and flags 0.
fn c_ray(ray: &Ray) -> KDRTRay {
    let (o, d) = (ray.origin, ray.direction);
    KDRTRay {
        org_x: o.x,
        org_y: o.y,
        org_z: o.z,
        tnear: ray.tnear,
        dir_x: d.x,
        dir_y: d.y,
        dir_z: d.z,
        time: 0.0,
        tfar: ray.tfar,
        mask: u32::MAX,
        id: 0,
        flags: 0,
    }
}

/// A committed kdrt scene built through the C API, with its device; released on drop.
struct KdrtScene {
    device: KDRTDevice,
    scene: KDRTScene,
}

impl KdrtScene {
    /// Builds `mesh` as a C program would and returns the scene with the time from
    /// `kdrtNewScene` to the end of `kdrtCommitScene`. Panics if kdrt reports an error.
    fn build(mesh: &TriangleMesh) -> (KdrtScene, Duration) {
        let config = std::ffi::CString::new(format!("isa={}", bench_isa())).expect("no NUL in the name");
        // SAFETY: a NUL-terminated configuration string.
        let device = unsafe { kdrtNewDevice(config.as_ptr()) };
        assert!(!device.is_null(), "kdrtNewDevice failed");
        let start = Instant::now();
        // SAFETY: `device` is live; the shared buffers hold `positions.len()` and
        // `indices.len()` items of 12 bytes and outlive `kdrtCommitGeometry`, which copies
        // them. The geometry reference is given up after attaching (the scene keeps its own).
        let scene = unsafe {
            let scene = kdrtNewScene(device);
            let geometry = kdrtNewGeometry(device, RawEnum(KDRTGeometryType::KDRT_GEOMETRY_TYPE_TRIANGLE as u32));
            let (vertex, index) = (KDRTBufferType::KDRT_BUFFER_TYPE_VERTEX, KDRTBufferType::KDRT_BUFFER_TYPE_INDEX);
            let (float3, uint3) = (KDRTFormat::KDRT_FORMAT_FLOAT3.into(), KDRTFormat::KDRT_FORMAT_UINT3.into());
            let (positions, indices) = (&mesh.positions, &mesh.indices);
            let vertex_ptr = positions.as_ptr().cast();
            kdrtSetSharedGeometryBuffer(
                geometry,
                RawEnum(vertex as u32),
                0,
                float3,
                vertex_ptr,
                0,
                ITEM_BYTES,
                positions.len(),
            );
            let index_ptr = indices.as_ptr().cast();
            kdrtSetSharedGeometryBuffer(
                geometry,
                RawEnum(index as u32),
                0,
                uint3,
                index_ptr,
                0,
                ITEM_BYTES,
                indices.len(),
            );
            kdrtCommitGeometry(geometry);
            kdrtAttachGeometry(scene, geometry);
            kdrtReleaseGeometry(geometry);
            kdrtCommitScene(scene);
            scene
        };
        let elapsed = start.elapsed();
        let built = KdrtScene { device, scene };
        // SAFETY: `device` is live.
        let error = unsafe { kdrtGetDeviceError(built.device) };
        assert_eq!(error, KDRTError::KDRT_ERROR_NONE, "kdrt reported an error building the scene");
        (built, elapsed)
    }
}

impl Drop for KdrtScene {
    fn drop(&mut self) {
        // SAFETY: both handles are live and owned by `self`.
        unsafe {
            kdrtReleaseScene(self.scene);
            kdrtReleaseDevice(self.device);
        }
    }
}

impl Tracer for KdrtScene {
    fn intersect(&self, _: &Ray, c_ray: &KDRTRay) -> Option<f32> {
        let (mut rayhit, mut context) = (fresh_rayhit(c_ray), fresh_context());
        // SAFETY: `self.scene` is live and committed; both pointers come from references.
        unsafe { kdrtIntersect1(self.scene, &mut context, &mut rayhit) };
        closest_t(&rayhit)
    }

    fn occluded(&self, _: &Ray, c_ray: &KDRTRay) -> bool {
        let (mut ray, mut context) = (*c_ray, fresh_context());
        // SAFETY: as in `intersect`.
        unsafe { kdrtOccluded1(self.scene, &mut context, &mut ray) };
        is_blocked(&ray)
    }
}

impl Tracer for EmbreeScene {
    fn intersect(&self, _: &Ray, c_ray: &KDRTRay) -> Option<f32> {
        let mut rayhit = fresh_rayhit(c_ray);
        EmbreeScene::intersect(self, &mut fresh_context(), &mut rayhit);
        closest_t(&rayhit)
    }

    fn occluded(&self, _: &Ray, c_ray: &KDRTRay) -> bool {
        let mut ray = *c_ray;
        EmbreeScene::occluded(self, &mut fresh_context(), &mut ray);
        is_blocked(&ray)
    }
}

/// kdrt's Rust API.
impl Tracer for CommittedScene {
    fn intersect(&self, ray: &Ray, _: &KDRTRay) -> Option<f32> {
        CommittedScene::intersect(self, ray).map(|hit| hit.t)
    }

    fn occluded(&self, ray: &Ray, _: &KDRTRay) -> bool {
        CommittedScene::occluded(self, ray)
    }
}

// ---- runs --------------------------------------------------------------------------------

/// The rays of one scene and ray kind, in both layouts.
struct Rays {
    kind: RayKind,
    /// As kdrt's Rust API takes them.
    core: Vec<Ray>,
    /// The same rays as the C APIs take them.
    c: Vec<KDRTRay>,
}

impl Rays {
    /// `core` and its C twin.
    fn new(kind: RayKind, core: Vec<Ray>) -> Rays {
        let c = core.iter().map(c_ray).collect();
        Rays { kind, core, c }
    }

    /// The number of rays.
    fn len(&self) -> usize {
        self.core.len()
    }
}

/// A figure for each tracer.
#[derive(Clone, Copy)]
struct PerTracer<T> {
    /// kdrt through its C API.
    kdrt: T,
    /// Embree.
    embree: T,
    /// kdrt through its Rust API.
    rust: T,
}

/// The rays of a run with what the untimed check pass found.
struct Run {
    rays: Rays,
    /// Fraction of rays on which kdrt's C API and Embree agree.
    agreement: f64,
    /// Hits found; every timed pass must find as many.
    hits: PerTracer<usize>,
    /// How long the check pass took, to size criterion's measurement time.
    time: PerTracer<Duration>,
}

/// What one query of `tracer` left: the ray's hit distance (`-inf` for a blocked occlusion
/// query, as Embree's `tfar`), or `None` when it hit nothing.
fn trace(tracer: &impl Tracer, occlusion: bool, ray: &Ray, c_ray: &KDRTRay) -> Option<f32> {
    if occlusion { tracer.occluded(ray, c_ray).then_some(f32::NEG_INFINITY) } else { tracer.intersect(ray, c_ray) }
}

/// The outcome of every ray of `rays`, traced one at a time by `tracer`.
fn outcomes<'a>(tracer: &'a impl Tracer, rays: &'a Rays) -> impl Iterator<Item = Option<f32>> + 'a {
    let occlusion = rays.kind.is_occlusion();
    rays.core.iter().zip(&rays.c).map(move |(ray, c_ray)| trace(tracer, occlusion, ray, c_ray))
}

/// One full pass of `tracer` over `rays`: the number of rays that hit.
fn count_hits(tracer: &impl Tracer, rays: &Rays) -> usize {
    outcomes(tracer, rays).filter(Option::is_some).count()
}

/// Runs `f`, returning its result and how long it took.
fn timed<R>(f: impl FnOnce() -> R) -> (R, Duration) {
    let start = Instant::now();
    let result = f();
    (result, start.elapsed())
}

/// The rays of every kind for scene `name`: primaries of its standard view, shadow and
/// diffuse rays from their hits (found with `rust`), and [`RANDOM_RAY_COUNT`] random rays.
fn ray_kinds(name: &str, mesh: &TriangleMesh, rust: &CommittedScene) -> Vec<(RayKind, Vec<Ray>)> {
    let view = View::for_scene(name, mesh);
    let primaries = workload::primary_rays(&view);
    let hits: Vec<Option<Hit>> = primaries.iter().map(|ray| rust.intersect(ray)).collect();
    let (min, max) = workload::mesh_bounds(mesh).expect("a scene has vertices");
    let shadow = workload::shadow_rays(&primaries, &hits, view.light);
    let diffuse = workload::diffuse_rays(&primaries, &hits, DIFFUSE_SEED);
    let random = workload::random_rays(min, max, RANDOM_RAY_COUNT, RANDOM_SEED);
    vec![
        (RayKind::Primary, primaries),
        (RayKind::Shadow, shadow),
        (RayKind::Diffuse, diffuse),
        (RayKind::Random, random),
    ]
}

// ---- scenes ------------------------------------------------------------------------------

/// One scene built in every library, with its runs, checked.
struct SceneBench {
    name: String,
    triangles: usize,
    kdrt: KdrtScene,
    kdrt_build: Duration,
    embree: EmbreeScene,
    embree_build: Duration,
    rust: CommittedScene,
    runs: Vec<Run>,
    /// Pixels across the primary rays' image.
    width: usize,
}

impl SceneBench {
    /// Loads and builds scene `name`, makes its rays and checks every run (panics when a run
    /// disagrees).
    fn prepare(name: &str) -> SceneBench {
        let mesh = workload::load_scene(name).unwrap_or_else(|e| panic!("cannot load scene {name}: {e}"));
        let (kdrt, kdrt_build) = best_build(|| KdrtScene::build(&mesh));
        let (embree, embree_build) = best_build(|| EmbreeScene::build(&mesh));
        let mut scene = Scene::new();
        scene.attach(mesh.clone());
        scene.set_isa(bench_isa()).expect("the CPU supports the path");
        let rust = scene.commit().expect("kdrt builds the scene");
        let ms = |d: Duration| d.as_secs_f64() * 1e3;
        eprintln!(
            "{name}: {} triangles; build kdrt {:.0} ms, Embree {:.0} ms",
            mesh.triangle_count(),
            ms(kdrt_build),
            ms(embree_build)
        );
        let mut bench = SceneBench {
            name: name.to_string(),
            triangles: mesh.triangle_count(),
            kdrt,
            kdrt_build,
            embree,
            embree_build,
            rust,
            runs: Vec::new(),
            width: View::for_scene(name, &mesh).width as usize,
        };
        bench.runs =
            ray_kinds(name, &mesh, &bench.rust).into_iter().map(|(kind, rays)| bench.check(kind, rays)).collect();
        bench
    }

    /// Traces `rays` once with every tracer and panics unless both kdrt APIs agree with Embree
    /// on at least [`setup::MIN_AGREEMENT`] of them.
    fn check(&self, kind: RayKind, rays: Vec<Ray>) -> Run {
        let rays = Rays::new(kind, rays);
        let (kdrt, kdrt_time) = timed(|| outcomes(&self.kdrt, &rays).collect::<Vec<_>>());
        let (embree, embree_time) = timed(|| outcomes(&self.embree, &rays).collect::<Vec<_>>());
        let (rust, rust_time) = timed(|| outcomes(&self.rust, &rays).collect::<Vec<_>>());
        let (c_agreement, rust_agreement) = (setup::agreement(&kdrt, &embree), setup::agreement(&rust, &embree));
        let label = format!("{} {}, {} rays", self.name, kind.name(), rays.len());
        eprintln!("{label}: kdrt agrees with Embree on {:.4}%", 100.0 * c_agreement);
        for (api, fraction) in [("C", c_agreement), ("Rust", rust_agreement)] {
            assert!(
                fraction >= setup::MIN_AGREEMENT,
                "{label}: kdrt's {api} API agrees with Embree on only {:.4}% of the rays (need {}%)",
                100.0 * fraction,
                100.0 * setup::MIN_AGREEMENT
            );
        }
        let hits = |outcomes: &[Option<f32>]| outcomes.iter().filter(|o| o.is_some()).count();
        Run {
            rays,
            agreement: c_agreement,
            hits: PerTracer { kdrt: hits(&kdrt), embree: hits(&embree), rust: hits(&rust) },
            time: PerTracer { kdrt: kdrt_time, embree: embree_time, rust: rust_time },
        }
    }

    /// Criterion's groups for this scene: one per ray kind, benchmarks `kdrt` and `embree`.
    fn bench(&self, criterion: &mut Criterion) {
        for run in &self.runs {
            let mut group = criterion.benchmark_group(format!("{}/{}", self.name, run.rays.kind.name()));
            group.sample_size(SAMPLE_SIZE).warm_up_time(WARM_UP).sampling_mode(SamplingMode::Flat);
            group.throughput(Throughput::Elements(run.rays.len() as u64));
            bench_tracer(&mut group, "kdrt", &self.kdrt, &run.rays, run.time.kdrt);
            bench_tracer(&mut group, "embree", &self.embree, &run.rays, run.time.embree);
            group.finish();
        }
    }

    /// The summary's packet rows for this scene: coherent tiles of its primary rays; panics
    /// unless kdrt's packets find the hits its single rays found.
    fn packet_rows(&self) -> Vec<packets::PacketRow> {
        let primary = self.runs.iter().find(|run| run.rays.kind == RayKind::Primary).expect("primary rays");
        let rows = packets::rows(self.kdrt.scene, &self.embree, &primary.rays.c, self.width);
        for row in &rows {
            let (name, width) = (&self.name, row.width);
            assert_eq!(row.hits.0, primary.hits.kdrt, "{name}: kdrt's packets of {width} found other hits");
        }
        rows
    }

    /// The summary's rows for this scene: each library's best of [`SUMMARY_PASSES`] passes.
    fn summary_rows(&self) -> Vec<Row> {
        let row = |run: &Run| Row {
            kind: run.rays.kind,
            rays: run.rays.len(),
            mrays: PerTracer {
                kdrt: best_mrays(&self.kdrt, &run.rays, run.hits.kdrt),
                embree: best_mrays(&self.embree, &run.rays, run.hits.embree),
                rust: best_mrays(&self.rust, &run.rays, run.hits.rust),
            },
            agreement: run.agreement,
        };
        self.runs.iter().map(row).collect()
    }
}

/// Builds a scene [`BUILD_PASSES`] times with `build`; returns the last scene and the shortest
/// build time.
fn best_build<S>(build: impl Fn() -> (S, Duration)) -> (S, Duration) {
    let (mut scene, mut best) = build();
    for _ in 1..BUILD_PASSES {
        let (again, time) = build();
        (scene, best) = (again, best.min(time));
    }
    (scene, best)
}

/// Benchmark `id` of `group`: full passes of `tracer` over `rays`, whose check pass took
/// `check_time`.
fn bench_tracer(
    group: &mut BenchmarkGroup<WallTime>,
    id: &str,
    tracer: &impl Tracer,
    rays: &Rays,
    check_time: Duration,
) {
    let measurement = check_time.mul_f64(SAMPLE_SIZE as f64 * PASSES_PER_SAMPLE).max(MIN_MEASUREMENT);
    group.measurement_time(measurement);
    group.bench_function(id, |b| b.iter(|| count_hits(tracer, rays)));
}

/// Millions of rays a second of `tracer` on `rays`, from the best of [`SUMMARY_PASSES`] passes;
/// panics unless every pass finds the `expected` number of hits of the check pass.
fn best_mrays(tracer: &impl Tracer, rays: &Rays, expected: usize) -> f64 {
    let best = (0..SUMMARY_PASSES)
        .map(|_| {
            let (hits, time) = timed(|| count_hits(tracer, rays));
            assert_eq!(hits, expected, "a timed pass found other hits than the check pass");
            time
        })
        .min()
        .expect("at least one pass");
    rays.len() as f64 / best.as_secs_f64() / 1e6
}

// ---- summary -----------------------------------------------------------------------------

/// One line of the summary table.
struct Row {
    kind: RayKind,
    rays: usize,
    /// Millions of rays a second.
    mrays: PerTracer<f64>,
    agreement: f64,
}

/// The summary as Markdown: the machine, one row per scene and ray kind, and the builds.
fn summary(benches: &[SceneBench]) -> String {
    let mut md = String::new();
    let embree_version = benches.first().map_or("3".into(), |b| b.embree.version());
    let _ = writeln!(md, "## kdrt vs Embree {embree_version}: single-thread tracing\n");
    let _ =
        writeln!(md, "Machine: {}. Date: {}. Command: `cargo bench --bench trace`.", setup::machine(), setup::now());
    let isa = bench_isa();
    let _ = writeln!(
        md,
        "Best of {SUMMARY_PASSES} full passes, one ray at a time; kdrt through its C API, leaf test `{isa}`.\n"
    );
    md.push_str(
        "| scene | kind | rays | kdrt Mrays/s | Embree Mrays/s | kdrt/Embree | kdrt Rust API Mrays/s | agree % |\n",
    );
    md.push_str("|---|---|---:|---:|---:|---:|---:|---:|\n");
    for bench in benches {
        for row in bench.summary_rows() {
            let PerTracer { kdrt, embree, rust } = row.mrays;
            let (scene, kind, rays) = (&bench.name, row.kind.name(), row.rays);
            let agree = 100.0 * row.agreement;
            let ratio = kdrt / embree;
            let _ = writeln!(
                md,
                "| {scene} | {kind} | {rays} | {kdrt:.2} | {embree:.2} | {ratio:.2} | {rust:.2} | {agree:.3} |"
            );
        }
    }
    md.push_str("\nCoherent primary packets (the same rays in tiles, every lane active), best of 3 passes:\n\n");
    md.push_str("| scene | packet | tile | rays | kdrt Mrays/s | Embree Mrays/s | kdrt/Embree |\n");
    md.push_str("|---|---:|---|---:|---:|---:|---:|\n");
    for bench in benches {
        for row in bench.packet_rows() {
            let ((kdrt, embree), (tx, ty)) = (row.mrays, row.tile);
            let ratio = kdrt / embree;
            let (name, width, rays) = (&bench.name, row.width, row.rays);
            let _ = writeln!(md, "| {name} | {width} | {tx}x{ty} | {rays} | {kdrt:.2} | {embree:.2} | {ratio:.2} |");
        }
    }
    let _ = writeln!(
        md,
        "\nBuilds, best of {BUILD_PASSES} (Embree with `threads=1`, like kdrt's single-threaded builder):\n"
    );
    md.push_str("| scene | triangles | kdrt build ms | kdrt Mtris/s | Embree build ms | Embree Mtris/s |\n");
    md.push_str("|---|---:|---:|---:|---:|---:|\n");
    for b in benches {
        let figures = |d: Duration| (d.as_secs_f64() * 1e3, b.triangles as f64 / d.as_secs_f64() / 1e6);
        let ((kdrt_ms, kdrt_rate), (embree_ms, embree_rate)) = (figures(b.kdrt_build), figures(b.embree_build));
        let _ = writeln!(
            md,
            "| {} | {} | {kdrt_ms:.0} | {kdrt_rate:.2} | {embree_ms:.0} | {embree_rate:.2} |",
            b.name, b.triangles
        );
    }
    md
}

// ---- main --------------------------------------------------------------------------------

/// The leaf-test path: `KDRT_BENCH_ISA` when set, else `Isa::best()`.
fn bench_isa() -> Isa {
    std::env::var(ISA_VARIABLE).map_or_else(|_| Isa::best(), |name| name.parse().unwrap_or_else(|e| panic!("{e}")))
}

fn main() {
    let start = Instant::now();
    let benches: Vec<SceneBench> =
        setup::scenes(&DEFAULT_SCENES).iter().map(|name| SceneBench::prepare(name)).collect();
    setup::criterion_groups(&benches, |criterion, bench| bench.bench(criterion));
    if setup::measuring() {
        let table = summary(&benches);
        println!("\n{table}");
        setup::write_summary(SUMMARY_FILE, &table);
    }
    println!("Total time: {:.0} s", start.elapsed().as_secs_f64());
}
