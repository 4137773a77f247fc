//! Links the drop-in under Embree's soname and names the file as Embree's programs look for it.

use std::path::PathBuf;

/// The soname Embree 3's programs are linked against (`objdump -p`: `NEEDED libembree3.so.3`).
const SONAME: &str = "libembree3.so.3";

fn main() {
    println!("cargo:rustc-cdylib-link-arg=-Wl,-soname,{SONAME}");
    // The loader looks for the soname; cargo writes `libembree3.so` beside it in the profile's
    // folder (three levels above OUT_DIR: `<profile>/build/<package>-<hash>/out`), so a link
    // from the soname to it makes `LD_LIBRARY_PATH=<profile folder>` enough. It points at the
    // file this build is about to write.
    let out = PathBuf::from(std::env::var("OUT_DIR").expect("cargo sets OUT_DIR"));
    if let Some(profile) = out.ancestors().nth(3) {
        let link = profile.join(SONAME);
        let _ = std::fs::remove_file(&link);
        if let Err(e) = std::os::unix::fs::symlink("libembree3.so", &link) {
            println!("cargo:warning=could not link {} to libembree3.so: {e}", link.display());
        }
    }
    println!("cargo:rerun-if-changed=build.rs");
}
