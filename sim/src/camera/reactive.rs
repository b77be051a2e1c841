//! The reactive camera (section 9.1): put the visible targets at the centre
//! of the view, from only their current positions. It moves toward the point
//! at the preferred distance from the visible centroid on the line from the
//! camera to the centroid, and looks at the centroid (the heading that puts
//! the most visible targets in the cone). It sees nothing: it stays.
use super::{Camera, CameraParams, Observation, best_heading, move_toward};
use crate::env::{Env, Pose};
use crate::geom::{self, V2};

/// The reactive camera.
pub struct Reactive<'e> {
    env: &'e dyn Env,
    params: CameraParams,
}

impl core::fmt::Debug for Reactive<'_> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Reactive")
            .field("params", &self.params)
            .finish()
    }
}

impl<'e> Reactive<'e> {
    pub fn new(env: &'e dyn Env, params: CameraParams) -> Self {
        Reactive { env, params }
    }
}

impl Camera for Reactive<'_> {
    fn name(&self) -> String {
        "reactive".into()
    }
    fn step(&mut self, obs: &Observation<'_>) -> Pose {
        let pts: Vec<V2> = obs.seen.iter().map(|s| s.pos).collect();
        let Some(c) = geom::centroid(pts.iter().copied()) else {
            return obs.pose;
        };
        let to_c = geom::sub(c, obs.pose.pos);
        let want = if geom::len(to_c) > 1e-6 {
            geom::sub(
                c,
                geom::scale(geom::unit(to_c), self.params.preferred_distance()),
            )
        } else {
            obs.pose.pos
        };
        let pos = move_toward(self.env, obs.pose.pos, want, self.params.speed);
        Pose {
            pos,
            heading: best_heading(pos, &self.params.view, &pts, obs.pose.heading),
        }
    }
}
