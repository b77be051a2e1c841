//! The TMJ front end: Tiled's JSON maps (`.tmj`, or `.json` with
//! `"type": "map"`), tilesets (`.tsj`) and templates (`.tj`) into the
//! [`super::model`] types.
//!
//! Parsed by the project's own JSON reader (`read/json.rs`), which keeps the
//! byte offset of every value: every error names the file and the
//! line:column of the value at fault. Member names follow Tiled's map
//! format reference.
use super::model::*;
use super::{Loader, data};
use crate::error::ReadError;
use crate::read::json::{J, Node, line_col};
use std::path::Path;
use std::rc::Rc;

/// One parsed JSON file and its name.
struct Js<'a> {
    file: Rc<str>,
    bytes: &'a [u8],
}

impl Js<'_> {
    fn loc(&self, n: &Node) -> Loc {
        let (line, col) = line_col(self.bytes, n.pos);
        Loc {
            file: self.file.clone(),
            line,
            col,
        }
    }
    fn num(&self, o: &Node, k: &str, default: Option<f64>) -> Result<f64, ReadError> {
        match o.get(k) {
            None => default.ok_or_else(|| self.loc(o).err(format!("expected member '{k}'"))),
            Some(v) => v.as_f64().ok_or_else(|| {
                self.loc(v)
                    .err(format!("'{k}': expected a number, found {}", v.kind()))
            }),
        }
    }
    fn int(&self, o: &Node, k: &str, default: Option<i64>) -> Result<i64, ReadError> {
        let v = self.num(o, k, default.map(|d| d as f64))?;
        if v.fract() != 0.0 || v.abs() > 9.0e15 {
            let at = o.get(k).unwrap_or(o);
            return Err(self
                .loc(at)
                .err(format!("'{k}': expected an integer, found {v}")));
        }
        Ok(v as i64)
    }
    fn uint(&self, o: &Node, k: &str, default: Option<u32>) -> Result<u32, ReadError> {
        let v = self.int(o, k, default.map(i64::from))?;
        u32::try_from(v).map_err(|_| {
            self.loc(o.get(k).unwrap_or(o))
                .err(format!("'{k}': expected an integer 0..2^32, found {v}"))
        })
    }
    fn arr<'n>(&self, o: &'n Node, k: &str) -> Result<&'n [Node], ReadError> {
        match o.get(k) {
            None => Ok(&[]),
            Some(v) => v.as_array().ok_or_else(|| {
                self.loc(v)
                    .err(format!("'{k}': expected an array, found {}", v.kind()))
            }),
        }
    }
    fn obj_or_err(&self, v: &Node, what: &str) -> Result<(), ReadError> {
        match v.v {
            J::Obj(_) => Ok(()),
            _ => Err(self
                .loc(v)
                .err(format!("{what}: expected an object, found {}", v.kind()))),
        }
    }
}

fn document(file: &str, bytes: &[u8]) -> Result<Node, ReadError> {
    crate::read::json::parse(file, bytes)
}

fn props(x: &Js<'_>, o: &Node) -> Result<Props, ReadError> {
    let mut out = Props::new();
    match o.get("properties") {
        None => {}
        // Tiled 1.2 and later: [{"name", "type", "value"}, ...]
        Some(Node { v: J::Arr(ps), .. }) => {
            for p in ps {
                x.obj_or_err(p, "property")?;
                let name = p
                    .get("name")
                    .and_then(Node::as_str)
                    .ok_or_else(|| x.loc(p).err("property: expected a string 'name'"))?;
                let v = match (p.get("type").and_then(Node::as_str), p.get("value")) {
                    (_, Some(Node { v: J::Bool(b), .. })) => PVal::Bool(*b),
                    (Some("bool"), v) => {
                        let at = v.unwrap_or(p);
                        return Err(x.loc(at).err(format!(
                            "property {name:?}: expected a boolean value, found {}",
                            at.kind()
                        )));
                    }
                    (None | Some("string"), Some(Node { v: J::Str(s), .. })) => {
                        PVal::Text(s.clone())
                    }
                    _ => PVal::Other,
                };
                out.push((name.to_string(), v, x.loc(p)));
            }
        }
        // Before Tiled 1.2: {"name": value, ...}
        Some(Node { v: J::Obj(m), .. }) => {
            for (k, v) in m {
                let pv = match &v.v {
                    J::Bool(b) => PVal::Bool(*b),
                    J::Str(s) => PVal::Text(s.clone()),
                    _ => PVal::Other,
                };
                out.push((k.clone(), pv, x.loc(v)));
            }
        }
        Some(other) => {
            return Err(x.loc(other).err(format!(
                "'properties': expected an array, found {}",
                other.kind()
            )));
        }
    }
    Ok(out)
}

/// Reads a map file.
pub(crate) fn map(
    ld: &mut Loader,
    file: Rc<str>,
    bytes: &[u8],
    dir: &Path,
) -> Result<TiledMap, ReadError> {
    let root = document(&file, bytes)?;
    let x = Js { file, bytes };
    x.obj_or_err(&root, "top level")?;
    match root.get("type").and_then(Node::as_str) {
        Some("map") | None => {}
        Some(t) => {
            return Err(x.loc(&root).err(format!(
                "expected a Tiled map (\"type\": \"map\"), found \"type\": {t:?}"
            )));
        }
    }
    let orientation = root
        .get("orientation")
        .and_then(Node::as_str)
        .unwrap_or("orthogonal");
    if orientation != "orthogonal" {
        return Err(x.loc(root.get("orientation").unwrap_or(&root)).err(format!(
            "expected orientation \"orthogonal\", found {orientation:?} (isometric, staggered and hexagonal maps are not supported)"
        )));
    }
    let mut tilesets = Vec::new();
    for t in x.arr(&root, "tilesets")? {
        x.obj_or_err(t, "tileset")?;
        let firstgid = x.uint(t, "firstgid", None)?;
        let mut ts = match t.get("source") {
            Some(s) => {
                let src = s
                    .as_str()
                    .ok_or_else(|| x.loc(s).err("'source': expected a string"))?;
                ld.tileset_file(&x.loc(s), dir, src)?
            }
            None => tileset(&x, t)?,
        };
        ts.firstgid = firstgid;
        tilesets.push(Rc::new(ts));
    }
    let infinite = match root.get("infinite") {
        None => false,
        Some(Node { v: J::Bool(b), .. }) => *b,
        Some(v) => {
            return Err(x.loc(v).err(format!(
                "'infinite': expected a boolean, found {}",
                v.kind()
            )));
        }
    };
    let mut m = TiledMap {
        loc: x.loc(&root),
        width: x.uint(&root, "width", None)?,
        height: x.uint(&root, "height", None)?,
        tile_w: x.num(&root, "tilewidth", None)?,
        tile_h: x.num(&root, "tileheight", None)?,
        infinite,
        tilesets,
        layers: Vec::new(),
    };
    super::check_tilesets(&m.loc, &mut m.tilesets)?;
    m.layers = layers(ld, &x, x.arr(&root, "layers")?, &m, dir)?;
    Ok(m)
}

fn tileset(x: &Js<'_>, t: &Node) -> Result<Tileset, ReadError> {
    let mut tiles = Vec::new();
    match t.get("tiles") {
        None => {}
        Some(Node { v: J::Arr(a), .. }) => {
            for tile in a {
                x.obj_or_err(tile, "tile")?;
                let mut shapes = Vec::new();
                if let Some(og) = tile.get("objectgroup") {
                    for o in x.arr(og, "objects")? {
                        shapes.push(object(None, x, o, &[], Path::new(""))?);
                    }
                }
                let size = match tile.get("imagewidth") {
                    Some(_) => Some([
                        x.num(tile, "imagewidth", None)?,
                        x.num(tile, "imageheight", None)?,
                    ]),
                    None => None,
                };
                tiles.push(TileInfo {
                    id: x.uint(tile, "id", None)?,
                    props: props(x, tile)?,
                    shapes,
                    size,
                });
            }
        }
        Some(v) => {
            return Err(x.loc(v).err(
                "'tiles': expected an array (the format of Tiled 1.2 and later; re-save the tileset in a current Tiled)",
            ));
        }
    }
    super::sort_tiles(&x.loc(t), &mut tiles)?;
    Ok(Tileset {
        loc: x.loc(t),
        firstgid: 0,
        tile_w: x.num(t, "tilewidth", None)?,
        tile_h: x.num(t, "tileheight", None)?,
        tilecount: x.uint(t, "tilecount", Some(0))?,
        tiles,
    })
}

/// Reads a `.tsj` file.
pub(crate) fn tileset_file(file: Rc<str>, bytes: &[u8]) -> Result<Tileset, ReadError> {
    let root = document(&file, bytes)?;
    let x = Js { file, bytes };
    x.obj_or_err(&root, "top level")?;
    if let Some(t) = root.get("type").and_then(Node::as_str)
        && t != "tileset"
    {
        return Err(x.loc(&root).err(format!(
            "expected a tileset (\"type\": \"tileset\"), found {t:?}"
        )));
    }
    tileset(&x, &root)
}

/// Reads a `.tj` template: its object, gids resolved by its own tileset.
pub(crate) fn template_file(
    ld: &mut Loader,
    file: Rc<str>,
    bytes: &[u8],
    dir: &Path,
) -> Result<Object, ReadError> {
    let root = document(&file, bytes)?;
    let x = Js { file, bytes };
    x.obj_or_err(&root, "top level")?;
    let mut tilesets = Vec::new();
    if let Some(t) = root.get("tileset") {
        x.obj_or_err(t, "tileset")?;
        let firstgid = x.uint(t, "firstgid", None)?;
        let mut ts = match t.get("source").and_then(Node::as_str) {
            Some(src) => ld.tileset_file(&x.loc(t), dir, src)?,
            None => tileset(&x, t)?,
        };
        ts.firstgid = firstgid;
        tilesets.push(Rc::new(ts));
    }
    let o = root
        .get("object")
        .ok_or_else(|| x.loc(&root).err("template: expected an 'object'"))?;
    object(None, &x, o, &tilesets, dir)
}

fn layers(
    ld: &mut Loader,
    x: &Js<'_>,
    list: &[Node],
    m: &TiledMap,
    dir: &Path,
) -> Result<Vec<Layer>, ReadError> {
    let mut out = Vec::new();
    for n in list {
        x.obj_or_err(n, "layer")?;
        let ty = n.get("type").and_then(Node::as_str).unwrap_or("");
        let kind = match ty {
            "tilelayer" => LayerKind::Tiles(tile_data(x, n, m)?),
            "objectgroup" => {
                let mut objs = Vec::new();
                for o in x.arr(n, "objects")? {
                    objs.push(object(Some(ld), x, o, &m.tilesets, dir)?);
                }
                LayerKind::Objects(objs)
            }
            "imagelayer" => LayerKind::Image,
            "group" => LayerKind::Group(layers(ld, x, x.arr(n, "layers")?, m, dir)?),
            _ => {
                return Err(x.loc(n).err(format!(
                    "layer: expected 'type' tilelayer, objectgroup, imagelayer or group, found {}",
                    n.get("type").map_or("none".into(), Node::kind)
                )));
            }
        };
        out.push(Layer {
            name: n
                .get("name")
                .and_then(Node::as_str)
                .unwrap_or("")
                .to_string(),
            props: props(x, n)?,
            offset: [
                x.num(n, "offsetx", Some(0.0))?,
                x.num(n, "offsety", Some(0.0))?,
            ],
            kind,
        });
    }
    Ok(out)
}

fn tile_data(x: &Js<'_>, layer: &Node, m: &TiledMap) -> Result<Vec<Chunk>, ReadError> {
    let enc = layer.get("encoding").and_then(Node::as_str);
    let comp = layer.get("compression").and_then(Node::as_str);
    let mut out = Vec::new();
    if let Some(chunks) = layer.get("chunks") {
        let list = chunks
            .as_array()
            .ok_or_else(|| x.loc(chunks).err("'chunks': expected an array"))?;
        for c in list {
            x.obj_or_err(c, "chunk")?;
            let (w, h) = (x.uint(c, "width", None)?, x.uint(c, "height", None)?);
            out.push(chunk(
                x,
                c,
                enc,
                comp,
                x.int(c, "x", None)?,
                x.int(c, "y", None)?,
                w,
                h,
            )?);
        }
    } else {
        let w = x.uint(layer, "width", Some(m.width))?;
        let h = x.uint(layer, "height", Some(m.height))?;
        out.push(chunk(x, layer, enc, comp, 0, 0, w, h)?);
    }
    Ok(out)
}

#[allow(clippy::too_many_arguments)]
fn chunk(
    x: &Js<'_>,
    n: &Node,
    enc: Option<&str>,
    comp: Option<&str>,
    cx: i64,
    cy: i64,
    w: u32,
    h: u32,
) -> Result<Chunk, ReadError> {
    let loc = x.loc(n);
    let cells = w as u64 * h as u64;
    crate::read::check_size(
        &x.file,
        "layer size",
        w.max(1) as u64,
        h.max(1) as u64,
        crate::error::Hint::None,
        Some((loc.line, loc.col)),
    )?;
    let data = n
        .get("data")
        .ok_or_else(|| loc.err("tile layer: expected member 'data'"))?;
    let gids = match (&data.v, enc) {
        (J::Arr(a), None | Some("csv")) => {
            let mut v = Vec::with_capacity(a.len());
            for g in a {
                match g.as_f64() {
                    Some(f) if f.fract() == 0.0 && (0.0..=u32::MAX as f64).contains(&f) => {
                        v.push(f as u32)
                    }
                    _ => {
                        return Err(x.loc(g).err(format!(
                            "expected a tile id (an integer 0..2^32), found {}",
                            g.kind()
                        )));
                    }
                }
            }
            v
        }
        (J::Str(s), Some("base64")) => {
            let raw = data::base64(s.as_bytes()).map_err(|(_, m)| x.loc(data).err(m))?;
            let raw =
                data::decompress(raw, comp, cells as usize * 4).map_err(|m| x.loc(data).err(m))?;
            data::le_u32s(&raw).map_err(|m| x.loc(data).err(m))?
        }
        _ => {
            return Err(x.loc(data).err(format!(
                "'data': expected an array of tile ids, or a base64 string with \"encoding\": \"base64\"; found {} with encoding {:?}",
                data.kind(),
                enc.unwrap_or("csv")
            )));
        }
    };
    if gids.len() as u64 != cells {
        return Err(x.loc(data).err(format!(
            "expected {cells} tile ids ({w}x{h}), found {}",
            gids.len()
        )));
    }
    Ok(Chunk {
        loc,
        x: cx,
        y: cy,
        w,
        h,
        gids,
    })
}

fn points(x: &Js<'_>, v: &Node) -> Result<Vec<[f64; 2]>, ReadError> {
    let a = v.as_array().ok_or_else(|| {
        x.loc(v).err(format!(
            "expected an array of {{\"x\", \"y\"}} points, found {}",
            v.kind()
        ))
    })?;
    a.iter()
        .map(|p| {
            x.obj_or_err(p, "point")?;
            Ok([x.num(p, "x", None)?, x.num(p, "y", None)?])
        })
        .collect()
}

fn flag(o: &Node, k: &str) -> bool {
    matches!(
        o.get(k),
        Some(Node {
            v: J::Bool(true),
            ..
        })
    )
}

fn object(
    ld: Option<&mut Loader>,
    x: &Js<'_>,
    n: &Node,
    tilesets: &[Rc<Tileset>],
    dir: &Path,
) -> Result<Object, ReadError> {
    x.obj_or_err(n, "object")?;
    let loc = x.loc(n);
    let mut o = match (n.get("template"), ld) {
        (Some(t), Some(ld)) => {
            let src = t
                .as_str()
                .ok_or_else(|| x.loc(t).err("'template': expected a string"))?;
            ld.template(&x.loc(t), dir, src)?
        }
        (Some(t), None) => {
            return Err(x.loc(t).err(
                "a template cannot be used here (in a template or a tile's collision shapes)",
            ));
        }
        (None, _) => Object {
            loc: loc.clone(),
            x: 0.0,
            y: 0.0,
            w: 0.0,
            h: 0.0,
            rotation: 0.0,
            shape: Shape::Rect,
            props: Props::new(),
        },
    };
    o.loc = loc;
    o.x = x.num(n, "x", Some(o.x))?;
    o.y = x.num(n, "y", Some(o.y))?;
    o.w = x.num(n, "width", Some(o.w))?;
    o.h = x.num(n, "height", Some(o.h))?;
    o.rotation = x.num(n, "rotation", Some(o.rotation))?;
    if n.get("gid").is_some() {
        let gid = x.uint(n, "gid", None)?;
        let tileset = super::tileset_of(tilesets, gid).ok_or_else(|| {
            x.loc(n.get("gid").unwrap_or(n)).err(format!(
                "gid {}: expected a tile of one of the map's tilesets",
                gid & !GID_FLAGS
            ))
        })?;
        o.shape = Shape::Tile { tileset, gid };
    }
    if flag(n, "ellipse") {
        o.shape = Shape::Ellipse;
    } else if flag(n, "point") {
        o.shape = Shape::Point;
    } else if let Some(p) = n.get("polygon") {
        o.shape = Shape::Polygon(points(x, p)?);
    } else if let Some(p) = n.get("polyline") {
        o.shape = Shape::Polyline(points(x, p)?);
    } else if n.get("text").is_some() {
        o.shape = Shape::Text;
    }
    super::merge_props(&mut o.props, props(x, n)?);
    Ok(o)
}
