//! Map readers: a file's bytes in, one [`Map`] out.
//!
//! Formats (chosen by extension, or forced with [`ReadOptions::format`]):
//!
//! | extension | format | grid | polygons |
//! |---|---|---|---|
//! | `.map` | Moving AI octile grid ([`movingai`]) | one cell per character | no |
//! | `.png` | PNG bitmap ([`bitmap`]) | one cell per pixel | no |
//! | `.pgm` `.ppm` `.pbm` `.pnm` | Netpbm P1–P6 ([`pnm`]) | one cell per pixel | no |
//! | `.geojson`, `.json` with an object | GeoJSON ([`geojson`]) | rasterized | yes |
//! | `.json` with an array | earcut ring arrays ([`earcut`]) | rasterized | yes |
//! | `.poly` starting with `poly` | Polyanya polygon map ([`poly`]) | rasterized | yes |
//! | `.poly` starting with a number | jmlien/acd2d chains ([`poly`]) | rasterized | yes |
//! | `.obj` | Wavefront OBJ, footprint on the x–z plane ([`obj`]) | rasterized | no |
//! | `.mesh` | Polyanya navigation mesh v2/v3 ([`mesh`]) | rasterized | no |
//! | `.tmx` `.tmj`, `.json` with `"type": "map"` | Tiled level ([`tiled`]) | one cell per tile | no |
//!
//! Anything else is an
//! [`ReadError::Unsupported`] error. Grid and bitmap files put row 0 at the
//! first text row / top image row (world `y` down the picture), with the
//! origin at (0, 0) and `cell_size` world units per cell (default 1).
//! Polygon maps are rasterized by [`crate::raster`].
//!
//! Invariants: no reader panics on any input; no grid above [`MAX_CELLS`]
//! cells is ever allocated (the size is checked from the header or the
//! bounding box first); [`Map::source_hash`] is FNV-1a 64 of the file's bytes
//! followed by the options that change the result.
use crate::error::ReadError;
use crate::map::Map;
use std::path::Path;

pub mod bitmap;
pub mod earcut;
pub mod geojson;
pub(crate) mod json;
pub mod mesh;
pub mod movingai;
pub mod obj;
pub mod pnm;
pub mod poly;
pub(crate) mod text;
pub mod tiled;

/// The largest grid any reader builds: 2^26 cells (64 Mi cells, a
/// 8192×8192 map; 64 MiB of `bool`). Larger requests fail before allocating.
pub const MAX_CELLS: u64 = 1 << 26;

/// A map file format.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Format {
    /// Moving AI `.map` (`type octile`).
    MovingAi,
    /// PNG bitmap.
    Png,
    /// Netpbm bitmap, P1–P6 (`.pbm`, `.pgm`, `.ppm`, `.pnm`).
    Pnm,
    /// GeoJSON Polygon / MultiPolygon features.
    GeoJson,
    /// earcut test fixture: `[[[x, y], ...], ...]`, ring 0 the outer boundary, the rest holes.
    EarcutJson,
    /// Polyanya `.poly`: `poly`, `1`, N, then N lines `k x1 y1 … xk yk`.
    Poly,
    /// jmlien/acd2d `.poly`: chain count, then per chain `k out|in`, k `x y` lines, an order line.
    Acd2dPoly,
    /// Wavefront `.obj` of extruded obstacles (y up); footprint on x–z.
    Obj,
    /// Polyanya navigation mesh `.mesh`, version 2 or 3.
    Mesh,
    /// Tiled level, TMX (XML) or TMJ (JSON), orthogonal.
    Tiled,
}

impl Format {
    /// Short lowercase name, as accepted by `--format`.
    pub fn name(self) -> &'static str {
        match self {
            Format::MovingAi => "movingai",
            Format::Png => "png",
            Format::Pnm => "pnm",
            Format::GeoJson => "geojson",
            Format::EarcutJson => "earcut",
            Format::Poly => "poly",
            Format::Acd2dPoly => "acd2d",
            Format::Obj => "obj",
            Format::Mesh => "mesh",
            Format::Tiled => "tiled",
        }
    }
    /// Every format, in a fixed order.
    pub const ALL: [Format; 10] = [
        Format::MovingAi,
        Format::Png,
        Format::Pnm,
        Format::GeoJson,
        Format::EarcutJson,
        Format::Poly,
        Format::Acd2dPoly,
        Format::Obj,
        Format::Mesh,
        Format::Tiled,
    ];
    /// Parses a [`Format::name`].
    pub fn from_name(s: &str) -> Option<Format> {
        Format::ALL.into_iter().find(|f| f.name() == s)
    }
    /// `true` for formats whose map carries exact polygons.
    pub fn is_polygonal(self) -> bool {
        matches!(
            self,
            Format::GeoJson | Format::EarcutJson | Format::Poly | Format::Acd2dPoly
        )
    }
}

impl core::fmt::Display for Format {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.name())
    }
}

/// How to read a map.
#[derive(Clone, Debug, PartialEq)]
pub struct ReadOptions {
    /// Side of one grid cell. `None` = 1. For grid and bitmap files this is
    /// the world size of one character / pixel; for polygon files the
    /// rasterization step. [Unit: world units]
    pub cell_size: Option<f64>,
    /// Bitmaps: grey level (0–255, after converting colour to luma) that
    /// separates obstacle from free. Default 128.
    pub threshold: u8,
    /// Bitmaps: `true` (default) = pixels darker than `threshold` are
    /// obstacles; `false` = pixels at or above `threshold` are obstacles.
    pub obstacle_dark: bool,
    /// Force a format instead of guessing from the extension.
    pub format: Option<Format>,
    /// Tiled levels: the layers that block (by name; a group counts for
    /// every layer in it). Empty = the property convention of [`tiled`].
    pub tiled_layers: Vec<String>,
    /// GeoJSON without a `role: boundary` feature: refused, or (with
    /// [`Boundary::Bbox`]) bounded by the obstacles' box grown by a margin.
    pub boundary: Boundary,
}

/// What bounds a GeoJSON map that has no boundary feature.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Boundary {
    /// Refuse the map: a message names the property to add.
    #[default]
    Required,
    /// The obstacles' bounding box grown by
    /// [`crate::raster::MARGIN_FRACTION`] (callers print a `warning:`).
    Bbox,
}

impl Default for ReadOptions {
    fn default() -> Self {
        ReadOptions {
            cell_size: None,
            threshold: 128,
            obstacle_dark: true,
            format: None,
            tiled_layers: Vec::new(),
            boundary: Boundary::Required,
        }
    }
}

impl ReadOptions {
    /// The cell size in effect (default 1).
    pub fn cell_size(&self) -> f64 {
        self.cell_size.unwrap_or(1.0)
    }
}

/// FNV-1a 64-bit hash state.
#[derive(Clone, Copy, Debug)]
pub struct Fnv1a(pub u64);

impl Default for Fnv1a {
    fn default() -> Self {
        Fnv1a(0xcbf2_9ce4_8422_2325)
    }
}

impl Fnv1a {
    /// Feeds bytes.
    pub fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 ^= b as u64;
            self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
}

/// FNV-1a 64 of `bytes`.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h = Fnv1a::default();
    h.write(bytes);
    h.0
}

/// The hash stored in [`Map::source_hash`]: FNV-1a 64 over the file bytes,
/// then the format name, the cell size (f64 little-endian bits), threshold
/// and obstacle side, then (only with [`Boundary::Bbox`]) the byte `b`.
/// Tiled levels hash their external files too (see [`tiled`]).
pub fn source_hash(bytes: &[u8], format: Format, opts: &ReadOptions) -> u64 {
    let mut h = Fnv1a::default();
    h.write(bytes);
    h.write(format.name().as_bytes());
    h.write(&opts.cell_size().to_bits().to_le_bytes());
    h.write(&[opts.threshold, opts.obstacle_dark as u8]);
    if opts.boundary == Boundary::Bbox {
        h.write(b"b");
    }
    h.0
}

/// Guesses the format from the extension and, for `.json` and `.poly`, the
/// first non-blank byte / token.
pub fn detect_format(name: &str, bytes: &[u8]) -> Result<Format, ReadError> {
    let ext = Path::new(name)
        .extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase())
        .unwrap_or_default();
    let first = bytes.iter().copied().find(|b| !b.is_ascii_whitespace());
    Ok(match ext.as_str() {
        "map" => Format::MovingAi,
        "png" => Format::Png,
        "pgm" | "ppm" | "pbm" | "pnm" => Format::Pnm,
        "geojson" => Format::GeoJson,
        "json" => match first {
            Some(b'[') => Format::EarcutJson,
            _ if tiled::looks_like_tiled_json(bytes) => Format::Tiled,
            _ => Format::GeoJson,
        },
        "tmx" | "tmj" => Format::Tiled,
        "tsx" | "tsj" | "tx" | "tj" => {
            return Err(ReadError::Unsupported {
                file: name.to_string(),
                msg: format!(
                    "a .{ext} file is a Tiled tileset or template, not a map; pass the .tmx or .tmj map that uses it"
                ),
            });
        }
        "poly" => match first {
            Some(b'0'..=b'9') => Format::Acd2dPoly,
            _ => Format::Poly,
        },
        "obj" => Format::Obj,
        "mesh" => Format::Mesh,
        _ => {
            return Err(ReadError::Unsupported {
                file: name.to_string(),
                msg: format!(
                    "cannot tell the format from the extension {:?}; expected one of .map .png .pgm .ppm .pbm .pnm .geojson .json .poly .obj .mesh .tmx .tmj (or pass --format)",
                    ext
                ),
            });
        }
    })
}

/// Reads a map file. The map's name is the file stem; errors name the file
/// as given in `path`.
pub fn read_map(path: &Path, opts: &ReadOptions) -> Result<Map, ReadError> {
    let shown = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|e| ReadError::Io {
        file: shown.clone(),
        source: e,
    })?;
    let bytes = without_bom(&bytes);
    let format = match opts.format {
        Some(f) => f,
        None => detect_format(&shown, bytes)?,
    };
    let mut map = read_map_bytes(&shown, bytes, format, opts)?;
    if let Some(stem) = path.file_stem().and_then(|s| s.to_str()) {
        map.name = stem.to_string();
    }
    Ok(map)
}

/// `bytes` without a leading UTF-8 byte-order mark, which editors on some
/// systems put at the start of text files (no binary format read here
/// starts with those three bytes).
fn without_bom(bytes: &[u8]) -> &[u8] {
    bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes)
}

/// Reads a map from bytes. `name` is used in errors and (its stem) as the
/// map's name. A leading UTF-8 byte-order mark is skipped.
pub fn read_map_bytes(
    name: &str,
    bytes: &[u8],
    format: Format,
    opts: &ReadOptions,
) -> Result<Map, ReadError> {
    let bytes = without_bom(bytes);
    let cs = opts.cell_size();
    if !(cs.is_finite() && cs > 0.0) {
        return Err(ReadError::inn(
            name,
            "options",
            format!("expected a positive finite cell size, found {cs}"),
        ));
    }
    let mut hash = source_hash(bytes, format, opts);
    let (grid, polygons) = match format {
        Format::MovingAi => (movingai::parse(name, bytes, cs)?, None),
        Format::Png => (bitmap::parse_png(name, bytes, opts)?, None),
        Format::Pnm => (pnm::parse(name, bytes, opts)?, None),
        Format::GeoJson => with_raster(name, geojson::parse(name, bytes, opts.boundary)?, cs)?,
        Format::EarcutJson => with_raster(name, earcut::parse(name, bytes)?, cs)?,
        Format::Poly => with_raster(name, poly::parse_polyanya(name, bytes)?, cs)?,
        Format::Acd2dPoly => with_raster(name, poly::parse_acd2d(name, bytes)?, cs)?,
        Format::Obj => (obj::parse(name, bytes, cs)?, None),
        Format::Mesh => (mesh::parse(name, bytes, cs)?, None),
        Format::Tiled => {
            let (grid, h) = tiled::parse(name, bytes, opts)?;
            hash = h;
            (grid, None)
        }
    };
    let stem = Path::new(name)
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or(name)
        .to_string();
    Ok(Map {
        name: stem,
        grid,
        polygons,
        source_hash: hash,
    })
}

/// Refuses a grid the `.mtr` format cannot hold, so a command that is to
/// write or load one says so before compiling anything: a side above
/// [`mtr_format::layout::MAX_SIDE`] cells, or coordinates the format's
/// geometry rule excludes ([`mtr_format::read::geometry_fits`] on the
/// header's `f32` values: a cell size of at least 2⁻⁶⁴, the grid within
/// 2⁶⁴ world units and within 2¹⁶ cells of the coordinate origin). The
/// message says what would fit. Reading a map does not apply it (a picture
/// of the map, or a compile timed by `bench`, needs no file);
/// [`crate::pipeline`] and the command line's compiling commands do.
///
/// # Errors
/// [`ReadError::In`] at `grid`, naming the limit.
pub fn check_encodable(name: &str, grid: &crate::map::Grid) -> Result<(), ReadError> {
    use crate::error::number;
    use mtr_format::layout::MAX_SIDE;
    use mtr_format::read::{
        GEOMETRY_RESOLUTION, MAX_COORD, MIN_CELL_SIZE, geometry_fits, grid_reach,
    };
    let (w, h) = (grid.width, grid.height);
    if w > MAX_SIDE || h > MAX_SIDE {
        return Err(ReadError::inn(
            name,
            "grid",
            format!(
                "a {w}x{h}-cell grid is wider than a .mtr file holds: at most {MAX_SIDE} cells a side (split the map, or use a larger --cell-size where the format has one)"
            ),
        ));
    }
    // As the header stores them (see `mtr_format::write`).
    let cs = grid.cell_size as f32;
    let origin = [(grid.origin[0] as f32) + 0.0, (grid.origin[1] as f32) + 0.0];
    if geometry_fits(w, h, cs, origin) {
        return Ok(());
    }
    let reach = grid_reach(w, h, cs, origin);
    let msg = if f64::from(cs).is_nan() || f64::from(cs) < MIN_CELL_SIZE {
        format!(
            "a cell size of {} is below the smallest a .mtr file holds, 2^-64 ({MIN_CELL_SIZE:.2e}); use a larger --cell-size",
            number(grid.cell_size),
        )
    } else if reach.is_nan() || reach > MAX_COORD {
        format!(
            "coordinates reach {reach:.3e} world units, beyond the 2^64 ({MAX_COORD:.2e}) a .mtr file holds; use a smaller --cell-size, or coordinates nearer the origin"
        )
    } else {
        // The same world box at a larger cell size, searched as the
        // too-large hint searches (the grid's corners move with the size).
        let lo = grid.origin;
        let hi = [
            grid.origin[0] + f64::from(w) * grid.cell_size,
            grid.origin[1] + f64::from(h) * grid.cell_size,
        ];
        let start = reach / GEOMETRY_RESOLUTION;
        let fit = crate::raster::smallest_fitting(lo, hi, start, MAX_CELLS);
        format!(
            "the grid's corners reach {} world units from the coordinate origin, more than {} cells of {} (a .mtr file keeps cells exact in f32 only within {} cells of the origin); move the map next to the origin (subtract its lower-left corner from every coordinate) or use a cell size of at least {}",
            number(reach),
            GEOMETRY_RESOLUTION,
            number(f64::from(cs)),
            GEOMETRY_RESOLUTION,
            number(fit)
        )
    };
    Err(ReadError::inn(name, "grid", msg))
}

fn with_raster(
    name: &str,
    mut pm: crate::map::PolygonMap,
    cs: f64,
) -> Result<(crate::map::Grid, Option<crate::map::PolygonMap>), ReadError> {
    crate::raster::orient_rings(&mut pm);
    let grid = crate::raster::rasterize(name, &pm, cs)?;
    Ok((grid, Some(pm)))
}

/// Fails with [`ReadError::TooLarge`] when `width·height` exceeds [`MAX_CELLS`]
/// or either side is 0.
/// With `pos`, the error is a [`ReadError::At`] at that line and column.
pub(crate) fn check_size(
    name: &str,
    what: &str,
    width: u64,
    height: u64,
    hint: crate::error::Hint,
    pos: Option<(u32, u32)>,
) -> Result<(), ReadError> {
    let cells = width as u128 * height as u128;
    if cells > MAX_CELLS as u128 || width > u32::MAX as u64 || height > u32::MAX as u64 {
        if let Some((line, col)) = pos {
            return Err(ReadError::at(
                name,
                line,
                col,
                format!(
                    "map too large: {what} gives {width}x{height} = {cells} cells; expected at most {MAX_CELLS} cells{hint}"
                ),
            ));
        }
        return Err(ReadError::TooLarge {
            file: name.to_string(),
            what: what.to_string(),
            width,
            height,
            cells,
            limit: MAX_CELLS,
            hint,
        });
    }
    if width == 0 || height == 0 {
        let msg = format!("expected a map of at least 1x1 cells, found {width}x{height}");
        if let Some((line, col)) = pos {
            return Err(ReadError::at(name, line, col, msg));
        }
        return Err(ReadError::inn(name, what, msg));
    }
    Ok(())
}
