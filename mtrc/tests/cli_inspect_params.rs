//! `mtrc inspect` shows the compile parameters stored in the file (text and
//! `--json`), and refuses a version-1 file with a message that says to
//! recompile (exit 2).
use std::path::PathBuf;
use std::process::Command;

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
fn inspect_shows_lambda_and_cell_size_and_refuses_version_1() {
    let d = std::env::temp_dir().join(format!("mtrc-cli-params-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    let map = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../maps/external/arena.map");
    let out = d.join("arena.mtr");
    let o = out.to_str().unwrap();
    let args = [
        "compile",
        map.to_str().unwrap(),
        "-o",
        o,
        "--lambda",
        "2.5",
        "--cell-size",
        "0.5",
    ];
    let (rc, _, err) = mtrc(&args);
    assert_eq!(rc, 0, "{err}");
    let (rc, text, err) = mtrc(&["inspect", o]);
    assert_eq!(rc, 0, "{err}");
    assert!(text.contains("file: .mtr version 2"), "{text}");
    assert!(
        text.contains("compile parameters: lambda 2.5, cell size 0.5 (params hash "),
        "{text}"
    );
    let (rc, json, err) = mtrc(&["inspect", "--json", o]);
    assert_eq!(rc, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(v["params"]["lambda"], 2.5);
    assert_eq!(v["params"]["cell_size"], 0.5);
    // The same file marked version 1: refused, saying what to do.
    let mut b = std::fs::read(&out).unwrap();
    b[8..12].copy_from_slice(&1u32.to_le_bytes());
    let old = d.join("old.mtr");
    std::fs::write(&old, &b).unwrap();
    let (rc, _, err) = mtrc(&["inspect", old.to_str().unwrap()]);
    assert_eq!(rc, 2, "{err}");
    assert!(
        err.contains("format version 1") && err.contains("recompile"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(d);
}
