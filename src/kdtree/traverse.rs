//! The single-ray traversal kernel, serving closest-hit and any-hit queries.
//!
//! Front-to-back descent with an explicit stack of far children (no recursion): at each
//! interior node the ray's interval `[tmin, tmax]` is cut at the split plane; the near child is
//! visited first and the far one pushed when the interval reaches past the plane. A closest-hit
//! query stops as soon as a hit lies inside the current cell, since later cells are farther.

use super::KdTree;
use super::builder::MAX_DEPTH_LIMIT;
use super::counters;
use super::rules::{WIDEN_DOWN, WIDEN_DOWN_TWICE, WIDEN_UP, WIDEN_UP_TWICE, below_first, near_far};
use crate::geometry::{Aabb, Ray};
use arrayvec::ArrayVec;
use glam::Vec3;

/// Entries the traversal stack can hold: at most one far child per level.
pub const STACK_CAPACITY: usize = MAX_DEPTH_LIMIT as usize;

/// The triangles of the leaves, as the kernel sees them.
pub trait Leaves {
    /// Tests the `count` triangles of the leaf whose data starts at `first`
    /// ([`super::Node::first_index`]: references `first .. first + count`, or the groups from
    /// `first` of a packed leaf) against `ray` over `(ray.tnear, *tfar]`.
    /// On a hit, lowers `*tfar` to it and records it; returns true when anything was hit.
    /// With `ANY_HIT`, may return after the first hit.
    fn intersect<const ANY_HIT: bool>(&mut self, first: usize, count: usize, ray: &Ray, tfar: &mut f32) -> bool;
}

/// [`crate::geometry::Aabb::clip`] with the entry widened by [`WIDEN_DOWN`] and the exit by
/// [`WIDEN_UP`], so a ray grazing the box (or running in a face of it) is never rejected by
/// rounding. (Widening the interval's ends widens every slab's: the products are monotone.)
#[inline(always)]
fn clip_widened(bounds: &Aabb, origin: Vec3, inv_dir: Vec3, tmin: f32, tmax: f32) -> Option<(f32, f32)> {
    let (near, far) = bounds.slabs(origin, inv_dir);
    let (lo, hi) = (tmin.max(near) * WIDEN_DOWN, tmax.min(far) * WIDEN_UP);
    (lo <= hi).then_some((lo, hi))
}

/// True when `ray` may meet `bounds` over `(ray.tnear, ray.tfar]`, decided as the traversal
/// decides a cell (widened, so a ray grazing the box is never rejected by rounding): for the
/// primitives of a leaf whose boxes are worth testing before a costly intersection (the host's
/// callback of a user primitive).
#[inline]
pub fn ray_meets(bounds: &Aabb, ray: &Ray) -> bool {
    clip_widened(bounds, ray.origin, Vec3::ONE / ray.direction, ray.tnear, ray.tfar).is_some()
}

/// A ray as the single-ray kernel reads it, made once per query: the components by axis, for
/// the node steps' indexing by split axis, and `1 / direction` (the packet kernel's lanes are
/// `PacketRays`).
#[derive(Clone, Copy)]
struct TraversalRay {
    origin: [f32; 3],
    dir: [f32; 3],
    inv: [f32; 3],
}

impl TraversalRay {
    #[inline(always)]
    fn new(ray: &Ray) -> Self {
        let inv = Vec3::ONE / ray.direction;
        TraversalRay { origin: ray.origin.to_array(), dir: ray.direction.to_array(), inv: inv.to_array() }
    }

    /// The interval of `ray` (this ray with its `tnear`, `tfar`) inside the root cell of
    /// `tree`, kept widened as the kernels keep every interval (see [`traverse`]); `None` when
    /// it misses the cell. The single-ray kernel starts from it; the packet kernel computes the
    /// same for all its lanes at once (`PacketSteps::clip`).
    #[inline(always)]
    fn clip_root(&self, tree: &KdTree, ray: &Ray) -> Option<(f32, f32)> {
        let inv_dir = Vec3::from_array(self.inv);
        let (lo, hi) = clip_widened(&tree.bounds, ray.origin, inv_dir, ray.tnear, ray.tfar)?;
        Some((lo * WIDEN_DOWN, hi * WIDEN_UP))
    }
}

#[derive(Clone, Copy)]
struct StackEntry {
    node: u32,
    tmin: f32,
    tmax: f32,
}

/// The kernel: traces `ray` through `tree`, calling `leaves` for each leaf it meets front to
/// back. Returns true when a hit was found (for `ANY_HIT`, as soon as one is). The caller must
/// pass a valid ray (see [`Ray::is_valid`]).
///
/// The traversal is conservative in every mode: rounding never drops a cell the ray touches
/// (without it, rays aimed at the vertices of a closed mesh that lie in split planes or in the
/// root box's faces escape it, whatever the leaf test: 171 of 250,000 on a subdivided cube).
/// The interval `[tmin, tmax]` is kept widened by its rounding error bound, `tmin` scaled by
/// [`WIDEN_DOWN`] and `tmax` by [`WIDEN_UP`] (distances are never negative here, as
/// `tmin >= tnear >= 0`), so each step compares the raw plane distance with it (no multiply on
/// the way to the next node), and only the ends made from a plane distance are scaled, twice
/// ([`WIDEN_DOWN_TWICE`]). Cases that need no widening are exact: an origin on a split plane
/// (`t_plane` is +-0 and the ray goes to the side its direction points to), a direction
/// component of +-0 (`t_plane` is +-inf, or NaN for an origin in the plane, which visits both
/// children, so triangles lying in the plane are found from either side).
#[inline(always)]
pub fn traverse<L: Leaves, const ANY_HIT: bool>(tree: &KdTree, ray: &Ray, leaves: &mut L) -> bool {
    let prepared = TraversalRay::new(ray);
    let Some((mut tmin, mut tmax)) = prepared.clip_root(tree, ray) else {
        return false;
    };
    let TraversalRay { origin, dir, inv } = prepared;
    let nodes = tree.nodes.as_slice();
    // Not zeroed first: clearing all entries measured as much as a tenth of a short query.
    let mut stack = ArrayVec::<StackEntry, STACK_CAPACITY>::new();
    let mut node = nodes[0];
    let mut tfar = ray.tfar;
    let mut found = false;
    loop {
        counters::record_step();
        if !node.is_leaf() {
            let axis = node.axis();
            let split = node.split();
            let t_plane = (split - origin[axis]) * inv[axis];
            let (o, d) = (origin[axis], dir[axis]);
            let (near, far) = near_far(node.first_child(), below_first(o < split, o <= split, d <= 0.0));
            if t_plane > tmax || t_plane <= 0.0 {
                node = nodes[near];
            } else if t_plane < tmin {
                node = nodes[far];
            } else {
                // A ray lying in the plane (origin on it, direction parallel) gives a NaN
                // t_plane; min/max then keep the whole interval for both children.
                let (t_enter, t_exit) = (t_plane * WIDEN_DOWN_TWICE, t_plane * WIDEN_UP_TWICE);
                stack.push(StackEntry { node: far as u32, tmin: t_enter.max(tmin), tmax });
                tmax = t_exit.min(tmax);
                node = nodes[near];
            }
            continue;
        }
        counters::record_tests(node.count());
        if node.count() > 0 && leaves.intersect::<ANY_HIT>(node.first_index(), node.count(), ray, &mut tfar) {
            found = true;
            if ANY_HIT || tfar <= tmax {
                return true;
            }
        }
        loop {
            let Some(entry) = stack.pop() else {
                return found;
            };
            if entry.tmin <= tfar {
                node = nodes[entry.node as usize];
                tmin = entry.tmin;
                tmax = entry.tmax;
                break;
            }
        }
    }
}
