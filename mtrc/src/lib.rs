//! `mtrc`: the offline MTR compiler, as a library.
//!
//! Data flows one way: [`read`] a map file into a [`map::Map`] → [`compile`]
//! (distance transform → approximate medial axis → per-edge MTRs → pruning)
//! into a [`model::Compiled`] → [`mtrfile`] writes `.mtr` bytes. [`render`]
//! draws any stage.
pub mod distance;
pub mod map;
pub mod medial_axis;
pub mod model;
pub mod visibility;
pub mod expand;
pub mod prune;
pub mod compile;
