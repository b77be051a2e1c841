//! Layout constants and on-disk structs of the `.mtr` format, version 2.
//!
//! Every multi-byte field is little-endian and every struct has alignment 1
//! (zerocopy's `little_endian` types), so a file can be read in place from
//! any address (flash, `include_bytes!`, a `Vec<u8>`). The writer still
//! starts every section at a multiple of 4 bytes from the file start.
//! See `FORMAT.md` for the normative description.

use zerocopy::little_endian::{F32, U32, U64};
use zerocopy::{FromBytes, Immutable, IntoBytes, KnownLayout, Unaligned};

/// The 8-byte file signature: `"MTRFILE"` followed by `0x1A` (stops `type`
/// on DOS-style consoles, catches text-mode transfers like PNG's signature).
pub const MAGIC: [u8; 8] = *b"MTRFILE\x1a";
/// Format version this crate reads and writes.
pub const VERSION: u32 = 2;
/// Endianness check: written little-endian, so the bytes are `04 03 02 01`.
/// A reader that sees `01 02 03 04` has a big-endian writer's file.
pub const ENDIAN_CHECK: u32 = 0x0102_0304;
/// Byte offset of the first byte covered by [`Header::checksum`]: the CRC
/// covers `bytes[CHECKSUM_START..file_len]` (everything after the field).
pub const CHECKSUM_START: usize = 20;
/// Size of [`Header`]. [Unit: bytes]
pub const HEADER_LEN: usize = 96;
/// Size of one [`SectionEntry`]. [Unit: bytes]
pub const SECTION_ENTRY_LEN: usize = 12;
/// Section start alignment. [Unit: bytes]
pub const SECTION_ALIGN: usize = 4;
/// Scale of a quantized interval end: `s = q / QUANT`.
pub const QUANT: u32 = 65535;
/// Largest grid side accepted. [Unit: cells] (keeps line-of-sight fixed-point
/// arithmetic inside `i64`, see the runtime).
pub const MAX_SIDE: u32 = 1 << 16;

/// Header flag: per-cell deltas are `u16` instead of `u8`.
pub const FLAG_WIDE_DELTAS: u32 = 1 << 0;
/// All flags defined in version 1; any other bit set is an error.
pub const KNOWN_FLAGS: u32 = FLAG_WIDE_DELTAS;

/// Section kinds, in the order they must appear in the section table and in
/// the file.
pub mod kind {
    /// Occupancy bitmap, 1 bit per cell, 1 = blocked.
    pub const OCCUPANCY: u32 = 1;
    /// Free-cell rank per 64-cell word of the occupancy, `u32` each.
    pub const FREE_RANK: u32 = 2;
    /// Per-block entry byte offsets (blocks of free cells), `u32` each.
    pub const BLOCK_OFFSETS: u32 = 3;
    /// Per-free-cell offset deltas inside the block, `u8` or `u16`.
    pub const CELL_DELTAS: u32 = 4;
    /// Interval entry streams.
    pub const ENTRIES: u32 = 5;
    /// MTR table, [`super::MtrRecord`] each.
    pub const MTRS: u32 = 6;
    /// Supporting-path vertices, `(x, y)` as two `f32`.
    pub const VERTICES: u32 = 7;
    /// Cumulative arc length at each vertex, `f32`.
    pub const CUM_LENGTHS: u32 = 8;
    /// Overlap lists, `u32` MTR ids.
    pub const OVERLAPS: u32 = 9;
    /// The map name, UTF-8.
    pub const NAME: u32 = 10;
    /// The compile parameters (fixed length [`super::PARAMS_LEN`]).
    pub const PARAMS: u32 = 11;
    /// Number of section kinds; every file has each exactly once.
    pub const COUNT: u32 = 11;
    /// A short name for messages.
    pub const fn name(kind: u32) -> &'static str {
        match kind {
            OCCUPANCY => "occupancy",
            FREE_RANK => "free rank",
            BLOCK_OFFSETS => "block offsets",
            CELL_DELTAS => "cell deltas",
            ENTRIES => "entries",
            MTRS => "mtr table",
            VERTICES => "vertices",
            CUM_LENGTHS => "cumulative lengths",
            OVERLAPS => "overlaps",
            NAME => "name",
            PARAMS => "compile parameters",
            _ => "unknown",
        }
    }
}

/// The fixed file header at offset 0, [`HEADER_LEN`] bytes.
#[derive(FromBytes, IntoBytes, KnownLayout, Immutable, Unaligned, Clone, Copy, Debug)]
#[repr(C)]
pub struct Header {
    /// [`MAGIC`]. Offset 0.
    pub magic: [u8; 8],
    /// [`VERSION`]. Offset 8.
    pub version: U32,
    /// [`ENDIAN_CHECK`]. Offset 12.
    pub endian: U32,
    /// CRC-32/ISO-HDLC of `bytes[20..file_len]`. Offset 16.
    pub checksum: U32,
    /// Total file length. [Unit: bytes] Offset 20.
    pub file_len: U32,
    /// Bit set of `FLAG_*`. Offset 24.
    pub flags: U32,
    /// Number of section-table entries, = [`kind::COUNT`]. Offset 28.
    pub section_count: U32,
    /// 64-bit hash of the source map (FNV-1a of its bytes and reader
    /// options, `Compiled.source_hash`). Offset 32.
    pub source_hash: U64,
    /// 64-bit FNV-1a hash of the compiler parameters. Offset 40.
    pub params_hash: U64,
    /// Grid columns `W`, 1..=[`MAX_SIDE`]. [Unit: cells] Offset 48.
    pub width: U32,
    /// Grid rows `H`, 1..=[`MAX_SIDE`]. [Unit: cells] Offset 52.
    pub height: U32,
    /// Side of a square cell, finite, > 0. [Unit: world units] Offset 56.
    pub cell_size: F32,
    /// World x of the outer corner of cell (0, 0). [Unit: world units] Offset 60.
    pub origin_x: F32,
    /// World y of the outer corner of cell (0, 0). [Unit: world units] Offset 64.
    pub origin_y: F32,
    /// Number of MTRs `M`. Offset 68.
    pub mtr_count: U32,
    /// Number of interval entries `E` over all cells. Offset 72.
    pub entry_count: U32,
    /// Number of path vertices `V` over all MTRs. Offset 76.
    pub vertex_count: U32,
    /// Number of overlap-list items `O` over all MTRs. Offset 80.
    pub overlap_count: U32,
    /// log2 of free cells per offset block `B`, 0..=8. Offset 84.
    pub block_shift: U32,
    /// Number of free cells `F`. Offset 88.
    pub free_count: U32,
    /// Zero. Offset 92.
    pub reserved: U32,
}

/// One section-table entry, [`SECTION_ENTRY_LEN`] bytes.
#[derive(FromBytes, IntoBytes, KnownLayout, Immutable, Unaligned, Clone, Copy, Debug)]
#[repr(C)]
pub struct SectionEntry {
    /// One of [`kind`].
    pub kind: U32,
    /// Offset from the file start, a multiple of [`SECTION_ALIGN`]. [Unit: bytes]
    pub offset: U32,
    /// Length. [Unit: bytes]
    pub length: U32,
}

/// One MTR-table record, 24 bytes.
#[derive(FromBytes, IntoBytes, KnownLayout, Immutable, Unaligned, Clone, Copy, Debug)]
#[repr(C)]
pub struct MtrRecord {
    /// |π|, equal to the last cumulative length of its path. [Unit: world units]
    pub length: F32,
    /// Medial-axis edge the MTR was built on (informational).
    pub edge: U32,
    /// First vertex in [`kind::VERTICES`] / [`kind::CUM_LENGTHS`].
    pub path_start: U32,
    /// Number of path vertices, ≥ 1.
    pub path_count: U32,
    /// First item in [`kind::OVERLAPS`].
    pub overlap_start: U32,
    /// Number of MTRs sharing a cell with this one.
    pub overlap_count: U32,
}

/// Length of the compile-parameters section: `f64 lambda`, `f64
/// cell_size`. [Unit: bytes]
pub const PARAMS_LEN: usize = 16;

/// The 64-bit FNV-1a hash (offset basis `0xcbf29ce484222325`, prime
/// `0x100000001b3`) of `bytes`. The header's `params_hash` is this hash of
/// the compile-parameters section.
pub const fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut i = 0;
    while i < bytes.len() {
        #[allow(clippy::indexing_slicing)]
        let b = bytes[i];
        h = (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3);
        #[allow(clippy::arithmetic_side_effects)]
        {
            i += 1;
        }
    }
    h
}

/// `true` for the IEEE-754 negative zero, which canonical files never hold
/// (FORMAT.md §1): a writer stores `+0.0` instead.
pub const fn is_negative_zero(x: f32) -> bool {
    x.to_bits() == 0x8000_0000
}

/// Entry tag (bits 7..6 of an entry's first byte): the interval is `[0, 1]`;
/// no `s`, `t` bytes follow.
pub const TAG_FULL: u8 = 0;
/// Entry tag: the interval is `[0, t]`, `t < 1`; `t` follows.
pub const TAG_TO_T: u8 = 1;
/// Entry tag: the interval is `[s, 1]`, `s > 0`; `s` follows.
pub const TAG_FROM_S: u8 = 2;
/// Entry tag: the interval is `[s, t]`, `0 < s ≤ t < 1`; `s`, `t` follow.
pub const TAG_BOTH: u8 = 3;
/// Id-delta value in the first byte meaning "a LEB128 varint follows".
pub const DELTA_ESCAPE: u8 = 63;

/// One decoded entry of a cell's entry stream (see FORMAT.md §5.4).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct RawEntry {
    /// MTR id.
    pub mtr: u32,
    /// Quantized start.
    pub s: u16,
    /// Quantized end.
    pub t: u16,
}

/// Why an entry stream cannot be decoded.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EntryFault {
    /// The stream ends inside an entry.
    Truncated,
    /// The id varint is overlong, too big, or the id overflows `u32`.
    Id,
    /// A value is stored that its tag's canonical form excludes (e.g. a
    /// `[s, t]` tag with `s = 0`), or `s > t`.
    NonCanonical,
}

/// Decodes the entry at the start of `bytes`; `prev` is the previous
/// entry's MTR id in the same cell (`None` for the first). Returns the
/// entry and its length in bytes.
#[inline]
pub fn decode_entry(bytes: &[u8], prev: Option<u32>) -> Result<(RawEntry, usize), EntryFault> {
    let (&b0, rest) = bytes.split_first().ok_or(EntryFault::Truncated)?;
    let tag = b0 >> 6;
    let mut used = 1usize;
    let mut delta = u32::from(b0 & 0x3F);
    let mut rest = rest;
    if b0 & 0x3F == DELTA_ESCAPE {
        // LEB128, at most 5 bytes, minimal (no trailing zero group).
        let mut v: u64 = 0;
        let mut shift = 0u32;
        loop {
            let (&b, r) = rest.split_first().ok_or(EntryFault::Truncated)?;
            rest = r;
            used = used.saturating_add(1);
            v |= u64::from(b & 0x7F) << shift;
            if b & 0x80 == 0 {
                if b == 0 && shift > 0 {
                    return Err(EntryFault::Id);
                }
                break;
            }
            shift = shift.saturating_add(7);
            if shift >= 35 {
                return Err(EntryFault::Id);
            }
        }
        delta = u32::try_from(
            v.checked_add(u64::from(DELTA_ESCAPE))
                .ok_or(EntryFault::Id)?,
        )
        .map_err(|_| EntryFault::Id)?;
    }
    let base = match prev {
        None => 0u32,
        Some(p) => p.checked_add(1).ok_or(EntryFault::Id)?,
    };
    let mtr = base.checked_add(delta).ok_or(EntryFault::Id)?;
    let mut take = || -> Result<u16, EntryFault> {
        match rest {
            [a, b, r @ ..] => {
                rest = r;
                used = used.saturating_add(2);
                Ok(u16::from_le_bytes([*a, *b]))
            }
            _ => Err(EntryFault::Truncated),
        }
    };
    let (s, t) = match tag {
        TAG_FULL => (0, u16::MAX),
        TAG_TO_T => {
            let t = take()?;
            if t == u16::MAX {
                return Err(EntryFault::NonCanonical);
            }
            (0, t)
        }
        TAG_FROM_S => {
            let s = take()?;
            if s == 0 {
                return Err(EntryFault::NonCanonical);
            }
            (s, u16::MAX)
        }
        _ => {
            let s = take()?;
            let t = take()?;
            if s == 0 || t == u16::MAX || s > t {
                return Err(EntryFault::NonCanonical);
            }
            (s, t)
        }
    };
    Ok((RawEntry { mtr, s, t }, used))
}
/// Size of [`MtrRecord`]. [Unit: bytes]
pub const MTR_RECORD_LEN: usize = 24;

/// Quantizes an interval end `x ∈ [0, 1]` (fraction of |π|) to `u16`:
/// `round(x · 65535)`, clamped; NaN maps to 0. Round-to-nearest is monotone,
/// so `s ≤ t` stays `s ≤ t`. Error ≤ 1/131070 of |π|.
#[inline]
pub fn quantize(x: f64) -> u16 {
    let v = x * f64::from(QUANT);
    if v.is_nan() || v <= 0.0 {
        0
    } else if v >= f64::from(QUANT) {
        u16::MAX
    } else {
        // 0 < v < 65535, and `v + 0.5` rounds half up; the cast cannot
        // truncate outside u16.
        #[allow(clippy::arithmetic_side_effects)]
        let r = v + 0.5;
        r as u16
    }
}

/// The fraction of |π| a quantized end stands for: `q / 65535`.
#[inline]
pub fn dequantize(q: u16) -> f32 {
    f32::from(q) / 65535.0
}

const _: () = assert!(core::mem::size_of::<Header>() == HEADER_LEN);
const _: () = assert!(core::mem::size_of::<SectionEntry>() == SECTION_ENTRY_LEN);
const _: () = assert!(core::mem::size_of::<MtrRecord>() == MTR_RECORD_LEN);

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn quantize_round_trip_error() {
        for i in 0..=10_000 {
            let x = i as f64 / 10_000.0;
            let q = quantize(x);
            assert!(
                (f64::from(dequantize(q)) - x).abs() <= 0.5 / 65535.0 + 1e-7,
                "{x}"
            );
        }
        assert_eq!(quantize(f64::NAN), 0);
        assert_eq!(quantize(-1.0), 0);
        assert_eq!(quantize(2.0), 65535);
        assert_eq!(quantize(1.0), 65535);
        assert_eq!(quantize(0.0), 0);
    }
    #[test]
    fn quantize_monotone() {
        let mut prev = 0;
        for i in 0..=100_000 {
            let q = quantize(i as f64 / 100_000.0);
            assert!(q >= prev);
            prev = q;
        }
    }
}
