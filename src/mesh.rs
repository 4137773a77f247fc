//! Triangle mesh data as the core takes it: positions, index triples and the values per vertex
//! a hit can interpolate; and quad meshes (Embree's `RTC_GEOMETRY_TYPE_QUAD`), held as the two
//! triangles of each quad so that the tree, the leaf tests and the packing know only triangles.

use crate::Error;

/// Triangles a quad is split into: quad `q` of a quad mesh is triangles `2q` (its first half)
/// and `2q + 1` (its second).
pub const QUAD_HALVES: u32 = 2;

/// The triangle indices of a quad Embree leaves out of its trees (an index out of range, a
/// vertex not finite): out of range of every mesh of fewer than 2^32 vertices, so the commit
/// leaves both halves out as it leaves out any triangle with a bad index.
const LEFT_OUT: [u32; 3] = [u32::MAX; 3];

/// Values given per vertex of a mesh (Embree's vertex attributes: colours, texture
/// coordinates, normals), `components` floats a vertex, vertex after vertex.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct VertexAttribute {
    /// Floats per vertex (1 to 16 through the C API).
    pub components: usize,
    /// `components` floats per vertex.
    pub values: Vec<f32>,
}

/// What [`TriangleMesh::interpolate`] interpolates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Interpolated {
    /// The vertex positions (three components).
    Positions,
    /// The vertex attribute of this slot.
    Attribute(usize),
}

/// A triangle mesh: vertex positions and, per triangle, three indices into them; or a quad
/// mesh ([`TriangleMesh::from_quads`]), whose triangles are its quads' halves.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TriangleMesh {
    /// Vertex positions.
    pub positions: Vec<[f32; 3]>,
    /// One entry per triangle: indices of its vertices `p0, p1, p2`. In a quad mesh, made from
    /// [`Self::quads`] (triangles `2q` and `2q + 1` are quad `q`'s halves) and not to be
    /// changed apart from them.
    pub indices: Vec<[u32; 3]>,
    /// Vertex attributes by slot; `None` for a slot with no values.
    pub attributes: Vec<Option<VertexAttribute>>,
    /// The quads of a quad mesh, as given; empty for a triangle mesh.
    quads: Vec<[u32; 4]>,
}

/// The two triangles of quad `[v0, v1, v2, v3]` over `positions`: `(v0, v1, v3)` and
/// `(v2, v3, v1)`, Embree's split along the diagonal `v1`-`v3`. Both read the same four
/// vertices, so the diagonal is one edge of two triangles, and the watertight tests, which
/// take each vertex on its own, let no ray pass between them. A quad Embree leaves out of its
/// trees (an index out of range or a vertex not finite, any of the four) gives two triangles
/// the commit leaves out: without it, one half of a quad with one bad vertex would be kept.
fn halves(positions: &[[f32; 3]], quad: [u32; 4]) -> [[u32; 3]; 2] {
    let valid = |&i: &u32| positions.get(i as usize).is_some_and(|p| p.iter().all(|x| x.is_finite()));
    if !quad.iter().all(valid) {
        return [LEFT_OUT; 2];
    }
    let [v0, v1, v2, v3] = quad;
    [[v0, v1, v3], [v2, v3, v1]]
}

impl TriangleMesh {
    /// A mesh over the given positions and triangles, with no vertex attributes.
    pub fn new(positions: Vec<[f32; 3]>, indices: Vec<[u32; 3]>) -> Self {
        TriangleMesh { positions, indices, attributes: Vec::new(), quads: Vec::new() }
    }

    /// A quad mesh over the given positions and quads (Embree's `RTC_GEOMETRY_TYPE_QUAD`), with
    /// no vertex attributes. Each quad `[v0, v1, v2, v3]` is the two triangles `(v0, v1, v3)`
    /// and `(v2, v3, v1)`, the trees' triangles `2q` and `2q + 1`; the scene reports their hits
    /// as hits on the quad (see [`crate::Hit`]), and [`Self::interpolate`] takes quad IDs and the
    /// quad's `u`, `v`. A quad with an index out of range or a vertex that is not finite is left
    /// out of trees whole, as Embree leaves it out. A triangle stored as a quad `[v0, v1, v2,
    /// v2]` is its first half (the second has no area and is never hit).
    pub fn from_quads(positions: Vec<[f32; 3]>, quads: Vec<[u32; 4]>) -> Self {
        let indices = quads.iter().flat_map(|&q| halves(&positions, q)).collect();
        TriangleMesh { positions, indices, attributes: Vec::new(), quads }
    }

    /// True for a quad mesh ([`Self::from_quads`]).
    pub fn is_quads(&self) -> bool {
        !self.quads.is_empty()
    }

    /// The quads of a quad mesh (empty for a triangle mesh).
    pub fn quads(&self) -> &[[u32; 4]] {
        &self.quads
    }

    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.indices.len()
    }

    /// True when `other` holds the same values bit for bit (`==` takes `-0` for `+0` and no
    /// NaN for itself): whatever was built from one mesh is what the other builds.
    pub fn same_bits(&self, other: &Self) -> bool {
        let same = |a: &[f32], b: &[f32]| bytemuck::cast_slice::<f32, u32>(a) == bytemuck::cast_slice::<f32, u32>(b);
        let same_attribute = |a: &Option<VertexAttribute>, b: &Option<VertexAttribute>| match (a, b) {
            (None, None) => true,
            (Some(a), Some(b)) => a.components == b.components && same(&a.values, &b.values),
            _ => false,
        };
        same(self.positions.as_flattened(), other.positions.as_flattened())
            && self.indices == other.indices
            && self.quads == other.quads
            && self.attributes.len() == other.attributes.len()
            && self.attributes.iter().zip(&other.attributes).all(|(a, b)| same_attribute(a, b))
    }

    /// Interpolates `source` over triangle `prim` at barycentrics `u` (the weight of its
    /// second vertex) and `v` (its third), as Embree's `rtcInterpolate`, into the slices of
    /// `[value, du, dv]` that are given: the first `n` components of `(1 - u - v) a + u b + v c`
    /// and of its derivatives `b - a` and `c - a` (`n` is the length of the slices, all alike;
    /// the second derivatives of a flat triangle are zero). In a quad mesh `prim` is a quad and
    /// `(u, v)` its coordinates, and the interpolation is Embree's, piecewise linear: over the
    /// first half `(p0, p1, p3)` where `u + v <= 1`, else over the second `(p2, p3, p1)` at
    /// `(1 - u, 1 - v)`, whose derivatives are then `p2 - p3` and `p2 - p1` (not the bilinear
    /// blend of the four corners). An invalid-argument error, writing nothing, for a triangle
    /// or quad or slot that does not exist, an index out of range, or more components than the
    /// source has.
    pub fn interpolate(
        &self,
        source: Interpolated,
        prim: u32,
        u: f32,
        v: f32,
        [mut value, mut du, mut dv]: [Option<&mut [f32]>; 3],
    ) -> Result<(), Error> {
        let (values, components): (&[f32], usize) = match source {
            Interpolated::Positions => (bytemuck::cast_slice(&self.positions), 3),
            Interpolated::Attribute(slot) => match self.attributes.get(slot) {
                Some(Some(a)) => (&a.values, a.components),
                _ => return Err(Error::invalid_argument(format!("vertex attribute slot {slot} has no values"))),
            },
        };
        let lengths = [&value, &du, &dv].map(|s| s.as_ref().map(|s| s.len()));
        let n = lengths.iter().flatten().copied().max().unwrap_or(0);
        if lengths.iter().flatten().any(|&len| len != n) {
            return Err(Error::invalid_argument("the output arrays differ in length"));
        }
        if n > components {
            return Err(Error::invalid_argument(format!("{n} values asked of a source with {components} per vertex")));
        }
        let Corners { corners, u, v, second } = self.corners(prim, u, v)?;
        let vertices = values.len() / components.max(1);
        if let Some(&bad) = corners.iter().find(|&&i| i as usize >= vertices) {
            let what = if self.is_quads() { "quad" } else { "triangle" };
            return Err(Error::invalid_argument(format!(
                "{what} {prim} has index {bad}, past its {vertices} vertices"
            )));
        }
        let [a, b, c] = corners.map(|i| &values[i as usize * components..][..n]);
        let w = 1.0 - u - v;
        for k in 0..n {
            if let Some(out) = value.as_deref_mut() {
                out[k] = w * a[k] + u * b[k] + v * c[k];
            }
            // On a quad's second half the quad's u and v run against the half's own.
            if let Some(out) = du.as_deref_mut() {
                out[k] = if second { a[k] - b[k] } else { b[k] - a[k] };
            }
            if let Some(out) = dv.as_deref_mut() {
                out[k] = if second { a[k] - c[k] } else { c[k] - a[k] };
            }
        }
        Ok(())
    }

    /// The triangle [`Self::interpolate`] reads for `prim` at `(u, v)`. For a quad mesh, the
    /// half of quad `prim` that `(u, v)` lies in (the first where `u + v <= 1`), read from the
    /// quad itself, so that a quad left out of trees is interpolated all the same, as Embree
    /// does.
    fn corners(&self, prim: u32, u: f32, v: f32) -> Result<Corners, Error> {
        if !self.is_quads() {
            let Some(&corners) = self.indices.get(prim as usize) else {
                return Err(Error::invalid_argument(format!("primID {prim} is not a triangle of the geometry")));
            };
            return Ok(Corners { corners, u, v, second: false });
        }
        let Some(&[v0, v1, v2, v3]) = self.quads.get(prim as usize) else {
            return Err(Error::invalid_argument(format!("primID {prim} is not a quad of the geometry")));
        };
        Ok(match u + v <= 1.0 {
            true => Corners { corners: [v0, v1, v3], u, v, second: false },
            false => Corners { corners: [v2, v3, v1], u: 1.0 - u, v: 1.0 - v, second: true },
        })
    }
}

/// The triangle an interpolation reads and where: its vertex indices, the barycentrics there,
/// and whether it is a quad's second half (whose own barycentrics run against the quad's).
struct Corners {
    corners: [u32; 3],
    u: f32,
    v: f32,
    second: bool,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mesh() -> TriangleMesh {
        let mut mesh =
            TriangleMesh::new(vec![[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.0, 4.0, 1.0]], vec![[0, 1, 2], [0, 1, 5]]);
        mesh.attributes =
            vec![None, Some(VertexAttribute { components: 2, values: vec![1.0, 10.0, 2.0, 20.0, 3.0, 30.0] })];
        mesh
    }

    #[test]
    fn interpolates_values_and_derivatives() {
        let mesh = mesh();
        let (mut p, mut du, mut dv) = ([0.0; 3], [0.0; 3], [0.0; 3]);
        mesh.interpolate(Interpolated::Positions, 0, 0.25, 0.5, [Some(&mut p), Some(&mut du), Some(&mut dv)]).unwrap();
        assert_eq!((p, du, dv), ([0.5, 2.0, 0.5], [2.0, 0.0, 0.0], [0.0, 4.0, 1.0]));
        let mut a = [0.0; 2];
        mesh.interpolate(Interpolated::Attribute(1), 0, 0.5, 0.5, [Some(&mut a), None, None]).unwrap();
        assert_eq!(a, [2.5, 25.0]);
    }

    #[test]
    fn bad_requests_are_refused_and_write_nothing() {
        let mesh = mesh();
        let mut out = [7.0; 3];
        let mut ask = |source, prim| mesh.interpolate(source, prim, 0.1, 0.1, [Some(&mut out), None, None]);
        assert!(ask(Interpolated::Attribute(0), 0).is_err(), "an empty slot");
        assert!(ask(Interpolated::Attribute(2), 0).is_err(), "no such slot");
        assert!(ask(Interpolated::Attribute(1), 0).is_err(), "3 values of a 2-component attribute");
        assert!(ask(Interpolated::Positions, 2).is_err(), "no triangle 2");
        assert!(ask(Interpolated::Positions, 1).is_err(), "index 5 past the vertices");
        assert_eq!(out, [7.0; 3]);
    }

    /// The unit square as a quad `(0,0), (1,0), (1,1), (0,1)` at heights 0, 1, 4, 2 (so its
    /// halves are not coplanar and interpolation shows which half it took), with an attribute
    /// that is affine over it.
    fn square() -> TriangleMesh {
        let positions = vec![[0.0, 0.0, 0.0], [1.0, 0.0, 1.0], [1.0, 1.0, 4.0], [0.0, 1.0, 2.0]];
        let mut mesh = TriangleMesh::from_quads(positions, vec![[0, 1, 2, 3]]);
        mesh.attributes = vec![Some(VertexAttribute { components: 1, values: vec![10.0, 20.0, 40.0, 30.0] })];
        mesh
    }

    #[test]
    fn a_quad_is_its_two_halves_split_along_v1_v3() {
        let mesh = square();
        assert!(mesh.is_quads() && !TriangleMesh::default().is_quads());
        assert_eq!(mesh.indices, [[0, 1, 3], [2, 3, 1]]);
        let bad_index = TriangleMesh::from_quads(vec![[0.0; 3]; 3], vec![[0, 1, 2, 3], [0, 1, 2, 2]]);
        assert_eq!(bad_index.indices, [LEFT_OUT, LEFT_OUT, [0, 1, 2], [2, 2, 1]], "the whole quad is left out");
        let not_finite =
            TriangleMesh::from_quads(vec![[0.0; 3], [1.0; 3], [f32::NAN; 3], [2.0; 3]], vec![[0, 1, 2, 3]]);
        assert_eq!(not_finite.indices, [LEFT_OUT; 2], "v2 is not in the first half, and still it is left out");
    }

    #[test]
    fn a_quad_interpolates_piecewise_linearly_over_the_half_its_point_lies_in() {
        let mesh = square();
        let at = |source, u, v| {
            let (mut p, mut du, mut dv) = ([0.0; 1], [0.0; 1], [0.0; 1]);
            mesh.interpolate(source, 0, u, v, [Some(&mut p), Some(&mut du), Some(&mut dv)]).unwrap();
            (p[0], du[0], dv[0])
        };
        // First half (p0, p1, p3): 10 + 10 u + 20 v.
        assert_eq!(at(Interpolated::Attribute(0), 0.25, 0.5), (22.5, 10.0, 20.0));
        // Second half (p2, p3, p1) at (1 - u, 1 - v): 40 - 10 (1 - u) - 20 (1 - v).
        assert_eq!(at(Interpolated::Attribute(0), 0.75, 0.5), (27.5, 10.0, 20.0));
        let (z, dz_du, dz_dv) = {
            let (mut p, mut du, mut dv) = ([0.0; 3], [0.0; 3], [0.0; 3]);
            mesh.interpolate(Interpolated::Positions, 0, 0.75, 0.75, [Some(&mut p), Some(&mut du), Some(&mut dv)])
                .unwrap();
            (p[2], du[2], dv[2])
        };
        // The bilinear blend of the corners would give 2.8125 (and derivatives 1.75, 2.75).
        assert_eq!((z, dz_du, dz_dv), (2.75, 2.0, 3.0), "p2 - p3 and p2 - p1 in z");
        let mut out = [0.0; 1];
        assert!(mesh.interpolate(Interpolated::Attribute(0), 1, 0.1, 0.1, [Some(&mut out), None, None]).is_err());
    }
}
