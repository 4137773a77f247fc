//! Links the drop-in under Embree's soname and names the file as Embree's programs look for it.

use std::path::PathBuf;

/// The soname Embree 3's programs are linked against (`objdump -p`: `NEEDED libembree3.so.3`).
const SONAME: &str = "libembree3.so.3";
/// The file cargo writes (the library's name in Cargo.toml).
const ARTIFACT: &str = "libkdrt_embree3.so";
/// The folder, inside the profile's, that holds the soname link: `LD_LIBRARY_PATH` points here.
/// A folder of its own, so that the library path cargo gives tests and benchmarks (the profile
/// folder and `deps/`) never finds it in place of system Embree.
const FOLDER: &str = "embree3";

fn main() {
    println!("cargo:rustc-cdylib-link-arg=-Wl,-soname,{SONAME}");
    // cargo writes the library in the profile's folder, three levels above OUT_DIR
    // (`<profile>/build/<package>-<hash>/out`); the link points at the file this build is
    // about to write.
    let out = PathBuf::from(std::env::var("OUT_DIR").expect("cargo sets OUT_DIR"));
    if let Some(profile) = out.ancestors().nth(3) {
        let folder = profile.join(FOLDER);
        let link = folder.join(SONAME);
        let made = std::fs::create_dir_all(&folder).and_then(|()| {
            let _ = std::fs::remove_file(&link);
            std::os::unix::fs::symlink(format!("../{ARTIFACT}"), &link)
        });
        if let Err(e) = made {
            println!("cargo:warning=could not link {} to {ARTIFACT}: {e}", link.display());
        }
    }
    println!("cargo:rerun-if-changed=build.rs");
}
