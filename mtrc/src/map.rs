//! The in-memory map model every reader produces and every later stage reads.
//!
//! Coordinates: world units (1 unit = the size of one target by default).
//! The grid is row-major; cell `(c, r)` (column `c`, row `r`) has index
//! `r * width + c` and covers the world square
//! `[origin.x + c·cell_size, origin.x + (c+1)·cell_size] × [origin.y + r·cell_size, origin.y + (r+1)·cell_size]`.
//! So world `x` grows with the column and world `y` grows with the row.
//! For Moving AI and bitmap files, row 0 is the first text row / top image
//! row, so world `y` points *down* the picture; for polygon maps `y` is the
//! file's own `y`. Pictures draw grid maps with row 0 at the top and polygon
//! maps with `y` up (see [`crate::render`]).

/// A 2-D point or vector in world units.
pub type Point = [f64; 2];

/// The occupancy grid of a map.
#[derive(Clone, Debug, PartialEq)]
pub struct Grid {
    /// Number of columns. [Unit: cells]
    pub width: u32,
    /// Number of rows. [Unit: cells]
    pub height: u32,
    /// Side of one square cell. [Unit: world units]
    pub cell_size: f64,
    /// World position of the outer corner of cell (0, 0). [Unit: world units]
    pub origin: Point,
    /// `true` where the cell is blocked. [Size: width·height] row-major.
    pub blocked: Vec<bool>,
}

impl Grid {
    /// A grid with every cell free.
    pub fn new_free(width: u32, height: u32, cell_size: f64, origin: Point) -> Grid {
        Grid {
            width,
            height,
            cell_size,
            origin,
            blocked: vec![false; width as usize * height as usize],
        }
    }
    /// A grid from text rows, `@` blocked and anything else free, cell size 1,
    /// origin (0, 0); row 0 is the first string. For tests and examples; rows
    /// shorter than the first are padded with free cells.
    pub fn from_ascii(rows: &[&str]) -> Grid {
        let h = rows.len() as u32;
        let w = rows.first().map_or(0, |r| r.chars().count()) as u32;
        let mut g = Grid::new_free(w, h, 1.0, [0.0, 0.0]);
        for (r, row) in rows.iter().enumerate() {
            for (c, ch) in row.chars().take(w as usize).enumerate() {
                g.blocked[r * w as usize + c] = ch == '@';
            }
        }
        g
    }
    /// Number of cells. [Unit: cells]
    pub fn len(&self) -> usize {
        self.blocked.len()
    }
    /// `true` when the grid has no cells.
    pub fn is_empty(&self) -> bool {
        self.blocked.is_empty()
    }
    /// Index of cell `(c, r)`; the caller keeps `c < width`, `r < height`.
    pub fn index(&self, c: u32, r: u32) -> usize {
        r as usize * self.width as usize + c as usize
    }
    /// `(c, r)` of a cell index.
    pub fn coords(&self, i: usize) -> (u32, u32) {
        (
            (i % self.width as usize) as u32,
            (i / self.width as usize) as u32,
        )
    }
    /// Is cell `(c, r)` blocked? Cells outside the grid count as blocked.
    pub fn is_blocked(&self, c: i64, r: i64) -> bool {
        if c < 0 || r < 0 || c >= self.width as i64 || r >= self.height as i64 {
            return true;
        }
        self.blocked[r as usize * self.width as usize + c as usize]
    }
    /// World position of the centre of cell `(c, r)`.
    pub fn center(&self, c: u32, r: u32) -> Point {
        [
            self.origin[0] + (c as f64 + 0.5) * self.cell_size,
            self.origin[1] + (r as f64 + 0.5) * self.cell_size,
        ]
    }
    /// The cell containing a world point, if inside the grid.
    pub fn cell_of(&self, p: Point) -> Option<(u32, u32)> {
        let fx = (p[0] - self.origin[0]) / self.cell_size;
        let fy = (p[1] - self.origin[1]) / self.cell_size;
        if !(fx >= 0.0 && fy >= 0.0 && fx < self.width as f64 && fy < self.height as f64) {
            return None;
        }
        Some((fx as u32, fy as u32))
    }
    /// Number of free cells.
    pub fn free_count(&self) -> usize {
        self.blocked.iter().filter(|b| !**b).count()
    }
}

/// A simple polygon ring: vertices in order, not repeated at the end.
pub type Ring = Vec<Point>;

/// An obstacle polygon with optional holes (holes are free space again).
#[derive(Clone, Debug, PartialEq)]
pub struct Polygon {
    /// Outer ring. [Unit: world units]
    pub outer: Ring,
    /// Hole rings. [Unit: world units]
    pub holes: Vec<Ring>,
}

/// The exact geometry of a polygon map.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct PolygonMap {
    /// Optional outer boundary: free space is inside it (outside is blocked).
    pub boundary: Option<Polygon>,
    /// Obstacles: free space is outside them (but inside their holes).
    pub obstacles: Vec<Polygon>,
}

impl PolygonMap {
    /// Every edge of every ring (boundary, obstacles, holes) as a segment.
    pub fn segments(&self) -> Vec<[Point; 2]> {
        let mut out = Vec::new();
        let mut ring = |r: &Ring| {
            for i in 0..r.len() {
                out.push([r[i], r[(i + 1) % r.len()]]);
            }
        };
        if let Some(b) = &self.boundary {
            ring(&b.outer);
            b.holes.iter().for_each(&mut ring);
        }
        for o in &self.obstacles {
            ring(&o.outer);
            o.holes.iter().for_each(&mut ring);
        }
        out
    }
}

/// What a reader produced: the grid, plus the exact polygons for polygon inputs.
#[derive(Clone, Debug, PartialEq)]
pub struct Map {
    /// A short name (the file stem), used in reports and pictures.
    pub name: String,
    /// The occupancy grid.
    pub grid: Grid,
    /// Exact obstacle geometry, for polygon inputs only.
    pub polygons: Option<PolygonMap>,
    /// FNV-1a 64 hash of the source file's bytes plus the reader options,
    /// so that a stale `.mtr` can be detected.
    pub source_hash: u64,
}
