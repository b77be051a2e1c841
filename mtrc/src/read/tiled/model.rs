//! What the TMX (XML) and TMJ (JSON) front ends produce: one typed model of
//! a Tiled map, with the file position of every part that an error may name.
//!
//! Units are Tiled's: pixels for positions, sizes and offsets, degrees for
//! rotation, tiles for chunk positions and layer sizes. Only what decides
//! which cells block is kept (no images, colours, parallax, wang sets).
use crate::error::ReadError;
use std::rc::Rc;

/// A position in a file: the file as shown in messages, 1-based line and byte column.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Loc {
    /// The file (the map, an external tileset or a template).
    pub file: Rc<str>,
    /// Line, from 1.
    pub line: u32,
    /// Column (byte), from 1.
    pub col: u32,
}

impl Loc {
    /// An error at this place.
    pub fn err(&self, msg: impl Into<String>) -> ReadError {
        ReadError::at(&self.file, self.line, self.col, msg)
    }
}

/// A custom property's value (only what the blocking rule needs).
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum PVal {
    /// `type="bool"` / a JSON boolean.
    Bool(bool),
    /// An untyped or string property.
    Text(String),
    /// Any other type (int, float, color, file, object, class).
    Other,
}

/// Custom properties: name, value, where.
pub(crate) type Props = Vec<(String, PVal, Loc)>;

/// The property names that make a tile, object or layer block.
pub const BLOCKING_NAMES: [&str; 4] = ["collides", "collision", "solid", "blocked"];

/// `true` when one of [`BLOCKING_NAMES`] is a boolean `true` (or, as older
/// Tiled versions wrote untyped properties, the string `"true"`).
pub(crate) fn blocks(props: &Props) -> bool {
    props.iter().any(|(n, v, _)| {
        BLOCKING_NAMES.contains(&n.as_str())
            && match v {
                PVal::Bool(b) => *b,
                PVal::Text(s) => s == "true",
                PVal::Other => false,
            }
    })
}

/// A whole map.
#[derive(Clone, Debug)]
pub(crate) struct TiledMap {
    /// The `<map>` element / top-level object.
    pub loc: Loc,
    /// Width of the map. [Unit: tiles] (ignored for infinite maps)
    pub width: u32,
    /// Height of the map. [Unit: tiles] (ignored for infinite maps)
    pub height: u32,
    /// Width of one map cell. [Unit: pixels]
    pub tile_w: f64,
    /// Height of one map cell. [Unit: pixels]
    pub tile_h: f64,
    /// Tile layers are stored as chunks.
    pub infinite: bool,
    /// Tilesets in `firstgid` order; gids resolve to them.
    pub tilesets: Vec<Rc<Tileset>>,
    /// Layers, bottom first.
    pub layers: Vec<Layer>,
}

/// A tileset with the first gid the map gives it.
#[derive(Clone, Debug)]
pub(crate) struct Tileset {
    /// Where it is defined (the `<tileset>` element, in the map or its own file).
    pub loc: Loc,
    /// Global id of its tile 0 (0 for a template's private tileset reference).
    pub firstgid: u32,
    /// Tile width. [Unit: pixels]
    pub tile_w: f64,
    /// Tile height. [Unit: pixels]
    pub tile_h: f64,
    /// Number of tiles, where given (0 = unknown).
    pub tilecount: u32,
    /// Tiles with properties, collision shapes or their own size, by id.
    pub tiles: Vec<TileInfo>,
}

impl Tileset {
    /// The entry of tile `id`, if it has one.
    pub fn tile(&self, id: u32) -> Option<&TileInfo> {
        self.tiles
            .binary_search_by_key(&id, |t| t.id)
            .ok()
            .map(|i| &self.tiles[i])
    }
}

/// One `<tile>` entry of a tileset.
#[derive(Clone, Debug)]
pub(crate) struct TileInfo {
    /// Local id in the tileset.
    pub id: u32,
    /// Its custom properties.
    pub props: Props,
    /// Collision shapes, in pixels relative to the tile image's top-left corner.
    pub shapes: Vec<Object>,
    /// Own image size (image-collection tilesets). [Unit: pixels]
    pub size: Option<[f64; 2]>,
}

/// A layer.
#[derive(Clone, Debug)]
pub(crate) struct Layer {
    /// Its name (`--tiled-layer` matches it).
    pub name: String,
    /// Its custom properties.
    pub props: Props,
    /// Its own offset (not including enclosing groups). [Unit: pixels]
    pub offset: [f64; 2],
    /// What it holds.
    pub kind: LayerKind,
}

/// What a layer holds.
#[derive(Clone, Debug)]
pub(crate) enum LayerKind {
    /// Tile data: one chunk for a finite map, the chunks of an infinite one.
    Tiles(Vec<Chunk>),
    /// An object layer.
    Objects(Vec<Object>),
    /// A group of layers.
    Group(Vec<Layer>),
    /// An image layer (never blocks).
    Image,
}

/// A rectangle of tile data.
#[derive(Clone, Debug)]
pub(crate) struct Chunk {
    /// Where its data is.
    pub loc: Loc,
    /// Column of its first tile. [Unit: tiles]
    pub x: i64,
    /// Row of its first tile. [Unit: tiles]
    pub y: i64,
    /// Width. [Unit: tiles]
    pub w: u32,
    /// Height. [Unit: tiles]
    pub h: u32,
    /// Global tile ids with flip flags, row-major. [Size: w·h]
    pub gids: Vec<u32>,
}

/// The four flip / rotation flags in the high bits of a gid.
pub const GID_FLAGS: u32 = 0xF000_0000;
/// Horizontal flip flag.
pub const FLIP_H: u32 = 0x8000_0000;
/// Vertical flip flag.
pub const FLIP_V: u32 = 0x4000_0000;
/// Anti-diagonal flip flag (x and y swapped, applied first).
pub const FLIP_D: u32 = 0x2000_0000;

/// An object's geometry.
#[derive(Clone, Debug)]
pub(crate) enum Shape {
    /// A rectangle `[x, x+w] × [y, y+h]` before rotation.
    Rect,
    /// An ellipse inscribed in the rectangle.
    Ellipse,
    /// A closed polygon, points relative to `(x, y)`. [Unit: pixels]
    Polygon(Vec<[f64; 2]>),
    /// An open polyline, points relative to `(x, y)`. [Unit: pixels]
    Polyline(Vec<[f64; 2]>),
    /// A point (no area).
    Point,
    /// A text box (never blocks).
    Text,
    /// A tile object: the tile drawn in `[x, x+w] × [y−h, y]` (bottom-left anchored).
    Tile {
        /// The tileset that holds the tile.
        tileset: Rc<Tileset>,
        /// The gid with its flip flags (the tile is `gid & !GID_FLAGS − firstgid`).
        gid: u32,
    },
}

/// An object (in an object layer, or a tile's collision shape).
#[derive(Clone, Debug)]
pub(crate) struct Object {
    /// The element / object.
    pub loc: Loc,
    /// Position. [Unit: pixels]
    pub x: f64,
    /// Position. [Unit: pixels]
    pub y: f64,
    /// Width. [Unit: pixels]
    pub w: f64,
    /// Height. [Unit: pixels]
    pub h: f64,
    /// Clockwise rotation about `(x, y)`. [Unit: degrees]
    pub rotation: f64,
    /// Geometry.
    pub shape: Shape,
    /// Its own custom properties (merged over its template's).
    pub props: Props,
}
