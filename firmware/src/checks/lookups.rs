//! Grid, entry and path lookups against the host's values (bit-exact).
use super::{FNV_INIT, Failure, fnv};
use crate::expected as x;
use mtr_runtime::MtrMap;

fn fail<T>(item: usize, what: &'static str) -> Result<T, Failure> {
    Err(Failure { item, what })
}

/// Header values and a digest of every cell's entries.
pub fn summary(map: &MtrMap<'_>) -> Result<u32, Failure> {
    if map.width() != x::WIDTH || map.height() != x::HEIGHT {
        return fail(0, "grid size");
    }
    if map.mtr_count() != x::MTR_COUNT {
        return fail(0, "mtr count");
    }
    let mut h = FNV_INIT;
    let mut free = 0u32;
    for cell in 0..map.width() * map.height() {
        free += u32::from(map.is_free(cell));
        for e in map.entries(cell) {
            h = fnv(fnv(fnv(h, e.mtr), e.s.to_bits()), e.t.to_bits());
        }
    }
    if free != x::FREE_CELLS {
        return fail(0, "free cell count");
    }
    if h != x::ENTRY_DIGEST {
        return fail(0, "entry digest over all cells");
    }
    Ok(map.width() * map.height())
}

/// Point → cell → free flag, entry count and entry digest.
pub fn cells(map: &MtrMap<'_>) -> Result<u32, Failure> {
    for (i, q) in x::CELLS.iter().enumerate() {
        let cell = map.cell_at(q.p);
        if cell != q.cell {
            return fail(i, "cell_at");
        }
        let Some(c) = cell else { continue };
        if map.is_free(c) != q.free {
            return fail(i, "is_free");
        }
        let mut h = FNV_INIT;
        let mut n = 0;
        for e in map.entries(c) {
            n += 1;
            h = fnv(fnv(fnv(h, e.mtr), e.s.to_bits()), e.t.to_bits());
        }
        if n != q.entries || h != q.digest {
            return fail(i, "entries");
        }
        let cc = map.cell_center(c);
        if cc[0].to_bits() != q.center[0] || cc[1].to_bits() != q.center[1] {
            return fail(i, "cell_center");
        }
    }
    Ok(x::CELLS.len() as u32)
}

/// MTR, s → point on the supporting path.
pub fn path_points(map: &MtrMap<'_>) -> Result<u32, Failure> {
    for (i, q) in x::PATH_POINTS.iter().enumerate() {
        let p = map.path_point(q.mtr, q.s);
        if p[0].to_bits() != q.point[0] || p[1].to_bits() != q.point[1] {
            return fail(i, "path_point");
        }
        if map.path_length(q.mtr).to_bits() != q.length {
            return fail(i, "path_length");
        }
    }
    Ok(x::PATH_POINTS.len() as u32)
}

/// MTR, point → nearest path parameter.
pub fn path_params(map: &MtrMap<'_>) -> Result<u32, Failure> {
    for (i, q) in x::PATH_PARAMS.iter().enumerate() {
        if map.path_param(q.mtr, q.p).to_bits() != q.s {
            return fail(i, "path_param");
        }
    }
    Ok(x::PATH_PARAMS.len() as u32)
}
