//! The queries of a committed scene. A query kind is one type implementing [`Query`], and
//! [`CommittedScene::run`] is the one dispatch every kind goes through: it checks the ray,
//! takes the scene's leaf path (the match over [`LeafPath`], once per query) and hands what the
//! tree found to the kind's [`Query::finish`], which adds the outliers' and the instances' hits.
//! A kind says only what differs: what it runs on packed groups (its
//! [`crate::simd::PackedQuery`], generic over the lanes and the group layout), on leaf
//! triangles (generic over the triangle test), on a dynamic scene's parts, and what it answers.
//!
//! | file | the kind | the entry points on [`CommittedScene`] |
//! |---|---|---|
//! | `trace.rs` | [`trace::Trace`]: the closest hit or any hit of one ray | `intersect`, `occluded` |
//! | `filtered.rs` | `Trace` with a filter asked once per triangle | `intersect_filtered`, `occluded_filtered` |
//! | `with_leaf.rs` | the closest hit and the leaf it was found in | `intersect_with_leaf` |
//! | `from_leaf.rs` | a ray from a known leaf along the ropes (`ropes.rs`) | `intersect_from_leaf`, `occluded_from_leaf` |
//! | `packet.rs` | the rays of a packet traced together | `intersect_packet`, `occluded_packet` |
//! | `point.rs` | a point query: the triangles within a radius of a point, each offered once (`offered.rs`) | `point_query` |
//!
//! A new kind (a beam, a cone) is a file here implementing [`Query`] and its entry
//! points, and one `mod` line below.

mod filtered;
mod from_leaf;
mod offered;
mod packet;
mod point;
mod ropes;
mod trace;
mod with_leaf;

use super::committed::CommittedScene;
use super::leaf_path::LeafPath;
use super::parts::PartLevel;
use crate::geometry::{LeafTriangle, PreparedRay, ShearedRay};
use crate::kdtree::KdTree;
use crate::robust::{RobustPackedPath, RobustRay};
use crate::simd::PackedQuery;

pub use point::{PointPrimitive, PointQuery, PointVisit};

/// A query kind: what it runs on each leaf path of a committed scene and what it answers.
/// [`PackedQuery::Found`] is what the tree gives, before the outliers and instances.
///
/// Every hook is called once per query and is `#[inline(always)]` in every kind, so that the
/// whole query, leaf loop and triangle test included, is compiled as one function for each
/// path (and, on the packed paths, inside the instruction set's entry point).
pub(super) trait Query: PackedQuery {
    /// The query's answer.
    type Answer;

    /// False when the query's ray is not valid ([`crate::geometry::Ray::is_valid`]): the
    /// answer is then [`Query::miss`] and nothing is traced. True, and compiled away, for a
    /// kind whose rays the traversal checks itself (a packet's) or that a scene traces for
    /// another (an instance's, a part's ray, valid already).
    fn is_valid(&self) -> bool;

    /// The answer for an invalid ray.
    fn miss(&self) -> Self::Answer;

    /// The query through `tree`, whose leaves index `triangles` (the scalar paths: in the order
    /// of the references), each tested with the test of `R`.
    fn scalar<R: PreparedRay>(&self, tree: &KdTree, triangles: &[LeafTriangle]) -> Self::Found;

    /// The query through a dynamic scene's top tree `tree` over `level`'s parts.
    fn parts(&self, tree: &KdTree, level: &PartLevel) -> Self::Found;

    /// The answer from what the tree gave: with the hits of `scene`'s outliers and instances
    /// (a commit that kept outliers out of the tree may still have turned robust, so both modes
    /// test them).
    fn finish(&self, scene: &CommittedScene, found: Self::Found) -> Self::Answer;
}

impl CommittedScene {
    /// Runs `query` on this scene: the one dispatch of every query kind.
    #[inline(always)]
    pub(super) fn run<Q: Query>(&self, query: &Q) -> Q::Answer {
        if !query.is_valid() {
            return query.miss();
        }
        let tree = &self.tree;
        let found = match &self.leaves {
            LeafPath::Packed(packed) => packed.run(tree, query),
            LeafPath::Scalar(triangles) => query.scalar::<ShearedRay>(tree, triangles),
            LeafPath::RobustPacked(packed) => robust_packed(tree, packed, query),
            LeafPath::RobustScalar(triangles) => robust_scalar(tree, triangles, query),
            LeafPath::Parts(level) => query.parts(tree, level),
        };
        query.finish(self, found)
    }
}

/// [`CommittedScene::run`] in robust mode on a packed path: the 1:W watertight test, whose
/// answers are the scalar one's bit for bit. Out of line, so the default paths stay small.
#[inline(never)]
fn robust_packed<Q: Query>(tree: &KdTree, packed: &RobustPackedPath, query: &Q) -> Q::Found {
    packed.run(tree, query)
}

/// [`CommittedScene::run`] in robust mode on the scalar path: the watertight leaf test with
/// its error bounds and `f64` fallback. Out of line, as [`robust_packed`].
#[inline(never)]
fn robust_scalar<Q: Query>(tree: &KdTree, triangles: &[LeafTriangle], query: &Q) -> Q::Found {
    query.scalar::<RobustRay>(tree, triangles)
}
