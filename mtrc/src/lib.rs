//! `mtrc`: the offline MTR compiler, as a library.
//!
//! Data flows one way: [`read`] a map file into a [`map::Map`] → [`compile`]
//! (distance transform → approximate medial axis → per-edge MTRs → pruning)
//! into a [`model::Compiled`] → [`mtrfile`] writes `.mtr` bytes.
//! [`quality`] judges whether the result is fit to ship, [`inspect`] reports
//! what a `.mtr` file holds (text and streamed JSON), and `render` (feature
//! `render`) draws any stage.
//!
//! Features: with `default-features = false` this is the compiler alone
//! (no command line, no simulator, no renderer), for build scripts and
//! asset tools; `render` adds the renderer; `cli` (default) is the `mtrc`
//! binary.
pub mod bench;
pub mod compile;
pub mod distance;
pub mod error;
pub mod expand;
pub mod fsutil;
pub mod inspect;
pub mod map;
pub mod medial_axis;
pub mod model;
pub mod mtrfile;
pub mod pipeline;
pub mod prune;
pub mod quality;
pub mod raster;
pub mod read;
#[cfg(feature = "render")]
pub mod render;
pub mod visibility;
