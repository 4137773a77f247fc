//! The renderer of `kdrt render`, after the reference paper's: triangulated scenes with MTL
//! materials and mip-mapped textures, point lights and spotlights with shadow rays to each,
//! Lambertian and specular surfaces, mirror reflection to a depth limit, optional ambient
//! occlusion or one diffuse bounce, several samples a pixel, tiles traced on all cores, and the paper's figure of
//! merit: ray segments per second.

pub mod description;
pub mod image;
mod integrator;
pub mod light;
pub mod material;
pub mod procedural;
pub mod scene;
pub mod texture;
mod tiles;

pub use description::Description;
pub use image::Image;
pub use integrator::RayCounts;
pub use light::Light;
pub use material::Material;
pub use scene::{Mesh, RenderScene};
pub use texture::{Filtering, Texture};

use kdrt::{BuildQuality, BuildThreads, Scene, SceneGeometry};
use std::sync::Arc;
use std::time::Instant;

/// Ambient occlusion's rays reach this fraction of the scene's bounding diagonal.
const OCCLUSION_RADIUS_RELATIVE: f32 = 0.1;
/// The ray mask bit of camera and reflection rays.
pub const SEEN_MASK: u32 = 1;
/// The ray mask bit of shadow and ambient occlusion rays: emissive meshes (lamps) do not have
/// it, so a lamp does not shadow its own light.
pub const BLOCKS_LIGHT_MASK: u32 = 2;

/// How a picture is made.
#[derive(Clone, Debug)]
pub struct RenderSettings {
    /// Camera rays a pixel (the paper uses 5).
    pub samples_per_pixel: u32,
    /// Reflections followed at most.
    pub max_depth: u32,
    /// Ambient occlusion's rays at each camera ray's hit; 0 for none.
    pub occlusion_samples: u32,
    /// Whether each camera ray's hit sends one diffuse bounce, whose hit's direct light it adds
    /// (one bounce of global illumination).
    pub diffuse_bounce: bool,
    /// How textures are filtered.
    pub filtering: Filtering,
    /// Threads building and tracing.
    pub threads: usize,
    /// The kd-tree's build quality.
    pub quality: BuildQuality,
    /// Whether a render longer than a second shows a progress bar (on standard error).
    pub progress: bool,
    /// Whether a hit's secondary rays (shadows, occlusion, bounces, reflections) start in the
    /// kd-tree's leaf holding their origin instead of at the root: the same answers, sooner
    /// (`CommittedScene::occluded_from_leaf`).
    pub leaf_start: bool,
}

impl Default for RenderSettings {
    fn default() -> Self {
        RenderSettings {
            samples_per_pixel: 5,
            max_depth: 3,
            occlusion_samples: 0,
            diffuse_bounce: false,
            filtering: Filtering::Trilinear,
            threads: std::thread::available_parallelism().map_or(1, |n| n.get()),
            quality: BuildQuality::Medium,
            progress: true,
            leaf_start: true,
        }
    }
}

/// A picture and the paper's figures for it.
pub struct Rendered {
    /// The picture, in linear RGB.
    pub image: Image,
    /// Triangles in the kd-tree.
    pub triangles: usize,
    /// Seconds the commit took.
    pub build_seconds: f64,
    /// Rays traced, by kind.
    pub counts: RayCounts,
    /// Wall-clock seconds of the trace.
    pub trace_seconds: f64,
    /// The threads' seconds of tracing added up.
    pub busy_seconds: f64,
}

impl Rendered {
    /// Ray segments per second on all the threads (wall clock).
    pub fn segments_per_second(&self) -> f64 {
        self.counts.total() as f64 / self.trace_seconds
    }

    /// Ray segments per second of one thread (each thread's busy time).
    pub fn segments_per_thread_second(&self) -> f64 {
        self.counts.total() as f64 / self.busy_seconds
    }
}

/// Builds the kd-tree of `scene` and renders it.
pub fn render(scene: &RenderScene, settings: &RenderSettings) -> Result<Rendered, String> {
    if settings.samples_per_pixel == 0 || settings.threads == 0 {
        return Err("samples per pixel and threads must be positive".into());
    }
    // One pool builds the tree and traces the tiles.
    let pool =
        Arc::new(rayon::ThreadPoolBuilder::new().num_threads(settings.threads).build().map_err(|e| e.to_string())?);
    let mut kd = Scene::new();
    kd.set_build_quality(settings.quality);
    kd.set_threads(if settings.threads == 1 { BuildThreads::Calling } else { BuildThreads::Pool(Arc::clone(&pool)) });
    for mesh in &scene.meshes {
        let emissive = scene.materials[mesh.material].emission != glam::Vec3::ZERO;
        let mask = if emissive { SEEN_MASK } else { SEEN_MASK | BLOCKS_LIGHT_MASK };
        kd.attach_geometry(SceneGeometry { mask, ..SceneGeometry::new(Arc::clone(&mesh.triangles)) });
    }
    let start = Instant::now();
    let committed = kd.commit().map_err(|e| format!("building the kd-tree: {e}"))?;
    let build_seconds = start.elapsed().as_secs_f64();
    let bounds = committed.bounds();
    let occlusion_radius =
        if bounds.is_empty() { 1.0 } else { OCCLUSION_RADIUS_RELATIVE * (bounds.max - bounds.min).length() };
    let integrator = integrator::Integrator { scene, committed: &committed, settings, occlusion_radius };
    let start = Instant::now();
    let traced = tiles::trace(&integrator, &pool)?;
    let trace_seconds = start.elapsed().as_secs_f64();
    Ok(Rendered {
        image: traced.image,
        triangles: committed.stats().triangles,
        build_seconds,
        counts: traced.counts,
        trace_seconds,
        busy_seconds: traced.busy.as_secs_f64(),
    })
}
