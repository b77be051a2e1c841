//! The MTR runtime.
#![no_std]

pub mod chain;
pub mod lp;
