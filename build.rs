//! Compiles the one C++ file of the library, and looks for the system's Embree 3.
//!
//! `src/capi/callback.cpp` is the frame kdrt calls a host's filters and monitors from, which
//! catches what a C++ host throws (see `src/capi/callback.rs`); it links the C++ runtime. Without
//! a C++ compiler kdrt builds all the same, with `cfg(kdrt_no_cxx)`, and calls them directly (an
//! exception thrown from one then ends the process); the build says so.
//!
//! Embree 3 is used only by the tests and benchmarks: they compare kdrt with it ray by ray and
//! in speed. The library itself never links it.
//!
//! Debian's `libembree-dev` ships no pkg-config file, so the check is the one that matters: the
//! C compiler the tests use compiles and links a call of Embree (`-lembree3`). Where it cannot,
//! the build warns and sets `cfg(kdrt_no_embree)`, so the benchmarks stop at compile time and
//! the C tests that link Embree stop with a message naming what to install, instead of a
//! linker error.

use std::path::PathBuf;

/// What to install, and the command that does it all.
const EMBREE_HINT: &str = "Embree 3 was not found (a C program including <embree3/rtcore.h> and linking -lembree3 \
     does not build): the tests and benchmarks compare kdrt with it. On Debian: apt-get install libembree-dev \
     embree-tools pkg-config, or run ./test, which installs what is missing";

/// Where Debian puts Embree's header: watched once Embree is found, so that removing it reruns
/// this check.
const DEBIAN_EMBREE_HEADER: &str = "/usr/include/embree3/rtcore.h";

/// A file under `OUT_DIR` that is never written. While Embree is missing the script watches it:
/// Cargo reruns a script whose watched file does not exist on every build, so installing Embree
/// is seen at the next build. (Watching the header would not do: a package installs it with its
/// build date, older than the last run, and Cargo would take the old verdict as fresh.)
const NEVER_WRITTEN: &str = "rerun-until-embree-is-found";

/// The probe: the smallest program that needs Embree's header and library.
const PROBE: &str = "#include <embree3/rtcore.h>\nint main(void) { return (int)rtcGetDeviceError(NULL); }\n";

/// The C++ frame host callbacks are called from.
const CALLBACK_FRAME: &str = "src/capi/callback.cpp";

fn main() {
    println!("cargo::rerun-if-changed=build.rs");
    compile_callback_frame();
    println!("cargo::rustc-check-cfg=cfg(kdrt_no_embree)");
    match probe_embree() {
        Ok(()) => println!("cargo::rerun-if-changed={DEBIAN_EMBREE_HEADER}"),
        Err(why) => {
            println!("cargo::warning={EMBREE_HINT} ({why})");
            println!("cargo::rustc-cfg=kdrt_no_embree");
            let never = std::env::var_os("OUT_DIR").map(|out| PathBuf::from(out).join(NEVER_WRITTEN));
            println!("cargo::rerun-if-changed={}", never.unwrap_or_else(|| NEVER_WRITTEN.into()).display());
        }
    }
}

/// Compiles and links [`PROBE`]; the compiler's first line of complaint when it cannot.
fn probe_embree() -> Result<(), String> {
    let out = PathBuf::from(std::env::var_os("OUT_DIR").ok_or("OUT_DIR is not set")?);
    let (source, program) = (out.join("embree_probe.c"), out.join("embree_probe"));
    std::fs::write(&source, PROBE).map_err(|e| format!("writing {}: {e}", source.display()))?;
    let compiler = cc::Build::new().cargo_metadata(false).cargo_warnings(false).get_compiler();
    let output = compiler
        .to_command()
        .arg(&source)
        .arg("-o")
        .arg(&program)
        .arg("-lembree3")
        .output()
        .map_err(|e| format!("cannot run the C compiler: {e}"))?;
    if output.status.success() {
        return Ok(());
    }
    let stderr = String::from_utf8_lossy(&output.stderr);
    Err(stderr.lines().find(|l| l.contains("error")).unwrap_or("the probe failed").trim().to_string())
}

/// Compiles [`CALLBACK_FRAME`] into the library, or sets `cfg(kdrt_no_cxx)` where no C++
/// compiler can.
fn compile_callback_frame() {
    println!("cargo::rustc-check-cfg=cfg(kdrt_no_cxx)");
    println!("cargo::rerun-if-changed={CALLBACK_FRAME}");
    let compiled =
        cc::Build::new().cpp(true).std("c++11").warnings(true).file(CALLBACK_FRAME).try_compile("kdrt_callback");
    if let Err(error) = compiled {
        println!(
            "cargo::warning=kdrt is built without its C++ callback frame ({error}): a C++ exception thrown from a \
             filter or monitor will end the process. Install a C++ compiler (Debian: apt-get install g++) to build it"
        );
        println!("cargo::rustc-cfg=kdrt_no_cxx");
    }
}
