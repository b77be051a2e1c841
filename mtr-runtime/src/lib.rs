//! The MTR runtime.
#![no_std]
