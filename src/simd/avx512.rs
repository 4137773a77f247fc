//! The 1:16 path with AVX-512F: [`Avx512`], a token for [`Lanes<16>`] over `__m512`, with
//! comparisons into mask registers. No FMA, as in `avx2.rs`.

use super::lanes::WithLanes;
use super::lanes::{Lanes, SIGN_BIT};
use core::arch::x86_64::*;

/// Proof that the CPU supports AVX-512F; only [`Avx512::detect`] makes one.
#[derive(Clone, Copy, Debug)]
pub struct Avx512(());

impl Avx512 {
    /// The token, when the CPU supports AVX-512F.
    pub fn detect() -> Option<Avx512> {
        std::arch::is_x86_feature_detected!("avx512f").then_some(Avx512(()))
    }
}

// Every method below calls AVX-512F intrinsics. SAFETY (for each `unsafe` block in this
// impl): an `Avx512` exists only when `is_x86_feature_detected!("avx512f")` held, so the
// instructions exist; the loads read exactly the 64 bytes of a `[f32; 16]` / `[u32; 16]`
// behind a reference (unaligned loads, so no alignment is assumed).
impl Lanes<16> for Avx512 {
    type F = __m512;
    type M = __mmask16;

    #[inline(always)]
    fn load(self, a: &[f32; 16]) -> __m512 {
        // SAFETY: see the impl; 64 readable bytes.
        unsafe { _mm512_loadu_ps(a.as_ptr()) }
    }
    #[inline(always)]
    fn splat(self, x: f32) -> __m512 {
        // SAFETY: see the impl.
        unsafe { _mm512_set1_ps(x) }
    }
    #[inline(always)]
    fn store(self, a: __m512) -> [f32; 16] {
        let mut out = [0.0; 16];
        // SAFETY: see the impl; `out` has 64 writable bytes.
        unsafe { _mm512_storeu_ps(out.as_mut_ptr(), a) };
        out
    }
    #[inline(always)]
    fn add(self, a: __m512, b: __m512) -> __m512 {
        // SAFETY: see the impl.
        unsafe { _mm512_add_ps(a, b) }
    }
    #[inline(always)]
    fn sub(self, a: __m512, b: __m512) -> __m512 {
        // SAFETY: see the impl.
        unsafe { _mm512_sub_ps(a, b) }
    }
    #[inline(always)]
    fn mul(self, a: __m512, b: __m512) -> __m512 {
        // SAFETY: see the impl.
        unsafe { _mm512_mul_ps(a, b) }
    }
    #[inline(always)]
    fn div(self, a: __m512, b: __m512) -> __m512 {
        // SAFETY: see the impl.
        unsafe { _mm512_div_ps(a, b) }
    }
    #[inline(always)]
    fn xor(self, a: __m512, b: __m512) -> __m512 {
        // SAFETY: see the impl. Integer xor (`_mm512_xor_ps` would need AVX-512DQ).
        unsafe { _mm512_castsi512_ps(_mm512_xor_si512(_mm512_castps_si512(a), _mm512_castps_si512(b))) }
    }
    #[inline(always)]
    fn sign_bits(self, a: __m512) -> __m512 {
        // SAFETY: see the impl.
        unsafe { _mm512_castsi512_ps(_mm512_and_si512(_mm512_castps_si512(a), _mm512_set1_epi32(SIGN_BIT as i32))) }
    }
    #[inline(always)]
    fn abs(self, a: __m512) -> __m512 {
        // SAFETY: see the impl. Integer and (`_mm512_and_ps` would need AVX-512DQ).
        unsafe { _mm512_castsi512_ps(_mm512_and_si512(_mm512_castps_si512(a), _mm512_set1_epi32(!SIGN_BIT as i32))) }
    }
    #[inline(always)]
    fn max(self, a: __m512, b: __m512) -> __m512 {
        // SAFETY: see the impl. `vmaxps`: `a > b ? a : b`.
        unsafe { _mm512_max_ps(a, b) }
    }
    #[inline(always)]
    fn min(self, a: __m512, b: __m512) -> __m512 {
        // SAFETY: see the impl. `vminps`: `a < b ? a : b`.
        unsafe { _mm512_min_ps(a, b) }
    }
    #[inline(always)]
    fn lt(self, a: __m512, b: __m512) -> __mmask16 {
        // SAFETY: see the impl. Ordered, quiet.
        unsafe { _mm512_cmp_ps_mask::<_CMP_LT_OQ>(a, b) }
    }
    #[inline(always)]
    fn gt(self, a: __m512, b: __m512) -> __mmask16 {
        // SAFETY: see the impl. Ordered, quiet: false for NaN.
        unsafe { _mm512_cmp_ps_mask::<_CMP_GT_OQ>(a, b) }
    }
    #[inline(always)]
    fn ge(self, a: __m512, b: __m512) -> __mmask16 {
        // SAFETY: see the impl. Ordered, quiet.
        unsafe { _mm512_cmp_ps_mask::<_CMP_GE_OQ>(a, b) }
    }
    #[inline(always)]
    fn le(self, a: __m512, b: __m512) -> __mmask16 {
        // SAFETY: see the impl. Ordered, quiet.
        unsafe { _mm512_cmp_ps_mask::<_CMP_LE_OQ>(a, b) }
    }
    #[inline(always)]
    fn and(self, a: __mmask16, b: __mmask16) -> __mmask16 {
        a & b
    }
    #[inline(always)]
    fn select(self, m: __mmask16, a: __m512, b: __m512) -> __m512 {
        // SAFETY: see the impl. `vblendmps`: `a` where the mask bit is set, else `b`.
        unsafe { _mm512_mask_blend_ps(m, b, a) }
    }
    #[inline(always)]
    fn bits(self, m: __mmask16) -> u32 {
        u32::from(m)
    }
    #[inline(always)]
    fn mask_bits(self, masks: &[u32; 16], ray_mask: u32) -> u32 {
        // SAFETY: see the impl; 64 readable bytes.
        let nonzero = unsafe {
            _mm512_test_epi32_mask(_mm512_loadu_si512(masks.as_ptr().cast()), _mm512_set1_epi32(ray_mask as i32))
        };
        u32::from(nonzero)
    }
}

/// Runs `query` (the traversal and the 1:16 test of one query) with these lanes, compiled
/// together for `avx512f`.
///
/// # Safety
/// The CPU supports `avx512f` (the `Avx512` token proves it, so holding one makes the call sound).
#[target_feature(enable = "avx512f")]
pub unsafe fn run<Q: WithLanes<16>>(lanes: Avx512, query: Q) -> Q::Output {
    query.run(lanes)
}
