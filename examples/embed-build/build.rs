//! Asset-pipeline example: compiles a map into `.mtr` bytes at build time
//! with the `mtrc` library and writes them to `$OUT_DIR/map.mtr`, which
//! `src/main.rs` embeds with `include_bytes!`.
//!
//! The map is `MTR_EMBED_MAP` if set, else the bundled `maps/bars.geojson`.
use mtrc::model::CompileParams;
use std::path::PathBuf;

fn main() {
    let manifest =
        PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").expect("CARGO_MANIFEST_DIR"));
    let map = std::env::var_os("MTR_EMBED_MAP")
        .map(PathBuf::from)
        .unwrap_or_else(|| manifest.join("../../maps/bars.geojson"));
    println!("cargo:rerun-if-changed={}", map.display());
    println!("cargo:rerun-if-env-changed=MTR_EMBED_MAP");
    let bytes = match mtrc::pipeline::compile_file(&map, &CompileParams::default()) {
        Ok(b) => b,
        Err(e) => {
            // A build script reports errors by failing with a message.
            eprintln!("cannot compile {}: {e}", map.display());
            std::process::exit(1);
        }
    };
    let out = PathBuf::from(std::env::var_os("OUT_DIR").expect("OUT_DIR")).join("map.mtr");
    mtrc::fsutil::write_atomic(&out, &bytes).expect("write map.mtr");
}
