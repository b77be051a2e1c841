//! `Planner::step` never allocates: a counting global allocator, armed only
//! on this test's thread around the stepping loop, must count zero over
//! thousands of frames (visible targets, ghosts, switches, off-path moves,
//! garbage input).

#[path = "planner_util/mod.rs"]
mod util;

use core::alloc::{GlobalAlloc, Layout};
use core::cell::Cell;
use core::sync::atomic::{AtomicU64, Ordering};
use mtr_runtime::{CameraPose, MtrMap, Planner, TargetObs};
use std::alloc::System;
use util::*;

struct Counting;
static COUNT: AtomicU64 = AtomicU64::new(0);
thread_local! {
    static ARMED: Cell<bool> = const { Cell::new(false) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        if ARMED.with(|a| a.get()) {
            COUNT.fetch_add(1, Ordering::Relaxed);
        }
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        // SAFETY: `p` came from `System.alloc` with the same layout.
        unsafe { System.dealloc(p, l) }
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        if ARMED.with(|a| a.get()) {
            COUNT.fetch_add(1, Ordering::Relaxed);
        }
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.realloc(p, l, n) }
    }
}

#[global_allocator]
static A: Counting = Counting;

const MAP: &[&str] = &[
    "##################################",
    "#................................#",
    "#................................#",
    "#..............####..............#",
    "#..............####..............#",
    "#................................#",
    "#................................#",
    "#############.......##############",
    "#############.......##############",
    "#############.......##############",
    "##################################",
];

#[test]
fn step_never_allocates() {
    let bytes = compile_bytes(&ascii_map("alloc", MAP));
    let map = MtrMap::from_bytes(&bytes).unwrap();
    let cfg = config();
    let mut planner: Box<Planner<64, 20>> = Box::new(Planner::new(
        map,
        cfg,
        CameraPose {
            pos: [1.5, 9.5],
            heading: 0.0,
        },
    ));
    // Pre-built observation sets (allocated before arming).
    let mut frames: Vec<Vec<TargetObs>> = Vec::new();
    for f in 0..3000u32 {
        let t = f as f32 * 0.05;
        let n = (f % 40) as usize;
        let mut obs: Vec<TargetObs> = (0..n)
            .map(|k| {
                let x = 3.0 + (t + k as f32 * 0.7) % 28.0;
                let y = 1.5 + (k % 5) as f32;
                TargetObs {
                    pos: [x, y],
                    vel: [2.0, 0.3 * (k as f32).sin()],
                }
            })
            .collect();
        if f.is_multiple_of(97) {
            obs.push(TargetObs {
                pos: [f32::NAN, 1.0],
                vel: [f32::INFINITY, 0.0],
            });
            obs.push(TargetObs {
                pos: [1e9, -1e9],
                vel: [0.0, 0.0],
            });
        }
        frames.push(obs);
    }
    let mut sink = 0.0f32;
    ARMED.with(|a| a.set(true));
    for (f, obs) in frames.iter().enumerate() {
        let group = if f % 300 < 150 { 40 } else { 100 };
        let out = planner.step(obs, group);
        sink += out.pose.pos[0] + planner.plan().len() as f32 + planner.ghosts().len() as f32;
    }
    ARMED.with(|a| a.set(false));
    assert!(sink.is_finite());
    assert_eq!(COUNT.load(Ordering::Relaxed), 0, "allocations during step");
}
