//! Scenes: geometries by ID, committed into an immutable, shareable [`CommittedScene`].

mod committed;
mod gather;
mod ids;
mod leaf;

pub use committed::{CommittedScene, SceneStats};
pub use gather::CommitTriangles;
pub use ids::{INVALID_GEOMETRY_ID, IdTable};
pub use leaf::LeafSource;

use crate::kdtree::{BuildConfig, BuildQuality};
use crate::simd::Isa;
use crate::{Error, TriangleMesh};
use std::sync::Arc;

/// A geometry as a scene holds it: its mesh, mask and whether it takes part in the next commit.
#[derive(Clone, Debug)]
pub struct SceneGeometry {
    /// The triangles.
    pub mesh: Arc<TriangleMesh>,
    /// Ray mask bits; a ray hits the geometry only when `ray.mask & mask != 0`.
    pub mask: u32,
    /// Disabled geometries are left out of the next commit.
    pub enabled: bool,
}

impl SceneGeometry {
    /// An enabled geometry with every mask bit set.
    pub fn new(mesh: impl Into<Arc<TriangleMesh>>) -> Self {
        SceneGeometry { mesh: mesh.into(), mask: u32::MAX, enabled: true }
    }
}

/// Geometries by ID and the build configuration; [`Scene::commit`] builds the kd-tree.
///
/// IDs are assigned from 0 upward, the lowest free one first, so an ID freed by
/// [`Scene::detach`] is reused (Embree's rule).
#[derive(Clone, Debug)]
pub struct Scene {
    geometries: IdTable<SceneGeometry>,
    config: BuildConfig,
    robust: bool,
    /// The leaf-test path of the next commit; `None` for [`Isa::best`].
    isa: Option<Isa>,
}

impl Default for Scene {
    /// An empty scene built with the [`BuildQuality::Medium`] preset, as a C scene is.
    fn default() -> Self {
        Scene {
            geometries: IdTable::default(),
            config: BuildConfig::preset(BuildQuality::Medium),
            robust: false,
            isa: None,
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

    /// Attaches `geometry` at the lowest free ID and returns it.
    pub fn attach_geometry(&mut self, geometry: SceneGeometry) -> u32 {
        self.geometries.insert(geometry)
    }

    /// Attaches `geometry` at `id`; fails when `id` is taken or is the invalid ID `u32::MAX`.
    pub fn attach_at(&mut self, id: u32, geometry: SceneGeometry) -> Result<(), Error> {
        self.geometries.insert_at(id, geometry)
    }

    /// Detaches the geometry at `id` and returns it.
    pub fn detach(&mut self, id: u32) -> Result<SceneGeometry, Error> {
        self.geometries.remove(id)
    }

    /// The geometry at `id`, if any.
    pub fn geometry(&self, id: u32) -> Option<&SceneGeometry> {
        self.geometries.get(id)
    }

    /// The geometry at `id`, to change its mask or enabled state before the next commit.
    pub fn geometry_mut(&mut self, id: u32) -> Option<&mut SceneGeometry> {
        self.geometries.get_mut(id)
    }

    /// The attached geometries with their IDs.
    pub fn geometries(&self) -> impl Iterator<Item = (u32, &SceneGeometry)> {
        self.geometries.iter()
    }

    /// The build configuration used by [`Scene::commit`].
    pub fn build_config(&self) -> &BuildConfig {
        &self.config
    }

    /// Sets the build configuration; an invalid one is refused with an error naming the field.
    pub fn set_build_config(&mut self, config: BuildConfig) -> Result<(), Error> {
        config.validate()?;
        self.config = config;
        Ok(())
    }

    /// Selects robust mode for the next commit (Embree's `RTC_SCENE_FLAG_ROBUST`; off by
    /// default): the watertight ray/triangle test of Woop, Benthin and Wald with error bounds
    /// and a double-precision fallback, so answers are exact for the stored vertices where the
    /// default's `f32` test rounds (both modes are watertight and traverse conservatively).
    /// Slower, the same memory; see `docs/robustness.md`. Where
    /// the default test's `f32` products would overflow or underflow, a default-mode commit
    /// uses the watertight test anyway: for up to 16 triangles with coordinates beyond 2^42,
    /// tested beside the tree, and for the whole scene when there are more or when its extent
    /// is below 2^-36.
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
    /// reference. Fails with an invalid-argument error, changing nothing, when this CPU lacks
    /// `isa`.
    pub fn set_isa(&mut self, isa: Isa) -> Result<(), Error> {
        self.isa = Some(isa.checked()?);
        Ok(())
    }

    /// The leaf-test path the next commit uses.
    pub fn isa(&self) -> Isa {
        self.isa.unwrap_or_else(Isa::best)
    }

    /// Builds the kd-tree over the triangles of all enabled geometries. Triangles with an
    /// index out of range or a vertex that is NaN or infinite are left out.
    pub fn commit(&self) -> Result<CommittedScene, Error> {
        let geometries = self.geometries().filter(|(_, g)| g.enabled);
        CommittedScene::build(geometries, &self.config, self.robust, self.isa())
    }
}
