//! The `mtrc` binary (`render` and `compile`) on the malformed corpus
//! (`tests/malformed/`): exit
//! status 2, an `error:` line naming the file, no panic, and no output file
//! (nor a temporary one) left behind. Plus the other exit statuses: 0 on
//! success with the file written, 2 on a usage error.
use std::path::{Path, PathBuf};
use std::process::Command;

fn corpus() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../tests/malformed")
}

fn scratch(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("mtrc-cli-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn mtrc(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_mtrc"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn entries(d: &Path) -> Vec<String> {
    std::fs::read_dir(d)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect()
}

#[test]
fn every_malformed_file_exits_2_with_a_clear_error_and_no_output() {
    let dir = scratch("malformed");
    let mut files: Vec<PathBuf> = std::fs::read_dir(corpus())
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    assert!(files.len() >= 30);
    for f in &files {
        let shown = f.display().to_string();
        for (cmd, out) in [
            ("render", "out.png"),
            ("render", "out.svg"),
            ("compile", "out.mtr"),
        ] {
            let out_path = dir.join(out);
            let (code, stdout, stderr) = mtrc(&[cmd, &shown, "-o", out_path.to_str().unwrap()]);
            assert_eq!(code, 2, "{cmd} {shown}: exit {code}, stderr {stderr}");
            assert!(
                stderr.starts_with(&format!("error: {shown}")),
                "{cmd} {shown}: {stderr}"
            );
            assert!(
                stderr.contains("expected")
                    || stderr.contains("unsupported")
                    || stderr.contains("too large"),
                "{stderr}"
            );
            assert!(!stderr.contains("panicked"), "{stderr}");
            assert_eq!(stderr.lines().count(), 1, "one error line: {stderr}");
            assert!(stdout.is_empty());
            assert!(
                entries(&dir).is_empty(),
                "{cmd} {shown} left {:?}",
                entries(&dir)
            );
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_failed_compile_leaves_an_existing_output_untouched() {
    let dir = scratch("keep");
    let map = dir.join("blocked.map");
    std::fs::write(&map, "type octile\nheight 2\nwidth 2\nmap\n@@\n@@\n").unwrap();
    let out = dir.join("old.mtr");
    std::fs::write(&out, b"previous bytes").unwrap();
    let (code, _, stderr) = mtrc(&[
        "compile",
        map.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.starts_with("error: ") && stderr.contains("no free cells"),
        "{stderr}"
    );
    assert_eq!(std::fs::read(&out).unwrap(), b"previous bytes");
    let mut left = entries(&dir);
    left.sort();
    assert_eq!(left, ["blocked.map", "old.mtr"]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn success_usage_and_quiet() {
    let dir = scratch("ok");
    let map =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../maps/external/random-32-32-20.map");
    let out = dir.join("r.png");
    let (code, _, stderr) = mtrc(&["render", map.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stderr.starts_with("Rendered "), "summary line: {stderr}");
    assert!(std::fs::read(&out).unwrap().starts_with(b"\x89PNG"));
    let svg = dir.join("r.svg");
    let (code, _, stderr) = mtrc(&[
        "--quiet",
        "render",
        map.to_str().unwrap(),
        "--layer",
        "grid",
        "-o",
        svg.to_str().unwrap(),
    ]);
    assert_eq!((code, stderr.as_str()), (0, ""));
    assert!(std::fs::read_to_string(&svg).unwrap().starts_with("<svg"));
    assert_eq!(entries(&dir).len(), 2, "{:?}", entries(&dir));
    // Usage errors: exit 2.
    assert_eq!(mtrc(&["render"]).0, 2);
    assert_eq!(mtrc(&["render", map.to_str().unwrap(), "-o", "x.gif"]).0, 2);
    assert_eq!(
        mtrc(&[
            "render",
            map.to_str().unwrap(),
            "--layer",
            "nope",
            "-o",
            "x.png"
        ])
        .0,
        2
    );
    assert_eq!(mtrc(&["--no-such-flag"]).0, 2);
    // Help and version: exit 0, with examples.
    let (code, help, _) = mtrc(&["--help"]);
    assert_eq!(code, 0);
    assert!(help.contains("Examples:"));
    let (code, help, _) = mtrc(&["render", "--help"]);
    assert_eq!(code, 0);
    assert!(help.contains("--layer") && help.contains("Examples:"));
    // An output in a directory that does not exist is a usage error.
    let (code, _, stderr) = mtrc(&["render", map.to_str().unwrap(), "-o", "/no/such/dir/x.png"]);
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.starts_with("error: /no/such/dir/x.png: cannot write: "),
        "{stderr}"
    );
    // A missing input file is bad input too.
    let (code, _, stderr) = mtrc(&["render", "/no/such/map.map", "-o", out.to_str().unwrap()]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.starts_with("error: /no/such/map.map: "), "{stderr}");
    std::fs::remove_dir_all(&dir).unwrap();
}
