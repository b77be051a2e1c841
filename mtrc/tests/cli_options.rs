//! One set of compile options, one set of defaults: `render`, `replay`,
//! `experiment` and `bench` compile a map exactly as `mtrc compile` does,
//! with and without options. The oracle is `mtrc compile` itself (and the
//! library with the documented defaults): each command's own report of
//! what it compiled must match the `.mtr` file `compile` writes.
mod common;

use common::{mtrc_in, root};
use std::path::{Path, PathBuf};

fn scratch(tag: &str) -> PathBuf {
    common::scratch("options", tag)
}

/// (MTRs, interval entries) of the file `mtrc compile MAP OPTS` writes.
fn compiled(d: &Path, map: &str, opts: &[&str]) -> (u32, u32) {
    let mut args = vec!["compile", map, "-o", "ref.mtr", "-q"];
    args.extend(opts);
    let (code, _, err) = mtrc_in(d, &args);
    assert_eq!(code, 0, "{err}");
    let b = std::fs::read(d.join("ref.mtr")).unwrap();
    let m = mtr_runtime::MtrMap::from_bytes(&b).unwrap();
    (m.mtr_count(), m.file().entry_count())
}

/// The number after `key` in `text`.
fn count_after(text: &str, key: &str) -> u32 {
    text.split(key)
        .nth(1)
        .and_then(|s| s.split(|c: char| !c.is_ascii_digit()).next())
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("no {key:?} in {text}"))
}

#[test]
fn the_default_is_the_library_default() {
    let d = scratch("default");
    let map = root().join("maps/islands.geojson");
    let m = mtrc::read::read_map(&map, &Default::default()).unwrap();
    let c = mtrc::compile::compile(&m, &mtrc::model::CompileParams::default()).unwrap();
    let (n, _) = compiled(&d, map.to_str().unwrap(), &[]);
    assert_eq!(n as usize, c.mtrs.len());
}

#[test]
fn render_replay_experiment_bench_compile_as_compile_does() {
    let d = scratch("same");
    let map = root().join("maps/islands.geojson");
    let map = map.to_str().unwrap();
    for opts in [&[][..], &["--lambda", "3"][..], &["--cell-size", "2"][..]] {
        let (mtrs, entries) = compiled(&d, map, opts);
        // render: the overview's in-memory compile.
        let mut a = vec!["-v", "render", map, "--layer", "overview", "-o", "o.png"];
        a.extend(opts);
        let (code, _, err) = mtrc_in(&d, &a);
        assert_eq!(code, 0, "{err}");
        assert_eq!(
            count_after(&err, "MA edges, "),
            mtrs,
            "render {opts:?}: {err}"
        );
        // replay and experiment: the scene compiled for the simulator.
        let mut a = vec!["-v", "replay", map, "--steps", "5", "-o", "r.svg"];
        a.extend(opts);
        let (code, _, err) = mtrc_in(&d, &a);
        assert_eq!(code, 0, "{err}");
        assert_eq!(count_after(&err, " s ("), mtrs, "replay {opts:?}: {err}");
        let mut a = vec![
            "-v",
            "experiment",
            "fig6",
            "--map",
            map,
            "--cameras",
            "mtr",
            "--runs",
            "1",
            "--steps",
            "5",
            "--out",
            "exp",
        ];
        a.extend(opts);
        let (code, _, err) = mtrc_in(&d, &a);
        assert_eq!(code, 0, "{err}");
        assert_eq!(
            count_after(&err, " s ("),
            mtrs,
            "experiment {opts:?}: {err}"
        );
        // bench: the entries column of its table.
        let mut a = vec!["bench", map, "--repeat", "1", "--threads", "1"];
        a.extend(opts);
        let (code, out, err) = mtrc_in(&d, &a);
        assert_eq!(code, 0, "{err}");
        let row = out
            .lines()
            .find(|l| l.starts_with("| islands"))
            .expect(&out);
        let cols: Vec<&str> = row.split('|').map(str::trim).collect();
        assert_eq!(
            cols[8].parse::<u32>().ok(),
            Some(entries),
            "bench {opts:?}: {row}"
        );
    }
}

#[test]
fn every_compiling_command_takes_every_compile_option() {
    let d = scratch("accept");
    let map = root().join("maps/rss.geojson");
    let map = map.to_str().unwrap();
    let opts = [
        "--lambda",
        "1.5",
        "--cell-size",
        "auto",
        "--threshold",
        "100",
        "--obstacle",
        "light",
        "--format",
        "geojson",
    ];
    let cmds: Vec<Vec<&str>> = vec![
        vec!["compile", map, "-o", "x.mtr"],
        vec!["render", map, "--layer", "ma", "-o", "x.png"],
        vec!["replay", map, "--steps", "5", "-o", "x.svg"],
        vec![
            "experiment",
            "fig6",
            "--map",
            map,
            "--cameras",
            "mtr",
            "--runs",
            "1",
            "--steps",
            "5",
            "--out",
            "e",
        ],
        vec!["bench", map, "--repeat", "1"],
    ];
    for mut c in cmds {
        c.extend(opts);
        let (code, _, err) = mtrc_in(&d, &c);
        assert_eq!(code, 0, "{c:?}: {err}");
        assert!(
            err.contains("--cell-size auto: 1 world units per cell"),
            "{c:?}: {err}"
        );
    }
}

#[test]
fn experiment_data_points_select_from_the_sweep_and_a_wrong_one_is_refused() {
    let d = scratch("points");
    let map = root().join("maps/bars.geojson");
    let map = map.to_str().unwrap();
    let base = [
        "experiment",
        "fig8b",
        "--quick",
        "--map",
        map,
        "--cameras",
        "reactive",
        "--steps",
        "20",
    ];
    let mut ok: Vec<&str> = base.to_vec();
    ok.extend(["--speed-ratios", "1,2", "--out", "e"]);
    let (code, _, err) = mtrc_in(&d, &ok);
    assert_eq!(code, 0, "{err}");
    let csv = std::fs::read_to_string(d.join("e/fig8b.csv")).unwrap();
    let ratios: Vec<&str> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(3).unwrap())
        .collect();
    assert_eq!(ratios, ["1", "2"], "{csv}");
    let mut bad: Vec<&str> = base.to_vec();
    bad.extend(["--speed-ratios", "0.6", "--out", "f"]);
    let (code, _, err) = mtrc_in(&d, &bad);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("--speed-ratios 0.6") && err.contains("0.5, 1, 2"),
        "{err}"
    );
    assert!(
        !d.join("f").exists(),
        "nothing is written for a refused run"
    );
}

#[test]
fn a_wrong_data_point_is_refused_before_any_map_is_read() {
    // The map does not exist: were it read first, the error would be about it.
    let d = scratch("points-early");
    let (code, _, err) = mtrc_in(
        &d,
        &[
            "experiment",
            "fig8a",
            "--map",
            "no-such-map.geojson",
            "--targets",
            "7",
            "--out",
            "g",
        ],
    );
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("--targets 7") && err.contains("10, 20, 30"),
        "{err}"
    );
    assert!(!err.contains("no-such-map"), "{err}");
    assert!(
        !d.join("g").exists(),
        "nothing is written for a refused run"
    );
}
