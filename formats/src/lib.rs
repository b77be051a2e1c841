//! The `.mtr` file format: the contract between the offline compiler `mtrc`
//! and every runtime that embeds `mtr-runtime`.
//!
//! The byte layout is specified in `FORMAT.md` beside this crate; this crate
//! is its executable form:
//!
//! * [`layout`]: constants, the header and section-table structs (zerocopy,
//!   alignment 1, fixed little-endian), quantization of interval ends;
//! * [`read`]: [`read::MtrFile`], a borrowed view made by **one validating
//!   pass** ([`read::MtrFile::parse`]); after it every accessor is
//!   infallible and allocation-free;
//! * [`LoadError`]: the small `Copy` error naming the failed check, the field
//!   and the byte offset;
//! * [`crc32`]: the payload checksum (CRC-32/ISO-HDLC);
//! * `write` (feature `write`, needs `alloc`): the deterministic writer used
//!   by `mtrc`.
//!
//! `#![no_std]`, no allocation on the read side, and no panics for any input
//! bytes (indexing and unchecked arithmetic are denied by lint).
#![no_std]
#![deny(
    missing_docs,
    clippy::indexing_slicing,
    clippy::arithmetic_side_effects,
    clippy::unwrap_used
)]
#![cfg_attr(
    test,
    allow(
        clippy::indexing_slicing,
        clippy::arithmetic_side_effects,
        clippy::unwrap_used
    )
)]

#[cfg(feature = "write")]
extern crate alloc;

pub mod crc32;
mod error;
pub mod layout;
pub mod read;
#[cfg(feature = "write")]
pub mod write;

pub use error::{Check, LoadError};
pub use layout::{dequantize, quantize};
pub use read::{CellEntries, Entry, MtrFile, MtrRecordView};
