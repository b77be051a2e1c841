//! Line of sight on the occupancy grid: the one visibility rule of the
//! project. The compiler computes every stored interval with it (through
//! [`Occupancy`] on its own grid) and the runtime's [`crate::sees`] judges
//! with it, so what a cell is said to see is what the camera will see.
//! The rule:
//!
//! > a segment is blocked iff it passes through the interior of a blocked
//! > cell, or through a grid vertex where the two diagonally opposite cells
//! > on either side of the segment are both blocked (no seeing through a
//! > diagonal pinch; grazing a blocked cell's edge or a single corner is
//! > allowed).
//!
//! Cells outside the grid count as blocked, so a segment with an endpoint
//! outside the closed grid rectangle is blocked. A zero-length segment is
//! visible iff its point is not inside a blocked cell's interior.
//! "Passes through" is about the closed segment: an endpoint lying on a
//! pinch vertex is blocked too. At a vertex the two quadrant cells that
//! the line does not enter lie on opposite sides; for an axis-parallel
//! segment running along a grid line both diagonal pairs straddle it, so
//! either pair blocked blocks it.
//!
//! Method: endpoints are mapped to grid coordinates in `f32`
//! (`(p − origin) / cell_size`) and then snapped to a fixed-point lattice of
//! 2⁻¹⁴ cell (`i64`); an Amanatides–Woo walk over the grid lines follows.
//! Which grid line comes next, and whether a vertical and a horizontal line
//! are crossed at the same instant (a vertex), are decided by exact integer
//! cross-multiplication, so ties at vertices are exact, never a float
//! accident. Cost O(cells crossed), no allocation. Generic over
//! [`Occupancy`] (monomorphised, so the loaded map pays nothing for it).
#![deny(
    clippy::indexing_slicing,
    clippy::arithmetic_side_effects,
    clippy::unwrap_used
)]
// All integer arithmetic below stays within ±2^62: coordinates are ≤ 2^30
// (grid sides ≤ 2^16 cells, checked at load, times 2^14) and products are of
// two such numbers. The lint cannot see that, so it is allowed per function.

use crate::map::MtrMap;

/// Fixed-point bits per cell.
const FRAC_BITS: u32 = 14;
/// One cell in fixed point.
const ONE: i64 = 1 << FRAC_BITS;
/// Largest grid side the fixed-point walk accepts (the `.mtr` loader
/// checks the same bound). [Unit: cells]
pub const MAX_SIDE: u32 = 1 << 16;

/// The occupancy grid the rule walks over. [`MtrMap`] is one (the loaded
/// file); the compiler implements it over its own grid before any file
/// exists, so both ask this module, and nothing else, whether a segment is
/// blocked.
pub trait Occupancy {
    /// Grid columns. [Unit: cells]
    fn grid_width(&self) -> u32;
    /// Grid rows. [Unit: cells]
    fn grid_height(&self) -> u32;
    /// World position of the outer corner of cell (0, 0). [Unit: world units]
    fn grid_origin(&self) -> [f32; 2];
    /// Side of one square cell. [Unit: world units]
    fn grid_cell_size(&self) -> f32;
    /// Is cell `(c, r)` blocked? Only called with `c < grid_width()` and
    /// `r < grid_height()`.
    fn cell_blocked(&self, c: u32, r: u32) -> bool;
}

impl Occupancy for MtrMap<'_> {
    #[inline]
    fn grid_width(&self) -> u32 {
        self.width()
    }
    #[inline]
    fn grid_height(&self) -> u32 {
        self.height()
    }
    #[inline]
    fn grid_origin(&self) -> [f32; 2] {
        self.origin()
    }
    #[inline]
    fn grid_cell_size(&self) -> f32 {
        self.cell_size()
    }
    #[inline]
    fn cell_blocked(&self, c: u32, r: u32) -> bool {
        // In range: c < w, r < h, and w·h fits u32 (checked at load).
        #[allow(clippy::arithmetic_side_effects)]
        let idx = r * self.width() + c;
        !self.is_free(idx)
    }
}

impl MtrMap<'_> {
    /// `true` when the segment from `a` to `b` (world units) is not blocked
    /// under the grid rule (module docs). `false` for NaN / infinite input
    /// or an endpoint outside the grid.
    pub fn line_of_sight(&self, a: [f32; 2], b: [f32; 2]) -> bool {
        line_of_sight(self, a, b)
    }
}

/// The grid rule (module docs) on any [`Occupancy`]: `true` when the
/// segment from `a` to `b` (world units) is not blocked. `false` for NaN /
/// infinite input, an endpoint outside the grid, or a grid side above
/// [`MAX_SIDE`]. Never panics, never allocates.
pub fn line_of_sight<G: Occupancy + ?Sized>(grid: &G, a: [f32; 2], b: [f32; 2]) -> bool {
    if grid.grid_width() > MAX_SIDE || grid.grid_height() > MAX_SIDE {
        return false;
    }
    let w = Walk { g: grid };
    let (Some(p), Some(q)) = (w.fixed_of(a), w.fixed_of(b)) else {
        return false;
    };
    w.los_fixed(p, q)
}

/// The walk over one grid.
struct Walk<'g, G: ?Sized> {
    g: &'g G,
}

impl<G: Occupancy + ?Sized> Walk<'_, G> {
    /// Grid coordinates in fixed point, or `None` outside `[0, W] × [0, H]`.
    fn fixed_of(&self, p: [f32; 2]) -> Option<[i64; 2]> {
        let o = self.g.grid_origin();
        let cs = self.g.grid_cell_size();
        let fx = (p[0] - o[0]) / cs;
        let fy = (p[1] - o[1]) / cs;
        let w = self.g.grid_width() as f32;
        let h = self.g.grid_height() as f32;
        if !(fx >= 0.0 && fy >= 0.0 && fx <= w && fy <= h) {
            return None;
        }
        // fx ≤ 2^16, so fx · 2^14 ≤ 2^30 is exact and fits i64.
        let sx = libm::roundf(fx * ONE as f32) as i64;
        let sy = libm::roundf(fy * ONE as f32) as i64;
        Some([sx, sy])
    }

    /// Blocked cell test with outside = blocked.
    #[inline]
    fn blocked_at(&self, c: i64, r: i64) -> bool {
        if c < 0
            || r < 0
            || c >= i64::from(self.g.grid_width())
            || r >= i64::from(self.g.grid_height())
        {
            return true;
        }
        self.g.cell_blocked(c as u32, r as u32)
    }

    /// The vertex rule at grid vertex `(k, l)` for direction `(dx, dy)`.
    #[allow(clippy::arithmetic_side_effects)]
    fn vertex_blocked(&self, k: i64, l: i64, dx: i64, dy: i64) -> bool {
        let sw = self.blocked_at(k - 1, l - 1);
        let se = self.blocked_at(k, l - 1);
        let nw = self.blocked_at(k - 1, l);
        let ne = self.blocked_at(k, l);
        let sign = dx.signum() * dy.signum();
        if sign > 0 {
            nw && se
        } else if sign < 0 {
            ne && sw
        } else {
            (nw && se) || (ne && sw)
        }
    }

    #[allow(clippy::arithmetic_side_effects)]
    fn los_fixed(&self, p: [i64; 2], q: [i64; 2]) -> bool {
        let [x0, y0] = p;
        let [x1, y1] = q;
        let dx = x1 - x0;
        let dy = y1 - y0;
        let on_x = x0 % ONE == 0; // start on a vertical grid line
        let on_y = y0 % ONE == 0;
        if dx == 0 && dy == 0 {
            // A point: blocked only inside a blocked cell's interior.
            return on_x || on_y || !self.blocked_at(x0 / ONE, y0 / ONE);
        }
        // Endpoint vertices.
        if on_x && on_y && self.vertex_blocked(x0 / ONE, y0 / ONE, dx, dy) {
            return false;
        }
        if x1 % ONE == 0 && y1 % ONE == 0 && self.vertex_blocked(x1 / ONE, y1 / ONE, dx, dy) {
            return false;
        }
        // Current column / row of the segment's interior (None: the segment
        // runs along that grid line), and the next grid line to cross.
        let sx = dx.signum();
        let sy = dy.signum();
        let mut cx: Option<i64> = match sx {
            1 => Some(x0.div_euclid(ONE)),
            -1 => Some((x0 + ONE - 1).div_euclid(ONE) - 1),
            _ => (!on_x).then(|| x0.div_euclid(ONE)),
        };
        let mut cy: Option<i64> = match sy {
            1 => Some(y0.div_euclid(ONE)),
            -1 => Some((y0 + ONE - 1).div_euclid(ONE) - 1),
            _ => (!on_y).then(|| y0.div_euclid(ONE)),
        };
        // Next line index: for +: column+1; for −: column.
        let mut kx = cx.map_or(0, |c| if sx > 0 { c + 1 } else { c });
        let mut ky = cy.map_or(0, |r| if sy > 0 { r + 1 } else { r });
        // A line k is crossed strictly before the end iff k·ONE is strictly
        // between x0 and x1 (in the direction of motion).
        let crosses_x = |k: i64| sx != 0 && (if sx > 0 { k * ONE < x1 } else { k * ONE > x1 });
        let crosses_y = |k: i64| sy != 0 && (if sy > 0 { k * ONE < y1 } else { k * ONE > y1 });
        let adx = dx.abs();
        let ady = dy.abs();
        loop {
            if let (Some(c), Some(r)) = (cx, cy)
                && self.blocked_at(c, r)
            {
                return false;
            }
            let nx = crosses_x(kx);
            let ny = crosses_y(ky);
            // Parameter of a crossing = num / den; compare num_x·|dy| with
            // num_y·|dx| (both exact in i64).
            let ord = match (nx, ny) {
                (false, false) => return true,
                (true, false) => core::cmp::Ordering::Less,
                (false, true) => core::cmp::Ordering::Greater,
                (true, true) => {
                    let num_x = (kx * ONE - x0) * sx;
                    let num_y = (ky * ONE - y0) * sy;
                    (num_x * ady).cmp(&(num_y * adx))
                }
            };
            match ord {
                core::cmp::Ordering::Less => {
                    // Cross the vertical line x = kx. If the segment runs
                    // along a horizontal line, that is a vertex.
                    if cy.is_none() && self.vertex_blocked(kx, y0 / ONE, dx, dy) {
                        return false;
                    }
                    cx = cx.map(|c| c + sx);
                    kx += sx;
                }
                core::cmp::Ordering::Greater => {
                    if cx.is_none() && self.vertex_blocked(x0 / ONE, ky, dx, dy) {
                        return false;
                    }
                    cy = cy.map(|r| r + sy);
                    ky += sy;
                }
                core::cmp::Ordering::Equal => {
                    if self.vertex_blocked(kx, ky, dx, dy) {
                        return false;
                    }
                    cx = cx.map(|c| c + sx);
                    cy = cy.map(|r| r + sy);
                    kx += sx;
                    ky += sy;
                }
            }
        }
    }
}
