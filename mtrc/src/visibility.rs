//! Line of sight between two world points, the only geometric question the
//! MTR builder asks.
//!
//! In: a [`Map`] (its grid, and for polygon inputs its exact polygons).
//! Out: [`Visibility::los`]`(a, b) -> bool`, pure line of sight (no range, no
//! view angle: those are applied at run time).
//!
//! **Grid maps** ([`grid_los`]) follow the grid rule, which the runtime
//! implements independently: *a segment is blocked iff it passes through the
//! interior of a blocked cell, or through a grid vertex where the two
//! diagonally opposite cells on either side of the segment are both blocked*.
//! Grazing a blocked cell's edge or a single blocked corner is allowed.
//! Cells outside the grid count as blocked. Two decisions where the rule is
//! silent, both for measure-zero cases that cell-centre queries never hit:
//! a segment lying exactly *on* a grid line is blocked iff, somewhere along
//! it, the cells on both sides of the line are blocked (a zero-width slit
//! between two blocked cells is not a window); the end points themselves are
//! never "passed through" (a segment that ends on a vertex is judged by the
//! cells its interior enters). The traversal is an exact-order DDA
//! (Amanatides–Woo) in cell units; a crossing of the x and y grid lines
//! within 1e-9 (in units of the segment parameter) counts as passing the
//! vertex.
//!
//! **Polygon maps** ([`PolygonLos`]) test against the exact polygons of
//! [`PolygonMap::segments`]. Rule: *a segment is blocked iff some point of it
//! lies in the interior of an obstacle* (outside the boundary counts as
//! obstacle). Touching the boundary — grazing a vertex, running along an edge,
//! passing between two obstacles that touch at a corner — does not block.
//! Implementation: a proper crossing (strict orientation signs on both
//! segments) blocks at once; otherwise every touching point (an obstacle
//! vertex on the segment, or the segment's end on an edge) splits the segment
//! into pieces, and each piece's midpoint is tested for lying strictly inside
//! an obstacle.
//!
//! Why a uniform bucket grid and not parry's `Bvh` ray cast: the segments are
//! already aligned with the map grid (the map grid bounds them), the query
//! walk over buckets is the same DDA as the grid rule, there is no tree to
//! build or descend, and the touching rule above needs every touching segment
//! (parry's ray casts report the first hit with its own tolerance and treat a
//! touch as a hit). Buckets are [`BUCKET_CELLS`] map cells wide.
use crate::map::{Grid, Map, Point, PolygonMap};

/// Tolerance for "the DDA crosses the x and y grid lines at once".
/// [Unit: fraction of the segment]
const VERTEX_EPS: f64 = 1e-9;

/// Width of one segment bucket of [`PolygonLos`]. [Unit: map cells]
pub const BUCKET_CELLS: u32 = 4;

/// Line of sight on one map: the grid rule or the exact polygons.
#[derive(Debug, Clone)]
pub enum Visibility {
    /// Against the blocked cells (bitmap and Moving AI maps).
    Grid(GridLos),
    /// Against the exact polygons (polygon maps).
    Polygons(PolygonLos),
}

impl Visibility {
    /// The test appropriate for the map: exact polygons when it has them.
    pub fn for_map(map: &Map) -> Visibility {
        match &map.polygons {
            Some(p) => Visibility::Polygons(PolygonLos::new(p, &map.grid)),
            None => Visibility::Grid(GridLos::new(&map.grid)),
        }
    }

    /// Can `a` see `b`? [Unit: world coordinates]
    pub fn los(&self, a: Point, b: Point) -> bool {
        match self {
            Visibility::Grid(g) => g.los(a, b),
            Visibility::Polygons(p) => p.los(a, b),
        }
    }
}

/// The grid rule with the occupancy copied into a padded byte array (one
/// blocked cell of border all round), so the DDA walks by index steps without
/// bounds logic. Same answers as [`grid_los`] (tested).
#[derive(Debug, Clone)]
pub struct GridLos {
    grid: Grid,
    /// Padded width `width + 2`.
    stride: i64,
    /// 1 = blocked, padded. [Size: (width+2)·(height+2)]
    cells: Vec<u8>,
}

impl GridLos {
    /// Index `grid` for fast queries.
    pub fn new(grid: &Grid) -> GridLos {
        let stride = grid.width as i64 + 2;
        let mut cells = vec![1u8; stride as usize * (grid.height as usize + 2)];
        for r in 0..grid.height as usize {
            for c in 0..grid.width as usize {
                cells[(r + 1) * stride as usize + c + 1] =
                    grid.blocked[r * grid.width as usize + c] as u8;
            }
        }
        GridLos {
            grid: grid.clone(),
            stride,
            cells,
        }
    }

    /// Can `a` see `b`? The rule of [`grid_los`].
    pub fn los(&self, a: Point, b: Point) -> bool {
        let g = &self.grid;
        let cs = g.cell_size;
        let ax = (a[0] - g.origin[0]) / cs;
        let ay = (a[1] - g.origin[1]) / cs;
        let bx = (b[0] - g.origin[0]) / cs;
        let by = (b[1] - g.origin[1]) / cs;
        let dx = bx - ax;
        let dy = by - ay;
        let (w, h) = (g.width as f64, g.height as f64);
        let inside = |x: f64, y: f64| x >= 0.0 && y >= 0.0 && x <= w && y <= h;
        // The general case only; everything special goes to the plain version.
        if !(inside(ax, ay) && inside(bx, by))
            || dx == 0.0
            || dy == 0.0
            || ax.fract() == 0.0
            || ay.fract() == 0.0
        {
            return grid_los(g, a, b);
        }
        let c = ax.floor() as i64;
        let r = ay.floor() as i64;
        let (sx, sy) = (
            if dx > 0.0 { 1i64 } else { -1 },
            if dy > 0.0 { 1i64 } else { -1 },
        );
        let (mut tx, ddx) = if dx > 0.0 {
            (((c + 1) as f64 - ax) / dx, 1.0 / dx)
        } else {
            ((c as f64 - ax) / dx, -1.0 / dx)
        };
        let (mut ty, ddy) = if dy > 0.0 {
            (((r + 1) as f64 - ay) / dy, 1.0 / dy)
        } else {
            ((r as f64 - ay) / dy, -1.0 / dy)
        };
        let stride = self.stride;
        let (step_x, step_y) = (sx, sy * stride);
        let mut i = (r + 1) * stride + c + 1;
        let cells = &self.cells;
        loop {
            if cells[i as usize] != 0 {
                return false;
            }
            if tx.min(ty) >= 1.0 - VERTEX_EPS {
                return true;
            }
            if (tx - ty).abs() <= VERTEX_EPS {
                if cells[(i + step_x) as usize] != 0 && cells[(i + step_y) as usize] != 0 {
                    return false;
                }
                i += step_x + step_y;
                tx += ddx;
                ty += ddy;
            } else if tx < ty {
                i += step_x;
                tx += ddx;
            } else {
                i += step_y;
                ty += ddy;
            }
        }
    }
}

/// The grid rule (see the module docs) for world points `a`, `b`.
pub fn grid_los(grid: &Grid, a: Point, b: Point) -> bool {
    let cs = grid.cell_size;
    let ax = (a[0] - grid.origin[0]) / cs;
    let ay = (a[1] - grid.origin[1]) / cs;
    let bx = (b[0] - grid.origin[0]) / cs;
    let by = (b[1] - grid.origin[1]) / cs;
    if !(ax.is_finite() && ay.is_finite() && bx.is_finite() && by.is_finite()) {
        return false;
    }
    let (w, h) = (grid.width as f64, grid.height as f64);
    // Anything leaving the grid passes through outside cells, which are blocked
    // (a point exactly on the outer border is still inside the closed grid).
    let inside = |x: f64, y: f64| x >= 0.0 && y >= 0.0 && x <= w && y <= h;
    if !inside(ax, ay) || !inside(bx, by) {
        return false;
    }
    let blocked = |c: i64, r: i64| grid.is_blocked(c, r);
    let dx = bx - ax;
    let dy = by - ay;
    if dx == 0.0 && dy == 0.0 {
        return !blocked(ax.floor() as i64, ay.floor() as i64)
            || (ax.fract() == 0.0 || ay.fract() == 0.0)
                && !point_on_boundary_blocked(grid, ax, ay);
    }
    if dx == 0.0 && ax.fract() == 0.0 {
        return along_line(grid, ax as i64, ay, by, false);
    }
    if dy == 0.0 && ay.fract() == 0.0 {
        return along_line(grid, ay as i64, ax, bx, true);
    }
    let start = |p: f64, d: f64| -> i64 {
        let f = p.floor();
        if f == p && d < 0.0 {
            f as i64 - 1
        } else {
            f as i64
        }
    };
    let mut c = start(ax, dx);
    let mut r = start(ay, dy);
    let sx: i64 = if dx > 0.0 {
        1
    } else if dx < 0.0 {
        -1
    } else {
        0
    };
    let sy: i64 = if dy > 0.0 {
        1
    } else if dy < 0.0 {
        -1
    } else {
        0
    };
    let next = |p: f64, cell: i64, d: f64| -> (f64, f64) {
        if d > 0.0 {
            (((cell + 1) as f64 - p) / d, 1.0 / d)
        } else if d < 0.0 {
            ((cell as f64 - p) / d, -1.0 / d)
        } else {
            (f64::INFINITY, f64::INFINITY)
        }
    };
    let (mut tx, ddx) = next(ax, c, dx);
    let (mut ty, ddy) = next(ay, r, dy);
    loop {
        if blocked(c, r) {
            return false;
        }
        let t = tx.min(ty);
        if t >= 1.0 - VERTEX_EPS {
            return true;
        }
        if (tx - ty).abs() <= VERTEX_EPS {
            // Through the vertex: the two side cells form the pinch.
            if blocked(c + sx, r) && blocked(c, r + sy) {
                return false;
            }
            c += sx;
            r += sy;
            tx += ddx;
            ty += ddy;
        } else if tx < ty {
            c += sx;
            tx += ddx;
        } else {
            r += sy;
            ty += ddy;
        }
    }
}

/// A degenerate segment (one point) on a cell boundary: visible unless every
/// cell touching the point is blocked.
fn point_on_boundary_blocked(grid: &Grid, x: f64, y: f64) -> bool {
    let cs: Vec<i64> = if x.fract() == 0.0 {
        vec![x as i64 - 1, x as i64]
    } else {
        vec![x.floor() as i64]
    };
    let rs: Vec<i64> = if y.fract() == 0.0 {
        vec![y as i64 - 1, y as i64]
    } else {
        vec![y.floor() as i64]
    };
    cs.iter()
        .all(|&c| rs.iter().all(|&r| grid.is_blocked(c, r)))
}

/// A segment on the grid line `line` (x = line when `horizontal` is false,
/// y = line otherwise), from coordinate `p0` to `p1` along it.
fn along_line(grid: &Grid, line: i64, p0: f64, p1: f64, horizontal: bool) -> bool {
    let (lo, hi) = if p0 <= p1 { (p0, p1) } else { (p1, p0) };
    // (side a, side b) of the line at along-coordinate index k.
    let cell = |side: i64, k: i64| {
        if horizontal {
            grid.is_blocked(k, line + side)
        } else {
            grid.is_blocked(line + side, k)
        }
    };
    let first = lo.floor() as i64;
    let last = if hi.fract() == 0.0 {
        hi as i64 - 1
    } else {
        hi.floor() as i64
    };
    for k in first..=last.max(first) {
        // Both sides blocked along this stretch: a slit, blocked.
        if cell(-1, k) && cell(0, k) {
            return false;
        }
        // Vertex at k (strictly inside): the diagonal pairs.
        if (k as f64) > lo
            && (k as f64) < hi
            && (cell(-1, k - 1) && cell(0, k) || cell(0, k - 1) && cell(-1, k))
        {
            return false;
        }
    }
    true
}

/// Exact line of sight against polygon edges, with a uniform bucket grid.
#[derive(Debug, Clone)]
pub struct PolygonLos {
    /// Every polygon edge. [Unit: world units]
    segs: Vec<[Point; 2]>,
    /// Rings grouped per polygon: `(is_boundary, rings)`, the outer ring first.
    polys: Vec<(bool, Vec<Vec<Point>>)>,
    /// Lower-left corner of the bucket grid. [Unit: world units]
    origin: Point,
    /// Side of one bucket. [Unit: world units]
    bucket: f64,
    /// Buckets per row and per column.
    bw: u32,
    bh: u32,
    /// Segment ids per bucket, row-major. [Size: bw·bh]
    buckets: Vec<Vec<u32>>,
}

fn orient(a: Point, b: Point, c: Point) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

impl PolygonLos {
    /// Index the polygon edges over the extent of `grid` (plus every segment).
    pub fn new(pm: &PolygonMap, grid: &Grid) -> PolygonLos {
        let segs = pm.segments();
        let mut polys = Vec::new();
        if let Some(b) = &pm.boundary {
            let mut rings = vec![b.outer.clone()];
            rings.extend(b.holes.iter().cloned());
            polys.push((true, rings));
        }
        for o in &pm.obstacles {
            let mut rings = vec![o.outer.clone()];
            rings.extend(o.holes.iter().cloned());
            polys.push((false, rings));
        }
        // Bucket extent: the grid's extent united with every segment's box.
        let mut lo = grid.origin;
        let mut hi = [
            grid.origin[0] + grid.width as f64 * grid.cell_size,
            grid.origin[1] + grid.height as f64 * grid.cell_size,
        ];
        for s in &segs {
            for p in s {
                if p[0].is_finite() && p[1].is_finite() {
                    lo = [lo[0].min(p[0]), lo[1].min(p[1])];
                    hi = [hi[0].max(p[0]), hi[1].max(p[1])];
                }
            }
        }
        let bucket = (grid.cell_size * BUCKET_CELLS as f64).max(f64::MIN_POSITIVE);
        let bw = (((hi[0] - lo[0]) / bucket).ceil() as u32).clamp(1, 1 << 12);
        let bh = (((hi[1] - lo[1]) / bucket).ceil() as u32).clamp(1, 1 << 12);
        let bucket = bucket
            .max((hi[0] - lo[0]) / bw as f64)
            .max((hi[1] - lo[1]) / bh as f64);
        let mut me = PolygonLos {
            segs,
            polys,
            origin: lo,
            bucket,
            bw,
            bh,
            buckets: Vec::new(),
        };
        let mut buckets = vec![Vec::new(); bw as usize * bh as usize];
        for (i, s) in me.segs.iter().enumerate() {
            me.walk_buckets(s[0], s[1], |b| {
                if buckets[b].last() != Some(&(i as u32)) {
                    buckets[b].push(i as u32);
                }
                false
            });
        }
        me.buckets = buckets;
        me
    }

    /// Visit every bucket the closed segment `a`–`b` touches (a supercover:
    /// at a bucket corner both side buckets are visited too, and buckets are
    /// widened by a hair so a segment on a bucket line lands in both). `f`
    /// returns `true` to stop; the walk returns whether it was stopped.
    fn walk_buckets(&self, a: Point, b: Point, mut f: impl FnMut(usize) -> bool) -> bool {
        let to = |p: Point| {
            [
                (p[0] - self.origin[0]) / self.bucket,
                (p[1] - self.origin[1]) / self.bucket,
            ]
        };
        let (pa, pb) = (to(a), to(b));
        let (w, h) = (self.bw as i64, self.bh as i64);
        let eps = 1e-7;
        let clampi = |v: f64, n: i64| (v.floor() as i64).clamp(0, n - 1);
        // Walk columns; in each column, the row range the segment spans (+eps).
        let (x0, x1) = if pa[0] <= pb[0] { (pa, pb) } else { (pb, pa) };
        let c0 = clampi(x0[0] - eps, w);
        let c1 = clampi(x1[0] + eps, w);
        let dx = x1[0] - x0[0];
        for c in c0..=c1 {
            let (ya, yb) = if dx.abs() < 1e-12 {
                (x0[1], x1[1])
            } else {
                let xl = (c as f64).max(x0[0]);
                let xr = ((c + 1) as f64).min(x1[0]);
                let y = |x: f64| x0[1] + (x - x0[0]) / dx * (x1[1] - x0[1]);
                (y(xl), y(xr))
            };
            let (ylo, yhi) = if ya <= yb { (ya, yb) } else { (yb, ya) };
            for r in clampi(ylo - eps, h)..=clampi(yhi + eps, h) {
                if f(r as usize * self.bw as usize + c as usize) {
                    return true;
                }
            }
        }
        false
    }

    /// Is `p` strictly inside an obstacle (or outside the boundary)? Points
    /// on an edge (within 1e-9 world units) are not.
    fn in_obstacle_interior(&self, p: Point) -> bool {
        for s in &self.segs {
            if dist_point_seg(p, s[0], s[1]) <= 1e-9 {
                return false;
            }
        }
        let in_ring = |ring: &Vec<Point>| {
            let mut inside = false;
            let n = ring.len();
            for i in 0..n {
                let (u, v) = (ring[i], ring[(i + 1) % n]);
                if (u[1] > p[1]) != (v[1] > p[1]) {
                    let x = u[0] + (p[1] - u[1]) / (v[1] - u[1]) * (v[0] - u[0]);
                    if p[0] < x {
                        inside = !inside;
                    }
                }
            }
            inside
        };
        for (is_boundary, rings) in &self.polys {
            let inside = in_ring(&rings[0]) && !rings[1..].iter().any(in_ring);
            if *is_boundary != inside {
                return true;
            }
        }
        false
    }

    /// Can `a` see `b`? (the polygon rule of the module docs)
    pub fn los(&self, a: Point, b: Point) -> bool {
        if !(a[0].is_finite() && a[1].is_finite() && b[0].is_finite() && b[1].is_finite()) {
            return false;
        }
        let d = [b[0] - a[0], b[1] - a[1]];
        let len2 = d[0] * d[0] + d[1] * d[1];
        let mut touches: Vec<f64> = Vec::new();
        let mut blocked = false;
        let mut test = |i: usize| {
            let [c, e] = self.segs[i];
            // Orientation signs with a relative dead zone: a point within
            // rounding of the other line counts as on it (a touch, judged
            // below), so a segment through a vertex is never a "crossing"
            // because of a 1e-14 rounding error.
            let scale = (len2 * ((e[0] - c[0]).powi(2) + (e[1] - c[1]).powi(2))).sqrt() * 1e-12;
            let sg = |d: f64| {
                if d > scale {
                    1
                } else if d < -scale {
                    -1
                } else {
                    0
                }
            };
            let d1 = sg(orient(a, b, c));
            let d2 = sg(orient(a, b, e));
            let d3 = sg(orient(c, e, a));
            let d4 = sg(orient(c, e, b));
            if d1 * d2 < 0 && d3 * d4 < 0 {
                blocked = true;
                return true;
            }
            if len2 > 0.0 {
                // Touching points: an edge end on the segment, or a segment end on the edge.
                for p in [c, e] {
                    if dist_point_seg(p, a, b) <= 1e-9 {
                        let t = ((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1]) / len2;
                        touches.push(t.clamp(0.0, 1.0));
                    }
                }
            }
            false
        };
        let _ = self.walk_buckets(a, b, |bk| {
            self.buckets[bk].iter().any(|&i| test(i as usize))
        });
        if blocked {
            return false;
        }
        if len2 == 0.0 {
            return !self.in_obstacle_interior(a);
        }
        // No crossing and no touching point: the segment lies in one face, the
        // free one its ends are in (callers' ends are free points).
        if touches.is_empty() {
            return true;
        }
        // Pieces between touching points: each lies wholly inside or outside.
        touches.push(0.0);
        touches.push(1.0);
        touches.sort_by(f64::total_cmp);
        touches.dedup();
        for w in touches.windows(2) {
            if w[1] - w[0] <= 1e-12 {
                continue;
            }
            let m = 0.5 * (w[0] + w[1]);
            if self.in_obstacle_interior([a[0] + m * d[0], a[1] + m * d[1]]) {
                return false;
            }
        }
        true
    }
}

fn dist_point_seg(p: Point, a: Point, b: Point) -> f64 {
    let d = [b[0] - a[0], b[1] - a[1]];
    let l2 = d[0] * d[0] + d[1] * d[1];
    let t = if l2 > 0.0 {
        (((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1]) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let q = [a[0] + t * d[0] - p[0], a[1] + t * d[1] - p[1]];
    (q[0] * q[0] + q[1] * q[1]).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::Polygon;

    fn grid(rows: &[&str]) -> Grid {
        Grid::from_ascii(rows)
    }

    #[test]
    fn grid_open_and_blocked() {
        let g = grid(&["....", ".@..", "....", "...."]);
        assert!(grid_los(&g, [0.5, 0.5], [3.5, 0.5]));
        assert!(!grid_los(&g, [0.5, 1.5], [3.5, 1.5]));
        // Grazing the corner of the single blocked cell (1,1) at vertex (2,2)... the
        // diagonal (0.5,0.5)->(2.5,2.5) passes through the interior of (1,1): blocked.
        assert!(!grid_los(&g, [0.5, 0.5], [2.5, 2.5]));
        // Outside the grid is blocked.
        assert!(!grid_los(&g, [0.5, 0.5], [-0.5, 0.5]));
    }

    #[test]
    fn grid_pinch() {
        // Cells (1,0) and (0,1) blocked: the diagonal pinch at vertex (1,1).
        let g = grid(&[".@.", "@..", "..."]);
        assert!(!grid_los(&g, [0.5, 0.5], [1.5, 1.5]));
        // One blocked corner only: grazing allowed.
        let g2 = grid(&[".@.", "...", "..."]);
        assert!(grid_los(&g2, [0.5, 0.5], [1.5, 1.5]));
        assert!(grid_los(&g2, [0.5, 0.5], [2.5, 2.5]));
        // The other diagonal pair.
        let g3 = grid(&["@..", ".@.", "..."]);
        assert!(!grid_los(&g3, [1.5, 0.5], [0.5, 1.5]));
        let g4 = grid(&["@..", "..@", "..."]);
        assert!(grid_los(&g4, [1.5, 0.5], [0.5, 1.5]));
    }

    #[test]
    fn grid_edge_graze_and_slit() {
        // Row 1 blocked in column 1: a horizontal segment at y = 1 (on the line
        // between rows 0 and 1) grazes it.
        let g = grid(&["....", ".@..", "...."]);
        assert!(grid_los(&g, [0.5, 1.0], [3.5, 1.0]));
        // Blocked above and below the line: a slit.
        let g2 = grid(&[".@..", ".@..", "...."]);
        assert!(!grid_los(&g2, [0.5, 1.0], [3.5, 1.0]));
        // Symmetric.
        assert!(grid_los(&g, [3.5, 1.0], [0.5, 1.0]));
        assert!(!grid_los(&g2, [3.5, 1.0], [0.5, 1.0]));
    }

    #[test]
    fn grid_symmetric_random() {
        let mut s = 12345u64;
        let mut rnd = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut g = Grid::new_free(16, 16, 1.0, [0.0, 0.0]);
        for b in g.blocked.iter_mut() {
            *b = rnd() < 0.2;
        }
        for _ in 0..2000 {
            let a = [rnd() * 16.0, rnd() * 16.0];
            let b = [rnd() * 16.0, rnd() * 16.0];
            assert_eq!(grid_los(&g, a, b), grid_los(&g, b, a), "{a:?} {b:?}");
        }
    }

    #[test]
    fn fast_grid_matches_plain() {
        let mut s = 777u64;
        let mut rnd = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut g = Grid::new_free(20, 13, 0.5, [1.0, -2.0]);
        for b in g.blocked.iter_mut() {
            *b = rnd() < 0.25;
        }
        let f = GridLos::new(&g);
        for k in 0..20000 {
            let p = |u: f64, v: f64| [1.0 + u * 10.0, -2.0 + v * 6.5];
            // Mix of random points, cell centres and lattice points.
            let (a, b) = match k % 3 {
                0 => (p(rnd(), rnd()), p(rnd(), rnd())),
                1 => {
                    let q = |r: f64, n: f64| ((r * n).floor() + 0.5) / n;
                    (
                        p(q(rnd(), 20.0), q(rnd(), 13.0)),
                        p(q(rnd(), 20.0), q(rnd(), 13.0)),
                    )
                }
                _ => {
                    let q = |r: f64, n: f64| (r * n).floor() / n;
                    (p(q(rnd(), 20.0), q(rnd(), 13.0)), p(rnd(), rnd()))
                }
            };
            assert_eq!(f.los(a, b), grid_los(&g, a, b), "{a:?} {b:?}");
        }
    }

    fn square(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<Point> {
        vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1]]
    }

    #[test]
    fn polygon_rule() {
        let pm = PolygonMap {
            boundary: Some(Polygon {
                outer: square(0.0, 0.0, 10.0, 10.0),
                holes: vec![],
            }),
            obstacles: vec![
                Polygon {
                    outer: square(4.0, 4.0, 6.0, 6.0),
                    holes: vec![],
                },
                Polygon {
                    outer: square(6.0, 6.0, 8.0, 8.0),
                    holes: vec![],
                },
            ],
        };
        let g = Grid::new_free(10, 10, 1.0, [0.0, 0.0]);
        let v = PolygonLos::new(&pm, &g);
        assert!(v.los([1.0, 1.0], [9.0, 1.0]));
        assert!(!v.los([1.0, 5.0], [9.0, 5.0]));
        // Along the obstacle's bottom edge: grazing, allowed.
        assert!(v.los([1.0, 4.0], [9.0, 4.0]));
        // Through the corner (4,4) diagonally into the interior: blocked.
        assert!(!v.los([3.0, 3.0], [5.0, 5.0]));
        // Grazing the corner (4,6) from outside: allowed.
        assert!(v.los([3.0, 5.0], [5.0, 7.0]));
        // Through the corner (4,6) and on into the interior: blocked.
        assert!(!v.los([3.0, 7.0], [5.0, 5.0]));
        // Ending on the corner: allowed.
        assert!(v.los([3.0, 7.0], [4.0, 6.0]));
        // Between the two squares touching at (6,6): allowed (touching only).
        assert!(v.los([5.0, 7.0], [7.0, 5.0]));
        // Along a diagonal through the corner (6,6) shared by the two squares,
        // with coordinates that round (CatwalkAlley regression): touching only.
        let p = [5.5, 6.5];
        for k in 0..50 {
            let t = 0.6 + k as f64 * 0.0441;
            let q = [p[0] + t, p[1] - t];
            assert!(v.los(p, q) && v.los(q, p), "t {t}");
        }
        // Leaving the boundary: blocked.
        assert!(!v.los([5.0, 9.5], [5.0, 11.0]));
    }
}
