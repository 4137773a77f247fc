//! The C API, tested from C.
//!
//! Each program under `tests/c/` checks one area of the API and ends with a
//! `N passed, M failed` line. Each runs against kdrt. Those that test Embree
//! 3's own semantics also run against the system's Embree, through
//! `tests/c/embree_as_kdrt.h`, which proves that what they hold kdrt to is
//! Embree's behaviour; these runs fail, never skip, without Embree. The tests
//! of bad input run against kdrt only: Debian's Embree aborts on them.
//!
//! Every program runs once per instruction-set path of its library that the
//! CPU has (kdrt's leaf tests; Embree's `isa=` from SSE2 to AVX-512), so an
//! expectation that holds on one path only fails on every machine. A path the
//! CPU lacks is skipped with a line saying so.
//!
//! `cargo test --test c_api embree` runs the Embree half alone.

mod common;

use common::c_program::{Backend, CProgram, run_c_test};

/// A C test run against kdrt and against Embree: `NAME::kdrt`, `NAME::embree`.
macro_rules! kdrt_and_embree {
    ($name:ident, $source:literal) => {
        mod $name {
            use super::*;

            #[test]
            fn kdrt() {
                run_c_test($source, Backend::Kdrt);
            }

            #[test]
            fn embree() {
                run_c_test($source, Backend::Embree);
            }
        }
    };
}

kdrt_and_embree!(api_device, "tests/c/api_device.c");
kdrt_and_embree!(api_scene, "tests/c/api_scene.c");
kdrt_and_embree!(api_buffers, "tests/c/api_buffers.c");
kdrt_and_embree!(api_hit, "tests/c/api_hit.c");
kdrt_and_embree!(api_packets, "tests/c/api_packets.c");
kdrt_and_embree!(api_objects_streams, "tests/c/api_objects_streams.c");
kdrt_and_embree!(api_filters, "tests/c/api_filters.c");
kdrt_and_embree!(api_instances, "tests/c/api_instances.c");
kdrt_and_embree!(header_c, "tests/c/header_c.c");
kdrt_and_embree!(header_cpp, "tests/c/header_cpp.cpp");

mod api_bad_args {
    use super::*;

    #[test]
    fn kdrt() {
        run_c_test("tests/c/api_bad_args.c", Backend::Kdrt);
    }
}

mod api_bad_data {
    use super::*;

    #[test]
    fn kdrt() {
        run_c_test("tests/c/api_bad_data.c", Backend::Kdrt);
    }
}

/// kdrt's builder extension (no Embree twin).
mod api_build_config {
    use super::*;

    #[test]
    fn kdrt() {
        run_c_test("tests/c/api_build_config.c", Backend::Kdrt);
    }
}

/// The example a user copies builds warning-free and finds its triangle.
#[test]
fn minimal_example() {
    let executable = CProgram::new("c_examples/minimal.c", Backend::Kdrt).build();
    let output = executable.run();
    output.assert_success();
    assert!(
        output.stdout.starts_with("hit geometry 0 (attached as 0), triangle 0, at t = 1, u = 0.25, v = 0.25,"),
        "unexpected output from c_examples/minimal.c:\n{}",
        output.stdout
    );
    executable.remove();
}
