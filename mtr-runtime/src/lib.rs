//! The MTR runtime: `no_std`, no heap, never panics.
//!
//! * [`MtrMap`] (module [`map`]): a `.mtr` file borrowed from its bytes and
//!   validated once by [`MtrMap::from_bytes`]; then O(1) lookups: world point
//!   → cell → its MTR entries `(mtr, s, t)`, cell → free/blocked, MTR → its
//!   supporting path (point at parameter, nearest parameter, vertices,
//!   overlapping MTRs).
//! * [`MtrMap::line_of_sight`] (module [`los`]): the grid visibility rule,
//!   exact in fixed-point integers.
#![no_std]

pub mod chain;
pub mod los;
pub mod lp;
pub mod map;

pub use map::{Entries, Entry, MtrMap};
pub use mtr_format::{Check, LoadError};
