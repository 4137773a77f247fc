//! The triangles of a commit, read in place through the meshes' index buffers.
//!
//! A commit builds over the valid triangles of its enabled geometries (indices in range, every
//! coordinate finite), in geometry order. Copying them out, 36 bytes of vertices and 12 of IDs
//! a triangle, would write fresh memory, which costs a page fault per 4 KiB page (41 MB for the
//! dragon); what is kept instead is where each geometry's triangles start and, when some
//! triangle was left out, each valid triangle's primitive ID (4 bytes; without one left out,
//! triangle `i` of a geometry is its primitive `i` and no IDs are written), and the builder and
//! the packing read the vertices through the mesh's indices. The commit's memory is measured in
//! `docs/builders.md` ("The LOW commit").

use super::{SceneGeometry, Shape};
use crate::TriangleMesh;
use crate::geometry::LeafTriangle;
use crate::geometry::Triangle;
use crate::kdtree::{Parallelism, Triangles};
use crate::robust::range;
use glam::Vec3;
use rayon::prelude::*;

/// The bits of an `f32` but its sign: for finite values, ordered as their magnitudes.
const MAGNITUDE_BITS: u32 = 0x7fff_ffff;

/// One geometry's share of the commit's triangles.
#[derive(Clone, Copy, Debug)]
struct Part<'a> {
    /// Index (in the commit's order) of the geometry's first valid triangle.
    first: usize,
    geom_id: u32,
    mask: u32,
    positions: &'a [[f32; 3]],
    indices: &'a [[u32; 3]],
}

impl Part<'_> {
    /// The vertices of primitive `prim` (in range: `gather` kept only triangles whose indices
    /// are).
    #[inline(always)]
    fn vertices(&self, prim: u32) -> [Vec3; 3] {
        self.indices[prim as usize].map(|v| Vec3::from(self.positions[v as usize]))
    }
}

/// The valid triangles of one commit, numbered `0..len()` geometry after geometry.
#[derive(Clone, Debug, Default)]
pub struct CommitTriangles<'a> {
    parts: Vec<Part<'a>>,
    /// Number of triangles.
    len: usize,
    /// True once `prims` lists the primitive IDs: from the first triangle left out on (or the
    /// first outlier taken out). Until then triangle `i` is primitive `i - first` of its part.
    listed: bool,
    /// The primitive ID (index in its mesh) of each triangle, when `listed`.
    prims: Vec<u32>,
    /// The triangles beyond the default test's range (a coordinate beyond
    /// [`range::MAX_COORDINATE`]), by number.
    outliers: Vec<usize>,
}

/// For the triangle of `indices` into `positions`, whether it is an outlier (a coordinate
/// beyond [`range::MAX_COORDINATE`]), or `None` when an index is out of range or a vertex is
/// not finite.
///
/// Both tests read the largest magnitude of the nine coordinates, taken once on the bits (an
/// infinity or NaN has the largest): one pass over the coordinates instead of a finiteness test
/// per vertex followed by a range test, on a loop every triangle of every commit runs.
#[inline(always)]
fn valid_triangle(positions: &[[f32; 3]], indices: [u32; 3]) -> Option<bool> {
    let [a, b, c] =
        [positions.get(indices[0] as usize)?, positions.get(indices[1] as usize)?, positions.get(indices[2] as usize)?];
    let largest = [a, b, c].iter().flat_map(|p| p.iter()).fold(0, |m, x| m.max(x.to_bits() & MAGNITUDE_BITS));
    if largest >= f32::INFINITY.to_bits() {
        return None;
    }
    Some(f32::from_bits(largest) > range::MAX_COORDINATE)
}

/// True when every triangle of `mesh` is valid and none is an outlier (see [`valid_triangle`]),
/// checked in parallel.
fn all_plain(mesh: &TriangleMesh) -> bool {
    let positions = mesh.positions.as_slice();
    mesh.indices.par_iter().all(|&triangle| valid_triangle(positions, triangle) == Some(false))
}

impl<'a> CommitTriangles<'a> {
    /// The valid triangles of the triangle meshes among the `(geomID, geometry)` pairs. With
    /// [`Parallelism::Pool`] the meshes are first checked in parallel: when every triangle is
    /// valid and in the default test's range (the common case) nothing more is to be found
    /// and the triangles are numbered without a second pass; else the serial pass lists them.
    pub fn gather(geometries: impl Iterator<Item = (u32, &'a SceneGeometry)>, parallelism: Parallelism) -> Self {
        let meshes: Vec<(u32, u32, &TriangleMesh)> = geometries
            .filter_map(|(id, g)| match &g.shape {
                Shape::Triangles(mesh) => Some((id, g.mask, mesh.as_ref())),
                Shape::Instance(_) | Shape::User(_) => None,
            })
            .collect();
        let plain = parallelism == Parallelism::Pool && meshes.iter().all(|(_, _, mesh)| all_plain(mesh));
        let mut gathered = CommitTriangles { parts: Vec::with_capacity(meshes.len()), ..Self::default() };
        for (geom_id, mask, mesh) in meshes {
            let (positions, indices) = (mesh.positions.as_slice(), mesh.indices.as_slice());
            gathered.parts.push(Part { first: gathered.len, geom_id, mask, positions, indices });
            if plain {
                gathered.len += indices.len();
                continue;
            }
            for (prim, &triangle) in indices.iter().enumerate() {
                match valid_triangle(positions, triangle) {
                    Some(outlier) => {
                        if outlier {
                            gathered.outliers.push(gathered.len);
                        }
                        if gathered.listed {
                            gathered.prims.push(prim as u32);
                        }
                        gathered.len += 1;
                    }
                    None if !gathered.listed => gathered.list(),
                    None => {}
                }
            }
        }
        gathered
    }

    /// Lists the primitive IDs of the triangles so far (each part's run from 0) and from now
    /// on. Sized once, for every triangle of the scene: grown by doubling, the IDs would be
    /// copied about twice over.
    fn list(&mut self) {
        let all: usize = self.parts.iter().map(|p| p.indices.len()).sum();
        self.prims.reserve_exact(all);
        let ends = self.parts.iter().skip(1).map(|p| p.first).chain([self.len]);
        for (part, end) in self.parts.iter().zip(ends) {
            self.prims.extend(0..(end - part.first) as u32);
        }
        self.listed = true;
    }

    /// The primitive ID of triangle `i`, in `part` (its geometry).
    #[inline(always)]
    fn prim(&self, part: &Part<'a>, i: usize) -> u32 {
        if self.listed { self.prims[i] } else { (i - part.first) as u32 }
    }

    /// Number of triangles.
    pub fn len(&self) -> usize {
        self.len
    }

    /// True when there are none.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Number of triangles beyond the default test's range.
    pub fn outlier_count(&self) -> usize {
        self.outliers.len()
    }

    /// Takes the triangles beyond the default test's range out (the others keep their order
    /// and are numbered anew) and returns them as leaf triangles.
    pub fn take_outliers(&mut self) -> Vec<LeafTriangle> {
        let outliers = std::mem::take(&mut self.outliers);
        let taken: Vec<LeafTriangle> = outliers.iter().map(|&i| self.triangle(i)).collect();
        if taken.is_empty() {
            return taken;
        }
        if !self.listed {
            self.list();
        }
        let (mut next, mut kept) = (0, 0);
        let mut part = 0;
        for i in 0..self.len {
            // Each geometry's first triangle moves down by the outliers before it.
            while part < self.parts.len() && self.parts[part].first == i {
                self.parts[part].first = kept;
                part += 1;
            }
            if outliers.get(next) == Some(&i) {
                next += 1;
            } else {
                self.prims[kept] = self.prims[i];
                kept += 1;
            }
        }
        for p in &mut self.parts[part..] {
            p.first = kept;
        }
        self.prims.truncate(kept);
        self.len = kept;
        taken
    }

    /// The geometry of triangle `i`.
    #[inline(always)]
    fn part(&self, i: usize) -> &Part<'a> {
        match self.parts.as_slice() {
            [only] => only,
            parts => &parts[parts.partition_point(|p| p.first <= i) - 1],
        }
    }

    /// The vertices of triangle `i`.
    #[inline(always)]
    pub fn vertices(&self, i: usize) -> [Vec3; 3] {
        let part = self.part(i);
        part.vertices(self.prim(part, i))
    }

    /// Triangle `i` as a leaf triangle.
    #[inline(always)]
    pub fn triangle(&self, i: usize) -> LeafTriangle {
        // The part and the primitive found once for both the vertices and the IDs.
        let part = self.part(i);
        let prim_id = self.prim(part, i);
        let [p0, p1, p2] = part.vertices(prim_id);
        LeafTriangle { triangle: Triangle::new(p0, p1, p2), geom_id: part.geom_id, prim_id, mask: part.mask }
    }
}

impl Triangles for CommitTriangles<'_> {
    fn count(&self) -> usize {
        self.len()
    }

    #[inline(always)]
    fn vertices(&self, i: usize) -> [Vec3; 3] {
        CommitTriangles::vertices(self, i)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::TriangleMesh;

    fn geometry(positions: Vec<[f32; 3]>, indices: Vec<[u32; 3]>) -> SceneGeometry {
        SceneGeometry::new(TriangleMesh::new(positions, indices))
    }

    /// The `(geomID, primID, mask)` of triangle `i` of `t`, as its leaf triangle reports them.
    fn ids(t: &CommitTriangles<'_>, i: usize) -> (u32, u32, u32) {
        let leaf = t.triangle(i);
        (leaf.geom_id, leaf.prim_id, leaf.mask)
    }

    #[test]
    fn the_parallel_check_gathers_what_the_serial_pass_gathers() {
        let plain = geometry(vec![[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]], vec![[0, 1, 2], [2, 1, 0]]);
        let invalid = geometry(vec![[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]], vec![[0, 1, 2], [0, 9, 2], [2, 1, 0]]);
        let outlier = geometry(vec![[0.0; 3], [1e30, 0.0, 0.0], [0.0, 1.0, 0.0]], vec![[0, 1, 2], [0, 2, 0]]);
        for (name, second) in [("plain", &plain), ("invalid", &invalid), ("outlier", &outlier)] {
            let [serial, pool] = [Parallelism::Serial, Parallelism::Pool]
                .map(|p| CommitTriangles::gather([(3, &plain), (7, second)].into_iter(), p));
            assert_eq!((serial.len(), serial.outlier_count()), (pool.len(), pool.outlier_count()), "{name}");
            for i in 0..serial.len() {
                assert_eq!(ids(&serial, i), ids(&pool, i), "{name} {i}");
                assert_eq!(serial.vertices(i), pool.vertices(i), "{name} {i}");
            }
        }
    }

    #[test]
    fn keeps_valid_triangles_in_order_across_geometries() {
        let a = geometry(
            vec![[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [f32::NAN; 3]],
            vec![[0, 1, 2], [0, 1, 3], [0, 9, 2], [2, 1, 0]],
        );
        let b = geometry(vec![[5.0; 3], [6.0, 5.0, 5.0], [5.0, 6.0, 5.0]], vec![[0, 1, 2]]);
        let t = CommitTriangles::gather([(3, &a), (7, &b)].into_iter(), Parallelism::Serial);
        assert_eq!(t.len(), 3);
        assert_eq!((ids(&t, 0), ids(&t, 1), ids(&t, 2)), ((3, 0, u32::MAX), (3, 3, u32::MAX), (7, 0, u32::MAX)));
        assert_eq!(t.vertices(1), [Vec3::new(0.0, 1.0, 0.0), Vec3::X, Vec3::ZERO]);
        assert_eq!(t.vertices(2)[1], Vec3::new(6.0, 5.0, 5.0));
    }

    #[test]
    fn without_a_triangle_left_out_the_ids_are_not_listed_and_come_out_the_same() {
        let a = geometry(vec![[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]], vec![[0, 1, 2], [2, 1, 0]]);
        let b = geometry(vec![[5.0; 3], [6.0, 5.0, 5.0], [5.0, 6.0, 5.0]], vec![[0, 1, 2], [1, 2, 0], [2, 0, 1]]);
        let empty = geometry(vec![], vec![]);
        let t = CommitTriangles::gather([(3, &a), (4, &empty), (7, &b)].into_iter(), Parallelism::Serial);
        assert!(!t.listed && t.prims.is_empty());
        assert_eq!(t.len(), 5);
        let all: Vec<(u32, u32, u32)> = (0..5).map(|i| ids(&t, i)).collect();
        assert_eq!(all.iter().map(|&(g, p, _)| (g, p)).collect::<Vec<_>>(), [(3, 0), (3, 1), (7, 0), (7, 1), (7, 2)]);
        assert_eq!(t.vertices(1), [Vec3::new(0.0, 1.0, 0.0), Vec3::X, Vec3::ZERO]);
        assert_eq!(t.vertices(3)[0], Vec3::new(6.0, 5.0, 5.0));
        // A triangle left out in the last geometry lists the IDs of all before it.
        let c = geometry(vec![[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]], vec![[0, 1, 2], [0, 1, 9], [1, 2, 0]]);
        let t = CommitTriangles::gather([(3, &a), (4, &empty), (7, &c)].into_iter(), Parallelism::Serial);
        assert!(t.listed);
        assert_eq!((0..4).map(|i| ids(&t, i).1).collect::<Vec<_>>(), [0, 1, 0, 2]);
        assert_eq!(ids(&t, 3).0, 7);
    }

    #[test]
    fn outliers_are_the_triangles_beyond_the_default_tests_range() {
        let outlier = |t: [[f32; 3]; 3]| valid_triangle(&t, [0, 1, 2]);
        let far = [[1e4; 3], [1e4 + 1.0, 1e4, 1e4], [1e4, 1e4 + 1.0, 1e4]];
        assert_eq!(outlier(far), Some(false), "far from the origin is a matter of precision, not of range");
        assert_eq!(outlier([[0.0; 3], [1.0, 0.0, 0.0], [0.0, -1e38, 0.0]]), Some(true));
        assert_eq!(outlier([[0.0; 3], [1.0, 0.0, 0.0], [2f32.powi(43); 3]]), Some(true));
        assert_eq!(outlier([[0.0; 3], [1.0, 0.0, 0.0], [-range::MAX_COORDINATE, 0.0, 0.0]]), Some(false));
        assert_eq!(outlier([[0.0; 3], [1.0, 0.0, 0.0], [0.0, f32::INFINITY, 0.0]]), None);
        assert_eq!(valid_triangle(&[[0.0; 3]; 2], [0, 1, 2]), None, "an index out of range");
    }

    #[test]
    fn huge_triangles_move_out_and_the_rest_keep_their_order() {
        let small = |x: f32| [[x, 0.0, 0.0], [x + 1.0, 0.0, 0.0], [x, 1.0, 0.0]];
        let huge = [[0.0; 3], [1e38, 0.0, 0.0], [0.0, 1e38, 0.0]];
        let mesh = |tris: &[[[f32; 3]; 3]]| {
            let positions = tris.iter().flatten().copied().collect();
            let indices = (0..tris.len() as u32).map(|i| [3 * i, 3 * i + 1, 3 * i + 2]).collect();
            geometry(positions, indices)
        };
        let (a, b) = (mesh(&[small(0.0), huge, small(2.0), huge]), mesh(&[huge, small(4.0)]));
        let mut t = CommitTriangles::gather([(0, &a), (1, &b)].into_iter(), Parallelism::Serial);
        assert_eq!(t.outlier_count(), 3);
        let taken = t.take_outliers();
        assert_eq!(taken.iter().map(|o| (o.geom_id, o.prim_id)).collect::<Vec<_>>(), [(0, 1), (0, 3), (1, 0)]);
        assert_eq!((t.len(), t.outlier_count()), (3, 0));
        assert_eq!([ids(&t, 0), ids(&t, 1), ids(&t, 2)].map(|(g, p, _)| (g, p)), [(0, 0), (0, 2), (1, 1)]);
        assert_eq!(t.vertices(2)[0], Vec3::new(4.0, 0.0, 0.0));
    }
}
