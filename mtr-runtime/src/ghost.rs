//! Ghost targets (the paper's section 8), as a concrete model.
//!
//! The paper assumes (1) the group stays together and (2) unseen targets
//! are in free space outside the camera's view, "in some occluded regions
//! nearby". It does not say how many ghosts or where exactly. Our model:
//!
//! * **How many:** `group_size − visible`, capped by the planner's capacity.
//! * **Anchor:** the visible target nearest to the visible group's centroid
//!   (a real, free position even when the centroid itself lies in an
//!   obstacle, e.g. a group split round a pillar). When nothing is visible,
//!   the last anchor dead-reckoned with the group's last mean velocity
//!   (planner state).
//! * **Where:** free cells scanned in square rings of growing Chebyshev
//!   radius around the anchor's cell, ring by ring, each ring in a fixed
//!   order (so: deterministic, nearest rings first), up to a radius of the
//!   visible group's spread plus two cells (at least 2, at most
//!   [`MAX_RADIUS`] cells). A cell qualifies when it is free, the camera at
//!   its current pose does **not** see the cell's centre (occluded or out of
//!   view: a ghost is by definition unseen), no visible target is in it,
//!   and it is in line of sight of the anchor (so ghosts stay on the group's
//!   side of walls rather than in a neighbouring corridor). The first
//!   qualifying cells, one ghost per cell centre, become the ghosts.
//! * **Motion:** every ghost gets the group's mean visible velocity (or the
//!   last one), so the planner predicts ghosts exactly like visible targets.
//!
//! Why this model: it needs no target identities (observations carry none),
//! it is bounded ((2R+1)² probes, each one range/angle test plus at most two
//! line-of-sight walks of ≤ 2R cells), and it puts ghosts where the
//! camera's next move would reveal them: right behind the occluders next to
//! the visible group. Switched off with `PlannerConfig::ghosts = false`.
// `!(a <= b)` is deliberate: it also rejects NaN. Index loops walk
// parallel fixed arrays.
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::needless_range_loop)]
#![deny(clippy::indexing_slicing)]

use crate::camera::{CameraPose, View, sees};
use crate::map::MtrMap;

/// Largest ring radius searched. [Unit: cells]
pub const MAX_RADIUS: i32 = 8;

/// Ring radius for a group whose visible members lie within `spread` world
/// units of their centroid.
pub fn ghost_radius(map: &MtrMap, spread: f32) -> i32 {
    let cs = map.cell_size();
    let r = if spread.is_finite() && cs > 0.0 {
        libm::ceilf(spread / cs)
    } else {
        0.0
    };
    (r as i32 + 2).clamp(2, MAX_RADIUS)
}

/// Place up to `out.len()` ghosts around `anchor`; returns how many.
pub fn place_ghosts(
    map: &MtrMap,
    cam: &CameraPose,
    view: &View,
    anchor: [f32; 2],
    visible: &[[f32; 2]],
    radius: i32,
    out: &mut [[f32; 2]],
) -> usize {
    let want = out.len();
    if want == 0 {
        return 0;
    }
    let Some(ac) = map.cell_at(anchor) else {
        return 0;
    };
    let w = map.width() as i32;
    let h = map.height() as i32;
    let (Some(ax), Some(ay)) = (ac.checked_rem(map.width()), ac.checked_div(map.width())) else {
        return 0;
    };
    let (ax, ay) = (ax as i32, ay as i32);
    let mut n = 0;
    for r in 0..=radius.clamp(0, MAX_RADIUS) {
        // Ring of Chebyshev radius r: (2r+1)² − (2r−1)² cells, in a fixed order.
        for dy in -r..=r {
            let step = if dy == -r || dy == r || r == 0 {
                1
            } else {
                2 * r
            };
            let mut dx = -r;
            while dx <= r {
                let (cx, cy) = (ax + dx, ay + dy);
                dx += step.max(1);
                if cx < 0 || cy < 0 || cx >= w || cy >= h {
                    continue;
                }
                // i64: no overflow whatever the grid's size.
                let cell = (i64::from(cy) * i64::from(w) + i64::from(cx)) as u32;
                if !map.is_free(cell) {
                    continue;
                }
                let p = map.cell_center(cell);
                if visible.iter().any(|v| map.cell_at(*v) == Some(cell)) {
                    continue;
                }
                if sees(map, cam, view, p) || !map.line_of_sight(anchor, p) {
                    continue;
                }
                let Some(slot) = out.get_mut(n) else {
                    return n;
                };
                *slot = p;
                n += 1;
                if n >= want {
                    return n;
                }
            }
        }
    }
    n
}
