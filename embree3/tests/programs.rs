//! Embree 3's own programs (Debian's `embree-tools`, linked against `libembree3.so.3`) run
//! unmodified on the drop-in: each runs once on system Embree and once with
//! `LD_LIBRARY_PATH` pointing at the drop-in, and the two are compared with the programs' own
//! means (the same output; `--compare` of the tutorials against Embree's image). Programs that
//! need what kdrt does not model end with Embree's error callback naming it, never a crash.
//!
//! The drop-in is built here (`cargo build -p kdrt-embree3`, the profile of this test): cargo
//! does not build a cdylib for its package's tests.

use kdrt_cli::workload::{View, load_scene, scene_path};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

/// Where Debian installs Embree 3's library and its programs.
const SYSTEM_LIBRARY: &str = "/usr/lib/x86_64-linux-gnu/libembree3.so.3";
/// The folder of Embree's programs.
const PROGRAMS: &str = "/usr/bin";
/// The tutorials' image size here: small, so the suite stays short.
const TUTORIAL_SIZE: &str = "256";
/// The viewer's image size on the shared scenes.
const VIEWER_SIZE: [&str; 2] = ["512", "384"];

/// The folder holding the built drop-in's soname (`target/<profile>/embree3`), built once per
/// process.
fn drop_in_dir() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        // This test runs from `target/<profile>/deps/`. The drop-in is built in a target folder
        // of its own: built here, kdrt's library with this package's features alone would sit
        // beside the one the other tests were built with, and rustc (doctests) cannot choose.
        let exe = std::env::current_exe().expect("the test's path");
        let profile = exe.parent().and_then(Path::parent).and_then(Path::file_name).expect("target/<profile>/deps");
        let release = profile == "release";
        let target = Path::new(env!("CARGO_MANIFEST_DIR")).join("../target/nested");
        let mut build = Command::new(env!("CARGO"));
        build.args(["build", "-p", "kdrt-embree3", "--target-dir"]).arg(&target);
        build.current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/..")).env_remove("CARGO_TARGET_DIR");
        if release {
            build.arg("--release");
        }
        let profile_dir = target.join(profile);
        let status = build.status().expect("cargo runs");
        assert!(status.success(), "building the drop-in failed: {status}");
        let dir = profile_dir.join("embree3");
        assert!(dir.join("libembree3.so.3").exists(), "the build links embree3/libembree3.so.3 to the library");
        dir
    })
}

/// Runs Embree's `program` with `args` in `dir`, on the drop-in when `on_kdrt`, else on
/// system Embree.
fn run(program: &str, args: &[&str], dir: &Path, on_kdrt: bool) -> Output {
    let mut command = Command::new(Path::new(PROGRAMS).join(program));
    command.args(args).current_dir(dir);
    // cargo's library path for tests holds no Embree (see embree3/Cargo.toml), so without the
    // drop-in's folder the program loads system Embree.
    if on_kdrt {
        command.env("LD_LIBRARY_PATH", drop_in_dir());
    } else {
        command.env_remove("LD_LIBRARY_PATH");
    }
    command.output().unwrap_or_else(|e| panic!("{program} cannot run ({e}): is embree-tools installed?"))
}

/// A fresh folder for one test's files.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("kdrt-embree3-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("a scratch folder");
    dir
}

/// The `rtc` symbols a shared library exports.
fn exported(library: &Path) -> BTreeSet<String> {
    let out = Command::new("objdump").arg("-T").arg(library).output().expect("objdump (binutils) runs");
    assert!(out.status.success(), "objdump -T {}", library.display());
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter(|l| l.contains(".text"))
        .filter_map(|l| l.split_whitespace().last())
        .filter(|s| s.starts_with("rtc"))
        .map(String::from)
        .collect()
}

#[test]
fn the_drop_in_exports_every_symbol_of_embree() {
    let embree = exported(Path::new(SYSTEM_LIBRARY));
    let kdrt = exported(&drop_in_dir().join("libembree3.so.3"));
    assert!(embree.len() >= 100, "system Embree exports {} rtc symbols", embree.len());
    let missing: Vec<_> = embree.difference(&kdrt).collect();
    assert!(missing.is_empty(), "the drop-in lacks {missing:?}");
    let soname = Command::new("objdump").arg("-p").arg(drop_in_dir().join("libembree3.so.3")).output().unwrap();
    assert!(String::from_utf8_lossy(&soname.stdout).contains("SONAME               libembree3.so.3"));
}

#[test]
fn minimal_prints_what_it_prints_on_embree() {
    let dir = scratch("minimal");
    let (embree, kdrt) = (run("minimal", &[], &dir, false), run("minimal", &[], &dir, true));
    assert!(embree.status.success() && kdrt.status.success(), "{kdrt:?}");
    assert!(String::from_utf8_lossy(&kdrt.stdout).contains("Found intersection on geometry 0, primitive 0"));
    assert_eq!(String::from_utf8_lossy(&kdrt.stdout), String::from_utf8_lossy(&embree.stdout));
}

/// Renders with Embree, then on kdrt with `--compare` against Embree's image (the tutorials'
/// own check: it fails the program when too many pixels differ).
fn renders_as_embree_does(program: &str, args: &[&str], dir: &Path) {
    let reference = dir.join(format!("{program}-embree.ppm"));
    let reference = reference.to_str().expect("a UTF-8 path");
    let embree = run(program, &[args, &["-o", reference]].concat(), dir, false);
    assert!(embree.status.success(), "{program} on Embree: {embree:?}");
    let kdrt = run(program, &[args, &["--compare", reference]].concat(), dir, true);
    let said = format!("{}{}", String::from_utf8_lossy(&kdrt.stdout), String::from_utf8_lossy(&kdrt.stderr));
    assert!(
        kdrt.status.success(),
        "{program} {} on kdrt differs from Embree's image or failed: {said}",
        args.join(" ")
    );
}

#[test]
fn triangle_filter_and_instance_tutorials_render_what_embree_renders() {
    let dir = scratch("tutorials");
    let programs =
        ["triangle_geometry", "dynamic_scene", "intersection_filter", "instanced_geometry", "multiscene_geometry"];
    for program in programs {
        renders_as_embree_does(program, &["--size", TUTORIAL_SIZE, TUTORIAL_SIZE], &dir);
    }
}

#[test]
fn the_user_geometry_tutorials_render_what_embree_renders() {
    let dir = scratch("user-geometry");
    let size = ["--size", TUTORIAL_SIZE, TUTORIAL_SIZE];
    // user_geometry's stream modes are compared with its normal mode's image, as Embree's own
    // tests compare them; lazy_geometry commits scenes from inside its intersect callback;
    // voronoi finds the nearest of its points, user primitives of no extent, by point queries.
    renders_as_embree_does("user_geometry", &size, &dir);
    for mode in ["--coherent", "--incoherent"] {
        let kdrt = run(
            "user_geometry",
            &[&size[..], &["--mode", "stream", mode, "--compare", "user_geometry-embree.ppm"]].concat(),
            &dir,
            true,
        );
        let said = format!("{}{}", String::from_utf8_lossy(&kdrt.stdout), String::from_utf8_lossy(&kdrt.stderr));
        assert!(
            kdrt.status.success(),
            "user_geometry --mode stream {mode} on kdrt differs from Embree's image: {said}"
        );
    }
    renders_as_embree_does("lazy_geometry", &size, &dir);
    renders_as_embree_does("voronoi", &size, &dir);
}

/// Writes the shared scene `name` as a plain OBJ in `dir` (Embree's programs read no gzip).
fn unpacked(name: &str, dir: &Path) -> PathBuf {
    let obj = dir.join(format!("{name}.obj"));
    let unzipped = Command::new("gzip").arg("-dc").arg(scene_path(name)).output().expect("gzip runs");
    assert!(unzipped.status.success(), "gzip -dc {name}");
    std::fs::write(&obj, unzipped.stdout).expect("the scene is written");
    obj
}

#[test]
fn the_path_tracer_the_stream_viewer_and_next_hit_render_what_embree_renders() {
    let dir = scratch("scene-tutorials");
    let obj = unpacked("cornell_box", &dir);
    let obj = obj.to_str().expect("a UTF-8 path");
    // next_hit gathers every hit along a ray in passes through a filter, each pass continued
    // at the last hit's t in robust mode: it needs robust mode's interval closed at tnear.
    for program in ["pathtracer", "viewer_stream", "next_hit"] {
        renders_as_embree_does(program, &["-i", obj, "--size", "128", "128"], &dir);
    }
}

/// The shared scenes the viewer renders.
const VIEWER_SCENES: [&str; 5] = ["cornell_box", "sponza", "sibenik", "bunny", "dragon"];

/// The viewer on `scenes`' standard views, with `extra` arguments, against Embree.
fn viewer_renders_as_embree_does(test: &str, scenes: &[&str], extra: &[&str]) {
    let dir = scratch(test);
    for &name in scenes {
        let obj = unpacked(name, &dir);
        let view = View::for_scene(name, &load_scene(name).expect("the scene loads"));
        let (eye, at) = (view.eye.to_array().map(|x| x.to_string()), view.look_at.to_array().map(|x| x.to_string()));
        let fov = view.fov_y_degrees.to_string();
        let mut args = vec!["-i", obj.to_str().expect("a UTF-8 path"), "--size", VIEWER_SIZE[0], VIEWER_SIZE[1]];
        args.extend(["--vp", &eye[0], &eye[1], &eye[2], "--vi", &at[0], &at[1], &at[2], "--fov", &fov]);
        args.extend(extra);
        renders_as_embree_does("viewer", &args, &dir);
    }
}

#[test]
fn the_viewer_renders_the_shared_scenes_as_embree_does() {
    viewer_renders_as_embree_does("viewer", &VIEWER_SCENES, &[]);
}

/// `--convert-triangles-to-quads` makes every mesh a quad mesh (consecutive triangles sharing
/// an edge paired, the rest `v0 v1 v2 v2`), `--convert-triangles-to-triangles-and-quads` some
/// of them: the viewer then traces `RTC_GEOMETRY_TYPE_QUAD`. Its `uv` and `primID` shaders
/// paint the hits' `u`, `v` and primIDs, which differ between a quad and its triangles (the
/// `uv` picture of the quads is not the triangles'), so those hold kdrt to Embree's quad hits.
/// They run on the scenes where the same shader passes on the scene's triangles: elsewhere a
/// ray through an edge or coincident faces reports the other side's IDs and `u`, `v` in a few
/// hundred pixels, on triangles as on quads, which is more than `--compare` allows.
#[test]
fn the_viewer_renders_the_shared_scenes_made_quads_as_embree_does() {
    let quads = "--convert-triangles-to-quads";
    viewer_renders_as_embree_does("viewer-quads", &VIEWER_SCENES, &[quads]);
    let (uv, prim) = (["cornell_box", "bunny", "dragon"], ["sponza", "bunny", "dragon"]);
    viewer_renders_as_embree_does("viewer-quads-uv", &uv, &[quads, "--shader", "uv"]);
    viewer_renders_as_embree_does("viewer-quads-prim", &prim, &[quads, "--shader", "primID"]);
    let mixed = "--convert-triangles-to-triangles-and-quads";
    viewer_renders_as_embree_does("viewer-mixed", &VIEWER_SCENES, &[mixed]);
    viewer_renders_as_embree_does("viewer-mixed-uv", &uv, &[mixed, "--shader", "uv"]);
}

#[test]
fn programs_needing_what_kdrt_does_not_model_end_with_its_error() {
    let dir = scratch("unsupported");
    let programs = [
        ("curve_geometry", "curves"),
        ("point_geometry", "points"),
        ("subdivision_geometry", "subdivision surfaces"),
        ("motion_blur_geometry", "motion blur"),
    ];
    for (program, what) in programs {
        let out = run(program, &["--size", "16", "16", "-o", "out.ppm"], &dir, true);
        let said = format!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
        assert!(out.status.code().is_some(), "{program} was killed by a signal: {said}");
        assert!(said.contains("kdrt does not") && said.contains(what), "{program} should name {what:?}: {said}");
    }
}

/// Embree's `closest_point` tutorial cannot run on kdrt, though kdrt has point queries: it
/// draws its points and lines with point and curve geometries, which kdrt does not model (its
/// meshes, committed before their buffers are set, and its instances through user geometry
/// pass). It ends through the error callback at its point geometry, never with a signal, and
/// never for want of point queries.
#[test]
fn closest_point_ends_with_an_error_that_is_not_point_queries() {
    let dir = scratch("closest-point");
    let out = run("closest_point", &["--size", "16", "16", "-o", "out.ppm"], &dir, true);
    let said = format!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    assert!(out.status.code().is_some(), "closest_point was killed by a signal: {said}");
    assert!(said.contains("Embree: RTC_ERROR"), "closest_point ends through the error callback: {said}");
    assert!(!said.contains("point queries"), "kdrt models point queries: {said}");
    assert!(said.contains("kdrt does not model points"), "closest_point ends at its point geometry: {said}");
}
