//! Polygon maps onto the occupancy grid, and polygon validation.
//!
//! **Grid placement.** The grid covers the bounding box of the boundary's
//! outer ring (or, without a boundary, of all obstacles' outer rings, grown
//! by [`MARGIN_FRACTION`] of its larger side on every side). Its
//! origin is the box's minimum corner rounded *down* to a multiple of the
//! cell size `cs`, its width and height the box's maximum rounded *up*
//! (at least one cell each). A grid over [`crate::read::MAX_CELLS`] cells is
//! refused before anything is allocated.
//!
//! **Rule for partly covered cells.** A cell is *blocked iff any part of its
//! open square lies in an obstacle or outside the boundary*; equivalently,
//! it is blocked iff its centre lies in an obstacle (or outside the
//! boundary, or in a hole of the boundary), or some polygon edge passes
//! through the cell's open interior. So a cell is free only when all of it
//! is free space: thin walls and small obstacles always block at least one
//! cell, and an edge that runs exactly along a grid line blocks nothing on
//! its free side. For simple polygons this equals "the area of
//! (cell ∩ obstacles) is positive", which the tests check against polygon
//! clipping, an independent method. Conservative for motion (a target never
//! stands in a cell that touches an obstacle) at the cost of narrowing
//! gaps by up to one cell on each side; a gap of width ≥ 2·cs always leaves
//! at least one free cell row.
//!
//! **Orientation** ([`orient_rings`]): after reading, outer rings are
//! counter-clockwise and holes clockwise (y up).
//!
//! **Validation** ([`clean_ring`]): coordinates must be finite; repeated
//! consecutive vertices and a closing vertex equal to the first are dropped;
//! zero-width spikes (the ring doubling back on itself) are removed;
//! a ring needs at least 3 distinct vertices; two edges may touch at a
//! vertex (a pinch, common in polygonised grid maps) but may not cross
//! or overlap along a stretch, and no edge may double back on the previous
//! one.
use crate::error::{Hint, ReadError};
use crate::map::{Grid, Point, PolygonMap, Ring};

/// Cleans and checks one ring; `Err` says what is wrong (the caller adds
/// the file and the place).
pub fn clean_ring(raw: &[Point]) -> Result<Ring, String> {
    clean_ring_with(raw, false)
}

/// [`clean_ring`], optionally letting edges cross (the region is then the
/// even–odd fill of the ring). Only the earcut fixtures use this: they are
/// triangulation stress tests with deliberate small self-intersections.
pub fn clean_ring_with(raw: &[Point], allow_crossings: bool) -> Result<Ring, String> {
    for (i, p) in raw.iter().enumerate() {
        if !(p[0].is_finite() && p[1].is_finite()) {
            return Err(format!(
                "vertex {i} is ({}, {}); expected finite coordinates",
                p[0], p[1]
            ));
        }
    }
    let mut ring: Ring = Vec::with_capacity(raw.len());
    for &p in raw {
        if ring.last() != Some(&p) {
            ring.push(p);
        }
    }
    while ring.len() > 1 && ring.first() == ring.last() {
        ring.pop();
    }
    remove_spikes(&mut ring);
    if ring.len() < 3 {
        return Err(format!(
            "open or degenerate ring: expected at least 3 distinct vertices, found {}",
            ring.len()
        ));
    }
    if let Some((i, j)) = self_intersection(&ring).filter(|_| !allow_crossings) {
        let n = ring.len();
        return Err(format!(
            "self-intersecting ring: edge {i} ({:?} to {:?}) crosses edge {j} ({:?} to {:?}); expected a simple polygon",
            ring[i],
            ring[(i + 1) % n],
            ring[j],
            ring[(j + 1) % n]
        ));
    }
    let area = signed_area(&ring);
    if area == 0.0 {
        return Err("ring has zero area; expected a polygon with an inside".into());
    }
    Ok(ring)
}

/// Puts every ring in a standard orientation: outer rings (boundary and
/// obstacles) counter-clockwise and holes clockwise, with the *y-up*
/// convention of [`signed_area`] (positive = counter-clockwise). In a
/// picture, where y points down, outer rings therefore run clockwise.
/// Rasterization does not depend on it; consumers of the exact polygons may.
pub fn orient_rings(pm: &mut PolygonMap) {
    let fix = |r: &mut Ring, ccw: bool| {
        if (signed_area(r) > 0.0) != ccw {
            r.reverse();
        }
    };
    for p in pm.boundary.iter_mut().chain(pm.obstacles.iter_mut()) {
        fix(&mut p.outer, true);
        for h in &mut p.holes {
            fix(h, false);
        }
    }
}

/// Removes zero-width spikes: a vertex `b` whose neighbours `a`, `c` are
/// collinear with it and where the ring doubles back (`a → b → c` reverses).
/// Such a spike encloses no area, so removing it leaves the region as it is;
/// real files (the earcut `water-huge.json` fixture) have them.
fn remove_spikes(ring: &mut Ring) {
    let mut i = 0;
    let mut since_change = 0;
    while ring.len() >= 3 && since_change <= ring.len() {
        let n = ring.len();
        let (a, b, c) = (ring[(i + n - 1) % n], ring[i % n], ring[(i + 1) % n]);
        let dot = (b[0] - a[0]) * (c[0] - b[0]) + (b[1] - a[1]) * (c[1] - b[1]);
        if orient(a, b, c) == 0.0 && dot < 0.0 || a == b {
            ring.remove(i % n);
            i = (i + n - 2) % (n - 1).max(1);
            since_change = 0;
        } else {
            i = (i + 1) % n;
            since_change += 1;
        }
    }
}

/// Signed area (positive = counter-clockwise with y up).
pub fn signed_area(r: &[Point]) -> f64 {
    let mut a = 0.0;
    for i in 0..r.len() {
        let (p, q) = (r[i], r[(i + 1) % r.len()]);
        a += p[0] * q[1] - q[0] * p[1];
    }
    a / 2.0
}

fn orient(a: Point, b: Point, c: Point) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

/// Do segments `ab` and `cd` cross properly or overlap along a stretch?
/// Touching at a single point is allowed.
fn bad_pair(a: Point, b: Point, c: Point, d: Point) -> bool {
    let (o1, o2, o3, o4) = (
        orient(a, b, c),
        orient(a, b, d),
        orient(c, d, a),
        orient(c, d, b),
    );
    if o1 * o2 < 0.0 && o3 * o4 < 0.0 {
        return true;
    }
    if o1 == 0.0 && o2 == 0.0 {
        // Collinear: overlap of positive length along the dominant axis?
        let k = if (b[0] - a[0]).abs() >= (b[1] - a[1]).abs() {
            0
        } else {
            1
        };
        let (l1, h1) = (a[k].min(b[k]), a[k].max(b[k]));
        let (l2, h2) = (c[k].min(d[k]), c[k].max(d[k]));
        return l1.max(l2) < h1.min(h2);
    }
    false
}

/// First pair of edges `(i, j)`, `i < j`, that cross or overlap, if any.
/// Edge `i` runs from vertex `i` to `i + 1`. A sweep over x keeps it near
/// linear for typical rings.
pub fn self_intersection(r: &[Point]) -> Option<(usize, usize)> {
    let n = r.len();
    // Adjacent edges that double back (a spike).
    for i in 0..n {
        let (a, b, c) = (r[i], r[(i + 1) % n], r[(i + 2) % n]);
        let dot = (b[0] - a[0]) * (c[0] - b[0]) + (b[1] - a[1]) * (c[1] - b[1]);
        if orient(a, b, c) == 0.0 && dot < 0.0 {
            return Some((i, (i + 1) % n).min(((i + 1) % n, i)));
        }
    }
    let mut order: Vec<usize> = (0..n).collect();
    let minx = |i: usize| r[i][0].min(r[(i + 1) % n][0]);
    order.sort_by(|&a, &b| minx(a).total_cmp(&minx(b)).then(a.cmp(&b)));
    let mut found: Option<(usize, usize)> = None;
    for (k, &i) in order.iter().enumerate() {
        let (a, b) = (r[i], r[(i + 1) % n]);
        let maxx = a[0].max(b[0]);
        let (ylo, yhi) = (a[1].min(b[1]), a[1].max(b[1]));
        for &j in &order[k + 1..] {
            if minx(j) > maxx {
                break;
            }
            if j == (i + 1) % n || i == (j + 1) % n {
                continue;
            }
            let (c, d) = (r[j], r[(j + 1) % n]);
            if c[1].max(d[1]) < ylo || c[1].min(d[1]) > yhi {
                continue;
            }
            if bad_pair(a, b, c, d) {
                let p = (i.min(j), i.max(j));
                if found.is_none_or(|f| p < f) {
                    found = Some(p);
                }
            }
        }
    }
    found
}

/// Placement of the grid for a polygon map: origin, width, height.
pub fn grid_frame(name: &str, pm: &PolygonMap, cs: f64) -> Result<(Point, u32, u32), ReadError> {
    let mut lo = [f64::INFINITY; 2];
    let mut hi = [f64::NEG_INFINITY; 2];
    let mut grow = |r: &Ring| {
        for p in r {
            for k in 0..2 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
    };
    match &pm.boundary {
        Some(b) => grow(&b.outer),
        None => pm.obstacles.iter().for_each(|o| grow(&o.outer)),
    }
    if !(lo[0].is_finite() && hi[0].is_finite() && lo[1].is_finite() && hi[1].is_finite()) {
        return Err(ReadError::inn(
            name,
            "polygons",
            "expected at least one polygon, found none",
        ));
    }
    if pm.boundary.is_none() {
        grow_margin(&mut lo, &mut hi, cs);
    }
    frame_of_box(name, lo, hi, cs, "bounding box")
}

/// Without a boundary the obstacles' box is grown on every side by
/// [`MARGIN_FRACTION`] of its larger side (at least one cell), so that free
/// space surrounds the obstacles.
pub const MARGIN_FRACTION: f64 = 0.05;

pub(crate) fn grow_margin(lo: &mut Point, hi: &mut Point, cs: f64) {
    let m = ((hi[0] - lo[0]).max(hi[1] - lo[1]) * MARGIN_FRACTION).max(cs);
    for k in 0..2 {
        lo[k] -= m;
        hi[k] += m;
    }
}

/// The cell size a too-large map's error suggests keeps the grid at or
/// under this many cells (1024 × 1024: about a second to compile on one
/// core, see BENCHMARKS.md). [Unit: cells]
pub const SUGGESTED_CELLS: u64 = 1 << 20;

/// Largest coordinate magnitude a map may use: the `.mtr` format's
/// ([`mtr_format::read::MAX_COORD`], 2⁶⁴; its geometry rule also keeps the
/// grid within 2¹⁶ cells of the origin, which
/// [`crate::read::check_encodable`] checks before a map is compiled). [Unit: world units]
pub const MAX_COORD: f64 = mtr_format::read::MAX_COORD;

/// Width and height of the grid over `lo..hi` at cell size `cs`, as floats
/// (they may be huge or infinite).
fn frame_size(lo: Point, hi: Point, cs: f64) -> (f64, f64) {
    let w = ((hi[0] / cs).ceil() - (lo[0] / cs).floor()).max(1.0);
    let h = ((hi[1] / cs).ceil() - (lo[1] / cs).floor()).max(1.0);
    (w, h)
}

/// Whether the grid over `lo..hi` at cell size `cs` has at most `limit`
/// cells and is one a `.mtr` file holds: at most
/// [`mtr_format::layout::MAX_SIDE`] cells a side and within the format's
/// geometry rule ([`mtr_format::read::geometry_fits`]).
fn fits(lo: Point, hi: Point, cs: f64, limit: u64) -> bool {
    let (w, h) = frame_size(lo, hi, cs);
    let side = f64::from(mtr_format::layout::MAX_SIDE);
    if !(w * h <= limit as f64 && w <= side && h <= side) {
        return false;
    }
    let origin = [
        ((lo[0] / cs).floor() * cs) as f32 + 0.0,
        ((lo[1] / cs).floor() * cs) as f32 + 0.0,
    ];
    mtr_format::read::geometry_fits(w as u32, h as u32, cs as f32, origin)
}

/// `x` rounded up to three significant digits, as the nearest double to
/// that decimal (so it prints as written).
pub(crate) fn round_up_3(x: f64) -> f64 {
    let e = x.log10().floor() as i32;
    let k = 2 - e;
    if k > 0 {
        let p = 10f64.powi(k);
        (x * p).ceil() / p
    } else {
        let p = 10f64.powi(-k);
        (x / p).ceil() * p
    }
}

/// The round cell sizes 1, 2, 2.5, 5 × 10^k, from the first one ≥ `x`.
fn round_sizes_from(x: f64) -> impl Iterator<Item = f64> {
    let e0 = x.log10().floor() as i32 - 1;
    (e0..e0 + 40)
        .flat_map(|e| {
            [1.0, 2.0, 2.5, 5.0].into_iter().map(move |m| {
                if e >= 0 {
                    m * 10f64.powi(e)
                } else {
                    m / 10f64.powi(-e)
                }
            })
        })
        .filter(move |&c| c >= x)
}

/// The smallest cell size of three significant digits, from `start` up,
/// whose grid over `lo..hi` [`fits`] `limit` cells and the `.mtr` format
/// (after 10,000 tries of 0.1 % more, the last one tried).
pub(crate) fn smallest_fitting(lo: Point, hi: Point, start: f64, limit: u64) -> f64 {
    let mut smallest = round_up_3(start);
    for _ in 0..10_000 {
        if fits(lo, hi, smallest, limit) {
            break;
        }
        smallest = round_up_3(smallest * 1.001);
    }
    smallest
}

/// The advice for a box too large at its cell size: the smallest cell size
/// (three significant digits) whose grid fits [`crate::read::MAX_CELLS`],
/// and the first round size at least that big whose grid has at most
/// [`SUGGESTED_CELLS`] cells. `None` when the box is not finite.
pub fn cell_size_hint(lo: Point, hi: Point) -> Option<Hint> {
    let area = (hi[0] - lo[0]).max(0.0) * (hi[1] - lo[1]).max(0.0);
    let side = (hi[0] - lo[0]).max(hi[1] - lo[1]);
    if !(area.is_finite() && side.is_finite() && side > 0.0) {
        return None;
    }
    let limit = crate::read::MAX_CELLS;
    // w·h ≥ area/cs², each side ≥ side/cs, and the farthest corner is at
    // most 2¹⁶ cells from the origin: a lower bound to start from.
    let reach = [lo[0], lo[1], hi[0], hi[1]]
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()));
    let start = (area / limit as f64)
        .sqrt()
        .max(side / limit.min(u64::from(mtr_format::layout::MAX_SIDE)) as f64)
        .max(reach / mtr_format::read::GEOMETRY_RESOLUTION);
    let smallest = smallest_fitting(lo, hi, start, limit);
    let suggested = round_sizes_from(smallest).find(|&c| fits(lo, hi, c, SUGGESTED_CELLS))?;
    let (w, h) = frame_size(lo, hi, suggested);
    Some(Hint::CellSize(Box::new(crate::error::CellSizeAdvice {
        smallest,
        suggested,
        grid: (w as u64, h as u64),
    })))
}

/// Grid placement for a box: origin rounded down, size rounded up, checked
/// against the cell limit. A box too large for `cs` gets a
/// [`ReadError::TooLarge`] with [`cell_size_hint`]'s advice; coordinates
/// beyond [`MAX_COORD`] get a plain message.
pub(crate) fn frame_of_box(
    name: &str,
    lo: Point,
    hi: Point,
    cs: f64,
    what: &str,
) -> Result<(Point, u32, u32), ReadError> {
    if let Some(v) = [lo[0], lo[1], hi[0], hi[1]]
        .into_iter()
        .find(|v| v.is_nan() || v.abs() > MAX_COORD)
    {
        return Err(ReadError::inn(
            name,
            what,
            format!(
                "coordinate {v:e} is out of range: world coordinates must lie within ±2^64 (±1.8e19), the .mtr format's limit"
            ),
        ));
    }
    let c0 = (lo[0] / cs).floor();
    let r0 = (lo[1] / cs).floor();
    let (w, h) = frame_size(lo, hi, cs);
    let cells = w * h;
    if cells.is_nan() || cells > crate::read::MAX_CELLS as f64 {
        let hint = cell_size_hint(lo, hi).unwrap_or(Hint::None);
        if w > u32::MAX as f64 || h > u32::MAX as f64 {
            // Too large to count in cells: say it in world units.
            return Err(ReadError::inn(
                name,
                what,
                format!(
                    "map too large: {} x {} world units is more than {} cells at cell size {}{hint}",
                    crate::error::number(hi[0] - lo[0]),
                    crate::error::number(hi[1] - lo[1]),
                    crate::read::MAX_CELLS,
                    crate::error::number(cs)
                ),
            ));
        }
        return Err(ReadError::TooLarge {
            file: name.to_string(),
            what: format!("{what} / cell size {cs}"),
            width: w as u64,
            height: h as u64,
            cells: w as u128 * h as u128,
            limit: crate::read::MAX_CELLS,
            hint,
        });
    }
    crate::read::check_size(
        name,
        "bounding box / cell size",
        w as u64,
        h as u64,
        Hint::None,
        None,
    )?;
    Ok(([c0 * cs, r0 * cs], w as u32, h as u32))
}

/// Rasterizes a (validated) polygon map at cell size `cs` by the rule in the
/// module docs.
pub fn rasterize(name: &str, pm: &PolygonMap, cs: f64) -> Result<Grid, ReadError> {
    let (origin, w, h) = grid_frame(name, pm, cs)?;
    let mut grid = Grid::new_free(w, h, cs, origin);
    let to_grid = |r: &Ring| -> Vec<Point> {
        r.iter()
            .map(|p| [(p[0] - origin[0]) / cs, (p[1] - origin[1]) / cs])
            .collect()
    };
    // Centres outside the boundary (or inside its holes) are blocked.
    if let Some(b) = &pm.boundary {
        let mut rings = vec![to_grid(&b.outer)];
        rings.extend(b.holes.iter().map(to_grid));
        let mut inside = vec![false; grid.len()];
        fill_centres(&rings, w, h, &mut inside);
        for (bl, ins) in grid.blocked.iter_mut().zip(&inside) {
            *bl = !*ins;
        }
        for r in &rings {
            mark_edges(r, w, h, &mut grid.blocked);
        }
    }
    for o in &pm.obstacles {
        let mut rings = vec![to_grid(&o.outer)];
        rings.extend(o.holes.iter().map(to_grid));
        fill_centres(&rings, w, h, &mut grid.blocked);
        for r in &rings {
            mark_edges(r, w, h, &mut grid.blocked);
        }
    }
    Ok(grid)
}

/// Sets `out[cell] = true` for every cell whose centre is inside the region
/// bounded by `rings` (even–odd rule), rings in grid units.
pub(crate) fn fill_centres(rings: &[Vec<Point>], w: u32, h: u32, out: &mut [bool]) {
    let (mut ylo, mut yhi) = (f64::INFINITY, f64::NEG_INFINITY);
    for r in rings {
        for p in r {
            ylo = ylo.min(p[1]);
            yhi = yhi.max(p[1]);
        }
    }
    if ylo >= h as f64 || yhi <= 0.0 {
        return;
    }
    let r0 = (ylo - 0.5).ceil().max(0.0) as u32;
    let r1 = ((yhi - 0.5).floor().min(h as f64 - 1.0)).max(-1.0);
    if r1 < 0.0 {
        return;
    }
    let mut xs: Vec<f64> = Vec::new();
    for row in r0..=r1 as u32 {
        let yc = row as f64 + 0.5;
        xs.clear();
        for r in rings {
            for i in 0..r.len() {
                let (a, b) = (r[i], r[(i + 1) % r.len()]);
                if (a[1] <= yc) != (b[1] <= yc) {
                    xs.push(a[0] + (yc - a[1]) * (b[0] - a[0]) / (b[1] - a[1]));
                }
            }
        }
        xs.sort_by(f64::total_cmp);
        for pair in xs.chunks_exact(2) {
            // Cells whose centre c + 0.5 lies in [x0, x1).
            let c0 = (pair[0] - 0.5).ceil().max(0.0);
            let c1 = (pair[1] - 0.5).ceil().min(w as f64);
            let mut c = c0;
            while c < c1 {
                out[row as usize * w as usize + c as usize] = true;
                c += 1.0;
            }
        }
    }
}

/// Marks every cell whose open square the closed ring's edges pass through
/// (rings in grid units; cells outside the grid are ignored).
pub(crate) fn mark_edges(ring: &[Point], w: u32, h: u32, out: &mut [bool]) {
    for i in 0..ring.len() {
        mark_segment(ring[i], ring[(i + 1) % ring.len()], w, h, out);
    }
}

/// Marks the cells whose open interior the closed segment `ab` meets.
pub(crate) fn mark_segment(a: Point, b: Point, w: u32, h: u32, out: &mut [bool]) {
    let (a, b) = if a[0] <= b[0] { (a, b) } else { (b, a) };
    let mut mark_rows = |c: f64, ylo: f64, yhi: f64| {
        if c < 0.0 || c >= w as f64 {
            return;
        }
        let (r0, r1) = if ylo == yhi {
            if ylo.fract() == 0.0 {
                return;
            }
            (ylo.floor(), ylo.floor())
        } else {
            (ylo.floor(), yhi.ceil() - 1.0)
        };
        let r0 = r0.max(0.0);
        let r1 = r1.min(h as f64 - 1.0);
        let mut r = r0;
        while r <= r1 {
            out[r as usize * w as usize + c as usize] = true;
            r += 1.0;
        }
    };
    if a[0] == b[0] {
        if a[0].fract() != 0.0 {
            mark_rows(a[0].floor(), a[1].min(b[1]), a[1].max(b[1]));
        }
        return;
    }
    let c_lo = a[0].floor().max(0.0);
    let c_hi = (b[0].ceil() - 1.0).min(w as f64 - 1.0);
    let slope = (b[1] - a[1]) / (b[0] - a[0]);
    let y_at = |x: f64| {
        if x == a[0] {
            a[1]
        } else if x == b[0] {
            b[1]
        } else {
            a[1] + (x - a[0]) * slope
        }
    };
    let mut c = c_lo;
    while c <= c_hi {
        let lo = a[0].max(c);
        let hi = b[0].min(c + 1.0);
        if hi > lo {
            let (y0, y1) = (y_at(lo), y_at(hi));
            mark_rows(c, y0.min(y1), y0.max(y1));
        }
        c += 1.0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The hint's smallest cell size fits and 1% less does not (counted
    /// directly: the cells, the sides, the farthest corner in cells from
    /// the origin); the suggested one is round and keeps the grid at or
    /// under SUGGESTED_CELLS; the grid it reports is the grid at that size.
    #[test]
    fn cell_size_hint_is_tight_and_round() {
        let boxes = [
            ([0.0, 0.0], [99_980.0, 99_980.0]),
            ([-3.5, 7.25], [20_000.0, 123.0]),
            ([0.0, 0.0], [1e9, 2e9]),
            ([0.5, 0.5], [8192.5, 8193.0]),
            // Far from the origin, and a long strip: the corner and the
            // side decide, not the cell count.
            ([500_000.0, 5_000_000.0], [5_000_000.0, 5_000_500.0]),
            ([0.0, 0.0], [1e12, 1e9]),
        ];
        for (lo, hi) in boxes {
            let Some(Hint::CellSize(a)) = cell_size_hint(lo, hi) else {
                panic!("no hint for {lo:?}..{hi:?}");
            };
            let crate::error::CellSizeAdvice {
                smallest,
                suggested,
                grid,
            } = *a;
            let cells = |cs: f64| {
                let w = ((hi[0] / cs).ceil() - (lo[0] / cs).floor()).max(1.0);
                let h = ((hi[1] / cs).ceil() - (lo[1] / cs).floor()).max(1.0);
                (w, h)
            };
            // A .mtr file holds it: cells, sides, and every corner within
            // 65536 cells of the coordinate origin.
            let holds = |cs: f64| {
                let (w, h) = cells(cs);
                let (x0, y0) = ((lo[0] / cs).floor() * cs, (lo[1] / cs).floor() * cs);
                let reach = [x0, y0, x0 + w * cs, y0 + h * cs]
                    .iter()
                    .fold(0.0f64, |m, v| m.max(v.abs()));
                w * h <= crate::read::MAX_CELLS as f64
                    && w <= 65536.0
                    && h <= 65536.0
                    && reach <= 65536.0 * cs
            };
            assert!(holds(smallest), "{smallest} fits");
            assert!(!holds(smallest * 0.99), "{smallest} is the smallest");
            assert!(suggested >= smallest);
            let (w, h) = cells(suggested);
            assert!(w * h <= SUGGESTED_CELLS as f64);
            assert_eq!(grid, (w as u64, h as u64));
            let mant = suggested / 10f64.powi(suggested.log10().floor() as i32);
            assert!(
                [1.0, 2.0, 2.5, 5.0].iter().any(|m| (mant - m).abs() < 1e-9),
                "{suggested} is round"
            );
        }
        assert_eq!(cell_size_hint([0.0, 0.0], [f64::MAX, f64::MAX]), None);
    }
    use crate::map::Polygon;

    /// Area of `ring ∩ [c, c+1] × [r, r+1]` by Sutherland–Hodgman clipping:
    /// an independent method for the rule (blocked iff area > 0).
    fn clip_area(ring: &[Point], c: f64, r: f64) -> f64 {
        let mut poly: Vec<Point> = ring.to_vec();
        let planes: [(usize, f64, bool); 4] = [
            (0, c, true),
            (0, c + 1.0, false),
            (1, r, true),
            (1, r + 1.0, false),
        ];
        for (k, v, keep_above) in planes {
            let inside = |p: &Point| if keep_above { p[k] >= v } else { p[k] <= v };
            let mut out = Vec::new();
            for i in 0..poly.len() {
                let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
                let (ia, ib) = (inside(&a), inside(&b));
                if ia {
                    out.push(a);
                }
                if ia != ib {
                    let t = (v - a[k]) / (b[k] - a[k]);
                    out.push([a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]);
                }
            }
            poly = out;
            if poly.is_empty() {
                return 0.0;
            }
        }
        signed_area(&poly).abs()
    }

    /// A small deterministic generator (xorshift64*).
    struct Rng(u64);
    impl Rng {
        fn next(&mut self) -> f64 {
            self.0 ^= self.0 >> 12;
            self.0 ^= self.0 << 25;
            self.0 ^= self.0 >> 27;
            (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    /// A random star-shaped (hence simple) polygon.
    fn star(rng: &mut Rng, cx: f64, cy: f64, rmax: f64) -> Ring {
        let n = 3 + (rng.next() * 9.0) as usize;
        let mut angles: Vec<f64> = (0..n)
            .map(|_| rng.next() * core::f64::consts::TAU)
            .collect();
        angles.sort_by(f64::total_cmp);
        angles.dedup();
        angles
            .iter()
            .map(|a| {
                let rad = rmax * (0.15 + 0.85 * rng.next());
                [cx + rad * a.cos(), cy + rad * a.sin()]
            })
            .collect()
    }

    #[test]
    fn rule_matches_clipped_area_on_random_polygons() {
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
        let mut checked = 0;
        for round in 0..60 {
            let cs = [1.0, 0.5, 1.7][round % 3];
            let mut obstacles = Vec::new();
            for _ in 0..4 {
                let (cx, cy, rad) = (
                    3.0 + rng.next() * 14.0,
                    3.0 + rng.next() * 14.0,
                    0.2 + rng.next() * 5.0,
                );
                let ring = star(&mut rng, cx, cy, rad);
                if let Ok(r) = clean_ring(&ring) {
                    obstacles.push(Polygon {
                        outer: r,
                        holes: vec![],
                    });
                }
            }
            let outer = loop {
                match clean_ring(&star(&mut rng, 10.0, 10.0, 11.0)) {
                    Ok(r) => break r,
                    Err(_) => continue,
                }
            };
            let boundary = Polygon {
                outer,
                holes: vec![],
            };
            let pm = PolygonMap {
                boundary: Some(boundary.clone()),
                obstacles: obstacles.clone(),
            };
            let g = rasterize("t", &pm, cs).unwrap();
            let to_grid = |r: &Ring| -> Ring {
                r.iter()
                    .map(|p| [(p[0] - g.origin[0]) / cs, (p[1] - g.origin[1]) / cs])
                    .collect()
            };
            let b = to_grid(&boundary.outer);
            let obs: Vec<Ring> = obstacles.iter().map(|o| to_grid(&o.outer)).collect();
            for r in 0..g.height {
                for c in 0..g.width {
                    let (cf, rf) = (c as f64, r as f64);
                    let outside = 1.0 - clip_area(&b, cf, rf);
                    let covered = obs.iter().map(|o| clip_area(o, cf, rf)).fold(0.0, f64::max);
                    let worst = outside.max(covered);
                    if worst > 1e-9 && worst < 1e-6 {
                        continue; // too close to call in floating point
                    }
                    let want = worst > 1e-9;
                    assert_eq!(
                        g.blocked[g.index(c, r)],
                        want,
                        "round {round} cell ({c}, {r}): outside {outside}, covered {covered}"
                    );
                    checked += 1;
                }
            }
        }
        assert!(checked > 10_000, "{checked}");
    }

    #[test]
    fn rule_matches_clipped_area_with_holes() {
        // Obstacles with a hole, and a boundary with a hole: the blocked
        // region is outer minus hole, its area in a cell is the difference of
        // the two clipped areas (the hole lies inside the outer ring).
        let mut rng = Rng(0x0bad_cafe_f00d_1234);
        let mut checked = 0;
        for round in 0..40 {
            let cs = [1.0, 0.7][round % 2];
            let with_hole = |rng: &mut Rng, cx: f64, cy: f64, r: f64| -> Polygon {
                // The centre must be inside the outer ring (a star polygon
                // with an angular gap over 180 degrees leaves it outside).
                let contains = |ring: &Ring, p: Point| {
                    let mut inside = false;
                    for i in 0..ring.len() {
                        let (a, b) = (ring[i], ring[(i + 1) % ring.len()]);
                        if (a[1] <= p[1]) != (b[1] <= p[1])
                            && p[0] < a[0] + (p[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1])
                        {
                            inside = !inside;
                        }
                    }
                    inside
                };
                let outer = loop {
                    if let Ok(o) = clean_ring(&star(rng, cx, cy, r))
                        && contains(&o, [cx, cy])
                    {
                        break o;
                    }
                };
                // The hole stays inside the largest disc about the centre
                // that the outer ring contains, so it is inside the outer ring.
                let seg_dist = |a: Point, b: Point| {
                    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
                    let t = (((cx - a[0]) * dx + (cy - a[1]) * dy) / (dx * dx + dy * dy))
                        .clamp(0.0, 1.0);
                    ((a[0] + t * dx - cx).powi(2) + (a[1] + t * dy - cy).powi(2)).sqrt()
                };
                let inr = (0..outer.len())
                    .map(|i| seg_dist(outer[i], outer[(i + 1) % outer.len()]))
                    .fold(f64::INFINITY, f64::min);
                let hole = loop {
                    if let Ok(h) = clean_ring(&star(rng, cx, cy, 0.9 * inr)) {
                        break h;
                    }
                };
                Polygon {
                    outer,
                    holes: vec![hole],
                }
            };
            let (cx, cy) = (4.0 + rng.next() * 12.0, 4.0 + rng.next() * 12.0);
            let rad = 3.0 + rng.next() * 9.0;
            let obstacle = with_hole(&mut rng, cx, cy, rad);
            let boundary = with_hole(&mut rng, 10.0, 10.0, 14.0);
            let pm = PolygonMap {
                boundary: Some(boundary.clone()),
                obstacles: vec![obstacle.clone()],
            };
            let g = rasterize("t", &pm, cs).unwrap();
            let tg = |r: &Ring| -> Ring {
                r.iter()
                    .map(|p| [(p[0] - g.origin[0]) / cs, (p[1] - g.origin[1]) / cs])
                    .collect()
            };
            let (bo, bh) = (tg(&boundary.outer), tg(&boundary.holes[0]));
            let (oo, oh) = (tg(&obstacle.outer), tg(&obstacle.holes[0]));
            for r in 0..g.height {
                for c in 0..g.width {
                    let (cf, rf) = (c as f64, r as f64);
                    let outside = 1.0 - clip_area(&bo, cf, rf) + clip_area(&bh, cf, rf);
                    let covered = clip_area(&oo, cf, rf) - clip_area(&oh, cf, rf);
                    let worst = outside.max(covered);
                    if (worst > 1e-9 && worst < 1e-6) || (1e-9..1e-6).contains(&covered.abs()) {
                        continue;
                    }
                    assert_eq!(
                        g.blocked[g.index(c, r)],
                        worst > 1e-9,
                        "round {round} cell ({c}, {r}): outside {outside}, covered {covered}"
                    );
                    checked += 1;
                }
            }
        }
        assert!(checked > 8000, "{checked}");
    }

    #[test]
    fn grid_aligned_square_blocks_exactly_its_cells() {
        let sq = |x0: f64, y0: f64, x1: f64, y1: f64| vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1]];
        let pm = PolygonMap {
            boundary: Some(Polygon {
                outer: sq(0.0, 0.0, 6.0, 4.0),
                holes: vec![],
            }),
            obstacles: vec![
                Polygon {
                    outer: sq(2.0, 1.0, 4.0, 2.0),
                    holes: vec![],
                },
                Polygon {
                    outer: sq(4.5, 3.0, 4.6, 3.2),
                    holes: vec![],
                },
            ],
        };
        let g = rasterize("t", &pm, 1.0).unwrap();
        let rows: Vec<String> = (0..4)
            .map(|r| {
                (0..6)
                    .map(|c| if g.blocked[g.index(c, r)] { '@' } else { '.' })
                    .collect()
            })
            .collect();
        assert_eq!(rows, ["......", "..@@..", "......", "....@."]);
    }

    #[test]
    fn orientation_is_normalized() {
        let cw = vec![[0.0, 0.0], [0.0, 4.0], [4.0, 4.0], [4.0, 0.0]];
        let ccw_hole = vec![[1.0, 1.0], [2.0, 1.0], [2.0, 2.0]];
        let mut pm = PolygonMap {
            boundary: None,
            obstacles: vec![Polygon {
                outer: cw.clone(),
                holes: vec![ccw_hole],
            }],
        };
        orient_rings(&mut pm);
        assert!(signed_area(&pm.obstacles[0].outer) > 0.0);
        assert!(signed_area(&pm.obstacles[0].holes[0]) < 0.0);
        let before = rasterize(
            "t",
            &PolygonMap {
                boundary: None,
                obstacles: vec![Polygon {
                    outer: cw,
                    holes: vec![],
                }],
            },
            1.0,
        )
        .unwrap();
        let mut flipped = pm.clone();
        flipped.obstacles[0].holes.clear();
        assert_eq!(rasterize("t", &flipped, 1.0).unwrap(), before);
    }

    #[test]
    fn validation_and_size_limit() {
        assert!(
            clean_ring(&[[0.0, 0.0], [1.0, 0.0], [0.0, 0.0]])
                .unwrap_err()
                .contains("at least 3")
        );
        assert!(
            clean_ring(&[[0.0, 0.0], [f64::NAN, 0.0], [0.0, 1.0]])
                .unwrap_err()
                .contains("finite")
        );
        assert!(
            clean_ring(&[[0.0, 0.0], [2.0, 2.0], [2.0, 0.0], [0.0, 2.0]])
                .unwrap_err()
                .contains("self-intersecting")
        );
        // Collinear overlap is an error; a zero-width spike is removed.
        assert!(
            clean_ring(&[[0.0, 0.0], [4.0, 0.0], [4.0, 1.0], [2.0, 0.0], [1.0, -1.0]]).is_err()
        );
        assert_eq!(
            clean_ring(&[
                [0.0, 0.0],
                [4.0, 0.0],
                [4.0, 2.0],
                [4.0, 1.0],
                [4.0, 4.0],
                [0.0, 4.0]
            ])
            .unwrap(),
            vec![[0.0, 0.0], [4.0, 0.0], [4.0, 1.0], [4.0, 4.0], [0.0, 4.0]]
        );
        assert!(clean_ring(&[[0.0, 0.0], [4.0, 0.0], [2.0, 0.0]]).is_err());
        // A pinch (two squares touching at one vertex) is allowed.
        assert!(
            clean_ring(&[
                [0.0, 0.0],
                [1.0, 0.0],
                [1.0, 1.0],
                [2.0, 1.0],
                [2.0, 2.0],
                [1.0, 2.0],
                [1.0, 1.0],
                [0.0, 1.0]
            ])
            .is_ok()
        );
        let pm = PolygonMap {
            boundary: Some(Polygon {
                outer: vec![[0.0, 0.0], [1e6, 0.0], [1e6, 1e6]],
                holes: vec![],
            }),
            obstacles: vec![],
        };
        let e = rasterize("big.poly", &pm, 1.0).unwrap_err().to_string();
        assert!(e.starts_with("big.poly: map too large"), "{e}");
        assert!(rasterize("big.poly", &pm, 1000.0).is_ok());
    }
}
