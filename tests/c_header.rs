//! The committed C header `crates/lmc-c/include/lmc.h` is what cbindgen (the pinned 0.29.4,
//! `crates/lmc-c/cbindgen.toml`) makes of the C library's source today. After changing the
//! C API, rewrite it with `LMC_BLESS=1 cargo test --test c_header` (or
//! `scripts/c-library.sh --bless`) and commit it.
use std::path::Path;

#[test]
fn the_committed_c_header_is_cbindgens_output() {
    let krate = Path::new(env!("CARGO_MANIFEST_DIR")).join("crates/lmc-c");
    let config = cbindgen::Config::from_file(krate.join("cbindgen.toml")).unwrap();
    let mut fresh = Vec::new();
    cbindgen::Builder::new()
        .with_config(config)
        .with_src(krate.join("src/lib.rs"))
        .generate()
        .expect("cbindgen parses the C library's source")
        .write(&mut fresh);
    let path = krate.join("include/lmc.h");
    if std::env::var_os("LMC_BLESS").is_some() {
        std::fs::write(&path, &fresh).unwrap();
    }
    let committed = std::fs::read(&path).unwrap_or_default();
    assert!(
        committed == fresh,
        "{} differs from cbindgen's output: run `LMC_BLESS=1 cargo test --test c_header` and commit it",
        path.display()
    );
}
