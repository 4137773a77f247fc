//! Which leaf test a committed scene runs: the instruction set, chosen at run time.
//!
//! [`Isa::best`] picks the fastest path the CPU supports (`is_x86_feature_detected!`, cached by
//! the standard library); [`Isa::from_name`] parses the names of the device config key
//! `isa=...`, so tests and benchmarks can force a path, as Embree's `isa=` does.

use crate::Error;
use std::fmt;
use std::str::FromStr;

/// A leaf-test path. All give the same answers, bit for bit (`tests/simd.rs`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Isa {
    /// The reference: one ray against one [`crate::geometry::LeafTriangle`] at a time, with
    /// [`crate::geometry::Triangle::intersect`] (in robust mode, with
    /// [`crate::robust::RobustRay::intersect`]). Not packed. Name `scalar`.
    Scalar,
    /// The packed groups of 4 with the 1:4 test written in plain Rust, for every target.
    /// Name `portable`.
    Portable,
    /// 1:4 with SSE4.2 (x86-64 only). Name `sse4.2`.
    Sse42,
    /// 1:8 with AVX2, FMA left off so results match the other paths (x86-64 only). Name `avx2`.
    Avx2,
    /// 1:16 with AVX-512F (x86-64 only). Name `avx512`.
    Avx512,
}

impl Isa {
    /// Every path, narrowest first.
    pub const ALL: [Isa; 5] = [Isa::Scalar, Isa::Portable, Isa::Sse42, Isa::Avx2, Isa::Avx512];

    /// The name used by the device config key `isa=NAME`.
    pub fn name(self) -> &'static str {
        match self {
            Isa::Scalar => "scalar",
            Isa::Portable => "portable",
            Isa::Sse42 => "sse4.2",
            Isa::Avx2 => "avx2",
            Isa::Avx512 => "avx512",
        }
    }

    /// The path called `name` (see [`Isa::name`]), or `None`.
    pub fn from_name(name: &str) -> Option<Isa> {
        Isa::ALL.into_iter().find(|isa| isa.name() == name)
    }

    /// Triangles tested at once: 1 for [`Isa::Scalar`], else the group width.
    pub fn width(self) -> usize {
        match self {
            Isa::Scalar => 1,
            Isa::Portable | Isa::Sse42 => 4,
            Isa::Avx2 => 8,
            Isa::Avx512 => 16,
        }
    }

    /// True when this CPU can run the path. The scalar and portable paths run everywhere.
    pub fn is_supported(self) -> bool {
        match self {
            Isa::Scalar | Isa::Portable => true,
            #[cfg(target_arch = "x86_64")]
            Isa::Sse42 => std::arch::is_x86_feature_detected!("sse4.2"),
            #[cfg(target_arch = "x86_64")]
            Isa::Avx2 => std::arch::is_x86_feature_detected!("avx2"),
            #[cfg(target_arch = "x86_64")]
            Isa::Avx512 => std::arch::is_x86_feature_detected!("avx512f"),
            #[cfg(not(target_arch = "x86_64"))]
            Isa::Sse42 | Isa::Avx2 | Isa::Avx512 => false,
        }
    }

    /// The paths this CPU can run, narrowest first.
    pub fn supported() -> Vec<Isa> {
        Isa::ALL.into_iter().filter(|isa| isa.is_supported()).collect()
    }

    /// The default path: the fastest this CPU supports, in the order AVX2, SSE4.2, AVX-512, else
    /// the portable one. AVX-512 comes after SSE4.2 because it does not pay: with the default
    /// trees (non-empty leaves of 18 to 24 references on the shared scenes, so groups of 16
    /// carry much padding too) it traced from somewhat slower to a little faster than AVX2
    /// (`kdrt profile --isa avx512` against `--isa avx2`; `docs/performance.md`), while
    /// down-clocking some CPUs. AVX2 and SSE4.2 trace clearly faster than [`Isa::Scalar`].
    pub fn best() -> Isa {
        [Isa::Avx2, Isa::Sse42, Isa::Avx512].into_iter().find(|isa| isa.is_supported()).unwrap_or(Isa::Portable)
    }

    /// `self`, or an [`crate::ErrorKind::UnsupportedCpu`] error when this CPU lacks it.
    pub fn checked(self) -> Result<Isa, Error> {
        if self.is_supported() {
            Ok(self)
        } else {
            Err(Error::unsupported_cpu(format!("isa: this CPU does not support {}", self.name())))
        }
    }
}

impl fmt::Display for Isa {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Isa {
    type Err = Error;

    /// Parses a name of [`Isa::name`]; any other string is an invalid argument.
    fn from_str(s: &str) -> Result<Isa, Error> {
        Isa::from_name(s).ok_or_else(|| {
            let names: Vec<&str> = Isa::ALL.iter().map(|isa| isa.name()).collect();
            Error::invalid_argument(format!("isa: unknown value '{s}' (one of {})", names.join(", ")))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_unknown_names_fail() {
        for isa in Isa::ALL {
            assert_eq!(isa.name().parse::<Isa>(), Ok(isa));
        }
        assert!("sse2".parse::<Isa>().is_err());
        assert!("".parse::<Isa>().is_err());
    }

    #[test]
    fn best_is_supported_and_the_fallbacks_always_are() {
        assert!(Isa::best().is_supported());
        assert!(Isa::Scalar.is_supported() && Isa::Portable.is_supported());
        assert!(Isa::supported().contains(&Isa::best()));
    }
}
