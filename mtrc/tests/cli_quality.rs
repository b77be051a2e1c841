//! `mtrc compile` refuses a useless result and warns about doubtful ones;
//! cell-size trouble gets numbers that work and hints that fit the input.
//!
//! Oracles: coverage is recounted from the written `.mtr` through the
//! runtime's loader; the smallest cell size is checked by counting the grid
//! at it and at 1% less; the suggested one is compiled and its grid read
//! back from the statistics.
mod common;

use common::mtrc_in;
use std::path::{Path, PathBuf};

fn scratch(tag: &str) -> PathBuf {
    common::scratch("quality", tag)
}

fn grid_map(rows: &[&str]) -> String {
    format!(
        "type octile\nheight {}\nwidth {}\nmap\n{}\n",
        rows.len(),
        rows[0].len(),
        rows.join("\n")
    )
}

/// Covered share of the free cells of a `.mtr` file, counted through the loader.
fn coverage_of(p: &Path) -> f64 {
    let b = std::fs::read(p).unwrap();
    let m = mtr_runtime::MtrMap::from_bytes(&b).unwrap();
    let cells = m.width() * m.height();
    let free = (0..cells).filter(|&c| m.is_free(c)).count();
    let covered = (0..cells)
        .filter(|&c| m.is_free(c) && m.entries(c).next().is_some())
        .count();
    covered as f64 / free as f64
}

#[test]
fn no_mtr_is_a_failure_whatever_the_floor() {
    let d = scratch("none");
    std::fs::write(d.join("one.map"), grid_map(&["@@@", "@.@", "@@@"])).unwrap();
    for floor in ["95", "0"] {
        let (code, _, err) = mtrc_in(
            &d,
            &[
                "compile",
                "one.map",
                "-o",
                "one.mtr",
                "--min-coverage",
                floor,
            ],
        );
        assert_eq!(code, 2, "{err}");
        assert!(
            err.contains("no MTR was built") && err.contains("nothing written"),
            "{err}"
        );
        assert!(!d.join("one.mtr").exists());
    }
}

#[test]
fn coverage_below_the_floor_fails_and_writes_nothing() {
    let d = scratch("low");
    // A 7×5 room with two pillars: about 91 % of it covered.
    let rows = [".......", "..@....", ".......", ".....@.", "......."];
    std::fs::write(d.join("small.map"), grid_map(&rows)).unwrap();
    let (code, _, err) = mtrc_in(&d, &["compile", "small.map", "-o", "small.mtr"]);
    assert_eq!(code, 2, "{err}");
    assert!(!d.join("small.mtr").exists(), "nothing written");
    assert!(err.contains("below the minimum of 95%"), "{err}");
    assert!(err.contains("--lambda"), "says what to try: {err}");
    assert!(
        !err.contains("--cell-size"),
        "a grid map's hint leaves out --cell-size: {err}"
    );
    // The floor the message offers accepts the file, and the file's own
    // coverage is what the message said.
    let offered = err
        .split("--min-coverage ")
        .nth(1)
        .and_then(|s| s.split(')').next())
        .unwrap_or_else(|| panic!("no floor offered: {err}"))
        .to_string();
    let said: f64 = err
        .split("coverage ")
        .nth(1)
        .and_then(|s| s.split('%').next())
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("{err}"));
    let (code, _, err2) = mtrc_in(
        &d,
        &[
            "compile",
            "small.map",
            "-o",
            "small.mtr",
            "--min-coverage",
            &offered,
        ],
    );
    assert_eq!(code, 0, "{err2}");
    let c = coverage_of(&d.join("small.mtr"));
    assert!(c < 0.95, "{c}");
    assert!((100.0 * c - said).abs() < 0.006, "file {c}, message {said}");
    // A bad floor is a usage error.
    for bad in ["101", "-1", "lots"] {
        let (code, _, _) = mtrc_in(
            &d,
            &["compile", "small.map", "-o", "x.mtr", "--min-coverage", bad],
        );
        assert_eq!(code, 2);
    }
}

#[test]
fn disconnected_free_space_is_a_warning() {
    let d = scratch("parts");
    let rows = [
        ".....@.....",
        ".....@.....",
        ".....@.....",
        ".....@.....",
        ".....@.....",
    ];
    std::fs::write(d.join("two.map"), grid_map(&rows)).unwrap();
    let (code, _, err) = mtrc_in(&d, &["compile", "two.map", "-o", "two.mtr"]);
    assert_eq!(code, 0, "{err}");
    let w: Vec<&str> = err.lines().filter(|l| l.starts_with("warning: ")).collect();
    assert_eq!(w.len(), 1, "{err}");
    assert!(
        w[0].contains("2 parts") && w[0].contains("25 of 50"),
        "{err}"
    );
    // Connected through one gap: no warning.
    let mut open = rows.map(String::from);
    open[2].replace_range(5..6, ".");
    let open: Vec<&str> = open.iter().map(String::as_str).collect();
    std::fs::write(d.join("one.map"), grid_map(&open)).unwrap();
    let (code, _, err) = mtrc_in(&d, &["compile", "one.map", "-o", "one.mtr"]);
    assert_eq!(code, 0, "{err}");
    assert!(!err.contains("warning:"), "{err}");
    // -q silences warnings.
    let (_, _, err) = mtrc_in(&d, &["-q", "compile", "two.map", "-o", "two.mtr"]);
    assert!(err.is_empty(), "{err}");
}

fn square_geojson(w: f64, h: f64, hole: Option<[f64; 4]>) -> String {
    let mut s = format!(
        r#"{{"type":"FeatureCollection","features":[{{"type":"Feature","properties":{{"role":"boundary"}},"geometry":{{"type":"Polygon","coordinates":[[[0,0],[{w},0],[{w},{h}],[0,{h}],[0,0]]]}}}}"#
    );
    if let Some([x0, y0, x1, y1]) = hole {
        s.push_str(&format!(
            r#",{{"type":"Feature","properties":{{}},"geometry":{{"type":"Polygon","coordinates":[[[{x0},{y0}],[{x1},{y0}],[{x1},{y1}],[{x0},{y1}],[{x0},{y0}]]]}}}}"#
        ));
    }
    s.push_str("]}");
    s
}

fn cells(w: f64, h: f64, cs: f64) -> f64 {
    (w / cs).ceil() * (h / cs).ceil()
}

#[test]
fn too_large_names_a_cell_size_that_fits_and_auto_uses_the_suggestion() {
    let d = scratch("large");
    let (w, h) = (10_000.0, 7_000.0);
    std::fs::write(
        d.join("big.geojson"),
        square_geojson(w, h, Some([500.0, 500.0, 9_500.0, 6_500.0])),
    )
    .unwrap();
    let (code, _, err) = mtrc_in(&d, &["compile", "big.geojson", "-o", "big.mtr"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        !err.contains("--threshold") && !err.contains("--obstacle"),
        "{err}"
    );
    let num_after = |key: &str| -> f64 {
        err.split(key)
            .nth(1)
            .and_then(|s| s.split([';', ' ']).next())
            .and_then(|s| s.parse().ok())
            .unwrap_or_else(|| panic!("no {key:?} in {err}"))
    };
    let smallest = num_after("the smallest cell size that fits is ");
    let suggested = num_after("try --cell-size ");
    let limit = (1u64 << 26) as f64;
    assert!(cells(w, h, smallest) <= limit, "{smallest} fits");
    assert!(
        cells(w, h, smallest * 0.99) > limit,
        "{smallest} is the smallest"
    );
    assert!(suggested >= smallest);
    let grid = err
        .split(&format!("--cell-size {suggested} ("))
        .nth(1)
        .and_then(|s| s.split(" cells").next())
        .unwrap_or_else(|| panic!("{err}"))
        .to_string();
    // The suggestion compiles, to the grid the message named.
    let (code, out, err) = mtrc_in(
        &d,
        &[
            "compile",
            "big.geojson",
            "-o",
            "big.mtr",
            "--cell-size",
            &suggested.to_string(),
        ],
    );
    assert_eq!(code, 0, "{err}");
    let (gw, gh) = grid.split_once('x').unwrap();
    assert!(
        out.contains(&format!("{gw} × {gh} cells of {suggested} world units")),
        "{out}"
    );
    let manual = std::fs::read(d.join("big.mtr")).unwrap();
    // auto: the same file, and it says what it chose.
    let (code, _, err) = mtrc_in(
        &d,
        &[
            "compile",
            "big.geojson",
            "-o",
            "auto.mtr",
            "--cell-size",
            "auto",
        ],
    );
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains(&format!(
            "--cell-size auto: {suggested} world units per cell ({grid} cells)"
        )),
        "{err}"
    );
    assert_eq!(std::fs::read(d.join("auto.mtr")).unwrap(), manual);
    // auto on a map that fits: cell size 1.
    std::fs::write(d.join("small.geojson"), square_geojson(30.0, 20.0, None)).unwrap();
    let (code, out, err) = mtrc_in(
        &d,
        &[
            "compile",
            "small.geojson",
            "-o",
            "s.mtr",
            "--cell-size",
            "auto",
        ],
    );
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("30 × 20 cells of 1 world units"), "{out}");
}

#[test]
fn overflowing_coordinates_get_a_plain_message() {
    let d = scratch("overflow");
    std::fs::write(d.join("huge.geojson"), square_geojson(1e308, 1e308, None)).unwrap();
    let (code, _, err) = mtrc_in(&d, &["compile", "huge.geojson", "-o", "h.mtr"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("out of range"), "{err}");
    assert!(!err.contains("18446744073709551615"), "{err}");
    // Finite but beyond what a .mtr file holds (2^64): out of range too
    // (regression: the message suggested a cell size, which then failed
    // the format's geometry rule).
    std::fs::write(d.join("far.geojson"), square_geojson(1e30, 1.0, None)).unwrap();
    let (code, _, err) = mtrc_in(&d, &["compile", "far.geojson", "-o", "h.mtr"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("out of range") && err.contains("2^64"),
        "{err}"
    );
    // A long strip, too large at cell size 1: said in world units, with a
    // cell size that does fit — the one suggested compiles.
    std::fs::write(d.join("wide.geojson"), square_geojson(1e12, 1e9, None)).unwrap();
    let (code, _, err) = mtrc_in(&d, &["compile", "wide.geojson", "-o", "h.mtr"]);
    assert_eq!(code, 2, "{err}");
    assert!(!err.contains("18446744073709551615"), "{err}");
    assert!(
        err.contains("world units") && err.contains("try --cell-size"),
        "{err}"
    );
    let suggested = err
        .split("try --cell-size ")
        .nth(1)
        .and_then(|t| t.split_whitespace().next())
        .expect("a suggested cell size");
    let (code, _, err) = mtrc_in(
        &d,
        &[
            "compile",
            "wide.geojson",
            "-o",
            "h.mtr",
            "--cell-size",
            suggested,
            "-q",
        ],
    );
    assert_eq!(code, 0, "--cell-size {suggested}: {err}");
}

#[test]
fn hints_name_only_options_that_apply() {
    let d = scratch("hints");
    std::fs::write(d.join("room.geojson"), square_geojson(30.0, 20.0, None)).unwrap();
    let (code, _, err) = mtrc_in(
        &d,
        &[
            "compile",
            "room.geojson",
            "-o",
            "r.mtr",
            "--cell-size",
            "1e9",
        ],
    );
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("no free cells"), "{err}");
    assert!(err.contains("--cell-size"), "{err}");
    assert!(
        !err.contains("--threshold") && !err.contains("--obstacle"),
        "{err}"
    );
    // An all-dark bitmap: the bitmap options, not the cell size.
    let mut pgm = b"P5 4 4 255\n".to_vec();
    pgm.extend([0u8; 16]);
    std::fs::write(d.join("dark.pgm"), pgm).unwrap();
    let (code, _, err) = mtrc_in(&d, &["compile", "dark.pgm", "-o", "d.mtr"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("--threshold") && err.contains("--obstacle"),
        "{err}"
    );
    assert!(!err.contains("--cell-size"), "{err}");
}

#[test]
fn a_large_uncovered_patch_is_a_warning_that_says_where() {
    let d = scratch("patch");
    // Blocks of 2×2 and 3×3 cells and λ = 6 (no medial-axis loop around
    // them): a patch in the top-left corner stays in no MTR.
    let rows = [
        ".........@@@........",
        "........@@@@........",
        "........@@@@........",
        "...@@...............",
        "...@@......@@@......",
        "...........@@@......",
        "........@@.@@@......",
        "........@@..........",
        "....................",
        "....................",
    ];
    std::fs::write(d.join("p.map"), grid_map(&rows)).unwrap();
    let (code, _, err) = mtrc_in(
        &d,
        &[
            "compile",
            "p.map",
            "-o",
            "p.mtr",
            "--min-coverage",
            "0",
            "--lambda",
            "6",
        ],
    );
    assert_eq!(code, 0, "{err}");
    // The oracle: the largest 4-connected patch of uncovered free cells of
    // the written file, by a flood fill over the loader's answers.
    let b = std::fs::read(d.join("p.mtr")).unwrap();
    let m = mtr_runtime::MtrMap::from_bytes(&b).unwrap();
    let (w, h) = (m.width() as i64, m.height() as i64);
    let open = |c: i64, r: i64| {
        c >= 0 && r >= 0 && c < w && r < h && {
            let i = (r * w + c) as u32;
            m.is_free(i) && m.entries(i).next().is_none()
        }
    };
    let mut seen = vec![false; (w * h) as usize];
    let mut best: (usize, [i64; 4]) = (0, [0; 4]);
    for start in 0..w * h {
        let (c0, r0) = (start % w, start / w);
        if seen[start as usize] || !open(c0, r0) {
            continue;
        }
        let mut stack = vec![(c0, r0)];
        seen[start as usize] = true;
        let (mut n, mut bb) = (0, [c0, r0, c0, r0]);
        while let Some((c, r)) = stack.pop() {
            n += 1;
            bb = [bb[0].min(c), bb[1].min(r), bb[2].max(c), bb[3].max(r)];
            for (x, y) in [(c + 1, r), (c - 1, r), (c, r + 1), (c, r - 1)] {
                if open(x, y) && !seen[(y * w + x) as usize] {
                    seen[(y * w + x) as usize] = true;
                    stack.push((x, y));
                }
            }
        }
        if n > best.0 {
            best = (n, bb);
        }
    }
    let (n, bb) = best;
    assert!(n >= 9, "the map has a patch worth a warning ({n} cells)");
    let o = m.origin();
    let cs = f64::from(m.cell_size());
    let want = format!(
        "{n} free cells ({:.1}% of the free space) in one place, x {}..{}, y {}..{}",
        100.0 * n as f64 / (0..(w * h) as u32).filter(|&i| m.is_free(i)).count() as f64,
        f64::from(o[0]) + bb[0] as f64 * cs,
        f64::from(o[0]) + (bb[2] + 1) as f64 * cs,
        f64::from(o[1]) + bb[1] as f64 * cs,
        f64::from(o[1]) + (bb[3] + 1) as f64 * cs,
    );
    let warnings: Vec<&str> = err.lines().filter(|l| l.starts_with("warning: ")).collect();
    assert!(
        warnings.iter().any(|l| l.contains(&want)),
        "want {want:?} in {err}"
    );
}
