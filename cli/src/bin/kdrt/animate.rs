//! `kdrt animate`: a mesh moves for a number of frames (it turns, or its vertices jitter),
//! optionally inside a backdrop that stays still; every frame updates the vertex buffer,
//! commits the scene and traces the view's primary rays, in kdrt and in Embree 3 alike, through
//! the same C calls (`kdrt_support::embree`), and prints the build and trace times and frames per second of each.
//!
//! Both libraries are configured as Embree's documentation tells users of dynamic scenes: the
//! DYNAMIC scene flag (unless `--static`), the build quality on the scene and on the geometry,
//! the same number of threads (`threads=N` on both devices; the trace runs on as many), the
//! COHERENT context flag for the camera's rays. They take turns frame by frame, each frame's
//! order swapped, and the same span is timed: from the buffer update to the end of the commit,
//! then the trace.

mod motion;
mod report;

use crate::trade::machine;
use clap::Args;
use glam::Vec3;
use kdrt::capi::{
    KDRTBuildQuality, KDRTGeometry, KDRTRayHit, KDRTScene, RawBufferType, RawBuildQuality, RawFormat, RawGeometryType,
    RawSceneFlags,
};
use kdrt::{BuildQuality, TriangleMesh};
use kdrt_cli::workload::{self, View};
use kdrt_support::constants::rtc::{
    RTC_BUFFER_TYPE_INDEX, RTC_BUFFER_TYPE_VERTEX, RTC_FORMAT_FLOAT3, RTC_FORMAT_UINT3, RTC_GEOMETRY_TYPE_TRIANGLE,
    RTC_INTERSECT_CONTEXT_FLAG_COHERENT, RTC_SCENE_FLAG_DYNAMIC, RTC_SCENE_FLAG_NONE,
};
use kdrt_support::embree::{Device, Rtc, context};
use kdrt_support::rays::fresh_rayhit;
use motion::{Animated, Motion};
use report::{Frame, Measured, print_frames, print_medians};
use std::sync::Mutex;
use std::time::Instant;

/// The moving mesh inside a backdrop is scaled to this fraction of the backdrop's diagonal.
const SIZE_IN_BACKDROP: f32 = 0.25;
/// Rays a trace thread takes at a time.
const TRACE_CHUNK: usize = 512;
/// Floats after the last vertex: Embree reads vertices 16 bytes at a time.
const VERTEX_PADDING_FLOATS: usize = 1;

/// Options of `kdrt animate`.
#[derive(Args)]
pub struct AnimateArgs {
    /// The mesh that moves: a scene of `tests/scenes` by name (`dragon`, `bunny`, ...) or an
    /// OBJ file.
    #[arg(long, default_value = "dragon", value_name = "NAME|FILE")]
    scene: String,
    /// A scene that stays still around the moving mesh, by name or file: the mesh is scaled to
    /// a quarter of its diagonal and placed at its centre, and the view is the backdrop's.
    #[arg(long, value_name = "NAME|FILE")]
    backdrop: Option<String>,
    /// How the mesh moves.
    #[arg(long, value_enum, default_value_t = Motion::Rotate)]
    motion: Motion,
    /// Frames to build and trace.
    #[arg(long, default_value_t = 16)]
    frames: usize,
    /// Threads of both libraries' builds and traces; every core when absent.
    #[arg(long)]
    threads: Option<usize>,
    /// Build quality of the scene and of its geometries in both libraries: LOW, MEDIUM or HIGH.
    #[arg(long, default_value = "LOW")]
    quality: String,
    /// Commit without the DYNAMIC scene flag.
    #[arg(long = "static")]
    static_scene: bool,
    /// Image width of the traced view.
    #[arg(long, default_value_t = 512)]
    width: u32,
    /// Image height of the traced view.
    #[arg(long, default_value_t = 384)]
    height: u32,
    /// kdrt alone, without loading Embree.
    #[arg(long)]
    kdrt_only: bool,
}

/// A scene's triangles by name or file.
fn load(name: &str) -> Result<(String, TriangleMesh), String> {
    let path = crate::workset::scene_file(name);
    let mesh = workload::load_obj(&path).map_err(|e| e.to_string())?;
    let bounds = workload::mesh_bounds(&mesh);
    if bounds.is_none() {
        return Err(format!("{}: no triangles", path.display()));
    }
    Ok((crate::workset::scene_name(&path), mesh))
}

/// The value of the build quality called `name`, as both libraries' headers define it.
fn quality_value(name: &str) -> Result<RawBuildQuality, String> {
    let value = match crate::workset::parse_quality(name)? {
        BuildQuality::Low => KDRTBuildQuality::KDRT_BUILD_QUALITY_LOW,
        BuildQuality::Medium => KDRTBuildQuality::KDRT_BUILD_QUALITY_MEDIUM,
        BuildQuality::High => KDRTBuildQuality::KDRT_BUILD_QUALITY_HIGH,
    };
    Ok(RawBuildQuality::from(value))
}

/// A scene handle the trace threads share. Queries on a committed scene may run on any thread
/// (both libraries' contract).
#[derive(Clone, Copy)]
struct SharedScene(KDRTScene);
// SAFETY: see above; the handle is only passed to the library's query function.
unsafe impl Send for SharedScene {}
// SAFETY: as above.
unsafe impl Sync for SharedScene {}

impl SharedScene {
    /// The handle (a method, so that a closure captures the whole `SharedScene`).
    fn handle(&self) -> KDRTScene {
        self.0
    }
}

/// One library's scene: the moving mesh, whose vertex buffer the frames overwrite, and the
/// backdrop, both shared with the library.
struct Animation {
    device: Device,
    scene: KDRTScene,
    moving: KDRTGeometry,
    /// The shared vertex and index buffers of each mesh, the moving one's first; its vertices,
    /// three floats each and padding, are rewritten every frame.
    buffers: Vec<(Vec<f32>, Vec<[u32; 3]>)>,
    /// True for kdrt's scene, whose figures of the meshes rebuilt the report gives.
    kdrt: bool,
}

impl Animation {
    /// A scene of `meshes` on a device of `rtc` with `threads` threads; the first mesh moves.
    fn new(rtc: Rtc, threads: usize, meshes: &[&TriangleMesh], args: &AnimateArgs) -> Result<Self, String> {
        let device = Device::new(rtc, &format!("threads={threads}"))?;
        let quality = quality_value(&args.quality)?;
        let flags = RawSceneFlags(if args.static_scene { RTC_SCENE_FLAG_NONE } else { RTC_SCENE_FLAG_DYNAMIC });
        // SAFETY: a live device; every buffer shared below lives in the returned value, with
        // the scene, and holds the item counts given.
        unsafe {
            let scene = (rtc.new_scene)(device.handle);
            (rtc.set_scene_flags)(scene, flags);
            (rtc.set_scene_build_quality)(scene, quality);
            let mut buffers = Vec::new();
            let mut moving = std::ptr::null_mut();
            for (i, mesh) in meshes.iter().enumerate() {
                let mut vertices: Vec<f32> = mesh.positions.as_flattened().to_vec();
                vertices.extend([0.0; VERTEX_PADDING_FLOATS]);
                let indices = mesh.indices.clone();
                let geometry = (rtc.new_geometry)(device.handle, RawGeometryType(RTC_GEOMETRY_TYPE_TRIANGLE));
                (rtc.set_geometry_build_quality)(geometry, quality);
                let (vertex_count, triangle_count) = (mesh.positions.len(), indices.len());
                let (vertex_bytes, index_bytes) = (std::mem::size_of::<[f32; 3]>(), std::mem::size_of::<[u32; 3]>());
                let set = rtc.set_shared_geometry_buffer;
                set(
                    geometry,
                    RawBufferType(RTC_BUFFER_TYPE_VERTEX),
                    0,
                    RawFormat(RTC_FORMAT_FLOAT3),
                    vertices.as_ptr().cast(),
                    0,
                    vertex_bytes,
                    vertex_count,
                );
                set(
                    geometry,
                    RawBufferType(RTC_BUFFER_TYPE_INDEX),
                    0,
                    RawFormat(RTC_FORMAT_UINT3),
                    indices.as_ptr().cast(),
                    0,
                    index_bytes,
                    triangle_count,
                );
                (rtc.commit_geometry)(geometry);
                (rtc.attach_geometry)(scene, geometry);
                if i == 0 {
                    moving = geometry;
                } else {
                    (rtc.release_geometry)(geometry);
                }
                buffers.push((vertices, indices));
            }
            device.check("making the scene")?;
            Ok(Animation { device, scene, moving, buffers, kdrt: rtc.is_kdrt })
        }
    }

    /// Frame `frame`: the moving mesh's new positions, the commit, and the trace of `rays`
    /// (overwritten with their hits) on `threads` threads.
    fn frame(
        &mut self,
        animated: &Animated,
        (motion, frame): (Motion, usize),
        rays: &mut [KDRTRayHit],
        threads: usize,
    ) -> Result<Frame, String> {
        animated.write_frame(motion, frame, &mut self.buffers[0].0);
        let rtc = self.device.rtc;
        let start = Instant::now();
        // SAFETY: the geometry and scene are live; the vertex buffer they share was written
        // above and is announced as changed.
        unsafe {
            (rtc.update_geometry_buffer)(self.moving, RawBufferType(RTC_BUFFER_TYPE_VERTEX), 0);
            (rtc.commit_geometry)(self.moving);
            (rtc.commit_scene)(self.scene);
        }
        let build_ms = start.elapsed().as_secs_f64() * 1e3;
        self.device.check("committing the scene")?;
        let start = Instant::now();
        trace(rtc, SharedScene(self.scene), rays, threads);
        let trace_ms = start.elapsed().as_secs_f64() * 1e3;
        self.device.check("tracing")?;
        Ok(Frame { build_ms, trace_ms, parts: self.kdrt.then(|| self.kdrt_parts()) })
    }

    /// kdrt's count of meshes built in the last commit, and of all.
    fn kdrt_parts(&self) -> (u32, u32) {
        let mut stats = kdrt::capi::KDRTSceneStats::default();
        // SAFETY: a live, committed kdrt scene (this is kdrt's device) and a writable struct.
        unsafe { kdrt::capi::kdrtGetSceneStats(self.scene, &mut stats) };
        (stats.parts_rebuilt, stats.parts)
    }
}

impl Drop for Animation {
    fn drop(&mut self) {
        // SAFETY: the handles are live and released once; the device outlives them.
        unsafe {
            (self.device.rtc.release_geometry)(self.moving);
            (self.device.rtc.release_scene)(self.scene);
        }
    }
}

/// Traces `rays` through `scene` on `threads` threads, `TRACE_CHUNK` rays at a time, with the
/// COHERENT context flag (camera rays).
fn trace(rtc: Rtc, scene: SharedScene, rays: &mut [KDRTRayHit], threads: usize) {
    let chunks = Mutex::new(rays.chunks_mut(TRACE_CHUNK));
    std::thread::scope(|s| {
        for _ in 0..threads {
            s.spawn(|| {
                let mut context = context(RTC_INTERSECT_CONTEXT_FLAG_COHERENT);
                loop {
                    let Some(chunk) = chunks.lock().unwrap_or_else(|e| e.into_inner()).next() else { break };
                    for rayhit in chunk {
                        // SAFETY: a committed scene and valid, writable structs.
                        unsafe { (rtc.intersect1)(scene.handle(), &mut context, rayhit) };
                    }
                }
            });
        }
    });
}

/// How two libraries' answers to a ray compare.
enum Agreement {
    /// The same triangle, or both missed.
    Same,
    /// Other triangles at the same distance (within the tolerance): where triangles meet, or
    /// overlap in a plane, either answer is right.
    Tie,
    /// A hit and a miss, or distances apart.
    Different,
}

/// Distances closer than this fraction of either are the same (the libraries' triangle tests
/// round differently).
const DISTANCE_TOLERANCE: f32 = 1e-4;

fn agreement(a: &KDRTRayHit, b: &KDRTRayHit) -> Agreement {
    let hit = |h: &KDRTRayHit| h.hit.geomID != u32::MAX;
    let id = |h: &KDRTRayHit| (h.hit.geomID, h.hit.primID);
    match (hit(a), hit(b)) {
        (false, false) => Agreement::Same,
        (true, true) if id(a) == id(b) => Agreement::Same,
        (true, true) if (a.ray.tfar - b.ray.tfar).abs() <= DISTANCE_TOLERANCE * a.ray.tfar.max(b.ray.tfar) => {
            Agreement::Tie
        }
        _ => Agreement::Different,
    }
}

/// The view's primary rays as fresh ray-hits (no hit yet, as Embree requires).
fn fresh_rays(view: &View) -> Vec<KDRTRayHit> {
    workload::primary_rays(view).iter().map(|r| fresh_rayhit(&r.into())).collect()
}

/// The moving mesh's rest positions: as loaded, or scaled into `backdrop` at its centre.
fn rest_positions(mesh: &TriangleMesh, backdrop: Option<&TriangleMesh>) -> Vec<[f32; 3]> {
    let Some((low, high)) = backdrop.and_then(workload::mesh_bounds) else { return mesh.positions.clone() };
    let (min, max) = workload::mesh_bounds(mesh).expect("a mesh with triangles");
    let scale = SIZE_IN_BACKDROP * (high - low).length() / (max - min).length();
    let (centre, target) = ((min + max) / 2.0, (low + high) / 2.0);
    mesh.positions.iter().map(|&p| (target + (Vec3::from(p) - centre) * scale).to_array()).collect()
}

/// Runs the animation in both libraries and prints the table.
pub fn run(args: &AnimateArgs) -> Result<(), String> {
    if args.frames == 0 || args.width == 0 || args.height == 0 {
        return Err("--frames, --width and --height must be positive".into());
    }
    let threads = match args.threads {
        Some(0) => return Err("--threads must be positive".into()),
        Some(n) => n,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    let (name, mut mesh) = load(&args.scene)?;
    let backdrop = args.backdrop.as_deref().map(load).transpose()?;
    mesh.positions = rest_positions(&mesh, backdrop.as_ref().map(|(_, m)| m));
    let animated = Animated::new(mesh.positions.clone(), workload::mesh_bounds(&mesh).expect("triangles"));
    let view = match &backdrop {
        Some((backdrop_name, backdrop)) => View::for_scene(backdrop_name, backdrop),
        None => View::for_scene(&name, &mesh),
    }
    .with_size(args.width, args.height);
    let meshes: Vec<&TriangleMesh> = std::iter::once(&mesh).chain(backdrop.as_ref().map(|(_, m)| m)).collect();

    let mut libraries = vec![("kdrt", Animation::new(Rtc::kdrt(), threads, &meshes, args)?)];
    if !args.kdrt_only {
        libraries.push(("Embree", Animation::new(Rtc::embree()?, threads, &meshes, args)?));
    }
    let versions: Vec<String> = libraries.iter().map(|(n, a)| format!("{n} {}", a.device.version())).collect();
    let rays = fresh_rays(&view);
    let mut frames: Vec<Vec<Frame>> = vec![Vec::new(); libraries.len()];
    let (mut disagreeing, mut ties) = (0usize, 0usize);
    for frame in 0..args.frames {
        let mut hits: Vec<Vec<KDRTRayHit>> = vec![Vec::new(); libraries.len()];
        // Each frame's order is the last one's reversed, so neither library always goes first.
        let mut order: Vec<usize> = (0..libraries.len()).collect();
        if frame % 2 == 1 {
            order.reverse();
        }
        for i in order {
            let mut traced = rays.clone();
            frames[i].push(libraries[i].1.frame(&animated, (args.motion, frame), &mut traced, threads)?);
            hits[i] = traced;
        }
        if let [kdrt, embree] = &hits[..] {
            for (a, b) in kdrt.iter().zip(embree) {
                match agreement(a, b) {
                    Agreement::Same => {}
                    Agreement::Tie => ties += 1,
                    Agreement::Different => disagreeing += 1,
                }
            }
        }
    }

    let backdrop_text =
        backdrop.as_ref().map_or(String::new(), |(n, m)| format!(" inside {n} ({} triangles)", m.triangle_count()));
    println!(
        "# kdrt animate: {name} ({} triangles{backdrop_text}), {:?}, {} frames\n",
        mesh.triangle_count(),
        args.motion,
        args.frames
    );
    println!("Machine: {}. Date: {}.", machine::describe(), machine::today());
    println!(
        "{}; quality {} on scene and geometry, scene flag {}, {threads} thread(s) building and tracing; {} x {} primary rays a frame (COHERENT).\n",
        versions.join(", "),
        args.quality.to_ascii_uppercase(),
        if args.static_scene { "none" } else { "DYNAMIC" },
        view.width,
        view.height
    );
    let names: Vec<&str> = libraries.iter().map(|(n, _)| *n).collect();
    let measured = Measured { names, frames, disagreeing, ties, rays: rays.len() };
    print_frames(&measured);
    print_medians(&measured);
    Ok(())
}
