//! Shared helpers of the planner tests: small ASCII maps compiled with the
//! real compiler, scripted targets, and a simulation loop that checks the
//! camera's invariants (speed limit, free space) every frame.
#![allow(dead_code)]

use mtr_runtime::{CameraPose, MtrMap, Planner, PlannerConfig, StepOutput, TargetObs, View, sees};
use mtrc::map::{Grid, Map};
use mtrc::model::CompileParams;

/// `#` blocked, anything else free; text row r is grid row r (y = r + 0.5).
pub fn ascii_map(name: &str, rows: &[&str]) -> Map {
    let h = rows.len() as u32;
    let w = rows[0].len() as u32;
    let mut grid = Grid::new_free(w, h, 1.0, [0.0, 0.0]);
    for (r, row) in rows.iter().enumerate() {
        assert_eq!(row.len() as u32, w, "row {r} of {name}");
        for (c, ch) in row.chars().enumerate() {
            grid.blocked[r * w as usize + c] = ch == '#';
        }
    }
    Map {
        name: name.into(),
        grid,
        polygons: None,
        source_hash: 0,
    }
}

pub fn compile_bytes(map: &Map) -> Vec<u8> {
    let c = mtrc::compile::compile(map, &CompileParams::default()).expect("compile");
    mtrc::mtrfile::to_bytes(&c)
}

/// A target that walks through waypoints at constant speed.
#[derive(Clone, Debug)]
pub struct Walker {
    pub pos: [f32; 2],
    pub vel: [f32; 2],
    pub way: Vec<[f32; 2]>,
    pub next: usize,
}

impl Walker {
    pub fn new(way: &[[f32; 2]]) -> Walker {
        Walker {
            pos: way[0],
            vel: [0.0; 2],
            way: way.to_vec(),
            next: 1,
        }
    }
    pub fn step(&mut self, speed: f32, dt: f32) {
        let mut left = speed * dt;
        let start = self.pos;
        while left > 0.0 && self.next < self.way.len() {
            let q = self.way[self.next];
            let (dx, dy) = (q[0] - self.pos[0], q[1] - self.pos[1]);
            let d = (dx * dx + dy * dy).sqrt();
            if d <= left {
                self.pos = q;
                left -= d;
                self.next += 1;
            } else {
                self.pos = [self.pos[0] + dx / d * left, self.pos[1] + dy / d * left];
                left = 0.0;
            }
        }
        self.vel = [(self.pos[0] - start[0]) / dt, (self.pos[1] - start[1]) / dt];
    }
}

pub struct Run {
    /// Visible targets per frame (by the shared `sees` rule, after the move).
    pub visible: Vec<usize>,
    pub outputs: Vec<StepOutput>,
    pub mtrs: Vec<Option<u32>>,
}

/// Simulate `frames` frames; asserts the camera never exceeds its speed and
/// never enters a blocked cell (off-path moves included).
pub fn simulate<const N: usize, const H: usize>(
    map: MtrMap,
    cfg: PlannerConfig,
    start: CameraPose,
    walkers: &mut [Walker],
    frames: usize,
) -> Run {
    simulate_at::<N, H>(map, cfg, start, walkers, frames, |_| cfg.target_speed)
}

/// [`simulate`] with the walkers moving at `speed(frame)` (world units/s;
/// above v_T^max for a scripted sprint).
pub fn simulate_at<const N: usize, const H: usize>(
    map: MtrMap,
    cfg: PlannerConfig,
    start: CameraPose,
    walkers: &mut [Walker],
    frames: usize,
    speed: impl Fn(usize) -> f32,
) -> Run {
    let mut planner: Planner<N, H> = Planner::new(map, cfg, start);
    let mut pose = start;
    let mut run = Run {
        visible: vec![],
        outputs: vec![],
        mtrs: vec![],
    };
    let step_len = cfg.camera_speed * cfg.dt;
    for f in 0..frames {
        let seen: Vec<TargetObs> = walkers
            .iter()
            .filter(|w| sees(&map, &pose, &cfg.view, w.pos))
            .map(|w| TargetObs {
                pos: w.pos,
                vel: w.vel,
            })
            .collect();
        let out = planner.step(&seen, walkers.len() as u32);
        let moved = ((out.pose.pos[0] - pose.pos[0]).powi(2)
            + (out.pose.pos[1] - pose.pos[1]).powi(2))
        .sqrt();
        if !cfg.unlimited_speed {
            assert!(
                moved <= step_len * 1.001 + 1e-4,
                "frame {f}: camera moved {moved} > {step_len}"
            );
        }
        let cell = map.cell_at(out.pose.pos).expect("camera on the map");
        assert!(
            map.is_free(cell),
            "frame {f}: camera in a blocked cell at {:?}",
            out.pose.pos
        );
        assert!(out.pose.heading.is_finite());
        pose = out.pose;
        for w in walkers.iter_mut() {
            w.step(speed(f), cfg.dt);
        }
        run.visible.push(
            walkers
                .iter()
                .filter(|w| sees(&map, &pose, &cfg.view, w.pos))
                .count(),
        );
        run.outputs.push(out);
        run.mtrs.push(planner.current_mtr());
    }
    run
}

pub fn config() -> PlannerConfig {
    PlannerConfig {
        horizon: 20,
        dt: 0.1,
        camera_speed: 4.0,
        target_speed: 2.0,
        view: View {
            angle: 1.6,
            r_near: 0.0,
            r_far: 16.0,
        },
        ghosts: true,
        unlimited_speed: false,
        standoff: true,
        search: true,
    }
}

/// A camera that never moves but turns toward the visible targets (baseline).
pub fn static_camera(
    map: MtrMap,
    view: View,
    start: CameraPose,
    walkers: &mut [Walker],
    frames: usize,
    cfg: &PlannerConfig,
) -> Vec<usize> {
    let mut pose = start;
    let mut vis = vec![];
    for _ in 0..frames {
        let seen: Vec<[f32; 2]> = walkers
            .iter()
            .filter(|w| sees(&map, &pose, &view, w.pos))
            .map(|w| w.pos)
            .collect();
        if !seen.is_empty() {
            let c = seen
                .iter()
                .fold([0.0, 0.0], |a, p| [a[0] + p[0], a[1] + p[1]]);
            pose.heading = (c[1] / seen.len() as f32 - pose.pos[1])
                .atan2(c[0] / seen.len() as f32 - pose.pos[0]);
        }
        for w in walkers.iter_mut() {
            w.step(cfg.target_speed, cfg.dt);
        }
        vis.push(
            walkers
                .iter()
                .filter(|w| sees(&map, &pose, &view, w.pos))
                .count(),
        );
    }
    vis
}

pub fn mean(v: &[usize]) -> f64 {
    v.iter().sum::<usize>() as f64 / v.len().max(1) as f64
}
