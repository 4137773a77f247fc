//! Compiles the C and C++ programs of `tests/c/` and `c_examples/`, links them
//! against kdrt's static library or against the system's Embree 3, runs them
//! and checks what they print.
//!
//! The compiler is found by the `cc` crate, as a build script would find it,
//! but from a test: the target, host and optimisation level are set here
//! instead of coming from Cargo's build-script environment, and `cc` prints no
//! `cargo:` lines. Compiling and linking are run here, so that a failure
//! panics with the compiler's own stderr.
//!
//! Objects and executables go to a directory of their own under
//! `target/<profile>/c-tests/`, named after the program, the backend and the
//! process, so that tests running in parallel never share a file. The
//! directory is removed when the program passes and kept when it fails.

use super::isa;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitStatus, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

/// How long a test program may run before it is killed and the test fails.
const RUN_TIMEOUT: Duration = Duration::from_secs(120);

/// Libraries a Rust `staticlib` needs on the link line after it (Linux).
const RUST_STATICLIB_DEPENDENCIES: &[&str] = &["-lstdc++", "-lpthread", "-ldl", "-lm"];

/// What a C program is built against.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Backend {
    /// kdrt: `include/kdrt.h` and `target/<profile>/libkdrt.a`.
    Kdrt,
    /// The system's Embree 3 through `tests/c/embree_as_kdrt.h`: the program
    /// is compiled with `-DKDRT_TEST_AGAINST_EMBREE` and linked with
    /// `-lembree3`. Fails, never skips, when Embree is not installed.
    Embree,
    /// Both, side by side (the parity harness): `include/kdrt.h`, Embree's own header,
    /// `libkdrt.a` and `-lembree3`.
    KdrtAndEmbree,
}

impl Backend {
    fn name(self) -> &'static str {
        match self {
            Backend::Kdrt => "kdrt",
            Backend::Embree => "embree",
            Backend::KdrtAndEmbree => "kdrt-embree",
        }
    }
}

/// One C (`.c`, compiled as C99) or C++ (`.cpp`, compiled as C++11) source
/// file, compiled with `-Wall -Wextra -Werror`.
#[derive(Clone, Debug)]
pub struct CProgram {
    source: PathBuf,
    backend: Backend,
    cpp: bool,
    opt_level: u32,
    c_standard: &'static str,
}

/// A built program, in its own directory.
#[derive(Debug)]
pub struct Executable {
    path: PathBuf,
    dir: PathBuf,
}

/// What a program did when it ran.
#[derive(Debug)]
pub struct RunOutput {
    pub command: String,
    pub status: ExitStatus,
    pub stdout: String,
    pub stderr: String,
}

impl CProgram {
    /// `source` is relative to the crate root, e.g. `"tests/c/api_hit.c"`.
    pub fn new(source: &str, backend: Backend) -> CProgram {
        let source = crate_root().join(source);
        assert!(source.is_file(), "no C source at {}", source.display());
        let cpp = source.extension().is_some_and(|e| e == "cpp");
        CProgram { source, backend, cpp, opt_level: 0, c_standard: "c99" }
    }

    /// Compiles with `-O2` (for programs that trace millions of rays).
    pub fn optimised(mut self) -> CProgram {
        self.opt_level = 2;
        self
    }

    /// Compiles C sources as `standard` (e.g. `"c11"`) instead of C99.
    pub fn c_standard(mut self, standard: &'static str) -> CProgram {
        self.c_standard = standard;
        self
    }

    /// Compiles and links the program. Panics with the compiler's or the
    /// linker's output when either fails.
    pub fn build(&self) -> Executable {
        if cfg!(kdrt_no_embree) && self.backend != Backend::Kdrt {
            panic!(
                "{} runs against Embree 3, which the C compiler could not find when kdrt was built: on Debian, \
                 apt-get install libembree-dev embree-tools pkg-config (or run ./test, which installs what is \
                 missing)",
                self.source.display()
            );
        }
        let stem = self.source.file_stem().expect("a source file name").to_string_lossy();
        let dir = unique_dir(&format!("{stem}-{}", self.backend.name()));
        let object = dir.join(format!("{stem}.o"));
        let path = dir.join(stem.as_ref());

        let mut compile = self.compiler().to_command();
        compile.arg("-c").arg(&self.source).arg("-o").arg(&object);
        self.run_tool("compiling", compile);

        let mut link = self.compiler().to_command();
        link.arg(&object).arg("-o").arg(&path);
        if self.backend != Backend::Embree {
            link.arg(kdrt_static_library());
            link.args(RUST_STATICLIB_DEPENDENCIES);
        }
        if self.backend != Backend::Kdrt {
            link.args(["-lembree3", "-lm"]);
        }
        self.run_tool("linking", link);
        Executable { path, dir }
    }

    fn compiler(&self) -> cc::Tool {
        let host = host_triple();
        let mut build = cc::Build::new();
        build
            .target(&host)
            .host(&host)
            .opt_level(self.opt_level)
            .debug(true)
            .cargo_metadata(false)
            .cargo_warnings(false)
            .emit_rerun_if_env_changed(false)
            .cpp(self.cpp)
            .std(if self.cpp { "c++11" } else { self.c_standard })
            .warnings(true)
            .extra_warnings(true)
            .warnings_into_errors(true);
        match self.backend {
            Backend::Kdrt | Backend::KdrtAndEmbree => {
                build.include(crate_root().join("include"));
            }
            Backend::Embree => {
                build.define("KDRT_TEST_AGAINST_EMBREE", None);
            }
        }
        build.get_compiler()
    }

    fn run_tool(&self, what: &str, mut command: Command) {
        let shown = show(&command);
        let output = command
            .output()
            .unwrap_or_else(|e| panic!("{what} {}: cannot run the compiler: {e}\n{shown}", self.source.display()));
        if !output.status.success() {
            let hint = match self.backend {
                Backend::Kdrt => "kdrt's header is include/kdrt.h and its library target/<profile>/libkdrt.a",
                Backend::Embree | Backend::KdrtAndEmbree => {
                    "these tests need Embree 3 (Debian: apt-get install libembree-dev)"
                }
            };
            panic!(
                "{what} {} failed ({}); {hint}\n--- command\n{shown}\n--- stderr\n{}--- stdout\n{}",
                self.source.display(),
                output.status,
                String::from_utf8_lossy(&output.stderr),
                String::from_utf8_lossy(&output.stdout),
            );
        }
    }
}

impl Executable {
    /// Runs the program, killing it after [`RUN_TIMEOUT`].
    pub fn run(&self) -> RunOutput {
        self.run_with_args(&[])
    }

    /// Runs the program with `args`, killing it after [`RUN_TIMEOUT`].
    pub fn run_with_args(&self, args: &[&std::ffi::OsStr]) -> RunOutput {
        self.run_with(args, &[])
    }

    /// Runs the program with `args` and the environment variables `env` added, killing it
    /// after [`RUN_TIMEOUT`].
    pub fn run_with(&self, args: &[&std::ffi::OsStr], env: &[(&str, &str)]) -> RunOutput {
        let shown_env: String = env.iter().map(|(key, value)| format!("{key}={value} ")).collect();
        let command = format!("{shown_env}{}", self.path.display());
        let mut child = Command::new(&self.path)
            .args(args)
            .envs(env.iter().copied())
            .current_dir(&self.dir)
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap_or_else(|e| panic!("cannot start {command}: {e}"));
        let deadline = Instant::now() + RUN_TIMEOUT;
        while child.try_wait().expect("waiting for the test program").is_none() {
            if Instant::now() > deadline {
                let _ = child.kill();
                let output = child.wait_with_output().expect("collecting the killed program's output");
                panic!(
                    "{command} ran longer than {RUN_TIMEOUT:?} and was killed\n--- stdout\n{}",
                    String::from_utf8_lossy(&output.stdout)
                );
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        let output = child.wait_with_output().expect("collecting the program's output");
        RunOutput {
            command,
            status: output.status,
            stdout: String::from_utf8_lossy(&output.stdout).into_owned(),
            stderr: String::from_utf8_lossy(&output.stderr).into_owned(),
        }
    }

    /// Removes the program's directory.
    pub fn remove(self) {
        let _ = fs::remove_dir_all(&self.dir);
    }
}

impl RunOutput {
    /// Panics, showing everything the program printed, unless it exited 0.
    pub fn assert_success(&self) {
        if !self.status.success() {
            self.fail(&format!("exited with {}", self.status));
        }
    }

    /// Panics unless the program exited 0 and its last line is the check
    /// summary `N passed, 0 failed` with N > 0.
    pub fn assert_all_checks_passed(&self) {
        self.assert_success();
        match self.stdout.lines().rev().find(|l| !l.trim().is_empty()).and_then(parse_summary) {
            Some((passed, 0)) if passed > 0 => {}
            Some((passed, failed)) => self.fail(&format!("reported {passed} passed, {failed} failed")),
            None => self.fail("did not end with an `N passed, M failed` line"),
        }
    }

    fn fail(&self, what: &str) -> ! {
        panic!("{} {what}\n--- stdout\n{}--- stderr\n{}", self.command, self.stdout, self.stderr);
    }
}

/// The environment variable naming the device configuration of a C test's run (read by
/// `new_test_device` in `tests/c/check.h`).
pub const TEST_DEVICE_CONFIG_VARIABLE: &str = "KDRT_TEST_DEVICE_CONFIG";

/// Builds `source` against `backend` (kdrt or Embree), runs it once per instruction-set path
/// of that library this CPU has ([`isa::kdrt_isas`], [`isa::embree_isas`]), each run's device
/// forced onto its path, asserts that every check of every run passed, and removes its
/// directory.
pub fn run_c_test(source: &str, backend: Backend) {
    let runs = match backend {
        Backend::Kdrt => isa::kdrt_isas(),
        Backend::Embree => isa::embree_isas(),
        Backend::KdrtAndEmbree => panic!("a C test runs against one library"),
    };
    assert!(!runs.is_empty(), "no instruction-set path of {backend:?} to run {source} on");
    let executable = CProgram::new(source, backend).build();
    for run in &runs {
        let output = executable.run_with(&[], &[(TEST_DEVICE_CONFIG_VARIABLE, &run.config)]);
        output.assert_all_checks_passed();
        println!("{source} on {backend:?} isa={}: {}", run.isa, output.stdout.lines().last().unwrap_or(""));
    }
    executable.remove();
}

/// The program and its arguments, without the environment `cc` sets.
fn show(command: &Command) -> String {
    std::iter::once(command.get_program())
        .chain(command.get_args())
        .map(|a| a.to_string_lossy().into_owned())
        .collect::<Vec<_>>()
        .join(" ")
}

/// `"12 passed, 0 failed"` -> `Some((12, 0))`.
fn parse_summary(line: &str) -> Option<(u32, u32)> {
    let (passed, failed) = line.trim().split_once(", ")?;
    let passed = passed.strip_suffix(" passed")?.parse().ok()?;
    let failed = failed.strip_suffix(" failed")?.parse().ok()?;
    Some((passed, failed))
}

fn crate_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// `target/<profile>/`: the test executable is `target/<profile>/deps/NAME-HASH`.
fn profile_dir() -> PathBuf {
    let exe = std::env::current_exe().expect("the test executable's path");
    exe.parent()
        .and_then(Path::parent)
        .unwrap_or_else(|| panic!("{} is not in target/<profile>/deps/", exe.display()))
        .to_path_buf()
}

/// kdrt's static library as built for this test run. `cargo test` writes it
/// to `target/<profile>/deps/` (only `cargo build` copies it up to
/// `target/<profile>/`), so that copy, always the current one, comes first.
fn kdrt_static_library() -> PathBuf {
    let profile = profile_dir();
    let candidates = [profile.join("deps").join("libkdrt.a"), profile.join("libkdrt.a")];
    candidates.iter().find(|p| p.is_file()).cloned().unwrap_or_else(|| {
        panic!(
            "libkdrt.a is in neither {} nor {}: Cargo builds it with the tests, since Cargo.toml \
             lists the `staticlib` crate type",
            candidates[0].display(),
            candidates[1].display()
        )
    })
}

/// A fresh directory `target/<profile>/c-tests/<name>-<pid>-<n>`.
fn unique_dir(name: &str) -> PathBuf {
    static COUNTER: AtomicUsize = AtomicUsize::new(0);
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let dir = profile_dir().join("c-tests").join(format!("{name}-{}-{n}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("cannot create {}: {e}", dir.display()));
    dir
}

/// The triple of the machine the tests run on, for `cc`.
fn host_triple() -> String {
    let arch = std::env::consts::ARCH;
    match std::env::consts::OS {
        "linux" => format!("{arch}-unknown-linux-gnu"),
        "macos" => format!("{arch}-apple-darwin"),
        os => panic!("the C tests know no target triple for {arch} {os}"),
    }
}
