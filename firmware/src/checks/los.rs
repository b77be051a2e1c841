//! Line of sight between point pairs against the host's answers.
use super::Failure;
use crate::expected as x;
use mtr_runtime::MtrMap;

pub fn run(map: &MtrMap<'_>) -> Result<u32, Failure> {
    for (i, q) in x::LOS.iter().enumerate() {
        if map.line_of_sight(q.a, q.b) != q.visible {
            return Err(Failure {
                item: i,
                what: "line_of_sight",
            });
        }
    }
    Ok(x::LOS.len() as u32)
}
