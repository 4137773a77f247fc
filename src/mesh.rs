//! Triangle mesh data as the core takes it: positions, index triples and the values per vertex
//! a hit can interpolate.

use crate::Error;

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

/// A triangle mesh: vertex positions and, per triangle, three indices into them.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TriangleMesh {
    /// Vertex positions.
    pub positions: Vec<[f32; 3]>,
    /// One entry per triangle: indices of its vertices `p0, p1, p2`.
    pub indices: Vec<[u32; 3]>,
    /// Vertex attributes by slot; `None` for a slot with no values.
    pub attributes: Vec<Option<VertexAttribute>>,
}

impl TriangleMesh {
    /// A mesh over the given positions and triangles, with no vertex attributes.
    pub fn new(positions: Vec<[f32; 3]>, indices: Vec<[u32; 3]>) -> Self {
        TriangleMesh { positions, indices, attributes: Vec::new() }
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
            && self.attributes.len() == other.attributes.len()
            && self.attributes.iter().zip(&other.attributes).all(|(a, b)| same_attribute(a, b))
    }

    /// Interpolates `source` over triangle `prim` at barycentrics `u` (the weight of its
    /// second vertex) and `v` (its third), as Embree's `rtcInterpolate`, into the slices of
    /// `[value, du, dv]` that are given: the first `n` components of `(1 - u - v) a + u b + v c`
    /// and of its derivatives `b - a` and `c - a` (`n` is the length of the slices, all alike;
    /// the second derivatives of a flat triangle are zero). An invalid-argument error, writing nothing, for a triangle
    /// or slot that does not exist, an index out of range, or more components than the source
    /// has.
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
        let Some(&triangle) = self.indices.get(prim as usize) else {
            return Err(Error::invalid_argument(format!("primID {prim} is not a triangle of the geometry")));
        };
        let vertices = values.len() / components.max(1);
        if let Some(&bad) = triangle.iter().find(|&&i| i as usize >= vertices) {
            return Err(Error::invalid_argument(format!(
                "triangle {prim} has index {bad}, past its {vertices} vertices"
            )));
        }
        let [a, b, c] = triangle.map(|i| &values[i as usize * components..][..n]);
        let w = 1.0 - u - v;
        for k in 0..n {
            if let Some(out) = value.as_deref_mut() {
                out[k] = w * a[k] + u * b[k] + v * c[k];
            }
            if let Some(out) = du.as_deref_mut() {
                out[k] = b[k] - a[k];
            }
            if let Some(out) = dv.as_deref_mut() {
                out[k] = c[k] - a[k];
            }
        }
        Ok(())
    }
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
}
