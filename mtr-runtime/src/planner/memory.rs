//! Where the planner's per-target tables live.
//!
//! The planner's state splits in two. What grows with the horizon only
//! (plan, sub-intervals, the LP, the route search) is inline in the
//! planner value. What grows with the number of targets — positions,
//! velocities, predicted cells, the interval table — is a `Work`: a set
//! of slices that either borrow fixed arrays inside a [`crate::Planner`]
//! (capacities `N`, `H` as const generics: `Store`) or are carved out of
//! memory the caller provides to a [`crate::BufPlanner`] (capacities set at
//! creation; [`PlannerLayout`] says how much). Both run the same code
//! (`Core`), so they give the same poses for the same inputs.
//!
//! Layout of the caller's memory, in this order, every table 4-byte
//! aligned and unpadded (`cap` target slots, `h` steps):
//!
//! | table | element | count | bytes |
//! |---|---|---|---|
//! | predicted cell of target k at step i (`k·h + i`), as column and row (`pack_cell`) | `u32` | cap·h | 4·cap·h |
//! | slot 0's interval of target k at step i (`i·cap + k`) | `[f32; 2]` | cap·h | 8·cap·h |
//! | positions, velocities, next positions, one step of another slot's intervals | `[f32; 2]` | 4·cap | 32·cap |
//! | heading angles | `f32` | cap | 4·cap |
//! | which switch slots have an entry for target k, per step (`SwitchMask`) | `[u32; 2]` | cap | 8·cap |
//!
//! so `bytes = cap·(12·h + 44)`: 72,704 B for 256 targets at h = 20.

use super::SLOTS;
use zerocopy::{FromBytes, IntoBytes, KnownLayout};

/// Most steps a [`crate::BufPlanner`] plans (its inline part is sized for this).
pub const MAX_HORIZON: usize = 20;
/// Most target slots (visible + ghosts) of a [`crate::BufPlanner`].
pub const MAX_CAPACITY: usize = 4096;

/// A predicted cell as the table holds it: column `c` in the low 16 bits,
/// row `r` in the high ones. The format's sides are at most 2¹⁶ cells and
/// not both 2¹⁶ (their product fits a `u32`), so `c`, `r` < 2¹⁶ and no
/// cell packs to `u32::MAX`, which marks "off the map". Kept as column and
/// row rather than the cell index so its centre, which the group's
/// statistics and the range clipping need for every target and step,
/// takes no division; the index is one multiply away.
#[inline]
pub(crate) fn pack_cell(c: u32, r: u32) -> u32 {
    (c & 0xFFFF) | r << 16
}

/// The column and row [`pack_cell`] packed (`None` for `u32::MAX`).
#[inline]
pub(crate) fn unpack_cell(p: u32) -> Option<(u32, u32)> {
    (p != u32::MAX).then_some((p & 0xFFFF, p >> 16))
}

/// An interval that holds nothing (`s > t`).
pub(crate) const EMPTY: [f32; 2] = [1.0, 0.0];

/// Steps of a target's switch-slot mask: bit `(c − 1)·MASK_STEPS + i` of
/// its two words says whether its predicted cell at step `i` has an entry
/// for switch slot `c` (1..`SLOTS`); steps from `MASK_STEPS` on are not in the
/// mask (always looked up).
pub(crate) const MASK_STEPS: usize = 21;
const _: () = assert!(
    (SLOTS - 1) * MASK_STEPS <= 64,
    "the switch-slot mask is two words"
);

/// One target's switch-slot mask (see [`MASK_STEPS`]).
pub(crate) type SwitchMask = [u32; 2];

/// The mask's bit for slot `c` (1..`SLOTS`) at step `i`, as (word, bit);
/// `None` where the mask does not hold it.
#[inline]
pub(crate) fn mask_bit(c: usize, i: usize) -> Option<(usize, u32)> {
    if c == 0 || c >= SLOTS || i >= MASK_STEPS {
        return None;
    }
    let b = (c - 1) * MASK_STEPS + i;
    Some((b >> 5, 1 << (b & 31)))
}

/// Memory a [`crate::BufPlanner`] needs for its per-target tables.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PlannerLayout {
    /// Size of the work memory. [Unit: bytes]
    pub bytes: usize,
    /// Alignment its start must have. [Unit: bytes]
    pub align: usize,
}

impl PlannerLayout {
    /// Work memory for `capacity` targets (visible + ghosts) and `horizon`
    /// steps; `None` when `capacity` is 0 or above [`MAX_CAPACITY`], or
    /// `horizon` is not in `1..=MAX_HORIZON`.
    pub const fn new(capacity: usize, horizon: usize) -> Option<PlannerLayout> {
        if capacity == 0 || capacity > MAX_CAPACITY || horizon == 0 || horizon > MAX_HORIZON {
            return None;
        }
        // Bounded above: 4096 · (12 · 20 + 44) < 2^21, no overflow.
        Some(PlannerLayout {
            bytes: capacity * (12 * horizon + 44),
            align: 4,
        })
    }
}

/// Why a [`crate::BufPlanner`] could not be made over the memory given.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BufError {
    /// Capacity 0 or above [`MAX_CAPACITY`].
    BadCapacity,
    /// The memory is smaller than [`PlannerLayout::bytes`]. [Unit: bytes]
    TooSmall {
        /// Bytes needed.
        need: usize,
        /// Bytes given.
        got: usize,
    },
    /// The memory does not start at a multiple of `align` bytes.
    Misaligned {
        /// Alignment needed. [Unit: bytes]
        align: usize,
    },
}

impl core::fmt::Display for BufError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            BufError::BadCapacity => {
                write!(f, "planner capacity must be 1..={MAX_CAPACITY} targets")
            }
            BufError::TooSmall { need, got } => {
                write!(f, "planner memory too small: {got} bytes, {need} needed")
            }
            BufError::Misaligned { align } => {
                write!(f, "planner memory must be aligned to {align} bytes")
            }
        }
    }
}

/// The per-target tables, borrowed (see the module overview).
#[derive(Debug)]
pub(crate) struct Work<'b> {
    /// Target slots (visible + ghosts).
    pub cap: usize,
    /// Steps per target in `cells` (the row stride).
    pub hs: usize,
    /// Positions. [Size: cap] [Unit: world units]
    pub pos: &'b mut [[f32; 2]],
    /// Velocities. [Size: cap] [Unit: world units / s]
    pub vel: &'b mut [[f32; 2]],
    /// Predicted positions one step ahead (for the heading). [Size: cap]
    pub next_pos: &'b mut [[f32; 2]],
    /// One step's intervals in a switch slot, filled on demand. [Size: cap]
    pub ivs: &'b mut [[f32; 2]],
    /// Scratch for the heading's angular sweep. [Size: cap] [Unit: rad]
    pub angles: &'b mut [f32],
    /// Predicted cell of target k at step i+1 at `k·hs + i`, as its column
    /// and row ([`pack_cell`]; `u32::MAX`: off the map). [Size: cap × hs]
    pub cells: &'b mut [u32],
    /// Slot 0's interval of target k at step i at `i·cap + k`; `EMPTY` when
    /// none. [Size: hs × cap] [Unit: path parameter]
    pub iv0: &'b mut [[f32; 2]],
    /// Which switch slots have an entry for target k, per step, from the
    /// lookup pass, so a switch slot's on-demand lookups skip the targets
    /// without one (see [`MASK_STEPS`]; inside the lookup pass, until the
    /// slots are chosen, the two words hold the probe steps' neighbours
    /// with an entry). [Size: cap]
    pub sw: &'b mut [SwitchMask],
}

impl<'b> Work<'b> {
    /// A shorter borrow of the same tables.
    pub fn reborrow(&mut self) -> Work<'_> {
        Work {
            cap: self.cap,
            hs: self.hs,
            pos: &mut *self.pos,
            vel: &mut *self.vel,
            next_pos: &mut *self.next_pos,
            ivs: &mut *self.ivs,
            angles: &mut *self.angles,
            cells: &mut *self.cells,
            iv0: &mut *self.iv0,
            sw: &mut *self.sw,
        }
    }

    /// Whether target `k`'s predicted cell at step `i` may have an entry
    /// for slot `c` ≥ 1: its mask bit, or `true` where the mask does not
    /// hold the step.
    #[inline]
    pub fn may_have(&self, k: usize, c: usize, i: usize) -> bool {
        match (mask_bit(c, i), self.sw.get(k)) {
            (Some((w, b)), Some(m)) => m[w] & b != 0,
            _ => true,
        }
    }

    /// Record that target `k`'s cell at step `i` has an entry for slot `c`.
    #[inline]
    pub fn set_has(&mut self, k: usize, c: usize, i: usize) {
        if let (Some((w, b)), Some(m)) = (mask_bit(c, i), self.sw.get_mut(k)) {
            m[w] |= b;
        }
    }

    /// Predicted cell of target `k` at step `i` as [`pack_cell`] packs it
    /// (`u32::MAX` off the map or off the table): equal for the same cell.
    pub fn cell(&self, k: usize, i: usize) -> u32 {
        self.cells.get(k * self.hs + i).copied().unwrap_or(u32::MAX)
    }

    /// Column and row of target `k`'s predicted cell at step `i` (`None`
    /// off the map or off the table).
    #[inline]
    pub fn cell_xy(&self, k: usize, i: usize) -> Option<(u32, u32)> {
        unpack_cell(self.cell(k, i))
    }

    /// Slot 0's intervals of targets `0..n` at step `i`.
    pub fn iv0_row(&self, i: usize, n: usize) -> &[[f32; 2]] {
        let a = i * self.cap;
        self.iv0.get(a..a + n).unwrap_or(&[])
    }

    /// Slot 0's intervals of targets `0..n` at step `i`, to write.
    pub fn iv0_row_mut(&mut self, i: usize, n: usize) -> &mut [[f32; 2]] {
        let a = i * self.cap;
        self.iv0.get_mut(a..a + n).unwrap_or(&mut [])
    }

    /// Carve the tables for `cap` targets and `h` steps out of `mem`
    /// (checked against [`PlannerLayout`]) and fill them with their
    /// starting values.
    pub fn carve(mem: &'b mut [u8], cap: usize, h: usize) -> Result<Work<'b>, BufError> {
        let layout = PlannerLayout::new(cap, h).ok_or(BufError::BadCapacity)?;
        if mem.len() < layout.bytes {
            return Err(BufError::TooSmall {
                need: layout.bytes,
                got: mem.len(),
            });
        }
        if !(mem.as_ptr() as usize).is_multiple_of(layout.align) {
            return Err(BufError::Misaligned {
                align: layout.align,
            });
        }
        let mut rest = mem;
        let mis = BufError::Misaligned {
            align: layout.align,
        };
        let cells = take::<u32>(&mut rest, cap * h).ok_or(mis)?;
        let iv0 = take::<[f32; 2]>(&mut rest, cap * h).ok_or(mis)?;
        let pos = take::<[f32; 2]>(&mut rest, cap).ok_or(mis)?;
        let vel = take::<[f32; 2]>(&mut rest, cap).ok_or(mis)?;
        let next_pos = take::<[f32; 2]>(&mut rest, cap).ok_or(mis)?;
        let ivs = take::<[f32; 2]>(&mut rest, cap).ok_or(mis)?;
        let angles = take::<f32>(&mut rest, cap).ok_or(mis)?;
        let sw = take::<SwitchMask>(&mut rest, cap).ok_or(mis)?;
        cells.fill(u32::MAX);
        iv0.fill(EMPTY);
        pos.fill([0.0; 2]);
        vel.fill([0.0; 2]);
        next_pos.fill([0.0; 2]);
        ivs.fill(EMPTY);
        angles.fill(0.0);
        sw.fill([0; 2]);
        Ok(Work {
            cap,
            hs: h,
            pos,
            vel,
            next_pos,
            ivs,
            angles,
            cells,
            iv0,
            sw,
        })
    }
}

/// The first `n` elements of type `T` from the front of `rest` (which then
/// holds what is left); `None` when there is not enough or the front is
/// not aligned for `T`.
fn take<'b, T>(rest: &mut &'b mut [u8], n: usize) -> Option<&'b mut [T]>
where
    [T]: FromBytes + IntoBytes + KnownLayout<PointerMetadata = usize>,
{
    let bytes = core::mem::take(rest);
    let (head, tail) = <[T]>::mut_from_prefix_with_elems(bytes, n).ok()?;
    *rest = tail;
    Some(head)
}

/// The per-target tables as fixed arrays inside a [`crate::Planner`].
#[derive(Clone, Debug)]
pub(crate) struct Store<const N: usize, const H: usize> {
    pos: [[f32; 2]; N],
    vel: [[f32; 2]; N],
    next_pos: [[f32; 2]; N],
    ivs: [[f32; 2]; N],
    angles: [f32; N],
    cells: [[u32; H]; N],
    iv0: [[[f32; 2]; N]; H],
    sw: [SwitchMask; N],
}

impl<const N: usize, const H: usize> Store<N, H> {
    /// Empty tables.
    pub const fn new() -> Self {
        Store {
            pos: [[0.0; 2]; N],
            vel: [[0.0; 2]; N],
            next_pos: [[0.0; 2]; N],
            ivs: [EMPTY; N],
            angles: [0.0; N],
            cells: [[u32::MAX; H]; N],
            iv0: [[EMPTY; N]; H],
            sw: [[0; 2]; N],
        }
    }

    /// The tables as a [`Work`].
    pub fn work(&mut self) -> Work<'_> {
        Work {
            cap: N,
            hs: H,
            pos: &mut self.pos,
            vel: &mut self.vel,
            next_pos: &mut self.next_pos,
            ivs: &mut self.ivs,
            angles: &mut self.angles,
            cells: self.cells.as_flattened_mut(),
            iv0: self.iv0.as_flattened_mut(),
            sw: &mut self.sw,
        }
    }

    /// Positions (visible, then ghosts).
    pub fn pos(&self) -> &[[f32; 2]] {
        &self.pos
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every column and row a valid map can have (both below 2¹⁶, not both
    /// 2¹⁶ − 1, since the sides' product fits a `u32`) packs to a word that
    /// unpacks to it, is not the off-map mark, and differs from every
    /// other cell's: sampled on a grid through the extremes.
    #[test]
    fn packed_cells_unpack_and_never_collide_with_the_off_map_mark() {
        let vals: [u32; 8] = [0, 1, 2, 255, 256, 4097, 65534, 65535];
        let mut seen = [0u32; 64];
        let mut n = 0;
        for &c in &vals {
            for &r in &vals {
                if c == 65535 && r == 65535 {
                    continue;
                }
                let p = pack_cell(c, r);
                assert_ne!(p, u32::MAX, "{c} {r}");
                assert_eq!(unpack_cell(p), Some((c, r)));
                assert!(!seen[..n].contains(&p), "{c} {r} collides");
                seen[n] = p;
                n += 1;
            }
        }
        assert_eq!(unpack_cell(u32::MAX), None);
    }

    /// Every switch slot and masked step has its own bit of the two words,
    /// and nothing else has one.
    #[test]
    fn mask_bits_are_distinct_and_in_range() {
        let mut seen = [0u32; 2];
        for c in 0..SLOTS + 2 {
            for i in 0..MASK_STEPS + 3 {
                match mask_bit(c, i) {
                    Some((w, b)) => {
                        assert!((1..SLOTS).contains(&c) && i < MASK_STEPS, "{c} {i}");
                        assert!(w < 2 && b.count_ones() == 1);
                        assert_eq!(seen[w] & b, 0, "slot {c} step {i} shares a bit");
                        seen[w] |= b;
                    }
                    None => assert!(c == 0 || c >= SLOTS || i >= MASK_STEPS, "{c} {i}"),
                }
            }
        }
        let bits = seen[0].count_ones() + seen[1].count_ones();
        assert_eq!(bits as usize, (SLOTS - 1) * MASK_STEPS);
    }
}
