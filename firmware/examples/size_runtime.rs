//! Size probe (not run): every runtime entry point called once on opaque
//! inputs, nothing printed. `.ci/firmware.sh` compares its `.text` +
//! `.rodata` with `size_baseline` to report the runtime's code size.
#![no_std]
#![no_main]

use core::hint::black_box;
use cortex_m_rt::entry;
use mtr_runtime::MtrMap;
use panic_halt as _;

static MAP: &[u8] = include_bytes!("../../fuzz/seeds/from_bytes/sample.mtr");

#[entry]
fn main() -> ! {
    let bytes: &[u8] = black_box(MAP);
    let mut acc = 0u32;
    if let Ok(m) = MtrMap::from_bytes(bytes) {
        let p: [f32; 2] = black_box([1.5, 2.5]);
        let q: [f32; 2] = black_box([4.5, 0.5]);
        let id = black_box(1u32);
        if let Some(c) = m.cell_at(p) {
            acc += u32::from(m.is_free(c));
            for e in m.entries(c) {
                acc = acc
                    .wrapping_add(e.mtr)
                    .wrapping_add(e.s.to_bits() ^ e.t.to_bits());
            }
            acc ^= m.cell_center(c)[0].to_bits();
        }
        acc ^= m.path_point(id, black_box(0.3))[1].to_bits();
        acc ^= m.path_param(id, q).to_bits();
        acc ^= m.path_length(id).to_bits();
        acc ^= m.path_vertices(id).count() as u32 ^ m.overlapping(id).count() as u32;
        acc ^= u32::from(m.line_of_sight(p, q)) ^ m.mtr_count() ^ m.width() ^ m.height();
    }
    black_box(acc);
    loop {
        cortex_m::asm::wfi();
    }
}
