//! What the builder builds over: [`Primitives`] by number (their bounds, and their bounds in a
//! cell), and [`Triangles`], which are primitives.

use super::clip;
use crate::geometry::Aabb;
use glam::Vec3;

/// Primitives by number, as the builder reads them: their bounds, and their bounds inside a
/// cell for perfect splits. Triangles are primitives through [`Triangles`]; a scene's level of
/// instances builds over the instances' boxes.
pub trait Primitives: Sync {
    /// Number of primitives.
    fn count(&self) -> usize;
    /// The bounds of primitive `i` (`i < count()`), finite.
    fn bounds(&self, i: usize) -> Aabb;
    /// The bounds of the part of primitive `i` inside `cell`, or `None` when it does not meet
    /// `cell`.
    fn clipped(&self, i: usize, cell: &Aabb) -> Option<Aabb>;
}

/// Triangles by number, as the builder reads them.
pub trait Triangles: Sync {
    /// Number of triangles.
    fn count(&self) -> usize;
    /// The three vertices of triangle `i` (`i < count()`), all finite.
    fn vertices(&self, i: usize) -> [Vec3; 3];
}

impl<T: Triangles> Primitives for T {
    #[inline(always)]
    fn count(&self) -> usize {
        Triangles::count(self)
    }

    #[inline(always)]
    fn bounds(&self, i: usize) -> Aabb {
        Aabb::from_points(&self.vertices(i))
    }

    /// The triangle clipped to the cell (see [`clip`]).
    #[inline(always)]
    fn clipped(&self, i: usize, cell: &Aabb) -> Option<Aabb> {
        clip::clipped_bounds(&self.vertices(i), cell)
    }
}

/// Boxes are primitives of their own: an instance's bounds in its scene.
impl Primitives for &[Aabb] {
    fn count(&self) -> usize {
        self.len()
    }

    fn bounds(&self, i: usize) -> Aabb {
        self[i]
    }

    fn clipped(&self, i: usize, cell: &Aabb) -> Option<Aabb> {
        let part = self[i].intersection(*cell);
        (!part.is_empty()).then_some(part)
    }
}

impl Triangles for &[[Vec3; 3]] {
    fn count(&self) -> usize {
        self.len()
    }

    #[inline(always)]
    fn vertices(&self, i: usize) -> [Vec3; 3] {
        self[i]
    }
}
