//! The golden planner scenario (`mtr_runtime::scenario`): the
//! camera poses of 300 frames, digested, must equal the host's digest.
use super::Failure;
use super::planner_expected::{DIGEST, FRAMES};
use mtr_runtime::{MtrMap, scenario};

pub fn run(map: &MtrMap<'_>) -> Result<u32, Failure> {
    if scenario::digest(*map, FRAMES) == DIGEST {
        Ok(FRAMES)
    } else {
        Err(Failure {
            item: 0,
            what: "planner pose digest differs from the host's",
        })
    }
}
