//! Hits on quad meshes reported as Embree reports them. A quad mesh is built as its triangles
//! (`TriangleMesh::from_quads`: quad `q` is triangles `2q` and `2q + 1`), so the tree, the leaf
//! tests and the packing know nothing of quads, and their hits name a half; a query of a scene
//! holding quads maps such a hit to its quad once, where the hit leaves the query (or, for a
//! filtered query, before the filter sees it).
//!
//! What knows which geometries are quads is the commit ([`QuadGeometries`]): the scene's own,
//! and whether any instanced scene has some. A scene with none pays one test of a flag a query,
//! on the answer: the leaf loops are those of triangle scenes, untouched.

use super::{CommittedScene, SceneGeometry, Shape};
use super::{UserCalls, UserPrimitive, UserPrimitives};
use crate::geometry::{Hit, HitFilter, NO_INSTANCE, Ray};
use crate::mesh::QUAD_HALVES;

/// A hit on triangle `2q + h` of a quad mesh as a hit on quad `q`, in Embree's conventions:
/// `prim_id` is `q`; on the first half `(v0, v1, v3)`, `u` and `v` are its barycentrics (the
/// weights of `v1` and `v3`), on the second `(v2, v3, v1)` they are one minus its (the weights
/// of `v3` and `v1`), so that in both `u` runs from `v0` toward `v1` and `v` from `v0` toward
/// `v3`; `ng` and `t` are the half's.
#[inline]
fn quad_hit(hit: Hit) -> Hit {
    let second = hit.prim_id % QUAD_HALVES == 1;
    let (u, v) = if second { (1.0 - hit.u, 1.0 - hit.v) } else { (hit.u, hit.v) };
    Hit { prim_id: hit.prim_id / QUAD_HALVES, u, v, ..hit }
}

/// The quad meshes of one commit.
#[derive(Clone, Debug, Default)]
pub(super) struct QuadGeometries {
    /// The geometry IDs of the scene's own quad meshes, in order.
    own: Vec<u32>,
    /// The scene or an instanced one has quad meshes: its queries map their hits.
    any: bool,
}

impl QuadGeometries {
    /// The quad meshes among `geometries` (in geometry ID order, as a commit takes them), and
    /// whether they or those of an instanced scene (`instanced_quads`) call for mapping.
    pub(super) fn new(geometries: &[(u32, SceneGeometry)], instanced_quads: bool) -> Self {
        let own: Vec<u32> = geometries
            .iter()
            .filter(|(_, g)| matches!(&g.shape, Shape::Triangles(mesh) if mesh.is_quads()))
            .map(|&(id, _)| id)
            .collect();
        let any = !own.is_empty() || instanced_quads;
        QuadGeometries { own, any }
    }

    /// True when the scene's own geometries include quad meshes (what an instance of it asks).
    pub(super) fn has_own(&self) -> bool {
        !self.own.is_empty()
    }

    /// True when geometry `geom_id` of the scene is a quad mesh.
    fn is_quads(&self, geom_id: u32) -> bool {
        self.own.binary_search(&geom_id).is_ok()
    }
}

impl CommittedScene {
    /// `hit`, from this scene's query, as Embree reports it: on a quad mesh, the quad's (one
    /// test of a flag in a scene without quads).
    #[inline(always)]
    pub(super) fn reported(&self, hit: Hit) -> Hit {
        if !self.quads.any {
            return hit;
        }
        self.quad_reported(hit)
    }

    /// [`Self::reported`] for a scene with quads: the hit's scene (this one, or the instance's)
    /// says whether its geometry is a quad mesh. Out of line: triangle scenes never call it.
    #[inline(never)]
    fn quad_reported(&self, hit: Hit) -> Hit {
        let quads = match hit.inst_id {
            NO_INSTANCE => &self.quads,
            inst_id => match self.instances.get(inst_id) {
                Some(placed) => &placed.committed().quads,
                None => return hit,
            },
        };
        if quads.is_quads(hit.geom_id) { quad_hit(hit) } else { hit }
    }
}

/// A query's filter shown the hits as they are reported ([`CommittedScene::reported`]): a
/// filter decides on quads, never on their halves. Kept hits stay mapped, so the answer of a
/// filtered query is mapped already.
pub(super) struct Reported<'a, F> {
    pub(super) scene: &'a CommittedScene,
    pub(super) filter: &'a F,
}

impl<F: HitFilter> HitFilter for Reported<'_, F> {
    const ACTIVE: bool = F::ACTIVE;

    #[inline]
    fn accept(&self, hit: &mut Hit) -> bool {
        *hit = self.scene.reported(*hit);
        self.filter.accept(hit)
    }
}

/// The user primitives are the filter's to intersect (quads are triangles, never user
/// primitives).
impl<F: UserCalls> UserCalls for Reported<'_, F> {
    fn intersect(&self, primitives: &dyn UserPrimitives, at: UserPrimitive, ray: &Ray) -> Option<Hit> {
        self.filter.intersect(primitives, at, ray)
    }

    fn occluded(&self, primitives: &dyn UserPrimitives, at: UserPrimitive, ray: &Ray) -> bool {
        self.filter.occluded(primitives, at, ray)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_hit_on_a_half_is_a_hit_on_its_quad() {
        let hit = |prim_id, u, v| Hit { ng: glam::Vec3::Z, u, v, prim_id, geom_id: 3, inst_id: 7, t: 2.0 };
        assert_eq!(quad_hit(hit(6, 0.25, 0.5)), hit(3, 0.25, 0.5), "the first half keeps its barycentrics");
        assert_eq!(quad_hit(hit(7, 0.25, 0.5)), hit(3, 0.75, 0.5), "the second half's run from v2");
    }
}
