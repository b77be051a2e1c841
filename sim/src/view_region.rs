//! The region a camera actually sees: its view cone clipped by the
//! obstacles under the simulator's line of sight ([`Env::line_of_sight`],
//! for a compiled map the runtime's rule, the one every camera is judged
//! by).
//!
//! In: an [`Env`], a pose and a view. Out: a polygon (world units), by ray
//! casting: [`REGION_RAYS_PER_RAD`] rays per radian across the cone (at
//! least 8); along each ray the visible reach is found by bisection
//! ([`REACH_STEPS`] steps, so to `r_far / 2^REACH_STEPS`) between `r_near`
//! and `r_far`. Line of sight along one ray is monotone (a segment that is
//! blocked stays blocked when it is made longer), so bisection is exact up
//! to that resolution. The polygon runs out along the far ends of the rays
//! and back along the near arc; a target inside it (and in range) is seen,
//! up to the angular resolution at the walls.
use crate::env::{Env, Pose, View};
use crate::geom::V2;

/// Rays per radian of the cone (≈ 0.5° apart).
pub const REGION_RAYS_PER_RAD: f32 = 115.0;
/// Bisection steps along each ray.
pub const REACH_STEPS: u32 = 12;

/// The visible reach along the ray of angle `a` from `pose`. [Unit: world units]
fn reach(env: &dyn Env, pose: &Pose, view: &View, a: f32) -> f32 {
    let dir = [a.cos(), a.sin()];
    let at = |d: f32| [pose.pos[0] + d * dir[0], pose.pos[1] + d * dir[1]];
    let near = view.r_near.max(0.0);
    if env.line_of_sight(pose.pos, at(view.r_far)) {
        return view.r_far;
    }
    if !env.line_of_sight(pose.pos, at(near)) {
        return near;
    }
    let (mut lo, mut hi) = (near, view.r_far);
    for _ in 0..REACH_STEPS {
        let m = 0.5 * (lo + hi);
        if env.line_of_sight(pose.pos, at(m)) {
            lo = m;
        } else {
            hi = m;
        }
    }
    lo
}

/// The visible region of a camera at `pose` (module docs), as a closed
/// polygon without the repeated first point. A full-circle view (angle ≥ 2π)
/// gives the far ring only.
pub fn visible_region(env: &dyn Env, pose: &Pose, view: &View) -> Vec<V2> {
    let angle = view.angle.min(core::f32::consts::TAU);
    let rays = ((angle * REGION_RAYS_PER_RAD).ceil() as u32).max(8);
    let a0 = pose.heading - 0.5 * angle;
    let step = angle / rays as f32;
    let mut out = Vec::with_capacity(2 * rays as usize + 2);
    for i in 0..=rays {
        let a = a0 + i as f32 * step;
        let d = reach(env, pose, view, a);
        out.push([pose.pos[0] + d * a.cos(), pose.pos[1] + d * a.sin()]);
    }
    if view.angle < core::f32::consts::TAU {
        let near = view.r_near.max(0.0);
        for i in (0..=rays).rev() {
            let a = a0 + i as f32 * step;
            out.push([pose.pos[0] + near * a.cos(), pose.pos[1] + near * a.sin()]);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::env::GridEnv;

    /// Even–odd point in polygon.
    fn inside(poly: &[V2], p: V2) -> bool {
        let mut c = false;
        for i in 0..poly.len() {
            let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
            if (a[1] > p[1]) != (b[1] > p[1])
                && p[0] < a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0])
            {
                c = !c;
            }
        }
        c
    }

    /// Points well inside the region are seen and points well outside are
    /// not (a wall in front of the camera cuts the cone).
    #[test]
    fn region_agrees_with_sees_away_from_its_edges() {
        let env = GridEnv::from_ascii(&[
            "####################",
            "#..................#",
            "#..................#",
            "#........##........#",
            "#........##........#",
            "#..................#",
            "#..................#",
            "####################",
        ]);
        let pose = Pose {
            pos: [2.5, 4.0],
            heading: 0.0,
        };
        let view = View {
            angle: 1.6,
            r_near: 0.5,
            r_far: 15.0,
        };
        let poly = visible_region(&env, &pose, &view);
        let mut rng = crate::rng::Rng::new(9);
        let (mut agree, mut n, mut behind) = (0, 0, 0);
        for _ in 0..4000 {
            let p = [rng.range(1.0, 19.0), rng.range(1.0, 7.0)];
            if !env.free_at(p) {
                continue;
            }
            // Skip points within half a cell of the region's boundary.
            let near_edge = (0..8).any(|k| {
                let a = k as f32 * core::f32::consts::FRAC_PI_4;
                let q = [p[0] + 0.5 * a.cos(), p[1] + 0.5 * a.sin()];
                inside(&poly, q) != inside(&poly, p)
            });
            if near_edge {
                continue;
            }
            n += 1;
            let s = env.sees(&pose, &view, p);
            agree += usize::from(s == inside(&poly, p));
            behind += usize::from(!s && crate::env::in_cone(&pose, &view, p));
        }
        assert_eq!(agree, n);
        // The pillar casts a shadow inside the cone.
        assert!(behind > 20, "{behind}");
    }
}
