//! The 1:W watertight test of robust mode, written once over [`Lanes`], and robust scenes'
//! groups, [`RobustGroup`]: the default [`Group`] layout (which holds the exact vertices)
//! traced with this test (the traversal's leaves for them are `crate::simd::GroupLeaves`).
//!
//! Every lane computes what [`RobustRay::intersect`] computes in `f32`, operation for
//! operation and in the same order (no fused multiply-add; `max`/`min` are `maxps`/`minps`,
//! which are the scalar test's `if a > b { a } else { b }`), and takes the same decision at
//! each of its checks: a definite miss, a lane in doubt, or the `f32` hit. A lane the scalar
//! test would send to the `f64` path (values out of the bounds' range, an edge function or
//! `|det|` within its error bound, a distance known too loosely) is handed to the scalar
//! [`RobustRay::intersect`] itself, so the `f64` fallback stays one code path. The per-ray
//! shear (`kx`, `ky`, `kz`, `Sx`, `Sy`, `Sz`) is [`RobustRay::new`]'s, once per query.
//!
//! The scalar leaf loop tests triangles in order, each against the `tfar` lowered by the hits
//! before it; the watertight acceptance `T <= tfar |det|` is not a function of the divided `t`
//! alone, so the lanes are tested against the group's `tfar` (a superset: the checks are
//! monotone in `tfar`) and then walked in lane order, each re-checked against the running
//! `tfar` with the scalar test's own comparisons. The answer is the scalar loop's, bit for bit.

use super::RobustRay;
use super::bounds::{
    BOUND_SAFETY, DET_OVER_EDGE_ERROR, EDGE_TO_DISTANCE, GAMMA_DEPTH, GAMMA_EDGE, GAMMA_SHEAR, MAX_RELATIVE_ERROR,
    SAFE_MAX, SAFE_MIN,
};
use crate::geometry::{Hit, TriangleHit};
use crate::simd::{Group, GroupTest, LaneGroup, LaneHit, Lanes, SIGN_BIT, TriangleSource};
use std::ops::Range;

/// A robust scene's group of `W` lanes: the default layout, tested with the watertight test.
#[repr(transparent)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RobustGroup<const W: usize>(pub Group<W>);

// SAFETY: a transparent wrapper of `Group<W>`, which is `Zeroable`.
unsafe impl<const W: usize> bytemuck::Zeroable for RobustGroup<W> {}
// SAFETY: a transparent wrapper of `Group<W>`, which is `Pod`.
unsafe impl<const W: usize> bytemuck::Pod for RobustGroup<W> {}

impl<const W: usize> LaneGroup for RobustGroup<W> {
    const WIDTH: usize = W;

    const EMPTY: RobustGroup<W> = RobustGroup(Group::EMPTY);

    #[inline]
    fn fill(&mut self, source: impl TriangleSource, refs: Range<usize>) {
        self.0.write_refs(source, refs);
    }

    #[inline(always)]
    fn hit(&self, h: LaneHit) -> Hit {
        self.0.hit(h)
    }
}

/// One vertex of every lane in the ray's sheared frame.
#[derive(Clone, Copy)]
struct Sheared<F> {
    x: F,
    y: F,
    z: F,
    /// `(p - o)[kz]`, before the scaling by `Sz`.
    along: F,
}

/// The scalar `shear`: `x = (p - o)[kx] - Sx (p - o)[kz]`, `y` likewise, `z = Sz (p - o)[kz]`.
#[inline(always)]
fn shear<L: Lanes<W>, const W: usize>(l: L, ray: &RobustRay, p: &[[f32; W]; 3]) -> Sheared<L::F> {
    let a = |axis: usize, o: f32| l.sub(l.load(&p[axis]), l.splat(o));
    let o = &ray.frame_origin;
    let (ax, ay, along) = (a(ray.kx, o[0]), a(ray.ky, o[1]), a(ray.kz, o[2]));
    let [sx, sy, sz] = [ray.sx, ray.sy, ray.sz].map(|x| l.splat(x));
    Sheared { x: l.sub(ax, l.mul(sx, along)), y: l.sub(ay, l.mul(sy, along)), z: l.mul(sz, along), along }
}

/// `-a`, exactly (the sign bit flipped).
#[inline(always)]
fn neg<L: Lanes<W>, const W: usize>(l: L, a: L::F) -> L::F {
    l.xor(a, l.splat(f32::from_bits(SIGN_BIT)))
}

/// The scalar `max_abs`: `max2(max2(|a|, |b|), |c|)`.
#[inline(always)]
fn max_abs<L: Lanes<W>, const W: usize>(l: L, a: L::F, b: L::F, c: L::F) -> L::F {
    l.max(l.max(l.abs(a), l.abs(b)), l.abs(c))
}

/// Bit `i` set when `lo <= a <= hi` in lane `i` (`RangeInclusive::contains`; false for NaN).
#[inline(always)]
fn within<L: Lanes<W>, const W: usize>(l: L, a: L::F, lo: f32, hi: f32) -> u32 {
    l.bits(l.ge(a, l.splat(lo))) & l.bits(l.le(a, l.splat(hi)))
}

/// What the `f32` part of the watertight test decided for each lane of a group.
#[derive(Clone, Copy, Debug)]
pub struct LaneDecisions<const W: usize> {
    /// Lanes the scalar test sends to the `f64` path (live lanes only).
    pub doubt: u32,
    /// Lanes hit in `f32` over `[tnear, tfar]` of the group's `tfar` (and `t > 0`).
    pub hit: u32,
    /// For the hit lanes: `T` with the sign of `det` folded in.
    pub t_signed: [f32; W],
    /// `|det|`.
    pub abs_det: [f32; W],
    /// `T / det`.
    pub t: [f32; W],
    /// `V / det`.
    pub u: [f32; W],
    /// `W / det`.
    pub v: [f32; W],
}

/// The `f32` part of the watertight test of `ray` against every live lane of `group` (mask
/// matching the ray's, not in `exclude`) over `[tnear, tfar]`: which lanes are in doubt, which are hit and with
/// what. Every check is the scalar test's, in its order.
#[inline(always)]
pub fn decide<L: Lanes<W>, const W: usize>(
    l: L,
    group: &Group<W>,
    ray: &RobustRay,
    tfar: f32,
    exclude: u32,
) -> LaneDecisions<W> {
    let mut out = LaneDecisions {
        doubt: 0,
        hit: 0,
        t_signed: [0.0; W],
        abs_det: [0.0; W],
        t: [0.0; W],
        u: [0.0; W],
        v: [0.0; W],
    };
    let live = l.mask_bits(&group.mask, ray.mask) & !exclude;
    if live == 0 {
        return out;
    }
    let (a, b, c) = (shear(l, ray, &group.p[0]), shear(l, ray, &group.p[1]), shear(l, ray, &group.p[2]));
    let u = l.sub(l.mul(c.x, b.y), l.mul(c.y, b.x));
    let v = l.sub(l.mul(a.x, c.y), l.mul(a.y, c.x));
    let w = l.sub(l.mul(b.x, a.y), l.mul(b.y, a.x));
    let det = l.add(l.add(u, v), w);
    let (max_x, max_y) = (max_abs(l, a.x, b.x, c.x), max_abs(l, a.y, b.y, c.y));
    let xy = l.mul(max_x, max_y);
    let abs_det = l.abs(det);
    let in_range = l.bits(l.lt(abs_det, l.splat(f32::INFINITY))) & within(l, xy, SAFE_MIN, SAFE_MAX);
    let max_along = max_abs(l, a.along, b.along, c.along);
    let gamma_shear = l.splat(GAMMA_SHEAR);
    let err_x = l.mul(gamma_shear, l.add(max_x, max_along));
    let err_y = l.mul(gamma_shear, l.add(max_y, max_along));
    let sum = l.add(l.add(l.mul(l.splat(GAMMA_EDGE), xy), l.mul(max_x, err_y)), l.mul(max_y, err_x));
    let err_e = l.mul(l.splat(BOUND_SAFETY * 2.0), sum);
    let neg_err_e = neg(l, err_e);
    let (lo, hi) = (l.min(l.min(u, v), w), l.max(l.max(u, v), w));
    let miss = l.bits(l.lt(lo, neg_err_e)) & l.bits(l.gt(hi, err_e));
    let sure = l.bits(l.gt(lo, err_e)) | l.bits(l.lt(hi, neg_err_e));
    let decided = live & in_range & !miss;
    out.doubt = (live & !in_range) | (decided & !sure);
    let mut rest = decided & sure;
    if rest == 0 {
        return out;
    }
    let t_scaled = l.add(l.add(l.mul(u, a.z), l.mul(v, b.z)), l.mul(w, c.z));
    let abs_t = l.abs(t_scaled);
    let safe = within(l, abs_det, SAFE_MIN, SAFE_MAX) & within(l, abs_t, SAFE_MIN, SAFE_MAX);
    let det_known = l.bits(l.le(l.mul(l.splat(DET_OVER_EDGE_ERROR), err_e), abs_det));
    out.doubt |= rest & !(safe & det_known);
    rest &= safe & det_known;
    let z_min = l.min(l.min(a.z, b.z), c.z);
    let z_max = l.max(l.max(a.z, b.z), c.z);
    let weighted = l.add(l.add(l.mul(l.abs(u), l.abs(a.z)), l.mul(l.abs(v), l.abs(b.z))), l.mul(l.abs(w), l.abs(c.z)));
    let depth = l.add(l.mul(l.splat(2.0 * GAMMA_DEPTH), weighted), l.mul(l.splat(GAMMA_EDGE), abs_t));
    let err_t =
        l.add(l.mul(l.splat(BOUND_SAFETY), depth), l.mul(l.mul(l.splat(EDGE_TO_DISTANCE), err_e), l.sub(z_max, z_min)));
    // det is finite and non-zero here, so its sign bit is `det < 0`.
    let sign = l.sign_bits(det);
    let t_signed = l.xor(t_scaled, sign);
    if ray.tnear >= 0.0 {
        rest &= !l.bits(l.lt(t_signed, neg(l, err_t)));
    }
    let t_known = l.bits(l.le(err_t, l.mul(l.splat(MAX_RELATIVE_ERROR), abs_t)));
    out.doubt |= rest & !t_known;
    rest &= t_known;
    // The scalar `finish_f32`: the undivided check, then the divided one.
    let undivided = l.bits(l.gt(t_signed, l.splat(0.0))) & l.bits(l.le(t_signed, l.mul(l.splat(tfar), abs_det)));
    rest &= undivided;
    if rest == 0 {
        return out;
    }
    let inv = l.div(l.splat(1.0), det);
    let t = l.mul(t_scaled, inv);
    out.hit =
        rest & l.bits(l.gt(t, l.splat(0.0))) & l.bits(l.ge(t, l.splat(ray.tnear))) & l.bits(l.le(t, l.splat(tfar)));
    if out.hit != 0 {
        out.t_signed = l.store(t_signed);
        out.abs_det = l.store(abs_det);
        out.t = l.store(t);
        out.u = l.store(l.mul(v, inv));
        out.v = l.store(l.mul(w, inv));
    }
    out
}

/// The scalar watertight test of one lane (a lane in doubt: it takes the `f64` path).
#[inline(never)]
fn scalar_lane<const W: usize>(
    ray: &RobustRay,
    group: &Group<W>,
    lane: usize,
    tnear: f32,
    tfar: f32,
) -> Option<TriangleHit> {
    let [p0, p1, p2] = group.vertices(lane);
    ray.intersect(p0, p1, p2, tnear, tfar)
}

/// Tests one ray against the `W` triangles of `group` over `[tnear, tfar]`, with the answer
/// of the scalar leaf loop over them: the closest hit (the last lane among equal distances)
/// or, with `ANY_HIT`, the first lane hit.
#[inline(always)]
pub fn intersect_robust_group<L: Lanes<W>, const W: usize, const ANY_HIT: bool>(
    l: L,
    group: &Group<W>,
    ray: &RobustRay,
    tfar: f32,
    exclude: u32,
) -> Option<LaneHit> {
    let d = decide(l, group, ray, tfar, exclude);
    let mut todo = d.doubt | d.hit;
    let (mut tfar_now, mut best) = (tfar, None);
    while todo != 0 {
        let lane = todo.trailing_zeros() as usize;
        todo &= todo - 1;
        let found = if d.doubt & (1 << lane) != 0 {
            scalar_lane(ray, group, lane, ray.tnear, tfar_now)
        } else {
            // The tfar checks of `finish_f32` again, against the tfar lowered by earlier lanes.
            let lowered = tfar_now < tfar;
            let keep = !lowered || (d.t_signed[lane] <= tfar_now * d.abs_det[lane] && d.t[lane] <= tfar_now);
            keep.then_some(TriangleHit { t: d.t[lane], u: d.u[lane], v: d.v[lane] })
        };
        if let Some(h) = found {
            tfar_now = h.t;
            best = Some(LaneHit { lane, t: h.t, u: h.u, v: h.v });
            if ANY_HIT {
                break;
            }
        }
    }
    best
}

impl<const W: usize> GroupTest<W> for RobustGroup<W> {
    type Ray = RobustRay;

    #[inline(always)]
    fn group(&self) -> &Group<W> {
        &self.0
    }

    #[inline(always)]
    fn intersect<L: Lanes<W>, const ANY_HIT: bool>(
        &self,
        lanes: L,
        ray: &RobustRay,
        tfar: f32,
        exclude: u32,
    ) -> Option<LaneHit> {
        intersect_robust_group::<L, W, ANY_HIT>(lanes, &self.0, ray, tfar, exclude)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{LeafTriangle, Ray, Triangle};
    use crate::rng::SplitMix64;
    use crate::simd::testing::{PathCheck, every_path, lane_bits, scalar_bits, scalar_leaf};
    use glam::Vec3;

    /// Random groups of `W` triangles sharing vertices and edges (fans, strips, duplicates),
    /// of sizes 1e-3 to 1e3 translated up to 1e5, as in the scalar test's randomized check.
    fn group_triangles(r: &mut impl FnMut() -> f32, k: usize, n: usize) -> Vec<[Vec3; 3]> {
        let size = 10f32.powf(3.0 * r());
        let shift = Vec3::new(r(), r(), r()) * 10f32.powf(5.0 * r().abs());
        let mut point = || shift + Vec3::new(r(), r(), r()) * size;
        let mut tris: Vec<[Vec3; 3]> = vec![[point(), point(), point()]];
        while tris.len() < n {
            let last = tris[tris.len() - 1];
            let next = match (k + tris.len()) % 5 {
                0 => [last[0], last[2], point()],
                1 => [last[2], last[1], point()],
                2 => last,
                3 => [last[0], last[1], last[0].lerp(last[1], 0.5)],
                _ => [point(), point(), point()],
            };
            tris.push(next);
        }
        tris
    }

    /// The scalar robust leaf loop over `tris` (as `closest_in_leaf` runs it): lane and hit.
    fn scalar(ray: &RobustRay, tris: &[[Vec3; 3]], masks: &[u32], r: &Ray, any: bool) -> Option<(usize, TriangleHit)> {
        scalar_leaf(
            r,
            any,
            tris.len(),
            |i| masks[i],
            |i, tfar| {
                let p = tris[i];
                ray.intersect(p[0], p[1], p[2], r.tnear, tfar)
            },
        )
    }

    /// Each path agrees with the scalar watertight test bit for bit on random groups and rays
    /// aimed at, and a few ulps beside, their edges and vertices, including continued queries
    /// (`tnear` = a hit's `t`) and lanes the scalar test sends to `f64`.
    struct AgreesWithScalar;

    impl PathCheck for AgreesWithScalar {
        fn check<L: Lanes<W>, const W: usize>(&self, lanes: L) {
            let mut rng = SplitMix64::new(97 + W as u64);
            let mut r = move || rng.next_signed_f32();
            let (mut hits, mut doubts, mut near_edge) = (0, 0, 0);
            for k in 0..40_000 {
                let tris = group_triangles(&mut r, k, 1 + k % W);
                let masks: Vec<u32> = (0..tris.len()).map(|i| if (i + k) % 7 == 6 { 2 } else { u32::MAX }).collect();
                let leaf: Vec<LeafTriangle> = tris
                    .iter()
                    .zip(&masks)
                    .enumerate()
                    .map(|(i, (p, &mask))| LeafTriangle {
                        triangle: Triangle::new(p[0], p[1], p[2]),
                        geom_id: 3,
                        prim_id: i as u32,
                        mask,
                    })
                    .collect();
                let group = Group::<W>::pack(&leaf);
                let p = tris[(k / 3) % tris.len()];
                let size = (p[1] - p[0]).length().max((p[2] - p[0]).length());
                let o = p[0] + Vec3::new(r(), r(), r()) * size * 10f32.powf(2.0 * r());
                let (a, b) = (r().abs(), r().abs());
                let target = match k % 5 {
                    0 => p[0].lerp(p[1], a),
                    1 => p[k % 3],
                    2 => p[0].lerp(p[2], a) + Vec3::new(r(), r(), r()) * size * 1e-7,
                    3 => p[1].lerp(p[2], a),
                    _ => p[0] + (p[1] - p[0]) * a * (1.0 - b) + (p[2] - p[0]) * b,
                };
                near_edge += usize::from(k % 5 != 4);
                let tfar =
                    if k % 4 == 0 { (target - o).length() / (target - o).length().max(1e-30) } else { f32::INFINITY };
                let mut ray = Ray::segment(o, target - o, 0.0, tfar);
                ray.mask = if k % 6 == 0 { 1 } else { u32::MAX };
                let prepared = RobustRay::new(&ray);
                // A continued query from the scalar closest hit, half the time.
                if k % 2 == 1
                    && let Some((_, h)) = scalar(&prepared, &tris, &masks, &ray, false)
                {
                    ray.tnear = h.t;
                }
                let ray_lanes = RobustRay::new(&ray);
                doubts += decide(lanes, &group, &ray_lanes, ray.tfar, 0).doubt.count_ones();
                for any in [false, true] {
                    let got = if any {
                        intersect_robust_group::<L, W, true>(lanes, &group, &ray_lanes, ray.tfar, 0)
                    } else {
                        intersect_robust_group::<L, W, false>(lanes, &group, &ray_lanes, ray.tfar, 0)
                    };
                    let got = lane_bits(got);
                    let want = scalar_bits(scalar(&prepared, &tris, &masks, &ray, any));
                    assert_eq!(got, want, "W = {W}, case {k}, any hit {any}");
                    hits += usize::from(got.is_some());
                }
            }
            assert!(hits > 20_000, "the test rays must hit often ({hits} hits)");
            assert!(doubts > 20_000, "lanes in doubt must be exercised ({doubts})");
            assert!(near_edge > 30_000);
        }
    }

    #[test]
    fn every_path_agrees_with_scalar() {
        every_path(&AgreesWithScalar);
    }
}
