//! Bounds on floating-point rounding error, in the notation of pbrt (Pharr, Jakob and
//! Humphreys, "Physically Based Rendering", 3rd ed., section 3.9.1).

/// The unit roundoff of `f32`: `2^-24`, half the distance from 1 to the next `f32`.
pub const UNIT_ROUNDOFF: f32 = f32::EPSILON * 0.5;

/// `gamma(n) = n u / (1 - n u)`: a value computed with `n` roundings of relative error `u`
/// each lies within `gamma(n)` relative of the exact one (for `n u < 1`).
pub const fn gamma(n: u32) -> f32 {
    let nu = n as f32 * UNIT_ROUNDOFF;
    nu / (1.0 - nu)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gamma_is_slightly_above_n_u() {
        for n in 1..8 {
            let g = gamma(n);
            assert!(g > n as f32 * UNIT_ROUNDOFF && g < (n as f32 + 0.01) * UNIT_ROUNDOFF);
        }
    }
}
