//! The default layout's N:1 leaf test for packets: each triangle of a leaf against all the
//! packet's lanes that reached it, the rays in vectors of the path's `W` lanes and the
//! triangle's values broadcast.
//!
//! The 1:W test fills a group's lanes with a leaf's triangles, and a kd-tree's leaves hold a
//! few triangles, so most lanes of a 16-lane group are padding; a coherent packet's lanes all
//! reach the same leaves, so testing one triangle against 8 or 16 rays keeps every lane busy.
//! Where few lanes reach a leaf (diverging rays, or a packet's last lanes), that costs more than
//! testing those lanes 1:W, so each leaf takes the way with fewer vector tests: `lanes x groups`
//! against `triangles x vectors of lanes`.
//!
//! Each lane computes exactly what [`Triangle::intersect_sheared`] computes for its ray (the
//! same operations in the same order, the ray's values now in the vector and the triangle's in
//! every lane), and within a leaf the triangles are taken in leaf order, a hit accepted at
//! `t <= tfar`: so the last of the nearest triangles wins, as in the 1:W test and the scalar
//! loop, and every lane's answer is its single ray's bit for bit. Lanes whose rays have
//! different largest direction axes (the frame of the shear) are tested frame by frame.
//!
//! [`Triangle::intersect_sheared`]: crate::geometry::Triangle::intersect_sheared

use super::lanes::Lanes;
use super::pack::{Group, GroupTest, LaneGroup, LaneHit, Packed};
use super::packet_steps::{packet_bits, vector};
use crate::geometry::{Hit, Ray, ShearedRay};
use crate::kdtree::PacketLeaves;

/// The rays of a packet of `P` prepared for the default test: each lane's [`ShearedRay`], and
/// its fields across the lanes.
struct PacketShear<const P: usize> {
    /// Each lane's ray, for the 1:W test.
    sheared: [ShearedRay; P],
    /// Origins, by world axis.
    origin: [[f32; P]; 3],
    /// Directions, by world axis.
    dir: [[f32; P]; 3],
    /// `Sx` and `Sy` of each lane's own frame.
    shear: [[f32; P]; 2],
    /// Starts of the segments.
    tnear: [f32; P],
    /// The rays' masks.
    mask: [u32; P],
    /// For each axis, the lanes whose largest direction component lies along it.
    frames: [u32; 3],
}

impl<const P: usize> PacketShear<P> {
    #[inline(always)]
    fn new(rays: &[Ray; P]) -> Self {
        let mut packet = PacketShear {
            sheared: [ShearedRay { kz: 0, origin: [0.0; 3], shear: [0.0; 2], dir: [0.0; 3], tnear: 0.0, mask: 0 }; P],
            origin: [[0.0; P]; 3],
            dir: [[0.0; P]; 3],
            shear: [[0.0; P]; 2],
            tnear: [0.0; P],
            mask: [0; P],
            frames: [0; 3],
        };
        for (i, ray) in rays.iter().enumerate() {
            let sheared = ShearedRay::new(ray);
            for axis in 0..3 {
                packet.origin[axis][i] = sheared.origin[axis];
                packet.dir[axis][i] = sheared.dir[axis];
            }
            (packet.shear[0][i], packet.shear[1][i]) = (sheared.shear[0], sheared.shear[1]);
            (packet.tnear[i], packet.mask[i]) = (sheared.tnear, sheared.mask);
            packet.frames[sheared.kz] |= 1 << i;
            packet.sheared[i] = sheared;
        }
        packet
    }
}

/// One vector of a packet's rays in the frame `KX`, `KY`, `KZ`: the lanes' values the test
/// reads, loaded once for a whole leaf.
#[derive(Clone, Copy)]
struct FrameRays<F> {
    /// Origin along `KX`, `KY`, `KZ`.
    o: [F; 3],
    /// Direction along `KX`, `KY`, `KZ`.
    d: [F; 3],
    /// `Sx`, `Sy`.
    s: [F; 2],
    tnear: F,
}

/// The leaves of one scene's default groups as a packet of `P` rays sees them, with the lanes'
/// hits.
pub struct PacketGroupLeaves<'a, L, const W: usize, const P: usize> {
    lanes: L,
    groups: &'a [Group<W>],
    rays: PacketShear<P>,
    /// The hit of each lane so far.
    pub hits: [Option<Hit>; P],
}

impl<'a, L: Lanes<W>, const W: usize, const P: usize> PacketGroupLeaves<'a, L, W, P> {
    /// The leaves `groups` for the rays `rays`, no lane hit yet.
    #[inline(always)]
    pub fn new(lanes: L, groups: &'a Packed<Group<W>>, rays: &[Ray; P]) -> Self {
        PacketGroupLeaves { lanes, groups: groups.groups.as_slice(), rays: PacketShear::new(rays), hits: [None; P] }
    }

    /// Vector `c` of the rays in the frame `K = [KX, KY, KZ]`.
    #[inline(always)]
    fn frame_rays(&self, k: [usize; 3], c: usize) -> FrameRays<L::F> {
        let l = self.lanes;
        let (origin, dir) = (&self.rays.origin, &self.rays.dir);
        FrameRays {
            o: [load(l, &origin[k[0]], c), load(l, &origin[k[1]], c), load(l, &origin[k[2]], c)],
            d: [load(l, &dir[k[0]], c), load(l, &dir[k[1]], c), load(l, &dir[k[2]], c)],
            s: [load(l, &self.rays.shear[0], c), load(l, &self.rays.shear[1], c)],
            tnear: load(l, &self.rays.tnear, c),
        }
    }

    /// The lanes of `active` one after another, each against the groups `groups` 1:W, as a single
    /// ray's leaf loop tests them; returns the lanes hit.
    #[inline(always)]
    fn intersect_lane_by_lane<const ANY_HIT: bool>(
        &mut self,
        groups: &[Group<W>],
        active: u32,
        tfar: &mut [f32; P],
    ) -> u32 {
        let mut found = 0;
        let mut each = active;
        while each != 0 {
            let i = each.trailing_zeros() as usize;
            each &= each - 1;
            for group in groups {
                if let Some(h) = group.intersect::<L, ANY_HIT>(self.lanes, &self.rays.sheared[i], tfar[i], 0) {
                    found |= 1 << i;
                    tfar[i] = h.t;
                    self.hits[i] = Some(group.hit(h));
                    if ANY_HIT {
                        break;
                    }
                }
            }
        }
        found
    }

    /// The lanes of `active` against the `count` triangles of `groups` N:1, frame by frame;
    /// returns the lanes hit.
    #[inline(always)]
    fn intersect_together<const ANY_HIT: bool>(
        &mut self,
        groups: &[Group<W>],
        count: usize,
        active: u32,
        tfar: &mut [f32; P],
    ) -> u32 {
        let frames = self.rays.frames;
        let mut found = 0;
        if active & frames[0] != 0 {
            found |= self.intersect_in_frame::<ANY_HIT, 1, 2, 0>(groups, count, active & frames[0], tfar);
        }
        if active & frames[1] != 0 {
            found |= self.intersect_in_frame::<ANY_HIT, 2, 0, 1>(groups, count, active & frames[1], tfar);
        }
        if active & frames[2] != 0 {
            found |= self.intersect_in_frame::<ANY_HIT, 0, 1, 2>(groups, count, active & frames[2], tfar);
        }
        found
    }

    /// The lanes of `active` (all with the frame `KX`, `KY`, `KZ`) against the `count` triangles
    /// of `groups`; returns the lanes hit.
    #[inline(always)]
    fn intersect_in_frame<const ANY_HIT: bool, const KX: usize, const KY: usize, const KZ: usize>(
        &mut self,
        groups: &[Group<W>],
        count: usize,
        active: u32,
        tfar: &mut [f32; P],
    ) -> u32 {
        let l = self.lanes;
        let zero = l.splat(0.0);
        let mut found = 0;
        for c in 0..P.div_ceil(W) {
            let shift = c * W;
            let mut live = packet_bits::<W>(active >> shift);
            if live == 0 {
                continue;
            }
            let r = self.frame_rays([KX, KY, KZ], c);
            let masks: [u32; W] = vector(&self.rays.mask, c);
            let mut far = l.load(&vector(tfar, c));
            'leaf: for (g, group) in groups.iter().enumerate() {
                for j in 0..W.min(count - g * W) {
                    let candidates = live & l.mask_bits(&masks, group.mask[j]);
                    if candidates == 0 {
                        continue;
                    }
                    let vertex = |v: usize| [group.p[v][KX][j], group.p[v][KY][j], group.p[v][KZ][j]];
                    let (ax, ay, to_p0) = shear(l, &r, vertex(0));
                    let (bx, by, _) = shear(l, &r, vertex(1));
                    let (cx, cy, _) = shear(l, &r, vertex(2));
                    let u = l.sub(l.mul(cx, by), l.mul(cy, bx));
                    let v = l.sub(l.mul(ax, cy), l.mul(ay, cx));
                    let w = l.sub(l.mul(bx, ay), l.mul(by, ax));
                    let (lo, hi) = (l.min(l.min(u, v), w), l.max(l.max(u, v), w));
                    let inside = candidates & !l.bits(l.and(l.lt(lo, zero), l.gt(hi, zero)));
                    if inside == 0 {
                        continue;
                    }
                    let det = l.add(l.add(u, v), w);
                    let ng = [group.ng[KX][j], group.ng[KY][j], group.ng[KZ][j]];
                    let den = frame_dot(l, ng, r.d);
                    let t = l.div(frame_dot(l, ng, to_p0), den);
                    let nonzero = l.and(l.gt(l.abs(det), zero), l.gt(l.abs(den), zero));
                    let in_segment = l.and(l.gt(t, r.tnear), l.le(t, far));
                    let hits = inside & l.bits(l.and(nonzero, in_segment));
                    if hits == 0 {
                        continue;
                    }
                    found |= hits << shift;
                    let (t, det, v, w) = (l.store(t), l.store(det), l.store(v), l.store(w));
                    let mut each = hits;
                    while each != 0 {
                        let i = each.trailing_zeros() as usize;
                        each &= each - 1;
                        // The scalar test's `1 / det`, lane by lane.
                        let inv = 1.0 / det[i];
                        let hit = LaneHit { lane: j, t: t[i], u: v[i] * inv, v: w[i] * inv };
                        tfar[shift + i] = t[i];
                        self.hits[shift + i] = Some(group.hit(hit));
                    }
                    if ANY_HIT {
                        live &= !hits;
                        if live == 0 {
                            break 'leaf;
                        }
                    } else {
                        far = l.load(&vector(tfar, c));
                    }
                }
            }
        }
        found
    }
}

/// Vector `c` of the packet row `row`. (Helpers, not closures, here and below: a closure may
/// stay a call compiled without the path's target features, its intrinsics calls too.)
#[inline(always)]
fn load<L: Lanes<W>, const W: usize, const P: usize>(l: L, row: &[f32; P], c: usize) -> L::F {
    l.load(&vector(row, c))
}

/// The vertex `p` in the frame of the rays `r`, as the 1:W test shears it: `x`, `y` and
/// `p - o` along the frame's axes.
#[inline(always)]
fn shear<L: Lanes<W>, const W: usize>(l: L, r: &FrameRays<L::F>, p: [f32; 3]) -> (L::F, L::F, [L::F; 3]) {
    let along = l.sub(l.splat(p[2]), r.o[2]);
    let (ax, ay) = (l.sub(l.splat(p[0]), r.o[0]), l.sub(l.splat(p[1]), r.o[1]));
    let x = l.sub(ax, l.mul(r.s[0], along));
    let y = l.sub(ay, l.mul(r.s[1], along));
    (x, y, [ax, ay, along])
}

/// `ng . x` summed in the frame's axis order, as the 1:W test sums it.
#[inline(always)]
fn frame_dot<L: Lanes<W>, const W: usize>(l: L, ng: [f32; 3], x: [L::F; 3]) -> L::F {
    let n = [l.splat(ng[0]), l.splat(ng[1]), l.splat(ng[2])];
    l.add(l.add(l.mul(n[0], x[0]), l.mul(n[1], x[1])), l.mul(n[2], x[2]))
}

/// The vectors of `W` lanes in which `active` has a lane.
#[inline(always)]
fn vectors_with<const W: usize>(active: u32) -> usize {
    let mut vectors = 0;
    let mut rest = active;
    while rest != 0 {
        vectors += 1;
        rest &= !(packet_bits::<W>(u32::MAX) << (rest.trailing_zeros() as usize / W * W));
    }
    vectors
}

impl<L: Lanes<W>, const W: usize, const P: usize> PacketLeaves<P> for PacketGroupLeaves<'_, L, W, P> {
    #[inline(always)]
    fn intersect<const ANY_HIT: bool>(
        &mut self,
        first: usize,
        count: usize,
        active: u32,
        _: &[Ray; P],
        tfar: &mut [f32; P],
    ) -> u32 {
        let groups = Packed::leaf(self.groups, first, count);
        if active.count_ones() as usize * groups.len() <= count * vectors_with::<W>(active) {
            self.intersect_lane_by_lane::<ANY_HIT>(groups, active, tfar)
        } else {
            self.intersect_together::<ANY_HIT>(groups, count, active, tfar)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{LeafTriangle, Triangle};
    use crate::rng::SplitMix64;
    use crate::simd::testing::{PathCheck, every_path, point, scalar_leaf};

    /// Rays in a packet.
    const P: usize = 16;

    /// A hit as bits: IDs, `t`, `u`, `v`, the normal.
    fn bits(hit: Option<Hit>) -> Option<[u32; 7]> {
        hit.map(|h| {
            [
                h.prim_id,
                h.t.to_bits(),
                h.u.to_bits(),
                h.v.to_bits(),
                h.ng.x.to_bits(),
                h.ng.y.to_bits(),
                h.ng.z.to_bits(),
            ]
        })
    }

    /// Both ways of testing a packet's leaf give every lane the scalar leaf loop's answer, bit
    /// for bit, on random leaves (some triangles degenerate or masked) and packets whose lanes
    /// have every frame, some lanes inactive, some segments short, some triangles repeated.
    struct BothWaysAgreeWithScalar;

    impl PathCheck for BothWaysAgreeWithScalar {
        fn check<L: Lanes<W>, const W: usize>(&self, lanes: L) {
            let mut rng = SplitMix64::new(99 + W as u64);
            let mut hits = 0;
            for round in 0..300 {
                let count = 1 + round % (3 * W);
                // Every sixth triangle repeats the one before it: equal distances, where the
                // later must win.
                let mut tris: Vec<LeafTriangle> = Vec::with_capacity(count);
                for i in 0..count {
                    let triangle = match tris.last() {
                        Some(before) if i % 6 == 5 => before.triangle,
                        _ => {
                            let p0 = point(&mut rng);
                            let p1 = if i % 7 == 3 { p0 } else { point(&mut rng) };
                            Triangle::new(p0, p1, point(&mut rng))
                        }
                    };
                    let mask = if i % 5 == 4 { 2 } else { u32::MAX };
                    tris.push(LeafTriangle { triangle, geom_id: 0, prim_id: i as u32, mask });
                }
                let groups: Vec<Group<W>> = tris.chunks(W).map(Group::pack).collect();
                let rays: [Ray; P] = std::array::from_fn(|i| {
                    let origin = point(&mut rng) * 3.0;
                    let target = point(&mut rng) * 0.5;
                    let tfar = if (round + i) % 3 == 0 { 0.9 } else { f32::INFINITY };
                    let mut ray = Ray::segment(origin, target - origin, 0.0, tfar);
                    ray.mask = if (round + i) % 4 == 0 { 1 } else { u32::MAX };
                    ray
                });
                let active = (rng.next_u64() as u32 & 0xffff) | 1;
                let rays_tfar = rays.map(|r| r.tfar);
                for any in [false, true] {
                    let answers = [false, true].map(|together| {
                        let rays = PacketShear::new(&rays);
                        let mut leaves = PacketGroupLeaves::<L, W, P> { lanes, groups: &groups, rays, hits: [None; P] };
                        let mut tfar = std::array::from_fn(|i| rays_tfar[i]);
                        let found = match (together, any) {
                            (true, false) => leaves.intersect_together::<false>(&groups, count, active, &mut tfar),
                            (true, true) => leaves.intersect_together::<true>(&groups, count, active, &mut tfar),
                            (false, false) => leaves.intersect_lane_by_lane::<false>(&groups, active, &mut tfar),
                            (false, true) => leaves.intersect_lane_by_lane::<true>(&groups, active, &mut tfar),
                        };
                        (found, leaves.hits)
                    });
                    for (i, ray) in rays.iter().enumerate() {
                        let want = if active & (1 << i) == 0 {
                            None
                        } else {
                            scalar_leaf(
                                ray,
                                any,
                                count,
                                |k| tris[k].mask,
                                |k, tfar| tris[k].triangle.intersect(ray.origin, ray.direction, ray.tnear, tfar),
                            )
                        };
                        for (found, got) in &answers {
                            assert_eq!(found & (1 << i) != 0, want.is_some(), "W = {W}, round {round}, lane {i}");
                            if any {
                                continue;
                            }
                            let want = want.map(|(k, h)| tris[k].hit(h));
                            assert_eq!(bits(got[i]), bits(want), "W = {W}, round {round}, lane {i}");
                        }
                        hits += usize::from(want.is_some());
                    }
                }
            }
            assert!(hits > 1000, "the test rays must hit often ({hits} hits)");
        }
    }

    #[test]
    fn both_ways_agree_with_the_scalar_leaf_loop_on_every_path() {
        every_path(&BothWaysAgreeWithScalar);
    }
}
