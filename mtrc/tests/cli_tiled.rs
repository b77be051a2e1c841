//! The `mtrc` binary on Tiled levels and on GeoJSON without a boundary:
//! `compile` and `render` of a real level (exit 0, a file written), the
//! `--tiled-layer` option, and refusals (exit 2, `error:` with line:column,
//! nothing written). Needs the shared Tiled levels (`../shared/maps/tiled`,
//! present in CI); fails saying so where they are missing.
use std::path::PathBuf;
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn tiled() -> PathBuf {
    let d = root().join("../shared/maps/tiled");
    assert!(
        d.is_dir(),
        "the shared Tiled levels are missing: expected them at {} (CI has them at ../shared)",
        d.display()
    );
    d
}

fn scratch(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("mtrc-cli-tiled-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn mtrc(args: &[&str]) -> (i32, String, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_mtrc"))
        .args(args)
        .output()
        .unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

#[test]
fn a_tiled_level_compiles_and_renders() {
    let d = scratch("ok");
    let map = tiled().join("mikewesthad-phaser-3-tilemaps/tuxemon-town.json");
    let out = d.join("town.mtr");
    let (rc, _, err) = mtrc(&[
        "compile",
        map.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(rc, 0, "{err}");
    let bytes = std::fs::read(&out).unwrap();
    let c = mtrc::mtrfile::decode(&bytes).unwrap();
    assert_eq!((c.grid.width, c.grid.height), (40, 40));
    let lib = mtrc::read::read_map(&map, &Default::default()).unwrap();
    assert_eq!(c.grid.blocked, lib.grid.blocked);
    let png = d.join("town.png");
    let (rc, _, err) = mtrc(&["render", map.to_str().unwrap(), "-o", png.to_str().unwrap()]);
    assert_eq!(rc, 0, "{err}");
    assert!(std::fs::read(&png).unwrap().starts_with(b"\x89PNG"));
    let _ = std::fs::remove_dir_all(d);
}

#[test]
fn tiled_layer_chooses_the_blocking_layers() {
    let d = scratch("layer");
    let map = tiled().join("mapeditor-tiled-examples/rpg/island.tmx");
    let out = d.join("island.mtr");
    let m = map.to_str().unwrap();
    let o = out.to_str().unwrap();
    let (rc, _, err) = mtrc(&["compile", m, "-o", o]);
    assert_eq!(rc, 2, "{err}");
    assert!(
        err.contains("no blocking layer") && err.contains("--tiled-layer NAME"),
        "{err}"
    );
    assert!(!out.exists());
    let (rc, _, err) = mtrc(&[
        "compile",
        m,
        "--tiled-layer",
        "Fringe",
        "--tiled-layer",
        "Objects",
        "-o",
        o,
    ]);
    assert_eq!(rc, 0, "{err}");
    assert!(out.exists());
    let _ = std::fs::remove_dir_all(d);
}

#[test]
fn a_malformed_level_exits_2_naming_line_and_column() {
    let d = scratch("bad");
    let f = d.join("bad.tmx");
    let line2 =
        r#"<map orientation="orthogonal" width="2" height="2" tilewidth="16" tileheight="x"/>"#;
    std::fs::write(&f, format!("<?xml version=\"1.0\"?>\n{line2}\n")).unwrap();
    // The value's column, counted from the text itself (1-based).
    let col = line2.find("\"x\"").unwrap() + 2;
    let out = d.join("bad.mtr");
    let (rc, _, err) = mtrc(&["compile", f.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert_eq!(rc, 2, "{err}");
    assert!(
        err.contains(&format!(
            "bad.tmx:2:{col}: attribute 'tileheight': expected a number, found \"x\""
        )),
        "{err}"
    );
    assert!(!out.exists());
    let _ = std::fs::remove_dir_all(d);
}

#[test]
fn geojson_without_boundary_is_refused_or_bounded_with_a_warning() {
    let d = scratch("geo");
    let f = d.join("nob.geojson");
    std::fs::write(
        &f,
        r#"{"type":"FeatureCollection","features":[{"type":"Feature","properties":{},"geometry":{"type":"Polygon","coordinates":[[[4,4],[6,4],[6,6],[4,6],[4,4]]]}}]}"#,
    )
    .unwrap();
    let out = d.join("nob.mtr");
    let (fs, os) = (f.to_str().unwrap(), out.to_str().unwrap());
    let (rc, _, err) = mtrc(&["compile", fs, "-o", os, "--cell-size", "0.25"]);
    assert_eq!(rc, 2, "{err}");
    assert!(
        err.contains(r#""role": "boundary""#) && err.contains("--boundary bbox"),
        "{err}"
    );
    assert!(!out.exists());
    let (rc, _, err) = mtrc(&[
        "compile",
        fs,
        "-o",
        os,
        "--cell-size",
        "0.25",
        "--boundary",
        "bbox",
    ]);
    assert_eq!(rc, 0, "{err}");
    assert!(
        err.contains("warning:") && err.contains("no boundary feature"),
        "{err}"
    );
    assert!(out.exists());
    let _ = std::fs::remove_dir_all(d);
}
