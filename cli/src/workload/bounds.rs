//! The axis-aligned bounding box of a mesh, as the views and random rays need it.

use glam::Vec3;

use kdrt::TriangleMesh;

/// The smallest axis-aligned box `(min, max)` holding every position of `mesh`, or `None` when
/// the mesh has no positions.
///
/// All positions count, referenced by a triangle or not (the OBJ loader keeps only referenced
/// ones). NaN coordinates are ignored (`f32::min`/`max` semantics).
pub fn mesh_bounds(mesh: &TriangleMesh) -> Option<(Vec3, Vec3)> {
    let mut positions = mesh.positions.iter().map(|&p| Vec3::from(p));
    let first = positions.next()?;
    Some(positions.fold((first, first), |(min, max), p| (min.min(p), max.max(p))))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_hold_every_position() {
        let mesh = TriangleMesh::new(vec![[1.0, -2.0, 3.0], [-1.0, 5.0, 0.0], [0.0, 0.0, 7.0]], vec![[0, 1, 2]]);
        let (min, max) = mesh_bounds(&mesh).unwrap();
        assert_eq!(min, Vec3::new(-1.0, -2.0, 0.0));
        assert_eq!(max, Vec3::new(1.0, 5.0, 7.0));
    }

    #[test]
    fn empty_mesh_has_no_bounds() {
        assert_eq!(mesh_bounds(&TriangleMesh::default()), None);
    }
}
