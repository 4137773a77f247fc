//! The one traversal kernel, serving closest-hit and any-hit queries.
//!
//! Front-to-back descent with an explicit stack of far children (no recursion): at each
//! interior node the ray's interval `[tmin, tmax]` is cut at the split plane; the near child is
//! visited first and the far one pushed when the interval reaches past the plane. A closest-hit
//! query stops as soon as a hit lies inside the current cell, since later cells are farther.

use super::KdTree;
use super::build::MAX_DEPTH_LIMIT;
use super::counters;
use crate::geometry::Ray;
use glam::Vec3;

/// Entries the traversal stack can hold: at most one far child per level.
pub const STACK_CAPACITY: usize = MAX_DEPTH_LIMIT as usize;

/// The triangles of the leaves, as the kernel sees them.
pub trait Leaves {
    /// Tests references `first .. first + count` against `ray` over `(ray.tnear, *tfar]`.
    /// On a hit, lowers `*tfar` to it and records it; returns true when anything was hit.
    /// With `ANY_HIT`, may return after the first hit.
    fn intersect<const ANY_HIT: bool>(&mut self, first: usize, count: usize, ray: &Ray, tfar: &mut f32) -> bool;
}

#[derive(Clone, Copy, Default)]
struct StackEntry {
    node: u32,
    tmin: f32,
    tmax: f32,
}

/// Traces `ray` through `tree`, calling `leaves` for each leaf it meets front to back.
/// Returns true when a hit was found (for `ANY_HIT`, as soon as one is). The caller must pass
/// a valid ray (see [`Ray::is_valid`]).
#[inline(always)]
pub fn traverse<L: Leaves, const ANY_HIT: bool>(tree: &KdTree, ray: &Ray, leaves: &mut L) -> bool {
    let inv_dir = Vec3::ONE / ray.direction;
    let Some((mut tmin, mut tmax)) = tree.bounds.clip(ray.origin, inv_dir, ray.tnear, ray.tfar) else {
        return false;
    };
    let origin = ray.origin.to_array();
    let dir = ray.direction.to_array();
    let inv = inv_dir.to_array();
    let nodes = tree.nodes.as_slice();
    let mut stack = [StackEntry::default(); STACK_CAPACITY];
    let mut depth = 0usize;
    let mut node = nodes[0];
    let mut tfar = ray.tfar;
    let mut found = false;
    loop {
        counters::record_step();
        if !node.is_leaf() {
            let axis = node.axis();
            let split = node.split();
            let t_plane = (split - origin[axis]) * inv[axis];
            let below_first = origin[axis] < split || (origin[axis] == split && dir[axis] <= 0.0);
            let child = node.first_child();
            let (near, far) = if below_first { (child, child + 1) } else { (child + 1, child) };
            if t_plane > tmax || t_plane <= 0.0 {
                node = nodes[near];
            } else if t_plane < tmin {
                node = nodes[far];
            } else {
                // A ray lying in the plane (origin on it, direction parallel) gives a NaN
                // t_plane; min/max then keep the whole interval for both children.
                stack[depth] = StackEntry { node: far as u32, tmin: t_plane.max(tmin), tmax };
                depth += 1;
                tmax = t_plane.min(tmax);
                node = nodes[near];
            }
            continue;
        }
        counters::record_tests(node.count());
        if node.count() > 0 && leaves.intersect::<ANY_HIT>(node.first_ref(), node.count(), ray, &mut tfar) {
            found = true;
            if ANY_HIT || tfar <= tmax {
                return true;
            }
        }
        loop {
            if depth == 0 {
                return found;
            }
            depth -= 1;
            let entry = stack[depth];
            if entry.tmin <= tfar {
                node = nodes[entry.node as usize];
                tmin = entry.tmin;
                tmax = entry.tmax;
                break;
            }
        }
    }
}
