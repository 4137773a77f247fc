//! A tiny deterministic random number generator: SplitMix64.
//!
//! SplitMix64 (Steele, Lea and Flood, "Fast splittable pseudorandom number generators", OOPSLA 2014)
//! passes BigCrush, needs one `u64` of state and only integer arithmetic, so a given seed yields the
//! same sequence on every run, compiler and machine. That is all its users need: reproducible
//! rays and meshes, not cryptographic quality. It is the one generator of kdrt's own tests, of
//! its benchmarks and of the tool's workloads (`kdrt_cli::workload` re-exports it); the kernel
//! itself never draws a random number.

/// Added to the state at every step: the odd 64-bit "golden gamma" of SplitMix64.
const GOLDEN_GAMMA: u64 = 0x9E37_79B9_7F4A_7C15;
/// First multiplier of the output mix (Stafford's "Mix13" variant, as in SplitMix64).
const MIX_MULTIPLIER_1: u64 = 0xBF58_476D_1CE4_E5B9;
/// Second multiplier of the output mix.
const MIX_MULTIPLIER_2: u64 = 0x94D0_49BB_1331_11EB;
/// Bits of precision of an `f32` significand (including the implicit bit).
const F32_SIGNIFICAND_BITS: u32 = 24;

/// A SplitMix64 generator.
///
/// Cheap to copy; each value of the state is one position in a single 2^64-long sequence.
/// Not thread-safe to share mutably (it is a plain value); give each thread its own seed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    /// A generator starting at `seed`; every seed, including 0, is valid.
    pub fn new(seed: u64) -> Self {
        SplitMix64 { state: seed }
    }

    /// The next 64 uniformly distributed bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(GOLDEN_GAMMA);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(MIX_MULTIPLIER_1);
        z = (z ^ (z >> 27)).wrapping_mul(MIX_MULTIPLIER_2);
        z ^ (z >> 31)
    }

    /// A uniform `f32` in `[0, 1)`: the top 24 bits scaled by 2^-24, so every value is exact
    /// and 1.0 is never returned.
    pub fn next_f32(&mut self) -> f32 {
        let bits = self.next_u64() >> (u64::BITS - F32_SIGNIFICAND_BITS);
        bits as f32 / (1u64 << F32_SIGNIFICAND_BITS) as f32
    }

    /// A uniform `f32` in `[-1, 1)`.
    pub fn next_signed_f32(&mut self) -> f32 {
        2.0 * self.next_f32() - 1.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_the_reference_sequence() {
        // First outputs of the reference C implementation (Vigna's splitmix64.c) for seed 0.
        let mut rng = SplitMix64::new(0);
        assert_eq!(rng.next_u64(), 0xE220_A839_7B1D_CDAF);
        assert_eq!(rng.next_u64(), 0x6E78_9E6A_A1B9_65F4);
        assert_eq!(rng.next_u64(), 0x06C4_5D18_8009_454F);
    }

    #[test]
    fn same_seed_same_sequence_and_different_seed_different_sequence() {
        let draw = |seed| {
            let mut rng = SplitMix64::new(seed);
            (0..8).map(|_| rng.next_u64()).collect::<Vec<_>>()
        };
        assert_eq!(draw(42), draw(42));
        assert_ne!(draw(42), draw(43));
    }

    #[test]
    fn floats_stay_in_their_ranges() {
        let mut rng = SplitMix64::new(7);
        for _ in 0..10_000 {
            let unit = rng.next_f32();
            assert!((0.0..1.0).contains(&unit));
            let signed = rng.next_signed_f32();
            assert!((-1.0..1.0).contains(&signed));
        }
    }
}
