//! A robust scene's leaves packed for a SIMD path: [`PackedWatertightLeaves`], the per-ISA
//! dispatch of the 1:W watertight test (`watertight.rs`), as [`super::PackedLeaves`] is for
//! the default test.

use super::Isa;
use super::Portable;
use super::unsupported;
use super::watertight::trace_watertight_with;
use super::watertight_pack::PackedWatertight;
#[cfg(target_arch = "x86_64")]
use super::{Avx2, Avx512, Sse42, avx2, avx512, sse};
use crate::Error;
use crate::geometry::{Hit, Ray};
use crate::kdtree::KdTree;
use crate::scene::LeafTriangle;
use glam::Vec3;

/// The watertight groups for one packed path, with the token of its instruction set.
#[derive(Clone, Debug)]
enum Kernel {
    Portable(PackedWatertight<4>),
    #[cfg(target_arch = "x86_64")]
    Sse42(Sse42, PackedWatertight<4>),
    #[cfg(target_arch = "x86_64")]
    Avx2(Avx2, PackedWatertight<8>),
    #[cfg(target_arch = "x86_64")]
    Avx512(Avx512, PackedWatertight<16>),
}

/// A robust scene's leaves packed for one of the packed paths (every [`Isa`] but
/// [`Isa::Scalar`]); queries give the scalar watertight path's answers bit for bit.
#[derive(Clone, Debug)]
pub struct PackedWatertightLeaves {
    kernel: Kernel,
}

impl PackedWatertightLeaves {
    /// Packs the leaves of `tree`, whose references are `triangles` with their exact
    /// `vertices` (in the tree's order), for `isa`. `None` for [`Isa::Scalar`]; an
    /// invalid-argument error when this CPU does not support `isa`.
    pub fn new(
        isa: Isa,
        tree: &KdTree,
        triangles: &[LeafTriangle],
        vertices: &[[Vec3; 3]],
    ) -> Result<Option<PackedWatertightLeaves>, Error> {
        let kernel = match isa {
            Isa::Scalar => return Ok(None),
            Isa::Portable => Kernel::Portable(PackedWatertight::new(tree, triangles, vertices)),
            #[cfg(target_arch = "x86_64")]
            Isa::Sse42 => Kernel::Sse42(
                Sse42::detect().ok_or_else(|| unsupported(isa))?,
                PackedWatertight::new(tree, triangles, vertices),
            ),
            #[cfg(target_arch = "x86_64")]
            Isa::Avx2 => Kernel::Avx2(
                Avx2::detect().ok_or_else(|| unsupported(isa))?,
                PackedWatertight::new(tree, triangles, vertices),
            ),
            #[cfg(target_arch = "x86_64")]
            Isa::Avx512 => Kernel::Avx512(
                Avx512::detect().ok_or_else(|| unsupported(isa))?,
                PackedWatertight::new(tree, triangles, vertices),
            ),
            #[cfg(not(target_arch = "x86_64"))]
            Isa::Sse42 | Isa::Avx2 | Isa::Avx512 => return Err(unsupported(isa)),
        };
        Ok(Some(PackedWatertightLeaves { kernel }))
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

    /// Traces a valid `ray` with the conservative traversal and the 1:W watertight test; the
    /// hit recorded, if any.
    #[inline]
    pub fn trace<const ANY_HIT: bool>(&self, ray: &Ray) -> Option<Hit> {
        match &self.kernel {
            Kernel::Portable(g) => trace_watertight_with::<_, 4, ANY_HIT>(Portable, g, ray),
            // SAFETY: the token was made by `detect`, so the CPU supports the instruction set.
            #[cfg(target_arch = "x86_64")]
            Kernel::Sse42(lanes, g) => unsafe { sse::trace_watertight::<ANY_HIT>(*lanes, g, ray) },
            // SAFETY: as above.
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx2(lanes, g) => unsafe { avx2::trace_watertight::<ANY_HIT>(*lanes, g, ray) },
            // SAFETY: as above.
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx512(lanes, g) => unsafe { avx512::trace_watertight::<ANY_HIT>(*lanes, g, ray) },
        }
    }
}
