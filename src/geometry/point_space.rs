//! How a point query's world-space sphere looks in the space of a scene it searches:
//! [`PointSpace`]. Through a similarity (a rotation, a uniform scale, a translation) the sphere
//! is a sphere, its radius scaled by the transform's scale; through any other affine map it is
//! an ellipsoid, which the search covers by its bounding box, as Embree does (its "AABB" point
//! queries). The callbacks are told which: [`PointSpace::similarity`] is the scale, or 0.

use super::reach::Reach;
use super::rounding::gamma;
use glam::{Affine3A, Mat3, Vec3};

/// Embree's tolerance for a similarity (`similarityTransform`): the columns' dot products and
/// the differences of their squared lengths may be this far from 0, absolutely. Copied so that
/// the scale callbacks are given is Embree's.
pub const SIMILARITY_TOLERANCE: f32 = 1e-5;

/// The relative error bound of one coordinate of a point moved by an affine map, three
/// products and three sums (no fused multiply-add).
const MOVE_ERROR: f32 = gamma(6);

/// The scale by which `linear` scales distances when it is a similarity by Embree's rule (its
/// columns pairwise orthogonal and of equal squared length, each within
/// [`SIMILARITY_TOLERANCE`]), else 0.
pub fn similarity_scale(linear: &Mat3) -> f32 {
    let (x, y, z) = (linear.x_axis, linear.y_axis, linear.z_axis);
    let orthogonal = [x.dot(y), x.dot(z), y.dot(z)].iter().all(|d| d.abs() <= SIMILARITY_TOLERANCE);
    let (xx, yy, zz) = (x.length_squared(), y.length_squared(), z.length_squared());
    let equal = [xx - yy, xx - zz, yy - zz].iter().all(|d| d.abs() <= SIMILARITY_TOLERANCE);
    if orthogonal && equal { xx.sqrt() } else { 0.0 }
}

/// An upper bound of the factor `linear` stretches distances by, its spectral norm: the square
/// root of the largest eigenvalue of `L^T L`, which Gershgorin's theorem bounds by the largest
/// of `|v_i|^2 + sum_{j != i} |v_i . v_j|` over its columns `v_i` (for a similarity by Embree's
/// tolerance, a little more than its scale; for an exact one, its scale), widened for the
/// rounding of the products and sums.
fn stretch(linear: &Mat3) -> f32 {
    let v = [linear.x_axis, linear.y_axis, linear.z_axis];
    let row = |i: usize| (0..3).map(|j| if i == j { v[i].length_squared() } else { v[i].dot(v[j]).abs() }).sum::<f32>();
    let largest = row(0).max(row(1)).max(row(2));
    largest.sqrt() * (1.0 + STRETCH_ERROR)
}

/// The relative error bound of [`stretch`]: its dot products and sums (eight roundings) and the
/// square root's.
const STRETCH_ERROR: f32 = gamma(10);

/// A scene's space as a point query sees it: the linear part of the map from world space into
/// it, and the scale it is a similarity with, or 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointSpace {
    /// The linear part of the map from world space into this space.
    linear: Mat3,
    /// [`similarity_scale`] of the map: what the callbacks are told (1 in world space).
    similarity: f32,
    /// An upper bound of the factor the map stretches distances by, when it is a similarity:
    /// Embree's tolerance lets its columns differ a little, and a sphere of radius `r s` could
    /// miss the ellipsoid it stands for.
    stretch: f32,
}

impl PointSpace {
    /// World space itself.
    pub const WORLD: PointSpace = PointSpace { linear: Mat3::IDENTITY, similarity: 1.0, stretch: 1.0 };

    /// The space `world_to_space` maps world space into.
    pub fn of(world_to_space: &Affine3A) -> PointSpace {
        Self::WORLD.then(world_to_space)
    }

    /// The space `to_next` maps this space into: a similarity when this space is one and
    /// `to_next` is one (by Embree's rule), its scale the product of theirs.
    pub fn then(&self, to_next: &Affine3A) -> PointSpace {
        let next = Mat3::from(to_next.matrix3);
        let own = similarity_scale(&next);
        let similarity = if self.similarity > 0.0 && own > 0.0 { self.similarity * own } else { 0.0 };
        PointSpace { linear: next * self.linear, similarity, stretch: self.stretch * stretch(&next) }
    }

    /// The scale world distances have in this space, when the map into it is a similarity;
    /// 0 when it is not (callbacks must then measure in world space).
    pub fn similarity(&self) -> f32 {
        self.similarity
    }

    /// What a query of world radius `radius` covers round `centre`, the query point moved into
    /// this space, widened by `slack` on each axis (the rounding of that move, see
    /// [`move_slack`]): a sphere when the map is a similarity, else the box bounding the
    /// ellipsoid the sphere maps to (half extents `radius |row_i(L)|`, tighter than Embree's box
    /// of the mapped cube, `radius sum_j |L_ij|`, and as sure to hold the ellipsoid).
    pub fn reach(&self, centre: Vec3, radius: f32, slack: Vec3) -> Reach {
        if radius == f32::INFINITY {
            return Reach::sphere(centre, radius);
        }
        if self.similarity > 0.0 {
            return Reach::sphere(centre, radius * self.stretch + slack.length());
        }
        let rows = self.linear.transpose();
        let spread = Vec3::new(rows.x_axis.length(), rows.y_axis.length(), rows.z_axis.length());
        Reach::cuboid(centre, radius * spread * (1.0 + MOVE_ERROR) + slack)
    }
}

/// A bound of the rounding error of each coordinate of `point` moved by `transform`, so that a
/// reach round the moved point holds what the exact one would.
pub fn move_slack(transform: &Affine3A, point: Vec3) -> Vec3 {
    let rows = Mat3::from(transform.matrix3).transpose();
    let p = point.abs();
    let magnitude = Vec3::new(rows.x_axis.abs().dot(p), rows.y_axis.abs().dot(p), rows.z_axis.abs().dot(p));
    (magnitude + Vec3::from(transform.translation).abs()) * MOVE_ERROR
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Quat;

    #[test]
    fn similarities_are_told_by_their_scale_and_others_by_zero() {
        let rotation = Quat::from_rotation_y(std::f32::consts::FRAC_PI_2) * Quat::from_rotation_x(0.2);
        let similar = Affine3A::from_scale_rotation_translation(Vec3::splat(0.5), rotation, Vec3::new(1.0, 2.0, 3.0));
        assert!((PointSpace::of(&similar).similarity() - 0.5).abs() < 1e-6);
        let stretched = Affine3A::from_scale(Vec3::new(1.0, 2.0, 3.0));
        assert_eq!(PointSpace::of(&stretched).similarity(), 0.0);
        assert_eq!(PointSpace::of(&similar).then(&stretched).similarity(), 0.0);
        assert_eq!(PointSpace::WORLD.similarity(), 1.0);
    }

    #[test]
    fn a_stretched_space_reaches_the_box_of_the_ellipsoid() {
        let space = PointSpace::of(&Affine3A::from_scale(Vec3::new(1.0, 2.0, 3.0)));
        let reach = space.reach(Vec3::ZERO, 1.0, Vec3::ZERO);
        assert!(reach.meets_box(Vec3::new(0.0, 1.99, 0.0), Vec3::splat(10.0)));
        assert!(!reach.meets_box(Vec3::new(0.0, 2.01, 0.0), Vec3::splat(10.0)));
        assert!(reach.meets_box(Vec3::new(0.0, 0.0, 2.99), Vec3::splat(10.0)));
        assert!(!reach.meets_box(Vec3::new(1.01, 0.0, 0.0), Vec3::splat(10.0)));
    }

    #[test]
    fn a_near_similarity_by_embrees_tolerance_stretches_no_distance_beyond_its_bound() {
        // Columns of squared lengths 1e-5 apart and a dot product just within the tolerance:
        // a similarity by Embree's rule, which stretches some directions more than its scale.
        let (a, b) = (1.0f32, (1.0f32 + 0.9e-5).sqrt());
        let skew = 0.9e-5;
        let linear = Mat3::from_cols(Vec3::new(a, 0.0, 0.0), Vec3::new(skew, b, 0.0), Vec3::new(0.0, 0.0, b));
        assert!(similarity_scale(&linear) > 0.0);
        let bound = stretch(&linear);
        let mut rng = crate::rng::SplitMix64::new(3);
        for _ in 0..10_000 {
            let v = Vec3::new(rng.next_signed_f32(), rng.next_signed_f32(), rng.next_signed_f32());
            let (v, stretched) = (v.as_dvec3(), (linear.as_dmat3() * v.as_dvec3()).length());
            assert!(stretched <= f64::from(bound) * v.length(), "{v} is stretched beyond {bound}");
        }
        assert!(bound < 1.0 + 2e-5, "and the bound stays tight: {bound}");
    }

    #[test]
    fn a_similar_space_scales_the_radius() {
        let space = PointSpace::of(&Affine3A::from_scale(Vec3::splat(4.0)));
        let reach = space.reach(Vec3::ZERO, 1.0, Vec3::ZERO);
        assert!(reach.meets_box(Vec3::new(3.99, 0.0, 0.0), Vec3::splat(10.0)));
        assert!(!reach.meets_box(Vec3::new(4.01, 0.0, 0.0), Vec3::splat(10.0)));
    }
}
