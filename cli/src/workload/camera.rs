//! Primary rays: one per pixel of a pinhole camera, through the pixel centre, and the camera
//! itself for rays through any point of the image.

use glam::Vec3;

use super::view::View;
use kdrt::Ray;

/// Offset of a pixel centre from its top-left corner, in pixels.
const PIXEL_CENTRE: f32 = 0.5;

/// The pinhole camera of a view: the ray through any point of its image.
pub struct Pinhole {
    eye: Vec3,
    /// Pixels across and down.
    width: f32,
    height: f32,
    /// Unit vector from the eye toward the look-at point.
    forward: Vec3,
    /// Image-plane step per unit of normalised x, at unit distance: right * tan(fov/2) * aspect.
    right: Vec3,
    /// Image-plane step per unit of normalised y, at unit distance: up * tan(fov/2).
    up: Vec3,
}

impl Pinhole {
    /// The camera of `view`.
    ///
    /// `tan` comes from libm in `f64` and is rounded to `f32`, so the rays do not depend on the
    /// platform's last-bit differences in `f32` trigonometry.
    pub fn new(view: &View) -> Self {
        let forward = (view.look_at - view.eye).normalize();
        let right = forward.cross(view.up).normalize();
        let up = right.cross(forward);
        let half_height = (f64::from(view.fov_y_degrees).to_radians() * 0.5).tan() as f32;
        let aspect = view.width as f32 / view.height as f32;
        let (width, height) = (view.width as f32, view.height as f32);
        Pinhole { eye: view.eye, width, height, forward, right: right * (half_height * aspect), up: up * half_height }
    }

    /// The ray from the eye (unit direction, over `(0, +inf]`, every mask bit set) through the
    /// image point `(x, y)`, in pixels from the image's top-left corner (`(0.5, 0.5)` is the
    /// first pixel's centre).
    pub fn ray(&self, x: f32, y: f32) -> Ray {
        let ndc_x = 2.0 * x / self.width - 1.0;
        let ndc_y = 1.0 - 2.0 * y / self.height;
        Ray::new(self.eye, (self.forward + self.right * ndc_x + self.up * ndc_y).normalize())
    }
}

/// One ray per pixel of `view`, through the pixel centre, in row-major order from the top-left
/// pixel: ray `y * width + x` is pixel `(x, y)`.
///
/// Rays start at the eye with unit directions over `(0, +inf]`, every mask bit set. The result
/// is empty when the image is. The view must be well formed: `eye != look_at` and `up` not
/// parallel to the view direction (otherwise the directions are NaN).
pub fn primary_rays(view: &View) -> Vec<Ray> {
    let camera = Pinhole::new(view);
    let mut rays = Vec::with_capacity(view.pixel_count());
    for y in 0..view.height {
        for x in 0..view.width {
            rays.push(camera.ray(x as f32 + PIXEL_CENTRE, y as f32 + PIXEL_CENTRE));
        }
    }
    rays
}

#[cfg(test)]
mod tests {
    use super::*;
    use kdrt::TriangleMesh;

    /// Slack for comparing unit vectors after rounding.
    const TOLERANCE: f32 = 1e-5;

    fn small_view() -> View {
        View::standard("cornell_box", &TriangleMesh::default()).unwrap().with_size(8, 6)
    }

    #[test]
    fn one_unit_ray_per_pixel_from_the_eye() {
        let view = small_view();
        let rays = primary_rays(&view);
        assert_eq!(rays.len(), 48);
        for ray in &rays {
            assert_eq!(ray.origin, view.eye);
            assert!((ray.direction.length() - 1.0).abs() < TOLERANCE);
            assert!(ray.is_valid());
        }
    }

    #[test]
    fn rows_run_left_to_right_from_the_top() {
        let view = small_view();
        let rays = primary_rays(&view);
        let forward = (view.look_at - view.eye).normalize();
        let right = forward.cross(view.up).normalize();
        let (first, second, last) = (rays[0].direction, rays[1].direction, rays[47].direction);
        assert!(first.y > 0.0 && first.dot(right) < 0.0, "top-left points up and left");
        assert!(second.dot(right) > first.dot(right), "x grows to the right");
        assert!(last.y < 0.0 && last.dot(right) > 0.0, "bottom-right points down and right");
    }

    #[test]
    fn the_image_spans_the_vertical_field_of_view() {
        // One column of many rows: the extreme rays are half a (small) pixel inside the edges.
        let view = small_view().with_size(1, 1000);
        let rays = primary_rays(&view);
        let forward = (view.look_at - view.eye).normalize();
        let angle = rays[0].direction.angle_between(rays[999].direction).to_degrees();
        assert!((angle - view.fov_y_degrees).abs() < 0.1, "spans {angle} degrees");
        let centre = (rays[499].direction + rays[500].direction).normalize();
        assert!((centre - forward).length() < TOLERANCE);
    }

    #[test]
    fn rays_are_the_same_every_time() {
        assert_eq!(primary_rays(&small_view()), primary_rays(&small_view()));
    }
}
