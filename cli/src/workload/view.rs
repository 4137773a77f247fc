//! The standard views: camera and point light per scene, as in the scenes' README.
//!
//! Benchmarks and parity tests compare like with like only on the same rays, so every user of
//! the test scenes takes its camera from here.

use glam::Vec3;

use super::bounds::mesh_bounds;
use kdrt::TriangleMesh;

/// Image width of the standard views, in pixels.
pub const DEFAULT_WIDTH: u32 = 1024;
/// Image height of the standard views, in pixels.
pub const DEFAULT_HEIGHT: u32 = 768;
/// Vertical field of view of the standard views, in degrees.
pub const DEFAULT_FOV_Y_DEGREES: f32 = 60.0;
/// The up direction of every standard view.
pub const DEFAULT_UP: Vec3 = Vec3::Y;

/// Eye of a bounds-derived view: `centre + EYE_OFFSET * |diagonal|`, where `|diagonal|` is the
/// length of `max - min` (the README's "centre + (0.2, 0.15, 0.55) x diagonal"). This puts the
/// eye about 0.6 diagonals from the centre, slightly right, above and in front (+z).
pub const EYE_OFFSET_IN_DIAGONALS: Vec3 = Vec3::new(0.2, 0.15, 0.55);
/// Light of a bounds-derived view ("above the box"): straight above the box centre, this many
/// diagonal lengths above the top face: `(centre.x, max.y + 0.5 * |diagonal|, centre.z)`.
pub const LIGHT_HEIGHT_IN_DIAGONALS: f32 = 0.5;

/// A pinhole camera and a point light.
///
/// Plain data: build one with [`View::standard`] or [`View::from_bounds`], or fill the fields.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View {
    /// Centre of projection.
    pub eye: Vec3,
    /// The point the camera looks at (the image centre).
    pub look_at: Vec3,
    /// Up direction (need not be normalised or perpendicular to the view direction, but not
    /// parallel to it).
    pub up: Vec3,
    /// Vertical field of view, in degrees.
    pub fov_y_degrees: f32,
    /// Image width, in pixels.
    pub width: u32,
    /// Image height, in pixels.
    pub height: u32,
    /// Position of the point light that shadow rays aim at.
    pub light: Vec3,
}

impl View {
    /// The standard view of the scene called `name` (one of
    /// [`SCENE_NAMES`](super::SCENE_NAMES)), or `None` for any other name.
    ///
    /// Cornell box, sponza and sibenik have fixed cameras; bunny and dragon are framed from the
    /// bounds of `mesh` as [`View::from_bounds`] does. `mesh` is read only for those two.
    pub fn standard(name: &str, mesh: &TriangleMesh) -> Option<View> {
        let fixed = |eye: [f32; 3], look_at: [f32; 3], light: [f32; 3]| {
            View::looking(Vec3::from(eye), Vec3::from(look_at), Vec3::from(light))
        };
        match name {
            "cornell_box" => Some(fixed([0.0, 1.0, 3.4], [0.0, 1.0, 0.0], [0.0, 1.9, 0.0])),
            "sponza" => Some(fixed([-14.0, 3.0, 0.0], [10.0, 5.0, 0.0], [0.0, 12.0, 0.0])),
            "sibenik" => Some(fixed([-18.0, -12.0, 0.0], [10.0, -8.0, 0.0], [0.0, -4.0, 0.0])),
            "bunny" | "dragon" => Some(View::fallback(mesh)),
            _ => None,
        }
    }

    /// The standard view of `name` if it has one, otherwise [`View::fallback`] for `mesh`.
    pub fn for_scene(name: &str, mesh: &TriangleMesh) -> View {
        View::standard(name, mesh).unwrap_or_else(|| View::fallback(mesh))
    }

    /// A view of any mesh, framed from its bounds as bunny's is (see [`View::from_bounds`]).
    /// A mesh without positions is framed as the unit cube around the origin.
    pub fn fallback(mesh: &TriangleMesh) -> View {
        let (min, max) = mesh_bounds(mesh).unwrap_or((Vec3::splat(-0.5), Vec3::splat(0.5)));
        View::from_bounds(min, max)
    }

    /// A view of the box `[min, max]`: looking at its centre from
    /// `centre + EYE_OFFSET_IN_DIAGONALS * |diagonal|`, lit from
    /// `(centre.x, max.y + LIGHT_HEIGHT_IN_DIAGONALS * |diagonal|, centre.z)`.
    ///
    /// A single point (a box of zero diagonal) is framed as if its diagonal were 1, so the eye
    /// never coincides with the look-at point. The corners must be finite.
    pub fn from_bounds(min: Vec3, max: Vec3) -> View {
        let centre = (min + max) * 0.5;
        let length = (max - min).length();
        let diagonal = if length > 0.0 { length } else { 1.0 };
        let eye = centre + EYE_OFFSET_IN_DIAGONALS * diagonal;
        let light = Vec3::new(centre.x, max.y + LIGHT_HEIGHT_IN_DIAGONALS * diagonal, centre.z);
        View::looking(eye, centre, light)
    }

    /// A view with the default size, field of view and up vector.
    fn looking(eye: Vec3, look_at: Vec3, light: Vec3) -> View {
        View {
            eye,
            look_at,
            up: DEFAULT_UP,
            fov_y_degrees: DEFAULT_FOV_Y_DEGREES,
            width: DEFAULT_WIDTH,
            height: DEFAULT_HEIGHT,
            light,
        }
    }

    /// The same view rendered at `width` x `height` pixels.
    pub fn with_size(self, width: u32, height: u32) -> View {
        View { width, height, ..self }
    }

    /// Number of pixels, hence of primary rays: `width * height`.
    pub fn pixel_count(&self) -> usize {
        self.width as usize * self.height as usize
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::workload::SCENE_NAMES;

    fn small_mesh() -> TriangleMesh {
        TriangleMesh::new(vec![[0.0, 0.0, 0.0], [1.0, 2.0, 3.0]], vec![[0, 1, 1]])
    }

    #[test]
    fn every_standard_scene_has_a_view_and_others_do_not() {
        let mesh = small_mesh();
        for name in SCENE_NAMES {
            let view = View::standard(name, &mesh).unwrap();
            assert_eq!((view.width, view.height), (DEFAULT_WIDTH, DEFAULT_HEIGHT));
            assert_eq!(view.fov_y_degrees, DEFAULT_FOV_Y_DEGREES);
            assert_eq!(view.up, Vec3::Y);
        }
        assert_eq!(View::standard("teapot", &mesh), None);
        assert_eq!(View::for_scene("teapot", &mesh), View::fallback(&mesh));
    }

    #[test]
    fn fixed_views_match_the_readme() {
        let view = View::standard("sponza", &TriangleMesh::default()).unwrap();
        assert_eq!(view.eye, Vec3::new(-14.0, 3.0, 0.0));
        assert_eq!(view.look_at, Vec3::new(10.0, 5.0, 0.0));
        assert_eq!(view.light, Vec3::new(0.0, 12.0, 0.0));
    }

    #[test]
    fn bounds_views_look_at_the_centre_from_outside_with_the_light_above() {
        let (min, max) = (Vec3::new(-1.0, 0.0, -2.0), Vec3::new(3.0, 4.0, 2.0));
        let view = View::from_bounds(min, max);
        let centre = Vec3::new(1.0, 2.0, 0.0);
        let diagonal = (max - min).length();
        assert_eq!(view.look_at, centre);
        assert!((view.eye - (centre + Vec3::new(0.2, 0.15, 0.55) * diagonal)).length() < 1e-5);
        assert!(view.light.y > max.y);
        assert_eq!((view.light.x, view.light.z), (centre.x, centre.z));
    }

    #[test]
    fn degenerate_bounds_still_give_a_camera() {
        let view = View::fallback(&TriangleMesh::default());
        assert!(view.eye.is_finite() && view.eye != view.look_at);
        let point = View::from_bounds(Vec3::ONE, Vec3::ONE);
        assert!(point.eye != point.look_at);
    }

    #[test]
    fn with_size_changes_only_the_size() {
        let view = View::fallback(&small_mesh()).with_size(4, 3);
        assert_eq!(view.pixel_count(), 12);
        assert_eq!(view.eye, View::fallback(&small_mesh()).eye);
    }
}
