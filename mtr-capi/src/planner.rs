//! The planner half of the ABI: how much memory a planner needs
//! (`mtr_planner_layout`), making one in that memory (`mtr_planner_create`),
//! one call per frame (`mtr_planner_step`), and the read-outs for drawing
//! and debugging (pose, plan, ghosts, all targets, current MTR, config).
//!
//! The caller's buffer holds, from its start: a `Slot` (a marker, the
//! capacity, the map, the runtime's [`BufPlanner`], a few KiB), then the
//! planner's work memory (`mtr_runtime::PlannerLayout`: its per-target and
//! per-step tables), then a scratch array of `capacity` target
//! observations that `mtr_planner_step` converts the caller's
//! [`MtrTarget`]s into. Nothing else is touched; nothing is allocated.
//!
//! Before anything changes, `mtr_planner_step` checks every pointer, that
//! every number is finite and that the group size is at least the number of
//! targets given; a failed check returns its code with the planner as it
//! was. Targets off the map are dropped (`MTR_STATUS_INVALID_INPUT`), and
//! beyond the capacity the first ones are used (`MTR_STATUS_CAPACITY_EXCEEDED`),
//! exactly as the runtime planner does.

use crate::check::{self, tri};
use crate::map::map_of;
use crate::types::{
    MTR_NONE, MTR_STATUS_CAPACITY_EXCEEDED, MTR_STATUS_INVALID_INPUT, MtrError, MtrMap, MtrPlanner,
    MtrPlannerConfig, MtrPlannerLayout, MtrPose, MtrStepOutput, MtrTarget, MtrVec2,
};
use core::ffi::c_void;
use core::mem::{align_of, size_of};
use mtr_runtime::{BufError, BufPlanner, PlannerConfig, PlannerLayout, TargetObs};

/// Most targets (visible + ghosts) a planner can be created for.
pub const MTR_MAX_CAPACITY: u32 = 4096;
/// Most steps a planner can plan ahead.
pub const MTR_MAX_HORIZON: u32 = 20;

const _: () = {
    assert!(MTR_MAX_CAPACITY as usize == mtr_runtime::MAX_CAPACITY);
    assert!(MTR_MAX_HORIZON as usize == mtr_runtime::MAX_HORIZON);
};

/// The front of a planner buffer.
#[repr(C)]
struct Slot {
    magic: u64,
    /// Targets the caller asked for. [Unit: targets, 1..=MTR_MAX_CAPACITY]
    capacity: usize,
    /// Byte offset of the scratch observations from the buffer's start. [Unit: bytes]
    scratch_at: usize,
    /// The map the planner was made for (its lookups drop off-map targets).
    map: mtr_runtime::MtrMap<'static>,
    /// The planner; its tables are the buffer's work region, after this slot.
    planner: BufPlanner<'static, 'static>,
}

/// Marks a buffer filled by `mtr_planner_create` ("MTRPLN" + layout version).
const PLANNER_MAGIC: u64 = 0x4d54_5250_4c4e_0002;

/// Where the parts of a planner buffer lie. [Unit: bytes from its start]
#[derive(Clone, Copy, Debug)]
struct Parts {
    /// The whole buffer.
    total: MtrPlannerLayout,
    /// The runtime's work memory: offset and layout.
    work_at: usize,
    work: PlannerLayout,
    /// The scratch array of `capacity` observations.
    scratch_at: usize,
}

/// The parts for `capacity` targets and `horizon` steps; `None` when out of range.
fn parts(capacity: u32, horizon: u32) -> Option<Parts> {
    if !(1..=MTR_MAX_HORIZON).contains(&horizon) {
        return None;
    }
    let work = PlannerLayout::new(capacity as usize, horizon as usize)?;
    let work_at = size_of::<Slot>().checked_next_multiple_of(work.align)?;
    let scratch_at = work_at
        .checked_add(work.bytes)?
        .checked_next_multiple_of(align_of::<TargetObs>())?;
    let scratch = (capacity as usize).checked_mul(size_of::<TargetObs>())?;
    Some(Parts {
        total: MtrPlannerLayout {
            bytes: scratch_at.checked_add(scratch)?,
            align: align_of::<Slot>().max(work.align),
        },
        work_at,
        work,
        scratch_at,
    })
}

fn buf_error(e: BufError) -> MtrError {
    match e {
        BufError::BadCapacity => MtrError::BadCapacity,
        BufError::TooSmall { .. } => MtrError::BufferTooSmall,
        BufError::Misaligned { .. } => MtrError::Misaligned,
    }
}

/// The memory a planner for `capacity` targets (visible + ghosts,
/// `1..=MTR_MAX_CAPACITY`) and `horizon` steps (`1..=MTR_MAX_HORIZON`)
/// needs: `out->bytes` bytes starting at a multiple of `out->align`.
///
/// # Safety
/// `out` writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mtr_planner_layout(
    capacity: u32,
    horizon: u32,
    out: *mut MtrPlannerLayout,
) -> MtrError {
    let Some(p) = parts(capacity, horizon) else {
        return MtrError::BadCapacity;
    };
    // SAFETY: forwarded contract.
    unsafe { check::put(out, p.total) }
}

/// The runtime's default configuration (90° cone, range 20, horizon 20,
/// ghosts and stand-off on).
///
/// # Safety
/// `out` writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mtr_planner_config_default(out: *mut MtrPlannerConfig) -> MtrError {
    // SAFETY: forwarded contract.
    unsafe { check::put(out, MtrPlannerConfig::from_rt(&PlannerConfig::default())) }
}

/// Creates a planner for `map` with the camera at `*start`, in the caller's
/// buffer `mem` of `mem_len` bytes (at least `mtr_planner_layout(capacity,
/// cfg->horizon).bytes`, aligned to its `.align`), and writes its handle
/// to `*out` (it is `mem`). The buffer then belongs to the planner: do not
/// move, copy or reuse it while the planner is used; calling this again on
/// it starts a new planner. The map's `.mtr` bytes must outlive it. The
/// planner keeps its own copy of the map handle. Zero, negative or
/// out-of-range configuration values are replaced by the defaults
/// (`mtr_planner_config` reads what is used); NaN and infinities are refused.
///
/// # Safety
/// `map` from `mtr_map_load` (bytes alive); `cfg`, `start` readable; `mem`
/// writable for `mem_len` bytes; `out` writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mtr_planner_create(
    map: *const MtrMap,
    cfg: *const MtrPlannerConfig,
    start: *const MtrPose,
    capacity: u32,
    mem: *mut c_void,
    mem_len: usize,
    out: *mut *mut MtrPlanner,
) -> MtrError {
    // SAFETY: forwarded contract.
    let m = tri!(unsafe { map_of(map) });
    // SAFETY: forwarded contract; copied out at once.
    let cfg = *tri!(unsafe { check::get(cfg) });
    // SAFETY: forwarded contract; copied out at once.
    let start = *tri!(unsafe { check::get(start) });
    tri!(check::ptr(out.cast_const()));
    if !(cfg.is_finite() && start.is_finite()) {
        return MtrError::NotFinite;
    }
    let Some(p) = parts(capacity, cfg.horizon) else {
        return MtrError::BadCapacity;
    };
    if mem.is_null() {
        return MtrError::NullPointer;
    }
    if !(mem as usize).is_multiple_of(p.total.align) {
        return MtrError::Misaligned;
    }
    if mem_len < p.total.bytes {
        return MtrError::BufferTooSmall;
    }
    let base = mem.cast::<u8>();
    // SAFETY: `work_at + work.bytes ≤ total.bytes ≤ mem_len` (by `parts`
    // and the check above), so the region lies inside the caller's buffer,
    // after the Slot and before the scratch: nothing else refers to it. The
    // 'static lifetime stands for the caller's promise to keep the buffer
    // for as long as the planner is used.
    let work: &'static mut [u8] =
        unsafe { core::slice::from_raw_parts_mut(base.add(p.work_at), p.work.bytes) };
    let planner = match BufPlanner::new(m, cfg.to_rt(), start.to_rt(), capacity as usize, work) {
        Ok(b) => b,
        Err(e) => return buf_error(e),
    };
    let slot = Slot {
        magic: PLANNER_MAGIC,
        capacity: capacity as usize,
        scratch_at: p.scratch_at,
        map: m,
        planner,
    };
    // SAFETY: `mem` is non-NULL, aligned for Slot (total.align ≥ its
    // alignment) and at least `total.bytes ≥ size_of::<Slot>()` bytes long
    // (checked), writable (contract).
    unsafe { base.cast::<Slot>().write(slot) };
    // SAFETY: `out` checked non-NULL and aligned; writable (contract).
    unsafe { out.write(mem.cast::<MtrPlanner>()) };
    MtrError::Ok
}

/// The slot behind a planner handle, checked.
///
/// # Safety
/// `p`, when non-NULL and aligned, points to a buffer the caller gave
/// `mtr_planner_create` (of at least the layout's size) or to at least
/// `size_of::<Slot>()` readable bytes; nothing else uses it meanwhile.
unsafe fn slot_of<'a>(p: *const MtrPlanner) -> Result<&'a Slot, MtrError> {
    let s = p.cast::<Slot>();
    check::ptr(s)?;
    // SAFETY: aligned, non-NULL; the first word is readable (contract).
    if unsafe { s.cast::<u64>().read() } != PLANNER_MAGIC {
        return Err(MtrError::BadHandle);
    }
    // SAFETY: the marker says `mtr_planner_create` wrote a Slot here.
    Ok(unsafe { &*s })
}

/// One frame. `seen[0..n_seen]` are the targets the camera sees now
/// (select them with `mtr_sees`), `group_size` the size of the whole group
/// (`>= n_seen`; the hidden `group_size - n_seen` get ghost targets when
/// ghosts are on). Writes the new pose, the status flags and counts to
/// `*out`. On an error code (NULL or misaligned pointer, a NaN or infinite
/// number in `seen`, `group_size < n_seen`) nothing changes.
///
/// # Safety
/// `planner` from `mtr_planner_create`; `seen` readable for `n_seen`
/// targets (may be NULL when `n_seen == 0`); `out` writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mtr_planner_step(
    planner: *mut MtrPlanner,
    seen: *const MtrTarget,
    n_seen: usize,
    group_size: u32,
    out: *mut MtrStepOutput,
) -> MtrError {
    // SAFETY: forwarded contract (checks the marker).
    tri!(unsafe { slot_of(planner) });
    tri!(check::ptr(out.cast_const()));
    // SAFETY: forwarded contract.
    let seen = tri!(unsafe { check::slice(seen, n_seen) });
    if !seen.iter().all(MtrTarget::is_finite) {
        return MtrError::NotFinite;
    }
    if (group_size as usize) < seen.len() {
        return MtrError::GroupTooSmall;
    }
    let s = planner.cast::<Slot>();
    // SAFETY: `slot_of` verified a created Slot at `s`; the caller gives us
    // the planner exclusively for this call.
    let slot = unsafe { &mut *s };
    let capacity = slot.capacity;
    // SAFETY: the buffer is `parts(capacity, ..).total.bytes` long, so the
    // scratch array of `capacity` observations at `scratch_at` lies inside
    // it, aligned for TargetObs (the buffer's alignment is at least
    // TargetObs's and `scratch_at` is a multiple of it), after the work
    // region.
    let scratch = unsafe { s.cast::<u8>().add(slot.scratch_at).cast::<TargetObs>() };
    // The runtime's own rule (non-finite was refused above): off-map
    // observations are dropped, the first `capacity` valid ones are kept.
    let mut flags = 0u32;
    let mut k = 0usize;
    let rt_map = slot.map;
    for t in seen {
        if rt_map.cell_at([t.x, t.y]).is_none() {
            flags |= MTR_STATUS_INVALID_INPUT;
            continue;
        }
        if k >= capacity {
            flags |= MTR_STATUS_CAPACITY_EXCEEDED;
            break;
        }
        // SAFETY: k < capacity, the scratch array has `capacity` slots.
        unsafe { scratch.add(k).write(t.to_rt()) };
        k = k.saturating_add(1);
    }
    // SAFETY: the first `k` scratch slots were written just above; the
    // scratch lies after the Slot and the work region, so it overlaps
    // neither.
    let obs = unsafe { core::slice::from_raw_parts(scratch.cast_const(), k) };
    let o = slot.planner.step(obs, group_size);
    let r = MtrStepOutput {
        pose: MtrPose::from_rt(o.pose),
        status: o.status.0 | flags,
        targets: o.targets,
        ghosts: o.ghosts,
        score: o.score,
        plan_len: o.plan_len,
    };
    // SAFETY: checked non-NULL and aligned; writable (contract).
    unsafe { out.write(r) };
    MtrError::Ok
}

/// The camera's current pose.
///
/// # Safety
/// `planner` from `mtr_planner_create`; `out` writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mtr_planner_pose(
    planner: *const MtrPlanner,
    out: *mut MtrPose,
) -> MtrError {
    // SAFETY: forwarded contract.
    let s = tri!(unsafe { slot_of(planner) });
    // SAFETY: forwarded contract.
    unsafe { check::put(out, MtrPose::from_rt(s.planner.pose())) }
}

/// The configuration in use (after the defaults replaced unusable values).
///
/// # Safety
/// `planner` from `mtr_planner_create`; `out` writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mtr_planner_config(
    planner: *const MtrPlanner,
    out: *mut MtrPlannerConfig,
) -> MtrError {
    // SAFETY: forwarded contract.
    let s = tri!(unsafe { slot_of(planner) });
    // SAFETY: forwarded contract.
    unsafe { check::put(out, MtrPlannerConfig::from_rt(s.planner.config())) }
}

/// The MTR whose supporting path the camera is on, `MTR_NONE` while it is
/// off path (approaching one).
///
/// # Safety
/// `planner` from `mtr_planner_create`; `out` writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mtr_planner_current_mtr(
    planner: *const MtrPlanner,
    out: *mut u32,
) -> MtrError {
    // SAFETY: forwarded contract.
    let s = tri!(unsafe { slot_of(planner) });
    // SAFETY: forwarded contract.
    unsafe { check::put(out, s.planner.current_mtr().unwrap_or(MTR_NONE)) }
}

/// While searching: `*goal` = the MTR the camera is heading for
/// (`MTR_NONE` when none) and `*possible` = how many MTRs the group may be
/// in; both `MTR_NONE` when the camera is not searching.
///
/// # Safety
/// `planner` from `mtr_planner_create`; `goal`, `possible` writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mtr_planner_search(
    planner: *const MtrPlanner,
    goal: *mut u32,
    possible: *mut u32,
) -> MtrError {
    // SAFETY: forwarded contract.
    let s = tri!(unsafe { slot_of(planner) });
    tri!(check::ptr(goal.cast_const()));
    tri!(check::ptr(possible.cast_const()));
    let (g, n) = match s.planner.search_info() {
        Some(i) => (i.goal.unwrap_or(MTR_NONE), i.possible),
        None => (MTR_NONE, MTR_NONE),
    };
    // SAFETY: both checked non-NULL and aligned; writable (contract).
    unsafe {
        goal.write(g);
        possible.write(n);
    }
    MtrError::Ok
}

/// `*out` = 1 when the search believes the group may be in MTR `mtr`, else
/// 0 (always 0 when not searching).
///
/// # Safety
/// `planner` from `mtr_planner_create`; `out` writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mtr_planner_maybe_in(
    planner: *const MtrPlanner,
    mtr: u32,
    out: *mut u8,
) -> MtrError {
    // SAFETY: forwarded contract.
    let s = tri!(unsafe { slot_of(planner) });
    if mtr >= s.map.mtr_count() {
        return MtrError::OutOfRange;
    }
    // SAFETY: forwarded contract.
    unsafe { check::put(out, u8::from(s.planner.maybe_in(mtr))) }
}

fn vecs(v: &[[f32; 2]]) -> impl Iterator<Item = MtrVec2> + '_ {
    v.iter().map(|p| MtrVec2 { x: p[0], y: p[1] })
}

/// The current plan (camera positions for the coming steps): the first
/// `cap` to `out`, their number to `*n`. [Unit: world units]
///
/// # Safety
/// `planner` from `mtr_planner_create`; `out` writable for `cap` points;
/// `n` writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mtr_planner_plan(
    planner: *const MtrPlanner,
    out: *mut MtrVec2,
    cap: usize,
    n: *mut usize,
) -> MtrError {
    // SAFETY: forwarded contract.
    let s = tri!(unsafe { slot_of(planner) });
    // SAFETY: forwarded contract.
    unsafe { check::write_list(vecs(s.planner.plan()), out, cap, n) }
}

/// The ghost targets placed in the last step: the first `cap` to `out`,
/// their number to `*n`. [Unit: world units]
///
/// # Safety
/// `planner` from `mtr_planner_create`; `out` writable for `cap` points;
/// `n` writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mtr_planner_ghosts(
    planner: *const MtrPlanner,
    out: *mut MtrVec2,
    cap: usize,
    n: *mut usize,
) -> MtrError {
    // SAFETY: forwarded contract.
    let s = tri!(unsafe { slot_of(planner) });
    // SAFETY: forwarded contract.
    unsafe { check::write_list(vecs(s.planner.ghosts()), out, cap, n) }
}

/// All targets of the last step, the visible ones first, then the ghosts:
/// the first `cap` to `out`, their number to `*n`. [Unit: world units]
///
/// # Safety
/// `planner` from `mtr_planner_create`; `out` writable for `cap` points;
/// `n` writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mtr_planner_targets(
    planner: *const MtrPlanner,
    out: *mut MtrVec2,
    cap: usize,
    n: *mut usize,
) -> MtrError {
    // SAFETY: forwarded contract.
    let s = tri!(unsafe { slot_of(planner) });
    // SAFETY: forwarded contract.
    unsafe { check::write_list(vecs(s.planner.targets()), out, cap, n) }
}
