//! The leaves' triangles of a commit: by reference for packing ([`LeafSource`]), and the
//! scalar paths' leaf test over an array of [`LeafTriangle`]s ([`TriangleLeaves`]).

use super::gather::CommitTriangles;
use crate::geometry::{Hit, LeafTriangle, Ray, TriangleHit, WatertightRay};
use crate::kdtree::Leaves;
use crate::simd::LeafTriangles;

/// The triangles of a commit as the leaves see them, without an array of [`LeafTriangle`]:
/// reference `i` of the tree is triangle `refs[i]` of `triangles`. Packing builds its groups
/// straight from this (an intermediate array would be 48 bytes a reference written and read
/// once: 55 MB on the dragon).
#[derive(Clone, Copy, Debug)]
pub struct LeafSource<'a> {
    /// The tree's references, in leaf order.
    pub refs: &'a [u32],
    /// The commit's triangles.
    pub triangles: &'a CommitTriangles<'a>,
}

impl LeafTriangles for LeafSource<'_> {
    #[inline(always)]
    fn triangle(&self, i: usize) -> LeafTriangle {
        self.triangles.triangle(self.refs[i] as usize)
    }
}

/// The leaves of one committed scene, with the per-ray precomputation and the hit recorded
/// during one query.
pub struct TriangleLeaves<'a> {
    /// All references, in leaf order.
    pub triangles: &'a [LeafTriangle],
    /// The ray, prepared for the test.
    pub ray: WatertightRay,
    /// The hit recorded so far, if any.
    pub hit: Option<Hit>,
}

impl<'a> TriangleLeaves<'a> {
    /// The leaves `triangles` for one query of `ray`, with no hit yet.
    #[inline(always)]
    pub fn new(triangles: &'a [LeafTriangle], ray: &Ray) -> Self {
        TriangleLeaves { triangles, ray: WatertightRay::new_fast(ray.origin, ray.direction), hit: None }
    }
}

/// The closest-hit loop every scalar leaf test shares: runs `test` on references
/// `first .. first + count` (it returns the hit of reference `i` over `(ray.tnear, tfar]`),
/// skips triangles whose mask misses the ray's, and lowers `*tfar` to and records each nearer
/// hit in `hit`, with the triangle's normal and IDs (read now, while the triangle is in cache). With `ANY_HIT`, returns at the first hit. True when anything was hit.
#[inline(always)]
pub fn closest_in_leaf<const ANY_HIT: bool>(
    triangles: &[LeafTriangle],
    first: usize,
    count: usize,
    ray: &Ray,
    tfar: &mut f32,
    hit: &mut Option<Hit>,
    mut test: impl FnMut(usize, f32) -> Option<TriangleHit>,
) -> bool {
    let mut found = false;
    for (offset, tri) in triangles[first..first + count].iter().enumerate() {
        let Some(h) = test(first + offset, *tfar) else {
            continue;
        };
        if tri.mask & ray.mask == 0 {
            continue;
        }
        *tfar = h.t;
        *hit = Some(tri.hit(h));
        found = true;
        if ANY_HIT {
            return true;
        }
    }
    found
}

impl Leaves for TriangleLeaves<'_> {
    #[inline(always)]
    fn intersect<const ANY_HIT: bool>(&mut self, first: usize, count: usize, ray: &Ray, tfar: &mut f32) -> bool {
        let (triangles, prepared) = (self.triangles, &self.ray);
        closest_in_leaf::<ANY_HIT>(triangles, first, count, ray, tfar, &mut self.hit, |i, tfar| {
            triangles[i].triangle.intersect_prepared(prepared, ray.tnear, tfar)
        })
    }
}
