//! Single-threaded tracing throughput of kdrt and Embree 3 on the same rays, in the same run,
//! with Embree configured as its documentation tells its users.
//!
//! For each scene (`sponza`, `sibenik`, `bunny`, `dragon`; `KDRT_BENCH_SCENES=sponza,bunny`
//! picks others) the benchmark builds the mesh in each library at build quality MEDIUM (the
//! default), outside any timed loop: kdrt through its C API, exactly as a C program would, and
//! Embree through the same `rtc*` calls; and kdrt once more through its Rust API, for the
//! primary hits the secondary rays start from and for the summary's Rust API column. It then
//! traces the four ray kinds of `kdrt_cli::workload` (primary, shadow as occlusion queries,
//! diffuse, random) one ray at a time on the calling thread, each copied into a fresh ray(hit)
//! struct, with the context flag Embree asks for ([`context_flags`]: COHERENT for camera rays
//! and their shadow rays, INCOHERENT for diffuse and random rays); kdrt gets the same context.
//!
//! Before any ray is timed, an untimed check pass traces every run with every tracer and
//! panics unless kdrt (C and Rust API) agrees with Embree on at least
//! [`setup::MIN_AGREEMENT`] of the rays, so a broken tracer cannot produce a fast figure; the
//! summary's timed passes must then find exactly as many hits as the check pass did.
//!
//! Then come criterion's groups (`<scene>/<kind>`, benchmarks `kdrt` and `embree`, throughput in
//! rays), and last a summary made for a shared machine: [`ROUNDS`] rounds, each timing one full
//! pass of every tracer on the on-CPU clock in rotating order; each row gives every tracer's
//! median speed and the median of the per-round ratios of kdrt to Embree, as a Markdown table
//! printed and written to `target/criterion/kdrt-summary.md`, followed by coherent packets in
//! square tiles and rows ([`packets`]). `-- summary-only` (a criterion filter that matches
//! nothing) leaves only the summary.
//!
//! Run with `cargo bench --bench trace`.

#![deny(unsafe_op_in_unsafe_fn)]
#![deny(clippy::undocumented_unsafe_blocks)]

mod embree;
mod kdrt_c;
mod packets;
mod setup;

use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, Criterion, SamplingMode, Throughput};
use embree::{
    EmbreeScene, RTC_BUILD_QUALITY_MEDIUM, RTC_INTERSECT_CONTEXT_FLAG_COHERENT, RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT,
    RTC_INVALID_GEOMETRY_ID,
};
use kdrt::capi::{
    KDRT_MAX_INSTANCE_LEVEL_COUNT, KDRTHit, KDRTIntersectContext, KDRTRay, KDRTRayHit, RawIntersectContextFlags,
    kdrtIntersect1, kdrtOccluded1,
};
use kdrt::{CommittedScene, Hit, Isa, Ray, Scene, TriangleMesh};
use kdrt_c::KdrtScene;
use kdrt_cli::workload::{self, DIFFUSE_SEED, RANDOM_SEED, RayKind, View};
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
/// Rounds of the summary; each times one full pass of every tracer (packets: of both libraries).
const ROUNDS: usize = 5;
/// The summary file, under the target directory.
const SUMMARY_FILE: &str = "criterion/kdrt-summary.md";

// ---- tracers -----------------------------------------------------------------------------

/// One ray query in one library. The ray comes in both layouts; each tracer reads its own.
/// `flags` is the context flag of the query (`RTC_INTERSECT_CONTEXT_FLAG_*`).
trait Tracer {
    /// The hit distance of the closest hit, or `None` on a miss.
    fn intersect(&self, ray: &Ray, c_ray: &KDRTRay, flags: u32) -> Option<f32>;
    /// True when anything blocks the ray.
    fn occluded(&self, ray: &Ray, c_ray: &KDRTRay, flags: u32) -> bool;
}

/// The context flag Embree's documentation asks for on rays of `kind`: COHERENT for camera
/// rays and for their shadow rays (neighbouring pixels' rays start close together and aim at the
/// same light), INCOHERENT for diffuse and random rays. Embree reads the flag in its packet and
/// stream queries only; a single-ray query gets it all the same, as a renderer would pass it.
fn context_flags(kind: RayKind) -> u32 {
    match kind {
        RayKind::Primary | RayKind::Shadow => RTC_INTERSECT_CONTEXT_FLAG_COHERENT,
        RayKind::Diffuse | RayKind::Random => RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT,
    }
}

/// The flag's name, for the summary.
fn flag_name(flags: u32) -> &'static str {
    if flags == RTC_INTERSECT_CONTEXT_FLAG_COHERENT { "COHERENT" } else { "INCOHERENT" }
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

/// What Embree's inline `rtcInitIntersectContext` writes, with context flags `flags`: no filter,
/// no instance.
fn context(flags: u32) -> KDRTIntersectContext {
    KDRTIntersectContext {
        flags: RawIntersectContextFlags(flags),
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

/// `ray` in the C layout (the workload's rays have every mask bit set).
fn c_ray(ray: &Ray) -> KDRTRay {
    KDRTRay::from(ray)
}

impl Tracer for KdrtScene {
    fn intersect(&self, _: &Ray, c_ray: &KDRTRay, flags: u32) -> Option<f32> {
        let (mut rayhit, mut context) = (fresh_rayhit(c_ray), context(flags));
        // SAFETY: `self.scene` is live and committed; both pointers come from references.
        unsafe { kdrtIntersect1(self.scene, &mut context, &mut rayhit) };
        closest_t(&rayhit)
    }

    fn occluded(&self, _: &Ray, c_ray: &KDRTRay, flags: u32) -> bool {
        let (mut ray, mut context) = (*c_ray, context(flags));
        // SAFETY: as in `intersect`.
        unsafe { kdrtOccluded1(self.scene, &mut context, &mut ray) };
        is_blocked(&ray)
    }
}

impl Tracer for EmbreeScene {
    fn intersect(&self, _: &Ray, c_ray: &KDRTRay, flags: u32) -> Option<f32> {
        let mut rayhit = fresh_rayhit(c_ray);
        EmbreeScene::intersect(self, &mut context(flags), &mut rayhit);
        closest_t(&rayhit)
    }

    fn occluded(&self, _: &Ray, c_ray: &KDRTRay, flags: u32) -> bool {
        let mut ray = *c_ray;
        EmbreeScene::occluded(self, &mut context(flags), &mut ray);
        is_blocked(&ray)
    }
}

/// kdrt's Rust API (which has no context).
impl Tracer for CommittedScene {
    fn intersect(&self, ray: &Ray, _: &KDRTRay, _: u32) -> Option<f32> {
        CommittedScene::intersect(self, ray).map(|hit| hit.t)
    }

    fn occluded(&self, ray: &Ray, _: &KDRTRay, _: u32) -> bool {
        CommittedScene::occluded(self, ray)
    }
}

// ---- runs --------------------------------------------------------------------------------

/// The rays of one scene and ray kind, in both layouts, with the context flag they get.
struct Rays {
    kind: RayKind,
    /// As kdrt's Rust API takes them.
    core: Vec<Ray>,
    /// The same rays as the C APIs take them.
    c: Vec<KDRTRay>,
    /// [`context_flags`] of `kind`.
    flags: u32,
}

impl Rays {
    /// `core` and its C twin.
    fn new(kind: RayKind, core: Vec<Ray>) -> Rays {
        let c = core.iter().map(c_ray).collect();
        Rays { kind, core, c, flags: context_flags(kind) }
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
fn trace(tracer: &impl Tracer, occlusion: bool, ray: &Ray, c_ray: &KDRTRay, flags: u32) -> Option<f32> {
    if occlusion {
        tracer.occluded(ray, c_ray, flags).then_some(f32::NEG_INFINITY)
    } else {
        tracer.intersect(ray, c_ray, flags)
    }
}

/// The outcome of every ray of `rays`, traced one at a time by `tracer`.
fn outcomes<'a>(tracer: &'a impl Tracer, rays: &'a Rays) -> impl Iterator<Item = Option<f32>> + 'a {
    let (occlusion, flags) = (rays.kind.is_occlusion(), rays.flags);
    rays.core.iter().zip(&rays.c).map(move |(ray, c_ray)| trace(tracer, occlusion, ray, c_ray, flags))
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

/// The rays of one kind.
type KindRays = (RayKind, Vec<Ray>);

/// The rays of every kind for scene `name`: primaries of its standard view, shadow and
/// diffuse rays from their hits (found with `rust`), and [`RANDOM_RAY_COUNT`] random rays; and
/// the shadow rays once more pixel by pixel (`None` where there is none), for the packets.
fn ray_kinds(name: &str, mesh: &TriangleMesh, rust: &CommittedScene) -> (Vec<KindRays>, Vec<Option<Ray>>) {
    let view = View::for_scene(name, mesh);
    let primaries = workload::primary_rays(&view);
    let hits: Vec<Option<Hit>> = primaries.iter().map(|ray| rust.intersect(ray)).collect();
    let (min, max) = workload::mesh_bounds(mesh).expect("a scene has vertices");
    // Pixel by pixel for the packets; the single-ray run takes the same rays in the same order.
    let shadow_pixels: Vec<Option<Ray>> = primaries
        .iter()
        .zip(&hits)
        .map(|(ray, hit)| workload::shadow_rays(std::slice::from_ref(ray), std::slice::from_ref(hit), view.light).pop())
        .collect();
    let shadow = shadow_pixels.iter().flatten().copied().collect();
    let diffuse = workload::diffuse_rays(&primaries, &hits, DIFFUSE_SEED);
    let random = workload::random_rays(min, max, RANDOM_RAY_COUNT, RANDOM_SEED);
    let kinds = vec![
        (RayKind::Primary, primaries),
        (RayKind::Shadow, shadow),
        (RayKind::Diffuse, diffuse),
        (RayKind::Random, random),
    ];
    (kinds, shadow_pixels)
}

// ---- scenes ------------------------------------------------------------------------------

/// One scene built in every library, with its runs, checked.
struct SceneBench {
    name: String,
    kdrt: KdrtScene,
    embree: EmbreeScene,
    rust: CommittedScene,
    runs: Vec<Run>,
    /// Pixels across the primary rays' image.
    width: usize,
    /// The shadow rays pixel by pixel, `None` for a pixel without one.
    shadow_pixels: Vec<Option<KDRTRay>>,
}

impl SceneBench {
    /// Loads and builds scene `name`, makes its rays and checks every run (panics when a run
    /// disagrees).
    fn prepare(name: &str) -> SceneBench {
        let mesh = workload::load_scene(name).unwrap_or_else(|e| panic!("cannot load scene {name}: {e}"));
        let (kdrt, _) = KdrtScene::build(&mesh, RTC_BUILD_QUALITY_MEDIUM, bench_isa());
        let (embree, _) = EmbreeScene::build(&mesh);
        let mut scene = Scene::new();
        scene.attach(mesh.clone());
        scene.set_isa(bench_isa()).expect("the CPU supports the path");
        let rust = scene.commit().expect("kdrt builds the scene");
        eprintln!("{name}: {} triangles", mesh.triangle_count());
        let mut bench = SceneBench {
            name: name.to_string(),
            kdrt,
            embree,
            rust,
            runs: Vec::new(),
            width: View::for_scene(name, &mesh).width as usize,
            shadow_pixels: Vec::new(),
        };
        let (kinds, shadow_pixels) = ray_kinds(name, &mesh, &bench.rust);
        bench.runs = kinds.into_iter().map(|(kind, rays)| bench.check(kind, rays)).collect();
        bench.shadow_pixels = shadow_pixels.iter().map(|ray| ray.as_ref().map(c_ray)).collect();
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

    /// The summary's packet rows for this scene: coherent tiles and rows of its primary rays
    /// and of their shadow rays.
    fn packet_rows(&self) -> Vec<packets::PacketRow> {
        let run = |kind| self.runs.iter().find(|run: &&Run| run.rays.kind == kind).expect("every kind has a run");
        let (primary, shadow) = (run(RayKind::Primary), run(RayKind::Shadow));
        let primary_pixels: Vec<Option<KDRTRay>> = primary.rays.c.iter().copied().map(Some).collect();
        let libraries = (self.kdrt.scene, &self.embree);
        let mut rows = packets::rows(
            libraries,
            packets::Query::Closest,
            (&primary_pixels, self.width),
            (primary.hits.kdrt, primary.hits.embree),
        );
        rows.extend(packets::rows(
            libraries,
            packets::Query::Occluded,
            (&self.shadow_pixels, self.width),
            (shadow.hits.kdrt, shadow.hits.embree),
        ));
        rows
    }

    /// The summary's rows for this scene: [`ROUNDS`] rounds of every tracer on every run.
    fn summary_rows(&self) -> Vec<Row> {
        let row = |run: &Run| {
            let rays = &run.rays;
            let what = format!("{} {}", self.name, rays.kind.name());
            let pass = |expected, count: &dyn Fn() -> usize| setup::checked_pass_seconds(&what, expected, count);
            let rounds = setup::alternating(
                ROUNDS,
                &mut [
                    &mut || pass(run.hits.kdrt, &|| count_hits(&self.kdrt, rays)),
                    &mut || pass(run.hits.embree, &|| count_hits(&self.embree, rays)),
                    &mut || pass(run.hits.rust, &|| count_hits(&self.rust, rays)),
                ],
            );
            let mrays = |i| rays.len() as f64 / rounds.median_seconds(i) / 1e6;
            Row {
                kind: rays.kind,
                flags: rays.flags,
                rays: rays.len(),
                mrays: PerTracer { kdrt: mrays(0), embree: mrays(1), rust: mrays(2) },
                ratio: rounds.median_ratio(0, 1),
                agreement: run.agreement,
            }
        };
        self.runs.iter().map(row).collect()
    }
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

// ---- summary -----------------------------------------------------------------------------

/// One line of the summary table.
struct Row {
    kind: RayKind,
    /// The context flag both libraries got.
    flags: u32,
    rays: usize,
    /// Median millions of rays a second.
    mrays: PerTracer<f64>,
    /// Median over the rounds of kdrt's (C API) speed over Embree's.
    ratio: f64,
    agreement: f64,
}

/// The summary as Markdown: the machine, one row per scene and ray kind, then the packets.
fn summary(benches: &[SceneBench]) -> String {
    let mut md = String::new();
    let embree_version = benches.first().map_or("3".into(), |b| b.embree.version());
    let _ = writeln!(md, "## kdrt vs Embree {embree_version}: single-thread tracing\n");
    let _ =
        writeln!(md, "Machine: {}. Date: {}. Command: `cargo bench --bench trace`.", setup::machine(), setup::now());
    let isa = bench_isa();
    let _ = writeln!(
        md,
        "Medians of {ROUNDS} rounds (each one pass of every tracer, rotating order, on-CPU clock), one ray \
         at a time, both libraries building at MEDIUM; kdrt through its C API, leaf test `{isa}`; kdrt/Embree is \
         the median of the per-round ratios.\n"
    );
    md.push_str(
        "| scene | kind | context | rays | kdrt Mrays/s | Embree Mrays/s | kdrt/Embree | kdrt Rust API Mrays/s | agree % |\n",
    );
    md.push_str("|---|---|---|---:|---:|---:|---:|---:|---:|\n");
    for bench in benches {
        for row in bench.summary_rows() {
            let PerTracer { kdrt, embree, rust } = row.mrays;
            let (scene, kind, rays, flag) = (&bench.name, row.kind.name(), row.rays, flag_name(row.flags));
            let (agree, ratio) = (100.0 * row.agreement, row.ratio);
            let _ = writeln!(
                md,
                "| {scene} | {kind} | {flag} | {rays} | {kdrt:.2} | {embree:.2} | {ratio:.2} | {rust:.2} | {agree:.3} |"
            );
        }
    }
    md.push_str(
        "\nCoherent packets (the same rays in tiles and rows: primary rays with every lane active, closest \
         hit; their shadow rays, occlusion, a lane active where its pixel's primary ray hit; context COHERENT \
         for both), medians of the same rounds:\n\n",
    );
    md.push_str("| scene | rays | packet | shape | rays traced | kdrt Mrays/s | Embree Mrays/s | kdrt/Embree |\n");
    md.push_str("|---|---|---:|---|---:|---:|---:|---:|\n");
    for bench in benches {
        for row in bench.packet_rows() {
            let ((kdrt, embree), (across, down)) = (row.mrays, row.shape);
            let (name, kind, width, rays, ratio) = (&bench.name, row.query.name(), row.width, row.rays, row.ratio);
            let _ = writeln!(
                md,
                "| {name} | {kind} | {width} | {across}x{down} | {rays} | {kdrt:.2} | {embree:.2} | {ratio:.2} |"
            );
        }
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
