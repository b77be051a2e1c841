//! [`LoadError`]: which validation check failed, on which field, at which
//! byte offset. `Copy`, no allocation, `core::error::Error`.

use core::fmt;

/// The kind of check that failed while validating a `.mtr` file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Check {
    /// The input is shorter than a structure it must hold.
    Truncated,
    /// The first 8 bytes are not the `.mtr` magic.
    Magic,
    /// The format version is not one this reader knows.
    Version,
    /// Format version 1: a file from before the compile parameters were
    /// stored. Readers refuse it; recompiling the map gives version 2.
    OldVersion,
    /// The endianness check field is wrong (a big-endian writer?).
    Endianness,
    /// The stored file length differs from the input length.
    FileLength,
    /// The CRC-32 of the payload does not match.
    Checksum,
    /// An unknown flag bit is set, or a reserved field is non-zero.
    Flags,
    /// The section table is malformed (count, kind order, offsets, lengths).
    SectionTable,
    /// A section's length does not match the size its counts imply.
    SectionLength,
    /// Arithmetic on sizes overflowed.
    Overflow,
    /// A header value is out of its allowed range.
    HeaderValue,
    /// An index points outside the table it refers to.
    IndexRange,
    /// A sequence that must be ordered (offsets, ids, s ≤ t) is not.
    Order,
    /// A float is NaN, infinite or negative where it must not be.
    Float,
    /// Cumulative path lengths disagree with the vertices or the MTR length.
    PathLength,
    /// Redundant data disagrees (free ranks vs occupancy, overlap symmetry),
    /// or padding bits/bytes are non-zero.
    Consistency,
    /// The name is not UTF-8.
    Utf8,
    /// A valid value that is not the one canonical encoding (FORMAT.md §1):
    /// a negative zero, an offset index other than the smallest.
    NonCanonical,
    /// A compile parameter is out of range, or the parameter hash does not
    /// match the parameters.
    Params,
}

impl Check {
    /// A short description.
    pub const fn describe(self) -> &'static str {
        match self {
            Check::Truncated => "input truncated",
            Check::Magic => "not a .mtr file (bad magic)",
            Check::Version => "unsupported format version",
            Check::OldVersion => {
                "format version 1 (written before compile parameters were stored; recompile the map with this mtrc)"
            }
            Check::Endianness => "wrong endianness marker",
            Check::FileLength => "file length field differs from input length",
            Check::Checksum => "checksum mismatch",
            Check::Flags => "unknown flag or non-zero reserved field",
            Check::SectionTable => "malformed section table",
            Check::SectionLength => "section length inconsistent with counts",
            Check::Overflow => "size arithmetic overflow",
            Check::HeaderValue => "header value out of range",
            Check::IndexRange => "index out of range",
            Check::Order => "order violated",
            Check::Float => "invalid float",
            Check::PathLength => "path lengths inconsistent",
            Check::Consistency => "inconsistent data",
            Check::Utf8 => "invalid UTF-8",
            Check::NonCanonical => "not the canonical encoding",
            Check::Params => "invalid compile parameters",
        }
    }
}

/// Why a `.mtr` file was rejected: the failed [`Check`], the field it
/// concerns and the byte offset in the file where the bad value lies (the
/// start of the structure when no finer offset applies).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct LoadError {
    /// Which check failed.
    pub check: Check,
    /// The field or section concerned, e.g. `"header.version"`.
    pub field: &'static str,
    /// Byte offset in the file. [Unit: bytes]
    pub offset: u32,
}

impl LoadError {
    /// Makes an error.
    #[inline]
    pub const fn new(check: Check, field: &'static str, offset: u32) -> Self {
        LoadError {
            check,
            field,
            offset,
        }
    }
}

impl fmt::Display for LoadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} in {} at byte {}",
            self.check.describe(),
            self.field,
            self.offset
        )
    }
}

impl core::error::Error for LoadError {}
