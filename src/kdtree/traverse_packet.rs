//! Packet traversal: `W` rays walk the tree together (N:1, the hybrid the reference paper's
//! conclusion proposes).
//!
//! Each lane makes exactly the decisions [`super::traverse`] makes for it alone (the same
//! interval arithmetic, the same near child first, the same early exit and the same culling of
//! popped cells against its `tfar`), so it meets the same leaves in the same order and gets the
//! same answer bit for bit. What the packet shares is the node fetch and the loop: at a node,
//! the active lanes that need only the near child, only the far one or both are found as lane
//! masks; the packet goes to the near child with the lanes that need it and pushes the far one
//! with the lanes that need that. Lanes that disagree on which child is near (origins on
//! different sides of the plane) are split: one side's lanes are pushed at the same node and
//! processed later, so diverging lanes continue correctly.
//!
//! At a leaf the packet's lanes are tested through [`PacketLeaves`]: lane by lane with a
//! [`Leaves`] each (any layout), or all lanes together against one triangle at a time (the
//! default layout's N:1 test, `crate::simd`).

use super::KdTree;
use super::rules::{WIDEN_DOWN, WIDEN_DOWN_TWICE, WIDEN_UP, WIDEN_UP_TWICE, below_first, near_far};
use super::traverse::{Leaves, STACK_CAPACITY};
use crate::geometry::{Aabb, Ray};
use arrayvec::ArrayVec;
use glam::Vec3;

/// Entries the packet stack can hold: per level, one far child and one split-off group of lanes.
pub const PACKET_STACK_CAPACITY: usize = 2 * STACK_CAPACITY + 1;

/// The triangles of the leaves as the packet kernel sees them.
pub trait PacketLeaves<const W: usize> {
    /// Tests the leaf whose data starts at `first` (see [`Leaves::intersect`]) against the
    /// lanes of `rays` whose bits are set in `active`, lane `i` over `(rays[i].tnear, tfar[i]]`, exactly as [`Leaves::intersect`] would for that
    /// lane alone: lowers `tfar[i]` of each lane hit to its hit and records it. Returns the
    /// lanes hit. With `ANY_HIT`, a lane may stop at its first hit.
    fn intersect<const ANY_HIT: bool>(
        &mut self,
        first: usize,
        count: usize,
        active: u32,
        rays: &[Ray; W],
        tfar: &mut [f32; W],
    ) -> u32;
}

/// Each lane its own [`Leaves`], tested one lane after another.
impl<L: Leaves, const W: usize> PacketLeaves<W> for [L; W] {
    #[inline(always)]
    fn intersect<const ANY_HIT: bool>(
        &mut self,
        first: usize,
        count: usize,
        active: u32,
        rays: &[Ray; W],
        tfar: &mut [f32; W],
    ) -> u32 {
        let mut found = 0;
        for i in (0..W).filter(|&i| active & (1 << i) != 0) {
            if self[i].intersect::<ANY_HIT>(first, count, &rays[i], &mut tfar[i]) {
                found |= 1 << i;
            }
        }
        found
    }
}

#[derive(Clone, Copy)]
struct Entry<const W: usize> {
    node: u32,
    /// The lanes that take the entry.
    active: u32,
    tmin: [f32; W],
    tmax: [f32; W],
}

/// The rays of a packet lane by lane, each component an array over the lanes.
pub struct PacketRays<const W: usize> {
    /// Origins, axis by axis.
    pub origin: [[f32; W]; 3],
    /// Directions, axis by axis.
    pub dir: [[f32; W]; 3],
    /// `1 / dir`, axis by axis.
    pub inv: [[f32; W]; 3],
    /// Start of each ray's interval.
    pub tnear: [f32; W],
    /// End of each ray's interval.
    pub tfar: [f32; W],
}

impl<const W: usize> PacketRays<W> {
    /// The lanes of `rays`, their reciprocal directions computed by `steps`. (Plain loops: the
    /// closures of `array::from_fn` and `map` stayed calls for 16 lanes, compiled without the
    /// path's target features, so every lane operation became a call.)
    #[inline(always)]
    fn new<S: PacketSteps<W>>(steps: S, rays: &[Ray; W]) -> Self {
        let mut p = PacketRays {
            origin: [[0.0; W]; 3],
            dir: [[0.0; W]; 3],
            inv: [[0.0; W]; 3],
            tnear: [0.0; W],
            tfar: [0.0; W],
        };
        for (i, ray) in rays.iter().enumerate() {
            for axis in 0..3 {
                (p.origin[axis][i], p.dir[axis][i]) = (ray.origin[axis], ray.direction[axis]);
            }
            (p.tnear[i], p.tfar[i]) = (ray.tnear, ray.tfar);
        }
        for axis in 0..3 {
            p.inv[axis] = steps.recip(&p.dir[axis]);
        }
        p
    }
}

/// Bit `i` set where `f(i)`, for `i < W`.
#[inline(always)]
fn lanes_where<const W: usize>(f: impl Fn(usize) -> bool) -> u32 {
    let flags: [bool; W] = std::array::from_fn(f);
    let mut bits = 0u32;
    for (i, &flag) in flags.iter().enumerate() {
        bits |= u32::from(flag) << i;
    }
    bits
}

/// The per-lane arithmetic and comparisons of a packet's node step, over all `W` lanes at
/// once: [`ScalarSteps`] lane by lane, or a SIMD implementation (`crate::simd`). Every
/// implementation computes exactly what the single-ray kernel computes for each lane (IEEE
/// subtraction and multiplication, ordered comparisons that are false for NaN), so the lanes
/// make the same decisions bit for bit.
pub trait PacketSteps<const W: usize>: Copy {
    /// `(split - origin[i]) * inv[i]` for every lane.
    fn planes(self, split: f32, origin: &[f32; W], inv: &[f32; W]) -> [f32; W];
    /// Bit `i` set where `a[i] < b[i]`.
    fn lt(self, a: &[f32; W], b: &[f32; W]) -> u32;
    /// Bit `i` set where `a[i] <= b[i]`.
    fn le(self, a: &[f32; W], b: &[f32; W]) -> u32;
    /// The interval cut at the plane distances `t`, every lane: the far child's entry
    /// `t * down > tmin ? t * down : tmin` and the near child's exit
    /// `t <= 0 ? tmax : (t * up < tmax ? t * up : tmax)` (a NaN `t` keeps both ends).
    fn cut(self, t: &[f32; W], down: f32, up: f32, tmin: &[f32; W], tmax: &[f32; W]) -> ([f32; W], [f32; W]);
    /// `1 / d` for every lane, correctly rounded.
    fn recip(self, d: &[f32; W]) -> [f32; W];
    /// Bit `i` set where ray `i` is valid, as [`Ray::is_valid`] decides: every origin and
    /// direction component finite (`|x| < inf`), some direction component non-zero
    /// (`|d| > 0`), `0 <= tnear < inf` and `tnear <= tfar`.
    fn valid(self, rays: &PacketRays<W>) -> u32;
    /// The interval of every lane inside `bounds` (ray `i` from `origin[_][i]` with
    /// `inv[_][i] = 1 / direction`, over `(tnear[i], tfar[i]]`), widened as `clip_root`
    /// widens it: with `(near, far)` the lane's [`crate::geometry::Aabb::slabs`] (whose axes
    /// combine as `max(max(x, y), z)` and `min(min(x, y), z)` with `a > b ? a : b` and
    /// `a < b ? a : b`), `lo = max(near, tnear) * down` and `hi = min(far, tfar) * up`; then
    /// `(lo * down, hi * up)`, with bit `i` set where `lo <= hi`.
    fn clip(self, bounds: &Aabb, rays: &PacketRays<W>, down: f32, up: f32) -> ([f32; W], [f32; W], u32);
}

/// [`PacketSteps`] one lane after another: for any target and any packet width.
#[derive(Clone, Copy, Debug, Default)]
pub struct ScalarSteps;

impl<const W: usize> PacketSteps<W> for ScalarSteps {
    #[inline(always)]
    fn planes(self, split: f32, origin: &[f32; W], inv: &[f32; W]) -> [f32; W] {
        std::array::from_fn(|i| (split - origin[i]) * inv[i])
    }
    #[inline(always)]
    fn lt(self, a: &[f32; W], b: &[f32; W]) -> u32 {
        lanes_where::<W>(|i| a[i] < b[i])
    }
    #[inline(always)]
    fn le(self, a: &[f32; W], b: &[f32; W]) -> u32 {
        lanes_where::<W>(|i| a[i] <= b[i])
    }
    #[inline(always)]
    fn cut(self, t: &[f32; W], down: f32, up: f32, tmin: &[f32; W], tmax: &[f32; W]) -> ([f32; W], [f32; W]) {
        let enter = std::array::from_fn(|i| if t[i] * down > tmin[i] { t[i] * down } else { tmin[i] });
        let exit = std::array::from_fn(|i| {
            let t_exit = t[i] * up;
            let kept = if t_exit < tmax[i] { t_exit } else { tmax[i] };
            if t[i] <= 0.0 { tmax[i] } else { kept }
        });
        (enter, exit)
    }
    #[inline(always)]
    fn recip(self, d: &[f32; W]) -> [f32; W] {
        d.map(|d| 1.0 / d)
    }
    #[inline(always)]
    fn valid(self, rays: &PacketRays<W>) -> u32 {
        lanes_where::<W>(|i| {
            let at = |a: &[[f32; W]; 3]| Vec3::new(a[0][i], a[1][i], a[2][i]);
            let ray = Ray::segment(at(&rays.origin), at(&rays.dir), rays.tnear[i], rays.tfar[i]);
            ray.is_valid()
        })
    }
    #[inline(always)]
    fn clip(self, bounds: &Aabb, rays: &PacketRays<W>, down: f32, up: f32) -> ([f32; W], [f32; W], u32) {
        let lane = |i: usize| {
            let at = |a: &[[f32; W]; 3]| Vec3::new(a[0][i], a[1][i], a[2][i]);
            let (near, far) = bounds.slabs(at(&rays.origin), at(&rays.inv));
            let lo = if near > rays.tnear[i] { near } else { rays.tnear[i] } * down;
            let hi = if far < rays.tfar[i] { far } else { rays.tfar[i] } * up;
            (lo * down, hi * up, lo <= hi)
        };
        let each: [(f32, f32, bool); W] = std::array::from_fn(lane);
        (each.map(|e| e.0), each.map(|e| e.1), lanes_where::<W>(|i| each[i].2))
    }
}

/// Traces the lanes of `rays` set in `active` whose rays are valid (see [`Ray::is_valid`]; the
/// others are skipped) through `tree`; `leaves` tests the lanes that reach a leaf, each lane
/// meeting its leaves front to back, as [`super::traverse`] would for `rays[i]` alone.
/// Returns the lanes that found a hit. `W` is at most 32. `steps` computes the lanes' plane
/// distances and comparisons at each node. Every lane keeps its interval widened as the
/// single-ray kernel does.
#[inline(always)]
pub fn traverse_packet<S: PacketSteps<W>, L: PacketLeaves<W>, const W: usize, const ANY_HIT: bool>(
    steps: S,
    tree: &KdTree,
    rays: &[Ray; W],
    active: u32,
    leaves: &mut L,
) -> u32 {
    const { assert!(W <= 32, "lane masks are 32 bits") };
    // All lanes at once, in vectors (validity, and `clip_root` of each valid lane; the other
    // lanes' values are never read): lane by lane, the clip cost about a tenth of
    // kdrtIntersect8 and the validity check as much again.
    let packet = PacketRays::new(steps, rays);
    let (mut tmin, mut tmax, inside) = steps.clip(&tree.bounds, &packet, WIDEN_DOWN, WIDEN_UP);
    let mut active = active & steps.valid(&packet) & inside;
    let PacketRays { origin, dir, inv, mut tfar, .. } = packet;
    let nodes = tree.nodes.as_slice();
    // Not zeroed first: for 16 lanes the stack is 17 KiB.
    let mut stack = ArrayVec::<Entry<W>, PACKET_STACK_CAPACITY>::new();
    let mut node_index = 0usize;
    let (mut found, mut done) = (0u32, 0u32);
    loop {
        let node = nodes[node_index];
        if active != 0 && !node.is_leaf() {
            let (axis, split, child) = (node.axis(), node.split(), node.first_child());
            let (o, d) = (&origin[axis], &dir[axis]);
            let t_plane = steps.planes(split, o, &inv[axis]);
            let splits = [split; W];
            // The near side of each lane, as the single-ray kernel decides it.
            let below = active & below_first(steps.lt(o, &splits), steps.le(o, &splits), steps.le(d, &[0.0; W]));
            if below != 0 && below != active {
                // Lanes disagree on the near child: finish the lanes below first, the others later.
                stack.push(Entry { node: node_index as u32, active: active & !below, tmin, tmax });
                active = below;
                continue;
            }
            let (near, far) = near_far(child, below != 0);
            let near_only = steps.lt(&tmax, &t_plane) | steps.le(&t_plane, &[0.0; W]);
            let far_only = !near_only & steps.lt(&t_plane, &tmin);
            let (to_near, to_far) = (active & !far_only, active & !near_only);
            if to_far == 0 {
                (node_index, active) = (near, to_near);
            } else if to_near == 0 {
                (node_index, active) = (far, to_far);
            } else {
                // The lanes that need both children cut their interval at the plane, as the
                // single-ray kernel does (a ray lying in the plane gives a NaN t_plane and keeps
                // its whole interval). The cut runs on every lane, in vectors, without a mask:
                // the far child's other lanes are far-only (0 < t_plane < tmin, so the widened
                // entry stays below tmin) and the near child's other lanes near-only (t_plane
                // <= 0, which the cut leaves alone, or tmax < t_plane below the widened exit),
                // so every lane that goes on keeps its interval; the others are never read.
                // Against the lane loop with a select per lane: see the commit message.
                let (entry_tmin, cut_tmax) = steps.cut(&t_plane, WIDEN_DOWN_TWICE, WIDEN_UP_TWICE, &tmin, &tmax);
                stack.push(Entry { node: far as u32, active: to_far, tmin: entry_tmin, tmax });
                (node_index, active, tmax) = (near, to_near, cut_tmax);
            }
            continue;
        }
        if node.is_leaf() && node.count() > 0 {
            let hit = leaves.intersect::<ANY_HIT>(node.first_index(), node.count(), active, rays, &mut tfar);
            found |= hit;
            // A closest hit inside the lane's cell ends the lane: later cells are farther.
            done |= if ANY_HIT { hit } else { hit & steps.le(&tfar, &tmax) };
        }
        loop {
            let Some(entry) = stack.pop() else {
                return found;
            };
            let resumed = entry.active & !done & steps.le(&entry.tmin, &tfar);
            if resumed != 0 {
                (node_index, active, tmin, tmax) = (entry.node as usize, resumed, entry.tmin, entry.tmax);
                break;
            }
        }
    }
}
