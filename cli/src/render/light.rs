//! Point lights and spotlights, as the reference paper's renderer has them.

use glam::Vec3;

/// A light. Its irradiance falls off with the square of the distance: `intensity` is what a
/// surface facing the light receives at distance 1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Light {
    /// Shines equally in every direction.
    Point {
        /// Where it is.
        position: Vec3,
        /// Colour times intensity.
        power: Vec3,
    },
    /// Shines in a cone: fully within `cos_inner` of its axis, fading to nothing at
    /// `cos_outer`.
    Spot {
        /// Where it is.
        position: Vec3,
        /// The cone's axis, normalised.
        direction: Vec3,
        /// Colour times intensity.
        power: Vec3,
        /// Cosine of the angle up to which the light is full.
        cos_inner: f32,
        /// Cosine of the angle beyond which it is dark.
        cos_outer: f32,
    },
}

impl Light {
    /// A point light of `colour` and `intensity` at `position`.
    pub fn point(position: Vec3, colour: Vec3, intensity: f32) -> Self {
        Light::Point { position, power: colour * intensity }
    }

    /// A spotlight at `position` aimed along `direction`, full within `cone_degrees` of its
    /// axis and fading to nothing over `falloff_degrees` more; `None` when the direction is
    /// zero or not finite, or the angles are not in `[0, 180]` together.
    pub fn spot(
        position: Vec3,
        direction: Vec3,
        (colour, intensity): (Vec3, f32),
        cone_degrees: f32,
        falloff_degrees: f32,
    ) -> Option<Self> {
        let direction = direction.try_normalize()?;
        let outer = cone_degrees + falloff_degrees;
        let angles_ok = cone_degrees >= 0.0 && falloff_degrees >= 0.0 && outer <= 180.0;
        angles_ok.then(|| Light::Spot {
            position,
            direction,
            power: colour * intensity,
            cos_inner: cone_degrees.to_radians().cos(),
            cos_outer: outer.to_radians().cos(),
        })
    }

    /// Where the light is (shadow rays aim there).
    pub fn position(&self) -> Vec3 {
        match *self {
            Light::Point { position, .. } | Light::Spot { position, .. } => position,
        }
    }

    /// What reaches `point` from the light, facing it, before any cosine and shadow.
    pub fn irradiance_at(&self, point: Vec3) -> Vec3 {
        let to_point = point - self.position();
        let distance_squared = to_point.length_squared().max(f32::MIN_POSITIVE);
        match *self {
            Light::Point { power, .. } => power / distance_squared,
            Light::Spot { direction, power, cos_inner, cos_outer, .. } => {
                let cosine = direction.dot(to_point / distance_squared.sqrt());
                let edge = if cos_inner > cos_outer {
                    ((cosine - cos_outer) / (cos_inner - cos_outer)).clamp(0.0, 1.0)
                } else if cosine >= cos_inner {
                    1.0
                } else {
                    0.0
                };
                // Smoothstep: no visible ring at either edge of the fall-off.
                power * (edge * edge * (3.0 - 2.0 * edge)) / distance_squared
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_point_light_falls_off_with_the_square_of_the_distance() {
        let light = Light::point(Vec3::ZERO, Vec3::ONE, 4.0);
        assert_eq!(light.irradiance_at(Vec3::X), Vec3::splat(4.0));
        assert_eq!(light.irradiance_at(Vec3::X * 2.0), Vec3::ONE);
    }

    #[test]
    fn a_spotlight_is_full_in_its_cone_and_dark_beyond_the_falloff() {
        let light = Light::spot(Vec3::ZERO, Vec3::NEG_Y, (Vec3::ONE, 1.0), 20.0, 10.0).unwrap();
        assert_eq!(light.irradiance_at(Vec3::NEG_Y), Vec3::ONE);
        let at = |degrees: f32| {
            let r = degrees.to_radians();
            light.irradiance_at(Vec3::new(r.sin(), -r.cos(), 0.0)).x
        };
        assert!((at(15.0) - 1.0).abs() < 1e-6, "{}", at(15.0));
        assert!(at(25.0) > 0.01 && at(25.0) < 0.99, "{}", at(25.0));
        assert_eq!(at(35.0), 0.0);
        assert!(Light::spot(Vec3::ZERO, Vec3::ZERO, (Vec3::ONE, 1.0), 20.0, 10.0).is_none());
        assert!(Light::spot(Vec3::ZERO, Vec3::Y, (Vec3::ONE, 1.0), 170.0, 20.0).is_none());
    }
}
