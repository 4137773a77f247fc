//! The few triangles of a default-mode scene too large for its test (see [`super::range`]),
//! tested one by one with the watertight test beside the tree, so one hostile triangle costs
//! a query one test instead of turning the whole scene robust.

use super::leaf::LeafTriangle;
use super::watertight_leaves::WatertightLeaves;
use crate::geometry::{Hit, Ray};
use crate::kdtree::Leaves;
use glam::Vec3;

/// Triangles kept out of the tree, with their exact vertices.
#[derive(Clone, Debug, Default)]
pub struct Outliers {
    triangles: Vec<LeafTriangle>,
    vertices: Vec<[Vec3; 3]>,
}

impl Outliers {
    /// Adds a triangle.
    pub fn push(&mut self, triangle: LeafTriangle, vertices: [Vec3; 3]) {
        self.triangles.push(triangle);
        self.vertices.push(vertices);
    }

    /// Number of triangles.
    pub fn len(&self) -> usize {
        self.triangles.len()
    }

    /// Bytes held.
    pub fn bytes(&self) -> usize {
        std::mem::size_of_val(self.triangles.as_slice()) + std::mem::size_of_val(self.vertices.as_slice())
    }

    /// The answer to a query of the valid `ray` whose tree walk answered `found`: a nearer hit
    /// among these triangles replaces it (with `ANY_HIT`, any hit will do).
    #[inline]
    pub fn trace<const ANY_HIT: bool>(&self, ray: &Ray, found: Option<Hit>) -> Option<Hit> {
        if self.triangles.is_empty() || (ANY_HIT && found.is_some()) {
            return found;
        }
        let mut tfar = found.map_or(ray.tfar, |h| h.t);
        let mut leaves = WatertightLeaves::new(&self.triangles, &self.vertices, ray);
        if leaves.intersect::<ANY_HIT>(0, self.triangles.len(), ray, &mut tfar) { leaves.hit } else { found }
    }
}
