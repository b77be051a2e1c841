//! `mtrc`: the offline MTR compiler, as a library.
//!
//! Data flows one way: [`read`] a map file into a [`map::Map`] → [`compile`]
//! (distance transform → approximate medial axis → per-edge MTRs → pruning)
//! into a [`model::Compiled`] → [`mtrfile`] writes `.mtr` bytes. [`render`]
//! draws any stage.
pub mod bench;
pub mod compile;
pub mod distance;
pub mod error;
pub mod expand;
pub mod fsutil;
pub mod map;
pub mod medial_axis;
pub mod model;
pub mod mtrfile;
pub mod pipeline;
pub mod prune;
pub mod raster;
pub mod read;
pub mod render;
pub mod visibility;
