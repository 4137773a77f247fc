//! A scene's leaves packed for one packed path, and the one dispatch of a query to that path:
//! [`PackedLeaves`], generic over the group layout, so the default test
//! ([`super::DefaultPackedLeaves`]) and robust mode's (`crate::robust::RobustPackedLeaves`)
//! share it.
//!
//! A query is [`WithLanes`] work (`lanes.rs`): what to run, generic over the [`Lanes`] of one
//! width. Each x86 file has one `#[target_feature]` entry point, `run`, that compiles the work
//! together with its instruction set; the portable path runs it directly.

use super::isa::Isa;
use super::lanes::{Lanes, Portable, WithLanes};
use super::leaves::trace_with;
use super::pack::{GroupTest, LaneGroup, LeafTriangles, Packed};
#[cfg(target_arch = "x86_64")]
use super::{Avx2, Avx512, Sse42, avx2, avx512, sse};
use crate::Error;
use crate::geometry::{Hit, HitFilter, Ray};
use crate::kdtree::{KdTree, Node, Parallelism};

/// The query of one ray ([`trace_with`]).
struct Trace<'a, G, F, const ANY_HIT: bool> {
    tree: &'a KdTree,
    packed: &'a Packed<G>,
    ray: &'a Ray,
    filter: &'a F,
}

impl<G: GroupTest<W>, F: HitFilter, const W: usize, const ANY_HIT: bool> WithLanes<W> for Trace<'_, G, F, ANY_HIT> {
    type Output = Option<Hit>;
    #[inline(always)]
    fn run<L: Lanes<W>>(self, lanes: L) -> Option<Hit> {
        trace_with::<L, G, W, ANY_HIT, F>(lanes, self.tree, self.packed, self.ray, self.filter)
    }
}

/// The closest-hit query that also gives the leaf of its hit ([`trace_reporting_with`]).
struct TraceReporting<'a, G> {
    tree: &'a KdTree,
    packed: &'a Packed<G>,
    ray: &'a Ray,
}

impl<G: GroupTest<W>, const W: usize> WithLanes<W> for TraceReporting<'_, G> {
    type Output = (Option<Hit>, u32);
    #[inline(always)]
    fn run<L: Lanes<W>>(self, lanes: L) -> (Option<Hit>, u32) {
        super::trace_reporting_with::<L, G, W>(lanes, self.tree, self.packed, self.ray)
    }
}

/// The query of a ray from a known leaf ([`trace_from_leaf_with`]).
struct TraceFrom<'a, G, const ANY_HIT: bool> {
    tree: &'a KdTree,
    ropes: &'a crate::kdtree::Ropes,
    start: u32,
    packed: &'a Packed<G>,
    ray: &'a Ray,
}

impl<G: GroupTest<W>, const W: usize, const ANY_HIT: bool> WithLanes<W> for TraceFrom<'_, G, ANY_HIT> {
    type Output = Option<Option<Hit>>;
    #[inline(always)]
    fn run<L: Lanes<W>>(self, lanes: L) -> Option<Option<Hit>> {
        super::trace_from_leaf_with::<L, G, W, ANY_HIT>(
            lanes,
            (self.tree, self.ropes, self.start),
            self.packed,
            self.ray,
        )
    }
}

/// The query of the lanes `lanes` of a packet of `P` rays ([`GroupTest::trace_packet`]).
struct TracePacket<'a, G, const P: usize, const ANY_HIT: bool> {
    tree: &'a KdTree,
    groups: &'a Packed<G>,
    rays: &'a [Ray; P],
    lanes: u32,
}

impl<G: GroupTest<W>, const W: usize, const P: usize, const ANY_HIT: bool> WithLanes<W>
    for TracePacket<'_, G, P, ANY_HIT>
{
    type Output = [Option<Hit>; P];
    #[inline(always)]
    fn run<L: Lanes<W>>(self, lanes: L) -> [Option<Hit>; P] {
        G::trace_packet::<L, P, ANY_HIT>(lanes, self.tree, self.groups, self.rays, self.lanes)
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
pub struct PackedLeaves<G4, G8, G16> {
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

impl<G4: LaneGroup, G8: LaneGroup, G16: LaneGroup> PackedLeaves<G4, G8, G16> {
    /// Packs the leaves of the tree `nodes`, whose references index `source`, for `isa`, into
    /// the memory of `spare` (see [`super::GroupBuffer::new`]; empty for fresh memory), and
    /// points the leaves at their groups ([`Packed::pack`]). `None`, the nodes untouched, for
    /// [`Isa::Scalar`], which reads the triangles directly; an invalid-argument error, the nodes
    /// untouched, when this CPU does not support `isa`. With [`Parallelism::Pool`] the groups
    /// are made as tasks of the pool.
    pub fn new(
        isa: Isa,
        nodes: &mut [Node],
        (source, spare): (impl LeafTriangles + Sync, Vec<f32>),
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
        Ok(Some(PackedLeaves { groups }))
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

impl<G4: GroupTest<4>, G8: GroupTest<8>, G16: GroupTest<16>> PackedLeaves<G4, G8, G16> {
    /// Traces a valid `ray` through `tree`, the tree these leaves were packed from, with the
    /// layout's 1:W test ([`GroupTest`]; the robust layout's answers are the scalar robust
    /// path's bit for bit), keeping the hits `filter` accepts; the hit recorded.
    #[inline]
    pub fn trace<const ANY_HIT: bool, F: HitFilter>(&self, tree: &KdTree, ray: &Ray, filter: &F) -> Option<Hit> {
        dispatch!(&self.groups, |p| Trace::<_, F, ANY_HIT> { tree, packed: p, ray, filter })
    }

    /// [`PackedLeaves::trace`] of the closest hit (no filter), also giving the first group of
    /// the leaf the hit was found in (`u32::MAX` for none).
    #[inline]
    pub fn trace_reporting(&self, tree: &KdTree, ray: &Ray) -> (Option<Hit>, u32) {
        dispatch!(&self.groups, |p| TraceReporting { tree, packed: p, ray })
    }

    /// [`PackedLeaves::trace`] (no filter) of a ray whose origin lies in leaf `start` of
    /// `tree`, walking `ropes` from there; `None` where the walk was in doubt.
    #[inline]
    pub fn trace_from_leaf<const ANY_HIT: bool>(
        &self,
        (tree, ropes, start): (&KdTree, &crate::kdtree::Ropes, u32),
        ray: &Ray,
    ) -> Option<Option<Hit>> {
        dispatch!(&self.groups, |p| TraceFrom::<_, ANY_HIT> { tree, ropes, start, packed: p, ray })
    }

    /// Traces the lanes `lanes` of a packet of `P` rays (at most 32) through `tree` together;
    /// the hit of each lane, exactly as [`PackedLeaves::trace`] finds it (`None` for an invalid
    /// ray, see [`Ray::is_valid`]).
    #[inline]
    pub fn trace_packet<const P: usize, const ANY_HIT: bool>(
        &self,
        tree: &KdTree,
        rays: &[Ray; P],
        lanes: u32,
    ) -> [Option<Hit>; P] {
        dispatch!(&self.groups, |p| TracePacket::<_, P, ANY_HIT> { tree, groups: p, rays, lanes })
    }
}
