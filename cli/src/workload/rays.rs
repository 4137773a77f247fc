//! Secondary and random rays: shadow, diffuse and random, generated from data only.
//!
//! The generators take the primary rays and their hits as plain data, so they work with any
//! tracer (kdrt, Embree, brute force) and never trace anything themselves.

use glam::Vec3;

use super::sampling::{cosine_hemisphere, unit_sphere};
use kdrt::rng::SplitMix64;
use kdrt::{Hit, Ray};

/// Secondary rays start this far off the surface, relative to the scale of the hit
/// (see [`surface_origin`]): far above the rounding error of a float hit point (about 1e-7
/// relative), and still small next to the scene (about 2e-3 on sponza, which is 35 units long).
pub const SURFACE_OFFSET_RELATIVE: f32 = 1e-4;
/// Shadow rays end this fraction of their length short of the light, so a light placed on a
/// surface does not shadow itself.
pub const LIGHT_MARGIN_RELATIVE: f32 = 1e-4;
/// Random-ray origins fill the scene box scaled by this factor about its centre (10% larger).
pub const RANDOM_BOX_SCALE: f32 = 1.1;
/// The seed the tests and benchmarks use for diffuse rays.
pub const DIFFUSE_SEED: u64 = 0xD1FF_05E0;
/// The seed the tests and benchmarks use for random rays.
pub const RANDOM_SEED: u64 = 0x5A4D_0F00;

/// Where a secondary ray leaves the hit of `ray`, and the unit geometric normal on that side.
///
/// The hit point `ray.at(hit.t)` is moved along the geometric normal, flipped toward the side
/// the ray came from, by `SURFACE_OFFSET_RELATIVE * scale`, where `scale` is the larger of the
/// hit point's largest coordinate magnitude and its distance from the ray origin: the sizes the
/// float error of the hit point grows with. `None` when the normal is zero or not finite
/// (a degenerate triangle) or the hit point is not finite.
pub fn surface_origin(ray: &Ray, hit: &Hit) -> Option<(Vec3, Vec3)> {
    let point = ray.at(hit.t);
    let normal = hit.ng.try_normalize()?;
    let facing = if normal.dot(ray.direction) > 0.0 { -normal } else { normal };
    let scale = point.abs().max_element().max((point - ray.origin).length());
    let origin = point + facing * (SURFACE_OFFSET_RELATIVE * scale);
    origin.is_finite().then_some((origin, facing))
}

/// Checks that every primary ray comes with its hit (or miss).
fn assert_paired(primaries: &[Ray], hits: &[Option<Hit>]) {
    assert_eq!(primaries.len(), hits.len(), "one hit (or None) per primary ray");
}

/// One shadow ray per hit, toward the point light `light`: an occlusion query.
///
/// For the hit of `primaries[i]` (misses and degenerate hits are skipped, so the result may be
/// shorter than the input; order is kept), the ray starts at [`surface_origin`], has a unit
/// direction toward `light`, `tnear = 0` and `tfar` = its distance to the light shortened by
/// `LIGHT_MARGIN_RELATIVE`. A hit at the light's own position gives no ray.
///
/// # Panics
/// When `primaries` and `hits` differ in length.
pub fn shadow_rays(primaries: &[Ray], hits: &[Option<Hit>], light: Vec3) -> Vec<Ray> {
    assert_paired(primaries, hits);
    let to_light = |(ray, hit): (&Ray, &Option<Hit>)| {
        let (origin, _) = surface_origin(ray, hit.as_ref()?)?;
        let offset = light - origin;
        let distance = offset.length();
        let direction = offset.try_normalize()?;
        let tfar = distance * (1.0 - LIGHT_MARGIN_RELATIVE);
        Some(Ray::segment(origin, direction, 0.0, tfar))
    };
    primaries.iter().zip(hits).filter_map(to_light).collect()
}

/// One diffuse ray per hit: a cosine-weighted unit direction in the hemisphere of the geometric
/// normal facing the ray origin, from [`surface_origin`], over `(0, +inf]`.
///
/// Misses and degenerate hits are skipped (order is kept). The directions are drawn from one
/// [`SplitMix64`] stream started at `seed`, in order, without trigonometry: the same inputs
/// give bit-identical rays on every machine.
///
/// # Panics
/// When `primaries` and `hits` differ in length.
pub fn diffuse_rays(primaries: &[Ray], hits: &[Option<Hit>], seed: u64) -> Vec<Ray> {
    assert_paired(primaries, hits);
    let mut rng = SplitMix64::new(seed);
    let mut bounce = |(ray, hit): (&Ray, &Option<Hit>)| {
        let (origin, normal) = surface_origin(ray, hit.as_ref()?)?;
        Some(Ray::new(origin, cosine_hemisphere(&mut rng, normal)))
    };
    primaries.iter().zip(hits).filter_map(&mut bounce).collect()
}

/// `count` rays with origins uniform in the box `[bounds_min, bounds_max]` scaled by
/// `RANDOM_BOX_SCALE` about its centre, and unit directions uniform on the sphere, over
/// `(0, +inf]`.
///
/// Deterministic for a given `seed` (one [`SplitMix64`] stream: origin x, y, z, then the
/// direction, ray after ray; no trigonometry). A flat or point box gives origins on it.
pub fn random_rays(bounds_min: Vec3, bounds_max: Vec3, count: usize, seed: u64) -> Vec<Ray> {
    let mut rng = SplitMix64::new(seed);
    let centre = (bounds_min + bounds_max) * 0.5;
    let half_extent = (bounds_max - bounds_min) * (0.5 * RANDOM_BOX_SCALE);
    let mut random_ray = || {
        let unit_cube = Vec3::new(rng.next_signed_f32(), rng.next_signed_f32(), rng.next_signed_f32());
        Ray::new(centre + half_extent * unit_cube, unit_sphere(&mut rng))
    };
    (0..count).map(|_| random_ray()).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Slack for "is a unit vector" after rounding.
    const UNIT_TOLERANCE: f32 = 1e-5;

    /// One triangle in the plane `y = 0`, hit at `t = 2` from above (from `y = 2`, looking
    /// down) and from below (from `y = -2`, looking up), plus a miss. Its normal points down
    /// (-y), so the hit from above sees its back.
    fn floor_hits() -> (Vec<Ray>, Vec<Option<Hit>>) {
        let hit =
            Hit { t: 2.0, u: 0.25, v: 0.25, ng: Vec3::new(0.0, -3.0, 0.0), geom_id: 0, prim_id: 7, inst_id: u32::MAX };
        let primaries = vec![
            Ray::new(Vec3::new(0.5, 2.0, 0.5), Vec3::NEG_Y),
            Ray::new(Vec3::new(0.5, -2.0, 0.5), Vec3::Y),
            Ray::new(Vec3::new(9.0, 2.0, 9.0), Vec3::X),
        ];
        (primaries, vec![Some(hit), Some(hit), None])
    }

    #[test]
    fn secondary_origins_are_just_off_the_surface_on_the_incoming_side() {
        let (primaries, hits) = floor_hits();
        for (ray, hit) in primaries.iter().zip(&hits).take(2) {
            let (origin, normal) = surface_origin(ray, hit.as_ref().unwrap()).unwrap();
            let side = ray.origin.y.signum();
            assert_eq!(normal, Vec3::Y * side);
            assert!(origin.y * side > 0.0 && origin.y.abs() < 1e-3, "origin {origin}");
        }
    }

    #[test]
    fn shadow_rays_aim_at_the_light_and_stop_short_of_it() {
        let (primaries, hits) = floor_hits();
        let light = Vec3::new(3.0, 5.0, -1.0);
        let rays = shadow_rays(&primaries, &hits, light);
        assert_eq!(rays.len(), 2, "one per hit, none for the miss");
        for ray in &rays {
            assert!((ray.direction.length() - 1.0).abs() < UNIT_TOLERANCE);
            let distance = (light - ray.origin).length();
            assert!(ray.tfar < distance && ray.tfar > 0.99 * distance);
            assert!((ray.at(distance) - light).length() < 1e-4, "points at the light");
            assert_eq!(ray.tnear, 0.0);
        }
    }

    #[test]
    fn diffuse_rays_leave_on_the_incoming_side_and_repeat_for_a_seed() {
        let (primaries, hits) = floor_hits();
        let rays = diffuse_rays(&primaries, &hits, DIFFUSE_SEED);
        assert_eq!(rays.len(), 2);
        for (ray, primary) in rays.iter().zip(&primaries) {
            assert!((ray.direction.length() - 1.0).abs() < UNIT_TOLERANCE);
            assert!(ray.direction.y * primary.origin.y > 0.0, "back toward the ray origin");
        }
        assert_eq!(rays, diffuse_rays(&primaries, &hits, DIFFUSE_SEED));
        assert_ne!(rays, diffuse_rays(&primaries, &hits, DIFFUSE_SEED + 1));
    }

    #[test]
    fn degenerate_hits_give_no_secondary_rays() {
        let (primaries, mut hits) = floor_hits();
        for hit in hits.iter_mut().flatten() {
            hit.ng = Vec3::ZERO;
        }
        assert!(shadow_rays(&primaries, &hits, Vec3::Y).is_empty());
        assert!(diffuse_rays(&primaries, &hits, 1).is_empty());
    }

    #[test]
    fn random_rays_fill_the_enlarged_box_with_unit_directions() {
        let (min, max) = (Vec3::new(-1.0, 0.0, 2.0), Vec3::new(1.0, 4.0, 3.0));
        let rays = random_rays(min, max, 10_000, RANDOM_SEED);
        assert_eq!(rays.len(), 10_000);
        let margin = (max - min) * ((RANDOM_BOX_SCALE - 1.0) * 0.5);
        let (mut lowest, mut highest) = (Vec3::INFINITY, Vec3::NEG_INFINITY);
        for ray in &rays {
            assert!((ray.direction.length() - 1.0).abs() < UNIT_TOLERANCE);
            assert!(ray.is_valid());
            lowest = lowest.min(ray.origin);
            highest = highest.max(ray.origin);
        }
        assert!(lowest.cmpge(min - margin * 1.0001).all() && lowest.cmplt(min).all());
        assert!(highest.cmple(max + margin * 1.0001).all() && highest.cmpgt(max).all());
        assert_eq!(rays, random_rays(min, max, 10_000, RANDOM_SEED));
    }

    #[test]
    #[should_panic(expected = "one hit (or None) per primary ray")]
    fn mismatched_hits_are_refused() {
        let (primaries, hits) = floor_hits();
        shadow_rays(&primaries, &hits[..1], Vec3::Y);
    }
}
