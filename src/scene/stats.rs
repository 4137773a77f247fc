//! The figures of one build: [`SceneStats`].

/// Figures of one build.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SceneStats {
    /// Triangles that went into the tree (invalid ones are left out).
    pub triangles: usize,
    /// Instances placed (see [`super::Instance`]), in a tree of their own.
    pub instances: usize,
    /// User primitives placed (see [`super::UserPrimitives`]), in a tree of their own.
    pub user_primitives: usize,
    /// Nodes, interior and leaf.
    pub nodes: usize,
    /// Leaves.
    pub leaves: usize,
    /// Triangle references held by the leaves.
    pub references: usize,
    /// Depth of the deepest node.
    pub depth: u32,
    /// Bytes of nodes, references and leaf triangle data.
    pub bytes: usize,
    /// Geometries built into trees of their own (a dynamic scene's parts; 0 otherwise).
    pub parts: usize,
    /// Parts this commit built; the others were kept from the scene's last commit.
    pub parts_rebuilt: usize,
    /// Wall-clock seconds the build took.
    pub build_seconds: f64,
    /// Normalised SAH cost of the tree under the build's cost model (see `KdTree::sah_cost`),
    /// computed when the figures are asked for (a walk of the tree, about 3 ms for the dragon's
    /// LOW tree, which the commit itself does not need).
    pub sah_cost: f64,
}
