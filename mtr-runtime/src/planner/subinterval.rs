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
use super::standoff::Standoff;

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
    if !(wlo <= whi) {
        return None;
    }
    let b = BINS as f32;
    // Only the bins whose centres lie in the window can be chosen: clear
    // and scan just those (the window is a few cells wide at camera speed).
    let jlo = libm::floorf(wlo * b - 0.5).clamp(0.0, b - 1.0) as usize;
    let jhi = libm::ceilf(whi * b - 0.5).clamp(0.0, b - 1.0) as usize;
    bins[jlo..=jhi + 1].fill(0);
    let mut any = false;
    for &[s, t] in iv {
        let lo = s.max(wlo);
        let hi = t.min(whi);
        if !(lo <= hi) {
            continue;
        }
        any = true;
        let blo = libm::ceilf(lo * b - 0.5).max(0.0);
        let bhi = libm::floorf(hi * b - 0.5).min(b - 1.0);
        if blo <= bhi {
            bins[blo as usize] += 1;
            bins[bhi as usize + 1] -= 1;
        }
    }
    if !any {
        return None;
    }
    let mut run = 0;
    let mut best: Option<(usize, f32, f32, f32)> = None;
    for j in jlo..=jhi {
        run += bins[j];
        if run <= 0 {
            continue;
        }
        // The weight is at most 1: a bin whose raw count is below the best
        // weighted score cannot win (nor tie), so its weight is not needed.
        if best.is_some_and(|bb| (run as f32) < bb.1) {
            continue;
        }
        let c = (j as f32 + 0.5) / b;
        let w = so.weight(c);
        let score = run as f32 * w;
        let off = (c - prev).abs();
        if best.is_none_or(|bb| score > bb.1 || (score == bb.1 && off < bb.2)) {
            best = Some((j, score, off, w));
        }
    }
    let Some((j, score, _, w)) = best else {
        let &[s, t] = iv.iter().find(|[s, t]| s.max(wlo) <= t.min(whi))?;
        return Some((s.max(wlo), t.min(whi), 1, (s, t)));
    };
    let c = (j as f32 + 0.5) / b;
    let (mut s, mut t) = (0.0f32, 1.0f32);
    for &[a, z] in iv {
        if a <= c && c <= z {
            s = s.max(a);
            t = t.min(z);
        }
    }
    if w < 1.0 || so.weight(s) < 0.9 * w || so.weight(t) < 0.9 * w {
        // Walk out from the chosen centre, one bin at a time, while the
        // weight stays within 0.9 of it (≤ BINS evaluations per side).
        let floor = 0.9 * w;
        let mut lo = c;
        while lo - 1.0 / b >= s && so.weight(lo - 1.0 / b) >= floor {
            lo -= 1.0 / b;
        }
        let mut hi = c;
        while hi + 1.0 / b <= t && so.weight(hi + 1.0 / b) >= floor {
            hi += 1.0 / b;
        }
        s = if lo - 1.0 / b < s { s } else { lo };
        t = if hi + 1.0 / b > t { t } else { hi };
    }
    let cnt = libm::roundf(score).max(1.0) as u32;
    Some((s.max(wlo), t.min(whi), cnt, (s, t)))
}
