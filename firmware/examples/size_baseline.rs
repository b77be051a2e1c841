//! Size baseline for `size_runtime`: the same harness without the runtime.
#![no_std]
#![no_main]

use core::hint::black_box;
use cortex_m_rt::entry;
use panic_halt as _;

static MAP: &[u8] = include_bytes!("../../fuzz/seeds/from_bytes/sample.mtr");

#[entry]
fn main() -> ! {
    let bytes: &[u8] = black_box(MAP);
    black_box(bytes.len());
    loop {
        cortex_m::asm::wfi();
    }
}
