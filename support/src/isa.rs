//! The instruction-set paths a test runs on: every path of kdrt's leaf test this CPU has, and
//! every ISA of Embree's (`isa=` in its device configuration) this CPU has, so that a check
//! holding on one path only fails here, on any machine, not on the next one.
//!
//! Embree takes `isa=` as given and refuses the device (`RTC_ERROR_UNSUPPORTED_CPU`) when the
//! CPU lacks a feature of it, so an ISA is run only when the CPU has all of Embree's features for
//! it (`common/sys/sysinfo.h` of Embree 3.13.5), and each one skipped is said in the output.

use kdrt::Isa;

/// Embree's ISA names for `isa=`, narrowest first, with the CPU features Embree requires of each
/// beyond the previous one (x86-64 always has SSE2).
const EMBREE_ISAS: [(&str, &[&str]); 5] = [
    ("sse2", &[]),
    ("sse4.2", &["sse3", "ssse3", "sse4.1", "sse4.2", "popcnt"]),
    ("avx", &["avx"]),
    ("avx2", &["f16c", "rdrand", "avx2", "fma", "bmi1", "bmi2", "lzcnt"]),
    ("avx512", &["avx512f", "avx512dq", "avx512cd", "avx512bw", "avx512vl"]),
];

/// One run's device configuration: the ISA it forces and the `KDRT_TEST_DEVICE_CONFIG` text
/// (`tests/c/check.h`'s `new_test_device`).
#[derive(Clone, Debug)]
pub struct IsaRun {
    pub isa: &'static str,
    pub config: String,
}

impl IsaRun {
    fn new(isa: &'static str) -> IsaRun {
        IsaRun { isa, config: format!("isa={isa}") }
    }
}

/// True when this CPU has the feature `name` (a name of `is_x86_feature_detected!`).
#[cfg(target_arch = "x86_64")]
fn has_feature(name: &str) -> bool {
    use std::arch::is_x86_feature_detected as has;
    match name {
        "sse3" => has!("sse3"),
        "ssse3" => has!("ssse3"),
        "sse4.1" => has!("sse4.1"),
        "sse4.2" => has!("sse4.2"),
        "popcnt" => has!("popcnt"),
        "avx" => has!("avx"),
        "f16c" => has!("f16c"),
        "rdrand" => has!("rdrand"),
        "avx2" => has!("avx2"),
        "fma" => has!("fma"),
        "bmi1" => has!("bmi1"),
        "bmi2" => has!("bmi2"),
        "lzcnt" => has!("lzcnt"),
        "avx512f" => has!("avx512f"),
        "avx512dq" => has!("avx512dq"),
        "avx512cd" => has!("avx512cd"),
        "avx512bw" => has!("avx512bw"),
        "avx512vl" => has!("avx512vl"),
        other => panic!("no detection for CPU feature {other}"),
    }
}

#[cfg(not(target_arch = "x86_64"))]
fn has_feature(_: &str) -> bool {
    false
}

/// Embree's ISAs this CPU has, narrowest first; prints a line for each one skipped.
pub fn embree_isas() -> Vec<IsaRun> {
    let mut runs = Vec::new();
    let mut missing: Vec<&str> = Vec::new();
    for (isa, features) in EMBREE_ISAS {
        missing.extend(features.iter().copied().filter(|f| !has_feature(f)));
        if missing.is_empty() {
            runs.push(IsaRun::new(isa));
        } else {
            println!("skipped: Embree isa={isa}: this CPU lacks {}", missing.join(", "));
        }
    }
    runs
}

/// kdrt's leaf-test paths this CPU has, narrowest first; prints a line for each one skipped.
pub fn kdrt_isas() -> Vec<IsaRun> {
    Isa::ALL
        .into_iter()
        .filter(|isa| {
            let supported = isa.is_supported();
            if !supported {
                println!("skipped: kdrt isa={}: this CPU lacks it", isa.name());
            }
            supported
        })
        .map(|isa| IsaRun::new(isa.name()))
        .collect()
}
