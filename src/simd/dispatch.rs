//! A scene's leaves packed for one packed path, and the one dispatch of a query to that path:
//! [`PackedPaths`], generic over the group layout, so the default test ([`super::PackedLeaves`])
//! and robust mode's watertight test ([`super::PackedWatertightLeaves`]) share it.
//!
//! A query is a [`Query`] (`lanes.rs`): what to run, generic over the [`Lanes`] of one width. Each x86 file
//! has one `#[target_feature]` entry point, `run`, that compiles a query together with its
//! instruction set; the portable path runs it directly.

use super::isa::Isa;
use super::lanes::{Lanes, Portable, Query};
use super::leaves::{trace_packet_with, trace_with};
use super::pack::LeafTriangles;
use super::pack::Traced;
use super::pack::{LaneGroup, Packed};
#[cfg(target_arch = "x86_64")]
use super::{Avx2, Avx512, Sse42, avx2, avx512, sse};
use crate::Error;
use crate::geometry::{Hit, Ray};
use crate::kdtree::KdTree;

/// The query of one ray ([`trace_with`]).
struct Trace<'a, G, const ANY_HIT: bool> {
    packed: &'a Packed<G>,
    ray: &'a Ray,
}

impl<G: Traced<W>, const W: usize, const ANY_HIT: bool> Query<W> for Trace<'_, G, ANY_HIT> {
    type Output = Option<Hit>;
    #[inline(always)]
    fn run<L: Lanes<W>>(self, lanes: L) -> Option<Hit> {
        trace_with::<L, G, W, ANY_HIT>(lanes, self.packed, self.ray)
    }
}

/// The query of the lanes `lanes` of a packet of `P` rays ([`trace_packet_with`]).
struct TracePacket<'a, G, const P: usize, const ANY_HIT: bool> {
    groups: &'a Packed<G>,
    rays: &'a [Ray; P],
    lanes: u32,
}

impl<G: Traced<W>, const W: usize, const P: usize, const ANY_HIT: bool> Query<W> for TracePacket<'_, G, P, ANY_HIT> {
    type Output = [Option<Hit>; P];
    #[inline(always)]
    fn run<L: Lanes<W>>(self, lanes: L) -> [Option<Hit>; P] {
        trace_packet_with::<_, G, W, P, ANY_HIT>(lanes, self.groups, self.rays, self.lanes)
    }
}

/// The packed leaves of one committed scene for one packed path, with the token of its
/// instruction set: groups `G4`, `G8`, `G16` of 4, 8 and 16 lanes.
#[derive(Clone, Debug)]
enum Kernel<G4, G8, G16> {
    Portable(Packed<G4>),
    #[cfg(target_arch = "x86_64")]
    Sse42(Sse42, Packed<G4>),
    #[cfg(target_arch = "x86_64")]
    Avx2(Avx2, Packed<G8>),
    #[cfg(target_arch = "x86_64")]
    Avx512(Avx512, Packed<G16>),
}

/// A scene's leaves packed for one of the packed paths (every [`Isa`] but [`Isa::Scalar`]) in
/// the group layouts `G4`, `G8`, `G16`. Immutable once packed, so safe to share between threads.
#[derive(Clone, Debug)]
pub struct PackedPaths<G4, G8, G16> {
    kernel: Kernel<G4, G8, G16>,
}

/// Runs the query `$query`, an expression over the packed groups `$p` of whichever width
/// `$kernel` holds, with that path's lanes.
macro_rules! dispatch {
    ($kernel:expr, |$p:ident| $query:expr) => {
        match $kernel {
            Kernel::Portable($p) => $query.run(Portable),
            // SAFETY: the token was made by `detect`, so the CPU supports the instruction set.
            #[cfg(target_arch = "x86_64")]
            Kernel::Sse42(lanes, $p) => unsafe { sse::run(*lanes, $query) },
            // SAFETY: as above.
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx2(lanes, $p) => unsafe { avx2::run(*lanes, $query) },
            // SAFETY: as above.
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx512(lanes, $p) => unsafe { avx512::run(*lanes, $query) },
        }
    };
}

/// The error for a path this CPU lacks.
fn unsupported(isa: Isa) -> Error {
    isa.checked().expect_err("called for unsupported paths only")
}

impl<G4: LaneGroup, G8: LaneGroup, G16: LaneGroup> PackedPaths<G4, G8, G16> {
    /// Packs the leaves of `tree`, whose references index `source`, for `isa`, into the memory
    /// of `spare` (see [`super::GroupBuffer::new`]; empty for fresh memory). `None` for
    /// [`Isa::Scalar`], which reads the triangles directly; an invalid-argument error when this
    /// CPU does not support `isa`.
    pub fn new(isa: Isa, tree: &KdTree, source: impl LeafTriangles, spare: Vec<f32>) -> Result<Option<Self>, Error> {
        let kernel = match isa {
            Isa::Scalar => return Ok(None),
            Isa::Portable => Kernel::Portable(Packed::new(tree, source, spare)),
            #[cfg(target_arch = "x86_64")]
            Isa::Sse42 => {
                Kernel::Sse42(Sse42::detect().ok_or_else(|| unsupported(isa))?, Packed::new(tree, source, spare))
            }
            #[cfg(target_arch = "x86_64")]
            Isa::Avx2 => {
                Kernel::Avx2(Avx2::detect().ok_or_else(|| unsupported(isa))?, Packed::new(tree, source, spare))
            }
            #[cfg(target_arch = "x86_64")]
            Isa::Avx512 => {
                Kernel::Avx512(Avx512::detect().ok_or_else(|| unsupported(isa))?, Packed::new(tree, source, spare))
            }
            #[cfg(not(target_arch = "x86_64"))]
            Isa::Sse42 | Isa::Avx2 | Isa::Avx512 => return Err(unsupported(isa)),
        };
        Ok(Some(PackedPaths { kernel }))
    }

    /// The path these leaves were packed for.
    pub fn isa(&self) -> Isa {
        match self.kernel {
            Kernel::Portable(_) => Isa::Portable,
            #[cfg(target_arch = "x86_64")]
            Kernel::Sse42(..) => Isa::Sse42,
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx2(..) => Isa::Avx2,
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx512(..) => Isa::Avx512,
        }
    }

    /// Bytes of the groups and their tree.
    pub fn bytes(&self) -> usize {
        match &self.kernel {
            Kernel::Portable(g) => g.bytes(),
            #[cfg(target_arch = "x86_64")]
            Kernel::Sse42(_, g) => g.bytes(),
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx2(_, g) => g.bytes(),
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx512(_, g) => g.bytes(),
        }
    }
}

impl<G4: Traced<4>, G8: Traced<8>, G16: Traced<16>> PackedPaths<G4, G8, G16> {
    /// Traces a valid `ray` through the packed copy of the tree these leaves were packed from,
    /// with the layout's traversal and 1:W test ([`Traced`]; the watertight layout's answers
    /// are the scalar watertight path's bit for bit); the hit recorded, whose `reference`
    /// indexes the scene's leaf triangles.
    #[inline]
    pub fn trace<const ANY_HIT: bool>(&self, ray: &Ray) -> Option<Hit> {
        dispatch!(&self.kernel, |p| Trace::<_, ANY_HIT> { packed: p, ray })
    }

    /// Traces the lanes `lanes` of a packet of `P` rays (at most 32) through the packed tree
    /// together; the hit of each lane, exactly as [`PackedPaths::trace`] finds it (`None` for
    /// an invalid ray, see [`Ray::is_valid`]).
    #[inline]
    pub fn trace_packet<const P: usize, const ANY_HIT: bool>(&self, rays: &[Ray; P], lanes: u32) -> [Option<Hit>; P] {
        dispatch!(&self.kernel, |p| TracePacket::<_, P, ANY_HIT> { groups: p, rays, lanes })
    }
}
