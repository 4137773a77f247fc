//! The leaf test a committed scene runs and the leaf data it reads: [`LeafPath`].

use super::parts::PartLevel;
use crate::geometry::LeafTriangle;
use crate::robust::RobustPackedPath;
use crate::simd::{DefaultPackedPath, Isa};

/// The leaf test a committed scene runs, with the leaf data it reads: the commit's mode
/// (default or robust, `KDRT_SCENE_FLAG_ROBUST`: the watertight test with error bounds and its
/// `f64` fallback) and its ISA (packed groups for a SIMD path, one triangle at a time for
/// [`Isa::Scalar`]) choose one of four.
#[derive(Clone, Debug)]
pub(super) enum LeafPath {
    /// The default test, over the leaf triangles in the order of the tree's references.
    Scalar(Vec<LeafTriangle>),
    /// The default test, 1:W over packed groups.
    Packed(DefaultPackedPath),
    /// Robust mode's watertight test, over the leaf triangles in the order of the references.
    RobustScalar(Vec<LeafTriangle>),
    /// Robust mode's watertight test, 1:W over packed groups (the same answers bit for bit).
    RobustPacked(RobustPackedPath),
    /// A dynamic scene's geometries, each a committed scene of its own, which the leaves of
    /// the tree (over their boxes) reference by index.
    Parts(PartLevel),
}

impl Default for LeafPath {
    fn default() -> Self {
        LeafPath::Scalar(Vec::new())
    }
}

impl LeafPath {
    /// Bytes of the leaf data.
    pub(super) fn bytes(&self) -> usize {
        match self {
            LeafPath::Scalar(triangles) | LeafPath::RobustScalar(triangles) => {
                std::mem::size_of_val(triangles.as_slice())
            }
            LeafPath::Packed(packed) => packed.bytes(),
            LeafPath::RobustPacked(packed) => packed.bytes(),
            LeafPath::Parts(level) => level.parts().iter().map(|p| p.bytes()).sum(),
        }
    }

    /// The leaf-test path queries take (see [`super::CommittedScene::isa`]).
    pub(super) fn isa(&self) -> Isa {
        match self {
            LeafPath::Packed(packed) => packed.isa(),
            LeafPath::RobustPacked(packed) => packed.isa(),
            LeafPath::Scalar(_) | LeafPath::RobustScalar(_) => Isa::Scalar,
            LeafPath::Parts(level) => level.parts().first().map_or(Isa::Scalar, |p| p.isa()),
        }
    }

    /// True in robust mode (see [`super::CommittedScene::is_robust`]).
    pub(super) fn is_robust(&self) -> bool {
        match self {
            LeafPath::RobustScalar(_) | LeafPath::RobustPacked(_) => true,
            LeafPath::Parts(level) => level.parts().iter().all(|p| p.is_robust()),
            LeafPath::Scalar(_) | LeafPath::Packed(_) => false,
        }
    }
}
