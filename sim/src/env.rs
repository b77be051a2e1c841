//! The world the simulator runs in: an occupancy grid with a line-of-sight
//! rule and the camera "seen" test.
//!
//! In: a map, either a loaded `.mtr` file ([`MtrEnv`](crate::mtr::MtrEnv), the real one, which
//! answers every question through `mtr_runtime`'s public API) or a plain
//! occupancy grid ([`GridEnv`], for small unit-test scenes). Out: the
//! [`Env`] trait every part of the simulator uses. Invariant: one rule judges
//! visibility for every camera — [`Env::sees`] — and for [`MtrEnv`](crate::mtr::MtrEnv) it is
//! exactly the runtime's `sees`, the rule the MTR planner itself uses.
//!
//! Conventions follow `mtrc::map`: cell `(c, r)` has index `r·width + c` and
//! covers `[ox + c·s, ox + (c+1)·s] × [oy + r·s, oy + (r+1)·s]`.
use crate::geom::{self, V2};

/// The camera's view: a cone of full angle `angle` (rad) between distances
/// `r_near` and `r_far` (world units). Same fields as the runtime's `View`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View {
    /// Full opening angle of the view cone. [Unit: rad]
    pub angle: f32,
    /// Nearest visible distance. [Unit: world units]
    pub r_near: f32,
    /// Farthest visible distance. [Unit: world units]
    pub r_far: f32,
}

/// A camera position and view direction. Same fields as the runtime's `CameraPose`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// Position. [Unit: world units]
    pub pos: V2,
    /// View direction, counter-clockwise from +x. [Unit: rad]
    pub heading: f32,
}

/// Occupancy, line of sight and the seen test, as the simulator needs them.
pub trait Env: Sync {
    /// Number of columns. [Unit: cells]
    fn width(&self) -> u32;
    /// Number of rows. [Unit: cells]
    fn height(&self) -> u32;
    /// Side of a cell. [Unit: world units]
    fn cell_size(&self) -> f32;
    /// World position of the outer corner of cell 0. [Unit: world units]
    fn origin(&self) -> V2;
    /// Is this cell free? `false` out of range.
    fn is_free(&self, cell: u32) -> bool;
    /// The grid visibility rule between two world points.
    fn line_of_sight(&self, a: V2, b: V2) -> bool;
    /// Does a camera at `cam` with `view` see a target at `p`?
    fn sees(&self, cam: &Pose, view: &View, p: V2) -> bool;
    /// The range-and-angle half of [`Env::sees`], without occlusion.
    /// Contract: `sees(cam, view, p) == in_view(cam, view, p) &&
    /// line_of_sight(cam.pos, p)`, so a camera may count cone hits first
    /// and spend line-of-sight tests only where they can change its choice.
    fn in_view(&self, cam: &Pose, view: &View, p: V2) -> bool {
        in_cone(cam, view, p)
    }

    /// Number of cells.
    fn len(&self) -> u32 {
        self.width() * self.height()
    }
    /// `true` for a grid without cells.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// The cell containing `p`, `None` outside the grid or for non-finite `p`.
    fn cell_at(&self, p: V2) -> Option<u32> {
        let o = self.origin();
        let s = self.cell_size();
        let fx = (p[0] - o[0]) / s;
        let fy = (p[1] - o[1]) / s;
        if !(fx >= 0.0 && fy >= 0.0 && fx < self.width() as f32 && fy < self.height() as f32) {
            return None;
        }
        Some(fy as u32 * self.width() + fx as u32)
    }
    /// Centre of a cell.
    fn cell_center(&self, cell: u32) -> V2 {
        let o = self.origin();
        let s = self.cell_size();
        let (c, r) = (cell % self.width(), cell / self.width());
        [o[0] + (c as f32 + 0.5) * s, o[1] + (r as f32 + 0.5) * s]
    }
    /// Is the point inside a free cell?
    fn free_at(&self, p: V2) -> bool {
        self.cell_at(p).is_some_and(|c| self.is_free(c))
    }
}

/// The view-cone part of the seen test (range and angle, no occlusion).
pub fn in_cone(cam: &Pose, view: &View, p: V2) -> bool {
    let d = geom::sub(p, cam.pos);
    let r = geom::len(d);
    if !(r >= view.r_near && r <= view.r_far) {
        return false;
    }
    if r == 0.0 {
        return view.r_near <= 0.0;
    }
    let a = geom::wrap_angle(d[1].atan2(d[0]) - cam.heading).abs();
    a <= view.angle * 0.5
}

/// A plain occupancy grid with its own implementation of the project's grid
/// visibility rule. Used for unit-test scenes only; experiments run on
/// [`MtrEnv`](crate::mtr::MtrEnv), and a test checks the two rules agree.
#[derive(Clone, Debug)]
pub struct GridEnv {
    /// Columns. [Unit: cells]
    pub width: u32,
    /// Rows. [Unit: cells]
    pub height: u32,
    /// Cell side. [Unit: world units]
    pub cell_size: f32,
    /// Corner of cell 0. [Unit: world units]
    pub origin: V2,
    /// `true` where blocked. [Size: width·height]
    pub blocked: Vec<bool>,
}

impl GridEnv {
    /// Parses rows of `#` (blocked) and `.` (free); row 0 is the first line.
    pub fn from_ascii(rows: &[&str]) -> GridEnv {
        let height = rows.len() as u32;
        let width = rows.first().map_or(0, |r| r.len()) as u32;
        let mut blocked = Vec::with_capacity((width * height) as usize);
        for r in rows {
            assert_eq!(r.len() as u32, width, "ragged test scene");
            blocked.extend(r.bytes().map(|b| b == b'#'));
        }
        GridEnv {
            width,
            height,
            cell_size: 1.0,
            origin: [0.0, 0.0],
            blocked,
        }
    }

    fn blocked_rc(&self, c: i64, r: i64) -> bool {
        c < 0
            || r < 0
            || c >= self.width as i64
            || r >= self.height as i64
            || self.blocked[(r * self.width as i64 + c) as usize]
    }
}

impl Env for GridEnv {
    fn width(&self) -> u32 {
        self.width
    }
    fn height(&self) -> u32 {
        self.height
    }
    fn cell_size(&self) -> f32 {
        self.cell_size
    }
    fn origin(&self) -> V2 {
        self.origin
    }
    fn is_free(&self, cell: u32) -> bool {
        (cell as usize) < self.blocked.len() && !self.blocked[cell as usize]
    }
    fn sees(&self, cam: &Pose, view: &View, p: V2) -> bool {
        in_cone(cam, view, p) && self.line_of_sight(cam.pos, p)
    }
    /// Brute force over the segment's bounding box: blocked iff the segment
    /// meets the open interior of a blocked cell (or leaves the grid), or
    /// its closed extent passes exactly through a vertex whose two cells on
    /// either side of the segment (a diagonal pair) are both blocked — the
    /// project's grid rule as `mtr_runtime`'s loader documents it, implemented
    /// independently (a workspace test compares the two).
    fn line_of_sight(&self, a: V2, b: V2) -> bool {
        let s = self.cell_size as f64;
        let g = |p: V2| {
            [
                (p[0] as f64 - self.origin[0] as f64) / s,
                (p[1] as f64 - self.origin[1] as f64) / s,
            ]
        };
        let (a, b) = (g(a), g(b));
        if !(a.iter().chain(b.iter()).all(|v| v.is_finite())) {
            return false;
        }
        let (w, h) = (self.width as f64, self.height as f64);
        if a[0] < 0.0
            || a[1] < 0.0
            || b[0] < 0.0
            || b[1] < 0.0
            || a[0] > w
            || b[0] > w
            || a[1] > h
            || b[1] > h
        {
            return false;
        }
        let d = [b[0] - a[0], b[1] - a[1]];
        let c0 = a[0].min(b[0]).floor() as i64 - 1;
        let c1 = a[0].max(b[0]).ceil() as i64 + 1;
        let r0 = a[1].min(b[1]).floor() as i64 - 1;
        let r1 = a[1].max(b[1]).ceil() as i64 + 1;
        for r in r0..=r1 {
            for c in c0..=c1 {
                if !self.blocked_rc(c, r) {
                    continue;
                }
                // Liang–Barsky clip against the closed square, then test the
                // clipped piece's midpoint for the open interior.
                let (mut t0, mut t1) = (0.0f64, 1.0f64);
                let lo = [c as f64, r as f64];
                let hi = [c as f64 + 1.0, r as f64 + 1.0];
                let mut empty = false;
                for k in 0..2 {
                    if d[k] == 0.0 {
                        if a[k] < lo[k] || a[k] > hi[k] {
                            empty = true;
                        }
                    } else {
                        let mut ta = (lo[k] - a[k]) / d[k];
                        let mut tb = (hi[k] - a[k]) / d[k];
                        if ta > tb {
                            core::mem::swap(&mut ta, &mut tb);
                        }
                        t0 = t0.max(ta);
                        t1 = t1.min(tb);
                    }
                }
                if empty || t0 > t1 {
                    continue;
                }
                let tm = 0.5 * (t0 + t1);
                let m = [a[0] + tm * d[0], a[1] + tm * d[1]];
                let eps = 1e-9;
                if m[0] > lo[0] + eps
                    && m[0] < hi[0] - eps
                    && m[1] > lo[1] + eps
                    && m[1] < hi[1] - eps
                {
                    return false;
                }
            }
        }
        // Diagonal pinches: vertices the closed segment passes through
        // exactly. Cells round vertex (c, r): (c-1, r-1) (c, r-1) (c-1, r)
        // (c, r). A diagonal segment leaves the two cells it does not enter
        // on either side; an axis-parallel one running along a grid line has
        // both diagonal pairs straddling it, so either pair blocks it.
        if d[0] != 0.0 || d[1] != 0.0 {
            for r in (r0 + 1)..=r1 {
                for c in (c0 + 1)..=c1 {
                    let v = [c as f64, r as f64];
                    let cross = d[0] * (v[1] - a[1]) - d[1] * (v[0] - a[0]);
                    if cross.abs() > 1e-9 * (d[0].abs() + d[1].abs()) {
                        continue;
                    }
                    let t =
                        ((v[0] - a[0]) * d[0] + (v[1] - a[1]) * d[1]) / (d[0] * d[0] + d[1] * d[1]);
                    if !(-1e-12..=1.0 + 1e-12).contains(&t) {
                        continue;
                    }
                    let anti = self.blocked_rc(c, r - 1) && self.blocked_rc(c - 1, r);
                    let main = self.blocked_rc(c - 1, r - 1) && self.blocked_rc(c, r);
                    let pinch = if d[0] == 0.0 || d[1] == 0.0 {
                        anti || main
                    } else if (d[0] > 0.0) == (d[1] > 0.0) {
                        anti
                    } else {
                        main
                    };
                    if pinch {
                        return false;
                    }
                }
            }
        }
        true
    }
}
