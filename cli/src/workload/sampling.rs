//! Direction sampling without trigonometry, so every machine draws bit-identical rays.
//!
//! `sin`, `cos` and friends come from the platform's libm and may differ in the last bit between
//! machines; `+`, `*`, `/` and `sqrt` are correctly rounded by IEEE 754. Every sampler here starts
//! from a point drawn uniformly in the unit disk by rejection, and uses only those operations.

use glam::{Vec2, Vec3};

use kdrt::rng::SplitMix64;

/// A point uniformly distributed in the open unit disk, by rejection from the square `[-1, 1)^2`.
///
/// Accepts with probability pi/4, so about 1.27 draws on average. The centre is rejected too,
/// so the result is never exactly zero (callers may divide by its length).
pub fn unit_disk(rng: &mut SplitMix64) -> Vec2 {
    loop {
        let p = Vec2::new(rng.next_signed_f32(), rng.next_signed_f32());
        let r2 = p.length_squared();
        if r2 < 1.0 && r2 > 0.0 {
            return p;
        }
    }
}

/// A unit vector uniformly distributed on the sphere (Marsaglia, "Choosing a point from the
/// surface of a sphere", Ann. Math. Statist. 1972): from a disk point `(x, y)` with `s = x^2 + y^2`,
/// `(2x sqrt(1 - s), 2y sqrt(1 - s), 1 - 2s)`.
pub fn unit_sphere(rng: &mut SplitMix64) -> Vec3 {
    let p = unit_disk(rng);
    let s = p.length_squared();
    let scale = 2.0 * (1.0 - s).sqrt();
    Vec3::new(p.x * scale, p.y * scale, 1.0 - 2.0 * s).normalize()
}

/// A unit vector in the hemisphere around the unit vector `normal`, with density proportional
/// to the cosine of its angle to `normal` (Malley's method: lift a uniform disk point onto the
/// hemisphere). The result is never perpendicular to `normal`: its cosine is at least
/// `sqrt(1 - s)` with `s < 1`.
///
/// `normal` must be normalised; the tangent frame is Duff et al., "Building an Orthonormal Basis,
/// Revisited" (JCGT 2017), through `glam`'s `any_orthonormal_pair`.
pub fn cosine_hemisphere(rng: &mut SplitMix64, normal: Vec3) -> Vec3 {
    let p = unit_disk(rng);
    let height = (1.0 - p.length_squared()).sqrt();
    let (tangent, bitangent) = normal.any_orthonormal_pair();
    (tangent * p.x + bitangent * p.y + normal * height).normalize()
}

#[cfg(test)]
mod tests {
    use super::*;

    const SAMPLES: usize = 20_000;
    /// Slack for "is a unit vector" after rounding.
    const UNIT_TOLERANCE: f32 = 1e-5;

    #[test]
    fn disk_points_are_inside_the_unit_disk() {
        let mut rng = SplitMix64::new(1);
        for _ in 0..SAMPLES {
            let p = unit_disk(&mut rng);
            assert!(p.length_squared() < 1.0 && p != Vec2::ZERO);
        }
    }

    #[test]
    fn sphere_directions_are_unit_and_balanced() {
        let mut rng = SplitMix64::new(2);
        let mut sum = Vec3::ZERO;
        for _ in 0..SAMPLES {
            let d = unit_sphere(&mut rng);
            assert!((d.length() - 1.0).abs() < UNIT_TOLERANCE);
            sum += d;
        }
        // The mean of uniform directions is zero; its standard error is about 1/sqrt(3N).
        let mean = sum / SAMPLES as f32;
        assert!(mean.length() < 0.03, "mean direction {mean}");
    }

    #[test]
    fn hemisphere_directions_face_the_normal_with_cosine_weight() {
        let mut rng = SplitMix64::new(3);
        let normal = Vec3::new(1.0, -2.0, 0.5).normalize();
        let mut cosine_sum = 0.0;
        for _ in 0..SAMPLES {
            let d = cosine_hemisphere(&mut rng, normal);
            assert!((d.length() - 1.0).abs() < UNIT_TOLERANCE);
            let cosine = d.dot(normal);
            assert!(cosine > 0.0);
            cosine_sum += cosine;
        }
        // For a cosine-weighted hemisphere, E[cos] = 2/3 (uniform would give 1/2).
        let mean = cosine_sum / SAMPLES as f32;
        assert!((mean - 2.0 / 3.0).abs() < 0.01, "mean cosine {mean}");
    }
}
