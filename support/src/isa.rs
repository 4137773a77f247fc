//! The instruction-set paths a test runs on: every path of kdrt's leaf test this CPU has, and
//! every ISA of Embree's (`isa=` in its device configuration) this CPU has, so that a check
//! holding on one path only fails here, on any machine, not on the next one.
//!
//! Embree takes `isa=` as given and refuses the device (`RTC_ERROR_UNSUPPORTED_CPU`) when the
//! CPU lacks a feature of it, so an ISA is run only when the CPU has all of Embree's features for
//! it (`common/sys/sysinfo.h` of Embree 3.13.5).
//!
//! A path this CPU lacks is skipped, and said on the test's output (which cargo shows only for
//! a failing test, or with `--nocapture`; [`report`] lists them all, and `.ci/run` prints it).
//! [`REQUIRE_VARIABLE`] turns a skip into a failure: `KDRT_REQUIRE_ISAS=avx512,avx2` fails every
//! test that would skip kdrt's or Embree's `avx512` or `avx2` path, so a machine meant to run
//! them cannot pass without running them.

use crate::machine;
use kdrt::Isa;

/// The environment variable listing, comma-separated, the ISA names (kdrt's or Embree's
/// `isa=` names) whose paths must run: one this CPU cannot run fails the test.
pub const REQUIRE_VARIABLE: &str = "KDRT_REQUIRE_ISAS";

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

/// One library's paths on this CPU: each name with `None` when it runs, or why it is skipped.
struct Plan {
    library: &'static str,
    paths: Vec<(&'static str, Option<String>)>,
}

impl Plan {
    fn embree() -> Plan {
        let mut missing: Vec<&str> = Vec::new();
        let paths = EMBREE_ISAS
            .into_iter()
            .map(|(isa, features)| {
                missing.extend(features.iter().copied().filter(|f| !machine::has_feature(f)));
                (isa, (!missing.is_empty()).then(|| format!("this CPU lacks {}", missing.join(", "))))
            })
            .collect();
        Plan { library: "Embree", paths }
    }

    fn kdrt() -> Plan {
        let paths = Isa::ALL.map(|isa| (isa.name(), (!isa.is_supported()).then(|| "this CPU lacks it".to_string())));
        Plan { library: "kdrt", paths: paths.to_vec() }
    }

    /// The names of the paths that run; says each skipped one, and panics on a skipped one
    /// [`REQUIRE_VARIABLE`] lists.
    fn run(&self) -> Vec<&'static str> {
        self.run_requiring(&required())
    }

    /// [`Plan::run`] with the names `required` in place of [`REQUIRE_VARIABLE`]'s.
    fn run_requiring(&self, required: &[String]) -> Vec<&'static str> {
        let mut runs = Vec::new();
        for (isa, skipped) in &self.paths {
            match skipped {
                None => runs.push(*isa),
                Some(why) if required.iter().any(|r| r == isa) => {
                    panic!("{REQUIRE_VARIABLE} requires {} isa={isa}, but {why}", self.library)
                }
                Some(why) => println!("skipped: {} isa={isa}: {why}", self.library),
            }
        }
        runs
    }
}

/// The names [`REQUIRE_VARIABLE`] lists (none when unset); panics on a name that is no ISA of
/// kdrt's or Embree's, so a misspelt requirement cannot pass unseen.
fn required() -> Vec<String> {
    let Some(list) = std::env::var_os(REQUIRE_VARIABLE) else { return Vec::new() };
    let list = list.to_string_lossy();
    let names: Vec<String> = list.split(',').map(str::trim).filter(|s| !s.is_empty()).map(String::from).collect();
    for name in &names {
        let known = Isa::from_name(name).is_some() || EMBREE_ISAS.iter().any(|(isa, _)| isa == name);
        let kdrt = Isa::ALL.map(Isa::name);
        let embree = EMBREE_ISAS.map(|(isa, _)| isa);
        assert!(known, "{REQUIRE_VARIABLE}: {name:?} is no ISA of kdrt's ({kdrt:?}) or Embree's ({embree:?})");
    }
    names
}

/// Embree's ISAs this CPU has, narrowest first; prints a line for each one skipped, and panics
/// on a skipped one [`REQUIRE_VARIABLE`] lists.
pub fn embree_isas() -> Vec<IsaRun> {
    Plan::embree().run().into_iter().map(IsaRun::new).collect()
}

/// kdrt's leaf-test paths this CPU has, narrowest first, as [`embree_isas`].
pub fn kdrt_isas() -> Vec<IsaRun> {
    kdrt_paths().into_iter().map(|isa| IsaRun::new(isa.name())).collect()
}

/// kdrt's leaf-test paths this CPU has, narrowest first, for the Rust tests that set a path on
/// a scene; as [`kdrt_isas`] (a line for each one skipped, a panic on a required one).
pub fn kdrt_paths() -> Vec<Isa> {
    Plan::kdrt().run().into_iter().map(|name| Isa::from_name(name).expect("a kdrt path's own name")).collect()
}

/// Every path of both libraries, a line each: `ran` or `skipped` with the reason, and whether
/// [`REQUIRE_VARIABLE`] requires it. What the suite runs on this machine, for CI's log.
pub fn report() -> String {
    let required = required();
    let mut text = String::new();
    for plan in [Plan::kdrt(), Plan::embree()] {
        for (isa, skipped) in &plan.paths {
            let status = skipped.as_ref().map_or("runs".to_string(), |why| format!("skipped: {why}"));
            let mark = if required.iter().any(|r| r == isa) { " (required)" } else { "" };
            text += &format!("{} isa={isa}: {status}{mark}\n", plan.library);
        }
    }
    text
}

#[cfg(test)]
mod tests {
    use super::Plan;

    fn plan() -> Plan {
        Plan { library: "test", paths: vec![("narrow", None), ("wide", Some("this CPU lacks it".into()))] }
    }

    #[test]
    fn a_skipped_path_is_left_out_unless_required() {
        assert_eq!(plan().run_requiring(&[]), ["narrow"]);
        assert_eq!(plan().run_requiring(&["narrow".into()]), ["narrow"]);
    }

    #[test]
    #[should_panic(expected = "requires test isa=wide, but this CPU lacks it")]
    fn a_required_path_this_cpu_lacks_fails() {
        plan().run_requiring(&["wide".into()]);
    }
}
