//! The 1:4 path with SSE4.2: [`Sse42`], a token for [`Lanes<4>`] over `__m128`.

use super::lanes::WithLanes;
use super::lanes::{Lanes, SIGN_BIT};
use core::arch::x86_64::*;

/// Proof that the CPU supports SSE4.2; only [`Sse42::detect`] makes one.
#[derive(Clone, Copy, Debug)]
pub struct Sse42(());

impl Sse42 {
    /// The token, when the CPU supports SSE4.2.
    pub fn detect() -> Option<Sse42> {
        std::arch::is_x86_feature_detected!("sse4.2").then_some(Sse42(()))
    }
}

// Every method below calls SSE intrinsics. SAFETY (for each `unsafe` block in this impl): a
// `Sse42` exists only when `is_x86_feature_detected!("sse4.2")` held, so the instructions
// exist; the loads read exactly the 16 bytes of a `[f32; 4]` / `[u32; 4]` behind a reference
// (unaligned loads, so no alignment is assumed).
impl Lanes<4> for Sse42 {
    type F = __m128;
    type M = __m128;

    #[inline(always)]
    fn load(self, a: &[f32; 4]) -> __m128 {
        // SAFETY: see the impl; 16 readable bytes.
        unsafe { _mm_loadu_ps(a.as_ptr()) }
    }
    #[inline(always)]
    fn splat(self, x: f32) -> __m128 {
        // SAFETY: see the impl.
        unsafe { _mm_set1_ps(x) }
    }
    #[inline(always)]
    fn store(self, a: __m128) -> [f32; 4] {
        let mut out = [0.0; 4];
        // SAFETY: see the impl; `out` has 16 writable bytes.
        unsafe { _mm_storeu_ps(out.as_mut_ptr(), a) };
        out
    }
    #[inline(always)]
    fn add(self, a: __m128, b: __m128) -> __m128 {
        // SAFETY: see the impl.
        unsafe { _mm_add_ps(a, b) }
    }
    #[inline(always)]
    fn sub(self, a: __m128, b: __m128) -> __m128 {
        // SAFETY: see the impl.
        unsafe { _mm_sub_ps(a, b) }
    }
    #[inline(always)]
    fn mul(self, a: __m128, b: __m128) -> __m128 {
        // SAFETY: see the impl.
        unsafe { _mm_mul_ps(a, b) }
    }
    #[inline(always)]
    fn div(self, a: __m128, b: __m128) -> __m128 {
        // SAFETY: see the impl.
        unsafe { _mm_div_ps(a, b) }
    }
    #[inline(always)]
    fn xor(self, a: __m128, b: __m128) -> __m128 {
        // SAFETY: see the impl.
        unsafe { _mm_xor_ps(a, b) }
    }
    #[inline(always)]
    fn sign_bits(self, a: __m128) -> __m128 {
        // SAFETY: see the impl.
        unsafe { _mm_and_ps(a, _mm_castsi128_ps(_mm_set1_epi32(SIGN_BIT as i32))) }
    }
    #[inline(always)]
    fn abs(self, a: __m128) -> __m128 {
        // SAFETY: see the impl.
        unsafe { _mm_andnot_ps(_mm_set1_ps(-0.0), a) }
    }
    #[inline(always)]
    fn max(self, a: __m128, b: __m128) -> __m128 {
        // SAFETY: see the impl. `maxps`: `a > b ? a : b`.
        unsafe { _mm_max_ps(a, b) }
    }
    #[inline(always)]
    fn min(self, a: __m128, b: __m128) -> __m128 {
        // SAFETY: see the impl. `minps`: `a < b ? a : b`.
        unsafe { _mm_min_ps(a, b) }
    }
    #[inline(always)]
    fn lt(self, a: __m128, b: __m128) -> __m128 {
        // SAFETY: see the impl. Ordered.
        unsafe { _mm_cmplt_ps(a, b) }
    }
    #[inline(always)]
    fn gt(self, a: __m128, b: __m128) -> __m128 {
        // SAFETY: see the impl. An ordered comparison: false for NaN.
        unsafe { _mm_cmpgt_ps(a, b) }
    }
    #[inline(always)]
    fn ge(self, a: __m128, b: __m128) -> __m128 {
        // SAFETY: see the impl. Ordered.
        unsafe { _mm_cmpge_ps(a, b) }
    }
    #[inline(always)]
    fn le(self, a: __m128, b: __m128) -> __m128 {
        // SAFETY: see the impl. Ordered.
        unsafe { _mm_cmple_ps(a, b) }
    }
    #[inline(always)]
    fn and(self, a: __m128, b: __m128) -> __m128 {
        // SAFETY: see the impl.
        unsafe { _mm_and_ps(a, b) }
    }
    #[inline(always)]
    fn select(self, m: __m128, a: __m128, b: __m128) -> __m128 {
        // SAFETY: see the impl (SSE4.2 implies SSE4.1, which has `blendvps`). It takes `a`
        // where the mask lane's sign bit is set (a comparison sets all its bits or none).
        unsafe { _mm_blendv_ps(b, a, m) }
    }
    #[inline(always)]
    fn bits(self, m: __m128) -> u32 {
        // SAFETY: see the impl.
        unsafe { _mm_movemask_ps(m) as u32 }
    }
    #[inline(always)]
    fn mask_bits(self, masks: &[u32; 4], ray_mask: u32) -> u32 {
        // SAFETY: see the impl; 16 readable bytes.
        let zero = unsafe {
            let anded = _mm_and_si128(_mm_loadu_si128(masks.as_ptr().cast()), _mm_set1_epi32(ray_mask as i32));
            _mm_movemask_ps(_mm_castsi128_ps(_mm_cmpeq_epi32(anded, _mm_setzero_si128())))
        };
        !(zero as u32) & 0xf
    }
}

/// Runs `query` (the traversal and the 1:4 test of one query) with these lanes, compiled
/// together for `sse4.2`.
///
/// # Safety
/// The CPU supports `sse4.2` (the `Sse42` token proves it, so holding one makes the call sound).
#[target_feature(enable = "sse4.2")]
pub unsafe fn run<Q: WithLanes<4>>(lanes: Sse42, query: Q) -> Q::Output {
    query.run(lanes)
}
