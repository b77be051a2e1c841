//! `mtrc render` on a compiled `.mtr` file and on a map compiled in memory:
//! every layer that the input can feed draws (exit 0, a decodable picture
//! of the size the summary line reports); the others are bad input (exit 2).
use std::path::PathBuf;
use std::process::Command;

fn mtrc(args: &[&str]) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_mtrc"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn png_size(p: &std::path::Path) -> (u32, u32) {
    let d = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(p).unwrap()));
    let r = d.read_info().unwrap();
    (r.info().width, r.info().height)
}

#[test]
fn mtr_files_and_maps_render_every_layer_they_hold() {
    let dir = std::env::temp_dir().join(format!("mtrc-cli-render-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let map_path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../maps/external/random-32-32-20.map");
    let map = mtrc::read::read_map(&map_path, &Default::default()).unwrap();
    let compiled = mtrc::compile::compile(&map, &Default::default()).unwrap();
    assert!(!compiled.mtrs.is_empty());
    let mtr = dir.join("r.mtr");
    std::fs::write(&mtr, mtrc::mtrfile::to_bytes(&compiled)).unwrap();
    let m = mtr.to_str().unwrap();
    for layer in ["map", "grid", "mtr", "overview"] {
        let out = dir.join(format!("{layer}.png"));
        let (code, err) = mtrc(&["render", m, "--layer", layer, "-o", out.to_str().unwrap()]);
        assert_eq!(code, 0, "{layer}: {err}");
        let (w, h) = png_size(&out);
        assert!(err.contains(&format!("({w}x{h} px)")), "{err}");
    }
    // A .mtr holds no medial-axis graph; an MTR id past the end is bad input.
    let out = dir.join("bad.png");
    let (code, err) = mtrc(&["render", m, "--layer", "ma", "-o", out.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("needs a medial-axis graph"), "{err}");
    let (code, err) = mtrc(&[
        "render",
        m,
        "--layer",
        "mtr",
        "--mtr",
        "99999",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("expected an MTR id below"), "{err}");
    assert!(!out.exists());
    // A map file compiles in memory for ma / mtr / overview.
    for layer in ["ma", "mtr", "overview"] {
        let out = dir.join(format!("map-{layer}.svg"));
        let (code, err) = mtrc(&[
            "render",
            map_path.to_str().unwrap(),
            "--layer",
            layer,
            "-o",
            out.to_str().unwrap(),
        ]);
        assert_eq!(code, 0, "{layer}: {err}");
        assert!(std::fs::read_to_string(&out).unwrap().contains("</svg>"));
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
