//! Dynamic scenes ([`super::Scene::set_dynamic`], the C API's `KDRT_SCENE_FLAG_DYNAMIC`): every
//! triangle geometry is built into a kd-tree of its own, a *part*, and the commit builds a small
//! tree over the parts' boxes (two levels, as Embree's dynamic scenes build a BVH per geometry
//! and one over them). A part whose mesh, mask and build settings are the same as at the
//! scene's last commit is kept as it was built, so a commit after one geometry moved rebuilds
//! that geometry's tree and the top tree only.
//!
//! The cost is on the rays: a ray descends the top tree first, and where parts overlap it
//! traces each of them, where one tree over all triangles would have split them apart.

use super::{CommittedScene, SceneGeometry, Shape, UserCalls};
use crate::geometry::{Aabb, Hit, HitFilter, Ray};
use crate::kdtree::{BuildConfig, KdTree, Leaves, Parallelism};
use crate::simd::Isa;
use crate::{Error, TriangleMesh};
use rayon::prelude::*;
use std::sync::{Arc, Mutex, PoisonError};

/// What a part was built from: the same values give the same tree.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct PartSettings {
    pub config: BuildConfig,
    pub robust: bool,
    pub isa: Isa,
}

/// One geometry's committed tree and what it was built from.
#[derive(Clone, Debug)]
struct Part {
    geom_id: u32,
    /// Held, not only compared by address, so that the address is not reused by another mesh.
    mesh: Arc<TriangleMesh>,
    mask: u32,
    settings: PartSettings,
    scene: Arc<CommittedScene>,
}

impl Part {
    /// True when this part is what `geometry` at `geom_id` builds with `settings`.
    fn is_for(&self, geom_id: u32, mesh: &Arc<TriangleMesh>, mask: u32, settings: &PartSettings) -> bool {
        self.geom_id == geom_id && Arc::ptr_eq(&self.mesh, mesh) && self.mask == mask && self.settings == *settings
    }
}

/// The parts of a scene's last dynamic commit, in geometry ID order, which the next one keeps
/// where nothing changed. Clones share it.
#[derive(Clone, Debug, Default)]
pub struct PartCache(Arc<Mutex<Vec<Part>>>);

impl PartCache {
    /// The cached part for `geom_id`'s `mesh`, if it was built the same way.
    fn find(&self, geom_id: u32, mesh: &Arc<TriangleMesh>, mask: u32, settings: &PartSettings) -> Option<Part> {
        let parts = self.0.lock().unwrap_or_else(PoisonError::into_inner);
        // The parts are in geometry ID order, as a commit's geometries are.
        let at = parts.binary_search_by_key(&geom_id, |p| p.geom_id).ok()?;
        Some(&parts[at]).filter(|p| p.is_for(geom_id, mesh, mask, settings)).cloned()
    }

    /// Keeps `parts`, the last commit's, dropping the earlier ones.
    fn replace(&self, parts: Vec<Part>) {
        *self.0.lock().unwrap_or_else(PoisonError::into_inner) = parts;
    }
}

/// The parts of one dynamic commit, which the leaves of the commit's tree (over the parts'
/// boxes) reference by index.
#[derive(Clone, Debug)]
pub(super) struct PartLevel {
    parts: Vec<Arc<CommittedScene>>,
    /// Parts this commit built; the others were kept from the last commit.
    rebuilt: usize,
}

impl PartLevel {
    /// The parts of the triangle geometries among `geometries`, each kept from `cache` when its
    /// mesh, mask and `settings` did not change, else built (the changed ones in parallel on a
    /// pool); the cache then holds these. Parts with no valid triangle are left out; `None`
    /// when no part is left.
    pub(super) fn build(
        geometries: &[(u32, SceneGeometry)],
        settings: PartSettings,
        parallelism: Parallelism,
        cache: &PartCache,
    ) -> Result<Option<(Self, Vec<Aabb>)>, Error> {
        let meshes = geometries.iter().filter_map(|(id, g)| match &g.shape {
            Shape::Triangles(mesh) => Some((*id, g, mesh)),
            Shape::Instance(_) | Shape::User(_) => None,
        });
        let wanted: Vec<_> = meshes.map(|(id, g, mesh)| (id, g, cache.find(id, mesh, g.mask, &settings))).collect();
        let make = |(id, geometry, kept): &(u32, &SceneGeometry, Option<Part>)| -> Result<Part, Error> {
            if let Some(part) = kept {
                return Ok(part.clone());
            }
            let Shape::Triangles(mesh) = &geometry.shape else { unreachable!("only meshes are wanted") };
            let own = [(*id, (*geometry).clone())];
            let scene =
                CommittedScene::build(&own, &settings.config, (settings.robust, settings.isa), parallelism, None)?;
            let (mesh, mask) = (Arc::clone(mesh), geometry.mask);
            Ok(Part { geom_id: *id, mesh, mask, settings, scene: Arc::new(scene) })
        };
        let parts: Vec<Part> = match parallelism {
            Parallelism::Serial => wanted.iter().map(make).collect::<Result<_, _>>()?,
            Parallelism::Pool => wanted.par_iter().map(make).collect::<Result<_, _>>()?,
        };
        let rebuilt = wanted.iter().filter(|(_, _, kept)| kept.is_none()).count();
        cache.replace(parts.clone());
        let (placed, boxes): (Vec<_>, Vec<_>) = parts
            .into_iter()
            .map(|p| {
                let bounds = p.scene.bounds();
                (p.scene, bounds)
            })
            .filter(|(_, bounds)| !bounds.is_empty())
            .unzip();
        if placed.is_empty() {
            return Ok(None);
        }
        Ok(Some((PartLevel { parts: placed, rebuilt }, boxes)))
    }

    /// The parts, in geometry ID order.
    pub(super) fn parts(&self) -> &[Arc<CommittedScene>] {
        &self.parts
    }

    /// Parts the commit built (the others were kept from the last commit).
    pub(super) fn rebuilt(&self) -> usize {
        self.rebuilt
    }

    /// The hit of `ray` on the parts, descending `tree` (the tree over their boxes, whose
    /// references index them), among those `filter` accepts; for `ANY_HIT`, any hit.
    #[inline(never)]
    pub(super) fn trace<const ANY_HIT: bool, F: HitFilter + UserCalls>(
        &self,
        tree: &KdTree,
        ray: &Ray,
        filter: &F,
    ) -> Option<Hit> {
        let mut leaves = PartLeaves { parts: &self.parts, refs: &tree.refs, hit: None, filter };
        crate::kdtree::traverse::<_, ANY_HIT>(tree, ray, &mut leaves);
        leaves.hit
    }
}

/// The leaves of the top tree as the traversal kernel sees them, with the hit of one query.
struct PartLeaves<'a, F> {
    parts: &'a [Arc<CommittedScene>],
    refs: &'a [u32],
    hit: Option<Hit>,
    filter: &'a F,
}

impl<F: HitFilter + UserCalls> Leaves for PartLeaves<'_, F> {
    #[inline]
    fn intersect<const ANY_HIT: bool>(&mut self, first: usize, count: usize, ray: &Ray, tfar: &mut f32) -> bool {
        let mut found = false;
        for &index in &self.refs[first..first + count] {
            let ray = Ray { tfar: *tfar, ..*ray };
            if let Some(hit) = self.parts[index as usize].trace_own::<ANY_HIT, F>(&ray, self.filter) {
                *tfar = hit.t;
                self.hit = Some(hit);
                found = true;
                if ANY_HIT {
                    return true;
                }
            }
        }
        found
    }
}
