//! Planner benchmark (no criterion: plain timing loops, medians).
//!
//! For the bundled *bars* and *islands* maps and groups of 10, 50 and 100
//! targets (h = 20): one `Planner::step` per frame over a recorded
//! 300-frame walk of the group, against the floor — the n·h interval
//! lookups alone (for every target and step: predicted point → `cell_at` →
//! iterate `entries`), on the same frames. Reports medians per frame in µs
//! and their ratio (goal ≤ 3). All targets are passed as visible, so the
//! planner works with exactly n targets (no ghosts); a second line per case
//! passes only the targets the camera sees (ghosts fill the rest); the
//! floor is always the whole group's n·h lookups.
//!
//! `cargo bench -p mtr-tests --bench planner`
use core::hint::black_box;
use mtr_runtime::{CameraPose, MtrMap, Planner, PlannerConfig, TargetObs, View, sees};
use mtrc::model::CompileParams;
use mtrc::read::{ReadOptions, read_map};
use std::path::PathBuf;
use std::time::Instant;

const H: usize = 20;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

struct Lcg(u64);
impl Lcg {
    fn unit(&mut self) -> f32 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 40) as f32) / (1u64 << 24) as f32
    }
}

fn free(map: &MtrMap, p: [f32; 2]) -> bool {
    map.cell_at(p).is_some_and(|c| map.is_free(c))
}

/// A group of `n` walking toward random free goals: per frame, positions and velocities.
fn record(map: &MtrMap, n: usize, frames: usize, cfg: &PlannerConfig) -> Vec<Vec<TargetObs>> {
    let mut rng = Lcg(42 + n as u64);
    let cs = map.cell_size();
    let (w, h) = (map.width() as f32 * cs, map.height() as f32 * cs);
    let o = map.origin();
    let rand_free = |rng: &mut Lcg| loop {
        let p = [o[0] + rng.unit() * w, o[1] + rng.unit() * h];
        if free(map, p) {
            return p;
        }
    };
    let mut pos: Vec<[f32; 2]> = Vec::new();
    let c0 = rand_free(&mut rng);
    while pos.len() < n {
        let p = [
            c0[0] + (rng.unit() - 0.5) * 8.0 * cs,
            c0[1] + (rng.unit() - 0.5) * 8.0 * cs,
        ];
        if free(map, p) && map.line_of_sight(c0, p) {
            pos.push(p);
        }
    }
    let mut goal = rand_free(&mut rng);
    let mut out = vec![];
    let step = cfg.target_speed * cfg.dt;
    for _ in 0..frames {
        let c = pos.iter().fold([0.0, 0.0], |a, p| {
            [a[0] + p[0] / n as f32, a[1] + p[1] / n as f32]
        });
        if (goal[0] - c[0]).hypot(goal[1] - c[1]) < 2.0 * cs || !map.line_of_sight(c, goal) {
            goal = rand_free(&mut rng);
        }
        let mut obs = vec![];
        for p in pos.iter_mut() {
            let (dx, dy) = (goal[0] - p[0], goal[1] - p[1]);
            let d = dx.hypot(dy).max(1e-6);
            let jitter = [(rng.unit() - 0.5) * step, (rng.unit() - 0.5) * step];
            let q = [
                p[0] + dx / d * step * 0.8 + jitter[0],
                p[1] + dy / d * step * 0.8 + jitter[1],
            ];
            let v = if free(map, q) {
                let v = [(q[0] - p[0]) / cfg.dt, (q[1] - p[1]) / cfg.dt];
                *p = q;
                v
            } else {
                [0.0, 0.0]
            };
            obs.push(TargetObs { pos: *p, vel: v });
        }
        out.push(obs);
    }
    out
}

fn floor_lookups(map: &MtrMap, obs: &[TargetObs], dt: f32) -> f32 {
    let mut acc = 0.0f32;
    for o in obs {
        for i in 1..=H {
            let p = [
                o.pos[0] + o.vel[0] * dt * i as f32,
                o.pos[1] + o.vel[1] * dt * i as f32,
            ];
            if let Some(c) = map.cell_at(p) {
                for e in map.entries(c) {
                    acc += e.s + e.t;
                }
            }
        }
    }
    acc
}

fn main() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf();
    println!(
        "| map | n | targets used | step µs (median) | floor µs (median) | ratio | replanned | "
    );
    println!("|---|---|---|---|---|---|---|");
    // Rows: all targets; seen only (ghosts fill in); all targets with the
    // stand-off off (its cost, same run).
    for name in ["bars", "islands"] {
        let m = read_map(
            &root.join(format!("maps/{name}.geojson")),
            &ReadOptions::default(),
        )
        .expect("read map");
        let c = mtrc::compile::compile(&m, &CompileParams::default()).expect("compile");
        let bytes = mtrc::mtrfile::to_bytes(&c);
        let map = MtrMap::from_bytes(&bytes).unwrap();
        let cs = map.cell_size();
        let cfg = PlannerConfig {
            horizon: H as u32,
            dt: 0.1,
            camera_speed: 20.0 * cs,
            target_speed: 10.0 * cs,
            view: View {
                angle: 1.6,
                r_near: 0.0,
                r_far: 30.0 * cs,
            },
            ghosts: true,
            unlimited_speed: false,
            standoff: true,
        };
        for n in [10usize, 50, 100] {
            let frames = record(&map, n, 300, &cfg);
            for (realistic, standoff) in [(false, true), (true, true), (false, false)] {
                let cfg = PlannerConfig { standoff, ..cfg };
                let start = CameraPose {
                    pos: frames[0][0].pos,
                    heading: 0.0,
                };
                let mut steps = vec![];
                let mut floors = vec![];
                let mut used = 0usize;
                let mut replans = 0usize;
                for _rep in 0..3 {
                    let mut planner: Box<Planner<128, H>> = Box::new(Planner::new(map, cfg, start));
                    let mut pose = start;
                    for obs in &frames {
                        let seen: Vec<TargetObs> = if realistic {
                            obs.iter()
                                .copied()
                                .filter(|o| sees(&map, &pose, &cfg.view, o.pos))
                                .collect()
                        } else {
                            obs.clone()
                        };
                        let t = Instant::now();
                        let out = black_box(planner.step(black_box(&seen), n as u32));
                        steps.push(t.elapsed().as_secs_f64() * 1e6);
                        pose = out.pose;
                        used += out.targets as usize;
                        replans += out.status.contains(mtr_runtime::Status::REPLANNED) as usize;
                        let t = Instant::now();
                        black_box(floor_lookups(&map, black_box(obs), cfg.dt));
                        floors.push(t.elapsed().as_secs_f64() * 1e6);
                    }
                }
                let (s, f) = (median(steps), median(floors));
                let k = 3 * frames.len();
                println!(
                    "| {name}{}{} | {n} | {:.1} | {s:.2} | {f:.2} | {:.2} | {:.0}% |",
                    if realistic {
                        " (seen only, ghosts)"
                    } else {
                        ""
                    },
                    if standoff { "" } else { " (no stand-off)" },
                    used as f64 / k as f64,
                    s / f,
                    100.0 * replans as f64 / k as f64
                );
            }
        }
    }
}
