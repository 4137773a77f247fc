//! "Perfect splits": the bounds of the part of a triangle inside a cell (the reference paper,
//! section 3.3, intersection-based candidates).
//!
//! The triangle is clipped to the cell by Sutherland-Hodgman against the six planes, in double
//! precision. Coordinates that are exact (a vertex's own, or a clipping plane's) are kept;
//! the others are rounded outward to f32 and then stepped out by one more f32 ulp, which covers
//! the double-precision error many times over, so the box always contains the true one. The
//! clip runs against the cell grown by a tiny margin, so a rounding error can never drop a
//! triangle that touches the cell; the box is then cut back to the cell.

use crate::geometry::Aabb;
use glam::{DVec3, Vec3};

/// Relative margin the cell is grown by before clipping (far above the f64 rounding error of
/// one clip, far below one f32 ulp).
const CLIP_MARGIN_RELATIVE: f64 = 1e-10;
/// A triangle clipped by six planes has at most 3 + 6 vertices.
const MAX_VERTICES: usize = 9;

/// A polygon vertex and which of its coordinates are exact.
#[derive(Clone, Copy, Debug)]
struct Vertex {
    p: DVec3,
    exact: [bool; 3],
}

/// A convex polygon of at most [`MAX_VERTICES`] vertices.
#[derive(Clone, Copy)]
struct Polygon {
    vertices: [Vertex; MAX_VERTICES],
    len: usize,
}

impl Polygon {
    fn push(&mut self, v: Vertex) {
        // A convex polygon clipped by a half-space gains at most one vertex.
        debug_assert!(self.len < MAX_VERTICES);
        self.vertices[self.len] = v;
        self.len += 1;
    }

    /// True when a vertex lies beyond the plane, on the side `sign * (p[axis] - bound) > 0`.
    fn crosses(&self, axis: usize, bound: f64, sign: f64) -> bool {
        self.vertices[..self.len].iter().any(|v| sign * (v.p[axis] - bound) > 0.0)
    }

    /// Writes to `out` the part on the side `sign * (p[axis] - bound) <= 0`.
    fn clip_into(&self, axis: usize, bound: f64, sign: f64, out: &mut Polygon) {
        out.len = 0;
        for i in 0..self.len {
            let a = self.vertices[i];
            let b = self.vertices[(i + 1) % self.len];
            let (da, db) = (sign * (a.p[axis] - bound), sign * (b.p[axis] - bound));
            if da <= 0.0 {
                out.push(a);
            }
            if (da < 0.0 && db > 0.0) || (da > 0.0 && db < 0.0) {
                let t = da / (da - db);
                let mut p = a.p + (b.p - a.p) * t;
                p[axis] = bound;
                let mut exact: [bool; 3] = std::array::from_fn(|k| a.p[k] == b.p[k] && a.exact[k] && b.exact[k]);
                exact[axis] = false; // the grown cell's planes are not f32 values
                out.push(Vertex { p, exact });
            }
        }
    }
}

/// Rounds `x` down to an f32 that is certainly at or below the true value it approximates.
fn round_down(x: f64, exact: bool) -> f32 {
    let r = x as f32;
    if exact { r } else { (if r as f64 > x { r.next_down() } else { r }).next_down() }
}

/// Rounds `x` up to an f32 that is certainly at or above the true value it approximates.
fn round_up(x: f64, exact: bool) -> f32 {
    let r = x as f32;
    if exact { r } else { (if (r as f64) < x { r.next_up() } else { r }).next_up() }
}

/// Bounds of the part of `triangle` inside `cell` (closed), rounded outward and cut to the
/// cell; `None` when the triangle certainly does not meet the cell.
pub fn clipped_bounds(triangle: &[Vec3; 3], cell: &Aabb) -> Option<Aabb> {
    let start = Vertex { p: DVec3::ZERO, exact: [true; 3] };
    let empty = Polygon { vertices: [start; MAX_VERTICES], len: 0 };
    // Clipped back and forth between two polygons, so that no clip copies a whole one.
    let mut polygons = [empty, empty];
    let mut current = 0;
    for v in triangle {
        polygons[0].push(Vertex { p: v.as_dvec3(), exact: [true; 3] });
    }
    let (min, max) = (cell.min.as_dvec3(), cell.max.as_dvec3());
    let margin = CLIP_MARGIN_RELATIVE * (max - min).max_element().max(min.abs().max(max.abs()).max_element());
    for axis in 0..3 {
        for (bound, sign) in [(min[axis] - margin, -1.0), (max[axis] + margin, 1.0)] {
            // A plane no vertex lies beyond would keep the polygon as it is: most planes, as
            // most of a triangle's cells hold it whole on most sides.
            if polygons[current].crosses(axis, bound, sign) {
                let [a, b] = &mut polygons;
                let (from, to) = if current == 0 { (&*a, b) } else { (&*b, a) };
                from.clip_into(axis, bound, sign, to);
                current = 1 - current;
            }
        }
        if polygons[current].len == 0 {
            return None;
        }
    }
    let polygon = &polygons[current];
    let mut bounds = Aabb::EMPTY;
    for v in &polygon.vertices[..polygon.len] {
        for axis in 0..3 {
            bounds.min[axis] = bounds.min[axis].min(round_down(v.p[axis], v.exact[axis]));
            bounds.max[axis] = bounds.max[axis].max(round_up(v.p[axis], v.exact[axis]));
        }
    }
    let bounds = bounds.intersection(*cell);
    (!bounds.is_empty()).then_some(bounds)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_triangle_inside_keeps_its_exact_bounds() {
        let tri = [Vec3::new(0.1, 0.2, 0.3), Vec3::new(0.9, 0.2, 0.3), Vec3::new(0.1, 0.7, 0.3)];
        let cell = Aabb::new(Vec3::ZERO, Vec3::ONE);
        assert_eq!(clipped_bounds(&tri, &cell), Some(Aabb::from_points(&tri)));
    }

    #[test]
    fn a_diagonal_triangle_clipped_to_a_corner_is_tighter_than_its_box() {
        // The triangle x + y <= 2 over the plane z = 0.5 leaves the corner cell [1.5, 2]^2 empty.
        let tri = [Vec3::new(0.0, 0.0, 0.5), Vec3::new(2.0, 0.0, 0.5), Vec3::new(0.0, 2.0, 0.5)];
        let corner = Aabb::new(Vec3::new(1.5, 1.5, 0.0), Vec3::new(2.0, 2.0, 1.0));
        assert_eq!(clipped_bounds(&tri, &corner), None);
        let cell = Aabb::new(Vec3::new(1.0, 0.0, 0.0), Vec3::new(2.0, 2.0, 1.0));
        let b = clipped_bounds(&tri, &cell).unwrap();
        assert!(b.max.y >= 1.0 && b.max.y < 1.0 + 1e-6, "{b:?}");
        assert_eq!((b.min.z, b.max.z), (0.5, 0.5), "an axis-flat triangle stays flat");
    }

    #[test]
    fn clipped_bounds_always_contain_sampled_points_of_the_clipped_triangle() {
        let mut state = 7u64;
        let mut next = move || {
            state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
            ((state >> 40) as f32 / (1u64 << 24) as f32) * 3.0 - 1.0
        };
        let cell = Aabb::new(Vec3::splat(-0.3), Vec3::new(0.7, 0.4, 0.9));
        for _ in 0..500 {
            let tri = [
                Vec3::new(next(), next(), next()),
                Vec3::new(next(), next(), next()),
                Vec3::new(next(), next(), next()),
            ];
            let b = clipped_bounds(&tri, &cell);
            for i in 0..=20 {
                for j in 0..=(20 - i) {
                    let (u, v) = (i as f64 / 20.0, j as f64 / 20.0);
                    let [a, e, f] = tri.map(|p| p.as_dvec3());
                    let p = a + (e - a) * u + (f - a) * v;
                    let inside = (0..3).all(|k| p[k] >= cell.min[k] as f64 && p[k] <= cell.max[k] as f64);
                    if inside {
                        let b = b.expect("a triangle with a point in the cell is kept");
                        assert!((0..3).all(|k| p[k] >= b.min[k] as f64 && p[k] <= b.max[k] as f64), "{p:?} {b:?}");
                    }
                }
            }
        }
    }
}
