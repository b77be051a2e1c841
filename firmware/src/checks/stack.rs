//! Stack use of the planner, by stack painting: fill `PAINT` bytes below
//! the current stack pointer with a pattern, run the code, then find the
//! lowest word that is no longer the pattern. Measured (and printed):
//!
//! - **step**: `Planner::<16, 20>::step` alone — the planner lives in this
//!   check's frame (above the paint), 300 frames of the scenario's group
//!   walking along path 0, with ghosts; the peak over all frames;
//! - **scenario**: the whole `scenario::digest` run (planner value + 300
//!   steps + the scenario's locals);
//! - the planner's memory: `size_of::<Planner<16, 20>>()` and
//!   `size_of::<Planner<128, 20>>()`, and for the planner over caller
//!   memory `size_of::<BufPlanner>()` plus its tables for 16 targets.
//!
//! Fails when a figure reaches the painted depth (it would be a lower
//! bound only), `step` exceeds `STEP_BUDGET`, or a planner exceeds its
//! memory budget (`SMALL_BUDGET`, `LARGE_BUDGET`): many Cortex-M4F parts
//! have 64–128 KiB of SRAM in all, shared with the rest of the firmware.
use super::Failure;
use cortex_m_semihosting::hprintln;
use mtr_runtime::{BufPlanner, CameraPose, MtrMap, Planner, PlannerLayout, TargetObs, scenario, sees};

const PATTERN: u32 = 0xA5C3_5A3C;
/// Bytes painted below the stack pointer.
const PAINT: usize = 128 * 1024;
/// Bytes left untouched just below the caller's stack pointer (the painting
/// function's own frame lives there).
const GAP: usize = 512;
/// Most stack `step` may use. [Unit: bytes]
const STEP_BUDGET: usize = 2 * 1024;
/// Most memory of a planner for 16 targets, horizon 20. [Unit: bytes]
const SMALL_BUDGET: usize = 16 * 1024;
/// Most memory of a planner for 128 targets, horizon 20. [Unit: bytes]
const LARGE_BUDGET: usize = 64 * 1024;

fn sp() -> usize {
    cortex_m::register::msp::read() as usize
}

/// Paint `[sp - GAP - PAINT, sp - GAP)`; returns the painted bottom.
#[inline(never)]
fn paint(sp_ref: usize) -> usize {
    let top = (sp_ref - GAP) & !3;
    let bottom = top - PAINT;
    let mut a = bottom;
    while a < top {
        // SAFETY: below the live stack (at least GAP bytes under the
        // caller's stack pointer, which is above this frame's), inside RAM
        // (4 MiB, the stack starts at its top), word aligned, nothing else
        // runs (no interrupts enabled).
        unsafe { core::ptr::write_volatile(a as *mut u32, PATTERN) };
        a += 4;
    }
    bottom
}

/// Bytes of stack used below `sp_ref` since `paint`.
#[inline(never)]
fn used(sp_ref: usize, bottom: usize) -> usize {
    let mut a = bottom;
    // SAFETY: the same painted, aligned RAM range as `paint`.
    while a < sp_ref && unsafe { core::ptr::read_volatile(a as *const u32) } == PATTERN {
        a += 4;
    }
    sp_ref - a
}

#[inline(never)]
fn measure_step(map: &MtrMap<'_>) -> usize {
    let cfg = scenario::config(map);
    let c0 = map.path_point(0, 0.0);
    let start = CameraPose {
        pos: c0,
        heading: 0.0,
    };
    let mut planner: Planner<16, 20> = Planner::new(*map, cfg, start);
    let mut pose = start;
    let mut seen = [TargetObs::default(); scenario::GROUP];
    let len = map.path_length(0).max(1e-6);
    let ds = 0.9 * cfg.target_speed * cfg.dt / len;
    let cs = map.cell_size();
    let mut peak = 0;
    for f in 0..300u32 {
        let s = (f as f32 * ds) % 1.0;
        let c = map.path_point(0, s);
        let mut n = 0;
        for k in 0..scenario::GROUP {
            let p = [
                c[0] + ((k % 3) as f32 - 1.0) * 0.8 * cs,
                c[1] + ((k / 3) as f32 - 1.0) * 0.8 * cs,
            ];
            if sees(map, &pose, &cfg.view, p) {
                seen[n] = TargetObs {
                    pos: p,
                    vel: [0.0; 2],
                };
                n += 1;
            }
        }
        let sp_ref = sp();
        let bottom = paint(sp_ref);
        let out = planner.step(&seen[..n], scenario::GROUP as u32);
        peak = peak.max(used(sp_ref, bottom));
        pose = out.pose;
    }
    peak
}

#[inline(never)]
fn measure_scenario(map: &MtrMap<'_>) -> usize {
    let sp_ref = sp();
    let bottom = paint(sp_ref);
    let d = scenario::digest(*map, 300);
    core::hint::black_box(d);
    used(sp_ref, bottom)
}

pub fn run(map: &MtrMap<'_>) -> Result<u32, Failure> {
    let step = measure_step(map);
    let whole = measure_scenario(map);
    let small = core::mem::size_of::<Planner<'_, 16, 20>>();
    let large = core::mem::size_of::<Planner<'_, 128, 20>>();
    let table = |n| PlannerLayout::new(n, 20).map_or(usize::MAX, |l| l.bytes);
    let buf = core::mem::size_of::<BufPlanner<'_, '_>>();
    hprintln!(
        "     stack: Planner<16,20>::step {} B peak (budget {}); whole scenario {} B",
        step,
        STEP_BUDGET,
        whole
    );
    hprintln!(
        "     memory: Planner<16,20> {} B (budget {}), Planner<128,20> {} B (budget {}); BufPlanner {} B + tables {} B (16 targets) / {} B (128)",
        small,
        SMALL_BUDGET,
        large,
        LARGE_BUDGET,
        buf,
        table(16),
        table(128)
    );
    if small > SMALL_BUDGET || buf.saturating_add(table(16)) > SMALL_BUDGET {
        return Err(Failure {
            item: 2,
            what: "a 16-target planner exceeds SMALL_BUDGET",
        });
    }
    if large > LARGE_BUDGET || buf.saturating_add(table(128)) > LARGE_BUDGET {
        return Err(Failure {
            item: 3,
            what: "a 128-target planner exceeds LARGE_BUDGET",
        });
    }
    if step >= PAINT || whole >= PAINT {
        return Err(Failure {
            item: 0,
            what: "stack use reached the painted depth",
        });
    }
    if step > STEP_BUDGET {
        return Err(Failure {
            item: 1,
            what: "Planner::step uses more stack than STEP_BUDGET",
        });
    }
    Ok(4)
}
