//! A scene's leaves packed for one packed path, and the one dispatch of a query to that path:
//! [`PackedPath`], generic over the group layout, so the default test
//! ([`super::DefaultPackedPath`]) and robust mode's (`crate::robust::RobustPackedPath`)
//! share it.
//!
//! A query is a [`PackedQuery`], generic over the [`Lanes`] of one width and the group layout,
//! run as [`WithLanes`] work (`lanes.rs`). Each x86 file has one `#[target_feature]` entry
//! point, `run`, that compiles the work together with its instruction set; the portable path
//! runs it directly. A new query kind implements [`PackedQuery`] and touches nothing here.

use super::isa::Isa;
use super::lanes::{Lanes, Portable, WithLanes};
use super::pack::{GroupTest, LaneGroup, Packed, TriangleSource};
#[cfg(target_arch = "x86_64")]
use super::{Avx2, Avx512, Sse42, avx2, avx512, sse};
use crate::Error;
use crate::kdtree::{KdTree, Node, Parallelism};

/// A query as it runs on a scene's packed groups: generic over the lanes of one width and the
/// group layout, so one body serves every packed path of both modes. A query kind implements
/// it once (the scene's query kinds, `crate::scene`); [`PackedPath::run`] picks the path.
pub trait PackedQuery {
    /// What the query finds in the tree.
    type Found;

    /// Runs the query through `tree`, whose leaves point at `groups`, with `lanes` (the token of
    /// the path's instruction set). Inlined into the path's entry point, as every hook of a
    /// query is, so that the whole query is compiled with its instruction set.
    fn run<L: Lanes<W>, G: GroupTest<W>, const W: usize>(
        &self,
        lanes: L,
        tree: &KdTree,
        groups: &Packed<G>,
    ) -> Self::Found;
}

/// A [`PackedQuery`] with the tree and the groups of one width it runs on: [`WithLanes`] work.
struct OnGroups<'a, Q, G> {
    query: &'a Q,
    tree: &'a KdTree,
    groups: &'a Packed<G>,
}

impl<Q: PackedQuery, G: GroupTest<W>, const W: usize> WithLanes<W> for OnGroups<'_, Q, G> {
    type Output = Q::Found;
    #[inline(always)]
    fn run<L: Lanes<W>>(self, lanes: L) -> Q::Found {
        self.query.run::<L, G, W>(lanes, self.tree, self.groups)
    }
}

/// The groups of one committed scene for one packed path, with the token of its instruction
/// set: groups `G4`, `G8`, `G16` of 4, 8 and 16 lanes.
#[derive(Clone, Debug)]
enum IsaGroups<G4, G8, G16> {
    Portable(Packed<G4>),
    #[cfg(target_arch = "x86_64")]
    Sse42(Sse42, Packed<G4>),
    #[cfg(target_arch = "x86_64")]
    Avx2(Avx2, Packed<G8>),
    #[cfg(target_arch = "x86_64")]
    Avx512(Avx512, Packed<G16>),
}

/// A scene's leaves packed for one of the packed paths (every [`Isa`] but [`Isa::Scalar`]) in
/// the group layouts `G4`, `G8`, `G16`, found through the scene's tree, whose leaves point at
/// them. Immutable once packed, so safe to share between threads.
#[derive(Clone, Debug)]
pub struct PackedPath<G4, G8, G16> {
    groups: IsaGroups<G4, G8, G16>,
}

/// Runs the query `$query`, an expression over the packed groups `$p` of whichever width
/// `$groups` holds, with that path's lanes.
macro_rules! dispatch {
    ($groups:expr, |$p:ident| $query:expr) => {
        match $groups {
            IsaGroups::Portable($p) => $query.run(Portable),
            // SAFETY: the token was made by `detect`, so the CPU supports the instruction set.
            #[cfg(target_arch = "x86_64")]
            IsaGroups::Sse42(lanes, $p) => unsafe { sse::run(*lanes, $query) },
            // SAFETY: as above.
            #[cfg(target_arch = "x86_64")]
            IsaGroups::Avx2(lanes, $p) => unsafe { avx2::run(*lanes, $query) },
            // SAFETY: as above.
            #[cfg(target_arch = "x86_64")]
            IsaGroups::Avx512(lanes, $p) => unsafe { avx512::run(*lanes, $query) },
        }
    };
}

/// The error for a path this CPU lacks.
fn unsupported(isa: Isa) -> Error {
    isa.checked().expect_err("called for unsupported paths only")
}

impl<G4: LaneGroup, G8: LaneGroup, G16: LaneGroup> PackedPath<G4, G8, G16> {
    /// Packs the leaves of the tree `nodes`, whose references index `source`, for `isa`, into
    /// the memory of `spare` (see [`super::GroupBuffer::new`]; empty for fresh memory), and
    /// points the leaves at their groups ([`Packed::pack`]). `None`, the nodes untouched, for
    /// [`Isa::Scalar`], which reads the triangles directly; an invalid-argument error, the nodes
    /// untouched, when this CPU does not support `isa`. With [`Parallelism::Pool`] the groups
    /// are made as tasks of the pool.
    pub fn new(
        isa: Isa,
        nodes: &mut [Node],
        (source, spare): (impl TriangleSource + Sync, Vec<f32>),
        parallelism: Parallelism,
    ) -> Result<Option<Self>, Error> {
        let groups = match isa {
            Isa::Scalar => return Ok(None),
            Isa::Portable => IsaGroups::Portable(Packed::pack(nodes, source, spare, parallelism)),
            #[cfg(target_arch = "x86_64")]
            Isa::Sse42 => {
                let token = Sse42::detect().ok_or_else(|| unsupported(isa))?;
                IsaGroups::Sse42(token, Packed::pack(nodes, source, spare, parallelism))
            }
            #[cfg(target_arch = "x86_64")]
            Isa::Avx2 => {
                let token = Avx2::detect().ok_or_else(|| unsupported(isa))?;
                IsaGroups::Avx2(token, Packed::pack(nodes, source, spare, parallelism))
            }
            #[cfg(target_arch = "x86_64")]
            Isa::Avx512 => {
                let token = Avx512::detect().ok_or_else(|| unsupported(isa))?;
                IsaGroups::Avx512(token, Packed::pack(nodes, source, spare, parallelism))
            }
            #[cfg(not(target_arch = "x86_64"))]
            Isa::Sse42 | Isa::Avx2 | Isa::Avx512 => return Err(unsupported(isa)),
        };
        Ok(Some(PackedPath { groups }))
    }

    /// The path these leaves were packed for.
    pub fn isa(&self) -> Isa {
        match self.groups {
            IsaGroups::Portable(_) => Isa::Portable,
            #[cfg(target_arch = "x86_64")]
            IsaGroups::Sse42(..) => Isa::Sse42,
            #[cfg(target_arch = "x86_64")]
            IsaGroups::Avx2(..) => Isa::Avx2,
            #[cfg(target_arch = "x86_64")]
            IsaGroups::Avx512(..) => Isa::Avx512,
        }
    }

    /// Bytes of the groups.
    pub fn bytes(&self) -> usize {
        match &self.groups {
            IsaGroups::Portable(g) => g.bytes(),
            #[cfg(target_arch = "x86_64")]
            IsaGroups::Sse42(_, g) => g.bytes(),
            #[cfg(target_arch = "x86_64")]
            IsaGroups::Avx2(_, g) => g.bytes(),
            #[cfg(target_arch = "x86_64")]
            IsaGroups::Avx512(_, g) => g.bytes(),
        }
    }
}

impl<G4: GroupTest<4>, G8: GroupTest<8>, G16: GroupTest<16>> PackedPath<G4, G8, G16> {
    /// Runs `query` through `tree`, the tree these leaves were packed from, on their path: the
    /// layout's 1:W test ([`GroupTest`]; the robust layout's answers are the scalar robust
    /// path's bit for bit) with the lanes of the path's instruction set.
    #[inline]
    pub fn run<Q: PackedQuery>(&self, tree: &KdTree, query: &Q) -> Q::Found {
        dispatch!(&self.groups, |p| OnGroups { query, tree, groups: p })
    }
}
