//! The paper's experiments (section 9.2) as data: which scenarios, how many
//! runs and steps, and the parallel runner that turns them into table rows.
//!
//! In: loaded maps ([`Scene`]s), an [`ExperimentSpec`]. Out: one [`Row`] per
//! data point (environment × camera × target count × speed ratio), in spec
//! order. Runs are spread over rayon's threads; every run's seed is derived
//! from the experiment seed, the environment's name and the run index only,
//! so (a) the rows — except the timing columns — are the same whatever the
//! thread count, and (b) every camera faces exactly the same flocks.
use crate::camera::io::Io;
use crate::camera::oracle::Oracle;
use crate::camera::reactive::Reactive;
use crate::camera::var::{Roadmap, RoadmapParams, Var};
use crate::camera::{Camera, CameraParams};
use crate::env::{Env, Pose, View};
use crate::flock::FlockParams;
use crate::loss::{LossSummary, RunLoss};
use crate::rng::Rng;
use crate::run::{RunConfig, RunError, RunResult, run};
use crate::stats::{TimeHist, mean_std};
use core::sync::atomic::{AtomicU64, Ordering};
use rayon::prelude::*;

/// The cameras of the paper.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum CameraKind {
    /// Centre the visible targets.
    Reactive,
    /// The sampling camera with `k` point sets.
    Io(u32),
    /// The roadmap / risk camera.
    Var,
    /// The MTR planner with ghost targets.
    Mtr,
    /// The MTR planner without ghost targets.
    MtrNoGhost,
    /// The MTR planner without the search while blind
    /// (`mtr_runtime::PlannerConfig::search` off): what the search adds.
    MtrNoSearch,
    /// The MTR planner with no speed limit.
    Upper,
    /// Knows every target's position, moves instantly, takes the best pose
    /// of its candidates each step (`camera::oracle`): a ceiling.
    Oracle,
}

impl CameraKind {
    /// Every camera of Fig. 6 (and `mtr-nosearch`, to show what the search
    /// adds), in table order.
    pub const ALL: [CameraKind; 8] = [
        CameraKind::Reactive,
        CameraKind::Io(25),
        CameraKind::Io(50),
        CameraKind::Var,
        CameraKind::MtrNoGhost,
        CameraKind::MtrNoSearch,
        CameraKind::Mtr,
        CameraKind::Upper,
    ];
    /// The name used in tables and on the command line.
    pub fn name(&self) -> String {
        match self {
            CameraKind::Reactive => "reactive".into(),
            CameraKind::Io(k) => format!("io-{k}"),
            CameraKind::Var => "var".into(),
            CameraKind::Mtr => "mtr".into(),
            CameraKind::MtrNoGhost => "mtr-noghost".into(),
            CameraKind::MtrNoSearch => "mtr-nosearch".into(),
            CameraKind::Upper => "upper".into(),
            CameraKind::Oracle => "oracle".into(),
        }
    }
    /// Parses a table name.
    pub fn parse(s: &str) -> Option<CameraKind> {
        Some(match s {
            "reactive" => CameraKind::Reactive,
            "var" => CameraKind::Var,
            "mtr" => CameraKind::Mtr,
            "mtr-noghost" => CameraKind::MtrNoGhost,
            "mtr-nosearch" => CameraKind::MtrNoSearch,
            "upper" => CameraKind::Upper,
            "oracle" => CameraKind::Oracle,
            _ => CameraKind::Io(s.strip_prefix("io-")?.parse().ok().filter(|k| *k > 0)?),
        })
    }
    /// Is this one of the runtime-planner cameras?
    pub fn is_mtr(&self) -> bool {
        matches!(
            self,
            CameraKind::Mtr | CameraKind::MtrNoGhost | CameraKind::MtrNoSearch | CameraKind::Upper
        )
    }
}

/// A map loaded for simulation.
pub trait Loaded: Sync {
    /// Occupancy, line of sight and the seen test.
    fn env(&self) -> &dyn Env;
    /// An MTR-planner camera (`kind.is_mtr()`), or `None` if this map has none.
    fn mtr_camera(
        &self,
        kind: CameraKind,
        params: &CameraParams,
        start: Pose,
    ) -> Option<Box<dyn Camera + '_>>;
}

/// A named map the experiment can load (once per run; loading is cheap).
pub trait Scene: Sync {
    /// Environment name in the tables.
    fn name(&self) -> &str;
    /// Loads the map.
    fn load(&self) -> Result<Box<dyn Loaded + '_>, String>;
}

/// Shared simulation settings. Distances in cells, speeds in cells per step
/// (both multiplied by the map's cell size).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimParams {
    /// Full view angle. [Unit: rad]
    pub view_angle: f32,
    /// Near view distance. [Unit: cells]
    pub r_near: f32,
    /// Far view distance. [Unit: cells]
    pub r_far: f32,
    /// Camera maximum speed. [Unit: cells / step]
    pub camera_speed: f32,
    /// IO camera position candidates per step.
    pub io_candidates: u32,
    /// VAR roadmap.
    pub roadmap: RoadmapParams,
    /// MTR cameras keep a stand-off from the group (on by default; off
    /// reproduces the planner before the stand-off, for comparison).
    pub mtr_standoff: bool,
}

impl Default for SimParams {
    fn default() -> Self {
        SimParams {
            view_angle: 90f32.to_radians(),
            r_near: 1.0,
            r_far: 40.0,
            camera_speed: 0.5,
            io_candidates: 32,
            roadmap: RoadmapParams {
                spacing: 3.0,
                rays: 16,
                max_range: 40.0,
            },
            mtr_standoff: true,
        }
    }
}

impl SimParams {
    /// Camera parameters in world units for a map of cell size `cs`.
    pub fn camera(&self, cs: f32, speed_ratio: f32) -> CameraParams {
        CameraParams {
            view: View {
                angle: self.view_angle,
                r_near: self.r_near * cs,
                r_far: self.r_far * cs,
            },
            speed: self.camera_speed * cs,
            target_speed: self.camera_speed * speed_ratio * cs,
            mtr_standoff: self.mtr_standoff,
        }
    }
}

/// One data point.
#[derive(Clone, Debug, PartialEq)]
pub struct Scenario {
    /// Index into the scenes.
    pub env: usize,
    /// The camera.
    pub camera: CameraKind,
    /// Number of targets.
    pub targets: u32,
    /// Target max speed / camera max speed.
    pub speed_ratio: f32,
}

/// An experiment: data points and protocol.
#[derive(Clone, Debug, PartialEq)]
pub struct ExperimentSpec {
    /// Name (`fig6`, ...), also the output file stem.
    pub name: String,
    /// The data points.
    pub scenarios: Vec<Scenario>,
    /// Runs per data point.
    pub runs: u32,
    /// Steps per run.
    pub steps: u32,
    /// Experiment seed.
    pub seed: u64,
    /// Shared settings.
    pub sim: SimParams,
}

/// Which sweep an experiment is (how its plot looks).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sweep {
    /// Bars per environment and camera.
    None,
    /// Lines over the target count.
    Targets,
    /// Lines over the speed ratio.
    Speed,
}

/// The named experiments. `envs` is the number of scenes.
pub fn preset(name: &str, envs: usize, quick: bool) -> Option<(Vec<Scenario>, Sweep)> {
    let cams_all = CameraKind::ALL.to_vec();
    let mut out = Vec::new();
    let sweep;
    match name {
        "fig6" | "maps" => {
            sweep = Sweep::None;
            for env in 0..envs {
                for &camera in &cams_all {
                    out.push(Scenario {
                        env,
                        camera,
                        targets: 50,
                        speed_ratio: 0.5,
                    });
                }
            }
        }
        "fig7" => {
            sweep = Sweep::None;
            for env in 0..envs {
                for camera in [CameraKind::MtrNoGhost, CameraKind::Mtr] {
                    out.push(Scenario {
                        env,
                        camera,
                        targets: 50,
                        speed_ratio: 0.5,
                    });
                }
            }
        }
        "fig8a" => {
            sweep = Sweep::Targets;
            let counts: Vec<u32> = if quick {
                vec![10, 50, 100]
            } else {
                (1..=10).map(|i| i * 10).collect()
            };
            for env in 0..envs {
                for &targets in &counts {
                    for &camera in &cams_all {
                        out.push(Scenario {
                            env,
                            camera,
                            targets,
                            speed_ratio: 0.5,
                        });
                    }
                }
            }
        }
        "fig8b" => {
            sweep = Sweep::Speed;
            let ratios: Vec<f32> = if quick {
                vec![0.5, 1.0, 2.0]
            } else {
                vec![0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0]
            };
            for env in 0..envs {
                for &speed_ratio in &ratios {
                    for &camera in &cams_all {
                        out.push(Scenario {
                            env,
                            camera,
                            targets: 50,
                            speed_ratio,
                        });
                    }
                }
            }
        }
        _ => return None,
    }
    Some((out, sweep))
}

/// The data points of `scenarios` with the cameras `cams` instead of the
/// preset's (each data point — environment, target count, speed ratio — in
/// its first-seen order, the cameras in table order: the paper's, then the
/// oracle). Empty `cams` keeps `scenarios` as they are. This is how
/// `--cameras` both narrows a preset and adds a camera it does not hold
/// (the oracle).
pub fn select_cameras(scenarios: Vec<Scenario>, cams: &[CameraKind]) -> Vec<Scenario> {
    if cams.is_empty() {
        return scenarios;
    }
    let rank = |c: &CameraKind| {
        CameraKind::ALL
            .iter()
            .position(|a| a == c)
            .unwrap_or(CameraKind::ALL.len())
    };
    let mut cams: Vec<CameraKind> = cams.to_vec();
    cams.sort_by_key(|c| rank(c));
    cams.dedup();
    let mut points: Vec<(usize, u32, f32)> = Vec::new();
    for s in &scenarios {
        let p = (s.env, s.targets, s.speed_ratio);
        if !points.contains(&p) {
            points.push(p);
        }
    }
    let mut out = Vec::new();
    for (env, targets, speed_ratio) in points {
        for &camera in &cams {
            out.push(Scenario {
                env,
                camera,
                targets,
                speed_ratio,
            });
        }
    }
    out
}

/// The data points of `scenarios` whose target count is in `targets` and
/// whose speed ratio is in `ratios` (an empty list keeps every value), in
/// their order. Every run's seed depends on the environment and the run
/// index only, so a narrowed sweep faces the very flocks of the whole one
/// and its rows are the whole sweep's rows. A value that is no data point
/// of the preset is an error that lists the preset's values.
pub fn select_points(
    scenarios: Vec<Scenario>,
    targets: &[u32],
    ratios: &[f32],
) -> Result<Vec<Scenario>, String> {
    fn values<T: PartialEq + Copy>(s: &[Scenario], f: impl Fn(&Scenario) -> T) -> Vec<T> {
        let mut v = Vec::new();
        for x in s.iter().map(f) {
            if !v.contains(&x) {
                v.push(x);
            }
        }
        v
    }
    let have_t = values(&scenarios, |s| s.targets);
    let have_r = values(&scenarios, |s| s.speed_ratio);
    let list = |v: Vec<String>| v.join(", ");
    if let Some(t) = targets.iter().find(|t| !have_t.contains(t)) {
        return Err(format!(
            "--targets {t}: not a data point of this experiment (target counts: {})",
            list(have_t.iter().map(|x| x.to_string()).collect())
        ));
    }
    if let Some(r) = ratios.iter().find(|r| !have_r.contains(r)) {
        return Err(format!(
            "--speed-ratios {r}: not a data point of this experiment (speed ratios: {})",
            list(have_r.iter().map(|x| x.to_string()).collect())
        ));
    }
    Ok(scenarios
        .into_iter()
        .filter(|s| {
            (targets.is_empty() || targets.contains(&s.targets))
                && (ratios.is_empty() || ratios.contains(&s.speed_ratio))
        })
        .collect())
}

/// One table row.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    pub env: String,
    pub camera: String,
    pub targets: u32,
    pub speed_ratio: f32,
    pub runs: u32,
    pub steps: u32,
    /// Mean over runs of the normalized visibility.
    pub visibility_mean: f64,
    /// Sample standard deviation over runs.
    pub visibility_std: f64,
    /// Median planning time per step over all steps of all runs. [Unit: µs]
    pub plan_us_median: f64,
    /// 99th percentile of the planning time per step. [Unit: µs]
    pub plan_us_p99: f64,
    /// Median planning time over the steps where the camera saw at least
    /// one target (cameras that see nothing just stay, which costs ~0). [Unit: µs]
    pub plan_us_median_seen: f64,
    /// Fraction of steps where the camera saw at least one target.
    pub seen_step_fraction: f64,
    /// Mean camera distance per step. [Unit: world units / step]
    pub distance_per_step: f64,
    /// Camera moves the simulator corrected, over all runs.
    pub violations: u64,
    /// Mean flock goals reached per run.
    pub goals_per_run: f64,
    /// Share of steps with no target in view, all runs pooled (`crate::loss`).
    pub blind_step_fraction: f64,
    /// Mean over runs of the longest streak with nothing in view. [Unit: steps]
    pub longest_blind_steps: f64,
    /// Median steps from losing every target to seeing one again; NaN when
    /// it never happened. [Unit: steps]
    pub reacquire_steps_median: f64,
    /// Runs whose last 1,000 steps (or last tenth, if shorter) saw nothing;
    /// `None` when unknown (a CSV written before the column existed).
    pub runs_lost: Option<u32>,
    /// 95th percentile of the camera's change of velocity per step.
    /// [Unit: world units / step²]
    pub camera_accel_p95: f64,
}

/// Errors of an experiment.
#[derive(Debug, thiserror::Error)]
pub enum ExperimentError {
    #[error("map `{env}`: {msg}")]
    Load { env: String, msg: String },
    #[error("map `{env}`: {source}")]
    Run { env: String, source: RunError },
    #[error("map `{env}`: camera `{camera}` needs a compiled .mtr map with the runtime planner")]
    NoMtr { env: String, camera: String },
}

fn fnv(s: &str) -> u64 {
    s.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01B3)
    })
}

/// The seed of run `run` in environment `env` (independent of the camera).
pub fn run_seed(seed: u64, env: &str, run: u32) -> u64 {
    Rng::derive(seed ^ fnv(env), run as u64).next_u64()
}

/// Builds a camera of `kind`.
pub fn make_camera<'a>(
    kind: CameraKind,
    loaded: &'a dyn Loaded,
    roadmap: Option<&'a Roadmap>,
    params: &CameraParams,
    sim: &SimParams,
    start: Pose,
    seed: u64,
) -> Option<Box<dyn Camera + 'a>> {
    let env = loaded.env();
    Some(match kind {
        CameraKind::Reactive => Box::new(Reactive::new(env, *params)),
        CameraKind::Io(k) => Box::new(Io::new(env, *params, k, sim.io_candidates, seed)),
        CameraKind::Var => Box::new(Var::new(env, *params, roadmap?)),
        CameraKind::Oracle => Box::new(Oracle::new(env, *params)),
        _ => loaded.mtr_camera(kind, params, start)?,
    })
}

/// Runs one scenario once.
pub fn run_one(
    scene: &dyn Scene,
    roadmap: Option<&Roadmap>,
    sc: &Scenario,
    spec: &ExperimentSpec,
    run_index: u32,
) -> Result<RunResult, ExperimentError> {
    let loaded = scene.load().map_err(|msg| ExperimentError::Load {
        env: scene.name().into(),
        msg,
    })?;
    let cs = loaded.env().cell_size();
    let cam = spec.sim.camera(cs, sc.speed_ratio);
    let cfg = RunConfig {
        flock: FlockParams::new(sc.targets, cam.target_speed),
        camera: cam,
        steps: spec.steps,
        seed: run_seed(spec.seed, scene.name(), run_index),
    };
    let mut missing = false;
    let res = run(
        loaded.env(),
        &cfg,
        |start| match make_camera(
            sc.camera, &*loaded, roadmap, &cam, &spec.sim, start, cfg.seed,
        ) {
            Some(c) => c,
            None => {
                missing = true;
                Box::new(crate::camera::Still)
            }
        },
        None,
    )
    .map_err(|source| ExperimentError::Run {
        env: scene.name().into(),
        source,
    })?;
    if missing {
        return Err(ExperimentError::NoMtr {
            env: scene.name().into(),
            camera: sc.camera.name(),
        });
    }
    Ok(res)
}

/// Builds the VAR roadmap of a scene.
pub fn roadmap_for(
    scene: &dyn Scene,
    sim: &SimParams,
    seed: u64,
) -> Result<Roadmap, ExperimentError> {
    let loaded = scene.load().map_err(|msg| ExperimentError::Load {
        env: scene.name().into(),
        msg,
    })?;
    let cs = loaded.env().cell_size();
    let mut p = sim.roadmap;
    p.max_range *= cs;
    Ok(Roadmap::new(loaded.env(), p, seed ^ fnv(scene.name())))
}

/// What the aggregation keeps of one run: visibility, distance per step,
/// planning-time histograms (all steps; steps with a target seen),
/// violations, goals reached, loss figures.
type RunSummary = (f64, f64, TimeHist, TimeHist, u32, u32, RunLoss);

/// Runs every scenario `spec.runs` times in parallel and aggregates rows.
/// `progress(done, total)` is called after each run.
pub fn run_experiment(
    scenes: &[&dyn Scene],
    spec: &ExperimentSpec,
    progress: &(dyn Fn(u64, u64) + Sync),
) -> Result<Vec<Row>, ExperimentError> {
    let need_var: Vec<bool> = (0..scenes.len())
        .map(|e| {
            spec.scenarios
                .iter()
                .any(|s| s.env == e && s.camera == CameraKind::Var)
        })
        .collect();
    let roadmaps: Vec<Option<Roadmap>> = (0..scenes.len())
        .into_par_iter()
        .map(|e| {
            if need_var[e] {
                roadmap_for(scenes[e], &spec.sim, spec.seed).map(Some)
            } else {
                Ok(None)
            }
        })
        .collect::<Result<_, _>>()?;
    let jobs: Vec<(usize, u32)> = (0..spec.scenarios.len())
        .flat_map(|s| (0..spec.runs).map(move |r| (s, r)))
        .collect();
    let total = jobs.len() as u64;
    let done = AtomicU64::new(0);
    progress(0, total);
    let results: Vec<Result<RunSummary, ExperimentError>> = jobs
        .par_iter()
        .map(|&(s, r)| {
            let sc = &spec.scenarios[s];
            let res = run_one(scenes[sc.env], roadmaps[sc.env].as_ref(), sc, spec, r)?;
            let mut h = TimeHist::default();
            let mut hs = TimeHist::default();
            for (&t, &n) in res.plan_ns.iter().zip(&res.seen_counts) {
                h.add(t);
                if n > 0 {
                    hs.add(t);
                }
            }
            let d = done.fetch_add(1, Ordering::Relaxed) + 1;
            progress(d, total);
            Ok((
                res.visibility,
                res.distance_per_step,
                h,
                hs,
                res.violations,
                res.goals_reached,
                res.loss,
            ))
        })
        .collect();
    let mut rows = Vec::with_capacity(spec.scenarios.len());
    let mut it = results.into_iter();
    for sc in &spec.scenarios {
        let mut vis = Vec::new();
        let mut dist = Vec::new();
        let mut hist = TimeHist::default();
        let mut hist_seen = TimeHist::default();
        let mut viol = 0u64;
        let mut goals = 0u64;
        let mut losses = Vec::with_capacity(spec.runs as usize);
        for _ in 0..spec.runs {
            let (v, d, h, hs, x, g, l) = it.next().expect("one result per job")?;
            losses.push(l);
            hist_seen.merge(&hs);
            vis.push(v);
            dist.push(d);
            hist.merge(&h);
            viol += x as u64;
            goals += g as u64;
        }
        let (m, sd) = mean_std(&vis);
        let loss = LossSummary::of(&losses);
        rows.push(Row {
            env: scenes[sc.env].name().into(),
            camera: sc.camera.name(),
            targets: sc.targets,
            speed_ratio: sc.speed_ratio,
            runs: spec.runs,
            steps: spec.steps,
            visibility_mean: m,
            visibility_std: sd,
            plan_us_median: hist.quantile_us(0.5),
            plan_us_p99: hist.quantile_us(0.99),
            plan_us_median_seen: hist_seen.quantile_us(0.5),
            seen_step_fraction: hist_seen.len() as f64 / hist.len().max(1) as f64,
            distance_per_step: mean_std(&dist).0,
            violations: viol,
            goals_per_run: goals as f64 / spec.runs.max(1) as f64,
            blind_step_fraction: loss.blind_step_fraction,
            longest_blind_steps: loss.longest_blind_steps,
            reacquire_steps_median: loss.reacquire_steps_median.unwrap_or(f64::NAN),
            runs_lost: Some(loss.runs_lost),
            camera_accel_p95: loss.camera_accel_p95,
        });
    }
    Ok(rows)
}

/// A [`GridEnv`](crate::env::GridEnv) as a scene (no MTR cameras): for tests.
#[derive(Debug)]
pub struct GridScene {
    pub name: String,
    pub env: crate::env::GridEnv,
}

impl Loaded for crate::env::GridEnv {
    fn env(&self) -> &dyn Env {
        self
    }
    fn mtr_camera(&self, _: CameraKind, _: &CameraParams, _: Pose) -> Option<Box<dyn Camera + '_>> {
        None
    }
}

impl Scene for GridScene {
    fn name(&self) -> &str {
        &self.name
    }
    fn load(&self) -> Result<Box<dyn Loaded + '_>, String> {
        Ok(Box::new(self.env.clone()))
    }
}
