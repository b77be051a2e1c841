//! The `.mtr` file format (see `FORMAT.md` beside this crate).
#![no_std]
#[cfg(feature = "write")]
extern crate alloc;
