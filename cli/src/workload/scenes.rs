//! The repository's test scenes: where they are and how to load one by name.
//!
//! The scenes live in `tests/scenes/NAME.obj.gz` (see `tests/scenes/README.md` for their sources,
//! triangle counts and terms of use).

use std::path::PathBuf;

use super::error::LoadError;
use super::obj::load_obj;
use kdrt::TriangleMesh;

/// The names of the five standard scenes, smallest first.
pub const SCENE_NAMES: [&str; 5] = ["cornell_box", "bunny", "sponza", "sibenik", "dragon"];

/// The file name suffix of a stored scene: `NAME.obj.gz`.
const SCENE_FILE_SUFFIX: &str = ".obj.gz";

/// The folder of the repository's test scenes, `tests/scenes/` at the repository's root (this
/// crate is its folder `cli/`).
///
/// The path is fixed at compile time from `CARGO_MANIFEST_DIR`, so it is valid where the crate
/// was built (tests, benches, the command-line tool run from a checkout), not in an installed copy.
pub fn scene_dir() -> PathBuf {
    let cli = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    cli.parent().expect("the tool's crate is a folder of the repository").join("tests").join("scenes")
}

/// The file of the scene called `name`: `scene_dir()/NAME.obj.gz` (e.g. `"sponza"` gives
/// `tests/scenes/sponza.obj.gz`). The file need not exist; [`load_scene`] reports that.
pub fn scene_path(name: &str) -> PathBuf {
    scene_dir().join(format!("{name}{SCENE_FILE_SUFFIX}"))
}

/// Loads the scene called `name` from [`scene_path`].
///
/// Errors: no such scene file, or it is not a valid gzip-compressed OBJ; the message names the
/// path. Loading the dragon (871,414 triangles) takes about 3 s in a debug build.
pub fn load_scene(name: &str) -> Result<TriangleMesh, LoadError> {
    load_obj(scene_path(name))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scene_names_map_to_gzip_files_in_tests_scenes() {
        let path = scene_path("sponza");
        assert!(path.ends_with("tests/scenes/sponza.obj.gz"), "{}", path.display());
        assert_eq!(path.parent().unwrap(), scene_dir());
    }

    #[test]
    fn unknown_scene_is_an_error_naming_its_path() {
        let error = load_scene("no_such_scene").unwrap_err();
        assert!(error.to_string().contains("no_such_scene.obj.gz"), "{error}");
    }

    /// Triangle counts of the stored scenes, from `tests/scenes/README.md`.
    const TRIANGLE_COUNTS: [(&str, usize); 5] =
        [("cornell_box", 36), ("bunny", 69_451), ("sponza", 76_154), ("sibenik", 75_165), ("dragon", 871_414)];

    fn assert_loads_with_its_triangle_count(name: &str, triangles: usize) {
        let mesh = load_scene(name).unwrap();
        assert_eq!(mesh.triangle_count(), triangles, "{name}");
        let vertices = mesh.positions.len();
        assert!(mesh.indices.iter().flatten().all(|&i| (i as usize) < vertices), "{name}");
    }

    /// Every stored scene (about 4 s for all five in a debug build, mostly the dragon).
    #[test]
    fn every_scene_loads_with_its_triangle_count() {
        for (name, triangles) in TRIANGLE_COUNTS {
            assert_loads_with_its_triangle_count(name, triangles);
        }
    }
}
