//! Where on its path each switch slot's intervals lie, coarsely, so the
//! bound that stops a switch slot's greedy can weigh each part of the path
//! on its own.
//!
//! **In:** the lookup pass's entries for the switch slots (and, during the
//! probe steps, for every neighbour). **Out:** per switch slot and step,
//! how many targets' entries touch each of the path's [`PARTS`] equal
//! parts ([`Cover::row`]).
//!
//! Why: a step of a switch slot's greedy scores the targets whose interval
//! holds the chosen bin, times the stand-off weight there. The targets with
//! an interval at all, times the largest weight anywhere the camera can
//! be, bounds that — but loosely, where the intervals crowd the stretch
//! next to the group (low weight) and the high weight lies where few
//! intervals reach. Counted per part, the bound is the largest of each
//! part's count times the weight's bound on that part.
//!
//! The table lives in the planner's stage scratch (it is only needed from
//! the lookup pass to the switch slots' scoring), so it takes no memory of
//! its own.

use super::{MAX_CAPACITY, MAX_NEIGHBOURS, SLOTS};

/// Equal parts of a path the intervals are counted over.
pub(crate) const PARTS: usize = 8;

/// Per part of the path: targets whose entry touches it.
pub(crate) type Row = [u16; PARTS];

/// One step's counts as they are gathered: a difference array (an entry
/// adds 1 at its first part and takes 1 after its last), so a frame's
/// thousands of entries cost two additions each and only the rows the
/// switch slots' bound reads are summed ([`Cover::row`]). Counts are at
/// most the planner's capacity (≤ 4096), so an `i16` holds every prefix
/// sum and every difference.
type Diff = [i16; PARTS + 1];

const _: () = assert!(
    MAX_CAPACITY <= i16::MAX as usize,
    "a part's count fits an i16"
);

/// The per-part counts of one frame (see the module overview).
#[derive(Clone, Debug)]
pub(crate) struct Cover<const H: usize> {
    /// Slot `c` at step `i`: `[c][i]` (slot 0's rows stay 0).
    slots: [[Diff; H]; SLOTS],
    /// The two probe steps, per neighbour, until the slots are chosen.
    probe: [[Diff; MAX_NEIGHBOURS]; 2],
}

impl<const H: usize> Cover<H> {
    /// All counts 0.
    pub(crate) const ZERO: Self = Cover {
        slots: [[[0; PARTS + 1]; H]; SLOTS],
        probe: [[[0; PARTS + 1]; MAX_NEIGHBOURS]; 2],
    };

    /// Counts one more entry with quantized ends `s..=t` (as the file
    /// stores them) in switch slot `c`'s row at step `i`.
    #[inline]
    pub(crate) fn add(&mut self, c: usize, i: usize, s: u16, t: u16) {
        if let Some(d) = self.slots.get_mut(c).and_then(|r| r.get_mut(i)) {
            add_to(d, s, t);
        }
    }

    /// Counts one more entry `s..=t` (quantized) of neighbour `j` at probe
    /// `p` (0, 1).
    #[inline]
    pub(crate) fn add_probe(&mut self, p: usize, j: usize, s: u16, t: u16) {
        if let Some(d) = self.probe.get_mut(p).and_then(|r| r.get_mut(j)) {
            add_to(d, s, t);
        }
    }

    /// The slots are chosen: neighbour `j`'s row at probe `p` becomes
    /// slot `c`'s at step `i`.
    pub(crate) fn take_probe(&mut self, p: usize, j: usize, c: usize, i: usize) {
        let Some(&d) = self.probe.get(p).and_then(|r| r.get(j)) else {
            return;
        };
        if let Some(dst) = self.slots.get_mut(c).and_then(|r| r.get_mut(i)) {
            *dst = d;
        }
    }

    /// Switch slot `c`'s counts at step `i`; `None` for slot 0 (not
    /// counted) or past the table.
    #[inline]
    pub(crate) fn row(&self, c: usize, i: usize) -> Option<Row> {
        if c == 0 {
            return None;
        }
        let d = self.slots.get(c)?.get(i)?;
        let mut row = [0u16; PARTS];
        let mut run = 0i32;
        for (v, &x) in row.iter_mut().zip(d) {
            run += i32::from(x);
            // Never negative (each entry adds before it takes).
            *v = u16::try_from(run).unwrap_or(0);
        }
        Some(row)
    }

    /// All counts back to 0.
    pub(crate) fn clear(&mut self) {
        *self = Self::ZERO;
    }
}

/// The part holding path parameter `u` (`⌊u·PARTS⌋`, clamped; NaN: 0);
/// the lookup pass computes it from the quantized end
/// ([`part_of_quantized`]).
#[cfg(test)]
fn part_of(u: f32) -> usize {
    // Exact: PARTS is a power of two. `as` saturates (NaN → 0).
    ((u * PARTS as f32) as usize).min(PARTS - 1)
}

/// Part `q`'s parameters, `q/PARTS..=(q + 1)/PARTS` (exact).
#[inline]
pub(crate) fn part_range(q: usize) -> (f32, f32) {
    (q as f32 / PARTS as f32, (q + 1) as f32 / PARTS as f32)
}

const _: () = assert!(PARTS.is_power_of_two(), "parts are exact in f32");

/// The part holding the quantized end `q`: its top three bits, which is
/// `⌊u·PARTS⌋` clamped to the last part for the parameter `u = q / 65535`
/// it stands for (checked for every `q`; `q = 65535`, `u = 1`, is in the
/// last part); no float conversion in the lookup pass.
#[inline]
pub(crate) fn part_of_quantized(q: u16) -> usize {
    usize::from(q >> (16 - PARTS.trailing_zeros()))
}

/// One more entry with quantized ends `s..=t` in `d`: every part from
/// `s`'s to `t`'s. A parameter `u` with `s ≤ u ≤ t` lies in a part
/// counted, since the part is monotone in the parameter. (Wrapping: the
/// counts stay within `i16`, see [`Diff`]; no panic either way.)
#[inline]
fn add_to(d: &mut Diff, s: u16, t: u16) {
    let (a, z) = (part_of_quantized(s), part_of_quantized(t));
    if a <= z && z < PARTS {
        d[a] = d[a].wrapping_add(1);
        d[z + 1] = d[z + 1].wrapping_sub(1);
    }
}

#[cfg(test)]
mod tests {
    //! The parts against counting each parameter's entries directly.
    extern crate std;
    use super::super::test_rng::Rng;
    use super::*;
    use mtr_format::{dequantize, quantize};

    #[test]
    fn the_quantized_part_is_the_part_of_the_parameter() {
        for q in 0..=u16::MAX {
            assert_eq!(part_of_quantized(q), part_of(dequantize(q)), "q = {q}");
        }
    }

    /// Every parameter held by an entry lies in a part that counts it, and
    /// every count is at least the entries holding any parameter of its
    /// part — on random entries, with ends on part boundaries often.
    #[test]
    fn every_held_parameter_is_counted_in_its_part() {
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
        let mut cover = Cover::<4>::ZERO;
        for case in 0..20_000 {
            cover.clear();
            let n = 1 + (rng.next() % 40) as usize;
            let pick = |rng: &mut Rng| match rng.next() % 3 {
                0 => (rng.next() % (PARTS as u64 + 1)) as f32 / PARTS as f32,
                _ => rng.param(),
            };
            // As the file stores them, and as the planner reads them.
            let quantized: std::vec::Vec<(u16, u16)> = (0..n)
                .map(|_| {
                    let (a, b) = (
                        quantize(f64::from(pick(&mut rng))),
                        quantize(f64::from(pick(&mut rng))),
                    );
                    (a.min(b), a.max(b))
                })
                .collect();
            for &(s, t) in &quantized {
                cover.add(1, 2, s, t);
            }
            let entries: std::vec::Vec<(f32, f32)> = quantized
                .iter()
                .map(|&(s, t)| (dequantize(s), dequantize(t)))
                .collect();
            let row = cover.row(1, 2).expect("slot 1, step 2");
            for _ in 0..16 {
                let u = pick(&mut rng);
                let held = entries.iter().filter(|&&(s, t)| s <= u && u <= t).count();
                let q = part_of(u);
                let (lo, hi) = part_range(q);
                assert!(lo <= u && u <= hi, "case {case}: {u} outside part {q}");
                assert!(
                    usize::from(row[q]) >= held,
                    "case {case}: part {q} counts {} but {held} entries hold {u}",
                    row[q]
                );
            }
            // No other slot or step was touched.
            assert!(cover.row(2, 2).is_some_and(|r| r.iter().all(|&v| v == 0)));
            assert!(cover.row(1, 1).is_some_and(|r| r.iter().all(|&v| v == 0)));
            // Exactly the entries touching each part (the reader's bound
            // is as tight as the parts allow).
            for q in 0..PARTS {
                let touching = entries
                    .iter()
                    .filter(|&&(s, t)| part_of(s) <= q && q <= part_of(t))
                    .count();
                assert_eq!(usize::from(row[q]), touching, "case {case}, part {q}");
            }
        }
        assert!(
            cover.row(0, 2).is_none() && cover.row(4, 0).is_none() && cover.row(1, 4).is_none()
        );
    }

    #[test]
    fn a_probe_row_moves_to_its_slot() {
        let mut cover = Cover::<3>::ZERO;
        for _ in 0..4096 {
            cover.add(3, 0, 0, u16::MAX);
        }
        assert_eq!(cover.row(3, 0), Some([4096; PARTS]));
        let q = |u: f64| quantize(u);
        cover.add_probe(1, 5, q(0.3), q(0.3));
        cover.add_probe(1, 5, q(0.0), q(0.2));
        cover.add_probe(0, 5, q(0.9), q(1.0));
        cover.take_probe(1, 5, 2, 2);
        let mut want = [0u16; PARTS];
        want[part_of(0.3)] += 1;
        want[0] += 1;
        want[1] += 1;
        assert_eq!(cover.row(2, 2), Some(want));
        cover.clear();
        assert_eq!(cover.row(3, 0), Some([0; PARTS]));
    }
}
