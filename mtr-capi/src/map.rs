//! The map half of the ABI: `mtr_map_load` validates `.mtr` bytes once and
//! fills a caller-owned [`MtrMap`] handle that borrows them; the lookups
//! read through it (map facts, point → cell, cell → free / centre /
//! interval entries, MTR → supporting path, line of sight, `sees`) and the
//! runtime's target motion model (`mtr_clip_speed`, `mtr_advance`), which
//! a caller needs to move targets exactly as the planner predicts them.
//!
//! Out-of-range ids give `MTR_ERROR_OUT_OF_RANGE`; a point off the map is
//! not an error (its cell is `MTR_NONE`, it is not free, nothing sees it).

use crate::check::{self, tri};
use crate::types::{
    MTR_NONE, MtrEntry, MtrError, MtrLoadFailure, MtrMap, MtrMapInfo, MtrPose, MtrTarget, MtrVec2,
    MtrView,
};
use core::ffi::CStr;
use mtr_runtime::{Check, MtrMap as RtMap};

/// What a filled [`MtrMap`] holds: a marker and the runtime's handle.
#[repr(C)]
struct MapSlot {
    magic: u64,
    map: RtMap<'static>,
}

/// Marks a handle filled by `mtr_map_load` ("MTRMAP" + layout version).
const MAP_MAGIC: u64 = 0x4d54_524d_4150_0001;

const _: () = {
    assert!(core::mem::size_of::<MapSlot>() <= core::mem::size_of::<MtrMap>());
    assert!(core::mem::align_of::<MapSlot>() <= core::mem::align_of::<MtrMap>());
};

/// The runtime map behind a handle.
///
/// # Safety
/// `p`, when non-NULL and aligned, points to an `MtrMap` the caller owns
/// (any bytes); when it was filled by `mtr_map_load` its `.mtr` bytes are
/// still alive and unchanged.
pub(crate) unsafe fn map_of(p: *const MtrMap) -> Result<RtMap<'static>, MtrError> {
    // SAFETY: forwarded contract: a valid MtrMap (all bit patterns are).
    let h = unsafe { check::get(p)? };
    if h.opaque.first() != Some(&MAP_MAGIC) {
        return Err(MtrError::BadHandle);
    }
    // SAFETY: the marker says `mtr_map_load` wrote a MapSlot here (size and
    // alignment fit, asserted above), and the bytes it borrows are alive
    // (contract). `RtMap` is `Copy`; we copy it out.
    Ok(unsafe { (*p.cast::<MapSlot>()).map })
}

fn check_message(c: Check) -> &'static CStr {
    match c {
        Check::Truncated => c"input truncated",
        Check::Magic => c"not a .mtr file (bad magic)",
        Check::Version => c"unsupported format version",
        Check::Endianness => c"wrong endianness marker",
        Check::FileLength => c"file length field differs from input length",
        Check::Checksum => c"checksum mismatch",
        Check::Flags => c"unknown flag or non-zero reserved field",
        Check::SectionTable => c"malformed section table",
        Check::SectionLength => c"section length inconsistent with counts",
        Check::Overflow => c"size arithmetic overflow",
        Check::HeaderValue => c"header value out of range",
        Check::IndexRange => c"index out of range",
        Check::Order => c"order violated",
        Check::Float => c"invalid float",
        Check::PathLength => c"path lengths inconsistent",
        Check::Consistency => c"inconsistent data",
        Check::Utf8 => c"invalid UTF-8",
        _ => c"invalid .mtr file",
    }
}

/// Validates the `len` bytes at `bytes` as a `.mtr` file (magic, version,
/// checksum, every offset and index) and fills `*out` with a handle that
/// borrows them: keep the bytes alive and unchanged while the map, or a
/// planner made from it, is used. No copy, no allocation; one pass over
/// the file. On `MTR_ERROR_INVALID_MAP`, `*why` (when `why` is not NULL)
/// says which check failed and at which byte offset; `*out` is untouched.
///
/// # Safety
/// `bytes` must point to `len` readable bytes; `out` to writable storage
/// for an `MtrMap`; `why` to a writable `MtrLoadFailure` or be NULL.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mtr_map_load(
    bytes: *const u8,
    len: usize,
    out: *mut MtrMap,
    why: *mut MtrLoadFailure,
) -> MtrError {
    tri!(check::ptr(out.cast_const()));
    if !why.is_null() && !why.is_aligned() {
        return MtrError::Misaligned;
    }
    if bytes.is_null() {
        return MtrError::NullPointer;
    }
    // SAFETY: `bytes` valid for `len` reads (contract); u8 has no alignment.
    let data: &'static [u8] = tri!(unsafe { check::slice(bytes, len) });
    match RtMap::from_bytes(data) {
        Ok(map) => {
            // SAFETY: `out` checked non-NULL and aligned for MtrMap, which
            // is large and aligned enough for a MapSlot (asserted above).
            unsafe {
                out.cast::<MapSlot>().write(MapSlot {
                    magic: MAP_MAGIC,
                    map,
                })
            };
            MtrError::Ok
        }
        Err(e) => {
            if !why.is_null() {
                let f = MtrLoadFailure {
                    offset: e.offset,
                    message: check_message(e.check).as_ptr(),
                };
                // SAFETY: non-NULL, aligned (checked above), writable (contract).
                unsafe { why.write(f) };
            }
            MtrError::InvalidMap
        }
    }
}

/// Grid size, cell size, origin and MTR count of a loaded map.
///
/// # Safety
/// `map` from `mtr_map_load` (bytes alive); `out` writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mtr_map_info(map: *const MtrMap, out: *mut MtrMapInfo) -> MtrError {
    // SAFETY: forwarded contract.
    let m = tri!(unsafe { map_of(map) });
    let o = m.origin();
    let info = MtrMapInfo {
        width: m.width(),
        height: m.height(),
        cell_size: m.cell_size(),
        origin_x: o[0],
        origin_y: o[1],
        mtr_count: m.mtr_count(),
    };
    // SAFETY: forwarded contract.
    unsafe { check::put(out, info) }
}

fn cell_ok(m: &RtMap, cell: u32) -> Result<(), MtrError> {
    // Both factors are below 2^32, so the product fits a u64.
    let cells = u64::from(m.width()).saturating_mul(u64::from(m.height()));
    if u64::from(cell) < cells {
        Ok(())
    } else {
        Err(MtrError::OutOfRange)
    }
}

fn mtr_ok(m: &RtMap, mtr: u32) -> Result<(), MtrError> {
    if mtr < m.mtr_count() {
        Ok(())
    } else {
        Err(MtrError::OutOfRange)
    }
}

fn finite(v: &[f32]) -> Result<(), MtrError> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(MtrError::NotFinite)
    }
}

/// The cell containing the point `(x, y)`, or `MTR_NONE` when it lies off
/// the grid.
///
/// # Safety
/// `map` from `mtr_map_load` (bytes alive); `out` writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mtr_map_cell_at(
    map: *const MtrMap,
    x: f32,
    y: f32,
    out: *mut u32,
) -> MtrError {
    // SAFETY: forwarded contract.
    let m = tri!(unsafe { map_of(map) });
    tri!(finite(&[x, y]));
    // SAFETY: forwarded contract.
    unsafe { check::put(out, m.cell_at([x, y]).unwrap_or(MTR_NONE)) }
}

/// The centre of cell `cell`. [Unit: world units]
///
/// # Safety
/// `map` from `mtr_map_load` (bytes alive); `out` writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mtr_map_cell_center(
    map: *const MtrMap,
    cell: u32,
    out: *mut MtrVec2,
) -> MtrError {
    // SAFETY: forwarded contract.
    let m = tri!(unsafe { map_of(map) });
    tri!(cell_ok(&m, cell));
    let c = m.cell_center(cell);
    // SAFETY: forwarded contract.
    unsafe { check::put(out, MtrVec2 { x: c[0], y: c[1] }) }
}

/// `*out` = 1 when cell `cell` is free, 0 when blocked.
///
/// # Safety
/// `map` from `mtr_map_load` (bytes alive); `out` writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mtr_map_cell_is_free(
    map: *const MtrMap,
    cell: u32,
    out: *mut u8,
) -> MtrError {
    // SAFETY: forwarded contract.
    let m = tri!(unsafe { map_of(map) });
    tri!(cell_ok(&m, cell));
    // SAFETY: forwarded contract.
    unsafe { check::put(out, u8::from(m.is_free(cell))) }
}

/// The interval entries of cell `cell`, in increasing MTR id: writes the
/// first `cap` of them to `out` and their total number to `*n` (call with
/// `cap = 0`, `out = NULL` to ask for the count). A blocked cell has none.
///
/// # Safety
/// `map` from `mtr_map_load` (bytes alive); `out` writable for `cap`
/// entries; `n` writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mtr_map_cell_entries(
    map: *const MtrMap,
    cell: u32,
    out: *mut MtrEntry,
    cap: usize,
    n: *mut usize,
) -> MtrError {
    // SAFETY: forwarded contract.
    let m = tri!(unsafe { map_of(map) });
    tri!(cell_ok(&m, cell));
    let it = m.entries(cell).map(|e| MtrEntry {
        mtr: e.mtr,
        s: e.s,
        t: e.t,
    });
    // SAFETY: forwarded contract.
    unsafe { check::write_list(it, out, cap, n) }
}

/// The length |π| of MTR `mtr`'s supporting path. [Unit: world units]
///
/// # Safety
/// `map` from `mtr_map_load` (bytes alive); `out` writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mtr_path_length(map: *const MtrMap, mtr: u32, out: *mut f32) -> MtrError {
    // SAFETY: forwarded contract.
    let m = tri!(unsafe { map_of(map) });
    tri!(mtr_ok(&m, mtr));
    // SAFETY: forwarded contract.
    unsafe { check::put(out, m.path_length(mtr)) }
}

/// The point of MTR `mtr`'s supporting path at parameter `s` (fraction of
/// its length, clamped to 0..1).
///
/// # Safety
/// `map` from `mtr_map_load` (bytes alive); `out` writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mtr_path_point(
    map: *const MtrMap,
    mtr: u32,
    s: f32,
    out: *mut MtrVec2,
) -> MtrError {
    // SAFETY: forwarded contract.
    let m = tri!(unsafe { map_of(map) });
    tri!(mtr_ok(&m, mtr));
    tri!(finite(&[s]));
    let p = m.path_point(mtr, s);
    // SAFETY: forwarded contract.
    unsafe { check::put(out, MtrVec2 { x: p[0], y: p[1] }) }
}

/// The parameter (0..1) of the point of MTR `mtr`'s path nearest `(x, y)`.
///
/// # Safety
/// `map` from `mtr_map_load` (bytes alive); `out` writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mtr_path_param(
    map: *const MtrMap,
    mtr: u32,
    x: f32,
    y: f32,
    out: *mut f32,
) -> MtrError {
    // SAFETY: forwarded contract.
    let m = tri!(unsafe { map_of(map) });
    tri!(mtr_ok(&m, mtr));
    tri!(finite(&[x, y]));
    // SAFETY: forwarded contract.
    unsafe { check::put(out, m.path_param(mtr, [x, y])) }
}

/// The vertices of MTR `mtr`'s supporting path from `s = 0` to `s = 1`:
/// the first `cap` to `out`, their number to `*n`.
///
/// # Safety
/// `map` from `mtr_map_load` (bytes alive); `out` writable for `cap`
/// points; `n` writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mtr_path_vertices(
    map: *const MtrMap,
    mtr: u32,
    out: *mut MtrVec2,
    cap: usize,
    n: *mut usize,
) -> MtrError {
    // SAFETY: forwarded contract.
    let m = tri!(unsafe { map_of(map) });
    tri!(mtr_ok(&m, mtr));
    let it = m.path_vertices(mtr).map(|p| MtrVec2 { x: p[0], y: p[1] });
    // SAFETY: forwarded contract.
    unsafe { check::write_list(it, out, cap, n) }
}

/// `*out` = 1 when the segment `(ax, ay)`–`(bx, by)` is unobstructed by
/// the map's grid (the runtime's exact rule), else 0.
///
/// # Safety
/// `map` from `mtr_map_load` (bytes alive); `out` writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mtr_map_line_of_sight(
    map: *const MtrMap,
    ax: f32,
    ay: f32,
    bx: f32,
    by: f32,
    out: *mut u8,
) -> MtrError {
    // SAFETY: forwarded contract.
    let m = tri!(unsafe { map_of(map) });
    tri!(finite(&[ax, ay, bx, by]));
    // SAFETY: forwarded contract.
    unsafe { check::put(out, u8::from(m.line_of_sight([ax, ay], [bx, by]))) }
}

/// `*out` = 1 when a camera at `*pose` with field of view `*view` sees the
/// point `(x, y)`: inside the cone and its range, and in line of sight.
/// The planner's own rule, so callers should select the targets they pass
/// to `mtr_planner_step` with it.
///
/// # Safety
/// `map` from `mtr_map_load` (bytes alive); `pose`, `view` readable;
/// `out` writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mtr_sees(
    map: *const MtrMap,
    pose: *const MtrPose,
    view: *const MtrView,
    x: f32,
    y: f32,
    out: *mut u8,
) -> MtrError {
    // SAFETY: forwarded contract.
    let m = tri!(unsafe { map_of(map) });
    // SAFETY: forwarded contract; copied out at once.
    let pose = *tri!(unsafe { check::get(pose) });
    // SAFETY: forwarded contract; copied out at once.
    let view = *tri!(unsafe { check::get(view) });
    if !(pose.is_finite() && view.is_finite()) {
        return MtrError::NotFinite;
    }
    tri!(finite(&[x, y]));
    let seen = mtr_runtime::sees(&m, &pose.to_rt(), &view.to_rt(), [x, y]);
    // SAFETY: forwarded contract.
    unsafe { check::put(out, u8::from(seen)) }
}

/// The velocity `(vx, vy)` with its length clipped to `vmax` (the clip the
/// planner applies to every observed velocity).
///
/// # Safety
/// `out` writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mtr_clip_speed(
    vx: f32,
    vy: f32,
    vmax: f32,
    out: *mut MtrVec2,
) -> MtrError {
    tri!(finite(&[vx, vy, vmax]));
    let v = mtr_runtime::predict::clip_speed([vx, vy], vmax);
    // SAFETY: forwarded contract.
    unsafe { check::put(out, MtrVec2 { x: v[0], y: v[1] }) }
}

/// Moves a target one step of `dt` seconds at its velocity, kept in free
/// space as the planner predicts it (sub-steps of half a cell; sliding
/// along obstacles loses the blocked velocity component). `*out` gets the
/// new position and velocity; `out` may equal `target`.
///
/// # Safety
/// `map` from `mtr_map_load` (bytes alive); `target` readable; `out`
/// writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mtr_advance(
    map: *const MtrMap,
    target: *const MtrTarget,
    dt: f32,
    out: *mut MtrTarget,
) -> MtrError {
    // SAFETY: forwarded contract.
    let m = tri!(unsafe { map_of(map) });
    // SAFETY: forwarded contract; copied out before `out` is written.
    let t = *tri!(unsafe { check::get(target) });
    if !t.is_finite() {
        return MtrError::NotFinite;
    }
    tri!(finite(&[dt]));
    let (p, v) = mtr_runtime::predict::advance(&m, [t.x, t.y], [t.vx, t.vy], dt);
    let r = MtrTarget {
        x: p[0],
        y: p[1],
        vx: v[0],
        vy: v[1],
    };
    // SAFETY: forwarded contract.
    unsafe { check::put(out, r) }
}
