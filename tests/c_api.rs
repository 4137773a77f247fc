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
kdrt_and_embree!(api_dynamic, "tests/c/api_dynamic.c");
kdrt_and_embree!(api_quads, "tests/c/api_quads.c");
kdrt_and_embree!(header_c, "tests/c/header_c.c");
kdrt_and_embree!(header_cpp, "tests/c/header_cpp.cpp");
kdrt_and_embree!(api_exceptions, "tests/c/api_exceptions.cpp");
kdrt_and_embree!(api_user_geometry, "tests/c/api_user_geometry.c");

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

/// kdrt's queries from a leaf (no Embree twin).
mod api_leaf_start {
    use super::*;

    #[test]
    fn kdrt() {
        run_c_test("tests/c/api_leaf_start.c", Backend::Kdrt);
    }
}

/// `program` (`c_examples/render.c`, built against one library) on `scene`'s standard view at
/// `width x height`, lit by the view's light and a spotlight from near the eye: the picture
/// (binary PPM) and what it printed.
fn render_example(
    program: &common::c_program::Executable,
    scene: &str,
    (width, height): (u32, u32),
) -> (Vec<u8>, String) {
    use kdrt_cli::workload::{View, load_scene};
    let mesh = load_scene(scene).unwrap();
    let dir = kdrt_support::dirs::fresh_dir(&format!("render-c-{scene}"));
    let obj = dir.join(format!("{scene}.obj"));
    let mut text = String::new();
    for p in &mesh.positions {
        text += &format!("v {} {} {}\n", p[0], p[1], p[2]);
    }
    for t in &mesh.indices {
        text += &format!("f {} {} {}\n", t[0] + 1, t[1] + 1, t[2] + 1);
    }
    std::fs::write(&obj, text).unwrap();
    let view = View::for_scene(scene, &mesh);
    let (eye, at, light) = (view.eye, view.look_at, view.light);
    let intensity = (light - at).length_squared();
    let spot = (eye + (light - eye) * 0.25, at - eye);
    let out = dir.join(format!("{scene}.ppm"));
    let numbers = [width as f32, height as f32, 2.0, eye.x, eye.y, eye.z, at.x, at.y, at.z];
    let mut args: Vec<String> = vec![obj.display().to_string(), out.display().to_string()];
    args.extend(numbers.iter().map(|n| n.to_string()));
    args.extend(["p".into(), light.x.to_string(), light.y.to_string(), light.z.to_string(), intensity.to_string()]);
    let (p, d) = spot;
    args.extend(["s", &p.x.to_string(), &p.y.to_string(), &p.z.to_string()].map(String::from));
    args.extend([d.x, d.y, d.z, 12.0, 0.5 * intensity].map(|n| n.to_string()));
    let args: Vec<&std::ffi::OsStr> = args.iter().map(std::ffi::OsStr::new).collect();
    let output = program.run_with_args(&args);
    output.assert_success();
    let picture = std::fs::read(&out).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    (picture, output.stdout)
}

/// The C renderer draws the same pictures on kdrt and on Embree (the same source, built against
/// each): grey levels within a few steps, but for the few pixels where the libraries' rounding
/// puts an edge or a shadow's border on another side.
#[test]
fn render_example_draws_the_same_pictures_on_kdrt_and_embree() {
    let kdrt = CProgram::new("c_examples/render.c", Backend::Kdrt).optimised().build();
    let embree = CProgram::new("c_examples/render.c", Backend::Embree).optimised().build();
    let size = (160, 120);
    for scene in ["cornell_box", "bunny", "sponza", "sibenik"] {
        let (ours, printed) = render_example(&kdrt, scene, size);
        let (theirs, _) = render_example(&embree, scene, size);
        assert!(printed.contains("Mrays/s"), "{printed}");
        assert_eq!(ours.len(), theirs.len(), "{scene}: the pictures' sizes");
        let header = b"P6\n160 120\n255\n".len();
        let pixels = ours[header..].chunks(3).zip(theirs[header..].chunks(3));
        let differing = pixels.filter(|(a, b)| a[0].abs_diff(b[0]) > 4).count();
        let lit = ours[header..].iter().step_by(3).filter(|&&g| g > 40).count();
        assert!(lit > 160 * 120 / 10, "{scene}: only {lit} pixels lit");
        assert!(differing * 100 <= 160 * 120, "{scene}: {differing} of {} pixels differ", 160 * 120);
    }
    kdrt.remove();
    embree.remove();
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
