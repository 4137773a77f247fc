//! Helpers of the tests that hold the 1:W tests (`kernel.rs`, `crate::robust`'s `lanes.rs`) to their
//! scalar references: every path's lanes, the scalar leaf loop, and hits as bits.

use super::lanes::{Lanes, Portable};
use super::pack::LaneHit;
use crate::geometry::{Ray, TriangleHit};
use crate::rng::SplitMix64;
use glam::Vec3;

/// A point with coordinates uniform in `[-1, 1)`.
pub fn point(rng: &mut SplitMix64) -> Vec3 {
    Vec3::new(rng.next_signed_f32(), rng.next_signed_f32(), rng.next_signed_f32())
}

/// A check of one path, run with its lanes.
pub trait PathCheck {
    /// Checks the path of `lanes`.
    fn check<L: Lanes<W>, const W: usize>(&self, lanes: L);
}

/// Runs `c` with the portable lanes at W = 4 and 8, then with each x86 path this CPU supports.
pub fn every_path(c: &impl PathCheck) {
    c.check::<Portable, 4>(Portable);
    c.check::<Portable, 8>(Portable);
    #[cfg(target_arch = "x86_64")]
    {
        if let Some(l) = super::Sse42::detect() {
            c.check(l);
        }
        if let Some(l) = super::Avx2::detect() {
            c.check(l);
        }
        if let Some(l) = super::Avx512::detect() {
            c.check(l);
        }
    }
}

/// The scalar leaf loop over `n` triangles, as the scalar leaves run it: triangle `i` tested
/// by `intersect(i, tfar)` over `(ray.tnear, tfar]`, skipped unless `mask(i)` shares a bit
/// with the ray's, `tfar` lowered to each hit. The index and hit of the last hit (the closest,
/// the later among equal distances) or, with `any`, of the first.
pub fn scalar_leaf(
    ray: &Ray,
    any: bool,
    n: usize,
    mask: impl Fn(usize) -> u32,
    mut intersect: impl FnMut(usize, f32) -> Option<TriangleHit>,
) -> Option<(usize, TriangleHit)> {
    let (mut tfar, mut best) = (ray.tfar, None);
    for i in 0..n {
        let Some(h) = intersect(i, tfar) else { continue };
        if mask(i) & ray.mask == 0 {
            continue;
        }
        tfar = h.t;
        best = Some((i, h));
        if any {
            break;
        }
    }
    best
}

/// A hit's lane and the bits of `t`, `u`, `v`, to compare bit for bit.
pub type HitBits = (usize, u32, u32, u32);

/// The bits of a lane's hit.
pub fn lane_bits(h: Option<LaneHit>) -> Option<HitBits> {
    h.map(|h| (h.lane, h.t.to_bits(), h.u.to_bits(), h.v.to_bits()))
}

/// The bits of a scalar hit of triangle `i`.
pub fn scalar_bits(h: Option<(usize, TriangleHit)>) -> Option<HitBits> {
    h.map(|(i, h)| (i, h.t.to_bits(), h.u.to_bits(), h.v.to_bits()))
}
