//! `include/kdrt.h` is exactly what cbindgen generates from `src/capi`.
//!
//! Run with `KDRT_UPDATE_HEADER=1` to rewrite the committed header after changing the API.

use std::path::Path;

#[test]
fn committed_header_matches_cbindgen() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let config = cbindgen::Config::from_file(root.join("cbindgen.toml")).expect("cbindgen.toml parses");
    let generated = cbindgen::Builder::new()
        .with_crate(root)
        .with_config(config)
        .generate()
        .expect("cbindgen generates the header");
    let mut bytes = Vec::new();
    generated.write(&mut bytes);
    let fresh = String::from_utf8(bytes).expect("the header is UTF-8");
    let path = root.join("include/kdrt.h");
    if std::env::var_os("KDRT_UPDATE_HEADER").is_some() {
        std::fs::write(&path, &fresh).expect("include/kdrt.h is writable");
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        committed == fresh,
        "include/kdrt.h differs from what cbindgen generates; run `KDRT_UPDATE_HEADER=1 cargo test --test header` and commit it"
    );
}
