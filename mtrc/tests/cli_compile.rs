//! `mtrc compile` and `mtrc bench` end to end: exit codes, the written .mtr
//! file (decoded back and compared with a library compile), the statistics.
use std::path::PathBuf;
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("mtrc-cli-compile-{}", std::process::id()));
    std::fs::create_dir_all(&d).expect("temp dir");
    d.join(name)
}

#[test]
fn compile_writes_a_decodable_file_and_prints_stats() {
    let map = root().join("maps/external/arena.map");
    let out = tmp("arena.mtr");
    let o = Command::new(env!("CARGO_BIN_EXE_mtrc"))
        .args([
            "compile",
            map.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "--threads",
            "2",
        ])
        .output()
        .expect("run mtrc");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    for key in [
        "free cells",
        "medial-axis nodes",
        "medial-axis edges",
        "MTRs before pruning",
        "dominated removed",
        "MTRs after pruning",
        "coverage",
        "interval entries",
        "time mtrs: expansion",
        "time mtrs: coverage",
        "time mtrs: splits",
    ] {
        assert!(stdout.contains(key), "missing {key:?} in\n{stdout}");
    }
    let bytes = std::fs::read(&out).expect("output written");
    let decoded = mtrc::mtrfile::decode(&bytes).expect("valid .mtr");
    let m = mtrc::read::read_map(&map, &Default::default()).expect("read");
    let c = mtrc::compile::compile(&m, &Default::default()).expect("compile");
    assert_eq!(decoded.mtrs.len(), c.mtrs.len());
    assert_eq!(
        bytes,
        mtrc::mtrfile::to_bytes(&c),
        "CLI and library give the same bytes"
    );
}

#[test]
fn bad_input_exits_2() {
    let out = tmp("never.mtr");
    for args in [
        vec![
            "compile",
            "/nonexistent/map.map",
            "-o",
            out.to_str().unwrap(),
        ],
        vec![
            "compile",
            "maps/disc.geojson",
            "-o",
            out.to_str().unwrap(),
            "--lambda",
            "-1",
        ],
        vec![
            "compile",
            "maps/disc.geojson",
            "-o",
            out.to_str().unwrap(),
            "--threads",
            "0",
        ],
    ] {
        let o = Command::new(env!("CARGO_BIN_EXE_mtrc"))
            .current_dir(root())
            .args(&args)
            .output()
            .expect("run");
        assert_eq!(
            o.status.code(),
            Some(2),
            "{args:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        assert!(String::from_utf8_lossy(&o.stderr).starts_with("error: "));
    }
    assert!(!out.exists());
}

#[test]
fn bench_prints_a_table() {
    let o = Command::new(env!("CARGO_BIN_EXE_mtrc"))
        .current_dir(root())
        .args([
            "bench",
            "maps/external/arena.map",
            "--repeat",
            "1",
            "--threads",
            "1",
        ])
        .output()
        .expect("run");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s = String::from_utf8_lossy(&o.stdout);
    assert!(s.contains("| arena | 49×49 |"), "{s}");
}
