//! The default 1:W ray/triangle test, written once over [`Lanes`], and the default layout's
//! [`GroupTest`].
//!
//! The arithmetic is [`Triangle::intersect_sheared`]'s, operation for operation and in the same
//! order (so every lane computes the scalar test's bits): each vertex sheared into the frame of
//! the [`ShearedRay`] (made once per query), the edge functions `U`, `V`, `W`, the inside test
//! on their smallest and largest (`minps`/`maxps` are the scalar `min2`/`max2`), and only when a
//! lane survives, `det` and the plane distance `t` (a correctly rounded division), then
//! `1 / det` for the lane reported. Within a leaf, the closest hit wins and among equal
//! distances the later reference, as in the scalar loop (which accepts `t <= tfar`).
//!
//! [`Triangle::intersect_sheared`]: crate::geometry::Triangle::intersect_sheared

use super::lanes::Lanes;
use super::pack::{Group, GroupTest, LaneHit, Packed};
use super::packet_leaf::PacketGroupLeaves;
use super::packet_steps::LaneSteps;
use crate::geometry::{Hit, Ray, ShearedRay};
use crate::kdtree::{self, KdTree};

/// One vertex of every lane in the ray's sheared frame.
#[derive(Clone, Copy)]
struct Sheared<F> {
    x: F,
    y: F,
    /// `(p - o)[kx]`, `(p - o)[ky]`, before the shear.
    dx: F,
    dy: F,
    /// `(p - o)[kz]`, the unscaled depth.
    along: F,
}

/// The scalar test's shear of vertex `p` of every lane in the frame of axes `KX`, `KY`, `KZ`
/// (the depth left unscaled).
#[inline(always)]
fn shear<L: Lanes<W>, const W: usize, const KX: usize, const KY: usize, const KZ: usize>(
    l: L,
    ray: &ShearedRay,
    p: &[[f32; W]; 3],
) -> Sheared<L::F> {
    let o = ray.origin.map(|x| l.splat(x));
    let along = l.sub(l.load(&p[KZ]), o[KZ]);
    let (ax, ay) = (l.sub(l.load(&p[KX]), o[KX]), l.sub(l.load(&p[KY]), o[KY]));
    Sheared {
        x: l.sub(ax, l.mul(l.splat(ray.shear[0]), along)),
        y: l.sub(ay, l.mul(l.splat(ray.shear[1]), along)),
        dx: ax,
        dy: ay,
        along,
    }
}

/// Tests one ray against the `W` triangles of `group` over `(tnear, tfar]`. Returns the
/// closest hit (the last lane among equal distances) or, with `ANY_HIT`, the first lane hit.
#[inline(always)]
pub fn intersect_group<L: Lanes<W>, const W: usize, const ANY_HIT: bool>(
    l: L,
    group: &Group<W>,
    ray: &ShearedRay,
    tfar: f32,
) -> Option<LaneHit> {
    intersect_group_excluding::<L, W, ANY_HIT>(l, group, ray, tfar, 0)
}

/// [`intersect_group`] with the lanes of `exclude` left out (those a filter refused).
#[inline(always)]
pub fn intersect_group_excluding<L: Lanes<W>, const W: usize, const ANY_HIT: bool>(
    l: L,
    group: &Group<W>,
    ray: &ShearedRay,
    tfar: f32,
    exclude: u32,
) -> Option<LaneHit> {
    match ray.kz {
        0 => intersect_in_frame::<L, W, ANY_HIT, 1, 2, 0>(l, group, ray, tfar, exclude),
        1 => intersect_in_frame::<L, W, ANY_HIT, 2, 0, 1>(l, group, ray, tfar, exclude),
        _ => intersect_in_frame::<L, W, ANY_HIT, 0, 1, 2>(l, group, ray, tfar, exclude),
    }
}

/// [`intersect_group`] in the ray's frame of axes `KX`, `KY`, `KZ`.
#[inline(always)]
fn intersect_in_frame<
    L: Lanes<W>,
    const W: usize,
    const ANY_HIT: bool,
    const KX: usize,
    const KY: usize,
    const KZ: usize,
>(
    l: L,
    group: &Group<W>,
    ray: &ShearedRay,
    tfar: f32,
    exclude: u32,
) -> Option<LaneHit> {
    let sheared = |p| shear::<L, W, KX, KY, KZ>(l, ray, p);
    let (a, b, c) = (sheared(&group.p[0]), sheared(&group.p[1]), sheared(&group.p[2]));
    let u = l.sub(l.mul(c.x, b.y), l.mul(c.y, b.x));
    let v = l.sub(l.mul(a.x, c.y), l.mul(a.y, c.x));
    let w = l.sub(l.mul(b.x, a.y), l.mul(b.y, a.x));
    let (lo, hi) = (l.min(l.min(u, v), w), l.max(l.max(u, v), w));
    let zero = l.splat(0.0);
    let outside = l.bits(l.and(l.lt(lo, zero), l.gt(hi, zero)));
    let inside = !outside & l.mask_bits(&group.mask, ray.mask) & !exclude;
    if inside == 0 {
        return None;
    }
    let det = l.add(l.add(u, v), w);
    let candidates = inside & l.bits(l.gt(l.abs(det), zero));
    let ng = [l.load(&group.ng[KX]), l.load(&group.ng[KY]), l.load(&group.ng[KZ])];
    let frame_dot = |x: L::F, y: L::F, z: L::F| l.add(l.add(l.mul(ng[0], x), l.mul(ng[1], y)), l.mul(ng[2], z));
    let den = frame_dot(l.splat(ray.dir[KX]), l.splat(ray.dir[KY]), l.splat(ray.dir[KZ]));
    let t = l.div(frame_dot(a.dx, a.dy, a.along), den);
    let in_segment = l.and(l.gt(t, l.splat(ray.tnear)), l.le(t, l.splat(tfar)));
    let mut hits = candidates & l.bits(in_segment) & l.bits(l.gt(l.abs(den), zero));
    if hits == 0 {
        return None;
    }
    let t = l.store(t);
    let mut lane = hits.trailing_zeros() as usize;
    if !ANY_HIT {
        hits &= hits - 1;
        while hits != 0 {
            let next = hits.trailing_zeros() as usize;
            if t[next] <= t[lane] {
                lane = next;
            }
            hits &= hits - 1;
        }
    }
    // The scalar test's `1 / det`, for the one lane reported only (a vector division would
    // cost every group with a lane in the segment).
    let inv = 1.0 / l.store(det)[lane];
    Some(LaneHit { lane, t: t[lane], u: l.store(v)[lane] * inv, v: l.store(w)[lane] * inv })
}

impl<const W: usize> GroupTest<W> for Group<W> {
    type Ray = ShearedRay;

    #[inline(always)]
    fn group(&self) -> &Group<W> {
        self
    }

    #[inline(always)]
    fn intersect<L: Lanes<W>, const ANY_HIT: bool>(
        &self,
        lanes: L,
        ray: &ShearedRay,
        tfar: f32,
        exclude: u32,
    ) -> Option<LaneHit> {
        intersect_group_excluding::<L, W, ANY_HIT>(lanes, self, ray, tfar, exclude)
    }

    /// Packets test each triangle against all their lanes at once ([`PacketGroupLeaves`]).
    #[inline(always)]
    fn trace_packet<L: Lanes<W>, const P: usize, const ANY_HIT: bool>(
        lanes: L,
        tree: &KdTree,
        groups: &Packed<Self>,
        rays: &[Ray; P],
        active: u32,
    ) -> [Option<Hit>; P] {
        let mut leaves = PacketGroupLeaves::new(lanes, groups, rays);
        kdtree::traverse_packet::<_, _, P, ANY_HIT>(LaneSteps::<L, W>(lanes), tree, rays, active, &mut leaves);
        leaves.hits
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{LeafTriangle, Ray, Triangle};
    use crate::rng::SplitMix64;
    use crate::simd::testing::{PathCheck, every_path, lane_bits, point, scalar_bits, scalar_leaf};

    /// Random triangles around the origin, some degenerate, some sharing the plane of others.
    fn triangles(rng: &mut SplitMix64, n: usize) -> Vec<LeafTriangle> {
        (0..n)
            .map(|i| {
                let p0 = point(rng);
                let p1 = if i % 7 == 3 { p0 } else { point(rng) };
                let p2 = point(rng);
                let mask = if i % 5 == 4 { 2 } else { u32::MAX };
                LeafTriangle { triangle: Triangle::new(p0, p1, p2), geom_id: 0, prim_id: i as u32, mask }
            })
            .collect()
    }

    /// Each path agrees with the scalar test bit for bit on random groups and rays.
    struct AgreesWithScalar;

    impl PathCheck for AgreesWithScalar {
        fn check<L: Lanes<W>, const W: usize>(&self, lanes: L) {
            let mut rng = SplitMix64::new(42 + W as u64);
            let mut hits = 0;
            for round in 0..4000 {
                let tris = triangles(&mut rng, 1 + round % W);
                let group = Group::<W>::pack(&tris);
                let target = point(&mut rng) * 0.5;
                let origin = point(&mut rng) * 3.0;
                let mut ray =
                    Ray::segment(origin, target - origin, 0.0, if round % 3 == 0 { 0.9 } else { f32::INFINITY });
                ray.mask = if round % 4 == 0 { 1 } else { u32::MAX };
                let ray_lanes = ShearedRay::new(&ray);
                for any in [false, true] {
                    let got = if any {
                        intersect_group::<L, W, true>(lanes, &group, &ray_lanes, ray.tfar)
                    } else {
                        intersect_group::<L, W, false>(lanes, &group, &ray_lanes, ray.tfar)
                    };
                    let want = scalar_leaf(
                        &ray,
                        any,
                        tris.len(),
                        |i| tris[i].mask,
                        |i, tfar| tris[i].triangle.intersect(ray.origin, ray.direction, ray.tnear, tfar),
                    );
                    let got = lane_bits(got);
                    assert_eq!(got, scalar_bits(want), "W = {W}, round {round}, any hit {any}");
                    hits += usize::from(got.is_some());
                }
            }
            assert!(hits > 1000, "the test rays must hit often ({hits} hits)");
        }
    }

    #[test]
    fn every_path_agrees_with_scalar() {
        every_path(&AgreesWithScalar);
    }
}
