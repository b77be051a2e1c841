//! The types of the header: error codes, status flags, and the `#[repr(C)]`
//! structs that cross the boundary (poses, targets, configuration, step
//! output, interval entries, map facts), plus the caller-owned map handle.
//!
//! Flags that come *in* from C are `uint8_t` (0 = false, anything else =
//! true), never `bool`, so that no byte value a caller can write is invalid
//! on the Rust side.

use mtr_runtime::{CameraPose, PlannerConfig, TargetObs, View};

/// Error codes. Every function returns one; `MTR_ERROR_OK` (0) is success.
/// On any other code nothing was written to the out-pointers and the
/// planner's state is unchanged. `mtr_error_message` describes each.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MtrError {
    /// Success.
    Ok = 0,
    /// A required pointer is NULL.
    NullPointer = 1,
    /// A pointer is not aligned for its type (or a planner buffer not to
    /// `MtrPlannerLayout.align`).
    Misaligned = 2,
    /// A length does not match: a count times its element size overflows,
    /// or a non-zero count comes with a NULL pointer.
    BadLength = 3,
    /// The planner buffer is smaller than `MtrPlannerLayout.bytes`.
    BufferTooSmall = 4,
    /// A position, velocity, pose or configuration number is NaN or infinite.
    NotFinite = 5,
    /// The `.mtr` bytes failed validation; `MtrLoadFailure` says where.
    InvalidMap = 6,
    /// Capacity not in `1..=MTR_MAX_CAPACITY` or horizon not in `1..=MTR_MAX_HORIZON`.
    BadCapacity = 7,
    /// `group_size` is smaller than the number of targets given.
    GroupTooSmall = 8,
    /// The handle was not filled by `mtr_map_load` / `mtr_planner_create`.
    BadHandle = 9,
    /// A cell index or an MTR id is out of range.
    OutOfRange = 10,
}

/// "No such cell / no MTR": the value written for an off-map point or a
/// camera that is not on any supporting path.
pub const MTR_NONE: u32 = u32::MAX;

/// Status flag: more targets (or ghosts) than the capacity; the first ones were used.
pub const MTR_STATUS_CAPACITY_EXCEEDED: u32 = 1;
/// Status flag: no visible targets and no ghosts; the camera holds its course.
pub const MTR_STATUS_NO_TARGETS: u32 = 1 << 1;
/// Status flag: the camera is not on a supporting path (approaching one).
pub const MTR_STATUS_OFF_PATH: u32 = 1 << 2;
/// Status flag: the plan covers fewer steps than the horizon.
pub const MTR_STATUS_HORIZON_REDUCED: u32 = 1 << 3;
/// Status flag: the following problem was solved anew this step.
pub const MTR_STATUS_REPLANNED: u32 = 1 << 4;
/// Status flag: the camera moved onto another MTR's path this step.
pub const MTR_STATUS_SWITCHED_MTR: u32 = 1 << 5;
/// Status flag: ghost targets were placed this step.
pub const MTR_STATUS_GHOSTS_USED: u32 = 1 << 6;
/// Status flag: some targets were dropped because they lie off the map.
pub const MTR_STATUS_INVALID_INPUT: u32 = 1 << 7;
/// Status flag: the exact chain pass fell short of the plan's prefix (round-off), the LP failed too, and the pass's longest feasible prefix gave the plan.
pub const MTR_STATUS_LP_FALLBACK: u32 = 1 << 8;
/// Status flag: nobody in view; the camera is searching (see `mtr_planner_search`).
pub const MTR_STATUS_SEARCHING: u32 = 1 << 9;
/// Status flag: the map has more MTRs than the search tracks; the rest were not searched.
pub const MTR_STATUS_SEARCH_LIMITED: u32 = 1 << 10;

/// A point or vector. [Unit: world units, or world units/s for velocities]
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MtrVec2 {
    /// x. [Unit: world units]
    pub x: f32,
    /// y. [Unit: world units]
    pub y: f32,
}

/// Where the camera is and where it looks.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MtrPose {
    /// Position x. [Unit: world units]
    pub x: f32,
    /// Position y. [Unit: world units]
    pub y: f32,
    /// View direction, counter-clockwise from +x. [Unit: rad]
    pub heading: f32,
}

/// One observed target: where it is and how fast it moves.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MtrTarget {
    /// Position x. [Unit: world units]
    pub x: f32,
    /// Position y. [Unit: world units]
    pub y: f32,
    /// Velocity x. [Unit: world units/s]
    pub vx: f32,
    /// Velocity y. [Unit: world units/s]
    pub vy: f32,
}

/// The camera's field of view.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MtrView {
    /// Full cone angle; >= 2*pi means all around. [Unit: rad]
    pub angle: f32,
    /// Nearest visible distance. [Unit: world units]
    pub r_near: f32,
    /// Farthest visible distance. [Unit: world units]
    pub r_far: f32,
}

/// Planner configuration (`mtr_planner_config_default` fills the defaults).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MtrPlannerConfig {
    /// Steps planned ahead, `1..=MTR_MAX_HORIZON`. [Unit: steps]
    pub horizon: u32,
    /// Time per step. [Unit: s]
    pub dt: f32,
    /// The camera's top speed. [Unit: world units/s]
    pub camera_speed: f32,
    /// The targets' top speed (velocities are clipped to it). [Unit: world units/s]
    pub target_speed: f32,
    /// The field of view.
    pub view: MtrView,
    /// Non-zero: place ghost targets for the hidden members of the group.
    pub ghosts: u8,
    /// Non-zero: the unlimited-speed "upper bound" camera.
    pub unlimited_speed: u8,
    /// Non-zero: keep a stand-off distance so the cone holds the group.
    pub standoff: u8,
    /// Non-zero: search while nobody is in view (head where the group most
    /// likely is and sweep what has not been looked at) instead of
    /// following dead-reckoned ghosts.
    pub search: u8,
}

/// Result of one `mtr_planner_step`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MtrStepOutput {
    /// The camera's pose for this frame.
    pub pose: MtrPose,
    /// `MTR_STATUS_*` flags (a bit set).
    pub status: u32,
    /// Targets (visible + ghosts) the planner worked with.
    pub targets: u32,
    /// Ghosts among them.
    pub ghosts: u32,
    /// Predicted target-steps seen by the chosen plan over the horizon.
    pub score: u32,
    /// Steps in the plan (<= horizon). [Unit: steps]
    pub plan_len: u32,
}

/// One interval entry of a cell: the cell's centre sees the part
/// `[s, t]` of MTR `mtr`'s supporting path.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MtrEntry {
    /// MTR id, `< MtrMapInfo.mtr_count`.
    pub mtr: u32,
    /// Start of the interval. [Unit: fraction of the path's length, 0..1]
    pub s: f32,
    /// End of the interval, `s <= t`. [Unit: fraction of the path's length, 0..1]
    pub t: f32,
}

/// The facts of a loaded map. Cell `(c, r)` has index `r * width + c` and
/// covers `[origin_x + c*cell_size, origin_x + (c+1)*cell_size) x [origin_y + r*cell_size, ...)`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MtrMapInfo {
    /// Grid width. [Unit: cells]
    pub width: u32,
    /// Grid height. [Unit: cells]
    pub height: u32,
    /// Side of one cell. [Unit: world units]
    pub cell_size: f32,
    /// World x of the grid's lower-left corner. [Unit: world units]
    pub origin_x: f32,
    /// World y of the grid's lower-left corner. [Unit: world units]
    pub origin_y: f32,
    /// Number of MTRs (valid ids are `0..mtr_count`).
    pub mtr_count: u32,
}

/// Why `mtr_map_load` rejected the bytes.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MtrLoadFailure {
    /// Byte offset in the file of the bad value. [Unit: bytes]
    pub offset: u32,
    /// Static, NUL-terminated description of the failed check (never NULL).
    pub message: *const core::ffi::c_char,
}

/// Words (uint64_t) in an `MtrMap` handle.
pub const MTR_MAP_WORDS: usize = 64;

/// A loaded map: storage the caller owns (a local, a global, a struct
/// field), filled by `mtr_map_load`. It refers to the `.mtr` bytes, which
/// must stay alive and unchanged while the map or a planner made from it is
/// used. Plain data: copying it with `memcpy` gives a second valid handle.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct MtrMap {
    /// Opaque; zero-initialising it makes "no map" (every call on it then
    /// returns `MTR_ERROR_BAD_HANDLE`).
    pub opaque: [u64; MTR_MAP_WORDS],
}

/// Memory a planner needs: `bytes` at an address aligned to `align`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct MtrPlannerLayout {
    /// Size of the buffer. [Unit: bytes]
    pub bytes: usize,
    /// Required alignment of its start (a power of two). [Unit: bytes]
    pub align: usize,
}

/// A planner living in caller memory (opaque; only ever used by pointer).
/// Made by `mtr_planner_create`; must not be moved or copied afterwards.
#[derive(Debug)]
pub struct MtrPlanner {
    _private: [u8; 0],
}

impl MtrPose {
    pub(crate) fn to_rt(self) -> CameraPose {
        CameraPose {
            pos: [self.x, self.y],
            heading: self.heading,
        }
    }
    pub(crate) fn from_rt(p: CameraPose) -> Self {
        MtrPose {
            x: p.pos[0],
            y: p.pos[1],
            heading: p.heading,
        }
    }
    pub(crate) fn is_finite(&self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.heading.is_finite()
    }
}

impl MtrTarget {
    pub(crate) fn to_rt(self) -> TargetObs {
        TargetObs {
            pos: [self.x, self.y],
            vel: [self.vx, self.vy],
        }
    }
    pub(crate) fn is_finite(&self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.vx.is_finite() && self.vy.is_finite()
    }
}

impl MtrView {
    pub(crate) fn to_rt(self) -> View {
        View {
            angle: self.angle,
            r_near: self.r_near,
            r_far: self.r_far,
        }
    }
    pub(crate) fn is_finite(&self) -> bool {
        self.angle.is_finite() && self.r_near.is_finite() && self.r_far.is_finite()
    }
}

impl MtrPlannerConfig {
    pub(crate) fn to_rt(self) -> PlannerConfig {
        PlannerConfig {
            horizon: self.horizon,
            dt: self.dt,
            camera_speed: self.camera_speed,
            target_speed: self.target_speed,
            view: self.view.to_rt(),
            ghosts: self.ghosts != 0,
            unlimited_speed: self.unlimited_speed != 0,
            standoff: self.standoff != 0,
            search: self.search != 0,
        }
    }
    pub(crate) fn from_rt(c: &PlannerConfig) -> Self {
        MtrPlannerConfig {
            horizon: c.horizon,
            dt: c.dt,
            camera_speed: c.camera_speed,
            target_speed: c.target_speed,
            view: MtrView {
                angle: c.view.angle,
                r_near: c.view.r_near,
                r_far: c.view.r_far,
            },
            ghosts: u8::from(c.ghosts),
            unlimited_speed: u8::from(c.unlimited_speed),
            standoff: u8::from(c.standoff),
            search: u8::from(c.search),
        }
    }
    pub(crate) fn is_finite(&self) -> bool {
        self.dt.is_finite()
            && self.camera_speed.is_finite()
            && self.target_speed.is_finite()
            && self.view.is_finite()
    }
}
