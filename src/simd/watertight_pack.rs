//! Leaf triangles of a robust scene packed at commit into groups of `W` lanes for the 1:W
//! watertight test (`watertight.rs`).
//!
//! The watertight test needs the exact vertices, the same values in every triangle sharing
//! them (`p0 + e1` is not always `p1` in `f32`), so a group holds the three vertices of each
//! lane, copied from the robust scene's `robust_vertices`, where [`super::Group`] holds `p0`
//! and two edges. The normal a hit reports is still the default leaf data's
//! ([`crate::geometry::PreparedTriangle::normal`], as the scalar robust path reports it), then
//! the mask and the IDs. Padding lanes have mask 0, so the test never looks at them.

use super::kernel::LaneHit;
use super::pack::{LaneGroup, Packed, lane_hit};
use crate::geometry::Hit;
use crate::scene::LeafTriangle;
use glam::Vec3;
use std::ops::Range;

/// `W` triangles for the watertight test in structure-of-arrays layout. Aligned to a cache
/// line; 60 W bytes, as [`super::Group`].
#[repr(C, align(64))]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WatertightGroup<const W: usize> {
    /// The exact vertices: `p[vertex][axis][lane]`.
    pub p: [[[f32; W]; 3]; 3],
    /// The normal a hit reports, `cross(p1 - p0, p2 - p0)` of the default leaf data.
    pub ng: [[f32; W]; 3],
    /// Geometry masks; 0 in padding lanes.
    pub mask: [u32; W],
    /// Geometry IDs.
    pub geom_id: [u32; W],
    /// Primitive IDs.
    pub prim_id: [u32; W],
}

impl<const W: usize> WatertightGroup<W> {
    /// A group of padding lanes only.
    pub const EMPTY: WatertightGroup<W> = WatertightGroup {
        p: [[[0.0; W]; 3]; 3],
        ng: [[0.0; W]; 3],
        mask: [0; W],
        geom_id: [u32::MAX; W],
        prim_id: [u32::MAX; W],
    };

    /// Packs up to `W` triangles with their exact `vertices`; the lanes after them are padding.
    pub fn pack(triangles: &[LeafTriangle], vertices: &[[Vec3; 3]]) -> WatertightGroup<W> {
        assert!(triangles.len() <= W && triangles.len() == vertices.len(), "at most {W} triangles, each with vertices");
        let mut group = WatertightGroup::EMPTY;
        for (lane, (tri, corners)) in triangles.iter().zip(vertices).enumerate() {
            let ng = tri.triangle.normal();
            for axis in 0..3 {
                for (vertex, p) in corners.iter().enumerate() {
                    group.p[vertex][axis][lane] = p[axis];
                }
                group.ng[axis][lane] = ng[axis];
            }
            group.mask[lane] = tri.mask;
            group.geom_id[lane] = tri.geom_id;
            group.prim_id[lane] = tri.prim_id;
        }
        group
    }

    /// The exact vertices of `lane`.
    #[inline(always)]
    pub fn vertices(&self, lane: usize) -> [Vec3; 3] {
        self.p.map(|v| Vec3::new(v[0][lane], v[1][lane], v[2][lane]))
    }
}

impl<const W: usize> LaneGroup for WatertightGroup<W> {
    const WIDTH: usize = W;
    /// The leaf triangles and their exact vertices.
    type Source<'a> = (&'a [LeafTriangle], &'a [[Vec3; 3]]);

    #[inline]
    fn pack((triangles, vertices): Self::Source<'_>, refs: Range<usize>) -> WatertightGroup<W> {
        assert_eq!(triangles.len(), vertices.len(), "every reference has its vertices");
        WatertightGroup::pack(&triangles[refs.clone()], &vertices[refs])
    }

    #[inline(always)]
    fn hit(&self, h: LaneHit) -> Hit {
        lane_hit(h, &self.ng, &self.geom_id, &self.prim_id)
    }
}

/// The watertight groups of `W` lanes of one robust tree, packed from the leaf triangles and
/// their exact vertices (both in the tree's order).
pub type PackedWatertight<const W: usize> = Packed<WatertightGroup<W>>;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::PreparedTriangle;

    #[test]
    fn packs_exact_vertices_and_pads_with_masked_lanes() {
        let corners: Vec<[Vec3; 3]> = (0..3)
            .map(|i| [Vec3::new(i as f32, 0.1, 0.3), Vec3::new(0.7, i as f32, 0.2), Vec3::Z * i as f32])
            .collect();
        let tris: Vec<LeafTriangle> = corners
            .iter()
            .enumerate()
            .map(|(i, &[a, b, c])| LeafTriangle {
                triangle: PreparedTriangle::new(a, b, c),
                geom_id: 7,
                prim_id: i as u32,
                mask: 1 << i,
            })
            .collect();
        let group = WatertightGroup::<4>::pack(&tris, &corners);
        for (lane, tri) in tris.iter().enumerate() {
            assert_eq!(group.vertices(lane), corners[lane]);
            assert_eq!(group.ng[1][lane], tri.triangle.normal().y);
            assert_eq!((group.mask[lane], group.prim_id[lane]), (tri.mask, tri.prim_id));
        }
        assert_eq!(group.mask[3], 0);
        assert_eq!(std::mem::size_of::<WatertightGroup<16>>(), 60 * 16);
        assert_eq!(std::mem::align_of::<WatertightGroup<8>>(), 64);
    }
}
