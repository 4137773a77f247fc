//! The instruction-set paths the suite runs on this machine and those it skips, in one list:
//! every test that runs a path per ISA (the C tests, the parity test, the SIMD and packet tests)
//! takes its paths from `kdrt_support::isa`, which this test reports. cargo shows a passing
//! test's output only with `--nocapture`, so `.ci/run` runs this test so, and CI's log names
//! the paths; `KDRT_REQUIRE_ISAS=avx512,avx2` makes this test, and every other one, fail where
//! a listed path is skipped.

use kdrt_support::isa::{REQUIRE_VARIABLE, embree_isas, kdrt_isas, report};

#[test]
fn the_isa_paths_this_cpu_runs_and_those_it_skips() {
    let report = report();
    let required = std::env::var(REQUIRE_VARIABLE).unwrap_or_default();
    println!("ISA paths of this machine ({REQUIRE_VARIABLE}={required:?}):\n{report}");
    // Panic, as every test would, on a required path this CPU lacks.
    let (kdrt, embree) = (kdrt_isas(), embree_isas());
    for (library, runs) in [("kdrt", &kdrt), ("Embree", &embree)] {
        for run in runs {
            let line = format!("{library} isa={}: runs", run.isa);
            assert!(report.lines().any(|l| l.starts_with(&line)), "{line} is missing from the report:\n{report}");
        }
        let listed = report.lines().filter(|l| l.starts_with(&format!("{library} isa="))).count();
        let skipped = report.lines().filter(|l| l.starts_with(&format!("{library} isa=")) && l.contains("skipped"));
        assert_eq!(runs.len() + skipped.count(), listed, "{library}: every path runs or is skipped");
    }
    let names = |runs: &[kdrt_support::isa::IsaRun]| runs.iter().map(|r| r.isa).collect::<Vec<_>>();
    assert!(names(&kdrt).starts_with(&["scalar", "portable"]), "kdrt's portable paths run everywhere");
    #[cfg(target_arch = "x86_64")]
    assert_eq!(names(&embree).first(), Some(&"sse2"), "every x86-64 CPU has SSE2");
}
