//! The packet kernel's per-lane arithmetic ([`PacketSteps`]) on the lanes of a packed path: a
//! packet of `P` rays is `P / W` vectors of the path's `W` lanes.
//!
//! Lane by lane, a 16-ray packet spent nearly as much on these distances and masks at a node as
//! 16 single rays; in vectors a node step is a few dozen operations (`docs/performance.md`,
//! "Where a ray's time goes"). The operations are the tokens' exact IEEE ones, so every lane
//! still decides as the single-ray kernel does.

use super::lanes::Lanes;
use crate::geometry::Aabb;
use crate::kdtree::{PacketRays, PacketSteps};

/// [`PacketSteps`] with the lanes `L` of width `W`: a packet wider than `W` as whole vectors,
/// a narrower one (4 rays on the 8- and 16-lane paths, 8 on the 16-lane one) in the first
/// lanes of one vector, the others zero and their bits dropped.
#[derive(Clone, Copy, Debug)]
pub struct LaneSteps<L, const W: usize>(pub L);

/// Vector `c` of `a`: lanes `c * W .. (c + 1) * W`, or for a packet narrower than `W` its
/// lanes followed by zeros.
#[inline(always)]
pub(super) fn vector<T: Copy + Default, const W: usize, const P: usize>(a: &[T; P], c: usize) -> [T; W] {
    let mut lanes = [T::default(); W];
    let (start, count) = (c * W, W.min(P));
    lanes[..count].copy_from_slice(&a[start..start + count]);
    lanes
}

/// `bits` without those past a packet's `P` lanes (the zero lanes of its last vector).
#[inline(always)]
pub(super) fn packet_bits<const P: usize>(bits: u32) -> u32 {
    if P < 32 { bits & ((1 << P) - 1) } else { bits }
}

impl<L: Lanes<W>, const W: usize> LaneSteps<L, W> {
    /// Vectors a packet of `P` lanes takes.
    const fn vectors<const P: usize>() -> usize {
        P.div_ceil(W)
    }

    /// The lane bits of `compare` over the vectors of `a` and `b`.
    #[inline(always)]
    fn compare<const P: usize>(self, a: &[f32; P], b: &[f32; P], compare: impl Fn(L, L::F, L::F) -> L::M) -> u32 {
        let l = self.0;
        let bits = (0..Self::vectors::<P>()).fold(0, |bits, c| {
            let m = compare(l, l.load(&vector(a, c)), l.load(&vector(b, c)));
            bits | (l.bits(m) << (c * W))
        });
        packet_bits::<P>(bits)
    }

    /// Vector `c` of the rays' intervals in `bounds`, not yet widened: `Aabb::slabs` axis by
    /// axis, then cut to the rays' own intervals (see [`PacketSteps::clip`]).
    #[inline(always)]
    fn interval<const P: usize>(self, bounds: &Aabb, rays: &PacketRays<P>, c: usize) -> (L::F, L::F) {
        let l = self.0;
        let (mut near, mut far) = (l.splat(f32::NEG_INFINITY), l.splat(f32::INFINITY));
        for axis in 0..3 {
            let (o, inv) = (l.load(&vector(&rays.origin[axis], c)), l.load(&vector(&rays.inv[axis], c)));
            let t0 = l.mul(l.sub(l.splat(bounds.min[axis]), o), inv);
            let t1 = l.mul(l.sub(l.splat(bounds.max[axis]), o), inv);
            // `x <= x` is false exactly for NaN: a slab the ray runs in a face of does not clip.
            let clips = l.and(l.le(t0, t0), l.le(t1, t1));
            let (slab_near, slab_far) = (l.select(clips, l.min(t0, t1), near), l.select(clips, l.max(t0, t1), far));
            // `max(max(x, y), z)` as `slabs` combines the axes.
            (near, far) =
                if axis == 0 { (slab_near, slab_far) } else { (l.max(near, slab_near), l.min(far, slab_far)) };
        }
        let tnear = l.load(&vector(&rays.tnear, c));
        (l.max(near, tnear), l.min(far, l.load(&vector(&rays.tfar, c))))
    }

    /// The lane bits of [`PacketSteps::valid`] for vector `c` of `rays`. (A helper and a loop,
    /// not closures and `fold`: those may stay calls, compiled without the path's target
    /// features, and the intrinsics in them calls too.)
    #[inline(always)]
    fn valid_vector<const P: usize>(self, rays: &PacketRays<P>, c: usize) -> u32 {
        let l = self.0;
        let (zero, infinity) = (l.splat(0.0), l.splat(f32::INFINITY));
        let (mut finite, mut moving) = (l.le(zero, zero), 0);
        for axis in 0..3 {
            let (o, d) = (l.abs(l.load(&vector(&rays.origin[axis], c))), l.abs(l.load(&vector(&rays.dir[axis], c))));
            finite = l.and(finite, l.and(l.lt(o, infinity), l.lt(d, infinity)));
            moving |= l.bits(l.gt(d, zero));
        }
        let (tnear, tfar) = (l.load(&vector(&rays.tnear, c)), l.load(&vector(&rays.tfar, c)));
        let interval = l.and(l.and(l.le(zero, tnear), l.lt(tnear, infinity)), l.le(tnear, tfar));
        l.bits(l.and(finite, interval)) & moving
    }

    /// The packet whose vector `c` is `lanes(c)` (for a narrower packet, its first lanes).
    #[inline(always)]
    fn gather<const P: usize>(self, lanes: impl Fn(usize) -> L::F) -> [f32; P] {
        let mut packet = [0.0; P];
        for c in 0..Self::vectors::<P>() {
            let (start, count) = (c * W, W.min(P));
            packet[start..start + count].copy_from_slice(&self.0.store(lanes(c))[..count]);
        }
        packet
    }
}

impl<L: Lanes<W>, const W: usize, const P: usize> PacketSteps<P> for LaneSteps<L, W> {
    #[inline(always)]
    fn planes(self, split: f32, origin: &[f32; P], inv: &[f32; P]) -> [f32; P] {
        let l = self.0;
        self.gather(|c| l.mul(l.sub(l.splat(split), l.load(&vector(origin, c))), l.load(&vector(inv, c))))
    }

    #[inline(always)]
    fn lt(self, a: &[f32; P], b: &[f32; P]) -> u32 {
        self.compare(a, b, |l, x, y| l.lt(x, y))
    }

    #[inline(always)]
    fn le(self, a: &[f32; P], b: &[f32; P]) -> u32 {
        self.compare(a, b, |l, x, y| l.le(x, y))
    }

    #[inline(always)]
    fn cut(self, t: &[f32; P], down: f32, up: f32, tmin: &[f32; P], tmax: &[f32; P]) -> ([f32; P], [f32; P]) {
        let l = self.0;
        let row = |a: &[f32; P], c| l.load(&vector(a, c));
        // `maxps(a, b)` and `minps(a, b)` are `a > b ? a : b` and `a < b ? a : b`, the trait's rule.
        let enter = self.gather(|c| l.max(l.mul(row(t, c), l.splat(down)), row(tmin, c)));
        let exit = self.gather(|c| {
            let (t, tmax) = (row(t, c), row(tmax, c));
            l.select(l.le(t, l.splat(0.0)), tmax, l.min(l.mul(t, l.splat(up)), tmax))
        });
        (enter, exit)
    }

    #[inline(always)]
    fn recip(self, d: &[f32; P]) -> [f32; P] {
        let l = self.0;
        self.gather(|c| l.div(l.splat(1.0), l.load(&vector(d, c))))
    }

    #[inline(always)]
    fn valid(self, rays: &PacketRays<P>) -> u32 {
        let mut bits = 0;
        for c in 0..Self::vectors::<P>() {
            bits |= self.valid_vector(rays, c) << (c * W);
        }
        packet_bits::<P>(bits)
    }

    #[inline(always)]
    fn clip(self, bounds: &Aabb, rays: &PacketRays<P>, down: f32, up: f32) -> ([f32; P], [f32; P], u32) {
        let l = self.0;
        let (mut lo, mut hi) = ([0.0; P], [0.0; P]);
        for c in 0..Self::vectors::<P>() {
            let (start, count) = (c * W, W.min(P));
            let (near, far) = self.interval(bounds, rays, c);
            lo[start..start + count].copy_from_slice(&l.store(l.mul(near, l.splat(down)))[..count]);
            hi[start..start + count].copy_from_slice(&l.store(l.mul(far, l.splat(up)))[..count]);
        }
        let inside = self.le(&lo, &hi);
        let tmin = self.gather(|c| l.mul(l.load(&vector(&lo, c)), l.splat(down)));
        let tmax = self.gather(|c| l.mul(l.load(&vector(&hi, c)), l.splat(up)));
        (tmin, tmax, inside)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kdtree::ScalarSteps;
    use crate::simd::Portable;
    use glam::Vec3;

    /// Values where rounding, signed zeros, infinities and NaN could make a vector compare or
    /// a vector product differ from the scalar one.
    const SPECIALS: [f32; 8] = [0.0, -0.0, 1.0, -3.5, 1e-30, f32::INFINITY, f32::NEG_INFINITY, f32::NAN];

    /// Packets of `P` lanes drawn from [`SPECIALS`] and a few ordinary numbers.
    fn packets<const P: usize>() -> Vec<[f32; P]> {
        (0..64usize).map(|k| std::array::from_fn(|i| SPECIALS[(k * 7 + i * 3) % 8] * (1.0 + (k % 5) as f32))).collect()
    }

    /// `steps` gives the same plane distances (bit for bit) and masks as [`ScalarSteps`].
    fn agrees_with_scalar<S: PacketSteps<P>, const P: usize>(steps: S) {
        let all = packets::<P>();
        for (k, a) in all.iter().enumerate() {
            let b = &all[(k + 11) % all.len()];
            for split in SPECIALS {
                let (want, got) = (ScalarSteps.planes(split, a, b), steps.planes(split, a, b));
                assert_eq!(want.map(f32::to_bits), got.map(f32::to_bits), "planes at {split}: {a:?} {b:?}");
            }
            let c = &all[(k + 23) % all.len()];
            let bits = |(x, y): ([f32; P], [f32; P])| (x.map(f32::to_bits), y.map(f32::to_bits));
            let (want, got) = (ScalarSteps.cut(a, 0.75, 1.25, b, c), steps.cut(a, 0.75, 1.25, b, c));
            assert_eq!(bits(want), bits(got), "cut {a:?} {b:?} {c:?}");
            let d = &all[(k + 37) % all.len()];
            assert_eq!(ScalarSteps.recip(a).map(f32::to_bits), steps.recip(a).map(f32::to_bits), "recip {a:?}");
            let rays =
                PacketRays { origin: [*a, *b, *c], dir: [*d; 3], inv: [*b, *d, *a], tnear: c.map(f32::abs), tfar: *d };
            let bounds = Aabb { min: Vec3::new(-1.0, 0.0, -0.0), max: Vec3::new(2.0, 0.0, 1e-30) };
            let clip_bits =
                |(lo, hi, inside): ([f32; P], [f32; P], u32)| (lo.map(f32::to_bits), hi.map(f32::to_bits), inside);
            let (want, got) = (ScalarSteps.clip(&bounds, &rays, 0.75, 1.25), steps.clip(&bounds, &rays, 0.75, 1.25));
            assert_eq!(clip_bits(want), clip_bits(got), "clip {a:?} {b:?} {c:?} {d:?}");
            for rays in [rays, PacketRays { origin: [*c; 3], dir: [*a, *b, *d], inv: [*a; 3], tnear: *b, tfar: *c }] {
                assert_eq!(ScalarSteps.valid(&rays), steps.valid(&rays), "valid {a:?} {b:?} {c:?} {d:?}");
            }
            assert_eq!(steps.lt(a, b), ScalarSteps.lt(a, b), "lt {a:?} {b:?}");
            assert_eq!(steps.le(a, b), ScalarSteps.le(a, b), "le {a:?} {b:?}");
        }
    }

    /// Every packet width on the lanes `l` of width `W`.
    fn every_width<L: Lanes<W>, const W: usize>(l: L) {
        agrees_with_scalar::<_, 4>(LaneSteps::<L, W>(l));
        agrees_with_scalar::<_, 8>(LaneSteps::<L, W>(l));
        agrees_with_scalar::<_, 16>(LaneSteps::<L, W>(l));
    }

    #[test]
    fn every_path_steps_packets_as_the_scalar_lanes_do() {
        every_width::<_, 4>(Portable);
        every_width::<_, 8>(Portable);
        #[cfg(target_arch = "x86_64")]
        {
            use crate::simd::{Avx2, Avx512, Sse42};
            if let Some(l) = Sse42::detect() {
                every_width::<_, 4>(l);
            }
            if let Some(l) = Avx2::detect() {
                every_width::<_, 8>(l);
            }
            if let Some(l) = Avx512::detect() {
                every_width::<_, 16>(l);
            }
        }
    }
}
