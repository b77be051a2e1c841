//! The read side: [`MtrFile::parse`] validates a whole `.mtr` file in one
//! pass and returns a borrowed view; after that every accessor is
//! infallible, allocation-free and O(1) (out-of-range arguments give a
//! documented neutral value instead of a panic).
//!
//! Validation order (each step may rely on the previous ones): header
//! length → magic → version → endianness marker → file length → CRC-32 →
//! flags and reserved fields → header values → section table (count, kinds
//! in order, canonical offsets, lengths from the counts, zero padding) →
//! occupancy padding bits and free ranks → block offsets and cell deltas
//! (monotone CSR over free cells) → every free cell's entry stream
//! (canonical, ids in range and strictly increasing, `s ≤ t`) → MTR table (contiguous path and overlap ranges) →
//! paths (finite vertices, cumulative lengths start at 0, non-decreasing,
//! consistent with the vertex distances and with the MTR length) → overlap
//! lists (in range, no self, strictly increasing, symmetric) → name UTF-8.

use crate::error::{Check, LoadError};
use crate::layout::*;
use zerocopy::FromBytes;
use zerocopy::little_endian::{F32, U32};

/// One interval entry as stored: MTR id and quantized ends (`q / 65535`
/// of |π|).
pub type Entry = RawEntry;

/// Iterator over the entries of one cell (decodes its byte stream). Made
/// by [`MtrFile::cell_entries`]; yields entries in increasing MTR id.
#[derive(Clone, Debug)]
pub struct CellEntries<'a> {
    rest: &'a [u8],
    prev: Option<u32>,
}

impl Iterator for CellEntries<'_> {
    type Item = Entry;
    #[inline]
    fn next(&mut self) -> Option<Entry> {
        if self.rest.is_empty() {
            return None;
        }
        match decode_entry(self.rest, self.prev) {
            Ok((e, used)) => {
                self.rest = self.rest.get(used..).unwrap_or(&[]);
                self.prev = Some(e.mtr);
                Some(e)
            }
            // Impossible after validation; stop rather than panic.
            Err(_) => {
                self.rest = &[];
                None
            }
        }
    }
    #[inline]
    fn size_hint(&self) -> (usize, Option<usize>) {
        (usize::from(!self.rest.is_empty()), Some(self.rest.len()))
    }
}

impl core::iter::FusedIterator for CellEntries<'_> {}

impl<'a> CellEntries<'a> {
    /// The next entry's MTR id, with its ends left unread
    /// ([`EntryEnds::get`] reads them): the same ids and ends as
    /// [`Iterator::next`], for a reader that wants the ends of only some
    /// entries (the runtime planner, which reads ids up to the slots it
    /// plans on). The stream was validated when the file was parsed, so an
    /// entry is taken from its tag and first byte alone; an id too large
    /// for that byte (a varint follows) goes through the full decoder.
    #[inline]
    pub fn next_lazy(&mut self) -> Option<(u32, EntryEnds<'a>)> {
        let all = self.rest;
        let (&b0, rest) = all.split_first()?;
        let tag = b0 >> 6;
        let delta = b0 & 0x3F;
        if delta == DELTA_ESCAPE {
            // Rare (an id 63 or more past the previous one): the full
            // decoder; the ends are the entry's last bytes.
            let e = self.next()?;
            let used = all.len().saturating_sub(self.rest.len());
            let n = ends_len(tag);
            let ends = all.get(used.saturating_sub(n)..used).unwrap_or(&[]);
            return Some((e.mtr, EntryEnds { tag, ends }));
        }
        let base = self.prev.map_or(0, |p| p.wrapping_add(1));
        let mtr = base.wrapping_add(u32::from(delta));
        let Some((ends, after)) = rest.split_at_checked(ends_len(tag)) else {
            // Impossible after validation; stop rather than panic.
            self.rest = &[];
            return None;
        };
        self.rest = after;
        self.prev = Some(mtr);
        Some((mtr, EntryEnds { tag, ends }))
    }
}

/// Bytes of stored ends after an entry's first byte (and id varint) for
/// its tag (FORMAT.md §5.4).
#[inline]
fn ends_len(tag: u8) -> usize {
    match tag {
        TAG_FULL => 0,
        TAG_TO_T | TAG_FROM_S => 2,
        _ => 4,
    }
}

/// The ends of one entry, unread (see [`CellEntries::next_lazy`]).
#[derive(Clone, Copy, Debug)]
pub struct EntryEnds<'a> {
    tag: u8,
    /// The stored ends: none, one or two little-endian `u16`.
    ends: &'a [u8],
}

impl EntryEnds<'_> {
    /// The quantized ends `(s, t)`, as [`Iterator::next`] gives them.
    #[inline]
    pub fn get(&self) -> (u16, u16) {
        let (first, second) = match *self.ends {
            [a, b, c, d] => (u16::from_le_bytes([a, b]), u16::from_le_bytes([c, d])),
            [a, b] => (u16::from_le_bytes([a, b]), 0),
            _ => (0, 0),
        };
        match self.tag {
            TAG_FULL => (0, u16::MAX),
            TAG_TO_T => (0, first),
            TAG_FROM_S => (first, u16::MAX),
            _ => (first, second),
        }
    }
}

/// One MTR-table record, decoded.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MtrRecordView {
    /// |π|. [Unit: world units]
    pub length: f32,
    /// Medial-axis edge id (informational).
    pub edge: u32,
    /// First vertex index.
    pub path_start: u32,
    /// Vertex count, ≥ 1.
    pub path_count: u32,
    /// First overlap item.
    pub overlap_start: u32,
    /// Overlap item count.
    pub overlap_count: u32,
}

/// A validated `.mtr` file borrowed from its bytes.
#[derive(Clone, Copy, Debug)]
pub struct MtrFile<'a> {
    bytes: &'a [u8],
    width: u32,
    height: u32,
    cells: u32,
    cell_size: f32,
    origin: [f32; 2],
    flags: u32,
    block_shift: u32,
    source_hash: u64,
    params_hash: u64,
    mtr_count: u32,
    entry_count: u32,
    vertex_count: u32,
    overlap_count: u32,
    occupancy: &'a [u8],
    ranks: &'a [U32],
    free_count: u32,
    blocks: &'a [U32],
    deltas: &'a [u8],
    entries: &'a [u8],
    mtrs: &'a [MtrRecord],
    vertices: &'a [[F32; 2]],
    cum: &'a [F32],
    overlaps: &'a [U32],
    name: &'a str,
    lambda: f64,
    params_cs: f64,
    sections: [(u32, u32); kind::COUNT as usize],
}

type R<T> = Result<T, LoadError>;

#[inline]
fn err<T>(check: Check, field: &'static str, offset: usize) -> R<T> {
    Err(LoadError::new(
        check,
        field,
        u32::try_from(offset).unwrap_or(u32::MAX),
    ))
}

#[inline]
fn mul(a: usize, b: usize, field: &'static str, at: usize) -> R<usize> {
    match a.checked_mul(b) {
        Some(v) => Ok(v),
        None => err(Check::Overflow, field, at),
    }
}

#[inline]
fn add(a: usize, b: usize, field: &'static str, at: usize) -> R<usize> {
    match a.checked_add(b) {
        Some(v) => Ok(v),
        None => err(Check::Overflow, field, at),
    }
}

#[inline]
fn align4(x: usize) -> Option<usize> {
    Some(x.checked_add(SECTION_ALIGN - 1)? & !(SECTION_ALIGN - 1))
}

#[inline]
fn us(x: u32) -> usize {
    // usize is at least 32 bits on every supported target (see below).
    x as usize
}

#[cfg(not(any(target_pointer_width = "32", target_pointer_width = "64")))]
compile_error!("mtr-format needs a 32- or 64-bit target");

impl<'a> MtrFile<'a> {
    /// Validates `bytes` completely and returns the view.
    ///
    /// # Errors
    /// The first failed check, with the field and byte offset.
    ///
    /// # Panics
    /// Never, for any input.
    pub fn parse(bytes: &'a [u8]) -> Result<Self, LoadError> {
        Self::parse_inner(bytes, true)
    }

    /// Like [`parse`](Self::parse) but without comparing the CRC-32 (every
    /// structural check still runs, so the view is just as safe to use).
    /// For fuzzing deeper than the checksum and for repair tools.
    ///
    /// # Errors
    /// The first failed check.
    pub fn parse_ignoring_checksum(bytes: &'a [u8]) -> Result<Self, LoadError> {
        Self::parse_inner(bytes, false)
    }

    // Arithmetic here is on offsets and counts that the section-length
    // checks have already bounded by `bytes.len()` (≤ isize::MAX), so it
    // cannot overflow; it is allowed here rather than spelled with
    // checked_* at every error-offset computation.
    #[allow(clippy::arithmetic_side_effects)]
    fn parse_inner(bytes: &'a [u8], verify_crc: bool) -> R<Self> {
        let (h, rest) = match Header::ref_from_prefix(bytes) {
            Ok(x) => x,
            Err(_) => return err(Check::Truncated, "header", bytes.len()),
        };
        if h.magic != MAGIC {
            return err(Check::Magic, "header.magic", 0);
        }
        if h.version.get() == 1 {
            return err(Check::OldVersion, "header.version", 8);
        }
        if h.version.get() != VERSION {
            return err(Check::Version, "header.version", 8);
        }
        if h.endian.get() != ENDIAN_CHECK {
            return err(Check::Endianness, "header.endian", 12);
        }
        if us(h.file_len.get()) != bytes.len() {
            return err(Check::FileLength, "header.file_len", 20);
        }
        if verify_crc {
            let payload = bytes.get(CHECKSUM_START..).unwrap_or(&[]);
            if crate::crc32::crc32(payload) != h.checksum.get() {
                return err(Check::Checksum, "header.checksum", 16);
            }
        }
        let flags = h.flags.get();
        if flags & !KNOWN_FLAGS != 0 {
            return err(Check::Flags, "header.flags", 24);
        }
        if h.reserved.get() != 0 {
            return err(Check::Flags, "header.reserved", 92);
        }
        let width = h.width.get();
        let height = h.height.get();
        if width == 0 || width > MAX_SIDE {
            return err(Check::HeaderValue, "header.width", 48);
        }
        if height == 0 || height > MAX_SIDE {
            return err(Check::HeaderValue, "header.height", 52);
        }
        let cells = match width.checked_mul(height) {
            Some(c) => c,
            None => return err(Check::Overflow, "header.width*height", 48),
        };
        let cell_size = h.cell_size.get();
        if !(cell_size.is_finite() && cell_size > 0.0) {
            return err(Check::Float, "header.cell_size", 56);
        }
        let origin = [h.origin_x.get(), h.origin_y.get()];
        if !origin[0].is_finite() {
            return err(Check::Float, "header.origin_x", 60);
        }
        if !origin[1].is_finite() {
            return err(Check::Float, "header.origin_y", 64);
        }
        if is_negative_zero(origin[0]) {
            return err(Check::NonCanonical, "header.origin_x (-0.0)", 60);
        }
        if is_negative_zero(origin[1]) {
            return err(Check::NonCanonical, "header.origin_y (-0.0)", 64);
        }
        // Geometry resolution: cells must be well above f32 resolution at
        // the grid's coordinates, so that cell centres and point → cell
        // conversions are exact (found by fuzzing: a denormal cell size
        // with a huge origin made `cell_at(cell_center(c))` miss `c`).
        if !geometry_fits(width, height, cell_size, origin) {
            return err(
                Check::HeaderValue,
                "header.cell_size (resolution vs grid extent)",
                56,
            );
        }
        let block_shift = h.block_shift.get();
        if block_shift > 8 {
            return err(Check::HeaderValue, "header.block_shift", 84);
        }
        let mtr_count = h.mtr_count.get();
        let entry_count = h.entry_count.get();
        let vertex_count = h.vertex_count.get();
        let overlap_count = h.overlap_count.get();

        // Section table.
        if h.section_count.get() != kind::COUNT {
            return err(Check::SectionTable, "header.section_count", 28);
        }
        let table_len = SECTION_ENTRY_LEN * kind::COUNT as usize;
        let table = match <[SectionEntry]>::ref_from_prefix_with_elems(rest, kind::COUNT as usize) {
            Ok((t, _)) => t,
            Err(_) => return err(Check::Truncated, "section table", HEADER_LEN),
        };
        let n = us(cells);
        let free_count = h.free_count.get();
        if free_count > cells {
            return err(Check::HeaderValue, "header.free_count", 88);
        }
        let nf = us(free_count);
        let nblocks = nf.div_ceil(1usize << block_shift);
        let dw = if flags & FLAG_WIDE_DELTAS != 0 { 2 } else { 1 };
        let mut sections = [(0u32, 0u32); kind::COUNT as usize];
        let mut expected_off = match align4(HEADER_LEN + table_len) {
            Some(v) => v,
            None => return err(Check::Overflow, "section table", HEADER_LEN),
        };
        let mut prev_end = HEADER_LEN + table_len;
        for (i, (e, slot)) in table.iter().zip(sections.iter_mut()).enumerate() {
            let at = HEADER_LEN + i * SECTION_ENTRY_LEN;
            let k = e.kind.get();
            if us(k) != i + 1 {
                return err(Check::SectionTable, "section.kind (order)", at);
            }
            let off = us(e.offset.get());
            let len = us(e.length.get());
            if off != expected_off {
                return err(Check::SectionTable, "section.offset (canonical)", at + 4);
            }
            // Padding before this section must be zero.
            match bytes.get(prev_end..off) {
                Some(pad) if pad.iter().all(|b| *b == 0) => {}
                _ => return err(Check::Consistency, "section padding", prev_end),
            }
            let want = match k {
                kind::OCCUPANCY => n.div_ceil(8),
                kind::FREE_RANK => mul(n.div_ceil(64), 4, "free rank", at)?,
                kind::BLOCK_OFFSETS => {
                    mul(add(nblocks, 1, "block count", at)?, 4, "block offsets", at)?
                }
                kind::CELL_DELTAS => mul(nf, dw, "cell deltas", at)?,
                kind::ENTRIES => len, // checked against the block offsets
                kind::MTRS => mul(us(mtr_count), MTR_RECORD_LEN, "mtr table", at)?,
                kind::VERTICES => mul(us(vertex_count), 8, "vertices", at)?,
                kind::CUM_LENGTHS => mul(us(vertex_count), 4, "cumulative lengths", at)?,
                kind::OVERLAPS => mul(us(overlap_count), 4, "overlaps", at)?,
                kind::PARAMS => PARAMS_LEN,
                _ => len, // NAME: any length (kind is 1..=11 here)
            };
            if len != want {
                return err(Check::SectionLength, kind::name(k), at + 8);
            }
            let end = add(off, len, "section end", at)?;
            if end > bytes.len() {
                return err(Check::Truncated, kind::name(k), off);
            }
            *slot = (e.offset.get(), e.length.get());
            prev_end = end;
            expected_off = match align4(end) {
                Some(v) => v,
                None => return err(Check::Overflow, "section end", at),
            };
        }
        if expected_off != bytes.len() {
            return err(Check::FileLength, "file end (after last section)", prev_end);
        }
        match bytes.get(prev_end..) {
            Some(pad) if pad.iter().all(|b| *b == 0) => {}
            _ => return err(Check::Consistency, "final padding", prev_end),
        }
        let sec = |k: u32| -> &'a [u8] {
            let (o, l) = sections
                .get(us(k).wrapping_sub(1))
                .copied()
                .unwrap_or((0, 0));
            bytes.get(us(o)..us(o).saturating_add(us(l))).unwrap_or(&[])
        };
        let occupancy = sec(kind::OCCUPANCY);
        let ranks = <[U32]>::ref_from_bytes(sec(kind::FREE_RANK)).unwrap_or(&[]);
        let blocks = <[U32]>::ref_from_bytes(sec(kind::BLOCK_OFFSETS)).unwrap_or(&[]);
        let deltas = sec(kind::CELL_DELTAS);
        let entries = sec(kind::ENTRIES);
        let mtrs = <[MtrRecord]>::ref_from_bytes(sec(kind::MTRS)).unwrap_or(&[]);
        let vertices = <[[F32; 2]]>::ref_from_bytes(sec(kind::VERTICES)).unwrap_or(&[]);
        let cum = <[F32]>::ref_from_bytes(sec(kind::CUM_LENGTHS)).unwrap_or(&[]);
        let overlaps = <[U32]>::ref_from_bytes(sec(kind::OVERLAPS)).unwrap_or(&[]);
        let name = match core::str::from_utf8(sec(kind::NAME)) {
            Ok(s) => s,
            Err(_) => return err(Check::Utf8, "name", us(sections.get(9).map_or(0, |s| s.0))),
        };
        // Compile parameters (§5.11).
        let params = sec(kind::PARAMS);
        let params_at = us(sections.get(10).map_or(0, |s| s.0));
        let pf = |i: usize| -> f64 {
            let mut b = [0u8; 8];
            if let Some(src) = params.get(i..i.saturating_add(8)) {
                b.copy_from_slice(src);
            }
            f64::from_le_bytes(b)
        };
        let (lambda, params_cs) = (pf(0), pf(8));
        if !(lambda.is_finite() && lambda > 0.0) {
            return err(Check::Params, "params.lambda", params_at);
        }
        if !(params_cs.is_finite() && params_cs > 0.0) {
            return err(Check::Params, "params.cell_size", params_at + 8);
        }
        #[allow(clippy::cast_possible_truncation)]
        if (params_cs as f32).to_bits() != cell_size.to_bits() {
            return err(
                Check::Params,
                "params.cell_size (f32 rounding != header.cell_size)",
                params_at + 8,
            );
        }
        if fnv1a64(params) != h.params_hash.get() {
            return err(
                Check::Params,
                "header.params_hash != FNV-1a of the parameters",
                40,
            );
        }
        let f = MtrFile {
            bytes,
            lambda,
            params_cs,
            width,
            height,
            cells,
            cell_size,
            origin,
            flags,
            block_shift,
            source_hash: h.source_hash.get(),
            params_hash: h.params_hash.get(),
            mtr_count,
            entry_count,
            vertex_count,
            overlap_count,
            occupancy,
            ranks,
            free_count,
            blocks,
            deltas,
            entries,
            mtrs,
            vertices,
            cum,
            overlaps,
            name,
            sections,
        };
        f.validate_occupancy()?;
        f.validate_cells()?;
        f.validate_index_is_smallest()?;
        f.validate_mtrs()?;
        f.validate_shared_cells_listed()?;
        Ok(f)
    }

    fn sec_off(&self, k: u32) -> usize {
        us(self.sections.get(us(k).wrapping_sub(1)).map_or(0, |s| s.0))
    }

    // Arithmetic here is on offsets and counts that the section-length
    // checks have already bounded by `bytes.len()` (≤ isize::MAX), so it
    // cannot overflow; it is allowed here rather than spelled with
    // checked_* at every error-offset computation.
    #[allow(clippy::arithmetic_side_effects)]
    fn validate_occupancy(&self) -> R<()> {
        let n = us(self.cells);
        let rem = n % 8;
        if rem != 0 {
            let last = self.occupancy.last().copied().unwrap_or(0);
            if last >> rem != 0 {
                let at = self.sec_off(kind::OCCUPANCY) + self.occupancy.len().saturating_sub(1);
                return err(Check::Consistency, "occupancy padding bits", at);
            }
        }
        // Free ranks: ranks[w] = free cells before word w, recomputed.
        let ranks_at = self.sec_off(kind::FREE_RANK);
        let mut acc = 0u32;
        for (w, r) in self.ranks.iter().enumerate() {
            if r.get() != acc {
                return err(
                    Check::Consistency,
                    "free rank != free cells before the word",
                    ranks_at + w * 4,
                );
            }
            acc += self.free_word(w).count_ones();
        }
        if acc != self.free_count {
            return err(
                Check::Consistency,
                "header.free_count != free cells in the occupancy",
                88,
            );
        }
        Ok(())
    }

    /// Bit `j` set iff cell `64·w + j` exists and is free.
    #[inline]
    fn free_word(&self, w: usize) -> u64 {
        let start = w.saturating_mul(8);
        // A whole word in the section: one load (the byte loop below
        // becomes a `memcpy` call, on every lookup). Only the last word
        // may be short, and is padded as blocked.
        let bytes = match self
            .occupancy
            .get(start..)
            .and_then(|s| s.first_chunk::<8>())
        {
            Some(&b) => b,
            None => {
                let mut b = [0xFFu8; 8];
                if let Some(src) = self.occupancy.get(start..) {
                    for (d, s) in b.iter_mut().zip(src) {
                        *d = *s;
                    }
                }
                b
            }
        };
        let mut free = !u64::from_le_bytes(bytes);
        let first = (w as u64).saturating_mul(64);
        let n = u64::from(self.cells);
        if n < first.saturating_add(64) {
            let valid = n.saturating_sub(first);
            free &= if valid >= 64 {
                u64::MAX
            } else {
                (1u64 << valid).wrapping_sub(1)
            };
        }
        free
    }

    /// Rank of a free cell among the free cells (row-major); `None` for a
    /// blocked or out-of-range cell. O(1).
    #[inline]
    pub fn free_rank(&self, cell: u32) -> Option<u32> {
        if self.is_blocked(cell) {
            return None;
        }
        let w = us(cell >> 6);
        let base = self.ranks.get(w)?.get();
        let below = self.free_word(w) & ((1u64 << (cell & 63)).wrapping_sub(1));
        Some(base.saturating_add(below.count_ones()))
    }

    // Arithmetic here is on offsets and counts that the section-length
    // checks have already bounded by `bytes.len()` (≤ isize::MAX), so it
    // cannot overflow; it is allowed here rather than spelled with
    // checked_* at every error-offset computation.
    #[allow(clippy::arithmetic_side_effects)]
    fn validate_cells(&self) -> R<()> {
        let nf = us(self.free_count);
        let b = 1usize << self.block_shift;
        let blocks_at = self.sec_off(kind::BLOCK_OFFSETS);
        let deltas_at = self.sec_off(kind::CELL_DELTAS);
        let entries_at = self.sec_off(kind::ENTRIES);
        let dl = self.delta_len();
        if self.blocks.first().map(|v| v.get()) != Some(0) {
            return err(Check::Order, "block offsets[0] != 0", blocks_at);
        }
        if self.blocks.last().map(|v| us(v.get())) != Some(self.entries.len()) {
            return err(
                Check::SectionLength,
                "block offsets[last] != entries section length",
                blocks_at + self.blocks.len().saturating_sub(1) * 4,
            );
        }
        let mut k = 0usize; // free rank
        let mut total = 0u32;
        for (bi, pair) in self.blocks.windows(2).enumerate() {
            let (base, next) = match pair {
                [a, b] => (a.get(), b.get()),
                _ => return err(Check::Truncated, "block offsets", blocks_at),
            };
            if base > next {
                return err(
                    Check::Order,
                    "block offsets (monotone)",
                    blocks_at + (bi + 1) * 4,
                );
            }
            let end_k = k.saturating_add(b).min(nf);
            let mut prev_delta = 0u32;
            let mut first = true;
            while k < end_k {
                let d = self.delta(k);
                let d_at = deltas_at + k * dl;
                if first && d != 0 {
                    return err(
                        Check::Order,
                        "cell delta of a block's first free cell != 0",
                        d_at,
                    );
                }
                if d < prev_delta {
                    return err(Check::Order, "cell deltas (monotone)", d_at);
                }
                let start = match base.checked_add(d) {
                    Some(s) if s <= next => s,
                    _ => return err(Check::IndexRange, "cell delta beyond block end", d_at),
                };
                first = false;
                prev_delta = d;
                let end = if k + 1 == end_k {
                    next
                } else {
                    match base.checked_add(self.delta(k + 1)) {
                        Some(e) if e <= next => e.max(start),
                        _ => next, // reported when the next cell is checked
                    }
                };
                let mut rest = self.entries.get(us(start)..us(end)).unwrap_or(&[]);
                let mut at = entries_at + us(start);
                let mut prev: Option<u32> = None;
                while !rest.is_empty() {
                    let (e, used) = match decode_entry(rest, prev) {
                        Ok(x) => x,
                        Err(EntryFault::Truncated) => {
                            return err(Check::Truncated, "entry (crosses the cell end)", at);
                        }
                        Err(EntryFault::Id) => {
                            return err(Check::IndexRange, "entry.mtr (varint)", at);
                        }
                        Err(EntryFault::NonCanonical) => {
                            return err(
                                Check::Order,
                                "entry interval (non-canonical tag or s > t)",
                                at,
                            );
                        }
                    };
                    if e.mtr >= self.mtr_count {
                        return err(Check::IndexRange, "entry.mtr", at);
                    }
                    rest = rest.get(used..).unwrap_or(&[]);
                    at += used;
                    prev = Some(e.mtr);
                    total = match total.checked_add(1) {
                        Some(t) => t,
                        None => return err(Check::Overflow, "entry count", at),
                    };
                }
                k += 1;
            }
        }
        if k != nf {
            return err(
                Check::SectionLength,
                "block offsets (free cell coverage)",
                blocks_at,
            );
        }
        if total != self.entry_count {
            return err(
                Check::SectionLength,
                "header.entry_count != decoded entries",
                72,
            );
        }
        Ok(())
    }

    // Arithmetic here is on offsets and counts that the section-length
    // checks have already bounded by `bytes.len()` (≤ isize::MAX), so it
    // cannot overflow; it is allowed here rather than spelled with
    // checked_* at every error-offset computation.
    #[allow(clippy::arithmetic_side_effects)]
    fn validate_index_is_smallest(&self) -> R<()> {
        // §5.4: (B, dw) must be the writer's choice, the smallest index
        // among B = 2^3 .. 2^7 and u8 / u16 deltas (ties: smaller B, then
        // u8). The byte offset of each free cell's stream does not depend on
        // the index, so the largest in-block delta for every B comes from
        // one pass over the offsets.
        let nf = self.free_count;
        let mut max_delta = [0u32; 5];
        let mut first = [0u32; 5];
        for k in 0..nf {
            let (start, _) = self.rank_range(k);
            for (i, shift) in (3u32..=7).enumerate() {
                if let (Some(f), Some(m)) = (first.get_mut(i), max_delta.get_mut(i)) {
                    if k & ((1u32 << shift) - 1) == 0 {
                        *f = start;
                    }
                    *m = (*m).max(start.saturating_sub(*f));
                }
            }
        }
        let mut best: Option<(u64, u32, bool)> = None;
        for (i, shift) in (3u32..=7).enumerate() {
            let nblocks = u64::from(nf).div_ceil(1u64 << shift);
            for wide in [false, true] {
                let limit = if wide {
                    u32::from(u16::MAX)
                } else {
                    u32::from(u8::MAX)
                };
                if max_delta.get(i).copied().unwrap_or(u32::MAX) > limit {
                    continue;
                }
                let size = (nblocks + 1) * 4 + u64::from(nf) * if wide { 2 } else { 1 };
                if best.is_none_or(|(s, _, _)| size < s) {
                    best = Some((size, shift, wide));
                }
            }
        }
        let wide = self.flags & FLAG_WIDE_DELTAS != 0;
        match best {
            Some((_, shift, w)) if shift == self.block_shift && w == wide => Ok(()),
            Some((_, shift, _)) if shift != self.block_shift => err(
                Check::NonCanonical,
                "header.block_shift (not the smallest index)",
                84,
            ),
            _ => err(
                Check::NonCanonical,
                "header.flags WIDE_DELTAS (not the smallest index)",
                24,
            ),
        }
    }

    // Arithmetic on offsets bounded by the file length (see above).
    #[allow(clippy::arithmetic_side_effects)]
    fn validate_shared_cells_listed(&self) -> R<()> {
        // §5.9: two MTRs in one cell's stream are in each other's overlap
        // lists (symmetry is already checked, so a < b suffices).
        let entries_at = self.sec_off(kind::ENTRIES);
        for k in 0..self.free_count {
            let (start, end) = self.rank_range(k);
            let mut rest = self.entries.get(us(start)..us(end)).unwrap_or(&[]);
            let mut at = entries_at + us(start);
            let mut prev = None;
            while let Ok((a, used)) = decode_entry(rest, prev) {
                rest = rest.get(used..).unwrap_or(&[]);
                let list = self.overlap_list(self.mtr(a.mtr).unwrap_or(EMPTY_RECORD));
                let later = CellEntries {
                    rest,
                    prev: Some(a.mtr),
                };
                for b in later {
                    if list.binary_search_by(|x| x.get().cmp(&b.mtr)).is_err() {
                        return err(
                            Check::Consistency,
                            "overlaps (two MTRs share a cell but are not listed)",
                            at,
                        );
                    }
                }
                at += used;
                prev = Some(a.mtr);
            }
        }
        Ok(())
    }

    // Arithmetic here is on offsets and counts that the section-length
    // checks have already bounded by `bytes.len()` (≤ isize::MAX), so it
    // cannot overflow; it is allowed here rather than spelled with
    // checked_* at every error-offset computation.
    #[allow(clippy::arithmetic_side_effects)]
    fn validate_mtrs(&self) -> R<()> {
        let mtrs_at = self.sec_off(kind::MTRS);
        let vert_at = self.sec_off(kind::VERTICES);
        let cum_at = self.sec_off(kind::CUM_LENGTHS);
        let ov_at = self.sec_off(kind::OVERLAPS);
        let mut vnext = 0u32;
        let mut onext = 0u32;
        for (i, rec) in self.mtrs.iter().enumerate() {
            let at = mtrs_at + i * MTR_RECORD_LEN;
            let r = record(rec);
            if r.path_start != vnext {
                return err(Check::Order, "mtr.path_start (contiguous)", at + 8);
            }
            if r.path_count == 0 {
                return err(Check::HeaderValue, "mtr.path_count (>= 1)", at + 12);
            }
            vnext = match vnext.checked_add(r.path_count) {
                Some(v) if v <= self.vertex_count => v,
                _ => return err(Check::IndexRange, "mtr.path_count", at + 12),
            };
            if r.overlap_start != onext {
                return err(Check::Order, "mtr.overlap_start (contiguous)", at + 16);
            }
            onext = match onext.checked_add(r.overlap_count) {
                Some(v) if v <= self.overlap_count => v,
                _ => return err(Check::IndexRange, "mtr.overlap_count", at + 20),
            };
            if !(r.length.is_finite() && r.length >= 0.0) {
                return err(Check::Float, "mtr.length", at);
            }
            if is_negative_zero(r.length) {
                return err(Check::NonCanonical, "mtr.length (-0.0)", at);
            }
            // Path.
            let tol = f64::from(r.length) + 1.0;
            let mut prev: Option<([f32; 2], f32)> = None;
            for v in r.path_start..vnext {
                let p = self.vertex(v);
                let c = self.cum(v);
                if !(p[0].is_finite() && p[1].is_finite()) {
                    return err(Check::Float, "vertex", vert_at + us(v) * 8);
                }
                if !c.is_finite() {
                    return err(Check::Float, "cumulative length", cum_at + us(v) * 4);
                }
                if is_negative_zero(p[0]) || is_negative_zero(p[1]) {
                    return err(Check::NonCanonical, "vertex (-0.0)", vert_at + us(v) * 8);
                }
                if is_negative_zero(c) {
                    return err(
                        Check::NonCanonical,
                        "cumulative length (-0.0)",
                        cum_at + us(v) * 4,
                    );
                }
                match prev {
                    None => {
                        if c != 0.0 {
                            return err(
                                Check::PathLength,
                                "cumulative length[0] != 0",
                                cum_at + us(v) * 4,
                            );
                        }
                    }
                    Some((q, pc)) => {
                        if c < pc {
                            return err(
                                Check::Order,
                                "cumulative lengths (non-decreasing)",
                                cum_at + us(v) * 4,
                            );
                        }
                        let dx = f64::from(p[0]) - f64::from(q[0]);
                        let dy = f64::from(p[1]) - f64::from(q[1]);
                        let d2 = dx * dx + dy * dy;
                        let dc = f64::from(c) - f64::from(pc);
                        let mag = tol + f64::from(p[0].abs().max(p[1].abs()));
                        let t = mag * PATH_TOLERANCE;
                        let lo = dc - t;
                        let hi = dc + t;
                        if hi * hi < d2 || (lo > 0.0 && lo * lo > d2) {
                            return err(
                                Check::PathLength,
                                "cumulative length step vs vertex distance",
                                cum_at + us(v) * 4,
                            );
                        }
                    }
                }
                prev = Some((p, c));
            }
            if prev.map(|(_, c)| c) != Some(r.length) {
                return err(
                    Check::PathLength,
                    "mtr.length != last cumulative length",
                    at,
                );
            }
            // Overlaps.
            let me = u32::try_from(i).unwrap_or(u32::MAX);
            let mut prev_o: Option<u32> = None;
            for k in r.overlap_start..onext {
                let o = self.overlap(k);
                let oat = ov_at + us(k) * 4;
                if o >= self.mtr_count || o == me {
                    return err(Check::IndexRange, "overlap id", oat);
                }
                if prev_o.is_some_and(|p| o <= p) {
                    return err(Check::Order, "overlap ids (strictly increasing)", oat);
                }
                prev_o = Some(o);
            }
        }
        if vnext != self.vertex_count {
            return err(
                Check::SectionLength,
                "vertices not all used by mtrs",
                vert_at,
            );
        }
        if onext != self.overlap_count {
            return err(Check::SectionLength, "overlaps not all used by mtrs", ov_at);
        }
        // Symmetry: j in overlaps(i) <=> i in overlaps(j). Each list is
        // strictly increasing, so a binary search per item suffices.
        for i in 0..self.mtr_count {
            let r = self.mtr(i).unwrap_or(EMPTY_RECORD);
            for k in r.overlap_start..r.overlap_start.saturating_add(r.overlap_count) {
                let j = self.overlap(k);
                let rj = self.mtr(j).unwrap_or(EMPTY_RECORD);
                if self
                    .overlap_list(rj)
                    .binary_search_by(|x| x.get().cmp(&i))
                    .is_err()
                {
                    return err(
                        Check::Consistency,
                        "overlaps not symmetric",
                        ov_at + us(k) * 4,
                    );
                }
            }
        }
        Ok(())
    }

    fn overlap_list(&self, r: MtrRecordView) -> &'a [U32] {
        self.overlaps
            .get(us(r.overlap_start)..us(r.overlap_start).saturating_add(us(r.overlap_count)))
            .unwrap_or(&[])
    }

    // ---- accessors (infallible after validation) ----

    /// The whole file.
    pub fn bytes(&self) -> &'a [u8] {
        self.bytes
    }
    /// Grid columns. [Unit: cells]
    pub fn width(&self) -> u32 {
        self.width
    }
    /// Grid rows. [Unit: cells]
    pub fn height(&self) -> u32 {
        self.height
    }
    /// `width · height`. [Unit: cells]
    pub fn cell_count(&self) -> u32 {
        self.cells
    }
    /// Cell side. [Unit: world units]
    pub fn cell_size(&self) -> f32 {
        self.cell_size
    }
    /// World position of the outer corner of cell (0, 0). [Unit: world units]
    pub fn origin(&self) -> [f32; 2] {
        self.origin
    }
    /// Header flags.
    pub fn flags(&self) -> u32 {
        self.flags
    }
    /// log2 of cells per offset block.
    pub fn block_shift(&self) -> u32 {
        self.block_shift
    }
    /// Hash of the source map.
    pub fn source_hash(&self) -> u64 {
        self.source_hash
    }
    /// Hash of the compiler parameters.
    pub fn params_hash(&self) -> u64 {
        self.params_hash
    }
    /// The medial-axis pruning parameter λ the file was compiled with
    /// (§5.11). [Unit: world units]
    pub fn lambda(&self) -> f64 {
        self.lambda
    }
    /// The cell size the map was read with, exactly (the header holds its
    /// `f32` rounding). [Unit: world units]
    pub fn params_cell_size(&self) -> f64 {
        self.params_cs
    }
    /// Number of free cells.
    pub fn free_count(&self) -> u32 {
        self.free_count
    }
    /// Number of MTRs.
    pub fn mtr_count(&self) -> u32 {
        self.mtr_count
    }
    /// Number of interval entries over all cells.
    pub fn entry_count(&self) -> u32 {
        self.entry_count
    }
    /// Number of path vertices over all MTRs.
    pub fn vertex_count(&self) -> u32 {
        self.vertex_count
    }
    /// Number of overlap items over all MTRs.
    pub fn overlap_count(&self) -> u32 {
        self.overlap_count
    }
    /// The map name.
    pub fn name(&self) -> &'a str {
        self.name
    }
    /// `(offset, length)` of each section, indexed by `kind - 1`. [Unit: bytes]
    pub fn sections(&self) -> [(u32, u32); kind::COUNT as usize] {
        self.sections
    }
    fn delta_len(&self) -> usize {
        if self.flags & FLAG_WIDE_DELTAS != 0 {
            2
        } else {
            1
        }
    }

    /// `true` for a blocked cell; `true` also when `cell` is out of range.
    #[inline]
    pub fn is_blocked(&self, cell: u32) -> bool {
        match self.occupancy.get(us(cell >> 3)) {
            Some(b) if cell < self.cells => (b >> (cell & 7)) & 1 != 0,
            _ => true,
        }
    }

    #[inline]
    fn delta(&self, cell: usize) -> u32 {
        if self.flags & FLAG_WIDE_DELTAS != 0 {
            match self
                .deltas
                .get(cell.saturating_mul(2)..cell.saturating_mul(2).saturating_add(2))
            {
                Some(&[a, b]) => u32::from(u16::from_le_bytes([a, b])),
                _ => 0,
            }
        } else {
            self.deltas.get(cell).map_or(0, |d| u32::from(*d))
        }
    }

    /// Byte range `start..end` of a cell's entry stream in the entries
    /// section; `0..0` when out of range.
    #[inline]
    pub fn cell_range(&self, cell: u32) -> (u32, u32) {
        let Some(k) = self.free_rank(cell) else {
            return (0, 0);
        };
        self.rank_range(k)
    }

    /// Byte range of the entry stream of the free cell of rank `k`.
    #[inline]
    fn rank_range(&self, k: u32) -> (u32, u32) {
        let bi = us(k >> self.block_shift);
        let base = self.blocks.get(bi).map_or(0, |v| v.get());
        let start = base.saturating_add(self.delta(us(k)));
        let next = k.saturating_add(1);
        let end = if next == self.free_count
            || next & ((1u32 << self.block_shift).wrapping_sub(1)) == 0
        {
            self.blocks.get(bi.saturating_add(1)).map_or(0, |v| v.get())
        } else {
            base.saturating_add(self.delta(us(next)))
        };
        (start, end.max(start))
    }

    /// The entries of a cell, in increasing MTR id; empty when out of
    /// range (or blocked).
    #[inline]
    pub fn cell_entries(&self, cell: u32) -> CellEntries<'a> {
        let (a, b) = self.cell_range(cell);
        CellEntries {
            rest: self.entries.get(us(a)..us(b)).unwrap_or(&[]),
            prev: None,
        }
    }

    /// MTR record `i`, `None` when out of range.
    #[inline]
    pub fn mtr(&self, i: u32) -> Option<MtrRecordView> {
        self.mtrs.get(us(i)).map(record)
    }

    /// Vertex `i` (global index); NaN when out of range.
    #[inline]
    pub fn vertex(&self, i: u32) -> [f32; 2] {
        self.vertices
            .get(us(i))
            .map_or([f32::NAN; 2], |v| [v[0].get(), v[1].get()])
    }

    /// Cumulative length at vertex `i` (global index); NaN when out of range.
    #[inline]
    pub fn cum(&self, i: u32) -> f32 {
        self.cum.get(us(i)).map_or(f32::NAN, |v| v.get())
    }

    /// Overlap item `i` (global index); `u32::MAX` when out of range.
    #[inline]
    pub fn overlap(&self, i: u32) -> u32 {
        self.overlaps.get(us(i)).map_or(u32::MAX, |v| v.get())
    }

    /// The overlap ids of MTR `mtr` as raw little-endian words.
    pub fn overlaps_of(&self, mtr: u32) -> &'a [U32] {
        match self.mtr(mtr) {
            Some(r) => self.overlap_list(r),
            None => &[],
        }
    }

    /// The vertices of MTR `mtr`'s path.
    pub fn path_of(&self, mtr: u32) -> (&'a [[F32; 2]], &'a [F32]) {
        match self.mtr(mtr) {
            Some(r) => {
                let a = us(r.path_start);
                let b = a.saturating_add(us(r.path_count));
                (
                    self.vertices.get(a..b).unwrap_or(&[]),
                    self.cum.get(a..b).unwrap_or(&[]),
                )
            }
            None => (&[], &[]),
        }
    }
}

/// Smallest accepted cell size, 2⁻⁶⁴. [Unit: world units]
pub const MIN_CELL_SIZE: f64 = 1.0 / 18_446_744_073_709_551_616.0;
/// Largest accepted grid coordinate magnitude, 2⁶⁴. [Unit: world units]
pub const MAX_COORD: f64 = 18_446_744_073_709_551_616.0;
/// The grid's extent (max |coordinate| of its corners) may be at most this
/// many cell sizes: 2¹⁶.
pub const GEOMETRY_RESOLUTION: f64 = 65536.0;

/// The format's geometry rule (FORMAT.md, the header's *geometry rule*)
/// for a grid of `width × height` cells of side `cell_size` whose outer
/// corner is at `origin`, as the header stores them: the cell size at
/// least [`MIN_CELL_SIZE`] and the grid's extent — the largest coordinate
/// magnitude of its corners, in `f64` — at most [`MAX_COORD`] and at most
/// [`GEOMETRY_RESOLUTION`] cell sizes, so cells stay far above `f32`
/// resolution at the grid's coordinates. The reader applies it to every
/// header; a compiler can apply it to a grid before building anything.
pub fn geometry_fits(width: u32, height: u32, cell_size: f32, origin: [f32; 2]) -> bool {
    let cs = f64::from(cell_size);
    let reach = grid_reach(width, height, cell_size, origin);
    cs >= MIN_CELL_SIZE && reach <= MAX_COORD && cs * GEOMETRY_RESOLUTION >= reach
}

/// The largest coordinate magnitude of the grid's corners (see
/// [`geometry_fits`]). [Unit: world units]
pub fn grid_reach(width: u32, height: u32, cell_size: f32, origin: [f32; 2]) -> f64 {
    let cs = f64::from(cell_size);
    let ex = f64::from(origin[0]) + f64::from(width) * cs;
    let ey = f64::from(origin[1]) + f64::from(height) * cs;
    f64::from(origin[0].abs())
        .max(f64::from(origin[1].abs()))
        .max(ex.abs())
        .max(ey.abs())
}

/// Tolerance of the cumulative-length check, relative to
/// `1 + |π| + max(|x|, |y|)` of the vertex: `2^-14`.
pub const PATH_TOLERANCE: f64 = 1.0 / 16384.0;

const EMPTY_RECORD: MtrRecordView = MtrRecordView {
    length: 0.0,
    edge: 0,
    path_start: 0,
    path_count: 0,
    overlap_start: 0,
    overlap_count: 0,
};

fn record(r: &MtrRecord) -> MtrRecordView {
    MtrRecordView {
        length: r.length.get(),
        edge: r.edge.get(),
        path_start: r.path_start.get(),
        path_count: r.path_count.get(),
        overlap_start: r.overlap_start.get(),
        overlap_count: r.overlap_count.get(),
    }
}

#[cfg(all(test, feature = "write"))]
mod tests {
    //! The lazy walk against the full decoder on canonical streams.
    use super::*;
    use crate::write::encode_entry;
    use alloc::vec::Vec;

    #[test]
    fn the_lazy_walk_gives_what_the_decoder_gives() {
        // Knuth's MMIX linear congruential generator, high bits, so the
        // test needs no crate.
        let mut state = 0x5eed_e7d5u64;
        let mut next = || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            state >> 16
        };
        let (mut escapes, mut tags) = (0, [0u32; 4]);
        for case in 0..20_000 {
            // Increasing ids, gaps from 0 to past the one-byte delta (and
            // now and then far past it), ends of every tag.
            let mut bytes = Vec::new();
            let (mut prev, mut want) = (None, Vec::new());
            let mut id = (next() % 100) as u32;
            for _ in 0..next() % 12 {
                let (a, b) = ((next() % 65536) as u16, (next() % 65536) as u16);
                let (s, t) = match next() % 5 {
                    0 => (0, u16::MAX),
                    1 => (0, a.min(u16::MAX - 1)),
                    2 => (a.max(1), u16::MAX),
                    _ => (
                        a.min(b).max(1),
                        a.max(b).min(u16::MAX - 1).max(a.min(b).max(1)),
                    ),
                };
                let base = prev.map_or(0, |p: u32| p + 1);
                escapes += usize::from(id - base >= u32::from(DELTA_ESCAPE));
                encode_entry(&mut bytes, prev, id, s, t);
                want.push(RawEntry { mtr: id, s, t });
                prev = Some(id);
                let gap = match next() % 6 {
                    0 => 63 + next() % 200,
                    1 => next() % 1_000_000,
                    _ => next() % 64,
                };
                id = id.saturating_add(1 + gap as u32);
                if id == u32::MAX {
                    break;
                }
            }
            let full: Vec<RawEntry> = CellEntries {
                rest: &bytes,
                prev: None,
            }
            .collect();
            assert_eq!(full, want, "case {case}: the decoder");
            let mut lazy = CellEntries {
                rest: &bytes,
                prev: None,
            };
            let mut got = Vec::new();
            while let Some((mtr, ends)) = lazy.next_lazy() {
                let (s, t) = ends.get();
                got.push(RawEntry { mtr, s, t });
                tags[usize::from(ends.tag)] += 1;
            }
            assert_eq!(got, want, "case {case}: the lazy walk");
        }
        assert!(
            escapes > 5_000 && tags.iter().all(|&n| n > 5_000),
            "{escapes} {tags:?}"
        );
    }
}
