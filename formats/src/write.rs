//! The writer (feature `write`, needs `alloc`): turns plain slices into the
//! canonical `.mtr` bytes. Deterministic: the output depends only on the
//! input values (no hash maps, no thread count, no timestamps).
//!
//! Choices it makes (all recorded in the header so readers need not know
//! them): the offset block size `B ∈ {8, 16, 32, 64, 128}` and the cell
//! delta width (`u8` or `u16`) giving the smallest index, ties to the
//! smaller `B`; entries in their shortest canonical encoding. The result is re-parsed with [`crate::MtrFile::parse`] before it is
//! returned, so the writer never emits a file the reader rejects.
#![allow(clippy::arithmetic_side_effects, clippy::indexing_slicing)]

use crate::LoadError;
use crate::layout::*;
use alloc::vec;
use alloc::vec::Vec;
use core::fmt;

/// One MTR to write.
#[derive(Clone, Copy, Debug)]
pub struct MtrInput<'a> {
    /// Medial-axis edge id (informational).
    pub edge: u32,
    /// Supporting path vertices, ≥ 1. [Unit: world units]
    pub path: &'a [[f64; 2]],
    /// Cumulative arc length at each vertex, starting at 0. [Size: path.len()] [Unit: world units]
    pub cum_length: &'a [f64],
    /// `(cell index, s, t)` with `0 ≤ s ≤ t ≤ 1` (fractions of |π|),
    /// each cell at most once.
    pub cells: &'a [(u32, f64, f64)],
}

/// Everything a file holds.
#[derive(Clone, Copy, Debug)]
pub struct FileInput<'a> {
    /// Map name (UTF-8, stored verbatim).
    pub name: &'a str,
    /// Hash of the source map.
    pub source_hash: u64,
    /// The medial-axis pruning parameter the map was compiled with, > 0;
    /// stored in the compile-parameters section, whose FNV-1a hash is the
    /// header's `params_hash`. [Unit: world units]
    pub lambda: f64,
    /// Columns. [Unit: cells]
    pub width: u32,
    /// Rows. [Unit: cells]
    pub height: u32,
    /// Cell side. [Unit: world units]
    pub cell_size: f64,
    /// Outer corner of cell (0, 0). [Unit: world units]
    pub origin: [f64; 2],
    /// Row-major, `true` = blocked. [Size: width·height]
    pub blocked: &'a [bool],
    /// MTRs in id order.
    pub mtrs: &'a [MtrInput<'a>],
    /// Pairs `(i, j)` of overlapping MTRs (any order; duplicates allowed).
    pub overlaps: &'a [(u32, u32)],
}

/// Why the input cannot be written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WriteError {
    /// Width or height is 0 or above [`MAX_SIDE`], or `blocked` has the wrong length.
    Grid,
    /// A count does not fit the format's `u32` fields.
    TooLarge,
    /// MTR `mtr` has an empty path or `cum_length.len() != path.len()`.
    Path {
        /// MTR id.
        mtr: u32,
    },
    /// MTR `mtr` lists a cell out of range, blocked, twice, or with `s > t`.
    Cell {
        /// MTR id.
        mtr: u32,
        /// Cell index.
        cell: u32,
    },
    /// An overlap pair refers to a missing MTR or pairs an MTR with itself.
    Overlap {
        /// First id.
        a: u32,
        /// Second id.
        b: u32,
    },
    /// The assembled file failed validation (values the format cannot hold,
    /// e.g. non-finite floats or inconsistent cumulative lengths).
    Invalid(LoadError),
    /// λ is not a positive finite number.
    Params,
}

impl fmt::Display for WriteError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            WriteError::Grid => write!(f, "grid size out of range or occupancy length wrong"),
            WriteError::TooLarge => write!(f, "counts too large for the format"),
            WriteError::Path { mtr } => write!(
                f,
                "mtr {mtr}: empty path or cumulative lengths of the wrong size"
            ),
            WriteError::Cell { mtr, cell } => {
                write!(
                    f,
                    "mtr {mtr}: cell {cell} out of range, blocked, repeated or with s > t"
                )
            }
            WriteError::Overlap { a, b } => write!(f, "bad overlap pair ({a}, {b})"),
            WriteError::Invalid(e) => write!(f, "written file does not validate: {e}"),
            WriteError::Params => write!(f, "lambda must be a positive finite number"),
        }
    }
}

impl core::error::Error for WriteError {}

/// Appends one entry in canonical form (FORMAT.md §5.4).
pub(crate) fn encode_entry(out: &mut Vec<u8>, prev: Option<u32>, id: u32, s: u16, t: u16) {
    let base = prev.map_or(0, |p| p + 1);
    let delta = id - base;
    let tag = match (s == 0, t == u16::MAX) {
        (true, true) => TAG_FULL,
        (true, false) => TAG_TO_T,
        (false, true) => TAG_FROM_S,
        (false, false) => TAG_BOTH,
    };
    if delta < u32::from(DELTA_ESCAPE) {
        out.push(tag << 6 | delta as u8);
    } else {
        out.push(tag << 6 | DELTA_ESCAPE);
        let mut v = delta - u32::from(DELTA_ESCAPE);
        loop {
            let b = (v & 0x7F) as u8;
            v >>= 7;
            if v == 0 {
                out.push(b);
                break;
            }
            out.push(b | 0x80);
        }
    }
    if tag == TAG_FROM_S || tag == TAG_BOTH {
        out.extend_from_slice(&s.to_le_bytes());
    }
    if tag == TAG_TO_T || tag == TAG_BOTH {
        out.extend_from_slice(&t.to_le_bytes());
    }
}

/// `x` as `f32`, with a negative zero stored as `+0.0` (canonical form).
fn f32_canonical(x: f64) -> f32 {
    (x as f32) + 0.0
}

fn u32_of(x: usize) -> Result<u32, WriteError> {
    u32::try_from(x).map_err(|_| WriteError::TooLarge)
}

/// Encodes `input` as `.mtr` bytes.
///
/// # Errors
/// [`WriteError`] for input the format cannot represent.
pub fn write(input: &FileInput<'_>) -> Result<Vec<u8>, WriteError> {
    let w = input.width;
    let h = input.height;
    if w == 0 || h == 0 || w > MAX_SIDE || h > MAX_SIDE {
        return Err(WriteError::Grid);
    }
    let n = (w as usize)
        .checked_mul(h as usize)
        .ok_or(WriteError::Grid)?;
    u32_of(n)?;
    if input.blocked.len() != n {
        return Err(WriteError::Grid);
    }
    let m = input.mtrs.len();
    let mtr_count = u32_of(m)?;

    // Per-cell entry lists by counting sort: MTRs in id order, so each
    // cell's list is ordered by id.
    let mut count = vec![0u32; n + 1];
    for (id, mtr) in input.mtrs.iter().enumerate() {
        for &(cell, s, t) in mtr.cells {
            let bad = WriteError::Cell {
                mtr: id as u32,
                cell,
            };
            let c = cell as usize;
            if c >= n || input.blocked[c] || s.partial_cmp(&t).is_none_or(|o| o.is_gt()) {
                return Err(bad);
            }
            count[c + 1] += 1;
        }
    }
    for i in 0..n {
        count[i + 1] = count[i]
            .checked_add(count[i + 1])
            .ok_or(WriteError::TooLarge)?;
    }
    let entry_count = count[n];
    let mut fill = count.clone();
    let mut entries = vec![(0u32, 0u16, 0u16); entry_count as usize];
    for (id, mtr) in input.mtrs.iter().enumerate() {
        for &(cell, s, t) in mtr.cells {
            let c = cell as usize;
            let slot = fill[c] as usize;
            if slot > count[c] as usize && entries[slot - 1].0 == id as u32 {
                return Err(WriteError::Cell {
                    mtr: id as u32,
                    cell,
                });
            }
            entries[slot] = (id as u32, quantize(s), quantize(t));
            fill[c] += 1;
        }
    }

    // Per-cell entry streams (FORMAT.md §5.4) and their byte offsets.
    let mut stream: Vec<u8> = Vec::with_capacity(entries.len() * 3);
    let mut boff = vec![0u32; n + 1];
    for c in 0..n {
        let mut prev: Option<u32> = None;
        for &(id, s, t) in &entries[count[c] as usize..count[c + 1] as usize] {
            encode_entry(&mut stream, prev, id, s, t);
            prev = Some(id);
        }
        boff[c + 1] = u32_of(stream.len())?;
    }
    // Index over free cells only (blocked cells have empty streams).
    let mut free_off: Vec<u32> = (0..n)
        .filter(|&c| !input.blocked[c])
        .map(|c| boff[c])
        .collect();
    let nf = free_off.len();
    free_off.push(boff[n]);
    let count = free_off;

    // Offset index: smallest of the block sizes / delta widths that fit.
    let mut best: Option<(usize, u32, bool)> = None; // (size, shift, wide)
    for shift in 3u32..=7 {
        let b = 1usize << shift;
        let nblocks = nf.div_ceil(b);
        let mut max_delta = 0u32;
        for blk in 0..nblocks {
            let first = blk * b;
            let last = (first + b).min(nf) - 1;
            max_delta = max_delta.max(count[last] - count[first]);
        }
        for wide in [false, true] {
            let limit = if wide {
                u32::from(u16::MAX)
            } else {
                u32::from(u8::MAX)
            };
            if max_delta > limit {
                continue;
            }
            let size = (nblocks + 1) * 4 + nf * if wide { 2 } else { 1 };
            if best.is_none_or(|(s, _, _)| size < s) {
                best = Some((size, shift, wide));
            }
        }
    }
    let (_, shift, wide_deltas) = best.ok_or(WriteError::TooLarge)?;
    let b = 1usize << shift;
    let nblocks = nf.div_ceil(b);
    let mut blocks = Vec::with_capacity(nblocks + 1);
    for blk in 0..nblocks {
        blocks.push(count[blk * b]);
    }
    blocks.push(count[nf]);

    // Occupancy.
    let mut occ = vec![0u8; n.div_ceil(8)];
    for (i, &bl) in input.blocked.iter().enumerate() {
        if bl {
            occ[i / 8] |= 1 << (i % 8);
        }
    }

    // MTR table, paths, overlaps.
    let mut lists: Vec<Vec<u32>> = vec![Vec::new(); m];
    for &(a, bb) in input.overlaps {
        if a == bb || a as usize >= m || bb as usize >= m {
            return Err(WriteError::Overlap { a, b: bb });
        }
        lists[a as usize].push(bb);
        lists[bb as usize].push(a);
    }
    for l in &mut lists {
        l.sort_unstable();
        l.dedup();
    }
    let mut recs: Vec<u8> = Vec::with_capacity(m * MTR_RECORD_LEN);
    let mut verts: Vec<u8> = Vec::new();
    let mut cums: Vec<u8> = Vec::new();
    let mut ovs: Vec<u8> = Vec::new();
    let mut vstart = 0u32;
    let mut ostart = 0u32;
    for (id, mtr) in input.mtrs.iter().enumerate() {
        if mtr.path.is_empty() || mtr.cum_length.len() != mtr.path.len() {
            return Err(WriteError::Path { mtr: id as u32 });
        }
        let pc = u32_of(mtr.path.len())?;
        let oc = u32_of(lists[id].len())?;
        let mut last = 0f32;
        for (i, (p, c)) in mtr.path.iter().zip(mtr.cum_length).enumerate() {
            verts.extend_from_slice(&f32_canonical(p[0]).to_le_bytes());
            verts.extend_from_slice(&f32_canonical(p[1]).to_le_bytes());
            // The first cumulative length is 0 by definition; later ones
            // never decrease (f32 rounding of a non-decreasing f64 sequence
            // is non-decreasing).
            let cf = if i == 0 { 0.0 } else { f32_canonical(*c) };
            cums.extend_from_slice(&cf.to_le_bytes());
            last = cf;
        }
        for &o in &lists[id] {
            ovs.extend_from_slice(&o.to_le_bytes());
        }
        for v in [last.to_bits(), mtr.edge, vstart, pc, ostart, oc] {
            recs.extend_from_slice(&v.to_le_bytes());
        }
        vstart = vstart.checked_add(pc).ok_or(WriteError::TooLarge)?;
        ostart = ostart.checked_add(oc).ok_or(WriteError::TooLarge)?;
    }

    let mut blk: Vec<u8> = Vec::with_capacity(blocks.len() * 4);
    for v in &blocks {
        blk.extend_from_slice(&v.to_le_bytes());
    }
    let mut dl: Vec<u8> = Vec::with_capacity(nf * 2);
    for c in 0..nf {
        let d = count[c] - count[(c / b) * b];
        if wide_deltas {
            dl.extend_from_slice(&(d as u16).to_le_bytes());
        } else {
            dl.push(d as u8);
        }
    }

    // Compile parameters (FORMAT.md §5.11).
    if !(input.lambda.is_finite() && input.lambda > 0.0) {
        return Err(WriteError::Params);
    }
    let mut params = Vec::with_capacity(PARAMS_LEN);
    params.extend_from_slice(&input.lambda.to_le_bytes());
    params.extend_from_slice(&input.cell_size.to_le_bytes());

    // Free rank per 64-cell word.
    let mut ranks: Vec<u8> = Vec::with_capacity(n.div_ceil(64) * 4);
    let mut acc = 0u32;
    for w in 0..n.div_ceil(64) {
        ranks.extend_from_slice(&acc.to_le_bytes());
        acc += input.blocked[w * 64..((w + 1) * 64).min(n)]
            .iter()
            .filter(|b| !**b)
            .count() as u32;
    }
    let sections: [&[u8]; kind::COUNT as usize] = [
        &occ,
        &ranks,
        &blk,
        &dl,
        &stream,
        &recs,
        &verts,
        &cums,
        &ovs,
        input.name.as_bytes(),
        &params,
    ];
    let mut out = vec![0u8; HEADER_LEN + SECTION_ENTRY_LEN * sections.len()];
    let mut table = Vec::with_capacity(sections.len());
    for (i, s) in sections.iter().enumerate() {
        while !out.len().is_multiple_of(SECTION_ALIGN) {
            out.push(0);
        }
        table.push((i as u32 + 1, u32_of(out.len())?, u32_of(s.len())?));
        out.extend_from_slice(s);
    }
    while !out.len().is_multiple_of(SECTION_ALIGN) {
        out.push(0);
    }
    let file_len = u32_of(out.len())?;
    let flags = if wide_deltas { FLAG_WIDE_DELTAS } else { 0 };
    let mut hd: Vec<u8> = Vec::with_capacity(HEADER_LEN);
    hd.extend_from_slice(&MAGIC);
    for v in [
        VERSION,
        ENDIAN_CHECK,
        0, /* checksum */
        file_len,
        flags,
        kind::COUNT,
    ] {
        hd.extend_from_slice(&v.to_le_bytes());
    }
    hd.extend_from_slice(&input.source_hash.to_le_bytes());
    hd.extend_from_slice(&fnv1a64(&params).to_le_bytes());
    hd.extend_from_slice(&w.to_le_bytes());
    hd.extend_from_slice(&h.to_le_bytes());
    hd.extend_from_slice(&(input.cell_size as f32).to_le_bytes());
    hd.extend_from_slice(&f32_canonical(input.origin[0]).to_le_bytes());
    hd.extend_from_slice(&f32_canonical(input.origin[1]).to_le_bytes());
    for v in [
        mtr_count,
        entry_count,
        vstart,
        ostart,
        shift,
        u32_of(nf)?,
        0,
    ] {
        hd.extend_from_slice(&v.to_le_bytes());
    }
    debug_assert_eq!(hd.len(), HEADER_LEN);
    out[..HEADER_LEN].copy_from_slice(&hd);
    for (i, (k, o, l)) in table.iter().enumerate() {
        let at = HEADER_LEN + i * SECTION_ENTRY_LEN;
        out[at..at + 4].copy_from_slice(&k.to_le_bytes());
        out[at + 4..at + 8].copy_from_slice(&o.to_le_bytes());
        out[at + 8..at + 12].copy_from_slice(&l.to_le_bytes());
    }
    let crc = crate::crc32::crc32(&out[CHECKSUM_START..]);
    out[16..20].copy_from_slice(&crc.to_le_bytes());
    crate::MtrFile::parse(&out).map_err(WriteError::Invalid)?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn entry_codec_round_trip() {
        let ids = [
            0u32,
            1,
            2,
            62,
            63,
            64,
            126,
            127,
            200,
            16_383,
            16_500,
            70_000,
            2_000_000,
            u32::MAX - 1,
        ];
        let ends = [
            (0u16, 65535u16),
            (0, 0),
            (0, 100),
            (1, 65535),
            (5, 5),
            (7, 9000),
            (65534, 65534),
        ];
        for w in ids.windows(2) {
            for &(s, t) in &ends {
                for prev in [None, Some(w[0])] {
                    let id = w[1];
                    let mut out = Vec::new();
                    encode_entry(&mut out, prev, id, s, t);
                    let (e, used) = decode_entry(&out, prev).unwrap();
                    assert_eq!(
                        (e.mtr, e.s, e.t, used),
                        (id, s, t, out.len()),
                        "prev {prev:?} id {id}"
                    );
                    // Every strict prefix is truncated.
                    for k in 0..out.len() {
                        assert!(decode_entry(&out[..k], prev).is_err());
                    }
                }
            }
        }
    }

    #[test]
    fn non_canonical_entries_are_rejected() {
        // [s, t] tag with s = 0.
        assert_eq!(
            decode_entry(&[0xC0, 0, 0, 5, 0], None),
            Err(EntryFault::NonCanonical)
        );
        // [0, t] tag with t = 1.
        assert_eq!(
            decode_entry(&[0x40, 0xFF, 0xFF], None),
            Err(EntryFault::NonCanonical)
        );
        // s > t.
        assert_eq!(
            decode_entry(&[0xC0, 9, 0, 5, 0], None),
            Err(EntryFault::NonCanonical)
        );
        // Overlong varint (trailing zero group).
        assert_eq!(decode_entry(&[0x3F, 0x81, 0x00], None), Err(EntryFault::Id));
        // Varint longer than 5 bytes.
        assert_eq!(
            decode_entry(&[0x3F, 0x80, 0x80, 0x80, 0x80, 0x80, 0x01], None),
            Err(EntryFault::Id)
        );
        // Id overflow.
        assert_eq!(decode_entry(&[0x00], Some(u32::MAX)), Err(EntryFault::Id));
        // Full entry is one byte.
        assert_eq!(
            decode_entry(&[0x05], Some(3)),
            Ok((
                RawEntry {
                    mtr: 9,
                    s: 0,
                    t: 65535
                },
                1
            ))
        );
    }
}
