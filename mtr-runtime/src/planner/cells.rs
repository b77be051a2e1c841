//! What each cell's entries gave the slots this frame, so a cell read for
//! one target or step is not read again for another.
//!
//! **In:** the lookup pass's reads at the non-probe steps (a cell, and what
//! its entries give slot 0 and the switch slots). **Out:** the same read for a later target or
//! step predicted in that cell ([`CellCache::get`]).
//!
//! Why: a group walks in a few dozen cells, so most of the n·h predicted
//! cells of a frame are cells another target (or the same one, at another
//! step) was predicted in too: on the bundled maps at 50 and 100 targets,
//! half to three quarters of the reads left once a target reused its own
//! previous step's read were of a cell read before that frame (counted
//! before this table). A read depends on the cell alone (slot 0's
//! interval is range-clipped from the cell's centre, with the frame's
//! linearisation), so its result can be kept.
//!
//! A read is 8 bytes of slot 0's interval and a word of which slots have
//! an entry and the parts of the path (see [`super::cover`]) the switch
//! slots' ends lie in, all their cover counts, so 384 cells fit beside the
//! cover. The cache is direct-mapped and best effort: a cell whose place another
//! one took is read again. It lives in the planner's stage scratch beside
//! the switch slots' cover (both only live from the lookup pass on), so it
//! takes no memory of its own.
//!
//! **After the lookup pass** the same places hold the switch slots'
//! intervals, one cell and one slot a place ([`CellCache::put_slot`],
//! [`CellCache::get_slot`]): a switch slot's table is rebuilt step by step
//! when its bound can beat staying (`Core::fill_slot_step`), and its
//! interval in a cell, range-clipped from the cell's centre with the slot's
//! linearisation, depends on the cell and the slot alone for the frame, so
//! a cell another target or step was predicted in is not read again. Such a
//! place is tagged [`SLOT_READ`] with the slot, which no read of the pass
//! carries, so neither kind is taken for the other.

use super::SLOTS;

use super::cover::PARTS;

/// Bits of a part index.
const PART_BITS: u32 = PARTS.trailing_zeros();

const _: () = assert!(
    SLOTS + 2 * (SLOTS - 1) * (PART_BITS as usize) < 32,
    "a read's slots and parts fit a u32 below its top bit (`SLOT_READ`)"
);

/// The tag of a place holding a switch slot's interval (with the slot in
/// the low bits): the top bit of the word, which the lookup pass's reads
/// never set.
const SLOT_READ: u32 = 1 << 31;

/// Cells the cache holds. [Size: 16 bytes each]
pub(crate) const CACHED_CELLS: usize = 384;

/// What one cell's entries give the slots: slot 0's range-clipped interval
/// and, packed in a word, which slots have an entry (bit `c` for slot `c`)
/// and, for each switch slot, the parts of the path its entry's ends lie
/// in (all the switch slots' cover counts; see [`super::cover`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct CellRead {
    /// Slot 0's interval (when it has an entry). [Unit: path parameter]
    pub(crate) v0: [f32; 2],
    /// Bits `0..SLOTS`: the slots with an entry; then per switch slot `c`,
    /// from bit `SLOTS + 2·(c − 1)·PART_BITS`, its start's and end's part.
    info: u32,
}

impl CellRead {
    /// The read of slots `has` (bit `c` for slot `c`), slot 0's interval
    /// `v0` and the switch slots' quantized ends `ends[c]` (index 0
    /// unused; those of slots without an entry are not kept).
    pub(crate) fn new(v0: [f32; 2], has: u32, ends: &[(u16, u16); SLOTS]) -> CellRead {
        let mut info = has & ((1 << SLOTS) - 1);
        for (c, &(s, t)) in ends.iter().enumerate().skip(1) {
            if has >> c & 1 != 0 {
                let at = SLOTS as u32 + 2 * (c as u32 - 1) * PART_BITS;
                let (ps, pt) = (
                    u32::from(s) >> (16 - PART_BITS),
                    u32::from(t) >> (16 - PART_BITS),
                );
                info |= (ps | pt << PART_BITS) << at;
            }
        }
        CellRead { v0, info }
    }

    /// The slots with an entry: bit `c` for slot `c`.
    #[inline]
    pub(crate) fn has(&self) -> u32 {
        self.info & ((1 << SLOTS) - 1)
    }

    /// Switch slot `c`'s ends as the first quantized value of the part
    /// each lies in: the same parts as the entry's ends, so the cover
    /// counts them alike.
    #[inline]
    pub(crate) fn ends(&self, c: usize) -> (u16, u16) {
        let at = SLOTS as u32 + 2 * (c as u32).saturating_sub(1) * PART_BITS;
        let m = (1 << PART_BITS) - 1;
        let (ps, pt) = (self.info >> at & m, self.info >> (at + PART_BITS) & m);
        let first = |p: u32| (p << (16 - PART_BITS)) as u16;
        (first(ps), first(pt))
    }
}

/// One place of the cache: a read and its cell, stored as `cell + 1` so
/// that all-zero is empty (`0`: no cell) and the cache can be cleared, and
/// made, by a `memset`.
#[derive(Clone, Copy, Debug)]
struct Place {
    key: u32,
    read: CellRead,
}

/// The frame's cell reads (see the module overview).
#[derive(Clone, Debug)]
pub(crate) struct CellCache {
    places: [Place; CACHED_CELLS],
}

const EMPTY: Place = Place {
    key: 0,
    read: CellRead {
        v0: [0.0; 2],
        info: 0,
    },
};

impl CellCache {
    /// Nothing held (all zero bytes).
    pub(crate) const ZERO: Self = CellCache {
        places: [EMPTY; CACHED_CELLS],
    };

    /// Forgets every read (the slots or the linearisation changed).
    pub(crate) fn clear(&mut self) {
        self.places.fill(EMPTY);
    }

    /// The place of `cell`: a multiplicative hash (nearby cells, which a
    /// group fills, land far apart) scaled to the table.
    #[inline]
    fn place(cell: u32) -> usize {
        let h = u64::from(cell.wrapping_mul(0x9E37_79B9));
        ((h * CACHED_CELLS as u64) >> 32) as usize
    }

    /// The read of `cell` if it is held. The cell `u32::MAX` (off the
    /// table, no entries) is never held; it is read each time, which costs
    /// nothing.
    #[inline]
    pub(crate) fn get(&self, cell: u32) -> Option<CellRead> {
        self.held(cell).filter(|r| r.info & SLOT_READ == 0)
    }

    /// Switch slot `c`'s interval in `cell` (as [`Self::put_slot`] held
    /// it) if it is held; never for `u32::MAX`.
    #[inline]
    pub(crate) fn get_slot(&self, cell: u32, c: usize) -> Option<[f32; 2]> {
        let tag = SLOT_READ | c as u32;
        self.held(cell).filter(|r| r.info == tag).map(|r| r.v0)
    }

    /// What `cell`'s place holds, if it holds `cell` (of either kind).
    #[inline]
    fn held(&self, cell: u32) -> Option<CellRead> {
        let p = self.places.get(Self::place(cell))?;
        (p.key == cell.wrapping_add(1) && p.key != 0).then_some(p.read)
    }

    /// Holds `v` as switch slot `c`'s interval in `cell` (`c < SLOTS`), in
    /// the place of whatever was there.
    #[inline]
    pub(crate) fn put_slot(&mut self, cell: u32, c: usize, v: [f32; 2]) {
        let info = SLOT_READ | c as u32;
        self.put(cell, CellRead { v0: v, info });
    }

    /// Holds `read` as `cell`'s, in the place of whatever was there (not
    /// for `u32::MAX`, which is never held).
    #[inline]
    pub(crate) fn put(&mut self, cell: u32, read: CellRead) {
        if cell == u32::MAX {
            return;
        }
        if let Some(p) = self.places.get_mut(Self::place(cell)) {
            *p = Place {
                key: cell.wrapping_add(1),
                read,
            };
        }
    }
}

#[cfg(test)]
mod tests {
    //! The cache against a map of every read put: what it returns is the
    //! last read put for that cell, and a cell put and not displaced since
    //! is returned.
    extern crate std;
    use super::super::cover::part_of_quantized;
    use super::super::test_rng::Rng;
    use super::*;
    use std::collections::HashMap;

    #[test]
    fn the_cache_returns_only_the_last_read_put_for_the_cell() {
        let mut rng = Rng(0x5eed_ce11);
        let mut cache = CellCache::ZERO;
        let mut all: HashMap<u32, CellRead> = HashMap::new();
        // The places' last writers, to know which cells must be held.
        let mut owner: HashMap<usize, u32> = HashMap::new();
        let (mut hits, mut held) = (0, 0);
        for round in 0..200_000u32 {
            if round % 5_000 == 0 {
                cache.clear();
                all.clear();
                owner.clear();
            }
            // Cells of a small grid (so they repeat), now and then huge
            // ones and the off-table cell.
            let cell = match rng.next() % 16 {
                0 => u32::MAX,
                1 => u32::MAX - 1 - (rng.next() % 4) as u32,
                _ => (rng.next() % 600) as u32,
            };
            if rng.next().is_multiple_of(2) {
                let ends = core::array::from_fn(|_| (rng.next() as u16, rng.next() as u16));
                let read = CellRead::new([rng.f(), rng.f()], rng.next() as u32, &ends);
                cache.put(cell, read);
                // `u32::MAX` is never held: putting it changes nothing.
                if cell != u32::MAX {
                    all.insert(cell, read);
                    owner.insert(CellCache::place(cell), cell);
                }
            } else {
                let got = cache.get(cell);
                if let Some(r) = got {
                    hits += 1;
                    let want = all.get(&cell).expect("a read never put");
                    assert_eq!(
                        (r.v0.map(f32::to_bits), r.info),
                        (want.v0.map(f32::to_bits), want.info),
                        "cell {cell}"
                    );
                }
                if cell != u32::MAX && owner.get(&CellCache::place(cell)) == Some(&cell) {
                    held += 1;
                    assert!(got.is_some(), "cell {cell} was put and not displaced");
                }
                if cell == u32::MAX {
                    assert!(got.is_none(), "the off-table cell is never held");
                }
            }
        }
        assert!(hits > 10_000 && held == hits, "{hits} hits, {held} held");
    }

    /// What a place was last written with: a pass read of a cell, or a
    /// switch slot's interval in a cell.
    #[derive(Clone, Copy, PartialEq, Debug)]
    enum Last {
        Pass(u32),
        Slot(u32, usize),
    }

    #[test]
    fn slot_intervals_and_pass_reads_are_never_taken_for_each_other() {
        let mut rng = Rng(0x5eed_5107);
        let mut cache = CellCache::ZERO;
        let mut pass: HashMap<u32, CellRead> = HashMap::new();
        let mut slot: HashMap<(u32, usize), [u32; 2]> = HashMap::new();
        let mut owner: HashMap<usize, Last> = HashMap::new();
        let (mut slot_hits, mut pass_hits) = (0, 0);
        for round in 0..300_000u32 {
            if round % 5_000 == 0 {
                cache.clear();
                pass.clear();
                slot.clear();
                owner.clear();
            }
            let cell = (rng.next() % 500) as u32;
            let c = 1 + (rng.next() % (SLOTS as u64 - 1)) as usize;
            let at = CellCache::place(cell);
            match rng.next() % 4 {
                0 => {
                    // Every bit of `has` set: the most a pass read's word holds.
                    let ends = core::array::from_fn(|_| (rng.next() as u16, rng.next() as u16));
                    let read = CellRead::new([rng.f(), rng.f()], u32::MAX, &ends);
                    cache.put(cell, read);
                    pass.insert(cell, read);
                    owner.insert(at, Last::Pass(cell));
                }
                1 => {
                    let v = [rng.f(), rng.f()];
                    cache.put_slot(cell, c, v);
                    slot.insert((cell, c), v.map(f32::to_bits));
                    owner.insert(at, Last::Slot(cell, c));
                }
                2 => {
                    let got = cache.get_slot(cell, c);
                    let last = owner.get(&at).copied();
                    assert_eq!(
                        got.is_some(),
                        last == Some(Last::Slot(cell, c)),
                        "{cell} {c}"
                    );
                    if let Some(v) = got {
                        slot_hits += 1;
                        assert_eq!(Some(&v.map(f32::to_bits)), slot.get(&(cell, c)));
                    }
                }
                _ => {
                    let got = cache.get(cell);
                    let last = owner.get(&at).copied();
                    assert_eq!(got.is_some(), last == Some(Last::Pass(cell)), "{cell}");
                    if let Some(r) = got {
                        pass_hits += 1;
                        assert_eq!(Some(&r), pass.get(&cell));
                    }
                }
            }
        }
        assert!(
            slot_hits > 5_000 && pass_hits > 5_000,
            "{slot_hits} {pass_hits}"
        );
    }

    #[test]
    fn the_empty_cache_is_all_zero_bytes() {
        // So that making it in the scratch is a memset (see `Scratch`).
        assert_eq!(EMPTY.key, 0);
        assert_eq!(EMPTY.read.info, 0);
        assert!(EMPTY.read.v0.iter().all(|v| v.to_bits() == 0));
    }

    #[test]
    fn a_read_keeps_its_slots_and_its_ends_parts() {
        let mut rng = Rng(0x5eed_9a75);
        for _ in 0..100_000 {
            let has = rng.next() as u32;
            let mut ends = [(0u16, 0u16); SLOTS];
            for e in ends.iter_mut() {
                let (a, b) = (rng.next() as u16, rng.next() as u16);
                // Part boundaries and the ends of the range often.
                let pick = |x: u16, k: u64| match k % 4 {
                    0 => x & 0xE000,
                    1 => x | 0x1FFF,
                    2 => [0, u16::MAX][(k / 4 % 2) as usize],
                    _ => x,
                };
                *e = (pick(a.min(b), rng.next()), pick(a.max(b), rng.next()));
            }
            let r = CellRead::new([0.25, 0.5], has, &ends);
            assert_eq!(r.has(), has & ((1 << SLOTS) - 1));
            for (c, &(s, t)) in ends.iter().enumerate().skip(1) {
                if has >> c & 1 != 0 {
                    let (ks, kt) = r.ends(c);
                    assert_eq!(
                        part_of_quantized(ks),
                        part_of_quantized(s),
                        "slot {c} start"
                    );
                    assert_eq!(part_of_quantized(kt), part_of_quantized(t), "slot {c} end");
                }
            }
        }
    }
}
