//! The 1:W ray/triangle test, written once over [`Lanes`], and the default layout's [`Traced`]
//! (its packed leaves are `leaves.rs`'s).
//!
//! The arithmetic is [`PreparedTriangle::intersect`]'s, operation for operation and in the same
//! order (so every lane computes the scalar test's bits): `c = p0 - o`, `r = c x d`,
//! `den = Ng . d`, the sign of `den` folded into `u`, `v` and `t` by flipping sign bits (exact,
//! like the scalar multiply by -1), the inside test on the scaled barycentrics, and only when
//! a lane survives, a correctly rounded division. Within a leaf, the closest hit wins and among
//! equal distances the later reference, as in the scalar loop (which accepts `t <= tfar`).
//!
//! [`PreparedTriangle::intersect`]: crate::geometry::PreparedTriangle::intersect

use super::lanes::{Lanes, SIGN_BIT};
use super::leaves::Traced;
use super::pack::Group;
use crate::geometry::Ray;

/// The ray's components in every lane, made once per query.
#[derive(Clone, Copy)]
pub struct RayLanes<F> {
    origin: [F; 3],
    dir: [F; 3],
    tnear: F,
    mask: u32,
}

impl<F: Copy> RayLanes<F> {
    /// `ray` splatted with `lanes`.
    #[inline(always)]
    pub fn new<L: Lanes<W, F = F>, const W: usize>(lanes: L, ray: &Ray) -> Self {
        let splat = |v: glam::Vec3| [lanes.splat(v.x), lanes.splat(v.y), lanes.splat(v.z)];
        RayLanes { origin: splat(ray.origin), dir: splat(ray.direction), tnear: lanes.splat(ray.tnear), mask: ray.mask }
    }
}

/// A hit in one lane of a group.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LaneHit {
    /// The lane.
    pub lane: usize,
    /// Ray parameter.
    pub t: f32,
    /// Barycentric `u`.
    pub u: f32,
    /// Barycentric `v`.
    pub v: f32,
}

/// `a . b` as glam computes it: `(a.x b.x + a.y b.y) + a.z b.z`.
#[inline(always)]
fn dot<L: Lanes<W>, const W: usize>(l: L, a: [L::F; 3], b: [L::F; 3]) -> L::F {
    l.add(l.add(l.mul(a[0], b[0]), l.mul(a[1], b[1])), l.mul(a[2], b[2]))
}

/// The three axes of `a`, loaded.
#[inline(always)]
fn load3<L: Lanes<W>, const W: usize>(l: L, a: &[[f32; W]; 3]) -> [L::F; 3] {
    [l.load(&a[0]), l.load(&a[1]), l.load(&a[2])]
}

/// Tests one ray against the `W` triangles of `group` over `(tnear, tfar]`. Returns the
/// closest hit (the last lane among equal distances) or, with `ANY_HIT`, the first lane hit.
#[inline(always)]
pub fn intersect_group<L: Lanes<W>, const W: usize, const ANY_HIT: bool>(
    l: L,
    group: &Group<W>,
    ray: &RayLanes<L::F>,
    tfar: f32,
) -> Option<LaneHit> {
    let [dx, dy, dz] = ray.dir;
    let p0 = load3(l, &group.p0);
    let c = [l.sub(p0[0], ray.origin[0]), l.sub(p0[1], ray.origin[1]), l.sub(p0[2], ray.origin[2])];
    // r = c x d, with glam's operand order.
    let r = [
        l.sub(l.mul(c[1], dz), l.mul(dy, c[2])),
        l.sub(l.mul(c[2], dx), l.mul(dz, c[0])),
        l.sub(l.mul(c[0], dy), l.mul(dx, c[1])),
    ];
    let ng = load3(l, &group.ng);
    let (e1, e2) = (load3(l, &group.e1), load3(l, &group.e2));
    let den = dot(l, ng, ray.dir);
    let sign = l.sign_bits(den);
    let abs_den = l.xor(den, sign);
    let u_scaled = l.xor(dot(l, e2, r), sign);
    // v = -(e1 . r) * sign: flip the sign bit once more.
    let v_scaled = l.xor(dot(l, e1, r), l.xor(sign, l.splat(f32::from_bits(SIGN_BIT))));
    let zero = l.splat(0.0);
    let inside = l.and(
        l.and(l.gt(abs_den, zero), l.ge(u_scaled, zero)),
        l.and(l.ge(v_scaled, zero), l.le(l.add(u_scaled, v_scaled), abs_den)),
    );
    let candidates = l.bits(inside) & l.mask_bits(&group.mask, ray.mask);
    if candidates == 0 {
        return None;
    }
    let inv_den = l.div(l.splat(1.0), abs_den);
    let t = l.mul(l.xor(dot(l, ng, c), sign), inv_den);
    let in_segment = l.and(l.gt(t, ray.tnear), l.le(t, l.splat(tfar)));
    let mut hits = candidates & l.bits(in_segment);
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
    let inv_den = l.store(inv_den)[lane];
    Some(LaneHit { lane, t: t[lane], u: l.store(u_scaled)[lane] * inv_den, v: l.store(v_scaled)[lane] * inv_den })
}

impl<const W: usize> Traced<W> for Group<W> {
    type Prepared<F> = RayLanes<F>;
    const ROBUST: bool = false;

    #[inline(always)]
    fn prepare<L: Lanes<W>>(lanes: L, ray: &Ray) -> RayLanes<L::F> {
        RayLanes::new(lanes, ray)
    }

    #[inline(always)]
    fn intersect<L: Lanes<W>, const ANY_HIT: bool>(
        &self,
        lanes: L,
        ray: &RayLanes<L::F>,
        tfar: f32,
    ) -> Option<LaneHit> {
        intersect_group::<L, W, ANY_HIT>(lanes, self, ray, tfar)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::PreparedTriangle;
    use crate::scene::LeafTriangle;
    use crate::simd::testing::{PathCheck, every_path, lane_bits, scalar_bits, scalar_leaf};
    use crate::workload::SplitMix64;
    use glam::Vec3;

    fn point(rng: &mut SplitMix64) -> Vec3 {
        Vec3::new(rng.next_signed_f32(), rng.next_signed_f32(), rng.next_signed_f32())
    }

    /// Random triangles around the origin, some degenerate, some sharing the plane of others.
    fn triangles(rng: &mut SplitMix64, n: usize) -> Vec<LeafTriangle> {
        (0..n)
            .map(|i| {
                let p0 = point(rng);
                let p1 = if i % 7 == 3 { p0 } else { point(rng) };
                let p2 = point(rng);
                let mask = if i % 5 == 4 { 2 } else { u32::MAX };
                LeafTriangle { triangle: PreparedTriangle::new(p0, p1, p2), geom_id: 0, prim_id: i as u32, mask }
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
                let ray_lanes = RayLanes::new(lanes, &ray);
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
