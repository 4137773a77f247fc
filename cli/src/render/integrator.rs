//! What a ray sees: the reference paper's shading. At the nearest hit, the material's emission,
//! its ambient share (darkened by ambient occlusion when asked), and for each light whose
//! shadow ray is not blocked a Lambertian term and a Blinn-Phong highlight; with one diffuse
//! bounce asked, the light a cosine-distributed ray from a camera ray's hit brings back (the
//! paper's global illumination, one bounce deep); then, for a mirror, the reflected ray, to a
//! depth limit. Textures are filtered by the ray's footprint: its width
//! at the origin plus its spread times the distance, divided by the cosine at the surface, in
//! the triangle's texels.

use super::scene::{Mesh, RenderScene};
use super::{BLOCKS_LIGHT_MASK, RenderSettings, SEEN_MASK};
use crate::workload::{LIGHT_MARGIN_RELATIVE, SplitMix64, surface_origin};
use glam::{Vec2, Vec3};
use kdrt::{CommittedScene, Hit, Ray};

/// The cosine below which a grazing surface's footprint stops growing (at 1/20 the texture
/// footprint would span twenty pixels' worth of texels, and the mip-map's top levels do).
const MIN_FOOTPRINT_COSINE: f32 = 0.05;

/// Rays traced, by kind (the paper counts them all as ray segments).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RayCounts {
    /// From the camera.
    pub primary: u64,
    /// Toward the lights.
    pub shadow: u64,
    /// Off mirrors.
    pub reflection: u64,
    /// Ambient occlusion's.
    pub occlusion: u64,
    /// Diffuse bounces'.
    pub bounce: u64,
}

impl RayCounts {
    /// Every ray.
    pub fn total(&self) -> u64 {
        self.primary + self.shadow + self.reflection + self.occlusion + self.bounce
    }

    /// The counts of both.
    pub fn add(&mut self, other: &RayCounts) {
        self.primary += other.primary;
        self.shadow += other.shadow;
        self.reflection += other.reflection;
        self.occlusion += other.occlusion;
        self.bounce += other.bounce;
    }
}

/// How wide a ray is: `width` at its origin, growing by `spread` per unit of distance.
#[derive(Clone, Copy, Debug)]
pub struct Footprint {
    pub width: f32,
    pub spread: f32,
}

/// A scene's rays, traced and shaded.
pub struct Integrator<'a> {
    pub scene: &'a RenderScene,
    pub committed: &'a CommittedScene,
    pub settings: &'a RenderSettings,
    /// How far ambient occlusion's rays reach.
    pub occlusion_radius: f32,
}

impl Integrator<'_> {
    /// The leaf of the kd-tree holding `origin`, the point a hit's secondary rays start from,
    /// when they are to start there ([`RenderSettings::leaf_start`]).
    fn leaf_of(&self, origin: Vec3) -> Option<u32> {
        if self.settings.leaf_start { self.committed.leaf_at(origin) } else { None }
    }

    /// Whether anything blocks `ray`, from the leaf of its origin when known.
    fn blocked(&self, ray: &Ray, start: Option<u32>) -> bool {
        match start {
            Some(leaf) => self.committed.occluded_from_leaf(ray, leaf),
            None => self.committed.occluded(ray),
        }
    }

    /// The light arriving along `ray` (of unit direction, starting in leaf `start` when known),
    /// `depth` reflections deep; `bounced` when the ray is a diffuse bounce's (which brings back
    /// direct light only).
    pub fn radiance(
        &self,
        (ray, start): (&Ray, Option<u32>),
        footprint: Footprint,
        (depth, bounced): (u32, bool),
        rng: &mut SplitMix64,
        counts: &mut RayCounts,
    ) -> Vec3 {
        // The leaf the hit was found in, where its secondary rays start: reported by the query
        // of a ray from the root; found by a descent for a ray that itself started in a leaf.
        let (hit, found_in) = match (start, self.settings.leaf_start) {
            (Some(leaf), _) => (self.committed.intersect_from_leaf(ray, leaf), None),
            (None, true) => self.committed.intersect_with_leaf(ray).map_or((None, None), |(h, l)| (Some(h), l)),
            (None, false) => (self.committed.intersect(ray), None),
        };
        let Some(hit) = hit else { return Vec3::ZERO };
        let Some((origin, normal)) = surface_origin(ray, &hit) else { return Vec3::ZERO };
        let leaf = found_in.or_else(|| self.leaf_of(origin));
        let mesh = &self.scene.meshes[hit.geom_id as usize];
        let material = &self.scene.materials[mesh.material];
        let point = ray.at(hit.t);
        let width = footprint.width + footprint.spread * hit.t;
        let albedo = match material.texture {
            Some(t) => {
                // The footprint is `width` across the ray and `width / cosine` along the surface's
                // slope; one isotropic filter takes their geometric mean, trading a little
                // aliasing at grazing angles for much less blur than the longer side would give.
                let cosine = normal.dot(ray.direction).abs().max(MIN_FOOTPRINT_COSINE);
                let (uv, texels_per_unit) = texture_frame(mesh, &hit, self.scene.textures[t].size());
                let texels = width / cosine.sqrt() * texels_per_unit;
                material.diffuse * self.scene.textures[t].sample(uv, texels, self.settings.filtering)
            }
            None => material.diffuse,
        };
        let camera_hit = depth == 0 && !bounced;
        let open = if camera_hit && self.settings.occlusion_samples > 0 {
            self.unoccluded((origin, leaf), normal, rng, counts)
        } else {
            1.0
        };
        let mut colour = material.emission + albedo * (self.scene.ambient * open);
        for light in &self.scene.lights {
            let to_light = light.position() - origin;
            let distance = to_light.length();
            let Some(l) = to_light.try_normalize() else { continue };
            let cosine = normal.dot(l);
            if cosine <= 0.0 {
                continue;
            }
            counts.shadow += 1;
            let shadow = Ray {
                mask: BLOCKS_LIGHT_MASK,
                ..Ray::segment(origin, l, 0.0, distance * (1.0 - LIGHT_MARGIN_RELATIVE))
            };
            if self.blocked(&shadow, leaf) {
                continue;
            }
            let irradiance = light.irradiance_at(point);
            colour += irradiance * albedo * cosine;
            if material.specular != Vec3::ZERO
                && let Some(half) = (l - ray.direction).try_normalize()
            {
                colour += irradiance * material.specular * normal.dot(half).max(0.0).powf(material.shininess);
            }
        }
        if camera_hit && self.settings.diffuse_bounce && albedo != Vec3::ZERO {
            counts.bounce += 1;
            let bounce = Ray { mask: SEEN_MASK, ..Ray::new(origin, cosine_direction(normal, rng)) };
            let footprint = Footprint { width, spread: footprint.spread };
            colour += albedo * self.radiance((&bounce, leaf), footprint, (depth, true), rng, counts);
        }
        if material.mirror != Vec3::ZERO && depth < self.settings.max_depth && !bounced {
            counts.reflection += 1;
            let reflected = ray.direction - 2.0 * ray.direction.dot(normal) * normal;
            let bounce = Ray { mask: SEEN_MASK, ..Ray::new(origin, reflected.normalize()) };
            let footprint = Footprint { width, spread: footprint.spread };
            colour += material.mirror * self.radiance((&bounce, leaf), footprint, (depth + 1, false), rng, counts);
        }
        colour
    }

    /// The fraction of ambient occlusion's rays from `origin` (in leaf `start` when known;
    /// cosine-distributed about `normal`) that leave within the radius unblocked.
    fn unoccluded(
        &self,
        (origin, start): (Vec3, Option<u32>),
        normal: Vec3,
        rng: &mut SplitMix64,
        counts: &mut RayCounts,
    ) -> f32 {
        let samples = self.settings.occlusion_samples;
        let mut open = 0;
        for _ in 0..samples {
            let ray = Ray {
                mask: BLOCKS_LIGHT_MASK,
                ..Ray::segment(origin, cosine_direction(normal, rng), 0.0, self.occlusion_radius)
            };
            if !self.blocked(&ray, start) {
                open += 1;
            }
        }
        counts.occlusion += u64::from(samples);
        open as f32 / samples as f32
    }
}

/// A direction about `normal` (unit) distributed as the cosine to it.
fn cosine_direction(normal: Vec3, rng: &mut SplitMix64) -> Vec3 {
    let (tangent, bitangent) = normal.any_orthonormal_pair();
    let (r1, r2) = (rng.next_f32(), rng.next_f32());
    let (radius, angle) = (r1.sqrt(), std::f32::consts::TAU * r2);
    let local = Vec3::new(radius * angle.cos(), radius * angle.sin(), (1.0 - r1).max(0.0).sqrt());
    (tangent * local.x + bitangent * local.y + normal * local.z).normalize()
}

/// The texture coordinates at `hit` and the texels of a `size` texture per unit of length on
/// its triangle (the square root of the texture area over the world area); no texture
/// coordinates give `(0, 0)` and one texel per unit.
fn texture_frame(mesh: &Mesh, hit: &Hit, (width, height): (usize, usize)) -> (Vec2, f32) {
    let Some(texcoords) = &mesh.texcoords else { return (Vec2::ZERO, 1.0) };
    let triangle = mesh.triangles.indices[hit.prim_id as usize];
    let [a, b, c] = triangle.map(|i| Vec2::from(texcoords[i as usize]));
    let [p, q, r] = triangle.map(|i| Vec3::from(mesh.triangles.positions[i as usize]));
    let uv = a * (1.0 - hit.u - hit.v) + b * hit.u + c * hit.v;
    let uv_area = ((b - a).perp_dot(c - a) * 0.5).abs() * (width * height) as f32;
    let world_area = (q - p).cross(r - p).length() * 0.5;
    let density = if world_area > 0.0 { (uv_area / world_area).sqrt() } else { 1.0 };
    (uv, density)
}
