//! Single-level instancing: a committed scene placed in another by an affine transform
//! (Embree's `RTC_GEOMETRY_TYPE_INSTANCE`), with a kd-tree of its own over the instances'
//! boxes beside the scene's tree over its own triangles (two levels).
//!
//! A ray meeting an instance's box is taken into the instanced scene's object space (origin
//! and direction by the inverse transform, the direction not renormalised, so `t` keeps its
//! meaning) and traced through that scene's own tree. The hit reports the instanced
//! triangle's IDs, normal and barycentrics in object space, and the instance's geometry ID in
//! [`Hit::inst_id`], as Embree reports them.

use super::{CommittedScene, SceneGeometry, Shape, UserCalls, UserPrimitive, UserPrimitives};
use crate::Error;
use crate::geometry::{Aabb, Hit, HitFilter, Ray};
use crate::kdtree::{self, BuildConfig, KdTree, Leaves, Parallelism};
use glam::{Affine3A, Vec3};
use std::sync::Arc;

/// A committed scene as instances hold it: shared, and reached through `as_ref`, so that what
/// holds it may hold more beside it (the C API's commits hold their filters).
pub type InstancedScene = Arc<dyn AsRef<CommittedScene> + Send + Sync>;

impl AsRef<CommittedScene> for CommittedScene {
    fn as_ref(&self) -> &CommittedScene {
        self
    }
}

/// The committed scene `scene` holds.
fn committed(scene: &InstancedScene) -> &CommittedScene {
    scene.as_ref().as_ref()
}

/// A committed scene and where it is placed.
#[derive(Clone)]
pub struct Instance {
    /// The instanced scene, as committed (later commits of it are not seen).
    pub scene: InstancedScene,
    /// From the instanced scene's object space to the instancing scene's space.
    pub object_to_world: Affine3A,
}

impl std::fmt::Debug for Instance {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Instance")
            .field("bounds", &self.committed().bounds())
            .field("object_to_world", &self.object_to_world)
            .finish()
    }
}

impl Instance {
    /// `scene` placed by `object_to_world`.
    pub fn new(scene: Arc<CommittedScene>, object_to_world: Affine3A) -> Self {
        Self::shared(scene, object_to_world)
    }

    /// A scene held with more beside it (see [`InstancedScene`]) placed by `object_to_world`.
    pub fn shared(scene: InstancedScene, object_to_world: Affine3A) -> Self {
        Instance { scene, object_to_world }
    }

    /// The instanced scene.
    fn committed(&self) -> &CommittedScene {
        committed(&self.scene)
    }
}

/// An instance as a commit placed it: its scene, the inverse transform rays are taken into
/// object space by, its geometry ID and mask.
#[derive(Clone)]
pub struct PlacedInstance {
    scene: InstancedScene,
    world_to_object: Affine3A,
    inst_id: u32,
    mask: u32,
}

impl std::fmt::Debug for PlacedInstance {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PlacedInstance").field("inst_id", &self.inst_id).field("mask", &self.mask).finish()
    }
}

impl PlacedInstance {
    /// The instanced scene.
    pub(super) fn committed(&self) -> &CommittedScene {
        committed(&self.scene)
    }

    /// `ray` in the instanced scene's object space (its interval and mask unchanged).
    #[inline]
    pub fn object_ray(&self, ray: &Ray) -> Ray {
        let origin = self.world_to_object.transform_point3(ray.origin);
        let direction = self.world_to_object.transform_vector3(ray.direction);
        Ray { origin, direction, ..*ray }
    }
}

/// The inverse of `transform`, when both are finite (a singular transform has none).
fn finite_inverse(transform: &Affine3A) -> Option<Affine3A> {
    let finite = transform.is_finite() && transform.matrix3.determinant() != 0.0;
    let inverse = transform.inverse();
    (finite && inverse.is_finite()).then_some(inverse)
}

/// The box holding `bounds` moved by `transform`: the box of its eight corners moved.
fn moved_bounds(bounds: &Aabb, transform: &Affine3A) -> Aabb {
    let corners = (0..8).map(|c| {
        let pick = |bit: usize, axis: usize| if c & bit == 0 { bounds.min[axis] } else { bounds.max[axis] };
        transform.transform_point3(Vec3::new(pick(1, 0), pick(2, 1), pick(4, 2)))
    });
    corners.fold(Aabb::EMPTY, Aabb::grow)
}

/// The instances of one commit and the kd-tree over their boxes; empty for a scene without
/// instances, which then pays one test of [`InstanceLevel::is_empty`] a query.
#[derive(Clone, Debug, Default)]
pub(super) struct InstanceLevel {
    /// Leaves reference [`Self::placed`] by index.
    tree: KdTree,
    /// In geometry ID order.
    placed: Vec<PlacedInstance>,
}

impl InstanceLevel {
    /// Places the enabled instances among `geometries` and builds the tree over their boxes
    /// with `config`. An instance whose transform is not finite or not invertible, or whose
    /// scene is empty, is left out; one whose scene holds instances is an error.
    pub(super) fn build(
        geometries: &[(u32, SceneGeometry)],
        config: &BuildConfig,
        parallelism: Parallelism,
    ) -> Result<Self, Error> {
        let (mut placed, mut boxes) = (Vec::new(), Vec::new());
        for (inst_id, geometry) in geometries {
            let Shape::Instance(instance) = &geometry.shape else { continue };
            if !instance.committed().instances.is_empty() {
                return Err(Error::invalid_operation(format!(
                    "geometry {inst_id} instances a scene that holds instances: kdrt models one level of instancing"
                )));
            }
            let Some(world_to_object) = finite_inverse(&instance.object_to_world) else { continue };
            let bounds = moved_bounds(&instance.committed().bounds(), &instance.object_to_world);
            if bounds.is_empty() || !(bounds.min.is_finite() && bounds.max.is_finite()) {
                continue;
            }
            let scene = Arc::clone(&instance.scene);
            placed.push(PlacedInstance { scene, world_to_object, inst_id: *inst_id, mask: geometry.mask });
            boxes.push(bounds);
        }
        if placed.is_empty() {
            return Ok(InstanceLevel::default());
        }
        let (tree, _) = kdtree::build_with(&boxes.as_slice(), config, parallelism)?;
        Ok(InstanceLevel { tree, placed })
    }

    /// True when the commit placed no instance.
    #[inline(always)]
    pub(super) fn is_empty(&self) -> bool {
        self.placed.is_empty()
    }

    /// True when an instanced scene has quad meshes of its own (its hits are then mapped to
    /// their quads by the instancing scene's queries).
    pub(super) fn has_quads(&self) -> bool {
        self.placed.iter().any(|p| p.committed().quads.has_own())
    }

    /// Number of instances placed.
    pub(super) fn len(&self) -> usize {
        self.placed.len()
    }

    /// Bounds of the instances (empty when there are none).
    pub(super) fn bounds(&self) -> Aabb {
        if self.is_empty() { Aabb::EMPTY } else { self.tree.bounds }
    }

    /// Bytes of the tree and the placed instances (the instanced scenes are counted by their
    /// own commits).
    pub(super) fn bytes(&self) -> usize {
        self.tree.bytes() + std::mem::size_of_val(self.placed.as_slice())
    }

    /// The instance placed with geometry ID `inst_id`, if any.
    pub(super) fn get(&self, inst_id: u32) -> Option<&PlacedInstance> {
        let at = self.placed.binary_search_by_key(&inst_id, |p| p.inst_id).ok()?;
        Some(&self.placed[at])
    }

    /// The hit of a valid `ray` through the instances among those `filter` accepts, when it is
    /// nearer than `found` (the scene's own triangles' answer), else `found`; for `ANY_HIT`, any
    /// hit. Out of line: scenes without instances never call it.
    #[inline(never)]
    pub(super) fn trace<const ANY_HIT: bool, F: HitFilter + UserCalls>(
        &self,
        ray: &Ray,
        found: Option<Hit>,
        filter: &F,
    ) -> Option<Hit> {
        if ANY_HIT && found.is_some() {
            return found;
        }
        let ray = Ray { tfar: found.map_or(ray.tfar, |h| h.t), ..*ray };
        let mut leaves = InstanceLeaves { level: self, hit: found, filter };
        kdtree::traverse::<_, ANY_HIT>(&self.tree, &ray, &mut leaves);
        leaves.hit
    }
}

/// The leaves of the instance level as the traversal kernel sees them, with the hit of one
/// query.
struct InstanceLeaves<'a, F> {
    level: &'a InstanceLevel,
    hit: Option<Hit>,
    filter: &'a F,
}

impl<F: HitFilter + UserCalls> Leaves for InstanceLeaves<'_, F> {
    #[inline]
    fn intersect<const ANY_HIT: bool>(&mut self, first: usize, count: usize, ray: &Ray, tfar: &mut f32) -> bool {
        let mut found = false;
        for &index in &self.level.tree.refs[first..first + count] {
            let instance = &self.level.placed[index as usize];
            if ray.mask & instance.mask == 0 {
                continue;
            }
            let local = Ray { tfar: *tfar, ..instance.object_ray(ray) };
            if !local.is_valid() {
                continue;
            }
            let filter = Instanced { filter: self.filter, inst_id: instance.inst_id };
            if let Some(hit) = committed(&instance.scene).trace_own::<ANY_HIT, _>(&local, &filter) {
                *tfar = hit.t;
                self.hit = Some(Hit { inst_id: instance.inst_id, ..hit });
                found = true;
                if ANY_HIT {
                    return true;
                }
            }
        }
        found
    }
}

/// A query's filter as an instanced scene's triangles are offered to it, and its calls as the
/// scene's user primitives are: with the instance's ID in the hit and in the primitive.
struct Instanced<'a, F> {
    filter: &'a F,
    inst_id: u32,
}

impl<F: HitFilter + UserCalls> HitFilter for Instanced<'_, F> {
    const ACTIVE: bool = F::ACTIVE;

    #[inline]
    fn accept(&self, hit: &mut Hit) -> bool {
        hit.inst_id = self.inst_id;
        self.filter.accept(hit)
    }
}

impl<F: UserCalls> UserCalls for Instanced<'_, F> {
    fn intersect(&self, primitives: &dyn UserPrimitives, at: UserPrimitive, ray: &Ray) -> Option<Hit> {
        self.filter.intersect(primitives, UserPrimitive { inst_id: self.inst_id, ..at }, ray)
    }

    fn occluded(&self, primitives: &dyn UserPrimitives, at: UserPrimitive, ray: &Ray) -> bool {
        self.filter.occluded(primitives, UserPrimitive { inst_id: self.inst_id, ..at }, ray)
    }
}
