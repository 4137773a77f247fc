//! `./install` puts the header, the libraries (`libkdrt.so` under its soname), `kdrt.pc` and
//! the drop-in under a prefix, and `c_examples/` builds against it through pkg-config with its
//! plain Makefile, shared and static, and runs.

use std::path::{Path, PathBuf};
use std::process::Command;

/// The repository.
const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// Runs `command`, failing the test with its output when it fails; its stdout.
fn run(command: &mut Command) -> String {
    let out = command.output().unwrap_or_else(|e| panic!("{command:?} cannot run: {e}"));
    assert!(
        out.status.success(),
        "{command:?} failed:\n{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// A fresh folder.
fn scratch(name: &str) -> PathBuf {
    kdrt_support::dirs::fresh_dir(&format!("install-{name}"))
}

#[test]
fn installs_under_a_prefix_and_the_examples_build_through_pkg_config() {
    let prefix = scratch("prefix");
    // Built in a target folder of its own (see embree3/tests/programs.rs).
    let target = Path::new(ROOT).join("target/nested");
    run(Command::new(Path::new(ROOT).join("install")).arg("--prefix").arg(&prefix).env("CARGO_TARGET_DIR", &target));
    for file in ["include/kdrt.h", "lib/libkdrt.a", "lib/libkdrt.so", "lib/pkgconfig/kdrt.pc"] {
        assert!(prefix.join(file).exists(), "{file} is installed");
    }
    assert!(prefix.join("lib/kdrt-embree3/libembree3.so.3").exists(), "the drop-in is installed");
    let soname = run(Command::new("objdump").arg("-p").arg(prefix.join("lib/libkdrt.so")));
    assert!(soname.contains("SONAME               libkdrt.so.0"), "libkdrt.so has a versioned soname");
    assert!(prefix.join("lib/libkdrt.so.0").exists(), "and the link of that name");

    let pkg_config_path = prefix.join("lib/pkgconfig");
    let flags =
        run(Command::new("pkg-config").args(["--cflags", "--libs", "kdrt"]).env("PKG_CONFIG_PATH", &pkg_config_path));
    assert!(flags.contains("-lkdrt") && flags.contains(&format!("-I{}", prefix.join("include").display())), "{flags}");

    for static_link in [false, true] {
        let build = scratch(if static_link { "static" } else { "shared" });
        for file in ["Makefile", "minimal.c", "render.c"] {
            std::fs::copy(Path::new(ROOT).join("c_examples").join(file), build.join(file)).expect("copied");
        }
        let mut make = Command::new("make");
        make.current_dir(&build).env("PKG_CONFIG_PATH", &pkg_config_path);
        if static_link {
            make.arg("STATIC=1");
        }
        run(&mut make);
        let output = run(Command::new(build.join("minimal")).env("LD_LIBRARY_PATH", prefix.join("lib")));
        assert!(
            output.contains("hit geometry 0") && output.contains("triangle 0"),
            "the example runs ({static_link}): {output}"
        );
        // The renderer draws one triangle lit from the camera.
        std::fs::write(build.join("one.obj"), "v -1 -1 0\nv 1 -1 0\nv 0 1 0\nf 1 2 3\n").expect("written");
        let args = ["one.obj", "one.ppm", "32", "24", "1", "0", "0", "3", "0", "0", "0", "p", "0", "0", "3", "9"];
        let output = run(Command::new(build.join("render"))
            .args(args)
            .current_dir(&build)
            .env("LD_LIBRARY_PATH", prefix.join("lib")));
        assert!(output.contains("triangles 1, lights 1"), "the renderer runs ({static_link}): {output}");
        assert!(build.join("one.ppm").exists(), "and writes its picture");
        let _ = std::fs::remove_dir_all(&build);
    }
    let _ = std::fs::remove_dir_all(&prefix);
}
