//! The camera model shared by the planner and its hosts.
//!
//! **In:** a camera pose (position, heading), a view (full view angle,
//! near and far range) and a target point. **Out:** whether the camera sees
//! it: `r_near ≤ |target − pos| ≤ r_far`, the direction within `angle / 2` of
//! the heading (any direction when `angle ≥ 2π`), and
//! [`MtrMap::line_of_sight`] on the compiled grid. Hosts (a game, the
//! simulator) call [`sees`] so that they and the planner use one rule.
//! Never panics; NaN anywhere gives `false`.
// `!(a <= b)` is deliberate: it also rejects NaN. Index loops walk
// parallel fixed arrays.
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::needless_range_loop)]
#![deny(clippy::indexing_slicing)]

use crate::map::MtrMap;
use core::f32::consts::{PI, TAU};

/// A camera's field of view.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View {
    /// Full view cone angle; `≥ 2π` means all around. [Unit: rad]
    pub angle: f32,
    /// Nearest visible distance. [Unit: world units]
    pub r_near: f32,
    /// Farthest visible distance. [Unit: world units]
    pub r_far: f32,
}

impl Default for View {
    /// 90° cone, range 0..20 world units.
    fn default() -> Self {
        View {
            angle: PI / 2.0,
            r_near: 0.0,
            r_far: 20.0,
        }
    }
}

/// Where the camera is and where it looks.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct CameraPose {
    /// Position. [Unit: world units]
    pub pos: [f32; 2],
    /// View direction, counter-clockwise from +x. [Unit: rad]
    pub heading: f32,
}

/// Angle `a` wrapped into `[-π, π)`.
pub fn wrap_angle(a: f32) -> f32 {
    if !a.is_finite() {
        return 0.0;
    }
    let w = a - TAU * libm::floorf((a + PI) / TAU);
    if w >= PI { w - TAU } else { w }
}

/// Range and angle test only (no line of sight).
pub fn in_view_cone(cam: &CameraPose, view: &View, target: [f32; 2]) -> bool {
    let dx = target[0] - cam.pos[0];
    let dy = target[1] - cam.pos[1];
    let r2 = dx * dx + dy * dy;
    let near = view.r_near.max(0.0);
    if !(r2 >= near * near && r2 <= view.r_far * view.r_far) {
        return false;
    }
    if view.angle >= TAU || r2 == 0.0 {
        return true;
    }
    let diff = wrap_angle(libm::atan2f(dy, dx) - cam.heading);
    diff.abs() <= 0.5 * view.angle
}

/// `true` when the camera at `cam` with `view` sees `target` on `map`.
pub fn sees(map: &MtrMap, cam: &CameraPose, view: &View, target: [f32; 2]) -> bool {
    in_view_cone(cam, view, target) && map.line_of_sight(cam.pos, target)
}
