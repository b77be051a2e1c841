//! Fuzz `Planner::new` + `Planner::step` on embedded valid `.mtr` maps.
//!
//! The input bytes are read as a little script: which map and which
//! capacities, a configuration (every `f32` either raw bits — NaN, inf,
//! subnormals, huge — or a small value near the map), a start pose, then up
//! to 64 frames of observations (count up to 40, beyond every capacity) and a
//! group size (raw `u32`). Every step must return without panicking, with a
//! finite pose, plan and ghost slices within capacity: the runtime's "never
//! panics on any input" promise for the planner. Bytes run out → zeros.
#![no_main]
use libfuzzer_sys::fuzz_target;
use mtr_runtime::{CameraPose, MtrMap, Planner, PlannerConfig, TargetObs, View};

const MAPS: [&[u8]; 3] = [
    include_bytes!("../seeds/from_bytes/maze-32-32-2.mtr"),
    include_bytes!("../seeds/from_bytes/random-32-32-20.mtr"),
    include_bytes!("../seeds/from_bytes/sample.mtr"),
];

struct Bytes<'a> {
    data: &'a [u8],
    /// Map extent for "plausible" coordinates: origin and size.
    origin: [f32; 2],
    size: f32,
}

impl Bytes<'_> {
    fn u8(&mut self) -> u8 {
        match self.data.split_first() {
            Some((b, rest)) => {
                self.data = rest;
                *b
            }
            None => 0,
        }
    }
    fn u32(&mut self) -> u32 {
        u32::from_le_bytes([self.u8(), self.u8(), self.u8(), self.u8()])
    }
    /// A number: raw bits (1 in 4), or a small signed value, or a point of
    /// the map's extent along `axis`.
    fn f(&mut self, axis: usize) -> f32 {
        let tag = self.u8();
        match tag % 4 {
            0 => f32::from_bits(self.u32()),
            1 => f32::from(self.u8() as i8) / 16.0,
            _ => {
                let o = self.origin.get(axis).copied().unwrap_or(0.0);
                o + f32::from(self.u8()) / 255.0 * self.size * 1.2 - 0.1 * self.size
            }
        }
    }
}

fn run<const N: usize, const H: usize>(map: MtrMap<'_>, b: &mut Bytes<'_>) {
    let horizon = match b.u8() % 4 {
        0 => b.u32(),
        _ => u32::from(b.u8() % 32),
    };
    let cfg = PlannerConfig {
        horizon,
        dt: b.f(2),
        camera_speed: b.f(2),
        target_speed: b.f(2),
        view: View {
            angle: b.f(2),
            r_near: b.f(2),
            r_far: b.f(2),
        },
        ghosts: b.u8() % 2 == 0,
        unlimited_speed: b.u8() % 4 == 0,
        standoff: b.u8() % 4 != 0,
        search: b.u8() % 4 != 0,
    };
    let start = CameraPose {
        pos: [b.f(0), b.f(1)],
        heading: b.f(2),
    };
    let mut p: Planner<N, H> = Planner::new(map, cfg, start);
    let mut obs = [TargetObs::default(); 40];
    for _ in 0..64 {
        if b.data.is_empty() {
            break;
        }
        let n = usize::from(b.u8() % 41);
        for o in obs.iter_mut().take(n) {
            *o = TargetObs {
                pos: [b.f(0), b.f(1)],
                vel: [b.f(2), b.f(2)],
            };
        }
        let group = match b.u8() % 4 {
            0 => b.u32(),
            _ => u32::from(b.u8() % 48),
        };
        let out = p.step(obs.get(..n).unwrap_or(&[]), group);
        assert!(out.pose.pos[0].is_finite() && out.pose.pos[1].is_finite());
        assert!(out.pose.heading.is_finite());
        assert!(p.ghosts().len() <= N && p.targets().len() <= N && p.plan().len() <= H);
        assert!(out.plan_len as usize <= H && out.targets as usize <= N);
        for q in p.plan() {
            assert!(q[0].is_finite() && q[1].is_finite());
        }
    }
}

fuzz_target!(|data: &[u8]| {
    let sel = data.first().copied().unwrap_or(0);
    let bytes = MAPS[usize::from(sel % 3)];
    let Ok(map) = MtrMap::from_bytes(bytes) else {
        return;
    };
    let o = map.origin();
    let size = map.width().max(map.height()) as f32 * map.cell_size();
    let mut b = Bytes {
        data: data.get(1..).unwrap_or(&[]),
        origin: o,
        size,
    };
    match (sel / 3) % 4 {
        0 => run::<16, 20>(map, &mut b),
        1 => run::<1, 1>(map, &mut b),
        2 => run::<4, 3>(map, &mut b),
        _ => run::<64, 20>(map, &mut b),
    }
});
