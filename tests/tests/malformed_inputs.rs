//! The malformed-input corpus in `tests/malformed/`: every file gives a
//! clear [`ReadError`] that names the file, gives line and column for text
//! formats, and says what was expected; nothing panics. The binary-level
//! half (exit status 2, no output file) is `mtrc/tests/cli_malformed.rs`.
//!
//! Also: every corpus file read as every format, and every prefix-truncated
//! bundled map, returns (Ok or Err) without panicking.
use mtrc::read::{Format, ReadOptions, detect_format, read_map, read_map_bytes};
use std::path::PathBuf;

fn corpus() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("malformed")
}

/// (file, text the message must contain, has line:col).
const CASES: &[(&str, &str, bool)] = &[
    (
        "acd2d-bad-index.poly",
        "expected a vertex index 1..3 in the order line of chain 0, found 9",
        true,
    ),
    (
        "acd2d-bad-kind.poly",
        "expected 'out' or 'in' for chain 0, found 'sideways'",
        true,
    ),
    (
        "acd2d-truncated.poly",
        "expected x of vertex 1 of chain 1, found end of file",
        true,
    ),
    (
        "earcut-empty.json",
        ":1:1: top level: expected at least one ring",
        true,
    ),
    (
        "earcut-nan-like.json",
        ":1:17: expected a JSON value, found 'N'",
        true,
    ),
    (
        "earcut-not-rings.json",
        ":1:2: ring 0 (outer boundary): expected an array of [x, y] positions, found 1",
        true,
    ),
    (
        "geojson-bad-role.geojson",
        ":1:80: feature 0: expected role \"boundary\" or \"obstacle\", found \"wall\"",
        true,
    ),
    (
        "geojson-empty-collection.geojson",
        ":1:1: top level: expected at least one polygon feature",
        true,
    ),
    (
        "geojson-huge-number.geojson",
        ":1:127: expected a finite number, found 1e999 (out of range)",
        true,
    ),
    (
        "geojson-non-utf8.geojson",
        ":1:17: expected UTF-8 text inside a string",
        true,
    ),
    (
        "geojson-not-geojson.geojson",
        ":1:1: top level: expected a GeoJSON object",
        true,
    ),
    (
        "geojson-open-ring.geojson",
        ":1:119: feature 0, ring 0: open or degenerate ring: expected at least 3 distinct vertices",
        true,
    ),
    (
        "geojson-point.geojson",
        ":1:86: feature 0: expected a Polygon or MultiPolygon geometry, found type \"Point\"",
        true,
    ),
    (
        "geojson-self-intersecting.geojson",
        ":1:253: feature 1, ring 0: self-intersecting ring",
        true,
    ),
    (
        "geojson-string-coordinates.geojson",
        ":1:120: feature 0, ring 0: position 0: expected [x, y] numbers",
        true,
    ),
    (
        "geojson-syntax.geojson",
        ":3:22: expected ',' or '}' in an object, found '\"'",
        true,
    ),
    (
        "geojson-two-boundaries.geojson",
        ":1:175: feature 1: expected one boundary feature",
        true,
    ),
    (
        "map-bad-char.map",
        ":6:2: expected a map character (one of . G S @ O T W), found 'X'",
        true,
    ),
    (
        "map-empty.map",
        ":1:1: expected 'type octile', found end of file",
        true,
    ),
    (
        "map-extra-rows.map",
        ":6:1: expected end of file after 1 map rows",
        true,
    ),
    (
        "map-huge-header.map",
        "map too large: header gives 100000x100000",
        true,
    ),
    (
        "map-long-row.map",
        ":6:4: expected 3 characters in map row 2, found 4",
        true,
    ),
    ("map-missing-map-line.map", ":4:1: expected 'map'", true),
    (
        "map-negative-width.map",
        ":3:7: expected 'width <N>' with N a whole number",
        true,
    ),
    (
        "map-no-type.map",
        ":1:1: expected 'type octile', found 'height 2'",
        true,
    ),
    (
        "map-non-utf8.map",
        ":6:2: expected a map character (one of . G S @ O T W), found byte 0xff",
        true,
    ),
    (
        "map-short-row.map",
        ":6:4: expected 4 characters in map row 2, found 3",
        true,
    ),
    (
        "map-truncated-header.map",
        ":3:1: expected 'height <N>' / 'width <N>', found end of file",
        true,
    ),
    (
        "map-truncated-rows.map",
        ":7:1: expected row 3 of 4 (3 characters), found end of file",
        true,
    ),
    (
        "map-type-wrong.map",
        ":1:1: expected 'type octile', found 'type hexagon'",
        true,
    ),
    (
        "map-width-not-number.map",
        ":3:7: expected 'width <N>'",
        true,
    ),
    (
        "map-width-typo.map",
        ":3:1: expected 'width <N>', found 'widht 2'",
        true,
    ),
    (
        "map-zero-height.map",
        "expected a map of at least 1x1 cells, found 3x0",
        true,
    ),
    (
        "mesh-bad-version.mesh",
        ":2:1: expected the mesh version 2 or 3, found '7'",
        true,
    ),
    (
        "mesh-bad-vertex-id.mesh",
        ":7:9: expected a vertex id 1..3 in face 0, found 9",
        true,
    ),
    (
        "mesh-nothing-traversable.mesh",
        "expected at least one traversable face",
        true,
    ),
    (
        "mesh-truncated.mesh",
        ":5:1: expected x of vertex 1, found end of file",
        true,
    ),
    (
        "obj-bad-index.obj",
        ":4:7: expected a vertex index 1..3",
        true,
    ),
    ("obj-huge.obj", "map too large: footprint", false),
    (
        "obj-nan.obj",
        ":2:3: expected coordinate x of a vertex as a finite number, found 'nan'",
        true,
    ),
    ("obj-no-faces.obj", "expected at least one face", false),
    (
        "pgm-ascii-bad-sample.pgm",
        ":5:4: expected a sample 0..255, found 'abc'",
        true,
    ),
    (
        "pgm-bad-magic.pgm",
        ":1:1: expected a Netpbm magic number (P1..P6), found 'P9'",
        true,
    ),
    (
        "pgm-huge-header.pgm",
        "map too large: header gives 100000x100000",
        true,
    ),
    (
        "pgm-maxval-zero.pgm",
        "expected a maximum sample value of 1..65535, found 0",
        true,
    ),
    (
        "pgm-non-utf8-header.pgm",
        ":2:1: expected the image width, found '\\xff\\xfe'",
        true,
    ),
    (
        "pgm-sample-over-maxval.pgm",
        ":4:3: expected a sample 0..15, found '200'",
        true,
    ),
    (
        "pgm-truncated-binary.pgm",
        "byte 14: expected 16 bytes of raster data, found 3 (file truncated)",
        false,
    ),
    (
        "png-bad-crc.png",
        "PNG: expected a valid PNG file: CRC error",
        false,
    ),
    ("png-empty.png", "PNG: expected a valid PNG file", false),
    (
        "png-garbage.png",
        "PNG: expected a valid PNG file: Invalid PNG signature",
        false,
    ),
    (
        "png-huge-header.png",
        "map too large: PNG header gives 100000x100000",
        false,
    ),
    ("png-truncated.png", "PNG: expected", false),
    (
        "poly-huge-bbox.poly",
        "map too large: bounding box / cell size 1 gives 10000000x10000000",
        false,
    ),
    (
        "poly-inf.poly",
        ":4:7: expected x of vertex 1 of polygon 0 (the boundary) as a finite number, found 'inf'",
        true,
    ),
    (
        "poly-nan.poly",
        ":5:7: expected x of vertex 1 of polygon 1 (obstacle) as a finite number, found 'NaN'",
        true,
    ),
    (
        "poly-non-utf8.poly",
        ":4:7: expected x of vertex 1 of polygon 0 (the boundary), found '1\\xff'",
        true,
    ),
    (
        "poly-open-ring.poly",
        ":5:1: polygon 1 (obstacle): open or degenerate ring",
        true,
    ),
    (
        "poly-repeated-points.poly",
        ":4:1: polygon 0 (the boundary): open or degenerate ring",
        true,
    ),
    (
        "poly-self-intersecting.poly",
        ":5:1: polygon 1 (obstacle): self-intersecting ring: edge 0",
        true,
    ),
    (
        "poly-trailing-text.poly",
        ":5:1: expected end of file after 1 polygons, found 'extra'",
        true,
    ),
    (
        "poly-truncated.poly",
        ":6:1: expected x of vertex 2 of polygon 1 (obstacle), found end of file",
        true,
    ),
    (
        "poly-wrong-header.poly",
        ":1:1: expected 'poly', found 'polly'",
        true,
    ),
    (
        "ppm-ascii-truncated.ppm",
        ":5:1: expected a sample for pixel 1 of row 0, found end of file",
        true,
    ),
    (
        "ppm-header-only.ppm",
        "expected 27 bytes of raster data, found 0 (file truncated)",
        false,
    ),
    (
        "unknown-extension.txt",
        "unsupported format: cannot tell the format from the extension",
        false,
    ),
    (
        "tiled-bad-base64.tmx",
        "tiled-bad-base64.tmx:6:20: expected a base64 character, found '!'",
        true,
    ),
    (
        "tiled-bad-bool.tmx",
        "tiled-bad-bool.tmx:6:50: property \"collides\": expected a bool value \"true\" or \"false\", found \"yes\"",
        true,
    ),
    (
        "tiled-bad-csv.tmx",
        "tiled-bad-csv.tmx:7:1: expected a tile id (an integer 0..2^32), found \"x\"",
        true,
    ),
    (
        "tiled-bad-gid.tmj",
        "tiled-bad-gid.tmj:3:15: tile at column 1, row 1: expected a gid of one of the map's tilesets, found 9",
        true,
    ),
    (
        "tiled-bad-zlib.tmx",
        "tiled-bad-zlib.tmx:6:4: expected valid zlib data",
        true,
    ),
    (
        "tiled-deep-groups.tmx",
        "tiled-deep-groups.tmx:3:883: expected group layers nested at most 128 deep",
        true,
    ),
    (
        "tiled-isometric.tmx",
        "tiled-isometric.tmx:2:34: expected orientation \"orthogonal\", found \"isometric\"",
        true,
    ),
    (
        "tiled-json-syntax.tmj",
        "tiled-json-syntax.tmj:3:102: expected a member name in quotes, found '}'",
        true,
    ),
    (
        "tiled-missing-tileset.tmx",
        "tiled-missing-tileset.tmx:3:32: expected the external file \"no-such-tileset.tsx\" at ",
        true,
    ),
    (
        "tiled-no-blocking.tmj",
        "tiled-no-blocking.tmj:1:1: no blocking layer: expected a tile, layer or object with a boolean property collides, collision, solid or blocked set to true, or a tile with collision shapes; name the layers that block with --tiled-layer NAME (the map's layers are \"ground\", \"walls\")",
        true,
    ),
    (
        "tiled-short-data.tmj",
        "tiled-short-data.tmj:4:25: expected 4 tile ids (2x2), found 3",
        true,
    ),
    (
        "tiled-xml-syntax.tmx",
        "tiled-xml-syntax.tmx:5:2: XML: expected 'layer' tag, not 'lyer'",
        true,
    ),
];

#[test]
fn corpus_and_table_match() {
    let mut on_disk: Vec<String> = std::fs::read_dir(corpus())
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    on_disk.sort();
    let mut listed: Vec<String> = CASES.iter().map(|c| c.0.to_string()).collect();
    listed.sort();
    assert_eq!(on_disk, listed);
    assert!(CASES.len() >= 30);
}

#[test]
fn every_malformed_file_gives_its_clear_error() {
    for &(file, want, line_col) in CASES {
        let path = corpus().join(file);
        let shown = path.display().to_string();
        let e = read_map(&path, &ReadOptions::default()).expect_err(file);
        let msg = e.to_string();
        assert!(
            msg.starts_with(&shown),
            "{file}: message does not name the file: {msg}"
        );
        assert_eq!(e.file(), shown);
        assert!(msg.contains(want), "{file}: expected {want:?} in {msg:?}");
        assert!(
            msg.contains("expected")
                || msg.contains("unsupported format")
                || msg.contains("too large"),
            "{file}: {msg}"
        );
        let rest = &msg[shown.len()..];
        if line_col {
            let (l, c) = e
                .line_col()
                .unwrap_or_else(|| panic!("{file}: no line:col in {msg}"));
            assert!(rest.starts_with(&format!(":{l}:{c}: ")), "{file}: {msg}");
            assert!(l >= 1 && c >= 1);
        } else {
            assert!(rest.starts_with(": "), "{file}: {msg}");
        }
    }
}

#[test]
fn no_input_panics_in_any_format() {
    let opts = ReadOptions::default();
    for &(file, _, _) in CASES {
        let bytes = std::fs::read(corpus().join(file)).unwrap();
        for f in Format::ALL {
            let _ = read_map_bytes(file, &bytes, f, &opts);
        }
    }
}

#[test]
fn truncated_bundled_maps_never_panic() {
    let maps = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../maps");
    let mut files = vec![];
    for d in [maps.clone(), maps.join("external")] {
        for e in std::fs::read_dir(d).unwrap() {
            let p = e.unwrap().path();
            if p.is_file() && !matches!(p.extension().and_then(|x| x.to_str()), Some("md" | "png"))
            {
                files.push(p);
            }
        }
    }
    files.sort();
    let mut errors = 0;
    for p in files {
        let bytes = std::fs::read(&p).unwrap();
        let name = p.display().to_string();
        let f = detect_format(&name, &bytes).unwrap();
        // 24 cut points per file, always including the empty file and all but one byte.
        let cuts: Vec<usize> = (0..24)
            .map(|k| bytes.len() * k / 24)
            .chain([bytes.len().saturating_sub(1)])
            .collect();
        for cut in cuts {
            match read_map_bytes(&name, &bytes[..cut], f, &ReadOptions::default()) {
                Ok(_) => {}
                Err(e) => {
                    assert!(e.to_string().starts_with(&name), "{e}");
                    errors += 1;
                }
            }
        }
    }
    assert!(errors > 100, "{errors}");
}

#[test]
fn byte_mutated_bundled_maps_never_panic() {
    // Deterministic mutations: overwrite, insert or delete one byte (and
    // sometimes a burst of 8) at pseudo-random places, then read.
    let maps = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../maps");
    let mut files = vec![];
    for d in [maps.clone(), maps.join("external")] {
        for e in std::fs::read_dir(d).unwrap() {
            let p = e.unwrap().path();
            if p.is_file() && !matches!(p.extension().and_then(|x| x.to_str()), Some("md" | "png"))
            {
                files.push(p);
            }
        }
    }
    files.sort();
    let mut state = 0x1234_5678_9abc_def0u64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state
    };
    let specials = [b'\0', b'\n', b'-', b'9', b'e', b'.', b'@', b'[', b'"', 0xff];
    let mut outcomes = [0usize; 2];
    for p in files {
        let bytes = std::fs::read(&p).unwrap();
        let name = p.display().to_string();
        let f = detect_format(&name, &bytes).unwrap();
        for _ in 0..40 {
            let mut b = bytes.clone();
            let burst = if next() % 4 == 0 { 8 } else { 1 };
            for _ in 0..burst {
                if b.is_empty() {
                    break;
                }
                let i = (next() % b.len() as u64) as usize;
                let v = specials[(next() % specials.len() as u64) as usize];
                match next() % 3 {
                    0 => b[i] = v,
                    1 => b.insert(i, v),
                    _ => {
                        b.remove(i);
                    }
                }
            }
            let r = read_map_bytes(&name, &b, f, &ReadOptions::default());
            outcomes[r.is_ok() as usize] += 1;
            if let Err(e) = r {
                assert!(e.to_string().starts_with(&name), "{e}");
            }
        }
    }
    assert!(outcomes[0] > 50 && outcomes[1] > 10, "{outcomes:?}");
}
