//! Tiled levels: the real ones in the shared set (`../shared/maps/tiled/`,
//! which CI has; these tests fail, saying so, where it is missing) checked
//! against independent decodings (serde_json, plain CSV splitting), and
//! small levels written here in Tiled's formats whose blocked cells are
//! worked out by hand from the map format reference.
use mtrc::map::Grid;
use mtrc::read::{Format, ReadOptions, read_map, read_map_bytes};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

fn tiled_dir() -> PathBuf {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let d = root.join("../shared/maps/tiled");
    assert!(
        d.is_dir(),
        "the shared Tiled levels are missing: expected them at {} (CI has them at ../shared beside the repository)",
        d.display()
    );
    d
}

fn layers(names: &[&str]) -> ReadOptions {
    ReadOptions {
        tiled_layers: names.iter().map(|s| s.to_string()).collect(),
        ..Default::default()
    }
}

fn blocked(g: &Grid) -> BTreeSet<(u32, u32)> {
    (0..g.len())
        .filter(|&i| g.blocked[i])
        .map(|i| g.coords(i))
        .collect()
}

/// The phaser tutorial levels mark walls with the tileset property
/// `collides`; serde_json decodes the same rule independently: a cell
/// blocks iff some tile layer places there a tile whose entry says
/// `collides: true`, or a tile object of such a tile covers part of it.
#[test]
fn phaser_levels_block_where_a_tile_collides_as_serde_json_decodes_it() {
    let dir = tiled_dir().join("mikewesthad-phaser-3-tilemaps");
    for name in ["tuxemon-town.json", "platformer.json", "level.json"] {
        let path = dir.join(name);
        let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&path).unwrap()).unwrap();
        let w = v["width"].as_u64().unwrap() as u32;
        let h = v["height"].as_u64().unwrap() as u32;
        let mut collides = BTreeSet::new();
        for ts in v["tilesets"].as_array().unwrap() {
            let first = ts["firstgid"].as_u64().unwrap();
            for t in ts["tiles"].as_array().into_iter().flatten() {
                let yes = t["properties"].as_array().into_iter().flatten().any(|p| {
                    p["name"] == "collides" && p["value"] == serde_json::Value::Bool(true)
                });
                if yes {
                    collides.insert(first + t["id"].as_u64().unwrap());
                }
            }
        }
        let mut want = BTreeSet::new();
        for l in v["layers"].as_array().unwrap() {
            if l["type"] != "tilelayer" {
                continue;
            }
            for (i, g) in l["data"].as_array().unwrap().iter().enumerate() {
                let gid = g.as_u64().unwrap() & 0x0FFF_FFFF;
                if collides.contains(&gid) {
                    want.insert((i as u32 % w, i as u32 / w));
                }
            }
        }
        // Tile objects (the crates of level.json) whose tile collides block
        // the cells their box [x, x + w] x [y - h, y] (pixels) meets.
        let (tw, th) = (
            v["tilewidth"].as_f64().unwrap(),
            v["tileheight"].as_f64().unwrap(),
        );
        for l in v["layers"].as_array().unwrap() {
            for o in l["objects"].as_array().into_iter().flatten() {
                let Some(gid) = o["gid"].as_u64() else {
                    continue;
                };
                if !collides.contains(&(gid & 0x0FFF_FFFF)) {
                    continue;
                }
                let f = |k: &str| o[k].as_f64().unwrap();
                let (x0, x1) = (f("x") / tw, (f("x") + f("width")) / tw);
                let (y0, y1) = ((f("y") - f("height")) / th, f("y") / th);
                for r in y0.floor() as u32..y1.ceil() as u32 {
                    for c in x0.floor() as u32..x1.ceil() as u32 {
                        want.insert((c, r));
                    }
                }
            }
        }
        let m = read_map(&path, &ReadOptions::default()).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!((m.grid.width, m.grid.height), (w, h), "{name}");
        assert_eq!(m.grid.origin, [0.0, 0.0]);
        assert!(!want.is_empty(), "{name}: the oracle found no walls");
        assert_eq!(blocked(&m.grid), want, "{name}");
    }
}

/// Saved as `.json`: the content (`"type": "map"`) says Tiled, not GeoJSON.
#[test]
fn tiled_json_saved_as_json_is_recognised_by_content() {
    let path = tiled_dir().join("mikewesthad-phaser-3-tilemaps/tuxemon-town.json");
    let bytes = std::fs::read(&path).unwrap();
    assert_eq!(
        mtrc::read::detect_format("tuxemon-town.json", &bytes).unwrap(),
        Format::Tiled
    );
    let geo = br#"{"type":"FeatureCollection","features":[]}"#;
    assert_eq!(
        mtrc::read::detect_format("x.json", geo).unwrap(),
        Format::GeoJson
    );
}

/// Coarser cells: a cell of 2×2 tiles blocks iff one of its tiles does.
#[test]
fn cell_size_two_blocks_a_cell_iff_one_of_its_tiles_blocks() {
    let path = tiled_dir().join("mikewesthad-phaser-3-tilemaps/tuxemon-town.json");
    let fine = read_map(&path, &ReadOptions::default()).unwrap().grid;
    let coarse = read_map(
        &path,
        &ReadOptions {
            cell_size: Some(2.0),
            ..Default::default()
        },
    )
    .unwrap()
    .grid;
    assert_eq!((coarse.width, coarse.height), (20, 20));
    for r in 0..20 {
        for c in 0..20 {
            let any = (0..4).any(|k| fine.is_blocked(2 * c + (k & 1), 2 * r + (k >> 1)));
            assert_eq!(coarse.is_blocked(c, r), any, "cell ({c}, {r})");
        }
    }
}

/// The layer data of `tiled_csv.tmx` (CSV) or `tiled_xml.tmx` (`<tile
/// gid>` elements), split by hand.
fn text_oracle(path: &Path) -> BTreeSet<(u32, u32)> {
    let text = std::fs::read_to_string(path).unwrap();
    let start = text.find("<data").unwrap();
    let start = start + text[start..].find('>').unwrap() + 1;
    let end = start + text[start..].find("</data>").unwrap();
    let body = &text[start..end];
    let ids: Vec<u32> = if body.contains("<tile") {
        body.split("<tile")
            .skip(1)
            .map(|t| match t.find("gid=\"") {
                Some(i) => t[i + 5..][..t[i + 5..].find('"').unwrap()].parse().unwrap(),
                None => 0,
            })
            .collect()
    } else {
        body.split(',')
            .map(|t| t.trim().parse::<u32>().unwrap())
            .collect()
    };
    assert_eq!(ids.len(), 100 * 100);
    ids.into_iter()
        .enumerate()
        .filter(|(_, g)| *g & 0x0FFF_FFFF != 0)
        .map(|(i, _)| (i as u32 % 100, i as u32 / 100))
        .collect()
}

/// Every TMX layer encoding of the same level (base64 plain, zlib, gzip,
/// zstd, external tileset) gives the cells of its CSV text split by hand;
/// the XML-element level gives those of its `<tile>` elements.
#[test]
fn every_tmx_encoding_gives_the_cells_of_the_csv_text() {
    let dir = tiled_dir().join("mapeditor-rs-tiled");
    let want = text_oracle(&dir.join("tiled_csv.tmx"));
    assert!(want.len() > 100);
    let m = read_map(&dir.join("tiled_xml.tmx"), &layers(&["Tile Layer 1"])).unwrap();
    assert_eq!(blocked(&m.grid), text_oracle(&dir.join("tiled_xml.tmx")));
    for f in [
        "tiled_csv.tmx",
        "tiled_base64.tmx",
        "tiled_base64_zlib.tmx",
        "tiled_base64_gzip.tmx",
        "tiled_base64_zstandard.tmx",
        "tiled_base64_external.tmx",
    ] {
        let m =
            read_map(&dir.join(f), &layers(&["Tile Layer 1"])).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!((m.grid.width, m.grid.height), (100, 100), "{f}");
        assert_eq!(blocked(&m.grid), want, "{f}");
    }
}

/// `folder/tiled_relative_paths.tmx` names `../tilesheet.tsx`.
#[test]
fn external_tileset_paths_are_relative_to_the_map() {
    let dir = tiled_dir().join("mapeditor-rs-tiled");
    let m = read_map(
        &dir.join("folder/tiled_relative_paths.tmx"),
        &layers(&["Tile Layer 1"]),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    assert!(!m.grid.is_empty());
    // Read from another working directory's point of view: the same.
    let again = read_map(
        &dir.join("folder/../folder/tiled_relative_paths.tmx"),
        &layers(&["Tile Layer 1"]),
    )
    .unwrap();
    assert_eq!(m.grid, again.grid);
}

/// Every real level reads: with the convention where it has collision
/// properties, with a chosen layer otherwise, and the others' "no blocking
/// layer" error says how to choose one.
#[test]
fn every_real_level_reads_or_says_how_to_choose_a_layer() {
    let dir = tiled_dir();
    let cases: &[(&str, &[&str])] = &[
        ("mapeditor-tiled-examples/sewers.tmx", &["Top"]),
        (
            "mapeditor-tiled-examples/orthogonal-outside.tmx",
            &["Fringe", "Objects"],
        ),
        (
            "mapeditor-tiled-examples/rpg/island.tmx",
            &["Fringe", "Objects"],
        ),
        ("mapeditor-tiled-examples/forest/forest.tmx", &["platforms"]),
        (
            "mapeditor-tiled-examples/sticker-knight/map/sandbox.tmx",
            &["game"],
        ),
        (
            "mapeditor-tiled-examples/sticker-knight/map/sandbox2.tmx",
            &["game"],
        ),
        (
            "mapeditor-rs-tiled/tiled_base64_zlib_infinite.tmx",
            &["Ground"],
        ),
        ("mapeditor-rs-tiled/tiled_group_layers.tmx", &["group-1"]),
    ];
    for (f, names) in cases {
        let path = dir.join(f);
        let e = read_map(&path, &ReadOptions::default())
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("no blocking layer") && e.contains("--tiled-layer NAME"),
            "{f}: {e}"
        );
        for n in *names {
            assert!(
                e.contains(&format!("{n:?}")),
                "{f}: the message lists {n}: {e}"
            );
        }
        let m = read_map(&path, &layers(names)).unwrap_or_else(|e| panic!("{f}: {e}"));
        assert!(!m.grid.is_empty() && m.grid.free_count() > 0, "{f}");
        assert!(m.grid.free_count() < m.grid.len(), "{f}: something blocks");
    }
    // tiled_object_groups.tmx: its group holds an empty object layer and its
    // tile layer is empty: choosing the group blocks nothing.
    let m = read_map(
        &dir.join("mapeditor-rs-tiled/tiled_object_groups.tmx"),
        &layers(&["group"]),
    )
    .unwrap();
    assert_eq!(m.grid.free_count(), m.grid.len());
    // tiled_flipped.tmx: tile 3 four times with every flip flag set: all block.
    let m = read_map(
        &dir.join("mapeditor-rs-tiled/tiled_flipped.tmx"),
        &layers(&["Tile Layer 1"]),
    )
    .unwrap();
    assert_eq!((m.grid.len(), m.grid.free_count()), (4, 0));
    // The desert has one layer, filled: choosing it blocks every cell.
    let m = read_map(
        &dir.join("mapeditor-tiled-examples/desert.tmx"),
        &layers(&["Ground"]),
    )
    .unwrap();
    assert_eq!(m.grid.free_count(), 0);
}

/// The infinite level's grid is the box of its chunks (x from −32, chunks
/// of 32 tiles), not the nominal 100 × 100.
#[test]
fn infinite_level_grid_is_the_box_of_its_chunks() {
    let path = tiled_dir().join("mapeditor-rs-tiled/tiled_base64_zlib_infinite.tmx");
    let text = std::fs::read_to_string(&path).unwrap();
    let (mut lo, mut hi) = ([i64::MAX; 2], [i64::MIN; 2]);
    for part in text.split("<chunk ").skip(1) {
        let attr = |k: &str| -> i64 {
            let s = &part[part.find(&format!("{k}=\"")).unwrap() + k.len() + 2..];
            s[..s.find('"').unwrap()].parse().unwrap()
        };
        let (x, y, w, h) = (attr("x"), attr("y"), attr("width"), attr("height"));
        lo = [lo[0].min(x), lo[1].min(y)];
        hi = [hi[0].max(x + w), hi[1].max(y + h)];
    }
    let m = read_map(&path, &layers(&["Ground"])).unwrap();
    assert_eq!(m.grid.origin, [lo[0] as f64, lo[1] as f64]);
    assert_eq!(
        (m.grid.width as i64, m.grid.height as i64),
        (hi[0] - lo[0], hi[1] - lo[1])
    );
}

/// Templates (`.tx`) give the objects their size: sticker knight's
/// `game` layer places 96 × 96 blocks from `templates/block.tx`.
#[test]
fn template_objects_take_their_size_from_the_template() {
    let path = tiled_dir().join("mapeditor-tiled-examples/sticker-knight/map/sandbox.tmx");
    let text = std::fs::read_to_string(&path).unwrap();
    // One block from the template at x="594" y="571": a 96 x 96 tile object,
    // anchored bottom-left, so pixels [594, 690] x [475, 571].
    let tw: f64 = {
        let s = &text[text.find("tilewidth=\"").unwrap() + 11..];
        s[..s.find('"').unwrap()].parse().unwrap()
    };
    assert!(text.contains(r#"template="templates/block.tx" x="594" y="571""#));
    let m = read_map(&path, &layers(&["game"])).unwrap();
    let g = &m.grid;
    let cell = |px: f64, py: f64| g.is_blocked((px / tw).floor() as i64, (py / tw).floor() as i64);
    assert!(cell(594.0 + 48.0, 571.0 - 48.0), "the block's middle");
    assert!(
        cell(594.0 + 95.0, 571.0 - 95.0),
        "its top-right corner inside"
    );
}

/// A level in Tiled's JSON format with every kind of object, on 16-pixel
/// tiles; the expected cells are worked out from the reference's geometry
/// (rotation clockwise about (x, y); tile objects anchored bottom-left).
const OBJECTS_TMJ: &str = r#"{ "type": "map", "orientation": "orthogonal", "infinite": false,
  "width": 10, "height": 10, "tilewidth": 16, "tileheight": 16, "tiledversion": "1.10.2",
  "tilesets": [],
  "layers": [
    { "type": "objectgroup", "name": "walls",
      "properties": [ { "name": "solid", "type": "bool", "value": true } ],
      "objects": [
        { "id": 1, "x": 16, "y": 16, "width": 32, "height": 16, "rotation": 0 },
        { "id": 2, "x": 112, "y": 16, "width": 32, "height": 16, "rotation": 90 },
        { "id": 3, "x": 56, "y": 56, "width": 32, "height": 32, "ellipse": true },
        { "id": 4, "x": 16, "y": 136, "polyline": [ { "x": 0, "y": 0 }, { "x": 48, "y": 0 } ] },
        { "id": 5, "x": 80, "y": 80, "point": true },
        { "id": 6, "x": 128, "y": 128, "polygon": [ { "x": 0, "y": 0 }, { "x": 16, "y": 0 }, { "x": 0, "y": 16 } ] }
      ] },
    { "type": "objectgroup", "name": "decor",
      "objects": [ { "id": 7, "x": 0, "y": 0, "width": 160, "height": 160 },
                   { "id": 8, "x": 0, "y": 144, "width": 16, "height": 16,
                     "properties": [ { "name": "blocked", "type": "bool", "value": true } ] } ] }
  ] }"#;

fn write_level(tag: &str, files: &[(&str, &str)]) -> PathBuf {
    let d = std::env::temp_dir().join(format!("mtr-tiled-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    for (name, text) in files {
        let p = d.join(name);
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(p, text).unwrap();
    }
    d
}

#[test]
fn objects_block_by_their_shape_rotation_and_properties() {
    let g = read_map_bytes(
        "objects.tmj",
        OBJECTS_TMJ.as_bytes(),
        Format::Tiled,
        &ReadOptions::default(),
    )
    .unwrap_or_else(|e| panic!("{e}"))
    .grid;
    let mut want = BTreeSet::new();
    // 1: [1, 3] x [1, 2] tiles.
    want.extend([(1, 1), (2, 1)]);
    // 2: the same size rotated 90 degrees clockwise about (7, 1): [6, 7] x [1, 3].
    want.extend([(6, 1), (6, 2)]);
    // 3: the circle of radius 1 tile about (4.5, 4.5) meets cells 3..=5 x 3..=5.
    for r in 3..=5 {
        for c in 3..=5 {
            want.insert((c, r));
        }
    }
    // 4: the polyline along y = 8.5 from x = 1 to 4.
    want.extend([(1, 8), (2, 8), (3, 8)]);
    // 5: a point blocks nothing. 6: the triangle with legs of one tile at (8, 8).
    want.insert((8, 8));
    // 8: a property on the object itself, in a layer that does not block.
    want.insert((0, 9));
    assert_eq!(blocked(&g), want);
}

/// Tile collision shapes (Tiled's collision editor) block where the tile is
/// placed, flipped with it; a half-tile layer offset shifts a layer.
#[test]
fn tile_collision_shapes_follow_flips_and_offsets_shift_layers() {
    let tsj = r#"{ "type": "tileset", "name": "t", "tilewidth": 16, "tileheight": 16, "tilecount": 4, "columns": 2,
      "tiles": [ { "id": 0, "objectgroup": { "type": "objectgroup", "name": "",
                   "objects": [ { "id": 1, "x": 0, "y": 0, "width": 8, "height": 8 } ] } },
                 { "id": 1, "properties": [ { "name": "collision", "type": "bool", "value": true } ] } ] }"#;
    // Tile 1 (gid 1) at (2, 1) plain, at (4, 1) flipped horizontally, at
    // (6, 1) flipped vertically; tile 2 (gid 2, collides) at (0, 3) in a
    // layer shifted by half a tile to the right.
    let h = 0x8000_0000u32 | 1;
    let v = 0x4000_0000u32 | 1;
    let mut data = vec![0u32; 8 * 4];
    data[8 + 2] = 1;
    data[8 + 4] = h;
    data[8 + 6] = v;
    let mut shifted = vec![0u32; 8 * 4];
    shifted[3 * 8] = 2;
    let list = |d: &[u32]| {
        d.iter()
            .map(|g| g.to_string())
            .collect::<Vec<_>>()
            .join(",")
    };
    let tmj = format!(
        r#"{{ "type": "map", "orientation": "orthogonal", "infinite": false, "width": 8, "height": 4,
          "tilewidth": 16, "tileheight": 16,
          "tilesets": [ {{ "firstgid": 1, "source": "sets/t.tsj" }} ],
          "layers": [ {{ "type": "tilelayer", "name": "a", "width": 8, "height": 4, "data": [{}] }},
                      {{ "type": "tilelayer", "name": "b", "width": 8, "height": 4, "offsetx": 8, "data": [{}] }} ] }}"#,
        list(&data),
        list(&shifted)
    );
    let d = write_level("shapes", &[("m.tmj", &tmj), ("sets/t.tsj", tsj)]);
    let half = ReadOptions {
        cell_size: Some(0.5),
        ..Default::default()
    };
    let g = read_map(&d.join("m.tmj"), &half)
        .unwrap_or_else(|e| panic!("{e}"))
        .grid;
    assert_eq!((g.width, g.height), (16, 8));
    let mut want = BTreeSet::new();
    want.insert((4, 2)); // top-left quarter of tile (2, 1)
    want.insert((9, 2)); // flipped: top-right quarter of tile (4, 1)
    want.insert((12, 3)); // flipped: bottom-left quarter of tile (6, 1)
    // tile (0, 3) shifted by half a tile: x in [0.5, 1.5] tiles = cells 1, 2.
    want.extend([(1, 6), (2, 6), (1, 7), (2, 7)]);
    assert_eq!(blocked(&g), want);
    // At one cell per tile the shifted tile touches cells 0 and 1.
    let g1 = read_map(&d.join("m.tmj"), &ReadOptions::default())
        .unwrap()
        .grid;
    assert!(g1.is_blocked(0, 3) && g1.is_blocked(1, 3) && !g1.is_blocked(2, 3));
    // The source hash covers the external tileset: change it, the hash changes.
    let before = read_map(&d.join("m.tmj"), &ReadOptions::default())
        .unwrap()
        .source_hash;
    std::fs::write(
        d.join("sets/t.tsj"),
        tsj.replace("\"collision\"", "\"solid\""),
    )
    .unwrap();
    let after = read_map(&d.join("m.tmj"), &ReadOptions::default())
        .unwrap()
        .source_hash;
    assert_ne!(before, after);
    let _ = std::fs::remove_dir_all(d);
}

/// The same level, finite and as an infinite map of 4 × 4 chunks placed at
/// negative coordinates, in TMX; and a group's property applies to its layers.
#[test]
fn chunked_and_grouped_tmx_layers_match_the_finite_level() {
    let rows: [&str; 4] = [
        "1,0,0,0,0,0,0,1",
        "0,1,0,0,0,0,1,0",
        "0,0,1,0,0,1,0,0",
        "0,0,0,1,1,0,0,0",
    ];
    let ts = r#"<tileset firstgid="1" name="t" tilewidth="8" tileheight="8" tilecount="1" columns="1"/>"#;
    let finite = format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<map version="1.10" orientation="orthogonal" width="8" height="4" tilewidth="8" tileheight="8" infinite="0">
 {ts}
 <group id="3" name="walls">
  <properties><property name="blocked" type="bool" value="true"/></properties>
  <layer id="1" name="w" width="8" height="4"><data encoding="csv">{}</data></layer>
 </group>
</map>"#,
        rows.join(",\n")
    );
    let chunk = |x0: usize| -> String {
        rows.iter()
            .map(|r| r.split(',').skip(x0).take(4).collect::<Vec<_>>().join(","))
            .collect::<Vec<_>>()
            .join(",\n")
    };
    let infinite = format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<map version="1.10" orientation="orthogonal" width="8" height="4" tilewidth="8" tileheight="8" infinite="1">
 {ts}
 <layer id="1" name="w" width="8" height="4">
  <properties><property name="collides" type="bool" value="true"/></properties>
  <data encoding="csv">
   <chunk x="-4" y="-8" width="4" height="4">{}</chunk>
   <chunk x="0" y="-8" width="4" height="4">{}</chunk>
  </data>
 </layer>
</map>"#,
        chunk(0),
        chunk(4)
    );
    let o = ReadOptions::default();
    let a = read_map_bytes("f.tmx", finite.as_bytes(), Format::Tiled, &o)
        .unwrap_or_else(|e| panic!("{e}"))
        .grid;
    let b = read_map_bytes("i.tmx", infinite.as_bytes(), Format::Tiled, &o)
        .unwrap_or_else(|e| panic!("{e}"))
        .grid;
    assert_eq!(b.origin, [-4.0, -8.0]);
    assert_eq!(
        (a.width, a.height, a.blocked.clone()),
        (b.width, b.height, b.blocked.clone())
    );
    assert_eq!(a.blocked.iter().filter(|x| **x).count(), 8);
    // --tiled-layer by the group's name selects its layer.
    let c = read_map_bytes(
        "f.tmx",
        finite.as_bytes(),
        Format::Tiled,
        &layers(&["walls"]),
    )
    .unwrap()
    .grid;
    assert_eq!(c.blocked, a.blocked);
    // An unknown layer name lists the map's layers.
    let e = read_map_bytes(
        "f.tmx",
        finite.as_bytes(),
        Format::Tiled,
        &layers(&["wals"]),
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains(
            "--tiled-layer \"wals\": no layer of that name; expected one of the map's layers \"walls\", \"w\""
        ),
        "{e}"
    );
}
