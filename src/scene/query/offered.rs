//! What a point query has offered so far: [`Offered`], the set of triangles by
//! `(instID, geomID, primID)`. A kd-tree references a triangle from every leaf whose cell it
//! crosses, and a point query visits many neighbouring leaves, so most triangles near the query
//! are met several times; each is offered once.
//!
//! The set is a hash set with a multiplicative hash of its own: the keys are IDs, not chosen by
//! an adversary, and the standard library's SipHash would cost more than the rest of an offer.

use std::collections::HashSet;
use std::hash::{BuildHasherDefault, Hasher};

/// A triangle as a point query tells it apart from the others: the instance it was reached
/// through (`crate::geometry::NO_INSTANCE` for the scene's own), its geometry and primitive.
pub(super) type TriangleKey = (u32, u32, u32);

/// The multiplier of the hash: `2^64` over the golden ratio, odd (Knuth's multiplicative
/// hashing, as rustc's `FxHasher` uses it).
const GOLDEN: u64 = 0x9E37_79B9_7F4A_7C15;

/// Bits the state is rotated by before each word is mixed in, so the three IDs of a key land in
/// different bits.
const ROTATION: u32 = 5;

/// A hash of a few integer IDs: each mixed in by a rotation, an exclusive or and a product.
#[derive(Clone, Copy, Default)]
pub(super) struct IdHasher(u64);

impl Hasher for IdHasher {
    #[inline]
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.write_u64(u64::from(b));
        }
    }

    #[inline]
    fn write_u32(&mut self, word: u32) {
        self.write_u64(u64::from(word));
    }

    #[inline]
    fn write_u64(&mut self, word: u64) {
        self.0 = (self.0.rotate_left(ROTATION) ^ word).wrapping_mul(GOLDEN);
    }

    #[inline]
    fn finish(&self) -> u64 {
        // The product's high bits are its best mixed; the table indexes by the low ones.
        self.0 ^ (self.0 >> 32)
    }
}

/// The triangles a point query has offered.
#[derive(Default)]
pub(super) struct Offered(HashSet<TriangleKey, BuildHasherDefault<IdHasher>>);

impl Offered {
    /// True the first time `key` is seen (it is then recorded), false after.
    #[inline]
    pub(super) fn first_time(&mut self, key: TriangleKey) -> bool {
        self.0.insert(key)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_key_is_new_once() {
        let mut offered = Offered::default();
        for round in 0..2 {
            for key in (0..1000u32).map(|i| (i % 3, i / 3, i)) {
                assert_eq!(offered.first_time(key), round == 0, "{key:?}");
            }
        }
        assert!(offered.first_time((u32::MAX, 0, 0)) && offered.first_time((0, u32::MAX, 0)));
    }
}
