//! Line of sight between two world points, the only geometric question the
//! MTR builder asks — answered by the runtime's own rule.
//!
//! In: a [`Map`]'s occupancy grid. Out: [`Visibility::los`]`(a, b) -> bool`,
//! pure line of sight (no range, no view angle: those are applied at run
//! time).
//!
//! There is one visibility rule in the project, the grid rule of
//! `mtr_runtime::los` (a segment is blocked iff it passes through the
//! interior of a blocked cell or through a diagonal pinch; see that module),
//! and this module does not implement it: it hands the runtime's
//! [`mtr_runtime::los::line_of_sight`] a view of the compiler's grid
//! ([`Occupancy`]) with the grid's origin and cell size in `f32`, exactly as
//! the `.mtr` file stores them, and converts each query point to `f32` as
//! the runtime receives it. So an interval stored for a cell is the interval
//! under the rule the camera is judged by, on every kind of map. Polygon
//! maps are rasterized first (a cell is blocked if any part of it lies in an
//! obstacle), and their exact polygons are not consulted here: the runtime
//! knows only the grid (`DESIGN.md`, "one visibility rule", for the
//! measurements behind this choice).
use crate::map::{Grid, Map, Point};
use mtr_runtime::los::{Occupancy, line_of_sight};

/// The runtime's line of sight over a compiler grid.
#[derive(Debug, Clone)]
pub struct Visibility {
    /// Columns. [Unit: cells]
    width: u32,
    /// Rows. [Unit: cells]
    height: u32,
    /// Corner of cell (0, 0), as the `.mtr` file stores it. [Unit: world units]
    origin: [f32; 2],
    /// Cell side, as the `.mtr` file stores it. [Unit: world units]
    cell_size: f32,
    /// 1 = blocked, row-major. [Size: width·height]
    blocked: Vec<u8>,
}

impl Occupancy for Visibility {
    #[inline]
    fn grid_width(&self) -> u32 {
        self.width
    }
    #[inline]
    fn grid_height(&self) -> u32 {
        self.height
    }
    #[inline]
    fn grid_origin(&self) -> [f32; 2] {
        self.origin
    }
    #[inline]
    fn grid_cell_size(&self) -> f32 {
        self.cell_size
    }
    #[inline]
    fn cell_blocked(&self, c: u32, r: u32) -> bool {
        self.blocked[r as usize * self.width as usize + c as usize] != 0
    }
}

impl Visibility {
    /// The line of sight the runtime will apply to `grid`.
    pub fn new(grid: &Grid) -> Visibility {
        Visibility {
            width: grid.width,
            height: grid.height,
            origin: [grid.origin[0] as f32, grid.origin[1] as f32],
            cell_size: grid.cell_size as f32,
            blocked: grid.blocked.iter().map(|&b| u8::from(b)).collect(),
        }
    }

    /// The line of sight of a map (its grid; see the module docs).
    pub fn for_map(map: &Map) -> Visibility {
        Visibility::new(&map.grid)
    }

    /// Can `a` see `b`? The runtime's rule on the points rounded to `f32`.
    /// [Unit: world coordinates]
    #[inline]
    pub fn los(&self, a: Point, b: Point) -> bool {
        line_of_sight(self, [a[0] as f32, a[1] as f32], [b[0] as f32, b[1] as f32])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The adapter answers what the runtime answers on the loaded file of
    /// the same grid (origin and cell size that do not round in f32 and
    /// some that do).
    #[test]
    fn same_answers_as_the_loaded_file() {
        let mut s = 777u64;
        let mut rnd = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        for (cs, origin) in [(1.0, [0.0, 0.0]), (0.3, [1.1, -2.7])] {
            let mut g = Grid::new_free(20, 13, cs, origin);
            for b in g.blocked.iter_mut() {
                *b = rnd() < 0.25;
            }
            let bytes = mtr_format::write::write(&mtr_format::write::FileInput {
                name: "los",
                source_hash: 0,
                lambda: 1.0,
                width: g.width,
                height: g.height,
                cell_size: g.cell_size,
                origin: g.origin,
                blocked: &g.blocked,
                mtrs: &[],
                overlaps: &[],
            })
            .unwrap();
            let m = mtr_runtime::MtrMap::from_bytes(&bytes).unwrap();
            let v = Visibility::new(&g);
            let mut visible = 0;
            for _ in 0..20_000 {
                let p = |u: f64, w: f64| [origin[0] + u * 20.0 * cs, origin[1] + w * 13.0 * cs];
                let (a, b) = (p(rnd(), rnd()), p(rnd(), rnd()));
                let want = m.line_of_sight([a[0] as f32, a[1] as f32], [b[0] as f32, b[1] as f32]);
                assert_eq!(v.los(a, b), want, "{a:?} {b:?}");
                visible += usize::from(want);
            }
            assert!(visible > 1000 && visible < 19_000, "{visible}");
        }
    }
}
