//! Scenes: geometries by ID, committed into an immutable, shareable [`CommittedScene`]
//! (`committed.rs`, its leaf path in `leaf_path.rs`), and the queries it answers (`query/`: one
//! file per query kind, one dispatch for all).

mod committed;
mod gather;
mod ids;
mod instances;
mod leaf;
mod leaf_path;
mod parts;
mod quads;
mod query;
mod stats;
mod user;

pub use committed::CommittedScene;
pub use gather::CommitTriangles;
pub use ids::{INVALID_GEOMETRY_ID, IdTable};
pub use instances::{Instance, InstancedScene, PlacedInstance};
pub use leaf::LeafSource;
pub use stats::SceneStats;
pub use user::{USER_BOUNDS_LIMIT, UserCalls, UserPrimitive, UserPrimitives};

use parts::PartCache;

use crate::kdtree::{BuildConfig, BuildQuality, Parallelism};
use crate::simd::Isa;
use crate::{Error, TriangleMesh};
use std::sync::Arc;

/// What a geometry is: the scene's own triangles, or an instance of another committed scene.
#[derive(Clone, Debug)]
pub enum Shape {
    /// A triangle mesh.
    Triangles(Arc<TriangleMesh>),
    /// A committed scene placed by a transform (Embree's `RTC_GEOMETRY_TYPE_INSTANCE`).
    Instance(Instance),
    /// Primitives the host defines (Embree's `RTC_GEOMETRY_TYPE_USER`), in a tree of their own.
    User(Arc<dyn UserPrimitives>),
}

/// A geometry as a scene builds it: its shape, mask and whether it takes part in the next
/// commit.
#[derive(Clone, Debug)]
pub struct SceneGeometry {
    /// The triangles, or the instance.
    pub shape: Shape,
    /// Ray mask bits; a ray hits the geometry only when `ray.mask & mask != 0` (for an
    /// instance, enters it only then, and its scene's geometries test their own masks).
    pub mask: u32,
    /// Disabled geometries are left out of the next commit.
    pub enabled: bool,
}

impl SceneGeometry {
    /// An enabled mesh with every mask bit set.
    pub fn new(mesh: impl Into<Arc<TriangleMesh>>) -> Self {
        SceneGeometry { shape: Shape::Triangles(mesh.into()), mask: u32::MAX, enabled: true }
    }

    /// An enabled instance with every mask bit set.
    pub fn instance(instance: Instance) -> Self {
        SceneGeometry { shape: Shape::Instance(instance), mask: u32::MAX, enabled: true }
    }

    /// An enabled user geometry with every mask bit set.
    pub fn user(primitives: Arc<dyn UserPrimitives>) -> Self {
        SceneGeometry { shape: Shape::User(primitives), mask: u32::MAX, enabled: true }
    }
}

/// What a [`Scene`] holds at a geometry ID: a [`SceneGeometry`] itself (a scene of its own
/// geometries), or a handle to a geometry shared with other scenes, whose state each commit
/// reads anew (the C API's geometries: a change to one shows in every scene holding it at its
/// next commit, as in Embree).
pub trait SceneMember {
    /// The geometry as a commit now builds it, or `None` when it has no mesh to build from
    /// yet (a commit leaves it out and says so in [`SceneSnapshot::skipped`]).
    fn current(&self) -> Option<SceneGeometry>;
}

impl SceneMember for SceneGeometry {
    fn current(&self) -> Option<SceneGeometry> {
        Some(self.clone())
    }
}

/// The threads a commit builds on. Every choice builds the same tree, bit for bit.
#[derive(Clone, Debug, Default)]
pub enum BuildThreads {
    /// Every core: the subtrees of large nodes are tasks of rayon's global pool.
    #[default]
    All,
    /// The calling thread only.
    Calling,
    /// The threads of this pool (the C API's `threads=N`), the calling thread waiting.
    Pool(Arc<rayon::ThreadPool>),
}

impl BuildThreads {
    /// Runs `build` as these threads build: given the parallelism it may use, and inside the
    /// pool for [`BuildThreads::Pool`].
    fn run<T: Send>(&self, build: impl FnOnce(Parallelism) -> T + Send) -> T {
        match self {
            BuildThreads::All => build(Parallelism::Pool),
            BuildThreads::Calling => build(Parallelism::Serial),
            BuildThreads::Pool(pool) => pool.install(|| build(Parallelism::Pool)),
        }
    }
}

/// A commit's progress monitor (Embree's `rtcSetSceneProgressMonitorFunction`): called on the
/// committing thread with the fraction of the commit done, from 0 to 1; returning `Ok(false)`
/// cancels the commit, which then fails with a cancelled error, and an error fails it with that
/// error (a C++ monitor that threw), both leaving the previous commit in place.
#[derive(Clone)]
pub struct ProgressMonitor(pub Arc<dyn Fn(f64) -> Result<bool, Error> + Send + Sync>);

impl std::fmt::Debug for ProgressMonitor {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("ProgressMonitor")
    }
}

impl ProgressMonitor {
    /// Reports `done`; an error when the monitor cancels or fails.
    fn report(&self, done: f64) -> Result<(), Error> {
        match (self.0)(done)? {
            true => Ok(()),
            false => Err(Error::cancelled(format!("the progress monitor cancelled the commit at {done}"))),
        }
    }
}

/// Geometries by ID (each a [`SceneMember`]: [`SceneGeometry`] unless said otherwise) and the
/// build settings; [`Scene::commit`] builds the kd-tree.
///
/// IDs are assigned from 0 upward, the lowest free one first, so an ID freed by
/// [`Scene::detach`] is reused (Embree's rule).
#[derive(Clone, Debug)]
pub struct Scene<G = SceneGeometry> {
    geometries: IdTable<G>,
    /// `None` until set: then [`BuildQuality::Low`] for a dynamic scene, else
    /// [`BuildQuality::Medium`].
    quality: Option<BuildQuality>,
    /// A configuration set explicitly; it overrides the quality's preset.
    config: Option<BuildConfig>,
    robust: bool,
    /// The leaf-test path of the next commit; `None` for [`Isa::best`].
    isa: Option<Isa>,
    progress: Option<ProgressMonitor>,
    threads: BuildThreads,
    /// Whether each mesh gets a tree of its own (see [`Scene::set_dynamic`]).
    dynamic: bool,
    /// The trees of the last dynamic commit.
    parts: PartCache,
}

impl<G> Default for Scene<G> {
    /// An empty scene built with the [`BuildQuality::Medium`] preset, as a C scene is.
    fn default() -> Self {
        Scene {
            geometries: IdTable::default(),
            quality: None,
            config: None,
            robust: false,
            isa: None,
            progress: None,
            threads: BuildThreads::All,
            dynamic: false,
            parts: PartCache::default(),
        }
    }
}

impl Scene {
    /// An empty scene with the [`BuildQuality::Medium`] preset (Embree's default quality).
    pub fn new() -> Self {
        Self::default()
    }

    /// Attaches an enabled mesh with every mask bit set; returns its ID.
    pub fn attach(&mut self, mesh: impl Into<Arc<TriangleMesh>>) -> u32 {
        self.attach_geometry(SceneGeometry::new(mesh))
    }

    /// Attaches an enabled instance with every mask bit set; returns its ID (the `inst_id` of
    /// the hits found through it).
    pub fn attach_instance(&mut self, instance: Instance) -> u32 {
        self.attach_geometry(SceneGeometry::instance(instance))
    }
}

impl<G: SceneMember> Scene<G> {
    /// Attaches `geometry` at the lowest free ID and returns it.
    pub fn attach_geometry(&mut self, geometry: G) -> u32 {
        self.geometries.insert(geometry)
    }

    /// Attaches `geometry` at `id`; fails when `id` is taken or is the invalid ID `u32::MAX`.
    pub fn attach_at(&mut self, id: u32, geometry: G) -> Result<(), Error> {
        self.geometries.insert_at(id, geometry)
    }

    /// Detaches the geometry at `id` and returns it.
    pub fn detach(&mut self, id: u32) -> Result<G, Error> {
        self.geometries.remove(id)
    }

    /// The geometry at `id`, if any.
    pub fn geometry(&self, id: u32) -> Option<&G> {
        self.geometries.get(id)
    }

    /// The geometry at `id`, to change its mask or enabled state before the next commit.
    pub fn geometry_mut(&mut self, id: u32) -> Option<&mut G> {
        self.geometries.get_mut(id)
    }

    /// The attached geometries with their IDs.
    pub fn geometries(&self) -> impl Iterator<Item = (u32, &G)> {
        self.geometries.iter()
    }

    /// The build configuration [`Scene::commit`] uses: the one set with
    /// [`Scene::set_build_config`], else the preset of the build quality.
    pub fn build_config(&self) -> BuildConfig {
        self.config.unwrap_or_else(|| BuildConfig::preset(self.build_quality()))
    }

    /// The build quality whose preset the commits use: the one set, else
    /// [`BuildQuality::Low`] for a dynamic scene and [`BuildQuality::Medium`] for others.
    pub fn build_quality(&self) -> BuildQuality {
        let default = if self.dynamic { BuildQuality::Low } else { BuildQuality::Medium };
        self.quality.unwrap_or(default)
    }

    /// Sets the build quality (Embree's `rtcSetSceneBuildQuality`; by default
    /// [`BuildQuality::Medium`], [`BuildQuality::Low`] for a dynamic scene): the next commits
    /// use its preset, unless a configuration was set with [`Scene::set_build_config`], which
    /// stays in force.
    pub fn set_build_quality(&mut self, quality: BuildQuality) {
        self.quality = Some(quality);
    }

    /// Makes the scene dynamic, or static again (Embree's `RTC_SCENE_FLAG_DYNAMIC`; static by
    /// default). A dynamic scene's commit builds each mesh into a kd-tree of its own and one
    /// tree over their boxes; a mesh whose [`TriangleMesh`] is the same `Arc` as at the last
    /// commit, with the same mask and build settings, keeps its tree, so moving one geometry
    /// of many rebuilds that one. Unless a quality or configuration is set, a dynamic scene
    /// builds with [`BuildQuality::Low`]. Rays cost more where meshes overlap (a ray traces
    /// every mesh whose box it crosses); `docs/builders.md` has the figures.
    pub fn set_dynamic(&mut self, dynamic: bool) {
        self.dynamic = dynamic;
    }

    /// True when the scene is dynamic (see [`Scene::set_dynamic`]).
    pub fn is_dynamic(&self) -> bool {
        self.dynamic
    }

    /// Sets the build configuration, which overrides the build quality from now on; an invalid
    /// one is refused with an error naming the field, changing nothing.
    pub fn set_build_config(&mut self, config: BuildConfig) -> Result<(), Error> {
        config.validate()?;
        self.config = Some(config);
        Ok(())
    }

    /// Selects robust mode for the next commit (Embree's `RTC_SCENE_FLAG_ROBUST`; off by
    /// default): the watertight ray/triangle test of Woop, Benthin and Wald with error bounds
    /// and a double-precision fallback, so answers are exact for the stored vertices where the
    /// default's `f32` test rounds (both modes are watertight and traverse conservatively).
    /// Slower, the same memory; see `docs/robustness.md` and [`crate::robust`]. Where the
    /// default test's `f32` products would overflow or underflow, a default-mode commit uses
    /// the watertight test anyway: for up to 16 triangles with coordinates beyond 2^42, tested
    /// beside the tree, and for the whole scene when there are more or when its extent is
    /// below 2^-36.
    pub fn set_robust(&mut self, robust: bool) {
        self.robust = robust;
    }

    /// True when robust mode was asked for the next commit (it may also be chosen for the
    /// scene's size; [`CommittedScene::is_robust`] tells).
    pub fn is_robust(&self) -> bool {
        self.robust
    }

    /// Selects the leaf-test path of the next commit (default [`Isa::best`], the fastest this
    /// CPU supports). All paths give the same answers; [`Isa::Scalar`] is the unpacked
    /// reference. Fails with an unsupported-CPU error, changing nothing, when this CPU lacks
    /// `isa`.
    pub fn set_isa(&mut self, isa: Isa) -> Result<(), Error> {
        self.isa = Some(isa.checked()?);
        Ok(())
    }

    /// The leaf-test path the next commit uses.
    pub fn isa(&self) -> Isa {
        self.isa.unwrap_or_else(Isa::best)
    }

    /// Sets the progress monitor of the next commits (`None`, the default, for none). It is
    /// called when a commit starts (0) and when its tree is built and packed (1).
    pub fn set_progress_monitor(&mut self, monitor: Option<ProgressMonitor>) {
        self.progress = monitor;
    }

    /// Sets the threads the next commits build on ([`BuildThreads::All`] by default).
    pub fn set_threads(&mut self, threads: BuildThreads) {
        self.threads = threads;
    }

    /// What the next commit builds, taken now: the current state of every enabled geometry
    /// and the build settings. Building from it ([`SceneSnapshot::commit`]) needs the scene no
    /// more, so a scene shared between threads is locked only while this runs.
    pub fn snapshot(&self) -> SceneSnapshot {
        let (mut geometries, mut skipped) = (Vec::new(), Vec::new());
        for (id, member) in self.geometries() {
            match member.current() {
                Some(geometry) if geometry.enabled => geometries.push((id, geometry)),
                Some(_) => {}
                None => skipped.push(id),
            }
        }
        let (config, robust, isa, progress) = (self.build_config(), self.robust, self.isa(), self.progress.clone());
        let parts = self.dynamic.then(|| self.parts.clone());
        SceneSnapshot { geometries, skipped, config, robust, isa, progress, threads: self.threads.clone(), parts }
    }

    /// Builds the kd-tree over the triangles of all enabled geometries (a geometry with no
    /// mesh yet is left out), and one over the enabled instances (see [`Instance`]).
    /// Triangles with an index out of range or a vertex that is NaN or infinite are left out,
    /// and so are instances whose transform is not finite or not invertible. An instance of a
    /// scene that holds instances itself is an invalid-operation error: kdrt models one level
    /// of instancing, as Embree's default build does.
    pub fn commit(&self) -> Result<CommittedScene, Error> {
        self.snapshot().commit()
    }
}

/// A scene's geometries and settings as one commit builds them ([`Scene::snapshot`]).
#[derive(Clone, Debug)]
pub struct SceneSnapshot {
    geometries: Vec<(u32, SceneGeometry)>,
    skipped: Vec<u32>,
    config: BuildConfig,
    robust: bool,
    isa: Isa,
    progress: Option<ProgressMonitor>,
    threads: BuildThreads,
    /// The scene's trees of its last commit, for a dynamic scene.
    parts: Option<PartCache>,
}

impl SceneSnapshot {
    /// The IDs of the enabled geometries left out for having no mesh yet.
    pub fn skipped(&self) -> &[u32] {
        &self.skipped
    }

    /// Builds the kd-tree and packs its leaves: the committed scene; a cancelled error when
    /// the progress monitor says stop.
    pub fn commit(&self) -> Result<CommittedScene, Error> {
        let report = |done| self.progress.as_ref().map_or(Ok(()), |m| m.report(done));
        report(0.0)?;
        let (geometries, config, parts) = (&self.geometries, &self.config, self.parts.as_ref());
        let mode = (self.robust, self.isa);
        let built =
            self.threads.run(|parallelism| CommittedScene::build(geometries, config, mode, parallelism, parts))?;
        report(1.0)?;
        Ok(built)
    }
}
