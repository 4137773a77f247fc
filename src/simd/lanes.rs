//! The vector operations the 1:W test needs, as a trait over the lane count `W`, and the
//! portable implementation every target compiles.
//!
//! An implementation is a *token*: a zero-sized value that can only be made when the CPU
//! supports its instruction set (see `sse.rs`, `avx2.rs`, `avx512.rs`), so its methods are safe
//! to call and the one kernel over them (`kernel.rs`) is safe code. Every operation is an
//! exact IEEE operation (no fused multiply-add, no approximate reciprocal), so all
//! implementations compute the same bits as the scalar reference.

/// `W` lanes of `f32` and the comparisons between them.
pub trait Lanes<const W: usize>: Copy {
    /// `W` floats in a register (or an array, for the portable path).
    type F: Copy;
    /// The outcome of a lane-wise comparison.
    type M: Copy;

    /// The `W` floats of `a`.
    fn load(self, a: &[f32; W]) -> Self::F;
    /// `x` in every lane.
    fn splat(self, x: f32) -> Self::F;
    /// The lanes as an array.
    fn store(self, a: Self::F) -> [f32; W];
    /// `a + b`.
    fn add(self, a: Self::F, b: Self::F) -> Self::F;
    /// `a - b`.
    fn sub(self, a: Self::F, b: Self::F) -> Self::F;
    /// `a * b`.
    fn mul(self, a: Self::F, b: Self::F) -> Self::F;
    /// `a / b`, correctly rounded.
    fn div(self, a: Self::F, b: Self::F) -> Self::F;
    /// The bitwise exclusive or of `a` and `b` (flips signs where `b` holds sign bits).
    fn xor(self, a: Self::F, b: Self::F) -> Self::F;
    /// The sign bit of each lane of `a`, every other bit cleared.
    fn sign_bits(self, a: Self::F) -> Self::F;
    /// `|a|`: the sign bit cleared, as `f32::abs`.
    fn abs(self, a: Self::F) -> Self::F;
    /// `if a > b { a } else { b }` in each lane (x86's `maxps`: `b` where either is NaN, and
    /// for `+-0` against `-+0`), the rule of the watertight test's scalar `max2`.
    fn max(self, a: Self::F, b: Self::F) -> Self::F;
    /// `if a < b { a } else { b }` in each lane (x86's `minps`); see [`Lanes::max`].
    fn min(self, a: Self::F, b: Self::F) -> Self::F;
    /// `a < b` (false where either is NaN).
    fn lt(self, a: Self::F, b: Self::F) -> Self::M;
    /// `a > b` (false where either is NaN).
    fn gt(self, a: Self::F, b: Self::F) -> Self::M;
    /// `a >= b` (false where either is NaN).
    fn ge(self, a: Self::F, b: Self::F) -> Self::M;
    /// `a <= b` (false where either is NaN).
    fn le(self, a: Self::F, b: Self::F) -> Self::M;
    /// Lanes true in both.
    fn and(self, a: Self::M, b: Self::M) -> Self::M;
    /// `if m { a } else { b }` in each lane (a blend: no arithmetic, so the bits of `a` or `b`).
    fn select(self, m: Self::M, a: Self::F, b: Self::F) -> Self::F;
    /// Bit `i` set when lane `i` is true.
    fn bits(self, m: Self::M) -> u32;
    /// Bit `i` set when `masks[i] & ray_mask != 0`.
    fn mask_bits(self, masks: &[u32; W], ray_mask: u32) -> u32;
}

/// The portable path: plain Rust over arrays, for every target (the compiler may vectorise
/// it, but never contracts to fused multiply-adds, so results stay exact).
#[derive(Clone, Copy, Debug, Default)]
pub struct Portable;

/// Lane-wise `f(a[i], b[i])`.
#[inline(always)]
fn map2<const W: usize>(a: [f32; W], b: [f32; W], f: impl Fn(f32, f32) -> f32) -> [f32; W] {
    std::array::from_fn(|i| f(a[i], b[i]))
}

/// Bit `i` set when `f(a[i], b[i])`.
#[inline(always)]
fn compare<const W: usize>(a: [f32; W], b: [f32; W], f: impl Fn(f32, f32) -> bool) -> u32 {
    (0..W).fold(0, |bits, i| bits | (u32::from(f(a[i], b[i])) << i))
}

impl<const W: usize> Lanes<W> for Portable {
    type F = [f32; W];
    type M = u32;

    #[inline(always)]
    fn load(self, a: &[f32; W]) -> [f32; W] {
        *a
    }
    #[inline(always)]
    fn splat(self, x: f32) -> [f32; W] {
        [x; W]
    }
    #[inline(always)]
    fn store(self, a: [f32; W]) -> [f32; W] {
        a
    }
    #[inline(always)]
    fn add(self, a: [f32; W], b: [f32; W]) -> [f32; W] {
        map2(a, b, |x, y| x + y)
    }
    #[inline(always)]
    fn sub(self, a: [f32; W], b: [f32; W]) -> [f32; W] {
        map2(a, b, |x, y| x - y)
    }
    #[inline(always)]
    fn mul(self, a: [f32; W], b: [f32; W]) -> [f32; W] {
        map2(a, b, |x, y| x * y)
    }
    #[inline(always)]
    fn div(self, a: [f32; W], b: [f32; W]) -> [f32; W] {
        map2(a, b, |x, y| x / y)
    }
    #[inline(always)]
    fn xor(self, a: [f32; W], b: [f32; W]) -> [f32; W] {
        map2(a, b, |x, y| f32::from_bits(x.to_bits() ^ y.to_bits()))
    }
    #[inline(always)]
    fn sign_bits(self, a: [f32; W]) -> [f32; W] {
        a.map(|x| f32::from_bits(x.to_bits() & SIGN_BIT))
    }
    #[inline(always)]
    fn abs(self, a: [f32; W]) -> [f32; W] {
        a.map(f32::abs)
    }
    #[inline(always)]
    fn max(self, a: [f32; W], b: [f32; W]) -> [f32; W] {
        map2(a, b, |x, y| if x > y { x } else { y })
    }
    #[inline(always)]
    fn min(self, a: [f32; W], b: [f32; W]) -> [f32; W] {
        map2(a, b, |x, y| if x < y { x } else { y })
    }
    #[inline(always)]
    fn lt(self, a: [f32; W], b: [f32; W]) -> u32 {
        compare(a, b, |x, y| x < y)
    }
    #[inline(always)]
    fn gt(self, a: [f32; W], b: [f32; W]) -> u32 {
        compare(a, b, |x, y| x > y)
    }
    #[inline(always)]
    fn ge(self, a: [f32; W], b: [f32; W]) -> u32 {
        compare(a, b, |x, y| x >= y)
    }
    #[inline(always)]
    fn le(self, a: [f32; W], b: [f32; W]) -> u32 {
        compare(a, b, |x, y| x <= y)
    }
    #[inline(always)]
    fn and(self, a: u32, b: u32) -> u32 {
        a & b
    }
    #[inline(always)]
    fn select(self, m: u32, a: [f32; W], b: [f32; W]) -> [f32; W] {
        std::array::from_fn(|i| if m & (1 << i) != 0 { a[i] } else { b[i] })
    }
    #[inline(always)]
    fn bits(self, m: u32) -> u32 {
        m
    }
    #[inline(always)]
    fn mask_bits(self, masks: &[u32; W], ray_mask: u32) -> u32 {
        (0..W).fold(0, |bits, i| bits | (u32::from(masks[i] & ray_mask != 0) << i))
    }
}

/// The sign bit of an `f32`.
pub const SIGN_BIT: u32 = 0x8000_0000;

/// Work run with the lanes of width `W`: the traversal and the 1:W test of one query. Each
/// x86 file's `#[target_feature]` entry point runs one, so the query compiles together with its
/// instruction set.
pub trait WithLanes<const W: usize> {
    /// What the work answers.
    type Output;
    /// Runs the work with `lanes`.
    fn run<L: Lanes<W>>(self, lanes: L) -> Self::Output;
}
