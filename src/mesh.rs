//! Triangle mesh data as the core takes it: positions and index triples.

/// A triangle mesh: vertex positions and, per triangle, three indices into them.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TriangleMesh {
    /// Vertex positions.
    pub positions: Vec<[f32; 3]>,
    /// One entry per triangle: indices of its vertices `p0, p1, p2`.
    pub indices: Vec<[u32; 3]>,
}

impl TriangleMesh {
    /// A mesh over the given positions and triangles.
    pub fn new(positions: Vec<[f32; 3]>, indices: Vec<[u32; 3]>) -> Self {
        TriangleMesh { positions, indices }
    }

    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.indices.len()
    }
}
