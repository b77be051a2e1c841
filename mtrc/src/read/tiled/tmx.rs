//! The TMX front end: Tiled's XML maps (`.tmx`), tilesets (`.tsx`) and
//! object templates (`.tx`) into the [`super::model`] types.
//!
//! XML is parsed by `roxmltree` (which keeps byte ranges); every error names
//! the file and the line:column of the element or attribute value at fault.
//! Element and attribute names follow Tiled's map format reference.
use super::model::*;
use super::{Loader, data};
use crate::error::ReadError;
use crate::read::json::line_col;
use roxmltree::Node;
use std::path::Path;
use std::rc::Rc;

/// One parsed XML file and its name.
pub(crate) struct Xml<'a> {
    file: Rc<str>,
    bytes: &'a [u8],
}

impl<'a> Xml<'a> {
    fn loc(&self, pos: usize) -> Loc {
        let (line, col) = line_col(self.bytes, pos);
        Loc {
            file: self.file.clone(),
            line,
            col,
        }
    }
    fn at(&self, n: Node<'_, '_>) -> Loc {
        self.loc(n.range().start)
    }
    /// Where attribute `a`'s value starts (the element if it is absent).
    fn attr_loc(&self, n: Node<'_, '_>, a: &str) -> Loc {
        match n.attribute_node(a) {
            Some(at) => self.loc(at.range_value().start),
            None => self.at(n),
        }
    }
    fn num(&self, n: Node<'_, '_>, a: &str, default: Option<f64>) -> Result<f64, ReadError> {
        match n.attribute(a) {
            None => default.ok_or_else(|| {
                self.at(n).err(format!(
                    "<{}>: expected attribute '{a}'",
                    n.tag_name().name()
                ))
            }),
            Some(s) => match s.trim().parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => Err(self
                    .attr_loc(n, a)
                    .err(format!("attribute '{a}': expected a number, found {s:?}"))),
            },
        }
    }
    fn int(&self, n: Node<'_, '_>, a: &str, default: Option<i64>) -> Result<i64, ReadError> {
        match n.attribute(a) {
            None => default.ok_or_else(|| {
                self.at(n).err(format!(
                    "<{}>: expected attribute '{a}'",
                    n.tag_name().name()
                ))
            }),
            Some(s) => s.trim().parse::<i64>().map_err(|_| {
                self.attr_loc(n, a)
                    .err(format!("attribute '{a}': expected an integer, found {s:?}"))
            }),
        }
    }
    fn uint(&self, n: Node<'_, '_>, a: &str, default: Option<u32>) -> Result<u32, ReadError> {
        let v = self.int(n, a, default.map(i64::from))?;
        u32::try_from(v).map_err(|_| {
            self.attr_loc(n, a).err(format!(
                "attribute '{a}': expected an integer 0..2^32, found {v}"
            ))
        })
    }
}

/// Parses `bytes` as XML; syntax errors give the line:column of the fault.
fn document<'a>(file: &str, bytes: &'a [u8]) -> Result<roxmltree::Document<'a>, ReadError> {
    let text = core::str::from_utf8(bytes).map_err(|e| {
        let (l, c) = line_col(bytes, e.valid_up_to());
        ReadError::at(file, l, c, "expected UTF-8 text, found an invalid byte")
    })?;
    roxmltree::Document::parse(text).map_err(|e| {
        let p = e.pos();
        let msg = e.to_string();
        let msg = msg.rsplit_once(" at ").map_or(msg.as_str(), |(m, _)| m);
        ReadError::at(file, p.row, p.col, format!("XML: {msg}"))
    })
}

fn children<'a, 'i>(n: Node<'a, 'i>, tag: &'a str) -> impl Iterator<Item = Node<'a, 'i>> {
    n.children()
        .filter(move |c| c.is_element() && c.tag_name().name() == tag)
}

fn props(x: &Xml<'_>, n: Node<'_, '_>) -> Result<Props, ReadError> {
    let mut out = Props::new();
    for ps in children(n, "properties") {
        for p in children(ps, "property") {
            let name = p
                .attribute("name")
                .ok_or_else(|| x.at(p).err("<property>: expected attribute 'name'"))?;
            let value = p.attribute("value").or_else(|| p.text()).unwrap_or("");
            let v = match p.attribute("type").unwrap_or("string") {
                "bool" => match value {
                    "true" => PVal::Bool(true),
                    "false" => PVal::Bool(false),
                    _ => {
                        return Err(x.attr_loc(p, "value").err(format!(
                            "property {name:?}: expected a bool value \"true\" or \"false\", found {value:?}"
                        )));
                    }
                },
                "string" => PVal::Text(value.to_string()),
                _ => PVal::Other,
            };
            out.push((name.to_string(), v, x.at(p)));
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
    let doc = document(&file, bytes)?;
    let x = Xml { file, bytes };
    let root = doc.root_element();
    if root.tag_name().name() != "map" {
        return Err(x.at(root).err(format!(
            "expected a <map> element, found <{}> (a tileset or template is not a map)",
            root.tag_name().name()
        )));
    }
    let orientation = root.attribute("orientation").unwrap_or("orthogonal");
    if orientation != "orthogonal" {
        return Err(x.attr_loc(root, "orientation").err(format!(
            "expected orientation \"orthogonal\", found {orientation:?} (isometric, staggered and hexagonal maps are not supported)"
        )));
    }
    let mut tilesets = Vec::new();
    for t in children(root, "tileset") {
        let firstgid = x.uint(t, "firstgid", None)?;
        let mut ts = match t.attribute("source") {
            Some(src) => ld.tileset_file(&x.attr_loc(t, "source"), dir, src)?,
            None => tileset(&x, t)?,
        };
        ts.firstgid = firstgid;
        tilesets.push(Rc::new(ts));
    }
    let mut m = TiledMap {
        loc: x.at(root),
        width: x.uint(root, "width", None)?,
        height: x.uint(root, "height", None)?,
        tile_w: x.num(root, "tilewidth", None)?,
        tile_h: x.num(root, "tileheight", None)?,
        infinite: x.int(root, "infinite", Some(0))? != 0,
        tilesets,
        layers: Vec::new(),
    };
    super::check_tilesets(&m.loc, &mut m.tilesets)?;
    m.layers = layers(ld, &x, root, &m, dir)?;
    Ok(m)
}

/// Reads a tileset element (in a map or the root of a `.tsx`); firstgid 0.
pub(crate) fn tileset(x: &Xml<'_>, t: Node<'_, '_>) -> Result<Tileset, ReadError> {
    let mut tiles = Vec::new();
    for tile in children(t, "tile") {
        let id = x.uint(tile, "id", None)?;
        let mut shapes = Vec::new();
        for og in children(tile, "objectgroup") {
            for o in children(og, "object") {
                shapes.push(object(None, x, o, &[], Path::new(""))?);
            }
        }
        let img = children(tile, "image").next();
        let size = match (tile.attribute("width"), img) {
            (Some(_), _) => Some([x.num(tile, "width", None)?, x.num(tile, "height", None)?]),
            (None, Some(i)) if i.has_attribute("width") => {
                Some([x.num(i, "width", None)?, x.num(i, "height", None)?])
            }
            _ => None,
        };
        tiles.push(TileInfo {
            id,
            props: props(x, tile)?,
            shapes,
            size,
        });
    }
    super::sort_tiles(&x.at(t), &mut tiles)?;
    Ok(Tileset {
        loc: x.at(t),
        firstgid: 0,
        tile_w: x.num(t, "tilewidth", None)?,
        tile_h: x.num(t, "tileheight", None)?,
        tilecount: x.uint(t, "tilecount", Some(0))?,
        tiles,
    })
}

/// Reads a `.tsx` file.
pub(crate) fn tileset_file(file: Rc<str>, bytes: &[u8]) -> Result<Tileset, ReadError> {
    let doc = document(&file, bytes)?;
    let x = Xml { file, bytes };
    let root = doc.root_element();
    if root.tag_name().name() != "tileset" {
        return Err(x.at(root).err(format!(
            "expected a <tileset> element, found <{}>",
            root.tag_name().name()
        )));
    }
    tileset(&x, root)
}

/// Reads a `.tx` template: its object, with gids resolved by its own tileset.
pub(crate) fn template_file(
    ld: &mut Loader,
    file: Rc<str>,
    bytes: &[u8],
    dir: &Path,
) -> Result<Object, ReadError> {
    let doc = document(&file, bytes)?;
    let x = Xml { file, bytes };
    let root = doc.root_element();
    if root.tag_name().name() != "template" {
        return Err(x.at(root).err(format!(
            "expected a <template> element, found <{}>",
            root.tag_name().name()
        )));
    }
    let mut tilesets = Vec::new();
    for t in children(root, "tileset") {
        let firstgid = x.uint(t, "firstgid", None)?;
        let mut ts = match t.attribute("source") {
            Some(src) => ld.tileset_file(&x.attr_loc(t, "source"), dir, src)?,
            None => tileset(&x, t)?,
        };
        ts.firstgid = firstgid;
        tilesets.push(Rc::new(ts));
    }
    let o = children(root, "object")
        .next()
        .ok_or_else(|| x.at(root).err("<template>: expected an <object>"))?;
    object(None, &x, o, &tilesets, dir)
}

fn layers(
    ld: &mut Loader,
    x: &Xml<'_>,
    parent: Node<'_, '_>,
    m: &TiledMap,
    dir: &Path,
) -> Result<Vec<Layer>, ReadError> {
    // Groups nest no deeper than JSON values may (no input exhausts the stack).
    if parent.ancestors().count() > crate::read::json::MAX_DEPTH {
        return Err(x.at(parent).err(format!(
            "expected group layers nested at most {} deep",
            crate::read::json::MAX_DEPTH
        )));
    }
    let mut out = Vec::new();
    for n in parent.children().filter(|c| c.is_element()) {
        let kind = match n.tag_name().name() {
            "layer" => LayerKind::Tiles(tile_data(x, n, m)?),
            "objectgroup" => {
                let mut objs = Vec::new();
                for o in children(n, "object") {
                    objs.push(object(Some(ld), x, o, &m.tilesets, dir)?);
                }
                LayerKind::Objects(objs)
            }
            "imagelayer" => LayerKind::Image,
            "group" => LayerKind::Group(layers(ld, x, n, m, dir)?),
            _ => continue,
        };
        out.push(Layer {
            name: n.attribute("name").unwrap_or("").to_string(),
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

fn tile_data(x: &Xml<'_>, layer: Node<'_, '_>, m: &TiledMap) -> Result<Vec<Chunk>, ReadError> {
    let Some(d) = children(layer, "data").next() else {
        return Ok(Vec::new());
    };
    let enc = d.attribute("encoding");
    let comp = d.attribute("compression");
    let mut out = Vec::new();
    if m.infinite {
        for c in children(d, "chunk") {
            let (w, h) = (x.uint(c, "width", None)?, x.uint(c, "height", None)?);
            let (cx, cy) = (x.int(c, "x", None)?, x.int(c, "y", None)?);
            out.push(chunk(x, c, enc, comp, cx, cy, w, h)?);
        }
    } else {
        let (w, h) = (
            x.uint(layer, "width", Some(m.width))?,
            x.uint(layer, "height", Some(m.height))?,
        );
        out.push(chunk(x, d, enc, comp, 0, 0, w, h)?);
    }
    Ok(out)
}

#[allow(clippy::too_many_arguments)]
fn chunk(
    x: &Xml<'_>,
    n: Node<'_, '_>,
    enc: Option<&str>,
    comp: Option<&str>,
    cx: i64,
    cy: i64,
    w: u32,
    h: u32,
) -> Result<Chunk, ReadError> {
    let loc = x.at(n);
    let cells = w as u64 * h as u64;
    crate::read::check_size(
        &x.file,
        "layer size",
        w.max(1) as u64,
        h.max(1) as u64,
        crate::error::Hint::None,
        Some((loc.line, loc.col)),
    )?;
    // The text of the element (and where it starts, for CSV positions).
    let text_node = n.children().find(|c| c.is_text());
    let text = text_node.and_then(|t| t.text()).unwrap_or("");
    let lead = text.len() - text.trim_start().len();
    let text_pos = text_node.map_or(n.range().start, |t| t.range().start + lead);
    let text = text.trim_start();
    let gids = match enc {
        None => {
            if comp.is_some() {
                return Err(x.attr_loc(n, "compression").err(
                    "compression needs encoding=\"base64\" (XML tile data cannot be compressed)",
                ));
            }
            let mut v = Vec::new();
            for t in children(n, "tile") {
                if v.len() as u64 >= cells {
                    return Err(x
                        .at(t)
                        .err(format!("expected {cells} <tile> elements, found more")));
                }
                v.push(x.uint(t, "gid", Some(0))?);
            }
            v
        }
        Some("csv") => data::csv(text).map_err(|(off, msg)| x.loc(text_pos + off).err(msg))?,
        Some("base64") => {
            let raw =
                data::base64(text.as_bytes()).map_err(|(off, m)| x.loc(text_pos + off).err(m))?;
            let raw = data::decompress(raw, comp, cells as usize * 4)
                .map_err(|m| x.loc(text_pos).err(m))?;
            data::le_u32s(&raw).map_err(|m| x.loc(text_pos).err(m))?
        }
        Some(other) => {
            return Err(x.attr_loc(n, "encoding").err(format!(
                "expected encoding \"csv\" or \"base64\" (or none), found {other:?}"
            )));
        }
    };
    if gids.len() as u64 != cells {
        return Err(loc.err(format!(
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

fn points(x: &Xml<'_>, n: Node<'_, '_>) -> Result<Vec<[f64; 2]>, ReadError> {
    let s = n.attribute("points").unwrap_or("");
    let mut out = Vec::new();
    for p in s.split_ascii_whitespace() {
        let xy = p
            .split_once(',')
            .and_then(|(a, b)| Some([a.parse::<f64>().ok()?, b.parse::<f64>().ok()?]))
            .filter(|v| v[0].is_finite() && v[1].is_finite());
        match xy {
            Some(v) => out.push(v),
            None => {
                return Err(x.attr_loc(n, "points").err(format!(
                    "points: expected \"x,y\" pairs of numbers, found {p:?}"
                )));
            }
        }
    }
    Ok(out)
}

/// Reads an `<object>`; `ld` loads its template (not allowed in a template
/// itself or a tile's collision shapes, where `ld` is `None`).
fn object(
    ld: Option<&mut Loader>,
    x: &Xml<'_>,
    n: Node<'_, '_>,
    tilesets: &[Rc<Tileset>],
    dir: &Path,
) -> Result<Object, ReadError> {
    let loc = x.at(n);
    let mut o = match (n.attribute("template"), ld) {
        (Some(t), Some(ld)) => ld.template(&x.attr_loc(n, "template"), dir, t)?,
        (Some(_), None) => {
            return Err(x.attr_loc(n, "template").err(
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
    o.loc = loc.clone();
    o.x = x.num(n, "x", Some(o.x))?;
    o.y = x.num(n, "y", Some(o.y))?;
    o.w = x.num(n, "width", Some(o.w))?;
    o.h = x.num(n, "height", Some(o.h))?;
    o.rotation = x.num(n, "rotation", Some(o.rotation))?;
    if n.has_attribute("gid") {
        let gid = x.uint(n, "gid", None)?;
        let tileset = super::tileset_of(tilesets, gid).ok_or_else(|| {
            x.attr_loc(n, "gid").err(format!(
                "gid {}: expected a tile of one of the map's tilesets",
                gid & !GID_FLAGS
            ))
        })?;
        o.shape = Shape::Tile { tileset, gid };
    }
    for c in n.children().filter(|c| c.is_element()) {
        o.shape = match c.tag_name().name() {
            "ellipse" => Shape::Ellipse,
            "point" => Shape::Point,
            "polygon" => Shape::Polygon(points(x, c)?),
            "polyline" => Shape::Polyline(points(x, c)?),
            "text" => Shape::Text,
            _ => continue,
        };
    }
    super::merge_props(&mut o.props, props(x, n)?);
    Ok(o)
}
