//! A committed scene: the kd-tree and its leaf triangles, immutable and shareable across
//! threads. Queries are `&self` and take no lock.

use super::SceneGeometry;
use super::leaf::{LeafHit, LeafTriangle, TriangleLeaves};
use crate::Error;
use crate::geometry::{Aabb, Hit, PreparedTriangle, Ray};
use crate::kdtree::{self, BuildConfig, KdTree};
use glam::Vec3;
use std::time::Instant;

/// Figures of one build.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SceneStats {
    /// Triangles that went into the tree (invalid ones are left out).
    pub triangles: usize,
    /// Nodes, interior and leaf.
    pub nodes: usize,
    /// Leaves.
    pub leaves: usize,
    /// Triangle references held by the leaves.
    pub references: usize,
    /// Depth of the deepest node.
    pub depth: u32,
    /// Bytes of nodes, references and leaf triangle data.
    pub bytes: usize,
    /// Wall-clock seconds the build took.
    pub build_seconds: f64,
}

/// The result of [`super::Scene::commit`]: answers ray queries.
#[derive(Clone, Debug, Default)]
pub struct CommittedScene {
    tree: KdTree,
    triangles: Vec<LeafTriangle>,
    stats: SceneStats,
}

/// Triangle `prim` of `mesh` as three vertices, or `None` when an index is out of range or a
/// vertex is not finite.
fn valid_triangle(positions: &[[f32; 3]], indices: [u32; 3]) -> Option<[Vec3; 3]> {
    let vertex = |i: u32| positions.get(i as usize).map(|&p| Vec3::from(p)).filter(|p| p.is_finite());
    Some([vertex(indices[0])?, vertex(indices[1])?, vertex(indices[2])?])
}

impl CommittedScene {
    /// Builds the tree over the given `(geomID, geometry)` pairs.
    pub(super) fn build<'a>(
        geometries: impl Iterator<Item = (u32, &'a SceneGeometry)>,
        config: &BuildConfig,
    ) -> Result<Self, Error> {
        let start = Instant::now();
        let mut vertices = Vec::new();
        let mut ids = Vec::new();
        for (geom_id, geometry) in geometries {
            let mesh = &geometry.mesh;
            for (prim_id, &indices) in mesh.indices.iter().enumerate() {
                if let Some(tri) = valid_triangle(&mesh.positions, indices) {
                    vertices.push(tri);
                    ids.push((geom_id, prim_id as u32, geometry.mask));
                }
            }
        }
        let tree = kdtree::build(&vertices, config)?;
        let triangles: Vec<LeafTriangle> = tree
            .refs
            .iter()
            .map(|&r| {
                let [p0, p1, p2] = vertices[r as usize];
                let (geom_id, prim_id, mask) = ids[r as usize];
                LeafTriangle { triangle: PreparedTriangle::new(p0, p1, p2), geom_id, prim_id, mask }
            })
            .collect();
        let stats = SceneStats {
            triangles: vertices.len(),
            nodes: tree.nodes.len(),
            leaves: tree.leaf_count(),
            references: tree.refs.len(),
            depth: tree.depth,
            bytes: tree.bytes() + std::mem::size_of_val(triangles.as_slice()),
            build_seconds: start.elapsed().as_secs_f64(),
        };
        Ok(CommittedScene { tree, triangles, stats })
    }

    /// The closest hit of `ray` over `(tnear, tfar]`, or `None`. Invalid rays (see
    /// [`Ray::is_valid`]) miss.
    pub fn intersect(&self, ray: &Ray) -> Option<Hit> {
        if !ray.is_valid() {
            return None;
        }
        let found = self.trace::<false>(ray)?;
        let tri = &self.triangles[found.reference];
        Some(Hit {
            t: found.t,
            u: found.u,
            v: found.v,
            ng: tri.triangle.normal(),
            geom_id: tri.geom_id,
            prim_id: tri.prim_id,
        })
    }

    /// True when anything blocks `ray` over `(tnear, tfar]`. Invalid rays are not blocked.
    pub fn occluded(&self, ray: &Ray) -> bool {
        ray.is_valid() && self.trace::<true>(ray).is_some()
    }

    /// Runs the traversal kernel with this scene's leaf test; the hit recorded, if any.
    #[inline(always)]
    fn trace<const ANY_HIT: bool>(&self, ray: &Ray) -> Option<LeafHit> {
        let mut leaves = TriangleLeaves { triangles: &self.triangles, hit: None };
        kdtree::traverse::<_, ANY_HIT>(&self.tree, ray, &mut leaves);
        leaves.hit
    }

    /// Bounds of all triangles in the tree (empty for an empty scene).
    pub fn bounds(&self) -> Aabb {
        self.tree.bounds
    }

    /// Figures of the build.
    pub fn stats(&self) -> SceneStats {
        self.stats
    }

    /// The kd-tree, for inspection and validation.
    pub fn tree(&self) -> &KdTree {
        &self.tree
    }

    /// The leaf triangle data, in the order of the tree's references.
    pub fn leaf_triangles(&self) -> &[LeafTriangle] {
        &self.triangles
    }
}
