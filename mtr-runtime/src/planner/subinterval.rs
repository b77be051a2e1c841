//! The sub-interval step of the paper's section 6, for one step of one
//! slot.
//!
//! **In:** every target's (range-clipped) interval on the path at that
//! step, the window the camera can reach, the previous choice and the
//! stand-off weight. **Out:** the best sub-interval: the bin centre (of
//! [`BINS`] per path) covered by the highest weighted count, and the exact
//! intersection of the intervals holding it. A difference array makes it
//! O(n + bins in the window).
// `!(a <= b)` is deliberate: it also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use super::BINS;
use super::memory::EMPTY;
use super::standoff::{LANES, Standoff};
use crate::fmath::{max_sel, min_sel};

const _: () = assert!(
    BINS < 1 << 24,
    "bin indices and their ±1 stay exact in f32 and i32"
);

/// The best sub-interval inside window `win` at one step: the bin centre
/// with the highest weighted count — targets whose interval holds it, times
/// the stand-off weight `so` there (ties: nearest `prev`) — and the exact
/// intersection of the intervals containing it, cut where the stand-off
/// weight falls below 0.9× the chosen centre's (so the LP, which pushes
/// the camera to one end, does not push it into the group). Returns the
/// part inside the window `(lo, hi)`, the weighted count (rounded) and the
/// whole sub-interval. When no bin centre is covered (intervals narrower
/// than a bin), the first interval meeting the window counts once.
pub(crate) fn best_subinterval(
    iv: &[[f32; 2]],
    win: (f32, f32),
    prev: f32,
    so: Standoff,
    bins: &mut [i32; BINS + 1],
) -> Option<(f32, f32, u32, (f32, f32))> {
    let (wlo, whi) = win;
    let b = BINS as f32;
    let Some((j, score, w)) = best_bin(iv, win, prev, so, bins)? else {
        let &[s, t] = iv
            .iter()
            .find(|&&[s, t]| max_sel(s, wlo) <= min_sel(t, whi))?;
        return Some((max_sel(s, wlo), min_sel(t, whi), 1, (s, t)));
    };
    let c = bin_centre(j);
    let (mut s, mut t) = (0.0f32, 1.0f32);
    for &[a, z] in iv {
        if a <= c && c <= z {
            s = max_sel(a, s);
            t = min_sel(z, t);
        }
    }
    // The weight against 0.9× the chosen centre's, computed only where the
    // division-free test cannot tell (`Standoff::at_least`).
    let floor = 0.9 * w;
    let falls = |u: f32| !so.at_least(u, floor) && so.weight(u) < floor;
    if w < 1.0 || falls(s) || falls(t) {
        // Walk out from the chosen centre, one bin at a time, while the
        // weight stays within 0.9 of it (≤ BINS evaluations per side).
        let lo = walk(so, c, -1.0 / b, floor, LANE_PASS, |u| u >= s);
        let hi = walk(so, c, 1.0 / b, floor, LANE_PASS, |u| u <= t);
        s = if lo - 1.0 / b < s { s } else { lo };
        t = if hi + 1.0 / b > t { t } else { hi };
    }
    let cnt = round_count(score).max(1);
    Some((max_sel(s, wlo), min_sel(t, whi), cnt, (s, t)))
}

/// From the bin centre `c`, one bin (`step`) at a time while `inside` holds
/// and the weight stays at least `floor`: the last centre reached. The
/// parameters are taken [`LANES`] at a time from a batch's start. With
/// `lanes` the division-free test runs on the whole batch at once (vector
/// lanes where the target has them), else bin by bin, as far as the walk
/// goes (on a scalar core the lanes past the stop are wasted work): the
/// same test per bin either way, so the same stop; the weight is computed
/// where the test cannot tell.
#[inline]
fn walk(
    so: Standoff,
    c: f32,
    step: f32,
    floor: f32,
    lanes: bool,
    inside: impl Fn(f32) -> bool,
) -> f32 {
    // A centre on the sub-interval's edge (about one walk in seven) stops
    // before its first step: no lanes for it. `c + step` is the first
    // lane's parameter, `c + (0 + 1)·step`, to the bit.
    if !inside(c + step) {
        return c;
    }
    let mut at = c;
    loop {
        let from = at;
        let sure = if lanes {
            so.at_least_lanes(from, step, floor)
        } else {
            0
        };
        for k in 0..LANES {
            let u = from + (k as f32 + 1.0) * step;
            if !inside(u) {
                return at;
            }
            let sure_here = if lanes {
                sure >> k & 1 == 1
            } else {
                so.at_least(u, floor)
            };
            if !(sure_here || so.weight(u) >= floor) {
                return at;
            }
            at = u;
        }
    }
}

/// `roundf(x) as u32` (half away from zero; NaN and negatives 0,
/// saturating) for a weighted count, without the library call: below 2²³
/// the fraction `x − ⌊x⌋` is exact in `f32`, above it `x` is an integer.
pub(crate) fn round_count(x: f32) -> u32 {
    if !(x >= 0.0) {
        return 0;
    }
    let t = x as u32;
    if x - t as f32 >= 0.5 {
        t.saturating_add(1)
    } else {
        t
    }
}

/// `⌊x⌋` clamped to `[−1, last + 1]` (NaN: −1), without the library call
/// (the core has no rounding instruction on the baseline x86-64 or on the
/// Cortex-M4F) and without a float clamp (`f32::max` and `min` are
/// library calls on the Cortex-M4F; see [`crate::fmath`]): at or below −1
/// (or NaN) the answer is −1; above it truncation is exact (saturating past
/// `i32::MAX`, where the clamp decides anyway) and one comparison turns it
/// into the floor, which the integer clamp then bounds.
#[inline]
fn floor_in(x: f32, last: i32) -> i32 {
    if !(x > -1.0) {
        return -1;
    }
    let t = x as i32;
    (t - i32::from(t as f32 > x)).min(last + 1)
}

/// `⌈x⌉` clamped to `[−1, last + 1]` (NaN: −1); see [`floor_in`]. The
/// truncation is clamped before the comparison adds one, so it cannot
/// overflow for any `last` below `i32::MAX − 1` (the scan's is `BINS − 1`).
#[inline]
fn ceil_in(x: f32, last: i32) -> i32 {
    if !(x > -1.0) {
        return -1;
    }
    let t = (x as i32).min(last + 1);
    (t + i32::from((t as f32) < x)).min(last + 1)
}

/// Whether [`best_bin`] turns the intervals into bins [`CHUNK`] at a
/// time ([`count_lanes`]) or one by one ([`count_scalar`]): the same
/// counts either way (a unit test checks them against each other). The
/// chunks pay where the target has vector lanes (on the planner bench,
/// *bars* at 50 targets, −2.9 % of `step`'s instructions on x86-64); on a
/// scalar core such as the Cortex-M4F their stores and loads cost more
/// than the branches they remove (+3.5 % of `step`'s instructions in the
/// firmware check, +4.2 % with the lanes' floor and ceiling as well).
const LANE_PASS: bool = cfg!(any(
    target_arch = "x86_64",
    target_arch = "aarch64",
    all(target_arch = "wasm32", target_feature = "simd128")
));

/// Intervals [`count_lanes`] turns into bins at a time.
const CHUNK: usize = 8;

/// Adds every interval of `iv` clipped to the window `(wlo, whi)` (not
/// NaN, `wlo ≤ whi`) to the difference array `bins`: +1 at the first bin
/// whose centre it holds, −1 past the last. Returns whether any interval
/// meets the window at all. One interval at a time.
fn count_scalar(iv: &[[f32; 2]], (wlo, whi): (f32, f32), bins: &mut [i32; BINS + 1]) -> bool {
    let (b, last) = (BINS as f32, BINS as i32 - 1);
    let mut any = false;
    for &[s, t] in iv {
        // `s.max(wlo)` and `t.min(whi)` as selects: the same for a NaN end
        // (the window's end; the window is not NaN here), and where they
        // may differ, the sign of a zero, neither the test nor the bins do.
        let lo = if s > wlo { s } else { wlo };
        let hi = if t < whi { t } else { whi };
        if !(lo <= hi) {
            continue;
        }
        any = true;
        // Bins `blo..=bhi` have their centres in `[lo, hi]`; both lie in
        // `0..BINS` when `blo ≤ bhi`.
        let blo = ceil_in(lo * b - 0.5, last).max(0);
        let bhi = floor_in(hi * b - 0.5, last).min(last);
        if blo <= bhi {
            bins[blo as usize] += 1;
            bins[bhi as usize + 1] -= 1;
        }
    }
    any
}

/// [`count_scalar`] in chunks of [`CHUNK`] intervals: first every
/// interval's bins, with no branch and no float-to-integer conversion
/// ([`floor_lanes`], [`ceil_lanes`]), so the compiler puts them on vector
/// lanes, then the difference array. A short last chunk is padded with
/// [`EMPTY`], which meets no window (`[1, 0]`: clipped, its start is at
/// least 1 and its end at most 0).
fn count_lanes(iv: &[[f32; 2]], (wlo, whi): (f32, f32), bins: &mut [i32; BINS + 1]) -> bool {
    let (b, last) = (BINS as f32, BINS as i32 - 1);
    let mut any = false;
    for chunk in iv.chunks(CHUNK) {
        let mut ends = [EMPTY; CHUNK];
        for (e, &v) in ends.iter_mut().zip(chunk) {
            *e = v;
        }
        let (mut meets, mut blo, mut bhi) = ([false; CHUNK], [0i32; CHUNK], [0i32; CHUNK]);
        let out = meets.iter_mut().zip(blo.iter_mut()).zip(bhi.iter_mut());
        for (&[s, t], ((m, a), z)) in ends.iter().zip(out) {
            let lo = if s > wlo { s } else { wlo };
            let hi = if t < whi { t } else { whi };
            *m = lo <= hi;
            *a = ceil_lanes(lo * b - 0.5, last).max(0);
            *z = floor_lanes(hi * b - 0.5, last).min(last);
        }
        for ((&m, &a), &z) in meets.iter().zip(&blo).zip(&bhi) {
            any |= m;
            // `0 ≤ a ≤ z ≤ BINS − 1`: both places are in the table (said
            // as `get_mut`, since the bounds do not survive the arrays).
            if m && a <= z {
                if let Some(v) = bins.get_mut(a as usize) {
                    *v += 1;
                }
                if let Some(v) = bins.get_mut(z as usize + 1) {
                    *v -= 1;
                }
            }
        }
    }
    any
}

/// [`floor_in`] without a branch or a float-to-integer conversion (the
/// saturating `as` is not put on vector lanes on the baseline x86-64):
/// `x` is clamped first by selects (NaN to −1), the floor of the clamped
/// value is the clamped floor, and [`nearest`] and one comparison give it.
#[inline]
fn floor_lanes(x: f32, last: i32) -> i32 {
    let x = clamp_bins(x, last);
    let (r, rf) = nearest(x);
    r - i32::from(rf > x)
}

/// [`ceil_in`] as [`floor_lanes`] computes the floor.
#[inline]
fn ceil_lanes(x: f32, last: i32) -> i32 {
    let x = clamp_bins(x, last);
    let (r, rf) = nearest(x);
    r + i32::from(rf < x)
}

/// `x` clamped to `[−1, last + 1]`, NaN to −1, by selects (`f32::max` and
/// `min` are library calls on the Cortex-M4F; see [`crate::fmath`]).
/// `last + 1` must be at most 2²² (the scan's is `BINS`).
#[inline]
fn clamp_bins(x: f32, last: i32) -> f32 {
    let top = (last + 1) as f32;
    let x = if x > -1.0 { x } else { -1.0 };
    if x < top { x } else { top }
}

/// The integer nearest `x` (ties to even), as an `i32` and as an `f32`,
/// for `|x| ≤ 2²²`: `x + 1.5·2²³` lies in `[2²³, 2²⁴)`, where the float's
/// unit is 1, so the sum is that integer plus `1.5·2²³` exactly, its bits
/// are the integer plus those of `1.5·2²³`, and subtracting `1.5·2²³`
/// again is exact.
#[inline]
fn nearest(x: f32) -> (i32, f32) {
    const MAGIC: f32 = 12_582_912.0; // 1.5·2²³
    let f = x + MAGIC;
    (
        (f.to_bits() as i32).wrapping_sub(MAGIC.to_bits() as i32),
        f - MAGIC,
    )
}

/// The centre of bin `j` (of [`BINS`] per path), exact in `f32`.
/// [Unit: path parameter]
#[inline]
fn bin_centre(j: usize) -> f32 {
    (j as f32 + 0.5) / BINS as f32
}

/// The first bin in `jlo..=jhi` whose centre lies above `prev` (`jhi + 1`
/// when none does), the same answer as trying the bins in turn from
/// `jlo`, from at most two tries (a NaN `prev` tries them all and gets
/// `jhi + 1`, as before). Bin `j`'s centre is above
/// `prev` when `j + 0.5 > prev·BINS` (the product is exact), so no bin
/// below `⌊prev·BINS⌋` is, and the centres increase: from there (or from
/// `jlo`) the first try that holds is the answer.
#[inline]
fn first_above(prev: f32, jlo: usize, jhi: usize) -> usize {
    let above = |j: usize| bin_centre(j) > prev;
    let guess = floor_in(prev * BINS as f32, BINS as i32 - 1);
    let mut j = guess.max(jlo as i32).min(jhi as i32) as usize;
    while j <= jhi && !above(j) {
        j += 1;
    }
    j
}

/// The winning bin of [`best_subinterval`] inside window `win`: `(index,
/// weighted score, weight)`; `Some(None)` when intervals meet the window but
/// cover no bin centre in it, `None` when none meets it. The winner is the
/// bin with the highest weighted score, then the smallest offset from
/// `prev`, then the smallest index.
pub(crate) fn best_bin(
    iv: &[[f32; 2]],
    win: (f32, f32),
    prev: f32,
    so: Standoff,
    bins: &mut [i32; BINS + 1],
) -> Option<Option<(usize, f32, f32)>> {
    let (wlo, whi) = win;
    if !(wlo <= whi) {
        return None;
    }
    let b = BINS as f32;
    // Only the bins whose centres lie in the window can be chosen: clear
    // and scan just those (the window is a few cells wide at camera speed).
    let last = BINS as i32 - 1;
    let jlo = floor_in(wlo * b - 0.5, last).clamp(0, last) as usize;
    let jhi = ceil_in(whi * b - 0.5, last).clamp(0, last) as usize;
    // `jlo ≤ jhi ≤ BINS − 1` already (the window is not empty); said again
    // where the compiler sees it, so the indices below are in the table by
    // construction and no bound check (nor panic) is left.
    let jhi = jhi.min(BINS - 1);
    let jlo = jlo.min(jhi);
    bins[jlo..=jhi + 1].fill(0);
    let any = if LANE_PASS {
        count_lanes(iv, win, bins)
    } else {
        count_scalar(iv, win, bins)
    };
    if !any {
        return None;
    }
    // Prefix sums in place: `bins[j]` becomes the number of intervals
    // holding bin `j`'s centre; `top` is the most any bin in the window
    // holds, a ceiling on every weighted score (the weight is at most 1).
    let mut run = 0;
    let mut top = 0;
    for v in bins.get_mut(jlo..=jhi).unwrap_or(&mut []) {
        run += *v;
        *v = run;
        top = top.max(run);
    }
    let top = top as f32;
    // Visiting the bins outward from `prev` (offset non-decreasing; on an
    // equal offset the lower bin first) means a later bin must score
    // strictly higher to win, so the scan skips every bin whose raw count is
    // below the best score and stops once the best reaches the ceiling: the
    // same winner as scoring every bin, for a few weight evaluations instead
    // of one per bin.
    let split = first_above(prev, jlo, jhi);
    let (mut left, mut right) = (split, split); // next: left − 1 and right
    let mut best: Option<(usize, f32, f32, f32)> = None;
    // The next bin's offset on each side, recomputed only for the side
    // that moved.
    let off_left = |left: usize| (left > jlo).then(|| (bin_centre(left - 1) - prev).abs());
    let off_right = |right: usize| (right <= jhi).then(|| (bin_centre(right) - prev).abs());
    let (mut l_off, mut r_off) = (off_left(left), off_right(right));
    loop {
        let (j, off) = match (l_off, r_off) {
            (Some(lo), Some(ro)) if lo <= ro => (left - 1, lo),
            (_, Some(ro)) => (right, ro),
            (Some(lo), None) => (left - 1, lo),
            (None, None) => break,
        };
        if j < split {
            left -= 1;
            l_off = off_left(left);
        } else {
            right += 1;
            r_off = off_right(right);
        }
        let run = bins.get(j).copied().unwrap_or(0);
        if run <= 0 {
            continue;
        }
        if let Some(bb) = best {
            if bb.1 >= top {
                break;
            }
            if (run as f32) < bb.1 || so.below(bin_centre(j), run as f32, bb.1) {
                continue;
            }
        }
        let w = so.weight(bin_centre(j));
        let score = run as f32 * w;
        if best.is_none_or(|bb| score > bb.1 || (score == bb.1 && off < bb.2)) {
            best = Some((j, score, off, w));
        }
    }
    Some(best.map(|(j, score, _, w)| (j, score, w)))
}

#[cfg(test)]
mod tests {
    //! The outward scan against scoring every bin (the rule, without any
    //! pruning), and the whole step against cutting one bin at a time with
    //! the computed weight alone: the same bin, score and weight, and the
    //! same sub-interval, bit for bit, on random
    //! intervals, windows, `prev` and groups built to tie often (endpoints
    //! and `prev` on bin centres and bin edges; half the cases without a
    //! stand-off, where every weight is 1).
    extern crate std;
    use super::super::standoff::{GROUP0, Group, LIN0, Lin, Standoff};
    use super::super::test_rng::Rng;
    use super::*;
    use std::vec::Vec;

    /// Counts each bin centre's intervals directly and scores every bin in
    /// the window in index order, keeping the first best by score, then by
    /// a strictly smaller offset.
    fn every_bin(
        iv: &[[f32; 2]],
        win: (f32, f32),
        prev: f32,
        so: Standoff,
    ) -> Option<Option<(usize, f32, f32)>> {
        let (wlo, whi) = win;
        let b = BINS as f32;
        let clipped: Vec<(f32, f32)> = iv
            .iter()
            .map(|&[s, t]| (s.max(wlo), t.min(whi)))
            .filter(|(lo, hi)| lo <= hi)
            .collect();
        if clipped.is_empty() {
            return None;
        }
        let jlo = libm::floorf(wlo * b - 0.5).max(0.0).min(b - 1.0) as usize;
        let jhi = libm::ceilf(whi * b - 0.5).max(0.0).min(b - 1.0) as usize;
        let mut best: Option<(usize, f32, f32, f32)> = None;
        for j in jlo..=jhi {
            // Bin j is held when j lies in [ceil(lo·B − ½), floor(hi·B − ½)].
            let held = clipped
                .iter()
                .filter(|(lo, hi)| {
                    let (blo, bhi) = (libm::ceilf(lo * b - 0.5), libm::floorf(hi * b - 0.5));
                    blo <= j as f32 && j as f32 <= bhi
                })
                .count();
            if held == 0 {
                continue;
            }
            let c = (j as f32 + 0.5) / b;
            let w = so.weight(c);
            let score = held as f32 * w;
            let off = (c - prev).abs();
            if best.is_none_or(|bb| score > bb.1 || (score == bb.1 && off < bb.2)) {
                best = Some((j, score, off, w));
            }
        }
        Some(best.map(|(j, score, _, w)| (j, score, w)))
    }

    /// What [`best_subinterval`] returns.
    type Step = (f32, f32, u32, (f32, f32));

    /// [`best_subinterval`] as the rule states it: the bin from scoring
    /// every bin, the cut walked one bin at a time on the computed weight
    /// alone (without the division-free tests or the lanes); and whether
    /// the cut moved an end.
    fn one_bin_at_a_time(
        iv: &[[f32; 2]],
        win: (f32, f32),
        prev: f32,
        so: Standoff,
    ) -> (Option<Step>, bool) {
        let (wlo, whi) = win;
        let b = BINS as f32;
        // The bin from the unpruned scan, the intersection by a filter.
        let (j, score, w) = match every_bin(iv, win, prev, so) {
            None => return (None, false),
            Some(None) => {
                let first = iv.iter().find_map(|&[s, t]| {
                    let (lo, hi) = (s.max(wlo), t.min(whi));
                    (lo <= hi).then_some((lo, hi, 1, (s, t)))
                });
                return (first, false);
            }
            Some(Some(found)) => found,
        };
        let c = (j as f32 + 0.5) / b;
        let (mut s, mut t) = iv
            .iter()
            .filter(|&&[a, z]| a <= c && c <= z)
            .fold((0.0f32, 1.0f32), |(s, t), &[a, z]| (s.max(a), t.min(z)));
        let floor = 0.9 * w;
        let holds = |u: f32| so.weight(u) >= floor;
        let whole = (s, t);
        if w < 1.0 || !holds(s) || !holds(t) {
            let mut lo = c;
            while lo - 1.0 / b >= s && holds(lo - 1.0 / b) {
                lo -= 1.0 / b;
            }
            let mut hi = c;
            while hi + 1.0 / b <= t && holds(hi + 1.0 / b) {
                hi += 1.0 / b;
            }
            s = if lo - 1.0 / b < s { s } else { lo };
            t = if hi + 1.0 / b > t { t } else { hi };
        }
        let cnt = round_count(score).max(1);
        (Some((s.max(wlo), t.min(whi), cnt, (s, t))), (s, t) != whole)
    }

    /// The library's floor and ceiling, clamped as the scan clamps.
    fn clamped(x: f32, last: i32) -> (i32, i32) {
        let lo = libm::floorf(x).max(-1.0).min(last as f32 + 1.0) as i32;
        let hi = libm::ceilf(x).max(-1.0).min(last as f32 + 1.0) as i32;
        (lo, hi)
    }

    /// The stand-off of a group of ten near a straight path through
    /// (50, 50), of random length, spread and cone: the cases the scan and
    /// the cut walk are tested on.
    fn group_standoff(rng: &mut Rng) -> Standoff {
        let len = 20.0 + 200.0 * rng.f();
        let lin = Lin {
            f: rng.f(),
            p: [50.0, 50.0],
            tau: [0.6, 0.8],
            len,
        };
        let v = 1.0 + 30.0 * rng.f();
        let grp = Group {
            c: [50.0 + 40.0 * (rng.f() - 0.5), 50.0 + 40.0 * (rng.f() - 0.5)],
            cov: [v, 0.3 * v * (rng.f() - 0.5), v * (0.2 + rng.f())],
            n: 10,
        };
        Standoff::new(lin, grp, 0.2 + rng.f())
    }

    #[test]
    fn the_walk_stops_alike_with_and_without_lanes() {
        let mut rng = Rng(0x5eed_3a1c);
        let b = BINS as f32;
        let (mut walked, mut weight_stops) = (0u32, 0u32);
        for case in 0..40_000 {
            let so = if case % 8 == 0 {
                Standoff::new(LIN0, GROUP0, 0.0)
            } else {
                group_standoff(&mut rng)
            };
            let c = bin_centre((rng.next() % BINS as u64) as usize);
            let (s, t) = (c - rng.f() * 0.6, c + rng.f() * 0.6);
            let floor = 0.9 * so.weight(c);
            for step in [-1.0 / b, 1.0 / b] {
                let inside = |u: f32| s <= u && u <= t;
                let with = walk(so, c, step, floor, true, inside);
                let without = walk(so, c, step, floor, false, inside);
                assert_eq!(
                    with.to_bits(),
                    without.to_bits(),
                    "case {case}, step {step}"
                );
                walked += u32::from(with != c);
                let next = with + step;
                weight_stops += u32::from(inside(next) && with != c);
            }
        }
        assert!(
            walked > 20_000 && weight_stops > 5_000,
            "{walked} {weight_stops}"
        );
    }

    #[test]
    fn first_above_is_the_first_bin_tried_in_turn() {
        let b = BINS as f32;
        let mut rng = Rng(0x5eed_ab0e);
        let mut prevs: Vec<f32> = std::vec![
            f32::NAN,
            f32::INFINITY,
            f32::NEG_INFINITY,
            -0.0,
            0.0,
            -1.0,
            2.0,
            1.0,
        ];
        // Every bin centre and edge, and the floats either side of each.
        for k in 0..=2 * BINS as u32 {
            let x = k as f32 * 0.5 / b;
            prevs.extend([
                x,
                f32::from_bits(x.to_bits() + 1),
                f32::from_bits(x.to_bits().wrapping_sub(1)),
            ]);
        }
        for _ in 0..20_000 {
            prevs.push(rng.param());
        }
        let mut tried = 0;
        for &prev in &prevs {
            for _ in 0..8 {
                let (a, z) = (rng.next() % BINS as u64, rng.next() % BINS as u64);
                let (jlo, jhi) = (a.min(z) as usize, a.max(z) as usize);
                let want = (jlo..=jhi)
                    .find(|&j| (j as f32 + 0.5) / b > prev)
                    .unwrap_or(jhi + 1);
                assert_eq!(
                    first_above(prev, jlo, jhi),
                    want,
                    "prev {prev:e}, {jlo}..={jhi}"
                );
                tried += 1;
            }
        }
        assert!(tried > 20_000);
    }

    #[test]
    fn floor_in_and_ceil_in_are_the_library_s_clamped() {
        let last = BINS as i32 - 1;
        let mut rng = Rng(0x5eed_f100);
        let mut xs: Vec<f32> = std::vec![
            f32::NAN,
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::MAX,
            f32::MIN,
            0.0,
            -0.0,
            f32::MIN_POSITIVE,
            -f32::MIN_POSITIVE,
            1e-30,
            -1e-30,
        ];
        // Every integer and half-integer near the range, and the floats
        // just either side of each (where truncation and floor part).
        for k in -4..=(2 * BINS as i32 + 8) {
            let x = k as f32 * 0.5 - 1.0;
            xs.extend([
                x,
                f32::from_bits(x.to_bits() + 1),
                f32::from_bits(x.to_bits().wrapping_sub(1)),
            ]);
        }
        // What the scan computes: parameters in and around [0, 1], times
        // the bins, less a half.
        for _ in 0..200_000 {
            xs.push(rng.param() * BINS as f32 - 0.5);
            xs.push((rng.param() * 1.2 - 0.1) * BINS as f32 - 0.5);
            xs.push(rng.f() * 400.0 - 200.0);
        }
        for x in xs {
            let (lo, hi) = clamped(x, last);
            // NaN: the library gives NaN, which `max` turns into −1.
            assert_eq!(floor_in(x, last), lo, "floor of {x:e}");
            assert_eq!(ceil_in(x, last), hi, "ceil of {x:e}");
            assert_eq!(floor_lanes(x, last), lo, "lanes' floor of {x:e}");
            assert_eq!(ceil_lanes(x, last), hi, "lanes' ceil of {x:e}");
        }
    }

    #[test]
    fn the_lane_pass_counts_what_the_scalar_pass_counts() {
        let mut rng = Rng(0x5eed_1a4e);
        // Ends in and around the path, on bin centres and edges, and the
        // odd ones: NaN, infinities, an empty interval.
        let end = |rng: &mut Rng| match rng.next() % 8 {
            0 => [f32::NAN, f32::INFINITY, f32::NEG_INFINITY, -0.0, 1.0, 0.0]
                [(rng.next() % 6) as usize],
            1 => (rng.next() % (2 * BINS as u64 + 1)) as f32 * 0.5 / BINS as f32,
            2 => rng.f() * 3.0 - 1.0,
            _ => rng.param(),
        };
        let (mut met, mut counted) = (0, 0);
        for case in 0..40_000 {
            let n = (rng.next() % 41) as usize;
            let iv: Vec<[f32; 2]> = (0..n)
                .map(|_| {
                    if rng.next().is_multiple_of(10) {
                        EMPTY
                    } else {
                        let (a, z) = (end(&mut rng), end(&mut rng));
                        if rng.next().is_multiple_of(4) {
                            [a, z]
                        } else {
                            [a.min(z), a.max(z)]
                        }
                    }
                })
                .collect();
            let (a, z) = (end(&mut rng), end(&mut rng));
            if a.is_nan() || z.is_nan() {
                continue;
            }
            let win = (a.min(z), a.max(z));
            let (mut scalar, mut lanes) = ([0i32; BINS + 1], [0i32; BINS + 1]);
            let want = count_scalar(&iv, win, &mut scalar);
            let got = count_lanes(&iv, win, &mut lanes);
            assert_eq!(got, want, "case {case}: {iv:?} window {win:?}");
            assert_eq!(lanes, scalar, "case {case}: {iv:?} window {win:?}");
            met += usize::from(want);
            counted += usize::from(scalar.iter().any(|&v| v != 0));
        }
        assert!(met > 20_000 && counted > 15_000, "{met} {counted}");
    }

    #[test]
    fn round_count_is_roundf() {
        let mut rng = Rng(0x1234_5678_9abc_def0);
        let mut xs: Vec<f32> = std::vec![
            0.0,
            -0.0,
            0.5,
            1.5,
            2.5,
            0.49999997,
            0.50000006,
            8388607.5,
            8388608.0,
            16777217.0,
            4294967040.0,
            4294967296.0,
            1e30,
            f32::INFINITY,
            -1.0,
            f32::NAN,
            f32::MIN_POSITIVE,
        ];
        for _ in 0..200_000 {
            let bits = rng.next() as u32;
            let x = f32::from_bits(bits);
            xs.push(x);
            // Exact halves, where the rounding direction matters.
            xs.push((rng.next() % (1 << 23)) as f32 + 0.5);
            xs.push(((rng.next() % 4000) as f32 + 0.5) * 0.25);
        }
        for x in xs {
            assert_eq!(
                round_count(x),
                libm::roundf(x) as u32,
                "{x:e} ({:#x})",
                x.to_bits()
            );
        }
    }

    #[test]
    fn outward_scan_picks_what_scoring_every_bin_picks() {
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
        let mut bins = [0i32; BINS + 1];
        let (mut winners, mut standoff_winners, mut cuts) = (0, 0, 0u32);
        for case in 0..40_000 {
            let n = (rng.next() % 40) as usize;
            let iv: Vec<[f32; 2]> = (0..n)
                .map(|_| {
                    let (a, z) = (rng.param(), rng.param());
                    [a.min(z), a.max(z)]
                })
                .collect();
            let (a, z) = (rng.param(), rng.param());
            // Windows from a few bins wide (camera speed) to the whole path.
            let win = if case % 3 == 0 {
                (a.min(z), a.max(z))
            } else {
                let w = 0.05 * rng.f();
                ((a - w).max(0.0), (a + w).min(1.0))
            };
            let prev = if case % 5 == 0 {
                rng.param()
            } else {
                0.5 * (win.0 + win.1)
            };
            let so = if case % 2 == 0 {
                Standoff::new(LIN0, GROUP0, 0.0)
            } else {
                group_standoff(&mut rng)
            };
            let got = best_bin(&iv, win, prev, so, &mut bins);
            let want = every_bin(&iv, win, prev, so);
            assert_eq!(got, want, "case {case}: {iv:?} window {win:?} prev {prev}");
            if let Some(Some((_, _, w))) = want {
                winners += 1;
                standoff_winners += usize::from(w < 1.0);
            }
            let step = best_subinterval(&iv, win, prev, so, &mut bins);
            let (rule, cut) = one_bin_at_a_time(&iv, win, prev, so);
            assert_eq!(step, rule, "case {case}: {iv:?} window {win:?} prev {prev}");
            cuts += u32::from(cut);
        }
        // The cases exercise both regimes, and the cut.
        assert!(
            winners > 25_000 && standoff_winners > 2_000 && cuts > 500,
            "{winners} {standoff_winners} {cuts}"
        );
    }
}
