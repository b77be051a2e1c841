//! Tiled levels: `.tmx` (XML) and `.tmj` (JSON) maps of the Tiled map
//! editor, with embedded or external tilesets (`.tsx`, `.tsj`) and object
//! templates (`.tx`, `.tj`), read from paths relative to the file that names
//! them.
//!
//! Flow: bytes → a front end (`tmx` or `tmj`, chosen by the first
//! non-blank byte) → one typed `model::TiledMap` → the blocking rule below
//! → world-space primitives (tile squares, polygons, polylines) → the grid.
//!
//! **Units.** One world unit is one map tile: Tiled pixel `(px, py)` is
//! world `(px / tilewidth, py / tileheight)`. So one tile is one cell at the
//! default cell size 1; `--cell-size` gives cells of that many tiles. `y`
//! points down, as in Tiled (row 0 is the top row), and pictures show the
//! map the way Tiled does.
//!
//! **What blocks** (without `--tiled-layer`): a boolean custom property
//! named `collides`, `collision`, `solid` or `blocked` set to true (an
//! untyped property with the text `true` counts too) on
//! * a tile in its tileset: the cell of every placement of that tile blocks;
//! * a tile layer, or a group around it: every non-empty cell of the layer;
//! * an object, its object layer or a group around it, or (tile objects) its
//!   tile: the object's area blocks: rectangles, polygons and ellipses (as
//!   the 32-gon around the ellipse), rotated as in Tiled; a polyline blocks
//!   the cells it passes through; points and text never block.
//!
//! Also, a tile's own collision shapes (drawn in Tiled's collision editor)
//! block wherever the tile is placed, in a tile layer or as a tile object,
//! flipped with the tile. Layer visibility does not matter (collision layers
//! are often hidden). With `--tiled-layer NAME` (repeatable) the rule is
//! replaced: only the named layers (a named group: all layers in it) count,
//! and everything in them blocks: every non-empty tile's cell, every
//! object's area, plus tiles' collision shapes. A map where nothing blocks
//! is refused with a message that says how to choose layers.
//!
//! **Cells.** A cell blocks iff its open square meets a blocking tile
//! square or object (the rule of [`crate::raster`]). Layer offsets shift
//! everything in the layer, so an offset that is not a whole number of
//! tiles blocks every cell the shifted tile touches. A finite map's grid is
//! its `width × height` tiles (what lies outside is ignored); an infinite
//! map's grid is the box of its chunks and blocking objects.
//!
//! Supported: orthogonal orientation only; tile data as XML `<tile>`
//! elements, CSV, or base64 (uncompressed, zlib, gzip, zstd); flip flags.
//! Tileset images are never read.
//!
//! **Hash.** `Loader` feeds FNV-1a with the map bytes, then for each
//! external file read (in order, once each) its path as written, a 0 byte,
//! its length (u64 LE) and its bytes; then `tiled`, the cell size (f64 LE
//! bits) and each `--tiled-layer` name followed by a 0 byte.
pub(crate) mod data;
pub(crate) mod model;
pub(crate) mod tmj;
pub(crate) mod tmx;

use crate::error::ReadError;
use crate::map::{Grid, Point};
use crate::read::{Fnv1a, ReadOptions};
use model::*;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::rc::Rc;

/// Ellipses become regular polygons of this many vertices around them.
pub const ELLIPSE_VERTICES: usize = 32;

/// Reads external files once each and hashes what it read.
pub(crate) struct Loader {
    hash: Fnv1a,
    tilesets: HashMap<PathBuf, Tileset>,
    templates: HashMap<PathBuf, Object>,
    /// Files being read (a template that names itself through a tileset chain).
    open: Vec<PathBuf>,
}

impl core::fmt::Debug for Loader {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Loader").finish_non_exhaustive()
    }
}

impl Loader {
    fn read(
        &mut self,
        from: &Loc,
        dir: &Path,
        src: &str,
    ) -> Result<(PathBuf, Rc<str>, Vec<u8>), ReadError> {
        let p = dir.join(src);
        let shown: Rc<str> = p.display().to_string().into();
        if self.open.contains(&p) {
            return Err(from.err(format!(
                "expected a file that does not refer back to itself, found {src:?}"
            )));
        }
        let bytes = std::fs::read(&p).map_err(|e| {
            from.err(format!(
                "expected the external file {src:?} at {shown}: {e}"
            ))
        })?;
        self.hash.write(src.as_bytes());
        self.hash.write(&[0]);
        self.hash.write(&(bytes.len() as u64).to_le_bytes());
        self.hash.write(&bytes);
        Ok((p, shown, bytes))
    }

    /// An external tileset (`.tsx` XML or `.tsj` JSON, told apart by content), firstgid 0.
    pub(crate) fn tileset_file(
        &mut self,
        from: &Loc,
        dir: &Path,
        src: &str,
    ) -> Result<Tileset, ReadError> {
        let key = dir.join(src);
        if let Some(t) = self.tilesets.get(&key) {
            return Ok(t.clone());
        }
        let (p, shown, bytes) = self.read(from, dir, src)?;
        let t = match first_byte(&bytes) {
            Some(b'{') => tmj::tileset_file(shown, &bytes)?,
            _ => tmx::tileset_file(shown, &bytes)?,
        };
        self.tilesets.insert(p, t.clone());
        Ok(t)
    }

    /// An object template (`.tx` XML or `.tj` JSON).
    pub(crate) fn template(
        &mut self,
        from: &Loc,
        dir: &Path,
        src: &str,
    ) -> Result<Object, ReadError> {
        let key = dir.join(src);
        if let Some(t) = self.templates.get(&key) {
            return Ok(t.clone());
        }
        let (p, shown, bytes) = self.read(from, dir, src)?;
        let tdir = p.parent().map(Path::to_path_buf).unwrap_or_default();
        self.open.push(p.clone());
        let t = match first_byte(&bytes) {
            Some(b'{') => tmj::template_file(self, shown, &bytes, &tdir),
            _ => tmx::template_file(self, shown, &bytes, &tdir),
        };
        self.open.pop();
        let t = t?;
        self.templates.insert(p, t.clone());
        Ok(t)
    }
}

fn first_byte(bytes: &[u8]) -> Option<u8> {
    let b = bytes.strip_prefix(b"\xef\xbb\xbf").unwrap_or(bytes);
    b.iter().copied().find(|b| !b.is_ascii_whitespace())
}

/// `true` when a `.json` file's bytes look like a Tiled map (`"type": "map"`
/// at the top level): a cheap byte scan first, then a parse.
pub fn looks_like_tiled_json(bytes: &[u8]) -> bool {
    let has = |k: &[u8]| bytes.windows(k.len()).any(|w| w == k);
    if !(has(b"\"tilewidth\"") && has(b"\"layers\"")) {
        return false;
    }
    crate::read::json::parse("", bytes)
        .ok()
        .is_some_and(|v| v.get("type").and_then(|t| t.as_str()) == Some("map"))
}

/// Sorts a tileset's tiles by id and refuses an id that appears twice
/// (`at`: the tileset, for the error).
pub(crate) fn sort_tiles(at: &Loc, tiles: &mut [TileInfo]) -> Result<(), ReadError> {
    tiles.sort_by_key(|t| t.id);
    match tiles.windows(2).find(|w| w[0].id == w[1].id) {
        Some(w) => Err(at.err(format!("tileset: tile id {} appears twice", w[0].id))),
        None => Ok(()),
    }
}

/// Sorts tilesets by firstgid and checks that each has one (≥ 1, distinct)
/// and a positive tile size.
pub(crate) fn check_tilesets(at: &Loc, ts: &mut [Rc<Tileset>]) -> Result<(), ReadError> {
    ts.sort_by_key(|t| t.firstgid);
    for t in ts.iter() {
        if t.firstgid == 0 {
            return Err(t.loc.err("tileset: expected firstgid ≥ 1, found 0"));
        }
        if !(t.tile_w > 0.0 && t.tile_h > 0.0) {
            return Err(t.loc.err(format!(
                "tileset: expected a positive tile size, found {}x{}",
                t.tile_w, t.tile_h
            )));
        }
    }
    if let Some(w) = ts.windows(2).find(|w| w[0].firstgid == w[1].firstgid) {
        return Err(at.err(format!("two tilesets have firstgid {}", w[0].firstgid)));
    }
    Ok(())
}

/// The tileset holding `gid` (flags ignored), if any.
pub(crate) fn tileset_of(ts: &[Rc<Tileset>], gid: u32) -> Option<Rc<Tileset>> {
    let g = gid & !GID_FLAGS;
    if g == 0 {
        return None;
    }
    let t = ts.iter().rev().find(|t| t.firstgid <= g)?;
    // Image-collection tilesets count their tiles, whose ids may skip numbers.
    let id = g - t.firstgid;
    if t.tilecount > 0 && id >= t.tilecount && t.tile(id).is_none() {
        return None;
    }
    Some(t.clone())
}

/// Properties of `over` replace those of `base` with the same name.
pub(crate) fn merge_props(base: &mut Props, over: Props) {
    for p in over {
        match base.iter_mut().find(|q| q.0 == p.0) {
            Some(q) => *q = p,
            None => base.push(p),
        }
    }
}

/// Reads a Tiled map; returns the grid and the source hash (module docs).
/// External files are found relative to the directory of `name`.
pub fn parse(name: &str, bytes: &[u8], opts: &ReadOptions) -> Result<(Grid, u64), ReadError> {
    let mut ld = Loader {
        hash: Fnv1a::default(),
        tilesets: HashMap::new(),
        templates: HashMap::new(),
        open: vec![PathBuf::from(name)],
    };
    ld.hash.write(bytes);
    let dir = Path::new(name)
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_default();
    let file: Rc<str> = name.into();
    let m = match first_byte(bytes) {
        Some(b'<') => tmx::map(&mut ld, file, bytes, &dir)?,
        Some(b'{') => tmj::map(&mut ld, file, bytes, &dir)?,
        _ => {
            return Err(ReadError::at(
                name,
                1,
                1,
                "expected a Tiled map: XML starting with '<' (.tmx) or JSON starting with '{' (.tmj)",
            ));
        }
    };
    let cs = opts.cell_size();
    let grid = build(name, &m, &opts.tiled_layers, cs)?;
    ld.hash.write(b"tiled");
    ld.hash.write(&cs.to_bits().to_le_bytes());
    for l in &opts.tiled_layers {
        ld.hash.write(l.as_bytes());
        ld.hash.write(&[0]);
    }
    Ok((grid, ld.hash.0))
}

/// A blocking primitive in world units (tiles).
enum Item {
    /// A square `[x0, x1] × [y0, y1]`.
    Square([f64; 4]),
    /// A closed polygon.
    Area(Vec<Point>),
    /// An open polyline.
    Line(Vec<Point>),
}

impl Item {
    fn points(&self) -> Vec<Point> {
        match self {
            Item::Square(r) => vec![[r[0], r[1]], [r[2], r[3]]],
            Item::Area(p) | Item::Line(p) => p.clone(),
        }
    }
}

/// Which layers count.
enum Mode<'a> {
    /// The property convention.
    Convention,
    /// `--tiled-layer`: these names.
    Named(&'a [String]),
}

struct Walk<'a> {
    m: &'a TiledMap,
    mode: Mode<'a>,
}

/// Rotates `p` about `o` by `deg` degrees clockwise on screen (y down).
fn rotate(p: Point, o: Point, deg: f64) -> Point {
    if deg == 0.0 {
        return p;
    }
    let (s, c) = deg.to_radians().sin_cos();
    let (dx, dy) = (p[0] - o[0], p[1] - o[1]);
    [o[0] + dx * c - dy * s, o[1] + dx * s + dy * c]
}

/// An object's outline in pixels (rotation applied): `(points, closed)`;
/// `None` for points, text and zero-size shapes.
fn outline(o: &Object) -> Option<(Vec<Point>, bool)> {
    let org = [o.x, o.y];
    let (pts, closed) = match &o.shape {
        Shape::Rect | Shape::Tile { .. } => {
            if !(o.w > 0.0 && o.h > 0.0) {
                return None;
            }
            let (y0, y1) = match o.shape {
                Shape::Tile { .. } => (o.y - o.h, o.y),
                _ => (o.y, o.y + o.h),
            };
            (
                vec![[o.x, y0], [o.x + o.w, y0], [o.x + o.w, y1], [o.x, y1]],
                true,
            )
        }
        Shape::Ellipse => {
            if !(o.w > 0.0 && o.h > 0.0) {
                return None;
            }
            let n = ELLIPSE_VERTICES;
            let k = 1.0 / (core::f64::consts::PI / n as f64).cos();
            let (cx, cy, rx, ry) = (
                o.x + o.w / 2.0,
                o.y + o.h / 2.0,
                o.w / 2.0 * k,
                o.h / 2.0 * k,
            );
            let pts = (0..n)
                .map(|i| {
                    let a = 2.0 * core::f64::consts::PI * i as f64 / n as f64;
                    [cx + rx * a.cos(), cy + ry * a.sin()]
                })
                .collect();
            (pts, true)
        }
        Shape::Polygon(p) if p.len() >= 2 => {
            (p.iter().map(|q| [o.x + q[0], o.y + q[1]]).collect(), true)
        }
        Shape::Polyline(p) if p.len() >= 2 => {
            (p.iter().map(|q| [o.x + q[0], o.y + q[1]]).collect(), false)
        }
        _ => return None,
    };
    Some((
        pts.into_iter()
            .map(|p| rotate(p, org, o.rotation))
            .collect(),
        closed,
    ))
}

/// The tile's image size in pixels.
fn tile_size(ts: &Tileset, info: Option<&TileInfo>) -> [f64; 2] {
    info.and_then(|i| i.size).unwrap_or([ts.tile_w, ts.tile_h])
}

/// Moves a collision-shape point (pixels in a `size` tile box) by the gid's flip flags.
fn flip(p: Point, gid: u32, size: [f64; 2]) -> Point {
    let mut q = p;
    if gid & FLIP_D != 0 {
        q = [q[1], q[0]];
    }
    if gid & FLIP_H != 0 {
        q[0] = size[0] - q[0];
    }
    if gid & FLIP_V != 0 {
        q[1] = size[1] - q[1];
    }
    q
}

impl Walk<'_> {
    fn to_world(&self, p: Point, off: Point) -> Point {
        [
            (p[0] + off[0]) / self.m.tile_w,
            (p[1] + off[1]) / self.m.tile_h,
        ]
    }

    /// A tile's collision shapes placed with the tile box's top-left at `tl`
    /// (pixels), scaled by `scale`, then rotated about `pivot` by `deg`.
    #[allow(clippy::too_many_arguments)]
    fn shapes(
        &self,
        info: Option<&TileInfo>,
        size: [f64; 2],
        gid: u32,
        tl: Point,
        scale: [f64; 2],
        pivot: Point,
        deg: f64,
        off: Point,
        out: &mut dyn FnMut(Item),
    ) {
        let Some(info) = info else { return };
        for s in &info.shapes {
            let Some((pts, closed)) = outline(s) else {
                continue;
            };
            let pts: Vec<Point> = pts
                .into_iter()
                .map(|p| {
                    let q = flip(p, gid, size);
                    let q = [tl[0] + q[0] * scale[0], tl[1] + q[1] * scale[1]];
                    self.to_world(rotate(q, pivot, deg), off)
                })
                .collect();
            out(if closed {
                Item::Area(pts)
            } else {
                Item::Line(pts)
            });
        }
    }

    fn layers(
        &self,
        ls: &[Layer],
        off: Point,
        inherited_blocks: bool,
        inherited_named: bool,
        out: &mut dyn FnMut(Item),
    ) -> Result<(), ReadError> {
        for l in ls {
            let off = [off[0] + l.offset[0], off[1] + l.offset[1]];
            let lblocks = inherited_blocks || blocks(&l.props);
            let named =
                inherited_named || matches!(self.mode, Mode::Named(n) if n.contains(&l.name));
            let counts = match self.mode {
                Mode::Convention => true,
                Mode::Named(_) => named,
            };
            match &l.kind {
                LayerKind::Group(children) => self.layers(children, off, lblocks, named, out)?,
                LayerKind::Image => {}
                LayerKind::Tiles(chunks) if counts => {
                    let all = matches!(self.mode, Mode::Named(_)) || lblocks;
                    self.tiles(chunks, off, all, out)?;
                }
                LayerKind::Objects(objs) if counts => {
                    let all = matches!(self.mode, Mode::Named(_)) || lblocks;
                    for o in objs {
                        self.object(o, off, all, out);
                    }
                }
                _ => {}
            }
        }
        Ok(())
    }

    fn tiles(
        &self,
        chunks: &[Chunk],
        off: Point,
        all: bool,
        out: &mut dyn FnMut(Item),
    ) -> Result<(), ReadError> {
        let (tw, th) = (self.m.tile_w, self.m.tile_h);
        for ch in chunks {
            // Runs of equal gids share one lookup.
            let mut last: Option<(u32, Rc<Tileset>)> = None;
            for (i, &gid) in ch.gids.iter().enumerate() {
                if gid & !GID_FLAGS == 0 {
                    continue;
                }
                let (c, r) = (
                    ((i as u32 % ch.w) as i64).saturating_add(ch.x),
                    ((i as u32 / ch.w) as i64).saturating_add(ch.y),
                );
                let ts = match &last {
                    Some((g, t)) if *g == gid & !GID_FLAGS => t.clone(),
                    _ => {
                        let t = tileset_of(&self.m.tilesets, gid).ok_or_else(|| {
                            ch.loc.err(format!(
                                "tile at column {c}, row {r}: expected a gid of one of the map's tilesets, found {}",
                                gid & !GID_FLAGS
                            ))
                        })?;
                        last = Some((gid & !GID_FLAGS, t.clone()));
                        t
                    }
                };
                let info = ts.tile((gid & !GID_FLAGS) - ts.firstgid);
                let x0 = c as f64 * tw;
                let y0 = r as f64 * th;
                if all || info.is_some_and(|i| blocks(&i.props)) {
                    let a = self.to_world([x0, y0], off);
                    let b = self.to_world([x0 + tw, y0 + th], off);
                    out(Item::Square([a[0], a[1], b[0], b[1]]));
                }
                let size = tile_size(&ts, info);
                let tl = [x0, y0 + th - size[1]];
                self.shapes(info, size, gid, tl, [1.0, 1.0], tl, 0.0, off, out);
            }
        }
        Ok(())
    }

    fn object(&self, o: &Object, off: Point, all: bool, out: &mut dyn FnMut(Item)) {
        let tile = match &o.shape {
            Shape::Tile { tileset, gid } => {
                let info = tileset.tile((gid & !GID_FLAGS) - tileset.firstgid);
                Some((tileset, *gid, info))
            }
            _ => None,
        };
        let tile_blocks = tile
            .as_ref()
            .is_some_and(|t| t.2.is_some_and(|i| blocks(&i.props)));
        if (all || blocks(&o.props) || tile_blocks)
            && let Some((pts, closed)) = outline(o)
        {
            let pts = pts.into_iter().map(|p| self.to_world(p, off)).collect();
            out(if closed {
                Item::Area(pts)
            } else {
                Item::Line(pts)
            });
        }
        if let Some((ts, gid, info)) = tile {
            let size = tile_size(ts, info);
            if size[0] > 0.0 && size[1] > 0.0 {
                let scale = [o.w / size[0], o.h / size[1]];
                self.shapes(
                    info,
                    size,
                    gid,
                    [o.x, o.y - o.h],
                    scale,
                    [o.x, o.y],
                    o.rotation,
                    off,
                    out,
                );
            }
        }
    }

    /// World box of every tile chunk (all tile layers), for infinite maps.
    fn chunk_box(&self, ls: &[Layer], off: Point, lo: &mut Point, hi: &mut Point) {
        for l in ls {
            let off = [off[0] + l.offset[0], off[1] + l.offset[1]];
            match &l.kind {
                LayerKind::Group(c) => self.chunk_box(c, off, lo, hi),
                LayerKind::Tiles(chunks) => {
                    for ch in chunks
                        .iter()
                        .filter(|c| c.gids.iter().any(|g| g & !GID_FLAGS != 0))
                    {
                        let (tw, th) = (self.m.tile_w, self.m.tile_h);
                        let a = self.to_world([ch.x as f64 * tw, ch.y as f64 * th], off);
                        let b = self.to_world(
                            [
                                ch.x.saturating_add(ch.w as i64) as f64 * tw,
                                ch.y.saturating_add(ch.h as i64) as f64 * th,
                            ],
                            off,
                        );
                        grow(lo, hi, a);
                        grow(lo, hi, b);
                    }
                }
                _ => {}
            }
        }
    }
}

fn grow(lo: &mut Point, hi: &mut Point, p: Point) {
    for k in 0..2 {
        lo[k] = lo[k].min(p[k]);
        hi[k] = hi[k].max(p[k]);
    }
}

fn layer_names(ls: &[Layer], out: &mut Vec<String>) {
    for l in ls {
        out.push(l.name.clone());
        if let LayerKind::Group(c) = &l.kind {
            layer_names(c, out);
        }
    }
}

fn build(name: &str, m: &TiledMap, named: &[String], cs: f64) -> Result<Grid, ReadError> {
    if !(m.tile_w > 0.0 && m.tile_h > 0.0) {
        return Err(m.loc.err(format!(
            "expected a positive tile size, found {}x{}",
            m.tile_w, m.tile_h
        )));
    }
    let mut names = Vec::new();
    layer_names(&m.layers, &mut names);
    let quoted = || {
        names
            .iter()
            .map(|n| format!("{n:?}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    if let Some(missing) = named.iter().find(|n| !names.contains(n)) {
        return Err(m.loc.err(format!(
            "--tiled-layer {missing:?}: no layer of that name; expected one of the map's layers {}",
            quoted()
        )));
    }
    let w = Walk {
        m,
        mode: if named.is_empty() {
            Mode::Convention
        } else {
            Mode::Named(named)
        },
    };
    // Pass 1: what blocks, and (infinite maps) the box.
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    let mut count = 0usize;
    w.layers(&m.layers, [0.0, 0.0], false, false, &mut |it| {
        count += 1;
        for p in it.points() {
            grow(&mut lo, &mut hi, p);
        }
    })?;
    if count == 0 && named.is_empty() {
        return Err(m.loc.err(format!(
            "no blocking layer: expected a tile, layer or object with a boolean property collides, collision, solid or blocked set to true, or a tile with collision shapes; name the layers that block with --tiled-layer NAME (the map's layers are {})",
            quoted()
        )));
    }
    let (lo, hi) = if m.infinite {
        w.chunk_box(&m.layers, [0.0, 0.0], &mut lo, &mut hi);
        if !(lo[0].is_finite() && hi[0].is_finite()) {
            return Err(m
                .loc
                .err("infinite map: expected at least one chunk with tiles, found none"));
        }
        (lo, hi)
    } else {
        ([0.0, 0.0], [m.width as f64, m.height as f64])
    };
    crate::read::check_size(
        name,
        "map size",
        m.width.max(1) as u64,
        m.height.max(1) as u64,
        crate::error::Hint::None,
        Some((m.loc.line, m.loc.col)),
    )?;
    let (origin, gw, gh) = crate::raster::frame_of_box(name, lo, hi, cs, "map extent")?;
    let mut g = Grid::new_free(gw, gh, cs, origin);
    let to_grid = |p: Point| [(p[0] - origin[0]) / cs, (p[1] - origin[1]) / cs];
    w.layers(&m.layers, [0.0, 0.0], false, false, &mut |it| match it {
        Item::Square(r) => {
            let a = to_grid([r[0], r[1]]);
            let b = to_grid([r[2], r[3]]);
            let c0 = a[0].floor().max(0.0);
            let c1 = (b[0].ceil() - 1.0).min(gw as f64 - 1.0);
            let r0 = a[1].floor().max(0.0);
            let r1 = (b[1].ceil() - 1.0).min(gh as f64 - 1.0);
            let mut r = r0;
            while r <= r1 {
                let mut c = c0;
                while c <= c1 {
                    g.blocked[r as usize * gw as usize + c as usize] = true;
                    c += 1.0;
                }
                r += 1.0;
            }
        }
        Item::Area(p) => {
            let ring: Vec<Point> = p.into_iter().map(to_grid).collect();
            crate::raster::fill_centres(core::slice::from_ref(&ring), gw, gh, &mut g.blocked);
            crate::raster::mark_edges(&ring, gw, gh, &mut g.blocked);
        }
        Item::Line(p) => {
            let pts: Vec<Point> = p.into_iter().map(to_grid).collect();
            for s in pts.windows(2) {
                crate::raster::mark_segment(s[0], s[1], gw, gh, &mut g.blocked);
            }
        }
    })?;
    Ok(g)
}
