//! The SIMD leaf test: triangles packed at commit into groups of 4, 8 or 16, and one ray
//! tested against a whole group at once (the reference paper's 1:4 test, section 4, and its
//! wider variants). The only `unsafe` code outside the C layer lives here, in the three x86
//! files.
//!
//! | file | what it holds |
//! |---|---|
//! | `isa.rs` | [`Isa`]: the paths, their names, run-time detection |
//! | `pack.rs` | [`Group`], [`PackedGroups`]: the structure-of-arrays layout and the packing |
//! | `lanes.rs` | [`Lanes`], the vector operations as a trait over the width, and [`Portable`] |
//! | `kernel.rs` | the 1:W test written once over [`Lanes`], and the [`crate::kdtree::Leaves`] it serves |
//! | `sse.rs`, `avx2.rs`, `avx512.rs` | the x86 tokens: SSE4.2 (W=4), AVX2 (W=8), AVX-512F (W=16) |
//! | `watertight_pack.rs` | [`WatertightGroup`], [`PackedWatertight`]: robust scenes' groups (exact vertices) |
//! | `watertight.rs` | robust mode's 1:W watertight test over [`Lanes`], lanes in doubt sent to the scalar test |
//! | `robust.rs` | [`PackedWatertightLeaves`]: the per-ISA dispatch of the watertight test |
//!
//! Every path computes the scalar reference's bits ([`crate::geometry::PreparedTriangle::intersect`]):
//! the same operations in the same order, no fused multiply-add, a correctly rounded division.

mod isa;
mod kernel;
mod lanes;
mod pack;
mod robust;
mod watertight;
mod watertight_pack;

#[cfg(target_arch = "x86_64")]
mod avx2;
#[cfg(target_arch = "x86_64")]
mod avx512;
#[cfg(target_arch = "x86_64")]
mod sse;

pub use isa::Isa;
pub use kernel::{GroupLeaves, LaneHit, RayLanes, intersect_group, trace_packet_with, trace_with};
pub use lanes::{Lanes, Portable};
pub use pack::{Group, PackedGroups};
pub use robust::PackedWatertightLeaves;
pub use watertight::{
    LaneDecisions, WatertightGroupLeaves, WatertightLanes, decide, intersect_watertight_group, trace_watertight_with,
};
pub use watertight_pack::{PackedWatertight, WatertightGroup};

#[cfg(target_arch = "x86_64")]
pub use {avx2::Avx2, avx512::Avx512, sse::Sse42};

use crate::Error;
use crate::geometry::Hit;
use crate::geometry::Ray;
use crate::kdtree::KdTree;
use crate::scene::LeafTriangle;

/// The packed leaves of one committed scene for one packed path, with the token of its
/// instruction set.
#[derive(Clone, Debug)]
enum Kernel {
    Portable(PackedGroups<4>),
    #[cfg(target_arch = "x86_64")]
    Sse42(Sse42, PackedGroups<4>),
    #[cfg(target_arch = "x86_64")]
    Avx2(Avx2, PackedGroups<8>),
    #[cfg(target_arch = "x86_64")]
    Avx512(Avx512, PackedGroups<16>),
}

/// A scene's leaves packed for one of the packed paths (every [`Isa`] but [`Isa::Scalar`]).
#[derive(Clone, Debug)]
pub struct PackedLeaves {
    kernel: Kernel,
}

/// The error for a path this CPU lacks.
fn unsupported(isa: Isa) -> Error {
    isa.checked().expect_err("called for unsupported paths only")
}

impl PackedLeaves {
    /// Packs the leaves of `tree`, whose references are `triangles`, for `isa`. `None` for
    /// [`Isa::Scalar`], which reads `triangles` directly; an invalid-argument error when this
    /// CPU does not support `isa`.
    pub fn new(isa: Isa, tree: &KdTree, triangles: &[LeafTriangle]) -> Result<Option<PackedLeaves>, Error> {
        let kernel = match isa {
            Isa::Scalar => return Ok(None),
            Isa::Portable => Kernel::Portable(PackedGroups::new(tree, triangles)),
            #[cfg(target_arch = "x86_64")]
            Isa::Sse42 => {
                Kernel::Sse42(Sse42::detect().ok_or_else(|| unsupported(isa))?, PackedGroups::new(tree, triangles))
            }
            #[cfg(target_arch = "x86_64")]
            Isa::Avx2 => {
                Kernel::Avx2(Avx2::detect().ok_or_else(|| unsupported(isa))?, PackedGroups::new(tree, triangles))
            }
            #[cfg(target_arch = "x86_64")]
            Isa::Avx512 => {
                Kernel::Avx512(Avx512::detect().ok_or_else(|| unsupported(isa))?, PackedGroups::new(tree, triangles))
            }
            #[cfg(not(target_arch = "x86_64"))]
            Isa::Sse42 | Isa::Avx2 | Isa::Avx512 => return Err(unsupported(isa)),
        };
        Ok(Some(PackedLeaves { kernel }))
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

    /// Bytes of the groups and their table.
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

    /// Traces a valid `ray` through the packed copy of the tree these leaves were packed from;
    /// the hit recorded, whose `reference` indexes the scene's leaf triangles.
    #[inline]
    pub fn trace<const ANY_HIT: bool>(&self, ray: &Ray) -> Option<Hit> {
        match &self.kernel {
            Kernel::Portable(g) => trace_with::<_, 4, ANY_HIT>(Portable, g, ray),
            // SAFETY: the token was made by `detect`, so the CPU supports the instruction set.
            #[cfg(target_arch = "x86_64")]
            Kernel::Sse42(lanes, g) => unsafe { sse::trace::<ANY_HIT>(*lanes, g, ray) },
            // SAFETY: as above.
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx2(lanes, g) => unsafe { avx2::trace::<ANY_HIT>(*lanes, g, ray) },
            // SAFETY: as above.
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx512(lanes, g) => unsafe { avx512::trace::<ANY_HIT>(*lanes, g, ray) },
        }
    }

    /// Traces the lanes `valid` of a packet of `P` valid rays (at most 32) through the packed
    /// tree together; the hit of each lane, exactly as [`PackedLeaves::trace`] finds it.
    #[inline]
    pub fn trace_packet<const P: usize, const ANY_HIT: bool>(&self, rays: &[Ray; P], valid: u32) -> [Option<Hit>; P] {
        match &self.kernel {
            Kernel::Portable(g) => trace_packet_with::<_, 4, P, ANY_HIT>(Portable, g, rays, valid),
            // SAFETY: the token was made by `detect`, so the CPU supports the instruction set.
            #[cfg(target_arch = "x86_64")]
            Kernel::Sse42(lanes, g) => unsafe { sse::trace_packet::<P, ANY_HIT>(*lanes, g, rays, valid) },
            // SAFETY: as above.
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx2(lanes, g) => unsafe { avx2::trace_packet::<P, ANY_HIT>(*lanes, g, rays, valid) },
            // SAFETY: as above.
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx512(lanes, g) => unsafe { avx512::trace_packet::<P, ANY_HIT>(*lanes, g, rays, valid) },
        }
    }
}
