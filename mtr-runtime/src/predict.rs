//! Target prediction over the horizon.
//!
//! **In:** a target's position and velocity, the map, Δt and v_T^max.
//! **Out:** its position one step later. The model is constant velocity,
//! with the speed clipped to v_T^max, kept in free space: the step is taken
//! in sub-steps of at most half a cell; a sub-step that would enter a
//! blocked (or off-map) cell slides along the obstacle (keeps only the x or
//! only the y component, whichever stays free, x first) and the velocity
//! loses the blocked component; if neither is free the target stops.
//! Targets therefore never tunnel through walls and never leave free space
//! once in it. Deterministic, no panics (non-finite velocity counts as 0).
// `!(a <= b)` is deliberate: it also rejects NaN. Index loops walk
// parallel fixed arrays.
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::needless_range_loop)]
#![deny(clippy::indexing_slicing)]

use crate::fmath::sqrt;
use crate::map::MtrMap;

/// Velocity `v` with its length clipped to `vmax` (NaN / inf → 0).
pub fn clip_speed(v: [f32; 2], vmax: f32) -> [f32; 2] {
    if !(v[0].is_finite() && v[1].is_finite() && vmax > 0.0) {
        return [0.0, 0.0];
    }
    let s2 = v[0] * v[0] + v[1] * v[1];
    if s2 > vmax * vmax {
        let k = vmax / sqrt(s2);
        [v[0] * k, v[1] * k]
    } else {
        v
    }
}

fn free_at(map: &MtrMap, p: [f32; 2]) -> bool {
    map.cell_at(p).is_some_and(|c| map.is_free(c))
}

/// One prediction step: returns the new position and velocity.
pub fn advance(map: &MtrMap, p: [f32; 2], v: [f32; 2], dt: f32) -> ([f32; 2], [f32; 2]) {
    let (p, v, _) = advance_tracked(map, p, map.cell_xy(p), v, dt);
    (p, v)
}

/// [`advance`] for a caller that follows the target's cell along: `cp` is
/// `map.cell_xy(p)`, and the third value is `map.cell_xy` of the new
/// position (the same positions, velocities and cells as calling
/// `advance` and `cell_xy`, with the lookups the step already made reused:
/// a prediction over h steps needs about one cell lookup per step instead
/// of three).
///
/// Inlined where it is called: the planner predicts every target at every
/// step of the horizon, and most steps take the fast path, whose work is a
/// few comparisons and one cell lookup; the sub-steps are a function of
/// their own.
#[inline]
pub fn advance_tracked(
    map: &MtrMap,
    p: [f32; 2],
    cp: Option<(u32, u32)>,
    v: [f32; 2],
    dt: f32,
) -> ([f32; 2], [f32; 2], Option<(u32, u32)>) {
    let (p, v, cp, _) = advance_known(map, p, cp, false, v, dt);
    (p, v, cp)
}

/// What [`advance_known`] returns: the new position, velocity and cell (as
/// [`advance_tracked`] gives them), and whether that cell is known free.
pub type KnownStep = ([f32; 2], [f32; 2], Option<(u32, u32)>, bool);

/// [`advance_tracked`] that also carries what the last step learnt of the
/// cell: `free` says that `cp` is known to be a free cell (the fast path
/// found it so), and the fourth value says the same of the new cell. A
/// step that stays in a cell known free then needs no occupancy read (the
/// one the fast path would make finds it free, and the step is taken
/// whole); everything else is [`advance_tracked`]'s, so the positions,
/// velocities and cells are the same. Pass `false` when nothing is known.
#[inline]
pub fn advance_known(
    map: &MtrMap,
    p: [f32; 2],
    cp: Option<(u32, u32)>,
    free: bool,
    v: [f32; 2],
    dt: f32,
) -> KnownStep {
    let cs = map.cell_size();
    let dx = v[0] * dt;
    let dy = v[1] * dt;
    // `√(dx² + dy²) > 0` exactly when `dx² + dy² > 0` (NaN fails both), so
    // the square root waits for the sub-steps that need it.
    let len2 = dx * dx + dy * dy;
    if !(len2 > 0.0) || !(cs > 0.0) {
        return (p, [0.0, 0.0], cp, free);
    }
    // Fast path: a step of at most one cell per axis whose end cell is free
    // and, when it goes to a diagonal neighbour, whose two side cells are
    // free, only crosses free cells: no tunnelling, no sliding, so it is
    // taken whole (the sub-steps would end at the same point up to rounding).
    if dx.abs() <= cs && dy.abs() <= cs {
        let q = [p[0] + dx, p[1] + dy];
        // A cell's column depends on x alone and its row on y alone, so the
        // side cells of a diagonal step, those of `(q.x, p.y)` and
        // `(p.x, q.y)`, are `(qx, py)` and `(px, qy)`.
        if let (Some((px, py)), Some((qx, qy))) = (cp, map.cell_xy(q)) {
            let same = px == qx && py == qy;
            if (same && free)
                || (map.is_free(map.cell_index(qx, qy))
                    && (px == qx
                        || py == qy
                        || (map.is_free(map.cell_index(qx, py))
                            && map.is_free(map.cell_index(px, qy)))))
            {
                return (q, v, Some((qx, qy)), true);
            }
        }
    }
    let (p, v, cp) = sub_steps(map, p, v, dt, len2);
    (p, v, cp, false)
}

/// [`advance_tracked`] past its fast path: the step in sub-steps of at
/// most half a cell, sliding along obstacles (see the module overview);
/// `len2 = |v·dt|² > 0`.
#[inline(never)]
fn sub_steps(
    map: &MtrMap,
    p: [f32; 2],
    v: [f32; 2],
    dt: f32,
    len2: f32,
) -> ([f32; 2], [f32; 2], Option<(u32, u32)>) {
    let (mut p, mut v) = (p, v);
    let cs = map.cell_size();
    let len = sqrt(len2);
    let subs = libm::ceilf(len / (0.5 * cs)).clamp(1.0, 16.0);
    let h = dt / subs;
    let mut k = 0.0;
    while k < subs {
        k += 1.0;
        let q = [p[0] + v[0] * h, p[1] + v[1] * h];
        if free_at(map, q) {
            p = q;
            continue;
        }
        let qx = [p[0] + v[0] * h, p[1]];
        let qy = [p[0], p[1] + v[1] * h];
        if v[0] != 0.0 && free_at(map, qx) {
            p = qx;
            v = [v[0], 0.0];
        } else if v[1] != 0.0 && free_at(map, qy) {
            p = qy;
            v = [0.0, v[1]];
        } else {
            return (p, [0.0, 0.0], map.cell_xy(p));
        }
    }
    (p, v, map.cell_xy(p))
}
