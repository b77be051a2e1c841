//! The simulator: a flock of targets, the cameras that follow it, and the
//! paper's experiments (Vo & Lien 2010, section 9).
//!
//! Data flow: a `.mtr` file is loaded by `mtr_runtime` and wrapped as an
//! [`env::Env`]; [`flock::Flock`] moves the targets; each step a
//! [`camera::Camera`] is told only what it sees (judged by
//! `mtr_runtime::sees`) and returns its next pose; [`run`] records the
//! metrics ([`loss`]: when and for how long the camera was blind, and how
//! jerky it moved); [`experiment`] runs many seeds in parallel (rayon) and writes
//! tables and plots; [`replay`] draws one run.
pub mod camera;
pub mod env;
pub mod experiment;
pub mod flock;
pub mod geom;
pub mod loss;
pub mod mtr;
pub mod nav;
pub mod replay;
pub mod report;
pub mod rng;
pub mod run;
pub mod stats;
pub mod view_region;
