//! The 1:8 path with AVX2: [`Avx2`], a token for [`Lanes<8>`] over `__m256`.
//!
//! FMA stays off (the entry point enables `avx2` only): a fused multiply-add rounds once where
//! the scalar reference rounds twice, and the paths must agree bit for bit.

use super::lanes::WithLanes;
use super::lanes::{Lanes, SIGN_BIT};
use core::arch::x86_64::*;

/// Proof that the CPU supports AVX2; only [`Avx2::detect`] makes one.
#[derive(Clone, Copy, Debug)]
pub struct Avx2(());

impl Avx2 {
    /// The token, when the CPU supports AVX2.
    pub fn detect() -> Option<Avx2> {
        std::arch::is_x86_feature_detected!("avx2").then_some(Avx2(()))
    }
}

// Every method below calls AVX/AVX2 intrinsics. SAFETY (for each `unsafe` block in this impl):
// an `Avx2` exists only when `is_x86_feature_detected!("avx2")` held (AVX2 implies AVX), so
// the instructions exist; the loads read exactly the 32 bytes of a `[f32; 8]` / `[u32; 8]`
// behind a reference (unaligned loads, so no alignment is assumed).
impl Lanes<8> for Avx2 {
    type F = __m256;
    type M = __m256;

    #[inline(always)]
    fn load(self, a: &[f32; 8]) -> __m256 {
        // SAFETY: see the impl; 32 readable bytes.
        unsafe { _mm256_loadu_ps(a.as_ptr()) }
    }
    #[inline(always)]
    fn splat(self, x: f32) -> __m256 {
        // SAFETY: see the impl.
        unsafe { _mm256_set1_ps(x) }
    }
    #[inline(always)]
    fn store(self, a: __m256) -> [f32; 8] {
        let mut out = [0.0; 8];
        // SAFETY: see the impl; `out` has 32 writable bytes.
        unsafe { _mm256_storeu_ps(out.as_mut_ptr(), a) };
        out
    }
    #[inline(always)]
    fn add(self, a: __m256, b: __m256) -> __m256 {
        // SAFETY: see the impl.
        unsafe { _mm256_add_ps(a, b) }
    }
    #[inline(always)]
    fn sub(self, a: __m256, b: __m256) -> __m256 {
        // SAFETY: see the impl.
        unsafe { _mm256_sub_ps(a, b) }
    }
    #[inline(always)]
    fn mul(self, a: __m256, b: __m256) -> __m256 {
        // SAFETY: see the impl.
        unsafe { _mm256_mul_ps(a, b) }
    }
    #[inline(always)]
    fn div(self, a: __m256, b: __m256) -> __m256 {
        // SAFETY: see the impl.
        unsafe { _mm256_div_ps(a, b) }
    }
    #[inline(always)]
    fn xor(self, a: __m256, b: __m256) -> __m256 {
        // SAFETY: see the impl.
        unsafe { _mm256_xor_ps(a, b) }
    }
    #[inline(always)]
    fn sign_bits(self, a: __m256) -> __m256 {
        // SAFETY: see the impl.
        unsafe { _mm256_and_ps(a, _mm256_castsi256_ps(_mm256_set1_epi32(SIGN_BIT as i32))) }
    }
    #[inline(always)]
    fn abs(self, a: __m256) -> __m256 {
        // SAFETY: see the impl.
        unsafe { _mm256_andnot_ps(_mm256_set1_ps(-0.0), a) }
    }
    #[inline(always)]
    fn max(self, a: __m256, b: __m256) -> __m256 {
        // SAFETY: see the impl. `vmaxps`: `a > b ? a : b`.
        unsafe { _mm256_max_ps(a, b) }
    }
    #[inline(always)]
    fn min(self, a: __m256, b: __m256) -> __m256 {
        // SAFETY: see the impl. `vminps`: `a < b ? a : b`.
        unsafe { _mm256_min_ps(a, b) }
    }
    #[inline(always)]
    fn lt(self, a: __m256, b: __m256) -> __m256 {
        // SAFETY: see the impl. Ordered, quiet.
        unsafe { _mm256_cmp_ps::<_CMP_LT_OQ>(a, b) }
    }
    #[inline(always)]
    fn gt(self, a: __m256, b: __m256) -> __m256 {
        // SAFETY: see the impl. Ordered, quiet: false for NaN.
        unsafe { _mm256_cmp_ps::<_CMP_GT_OQ>(a, b) }
    }
    #[inline(always)]
    fn ge(self, a: __m256, b: __m256) -> __m256 {
        // SAFETY: see the impl. Ordered, quiet.
        unsafe { _mm256_cmp_ps::<_CMP_GE_OQ>(a, b) }
    }
    #[inline(always)]
    fn le(self, a: __m256, b: __m256) -> __m256 {
        // SAFETY: see the impl. Ordered, quiet.
        unsafe { _mm256_cmp_ps::<_CMP_LE_OQ>(a, b) }
    }
    #[inline(always)]
    fn and(self, a: __m256, b: __m256) -> __m256 {
        // SAFETY: see the impl.
        unsafe { _mm256_and_ps(a, b) }
    }
    #[inline(always)]
    fn select(self, m: __m256, a: __m256, b: __m256) -> __m256 {
        // SAFETY: see the impl. `vblendvps` takes `a` where the mask lane's sign bit is set
        // (a comparison sets all its bits or none).
        unsafe { _mm256_blendv_ps(b, a, m) }
    }
    #[inline(always)]
    fn bits(self, m: __m256) -> u32 {
        // SAFETY: see the impl.
        unsafe { _mm256_movemask_ps(m) as u32 }
    }
    #[inline(always)]
    fn mask_bits(self, masks: &[u32; 8], ray_mask: u32) -> u32 {
        // SAFETY: see the impl; 32 readable bytes.
        let zero = unsafe {
            let loaded = _mm256_loadu_si256(masks.as_ptr().cast());
            let anded = _mm256_and_si256(loaded, _mm256_set1_epi32(ray_mask as i32));
            _mm256_movemask_ps(_mm256_castsi256_ps(_mm256_cmpeq_epi32(anded, _mm256_setzero_si256())))
        };
        !(zero as u32) & 0xff
    }
}

/// Runs `query` (the traversal and the 1:8 test of one query) with these lanes, compiled
/// together for `avx2`.
///
/// # Safety
/// The CPU supports `avx2` (the `Avx2` token proves it, so holding one makes the call sound).
#[target_feature(enable = "avx2")]
pub unsafe fn run<Q: WithLanes<8>>(lanes: Avx2, query: Q) -> Q::Output {
    query.run(lanes)
}
