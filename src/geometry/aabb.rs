//! Axis-aligned bounding boxes.

use glam::Vec3;

/// An axis-aligned box `[min, max]`. The empty box has `min = +inf`, `max = -inf`, so that
/// growing it by any point gives that point's box (and matches what Embree reports for an
/// empty scene).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Aabb {
    /// Lower corner.
    pub min: Vec3,
    /// Upper corner.
    pub max: Vec3,
}

impl Default for Aabb {
    fn default() -> Self {
        Self::EMPTY
    }
}

impl Aabb {
    /// The box that contains nothing.
    pub const EMPTY: Aabb = Aabb { min: Vec3::INFINITY, max: Vec3::NEG_INFINITY };

    /// The box with the given corners.
    pub fn new(min: Vec3, max: Vec3) -> Self {
        Aabb { min, max }
    }

    /// The smallest box holding all `points`.
    pub fn from_points(points: &[Vec3]) -> Self {
        points.iter().fold(Self::EMPTY, |b, &p| b.grow(p))
    }

    /// This box grown to hold `p`.
    pub fn grow(self, p: Vec3) -> Self {
        Aabb { min: self.min.min(p), max: self.max.max(p) }
    }

    /// The smallest box holding both.
    pub fn union(self, other: Aabb) -> Self {
        Aabb { min: self.min.min(other.min), max: self.max.max(other.max) }
    }

    /// The overlap of both boxes (empty on some axis when they do not overlap).
    pub fn intersection(self, other: Aabb) -> Self {
        Aabb { min: self.min.max(other.min), max: self.max.min(other.max) }
    }

    /// True when the box holds no point.
    pub fn is_empty(&self) -> bool {
        self.min.cmpgt(self.max).any()
    }

    /// `max - min`.
    pub fn extent(&self) -> Vec3 {
        self.max - self.min
    }

    /// The centre point.
    pub fn centre(&self) -> Vec3 {
        (self.min + self.max) * 0.5
    }

    /// Surface area; 0 for an empty or degenerate box.
    pub fn surface_area(&self) -> f32 {
        if self.is_empty() {
            return 0.0;
        }
        let e = self.extent();
        2.0 * (e.x * e.y + e.y * e.z + e.z * e.x)
    }

    /// The two halves of the box on either side of the plane `axis = position` (a kd-tree
    /// node's child cells).
    pub fn split_at(&self, axis: usize, position: f32) -> (Aabb, Aabb) {
        let (mut below, mut above) = (*self, *self);
        below.max[axis] = position;
        above.min[axis] = position;
        (below, above)
    }

    /// Surface area in double precision: finite for any finite box, where the f32 area of a box
    /// with sides near `f32::MAX` would overflow (so the builder's area ratios stay meaningful
    /// for scenes with huge coordinates). 0 for an empty box.
    pub fn surface_area_f64(&self) -> f64 {
        if self.is_empty() {
            return 0.0;
        }
        let e = self.max.as_dvec3() - self.min.as_dvec3();
        2.0 * (e.x * e.y + e.y * e.z + e.z * e.x)
    }

    /// The axis (0, 1 or 2) along which the box is longest.
    pub fn longest_axis(&self) -> usize {
        let e = self.extent();
        if e.x >= e.y && e.x >= e.z {
            0
        } else if e.y >= e.z {
            1
        } else {
            2
        }
    }

    /// Clips the parameter interval `[tmin, tmax]` of a ray to this box (slab test).
    ///
    /// `inv_dir` is `1 / direction` per component (infinite for zero components). Where a
    /// slab bound coincides with the origin on an axis of zero direction the product is NaN;
    /// that slab then does not clip (the other bound is infinite and the ray runs in the face),
    /// so a ray lying in a face of the box counts as inside it. Returns `None` when the
    /// interval is empty.
    #[inline]
    pub fn clip(&self, origin: Vec3, inv_dir: Vec3, tmin: f32, tmax: f32) -> Option<(f32, f32)> {
        let (near, far) = self.slabs(origin, inv_dir);
        let lo = tmin.max(near);
        let hi = tmax.min(far);
        (lo <= hi).then_some((lo, hi))
    }

    /// The ray parameters where the ray enters the last slab and leaves the first, as
    /// [`Self::clip`] takes them (a slab the ray runs in a face of does not clip), before they
    /// are intersected with the ray's interval.
    #[inline(always)]
    pub fn slabs(&self, origin: Vec3, inv_dir: Vec3) -> (f32, f32) {
        let t0 = (self.min - origin) * inv_dir;
        let t1 = (self.max - origin) * inv_dir;
        // Selects rather than branches: this runs once per ray.
        let in_face = t0.is_nan_mask() | t1.is_nan_mask();
        let near = Vec3::select(in_face, Vec3::NEG_INFINITY, t0.min(t1));
        let far = Vec3::select(in_face, Vec3::INFINITY, t0.max(t1));
        (near.max_element(), far.min_element())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn empty_box_grows_to_a_point() {
        let b = Aabb::EMPTY.grow(Vec3::new(1.0, 2.0, 3.0));
        assert_eq!(b.min, b.max);
        assert!(!b.is_empty());
        assert!(Aabb::EMPTY.is_empty());
        assert_eq!(Aabb::EMPTY.surface_area(), 0.0);
    }

    #[test]
    fn clip_handles_axis_parallel_rays() {
        let b = Aabb::new(Vec3::ZERO, Vec3::ONE);
        let dir = Vec3::new(1.0, 0.0, 0.0);
        let inv = dir.recip();
        // Inside the slab on y and z.
        let hit = b.clip(Vec3::new(-1.0, 0.5, 0.5), inv, 0.0, f32::INFINITY);
        assert_eq!(hit, Some((1.0, 2.0)));
        // Outside on y: parallel and never enters.
        assert!(b.clip(Vec3::new(-1.0, 2.0, 0.5), inv, 0.0, f32::INFINITY).is_none());
        // Exactly on the y = 0 face: counts as inside.
        assert!(b.clip(Vec3::new(-1.0, 0.0, 0.5), inv, 0.0, f32::INFINITY).is_some());
    }
}
