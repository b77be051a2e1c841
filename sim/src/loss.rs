//! Loss and smoothness metrics: how often, how long and how for good the
//! camera lost the group, and how jerky it moved.
//!
//! In: per run, the number of targets in view after each step's move (the
//! count the visibility metric sums) and the camera's positions (the start
//! pose, then one per step). Out: a [`RunLoss`] per run, and
//! [`LossSummary`], the five figures of a data point over its runs:
//!
//! * `blind_step_fraction`: steps with no target in view / all steps (all
//!   runs pooled; every run has the same number of steps).
//! * `longest_blind_steps`: mean over runs of each run's longest streak of
//!   consecutive blind steps. [Unit: steps]
//! * `reacquire_steps_median`: median, over every episode of all runs in
//!   which the camera lost every target (a blind step right after a step
//!   with a target in view) and later saw one again, of the number of blind
//!   steps in between. Episodes still blind when the run ends are not
//!   counted (they never reacquired); `None` when there was no such episode.
//!   [Unit: steps]
//! * `runs_lost`: runs whose last [`lost_window`] steps (1,000 steps, or the
//!   last tenth of the run if that is shorter) are all blind.
//! * `camera_accel_p95`: 95th percentile (nearest rank), over every step
//!   from the second on of all runs, of `|v_t − v_{t−1}|` with
//!   `v_t = p_t − p_{t−1}` the camera's displacement in step `t`.
//!   [Unit: world units / step²]

/// The loss figures of one run.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RunLoss {
    /// Steps with no target in view. [Unit: steps]
    pub blind_steps: u32,
    /// Steps of the run. [Unit: steps]
    pub steps: u32,
    /// Longest streak of blind steps. [Unit: steps]
    pub longest_blind: u32,
    /// Length of every loss episode that ended with a target in view again,
    /// in order. [Unit: steps]
    pub reacquire: Vec<u32>,
    /// The last [`lost_window`] steps were all blind.
    pub lost: bool,
    /// `|v_t − v_{t−1}|` for every step from the second on.
    /// [Unit: world units / step²] [Size: steps − 1]
    pub accel: Vec<f32>,
}

/// The tail a run must be blind over to count as lost: 1,000 steps, or
/// the last tenth of a run shorter than 10,000 steps (at least 1).
pub fn lost_window(steps: u32) -> u32 {
    steps.div_ceil(10).clamp(1, 1000)
}

impl RunLoss {
    /// The figures of one run: `visible[t]` targets in view after step
    /// `t + 1`, `positions[0]` the start and `positions[t + 1]` the camera
    /// after step `t + 1` (so `positions.len() == visible.len() + 1`; a
    /// shorter list gives fewer accelerations).
    pub fn of(visible: &[u32], positions: &[[f32; 2]]) -> RunLoss {
        let steps = visible.len() as u32;
        let mut out = RunLoss {
            steps,
            ..RunLoss::default()
        };
        let mut streak = 0u32;
        // Whether the current streak began right after a step with a target
        // in view (a loss) rather than at the start of the run.
        let mut after_seen = false;
        for (t, &n) in visible.iter().enumerate() {
            if n == 0 {
                if streak == 0 {
                    after_seen = t > 0;
                }
                streak += 1;
                out.blind_steps += 1;
                out.longest_blind = out.longest_blind.max(streak);
            } else {
                if streak > 0 && after_seen {
                    out.reacquire.push(streak);
                }
                streak = 0;
            }
        }
        let w = lost_window(steps) as usize;
        out.lost =
            steps > 0 && visible.len() >= w && visible[visible.len() - w..].iter().all(|&n| n == 0);
        let vel: Vec<[f32; 2]> = positions
            .windows(2)
            .map(|p| [p[1][0] - p[0][0], p[1][1] - p[0][1]])
            .collect();
        out.accel = vel
            .windows(2)
            .map(|v| (v[1][0] - v[0][0]).hypot(v[1][1] - v[0][1]))
            .collect();
        out
    }
}

/// The five figures of one data point (module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct LossSummary {
    /// Share of blind steps, all runs pooled.
    pub blind_step_fraction: f64,
    /// Mean over runs of the longest blind streak. [Unit: steps]
    pub longest_blind_steps: f64,
    /// Median length of the loss episodes that ended. [Unit: steps]
    pub reacquire_steps_median: Option<f64>,
    /// Runs blind over their whole last [`lost_window`].
    pub runs_lost: u32,
    /// 95th percentile of the camera's change of velocity per step.
    /// [Unit: world units / step²]
    pub camera_accel_p95: f64,
}

/// The `q`-quantile by nearest rank (`ceil(q·n)`-th smallest); NaN when empty.
fn nearest_rank(mut xs: Vec<f64>, q: f64) -> f64 {
    if xs.is_empty() {
        return f64::NAN;
    }
    xs.sort_unstable_by(f64::total_cmp);
    let k = ((q * xs.len() as f64).ceil() as usize).clamp(1, xs.len());
    xs[k - 1]
}

/// The median (mean of the two middle values for an even count); `None`
/// when empty.
fn median(mut xs: Vec<f64>) -> Option<f64> {
    if xs.is_empty() {
        return None;
    }
    xs.sort_unstable_by(f64::total_cmp);
    let n = xs.len();
    Some(if n % 2 == 1 {
        xs[n / 2]
    } else {
        0.5 * (xs[n / 2 - 1] + xs[n / 2])
    })
}

impl LossSummary {
    /// The summary of a data point's runs.
    pub fn of(runs: &[RunLoss]) -> LossSummary {
        let steps: u64 = runs.iter().map(|r| u64::from(r.steps)).sum();
        let blind: u64 = runs.iter().map(|r| u64::from(r.blind_steps)).sum();
        let longest = if runs.is_empty() {
            f64::NAN
        } else {
            runs.iter().map(|r| f64::from(r.longest_blind)).sum::<f64>() / runs.len() as f64
        };
        LossSummary {
            blind_step_fraction: if steps == 0 {
                f64::NAN
            } else {
                blind as f64 / steps as f64
            },
            longest_blind_steps: longest,
            reacquire_steps_median: median(
                runs.iter()
                    .flat_map(|r| r.reacquire.iter().map(|&x| f64::from(x)))
                    .collect(),
            ),
            runs_lost: runs.iter().filter(|r| r.lost).count() as u32,
            camera_accel_p95: nearest_rank(
                runs.iter()
                    .flat_map(|r| r.accel.iter().map(|&x| f64::from(x)))
                    .collect(),
                0.95,
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A run written by hand: `#` a step with a target in view, `.` blind.
    fn vis(s: &str) -> Vec<u32> {
        s.bytes().map(|b| u32::from(b == b'#')).collect()
    }

    #[test]
    fn streaks_and_reacquisition_by_hand() {
        // Blind from the start for 2 (not a loss: nothing was seen yet),
        // then losses of 3 and 1 steps that end, and 2 blind at the end.
        let v = vis("..##...#.##..");
        let r = RunLoss::of(&v, &[]);
        assert_eq!(r.steps, 13);
        assert_eq!(r.blind_steps, 2 + 3 + 1 + 2);
        assert_eq!(r.longest_blind, 3);
        assert_eq!(r.reacquire, vec![3, 1]);
        // 13 steps: the window is the last ceil(1.3) = 2 steps, both blind.
        assert_eq!(lost_window(13), 2);
        assert!(r.lost);
        let r2 = RunLoss::of(&vis("..##...#.##.#"), &[]);
        assert!(!r2.lost);
        assert_eq!(r2.reacquire, vec![3, 1, 1]);
    }

    #[test]
    fn lost_window_is_a_thousand_steps_or_a_tenth() {
        assert_eq!(lost_window(10_000), 1000);
        assert_eq!(lost_window(40_000), 1000);
        assert_eq!(lost_window(4_000), 400);
        assert_eq!(lost_window(5), 1);
        // Seen at step 9,000 of 10,000, blind for the last 1,000: lost.
        let mut v = vec![1u32; 9_000];
        v.extend(vec![0; 1_000]);
        assert!(RunLoss::of(&v, &[]).lost);
        v[9_000] = 1;
        assert!(!RunLoss::of(&v, &[]).lost);
    }

    #[test]
    fn acceleration_by_hand() {
        // Steps: +1 in x, +1 in x (no change), +1 in y (change √2), stop (1).
        let p = [[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [2.0, 1.0], [2.0, 1.0]];
        let r = RunLoss::of(&[1, 1, 1, 1], &p);
        assert_eq!(r.accel.len(), 3);
        assert_eq!(r.accel[0], 0.0);
        assert!((r.accel[1] - 2f32.sqrt()).abs() < 1e-6);
        assert_eq!(r.accel[2], 1.0);
    }

    #[test]
    fn summary_by_hand() {
        // Run a: 10 steps, blind 4 (streaks 1 and 3, both reacquired);
        // run b: 10 steps, blind 5 at the end (lost: window 1 step).
        let a = RunLoss::of(&vis("#.##...###"), &[]);
        let b = RunLoss::of(&vis("#####....."), &[]);
        let s = LossSummary::of(&[a.clone(), b.clone()]);
        assert_eq!(s.blind_step_fraction, 9.0 / 20.0);
        assert_eq!(s.longest_blind_steps, (3.0 + 5.0) / 2.0);
        assert_eq!(s.reacquire_steps_median, Some(2.0)); // median of {1, 3}
        assert_eq!(s.runs_lost, 1);
        // Never reacquired anywhere: empty.
        assert_eq!(LossSummary::of(&[b]).reacquire_steps_median, None);
        // p95 by nearest rank of 1..=20: the 19th value.
        let c = RunLoss {
            accel: (1..=20).map(|x| x as f32).collect(),
            steps: 21,
            ..RunLoss::default()
        };
        assert_eq!(LossSummary::of(&[c]).camera_accel_p95, 19.0);
    }
}
