//! The `mtrc` binary's conventions, on every subcommand: an output that is
//! an input is refused (exit 2) and the input is untouched, also through a
//! symbolic or a hard link; exit 2 for input and usage problems;
//! `--threads` is bounded; `-q` with `-v` is a usage error; `-o -` writes
//! the file to standard output; every subcommand's `--help` has examples.
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn scratch(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("mtrc-conv-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Runs `mtrc` in `dir`; (status, stdout bytes, stderr).
fn mtrc_in(dir: &Path, args: &[&str]) -> (i32, Vec<u8>, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_mtrc"))
        .current_dir(dir)
        .args(args)
        .stdin(Stdio::null())
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        out.stdout,
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn copy_map(dir: &Path, name: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::copy(root().join("maps").join(name), &p).unwrap();
    p
}

#[test]
fn an_output_that_is_an_input_is_refused_and_the_input_untouched() {
    let d = scratch("self");
    copy_map(&d, "rss.geojson");
    let original = std::fs::read(root().join("maps/rss.geojson")).unwrap();
    std::os::unix::fs::symlink("rss.geojson", d.join("link.geojson")).unwrap();
    std::fs::hard_link(d.join("rss.geojson"), d.join("hard.svg")).unwrap();
    std::fs::hard_link(d.join("rss.geojson"), d.join("hard.mtr")).unwrap();
    let cases: Vec<Vec<&str>> = vec![
        vec!["compile", "rss.geojson", "-o", "rss.geojson"],
        vec!["compile", "rss.geojson", "-o", "./rss.geojson"],
        vec!["compile", "rss.geojson", "-o", "link.geojson"],
        vec!["compile", "link.geojson", "-o", "hard.mtr"],
        vec!["render", "rss.geojson", "-o", "hard.svg"],
        vec![
            "render",
            "rss.geojson",
            "-o",
            "link.geojson",
            "--output-format",
            "svg",
        ],
        vec!["replay", "rss.geojson", "--steps", "5", "-o", "hard.svg"],
    ];
    for args in &cases {
        let (code, _, err) = mtrc_in(&d, args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(
            err.starts_with("error: ") && err.contains("is the input"),
            "{args:?}: {err}"
        );
        assert_eq!(
            std::fs::read(d.join("rss.geojson")).unwrap(),
            original,
            "{args:?} changed the input"
        );
    }
    // experiment: an output file named like an input (`--combine` CSV).
    let out = d.join("exp");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("fig6.csv"), b"not a csv").unwrap();
    let (code, _, err) = mtrc_in(
        &d,
        &[
            "experiment",
            "fig6",
            "--combine",
            "exp/fig6.csv",
            "--out",
            "exp",
        ],
    );
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("is the input"), "{err}");
    assert_eq!(std::fs::read(out.join("fig6.csv")).unwrap(), b"not a csv");
    // Nothing but what we made is in the folder: no temporary files.
    let mut names: Vec<String> = std::fs::read_dir(&d)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    assert_eq!(
        names,
        ["exp", "hard.mtr", "hard.svg", "link.geojson", "rss.geojson"]
    );
}

#[test]
fn input_problems_exit_2() {
    let d = scratch("exit");
    copy_map(&d, "rss.geojson");
    let (code, _, err) = mtrc_in(&d, &["compile", "rss.geojson", "-o", "rss.mtr", "-q"]);
    assert_eq!(code, 0, "{err}");
    // A flock of 1 000 000 targets does not fit the map: bad input.
    let (code, _, err) = mtrc_in(
        &d,
        &[
            "replay",
            "rss.mtr",
            "--targets",
            "1000000",
            "--steps",
            "5",
            "-o",
            "r.svg",
        ],
    );
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("too few"), "{err}");
    // More steps than a run keeps records for: a usage error up front
    // (regression: 4·10⁹ steps asked for 32 GB and aborted).
    for cmd in [
        vec!["replay", "rss.mtr", "--steps", "4000000000", "-o", "r.svg"],
        vec!["replay", "rss.mtr", "--steps", "0", "-o", "r.svg"],
        vec![
            "experiment",
            "fig6",
            "--map",
            "rss.mtr",
            "--steps",
            "1000001",
            "--out",
            "e",
        ],
        vec!["demo", "--steps", "2000000", "--out", "dm"],
    ] {
        let (code, _, err) = mtrc_in(&d, &cmd);
        assert_eq!(code, 2, "{cmd:?}: {err}");
        assert!(err.contains("from 1 to 1000000"), "{cmd:?}: {err}");
    }
    for out in ["r.svg", "e", "dm"] {
        assert!(!d.join(out).exists(), "{out} was written");
    }
    // `--out` naming an existing file: refused before anything runs.
    std::fs::write(d.join("afile"), b"x").unwrap();
    let (code, _, err) = mtrc_in(
        &d,
        &[
            "experiment",
            "fig6",
            "--quick",
            "--map",
            "rss.mtr",
            "--out",
            "afile",
        ],
    );
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("must name a folder"), "{err}");
    assert_eq!(std::fs::read(d.join("afile")).unwrap(), b"x");
    let (code, _, err) = mtrc_in(&d, &["experiment", "fig6", "--out", "-"]);
    assert_eq!(code, 2, "{err}");
    for out in ["afile", "-"] {
        let (code, _, err) = mtrc_in(&d, &["demo", "--out", out]);
        assert_eq!(code, 2, "{err}");
        assert!(err.contains("must name a folder"), "{err}");
    }
    assert_eq!(std::fs::read(d.join("afile")).unwrap(), b"x");
    assert!(!d.join("-").exists());
    // Unknown camera, unknown experiment.
    let (code, _, err) = mtrc_in(
        &d,
        &["replay", "rss.mtr", "--camera", "nope", "-o", "r.svg"],
    );
    assert_eq!(code, 2, "{err}");
    let (code, _, err) = mtrc_in(
        &d,
        &["experiment", "fig99", "--map", "rss.mtr", "--out", "o"],
    );
    assert_eq!(code, 2, "{err}");
}

#[test]
fn threads_are_bounded_and_quiet_verbose_conflict() {
    let d = scratch("threads");
    copy_map(&d, "rss.geojson");
    for cmd in [
        vec!["compile", "rss.geojson", "-o", "x.mtr"],
        vec!["bench", "rss.geojson"],
        vec!["experiment", "fig6", "--quick", "--out", "o"],
    ] {
        for bad in ["0", "100000", "-1", "many"] {
            let mut args = cmd.clone();
            args.extend(["--threads", bad]);
            let (code, _, err) = mtrc_in(&d, &args);
            assert_eq!(code, 2, "{args:?}: {err}");
            assert!(err.starts_with("error: "), "{args:?}: {err}");
            if bad != "-1" {
                assert!(err.contains("from 1 to 512"), "{args:?}: {err}");
            }
        }
    }
    assert!(!d.join("x.mtr").exists());
    let (code, _, err) = mtrc_in(&d, &["-q", "-v", "compile", "rss.geojson", "-o", "x.mtr"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("cannot be used with"), "{err}");
    let (code, _, err) = mtrc_in(&d, &["compile", "rss.geojson", "-o", "x.mtr", "-v", "-q"]);
    assert_eq!(code, 2, "{err}");
    assert!(!d.join("x.mtr").exists());
}

#[test]
fn dash_writes_to_standard_output() {
    let d = scratch("dash");
    copy_map(&d, "rss.geojson");
    // compile: the same bytes as a file, and no file named `-`.
    let (code, _, err) = mtrc_in(&d, &["compile", "rss.geojson", "-o", "rss.mtr"]);
    assert_eq!(code, 0, "{err}");
    let (code, out, err) = mtrc_in(&d, &["compile", "rss.geojson", "-o", "-"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(out, std::fs::read(d.join("rss.mtr")).unwrap());
    assert!(err.contains("free cells"), "statistics go to stderr: {err}");
    // render: the same picture as a file.
    let (code, _, err) = mtrc_in(
        &d,
        &["render", "rss.mtr", "--layer", "overview", "-o", "o.svg"],
    );
    assert_eq!(code, 0, "{err}");
    let (code, out, err) = mtrc_in(
        &d,
        &[
            "render",
            "rss.mtr",
            "--layer",
            "overview",
            "-o",
            "-",
            "--output-format",
            "svg",
        ],
    );
    assert_eq!(code, 0, "{err}");
    assert_eq!(out, std::fs::read(d.join("o.svg")).unwrap());
    let (code, out, err) = mtrc_in(
        &d,
        &["render", "rss.mtr", "-o", "-", "--output-format", "png"],
    );
    assert_eq!(code, 0, "{err}");
    assert!(out.starts_with(b"\x89PNG\r\n\x1a\n"));
    // render without a format for `-`: a usage error.
    let (code, _, err) = mtrc_in(&d, &["render", "rss.mtr", "-o", "-"]);
    assert_eq!(code, 2, "{err}");
    // replay: an SVG on standard output.
    let (code, out, err) = mtrc_in(&d, &["replay", "rss.mtr", "--steps", "20", "-o", "-"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.starts_with(b"<svg"),
        "{}",
        String::from_utf8_lossy(&out[..out.len().min(80)])
    );
    assert!(!d.join("-").exists(), "no file named `-`");
}

#[test]
fn every_subcommand_help_has_examples() {
    let d = scratch("help");
    for cmd in [
        "compile",
        "inspect",
        "render",
        "bench",
        "experiment",
        "replay",
        "demo",
    ] {
        let (code, out, err) = mtrc_in(&d, &[cmd, "--help"]);
        assert_eq!(code, 0, "{cmd}: {err}");
        let out = String::from_utf8(out).unwrap();
        let ex = out
            .split("Examples:")
            .nth(1)
            .unwrap_or_else(|| panic!("{cmd} --help has no examples:\n{out}"));
        assert!(
            ex.lines()
                .any(|l| l.trim_start().starts_with(&format!("mtrc {cmd}"))),
            "{cmd}: {ex}"
        );
    }
    let (_, out, _) = mtrc_in(&d, &["compile", "--help"]);
    assert!(String::from_utf8(out).unwrap().contains(".mesh"));
}

/// A map whose grid the `.mtr` format cannot hold — projected coordinates
/// far from the origin, a cell size below the format's smallest, a grid
/// side above 65536 cells — is refused before it is compiled, with exit 2
/// and a message that names the limit, by every command that compiles a
/// map (regression: `replay` and `experiment` panicked, `compile` exited 1
/// after compiling the whole map).
#[test]
fn a_grid_the_format_cannot_hold_is_refused_before_compiling() {
    let d = scratch("geom");
    // A 60 × 60 unit square with one obstacle, at UTM-like coordinates.
    let (x, y) = (500_000, 5_000_000);
    let ring = |a: i64, b: i64, c: i64, e: i64| {
        format!("[[[{a},{b}],[{c},{b}],[{c},{e}],[{a},{e}],[{a},{b}]]]")
    };
    std::fs::write(
        d.join("utm.geojson"),
        format!(
            r#"{{"type":"FeatureCollection","features":[
{{"type":"Feature","properties":{{"role":"boundary"}},"geometry":{{"type":"Polygon","coordinates":{}}}}},
{{"type":"Feature","properties":{{}},"geometry":{{"type":"Polygon","coordinates":{}}}}}]}}"#,
            ring(x, y, x + 60, y + 60),
            ring(x + 20, y + 20, x + 40, y + 40)
        ),
    )
    .unwrap();
    let mut wide = String::from("type octile\nheight 3\nwidth 65537\nmap\n");
    for _ in 0..3 {
        wide.push_str(&".".repeat(65_537));
        wide.push('\n');
    }
    std::fs::write(d.join("wide.map"), wide).unwrap();
    let small = "type octile\nheight 4\nwidth 6\nmap\n......\n..@@..\n..@@..\n......\n";
    std::fs::write(d.join("small.map"), small).unwrap();
    let far = "more than 65536 cells";
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["compile", "utm.geojson", "-o", "out.mtr"], far),
        (
            vec!["replay", "utm.geojson", "--steps", "5", "-o", "out.svg"],
            far,
        ),
        (
            vec![
                "experiment",
                "fig6",
                "--map",
                "utm.geojson",
                "--quick",
                "--out",
                "exp",
            ],
            far,
        ),
        (
            vec![
                "compile",
                "small.map",
                "--cell-size",
                "1e-30",
                "-o",
                "out.mtr",
            ],
            "below the smallest a .mtr file holds",
        ),
        (
            vec!["compile", "wide.map", "-o", "out.mtr"],
            "at most 65536 cells a side",
        ),
    ];
    for (args, says) in &cases {
        let (code, _, err) = mtrc_in(&d, args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(
            err.starts_with("error: ") && err.contains(says) && !err.contains("panicked"),
            "{args:?}: {err}"
        );
    }
    for out in ["out.mtr", "out.svg", "exp"] {
        assert!(!d.join(out).exists(), "{out} was written");
    }
    // The cell size the message names does fit: the map compiles with it
    // (a box where the corner's rounding at the first size tried misled).
    std::fs::write(
        d.join("far.geojson"),
        format!(
            r#"{{"type":"FeatureCollection","features":[{{"type":"Feature","properties":{{"role":"boundary"}},"geometry":{{"type":"Polygon","coordinates":{}}}}}]}}"#,
            ring(100, 1_133_712, 1_100, 1_134_712)
        ),
    )
    .unwrap();
    let (code, _, err) = mtrc_in(&d, &["compile", "far.geojson", "-o", "far.mtr"]);
    assert_eq!(code, 2, "{err}");
    let size = err
        .split("a cell size of at least ")
        .nth(1)
        .map(str::trim)
        .expect("a cell size named");
    let (code, _, err) = mtrc_in(
        &d,
        &[
            "compile",
            "far.geojson",
            "--cell-size",
            size,
            "-o",
            "far.mtr",
            "-q",
        ],
    );
    assert_eq!(code, 0, "--cell-size {size}: {err}");
    // Reading alone is not refused: a picture of the map needs no file.
    let (code, _, err) = mtrc_in(
        &d,
        &["render", "utm.geojson", "--layer", "map", "-o", "m.svg"],
    );
    assert_eq!(code, 0, "{err}");
    std::fs::remove_dir_all(&d).unwrap();
}

/// An output that is a symbolic link writes the file it names and keeps
/// the link; a named pipe is written to, not replaced by a file
/// (regression: `-o /dev/null` as root replaced the device with a file).
#[test]
fn an_output_link_is_followed_and_a_pipe_is_written_to() {
    let d = scratch("special");
    copy_map(&d, "rss.geojson");
    std::fs::create_dir_all(d.join("real")).unwrap();
    std::os::unix::fs::symlink("real/rss.mtr", d.join("link.mtr")).unwrap();
    let (code, _, err) = mtrc_in(&d, &["compile", "rss.geojson", "-o", "link.mtr", "-q"]);
    assert_eq!(code, 0, "{err}");
    let link = std::fs::symlink_metadata(d.join("link.mtr")).unwrap();
    assert!(link.file_type().is_symlink(), "the link was replaced");
    let (_, direct, _) = mtrc_in(&d, &["compile", "rss.geojson", "-o", "-", "-q"]);
    assert_eq!(std::fs::read(d.join("real/rss.mtr")).unwrap(), direct);
    let fifo = d.join("pipe");
    let made = Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .expect("mkfifo runs");
    assert!(made.success());
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read(fifo).unwrap())
    };
    let (code, _, err) = mtrc_in(&d, &["compile", "rss.geojson", "-o", "pipe", "-q"]);
    assert_eq!(code, 0, "{err}");
    // Before joining: a replaced pipe would leave the reader waiting.
    use std::os::unix::fs::FileTypeExt;
    assert!(
        std::fs::symlink_metadata(&fifo)
            .unwrap()
            .file_type()
            .is_fifo()
    );
    assert_eq!(reader.join().unwrap(), direct);
    // `/dev/stdout` is standard output, as `-` is: the file alone on it,
    // the statistics on stderr (regression: they were mixed into the file).
    let (code, out, err) = mtrc_in(&d, &["compile", "rss.geojson", "-o", "/dev/stdout"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out == direct,
        "{} bytes on stdout, {} expected",
        out.len(),
        direct.len()
    );
    assert!(err.contains("free cells"), "{err}");
    std::fs::remove_dir_all(&d).unwrap();
}

/// Options outside what they can mean are usage errors, a bad map given to
/// `bench` is an error before its table starts, and `--quiet` silences the
/// list of files `experiment` wrote (regressions: `bench --repeat 0` ran
/// "median of 0 compiles", `replay --frames 0` drew one frame, `bench`
/// printed its table header and then failed).
#[test]
fn options_out_of_range_and_quiet_mean_what_they_say() {
    let d = scratch("ranges");
    copy_map(&d, "rss.geojson");
    std::fs::write(d.join("bad.geojson"), b"{").unwrap();
    for cmd in [
        vec!["bench", "rss.geojson", "--repeat", "0"],
        vec!["replay", "rss.geojson", "--frames", "0", "-o", "r.svg"],
    ] {
        let (code, out, err) = mtrc_in(&d, &cmd);
        assert_eq!(code, 2, "{cmd:?}: {err}");
        assert!(
            out.is_empty() && err.starts_with("error: "),
            "{cmd:?}: {err}"
        );
    }
    let (code, out, err) = mtrc_in(
        &d,
        &["bench", "rss.geojson", "bad.geojson", "--repeat", "1"],
    );
    assert_eq!(code, 2, "{err}");
    assert!(out.is_empty(), "{}", String::from_utf8_lossy(&out));
    assert!(err.contains("bad.geojson"), "{err}");
    let exp = [
        "experiment",
        "fig6",
        "--map",
        "rss.geojson",
        "--cameras",
        "mtr",
        "--runs",
        "1",
        "--steps",
        "5",
        "--out",
        "e",
    ];
    let (code, loud, err) = mtrc_in(&d, &exp);
    assert_eq!(code, 0, "{err}");
    assert!(String::from_utf8_lossy(&loud).contains("fig6.csv"));
    let mut quiet = vec!["-q"];
    quiet.extend(exp);
    let (code, out, err) = mtrc_in(&d, &quiet);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.is_empty() && err.is_empty(),
        "{}{err}",
        String::from_utf8_lossy(&out)
    );
    assert!(!d.join("r.svg").exists());
    // A selection that keeps no row of the CSV: an error, nothing written
    // (regression: empty tables and a CSV that --combine then refused).
    let (code, _, err) = mtrc_in(
        &d,
        &[
            "experiment",
            "fig6",
            "--combine",
            "e/fig6.csv",
            "--targets",
            "7",
            "--out",
            "c",
        ],
    );
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("no row"), "{err}");
    assert!(!d.join("c").exists());
    std::fs::remove_dir_all(&d).unwrap();
}
