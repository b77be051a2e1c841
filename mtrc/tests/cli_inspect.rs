//! `mtrc inspect` at scale: a summary of the MTRs for large files (`--all`
//! lists them all), compact JSON by default (`--pretty` indents the same
//! document), the schema's name, version and statistics, and a map file
//! named as a map. Oracles: serde_json (an independent parser) reads the
//! dump; the runtime's loader recounts every statistic.
mod common;

use common::{mtrc_in, root};
use std::path::PathBuf;

fn scratch(tag: &str) -> PathBuf {
    common::scratch("inspect", tag)
}

/// A grid map of `n` 3×3 rooms in a row, each walled off: at least one MTR per room.
fn rooms(n: usize) -> String {
    let w = 4 * n + 1;
    let wall = "@".repeat(w);
    let room: String = "@".to_string() + &"...@".repeat(n);
    format!("type octile\nheight 5\nwidth {w}\nmap\n{wall}\n{room}\n{room}\n{room}\n{wall}\n")
}

#[test]
fn large_files_get_a_summary_and_all_lists_every_mtr() {
    let d = scratch("summary");
    std::fs::write(d.join("rooms.map"), rooms(300)).unwrap();
    let (code, _, err) = mtrc_in(&d, &["compile", "rooms.map", "-o", "rooms.mtr", "-q"]);
    assert_eq!(code, 0, "{err}");
    let b = std::fs::read(d.join("rooms.mtr")).unwrap();
    let n = mtr_runtime::MtrMap::from_bytes(&b).unwrap().mtr_count();
    assert!(n > 256, "{n} MTRs");
    let mtr_lines = |t: &str| t.lines().filter(|l| l.contains(": edge ")).count();
    let (code, short, err) = mtrc_in(&d, &["inspect", "rooms.mtr"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(mtr_lines(&short), 32, "{short}");
    assert!(short.contains(&format!("{} more MTRs", n - 32)), "{short}");
    let (code, all, _) = mtrc_in(&d, &["inspect", "rooms.mtr", "--all"]);
    assert_eq!(code, 0);
    assert_eq!(mtr_lines(&all), n as usize);
    assert!(all.starts_with(short.lines().next().unwrap()));
    // A small file is listed in full without --all.
    let (_, rss, _) = mtrc_in(
        &d,
        &[
            "compile",
            root().join("maps/rss.geojson").to_str().unwrap(),
            "-o",
            "rss.mtr",
            "-q",
        ],
    );
    let _ = rss;
    let (_, t, _) = mtrc_in(&d, &["inspect", "rss.mtr"]);
    let (_, t_all, _) = mtrc_in(&d, &["inspect", "rss.mtr", "--all"]);
    assert_eq!(t, t_all);
}

#[test]
fn json_is_compact_versioned_and_agrees_with_the_loader() {
    let d = scratch("json");
    let map = root().join("maps/bars.geojson");
    let (code, _, err) = mtrc_in(
        &d,
        &["compile", map.to_str().unwrap(), "-o", "bars.mtr", "-q"],
    );
    assert_eq!(code, 0, "{err}");
    let (code, compact, err) = mtrc_in(&d, &["inspect", "bars.mtr", "--json"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(compact.lines().count(), 1, "compact: one line");
    let (code, pretty, _) = mtrc_in(&d, &["inspect", "bars.mtr", "--json", "--pretty"]);
    assert_eq!(code, 0);
    assert!(pretty.lines().count() > 100);
    let j: serde_json::Value = serde_json::from_str(&compact).unwrap();
    let jp: serde_json::Value = serde_json::from_str(&pretty).unwrap();
    assert_eq!(j, jp, "--pretty only indents");
    assert_eq!(j["schema"], "mtrc-inspect");
    assert_eq!(j["version"], 1);
    // Statistics against the loader.
    let b = std::fs::read(d.join("bars.mtr")).unwrap();
    let m = mtr_runtime::MtrMap::from_bytes(&b).unwrap();
    let cells = m.width() * m.height();
    let free = (0..cells).filter(|&c| m.is_free(c)).count() as u64;
    let covered = (0..cells)
        .filter(|&c| m.is_free(c) && m.entries(c).next().is_some())
        .count() as u64;
    let entries: u64 = (0..cells).map(|c| m.entries(c).count() as u64).sum();
    let s = &j["statistics"];
    assert_eq!(s["cells"], u64::from(cells));
    assert_eq!(s["free_cells"], free);
    assert_eq!(s["covered_free_cells"], covered);
    assert_eq!(s["mtrs"], m.mtr_count());
    assert_eq!(s["interval_entries"], entries);
    assert_eq!(j["file"]["bytes"], b.len() as u64);
    // Every interval, to the last bit, against the loader.
    let mtrs = j["mtrs"].as_array().unwrap();
    assert_eq!(mtrs.len() as u32, m.mtr_count());
    let mut seen = 0u64;
    for jm in mtrs {
        let id = jm["id"].as_u64().unwrap() as u32;
        for c in jm["cells"].as_array().unwrap() {
            let cell =
                (c[0].as_u64().unwrap() + u64::from(m.width()) * c[1].as_u64().unwrap()) as u32;
            let e = m
                .entries(cell)
                .find(|e| e.mtr == id)
                .expect("entry in the file");
            assert_eq!(c[2].as_f64(), Some(f64::from(e.s)));
            assert_eq!(c[3].as_f64(), Some(f64::from(e.t)));
            seen += 1;
        }
    }
    assert_eq!(seen, entries);
    // --pretty alone is a usage error.
    let (code, _, _) = mtrc_in(&d, &["inspect", "bars.mtr", "--pretty"]);
    assert_eq!(code, 2);
}

#[test]
fn a_map_file_is_named_as_a_map() {
    let d = scratch("map");
    for m in ["maps/bars.geojson", "maps/external/arena.map"] {
        let p = root().join(m);
        let (code, out, err) = mtrc_in(&d, &["inspect", p.to_str().unwrap()]);
        assert_eq!(code, 2, "{err}");
        assert!(out.is_empty());
        assert!(
            err.contains("this is a map file") && err.contains("mtrc compile"),
            "{err}"
        );
    }
    // Not a map and not a .mtr: the loader's message.
    std::fs::write(d.join("junk.mtr"), b"hello").unwrap();
    let (code, _, err) = mtrc_in(&d, &["inspect", "junk.mtr", "--json"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("invalid .mtr file"), "{err}");
}
