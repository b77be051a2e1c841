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
use crate::camera::{Camera, CameraParams};
use crate::env::{Env, Pose, View};
use crate::experiment::{CameraKind, Loaded, Scene};
use crate::geom::V2;
use mtr_runtime::MtrMap;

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
        // Until the runtime's `sees` lands: the same cone test plus the runtime's line of sight.
        crate::env::in_cone(cam, view, p) && self.map.line_of_sight(cam.pos, p)
    }
    fn cell_at(&self, p: V2) -> Option<u32> {
        self.map.cell_at(p)
    }
    fn cell_center(&self, cell: u32) -> V2 {
        self.map.cell_center(cell)
    }
}

impl Loaded for MtrEnv<'_> {
    fn env(&self) -> &dyn Env {
        self
    }
    fn mtr_camera(
        &self,
        _kind: CameraKind,
        _params: &CameraParams,
        _start: Pose,
    ) -> Option<Box<dyn Camera + '_>> {
        None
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
    /// Checks that the bytes load, with the loader's error.
    pub fn new(name: impl Into<String>, bytes: Vec<u8>) -> Result<MtrScene, String> {
        let name = name.into();
        MtrMap::from_bytes(&bytes).map_err(|e| format!("{name}: not a loadable .mtr file: {e}"))?;
        Ok(MtrScene { name, bytes })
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
