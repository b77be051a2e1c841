//! The simulator's bridge to the runtime: a loaded `.mtr` file as an
//! [`Env`], and the MTR cameras (with and without ghosts, and the
//! unlimited-speed upper bound) as the runtime's `Planner`, used exactly as
//! a game would use it: each step it gets the visible targets and the group
//! size and returns the next pose.
//!
//! In: `.mtr` bytes. Out: [`MtrScene`] (a named map the experiments load
//! per run) and [`MtrCamera`]. Invariant: every answer about the world —
//! occupancy, line of sight, the seen test — comes from `mtr_runtime`'s
//! public API, so the cameras are judged by the same rule the planner uses.
use crate::camera::{Camera, CameraParams, Observation};
use crate::env::{Env, Pose, View};
use crate::experiment::{CameraKind, Loaded, Scene};
use crate::geom::V2;
use mtr_runtime::{CameraPose, MtrMap, Planner, PlannerConfig, TargetObs};

/// Most targets plus ghosts a planner tracks (the experiments use ≤ 100 targets;
/// ghosts only fill the group size).
pub const MAX_TARGETS: usize = 128;
/// Longest planning horizon (the paper and the experiments use 20).
pub const MAX_HORIZON: usize = 24;

fn rt_view(v: &View) -> mtr_runtime::View {
    mtr_runtime::View {
        angle: v.angle,
        r_near: v.r_near,
        r_far: v.r_far,
    }
}

/// A loaded `.mtr` map.
#[derive(Clone, Copy, Debug)]
pub struct MtrEnv<'a> {
    /// The runtime's view of the file.
    pub map: MtrMap<'a>,
}

impl Env for MtrEnv<'_> {
    fn width(&self) -> u32 {
        self.map.width()
    }
    fn height(&self) -> u32 {
        self.map.height()
    }
    fn cell_size(&self) -> f32 {
        self.map.cell_size()
    }
    fn origin(&self) -> V2 {
        self.map.origin()
    }
    fn is_free(&self, cell: u32) -> bool {
        self.map.is_free(cell)
    }
    fn line_of_sight(&self, a: V2, b: V2) -> bool {
        self.map.line_of_sight(a, b)
    }
    fn sees(&self, cam: &Pose, view: &View, p: V2) -> bool {
        mtr_runtime::sees(
            &self.map,
            &CameraPose {
                pos: cam.pos,
                heading: cam.heading,
            },
            &rt_view(view),
            p,
        )
    }
    fn in_view(&self, cam: &Pose, view: &View, p: V2) -> bool {
        mtr_runtime::camera::in_view_cone(
            &CameraPose {
                pos: cam.pos,
                heading: cam.heading,
            },
            &rt_view(view),
            p,
        )
    }
    fn cell_at(&self, p: V2) -> Option<u32> {
        self.map.cell_at(p)
    }
    fn cell_center(&self, cell: u32) -> V2 {
        self.map.cell_center(cell)
    }
}

/// An MTR camera: the runtime planner.
pub struct MtrCamera<'m> {
    map: MtrMap<'m>,
    planner: Box<Planner<'m, MAX_TARGETS, MAX_HORIZON>>,
    kind: CameraKind,
    obs: Vec<TargetObs>,
}

impl core::fmt::Debug for MtrCamera<'_> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("MtrCamera")
            .field("kind", &self.kind)
            .finish()
    }
}

impl<'m> MtrCamera<'m> {
    /// The planner configuration for a camera kind (horizon 20, Δt = 1 step).
    pub fn config(kind: CameraKind, p: &CameraParams) -> PlannerConfig {
        PlannerConfig {
            horizon: 20,
            dt: 1.0,
            camera_speed: p.speed,
            target_speed: p.target_speed,
            view: rt_view(&p.view),
            ghosts: kind != CameraKind::MtrNoGhost,
            unlimited_speed: kind == CameraKind::Upper,
            standoff: p.mtr_standoff,
            search: kind != CameraKind::MtrNoSearch,
        }
    }

    /// A camera of `kind` (`Mtr`, `MtrNoGhost`, `MtrNoSearch` or `Upper`) starting at `start`.
    pub fn new(map: MtrMap<'m>, kind: CameraKind, p: &CameraParams, start: Pose) -> Self {
        let cfg = Self::config(kind, p);
        let planner = Box::new(Planner::new(
            map,
            cfg,
            CameraPose {
                pos: start.pos,
                heading: start.heading,
            },
        ));
        MtrCamera {
            map,
            planner,
            kind,
            obs: Vec::with_capacity(MAX_TARGETS),
        }
    }
}

impl Camera for MtrCamera<'_> {
    fn name(&self) -> String {
        self.kind.name()
    }
    fn step(&mut self, o: &Observation<'_>) -> Pose {
        self.obs.clear();
        self.obs
            .extend(o.seen.iter().take(MAX_TARGETS).map(|s| TargetObs {
                pos: s.pos,
                vel: s.vel,
            }));
        let out = self.planner.step(&self.obs, o.group_size);
        Pose {
            pos: out.pose.pos,
            heading: out.pose.heading,
        }
    }
    fn ghosts(&self) -> Vec<V2> {
        self.planner.ghosts().to_vec()
    }
    fn support_path(&self) -> Vec<V2> {
        match self.planner.current_mtr() {
            Some(m) => self.map.path_vertices(m).collect(),
            None => Vec::new(),
        }
    }
    fn unlimited(&self) -> bool {
        self.kind == CameraKind::Upper
    }
}

impl Loaded for MtrEnv<'_> {
    fn env(&self) -> &dyn Env {
        self
    }
    fn mtr_camera(
        &self,
        kind: CameraKind,
        params: &CameraParams,
        start: Pose,
    ) -> Option<Box<dyn Camera + '_>> {
        kind.is_mtr().then(|| {
            Box::new(MtrCamera::new(self.map, kind, params, start)) as Box<dyn Camera + '_>
        })
    }
}

/// A named `.mtr` file held in memory.
#[derive(Clone, Debug)]
pub struct MtrScene {
    /// Environment name in the tables.
    pub name: String,
    /// The `.mtr` bytes.
    pub bytes: Vec<u8>,
}

impl MtrScene {
    /// Checks that the bytes load; the loader's error otherwise (the
    /// caller names the file it read them from).
    pub fn new(
        name: impl Into<String>,
        bytes: Vec<u8>,
    ) -> Result<MtrScene, mtr_runtime::LoadError> {
        MtrMap::from_bytes(&bytes)?;
        Ok(MtrScene {
            name: name.into(),
            bytes,
        })
    }
}

impl Scene for MtrScene {
    fn name(&self) -> &str {
        &self.name
    }
    fn load(&self) -> Result<Box<dyn Loaded + '_>, String> {
        let map = MtrMap::from_bytes(&self.bytes)
            .map_err(|e| format!("not a loadable .mtr file: {e}"))?;
        Ok(Box::new(MtrEnv { map }))
    }
}
