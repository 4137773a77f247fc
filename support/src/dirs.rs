//! Scratch folders for the tests.

use std::path::{Path, PathBuf};
use std::time::{SystemTime, UNIX_EPOCH};

/// A new, empty folder `kdrt-<label>-<pid>-<nanos>` under `parent` (a test's
/// `env!("CARGO_TARGET_TMPDIR")`, or [`std::env::temp_dir`]): unique to this process and call,
/// so tests running side by side never share one. Panics, naming it, when it cannot be made.
pub fn fresh_dir_in(parent: &Path, label: &str) -> PathBuf {
    let nanos = SystemTime::now().duration_since(UNIX_EPOCH).map_or(0, |d| d.as_nanos());
    let dir = parent.join(format!("kdrt-{label}-{}-{nanos}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    dir
}

/// [`fresh_dir_in`] the system's temporary directory.
pub fn fresh_dir(label: &str) -> PathBuf {
    fresh_dir_in(&std::env::temp_dir(), label)
}
