//! The targets: a Reynolds flock (separation, cohesion, alignment, obstacle
//! repulsion) steering toward a random goal the camera does not know.
//!
//! In: an [`Env`], [`FlockParams`], a seed. Out: target positions and
//! velocities, one [`Flock::step`] at a time. Invariants: every target is in
//! a free cell at every step and never crosses a blocked cell between steps
//! (each move must pass the grid line-of-sight rule; otherwise the target
//! slides along one axis or stays); speed never exceeds `max_speed`; the
//! trajectory depends only on the seed.
//!
//! Goals are free cells drawn uniformly from the flock's connected
//! component; the flock follows a shortest-path distance field to the goal
//! (so it goes round obstacles, and may split round small ones and merge
//! after), and a new goal is drawn when half the targets are within
//! `goal_radius` of it, or after `goal_timeout` steps.
use crate::env::Env;
use crate::geom::{self, V2};
use crate::nav::{Components, DistField};
use crate::rng::Rng;

/// Flock parameters. Distances are in cells (multiplied by the map's cell
/// size), speeds in world units per step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlockParams {
    /// Number of targets.
    pub count: u32,
    /// Maximum target speed. [Unit: world units / step]
    pub max_speed: f32,
    /// Neighbour radius for cohesion and alignment. [Unit: cells]
    pub view_radius: f32,
    /// Distance below which neighbours push apart. [Unit: cells]
    pub separation_radius: f32,
    /// Distance below which obstacles push away. [Unit: cells]
    pub obstacle_radius: f32,
    /// Weight of separation.
    pub w_separation: f32,
    /// Weight of cohesion.
    pub w_cohesion: f32,
    /// Weight of alignment.
    pub w_alignment: f32,
    /// Weight of obstacle repulsion.
    pub w_obstacle: f32,
    /// Weight of goal seeking.
    pub w_goal: f32,
    /// Weight of random wander (unpredictability).
    pub w_noise: f32,
    /// Inertia: the steering sum is divided by this before it changes the velocity.
    pub mass: f32,
    /// Goal counts as reached when half the targets are this close. [Unit: cells]
    pub goal_radius: f32,
    /// A new goal is drawn after this many steps even if not reached. [Unit: steps]
    pub goal_timeout: u32,
}

impl FlockParams {
    /// Defaults (see `docs/design/sim.md`): the relative weights of the
    /// lab's shepherding simulator (separation 1, cohesion 5, alignment 3,
    /// obstacle 10) rescaled to our bounded,
    /// velocity-unit terms.
    pub fn new(count: u32, max_speed: f32) -> FlockParams {
        FlockParams {
            count,
            max_speed,
            view_radius: 5.0,
            separation_radius: 1.2,
            obstacle_radius: 1.5,
            w_separation: 1.5,
            w_cohesion: 0.6,
            w_alignment: 0.6,
            w_obstacle: 2.5,
            w_goal: 1.0,
            w_noise: 0.25,
            mass: 3.0,
            goal_radius: 4.0,
            goal_timeout: 3000,
        }
    }
}

/// One target's state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Target {
    /// Position. [Unit: world units]
    pub pos: V2,
    /// Velocity. [Unit: world units / step]
    pub vel: V2,
}

/// Why a flock could not be created.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum FlockError {
    #[error("the map has no free cell to put targets in")]
    NoFreeSpace,
    #[error("the map's largest free region has {free} cells, too few for {count} targets")]
    TooSmall { free: u32, count: u32 },
}

/// The flock.
#[derive(Clone, Debug)]
pub struct Flock {
    /// Parameters.
    pub params: FlockParams,
    /// Targets.
    pub targets: Vec<Target>,
    /// The current goal. [Unit: world units]
    pub goal: V2,
    /// Number of goals reached so far.
    pub goals_reached: u32,
    /// Number of goals abandoned after `goal_timeout`.
    pub goals_timed_out: u32,
    /// Number of moves refused or shortened by the obstacle constraint.
    pub blocked_moves: u64,
    field: DistField,
    component: u32,
    comp_cells: Vec<u32>,
    goal_age: u32,
    rng: Rng,
}

impl Target {
    /// A new target at `p` heading in a random direction at 0.3× `max_speed`.
    fn spawn(p: V2, max_speed: f32, rng: &mut Rng) -> Target {
        let th = rng.range(0.0, core::f32::consts::TAU);
        Target {
            pos: p,
            vel: [0.3 * max_speed * th.cos(), 0.3 * max_speed * th.sin()],
        }
    }
}

/// Disc samples tried before the nearest-cells fallback places the rest.
const PLACE_TRIES: u32 = 10_000;

impl Flock {
    /// Deploys `params.count` targets round a random free cell of the
    /// largest free region and draws the first goal.
    pub fn new(env: &dyn Env, params: FlockParams, seed: u64) -> Result<Flock, FlockError> {
        let comps = Components::new(env);
        let component = comps.largest().ok_or(FlockError::NoFreeSpace)?;
        let comp_cells: Vec<u32> = (0..env.len())
            .filter(|&c| comps.label[c as usize] == component)
            .collect();
        if (comp_cells.len() as u32) < params.count.max(1) * 2 {
            return Err(FlockError::TooSmall {
                free: comp_cells.len() as u32,
                count: params.count,
            });
        }
        let mut rng = Rng::derive(seed, 0xF10C);
        let cs = env.cell_size();
        let start = env.cell_center(comp_cells[rng.below(comp_cells.len() as u64) as usize]);
        let mut targets: Vec<Target> = Vec::with_capacity(params.count as usize);
        let mut radius = (params.count as f32).sqrt() * 0.7 * cs;
        // The disc never needs to outgrow the map (regression: it grew by
        // 1.25× every 200 tries without bound, so in a narrow start no
        // sample landed in the map again and `fig8a --runs 2` hung).
        let max_radius = (env.width().max(env.height()) as f32 + 1.0) * cs;
        let mut tries = 0u32;
        while targets.len() < params.count as usize && tries < PLACE_TRIES {
            tries += 1;
            if tries.is_multiple_of(200) {
                radius = (radius * 1.25).min(max_radius);
            }
            let p = rng.in_disc(start, radius);
            let ok_cell = env
                .cell_at(p)
                .is_some_and(|c| comps.label[c as usize] == component);
            if !ok_cell || !env.line_of_sight(start, p) {
                continue;
            }
            let min_gap = if tries < PLACE_TRIES / 2 {
                0.6 * cs
            } else {
                0.0
            };
            if targets
                .iter()
                .any(|t| geom::dist2(t.pos, p) < min_gap * min_gap)
            {
                continue;
            }
            targets.push(Target::spawn(p, params.max_speed, &mut rng));
        }
        if targets.len() < params.count as usize {
            // Not enough room in sight of the start (a narrow, winding
            // start): fill the free cells nearest the start along the free
            // space, one target per empty cell. There are at least
            // 2·count cells in the component, so this always finishes.
            let start_cell = env.cell_at(start).unwrap_or(comp_cells[0]);
            let field = DistField::new(env, start_cell);
            let mut order: Vec<u32> = comp_cells.clone();
            order.sort_by(|&a, &b| {
                field.dist[a as usize]
                    .total_cmp(&field.dist[b as usize])
                    .then(a.cmp(&b))
            });
            let mut used = vec![false; env.len() as usize];
            for t in &targets {
                if let Some(c) = env.cell_at(t.pos) {
                    used[c as usize] = true;
                }
            }
            for c in order {
                if targets.len() >= params.count as usize {
                    break;
                }
                if used[c as usize] {
                    continue;
                }
                used[c as usize] = true;
                let q = env.cell_center(c);
                let p = [
                    q[0] + rng.range(-0.3, 0.3) * cs,
                    q[1] + rng.range(-0.3, 0.3) * cs,
                ];
                targets.push(Target::spawn(p, params.max_speed, &mut rng));
            }
        }
        let mut f = Flock {
            params,
            targets,
            goal: start,
            goals_reached: 0,
            goals_timed_out: 0,
            blocked_moves: 0,
            field: DistField::new(env, 0),
            component,
            comp_cells,
            goal_age: 0,
            rng,
        };
        f.new_goal(env);
        Ok(f)
    }

    fn new_goal(&mut self, env: &dyn Env) {
        // Far enough to make the flock travel (at least a few goal radii).
        let c = geom::centroid(self.targets.iter().map(|t| t.pos)).unwrap_or(self.goal);
        let min_d = 4.0 * self.params.goal_radius * env.cell_size();
        let mut pick = self.comp_cells[0];
        for i in 0..64 {
            pick = self.comp_cells[self.rng.below(self.comp_cells.len() as u64) as usize];
            if geom::dist(env.cell_center(pick), c) >= min_d || i == 63 {
                break;
            }
        }
        self.goal = env.cell_center(pick);
        self.field = DistField::new(env, pick);
        self.goal_age = 0;
        let _ = self.component;
    }

    /// How many targets are within `goal_radius` of the goal.
    pub fn near_goal(&self, env: &dyn Env) -> usize {
        let r = self.params.goal_radius * env.cell_size();
        self.targets
            .iter()
            .filter(|t| geom::dist2(t.pos, self.goal) <= r * r)
            .count()
    }

    /// Advances every target by one step (synchronous update).
    pub fn step(&mut self, env: &dyn Env) {
        let p = self.params;
        let cs = env.cell_size();
        let vmax = p.max_speed;
        let (rv, rs, ro) = (
            p.view_radius * cs,
            p.separation_radius * cs,
            p.obstacle_radius * cs,
        );
        let old = self.targets.clone();
        for (i, t) in self.targets.iter_mut().enumerate() {
            let mut sep = [0.0f32; 2];
            let mut coh = [0.0f32; 2];
            let mut ali = [0.0f32; 2];
            let mut nn = 0u32;
            for (j, o) in old.iter().enumerate() {
                if i == j {
                    continue;
                }
                let d2 = geom::dist2(t.pos, o.pos);
                if d2 > rv * rv {
                    continue;
                }
                // Neighbours behind a wall do not flock together.
                let d = d2.sqrt();
                if d < rs {
                    let away = if d > 1e-6 {
                        geom::scale(geom::sub(t.pos, o.pos), 1.0 / d)
                    } else {
                        [1.0, 0.0]
                    };
                    sep = geom::add(sep, geom::scale(away, vmax * (1.0 - d / rs)));
                }
                coh = geom::add(coh, o.pos);
                ali = geom::add(ali, o.vel);
                nn += 1;
            }
            let mut force = geom::scale(sep, p.w_separation);
            if nn > 0 {
                let c = geom::scale(coh, 1.0 / nn as f32);
                let pull = geom::clamp_len(geom::scale(geom::sub(c, t.pos), vmax / rv), vmax);
                force = geom::add(force, geom::scale(pull, p.w_cohesion));
                let mean_v = geom::scale(ali, 1.0 / nn as f32);
                force = geom::add(force, geom::scale(geom::sub(mean_v, t.vel), p.w_alignment));
            }
            // Obstacle repulsion from blocked cells (and the grid's outside).
            let mut obs = [0.0f32; 2];
            let o = env.origin();
            let (gx, gy) = ((t.pos[0] - o[0]) / cs, (t.pos[1] - o[1]) / cs);
            let k = p.obstacle_radius.ceil() as i64;
            let (ci, ri) = (gx.floor() as i64, gy.floor() as i64);
            for r in (ri - k)..=(ri + k) {
                for c in (ci - k)..=(ci + k) {
                    let inside =
                        c >= 0 && r >= 0 && c < env.width() as i64 && r < env.height() as i64;
                    if inside && env.is_free((r * env.width() as i64 + c) as u32) {
                        continue;
                    }
                    let q = [
                        o[0] + (gx.clamp(c as f32, c as f32 + 1.0)) * cs,
                        o[1] + (gy.clamp(r as f32, r as f32 + 1.0)) * cs,
                    ];
                    let d = geom::dist(t.pos, q);
                    if d < ro && d > 1e-6 {
                        obs = geom::add(
                            obs,
                            geom::scale(geom::sub(t.pos, q), vmax * (1.0 - d / ro) / d),
                        );
                    }
                }
            }
            force = geom::add(force, geom::scale(obs, p.w_obstacle));
            let dir = self.field.direction(env, t.pos, self.goal);
            let goal_v = geom::sub(geom::scale(dir, vmax), t.vel);
            force = geom::add(force, geom::scale(goal_v, p.w_goal));
            let th = self.rng.range(0.0, core::f32::consts::TAU);
            force = geom::add(
                force,
                [p.w_noise * vmax * th.cos(), p.w_noise * vmax * th.sin()],
            );
            let acc = geom::clamp_len(geom::scale(force, 1.0 / p.mass), vmax);
            t.vel = geom::clamp_len(geom::add(t.vel, acc), vmax);
            // Hard constraint: the move must stay in free space.
            let want = geom::add(t.pos, t.vel);
            let ok = |q: V2| env.free_at(q) && env.line_of_sight(t.pos, q);
            if ok(want) {
                t.pos = want;
            } else {
                self.blocked_moves += 1;
                let sx = [t.pos[0] + t.vel[0], t.pos[1]];
                let sy = [t.pos[0], t.pos[1] + t.vel[1]];
                if t.vel[0].abs() >= t.vel[1].abs() && ok(sx) {
                    t.vel = [t.vel[0], 0.0];
                    t.pos = sx;
                } else if ok(sy) {
                    t.vel = [0.0, t.vel[1]];
                    t.pos = sy;
                } else if ok(sx) {
                    t.vel = [t.vel[0], 0.0];
                    t.pos = sx;
                } else {
                    t.vel = [0.0, 0.0];
                }
            }
        }
        self.goal_age += 1;
        if self.near_goal(env) * 2 >= self.targets.len() {
            self.goals_reached += 1;
            self.new_goal(env);
        } else if self.goal_age >= p.goal_timeout {
            self.goals_timed_out += 1;
            self.new_goal(env);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::env::GridEnv;

    fn scene() -> GridEnv {
        GridEnv::from_ascii(&[
            "########################################",
            "#......................................#",
            "#......................................#",
            "#.....####.............######..........#",
            "#.....####.............######..........#",
            "#.....####......#......######....#.....#",
            "#..............###.....................#",
            "#...............#..........###.........#",
            "#..........................###.........#",
            "#....#.#.#.............................#",
            "#.....#.#.......########...............#",
            "#....#.#.#.....................#.#.....#",
            "#..............................#.#.....#",
            "#.......#####..................#.#.....#",
            "#......................................#",
            "########################################",
        ])
    }

    #[test]
    fn never_inside_an_obstacle_and_reaches_goals() {
        let env = scene();
        for (seed, speed) in [(1u64, 0.25f32), (2, 0.5), (3, 1.0), (4, 1.4)] {
            let mut f = Flock::new(&env, FlockParams::new(30, speed), seed).unwrap();
            for step in 0..6000 {
                let before: Vec<V2> = f.targets.iter().map(|t| t.pos).collect();
                f.step(&env);
                for (t, b) in f.targets.iter().zip(&before) {
                    assert!(
                        env.free_at(t.pos),
                        "seed {seed} step {step}: target in obstacle at {:?}",
                        t.pos
                    );
                    assert!(
                        env.line_of_sight(*b, t.pos),
                        "seed {seed} step {step}: crossed a wall"
                    );
                    assert!(geom::dist(*b, t.pos) <= speed * 1.0001, "too fast");
                }
            }
            assert!(
                f.goals_reached >= 3,
                "seed {seed}: only {} goals reached",
                f.goals_reached
            );
            assert!(f.goals_reached > f.goals_timed_out, "seed {seed}");
        }
    }

    #[test]
    fn deterministic_from_seed() {
        let env = scene();
        let run = |seed| {
            let mut f = Flock::new(&env, FlockParams::new(20, 0.5), seed).unwrap();
            for _ in 0..500 {
                f.step(&env);
            }
            f.targets
                .iter()
                .map(|t| (t.pos[0].to_bits(), t.pos[1].to_bits()))
                .collect::<Vec<_>>()
        };
        assert_eq!(run(9), run(9));
        assert_ne!(run(9), run(10));
    }

    /// A 1-cell serpentine corridor: from any cell only one leg (≤ 21
    /// cells) is in sight.
    fn serpentine() -> GridEnv {
        let mut rows = vec!["#".repeat(23)];
        for leg in 0..12 {
            rows.push(format!("#{}#", ".".repeat(21)));
            let wall = if leg % 2 == 0 {
                format!("{}.#", "#".repeat(21))
            } else {
                format!("#.{}", "#".repeat(21))
            };
            rows.push(wall);
        }
        rows.pop();
        rows.push("#".repeat(23));
        let refs: Vec<&str> = rows.iter().map(|r| r.as_str()).collect();
        GridEnv::from_ascii(&refs)
    }

    #[test]
    fn placement_in_a_narrow_winding_start_finishes() {
        // Regression: `fig8a --runs 2` hung because the placement disc grew
        // without bound when the start saw too little free space.
        let env = serpentine();
        for seed in 0..24u64 {
            let f = Flock::new(&env, FlockParams::new(100, 0.25), seed).unwrap();
            assert_eq!(f.targets.len(), 100, "seed {seed}");
            for t in &f.targets {
                assert!(
                    env.free_at(t.pos),
                    "seed {seed}: target placed in a wall at {:?}",
                    t.pos
                );
            }
        }
    }

    #[test]
    fn too_small_map_is_an_error() {
        let env = GridEnv::from_ascii(&["###", "#.#", "###"]);
        assert!(matches!(
            Flock::new(&env, FlockParams::new(5, 0.5), 0),
            Err(FlockError::TooSmall { .. })
        ));
        let env = GridEnv::from_ascii(&["###", "###"]);
        assert_eq!(
            Flock::new(&env, FlockParams::new(5, 0.5), 0).unwrap_err(),
            FlockError::NoFreeSpace
        );
    }
}
