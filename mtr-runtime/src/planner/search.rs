//! The camera that searches: what the planner does while it sees no one.
//!
//! **In (per blind step):** the map's MTRs and their adjacency (the
//! overlap lists), the group's last seen position dead-reckoned with its
//! last mean velocity (the ghosts' anchor), the targets' maximum speed, and
//! what the camera sees from its pose (negative information). **Out:** the
//! camera's next position and heading, toward the part of the map where the
//! group most likely is and that it has not looked at since.
//!
//! The belief is a set over MTRs (a bitset of [`SEARCH_MTRS`] bits, 256
//! bytes): *possible* = the group may be in this MTR's region; a second
//! bitset holds the MTRs cleared since the last spread. It is kept
//! like a pursuit–evasion frontier:
//!
//! 1. **Start** (the step the search begins): the MTRs whose regions hold
//!    the last seen position, grown by the distance the group can have
//!    walked since it was last seen.
//! 2. **Spread:** the group walks at most v_T^max·Δt per step, so every
//!    time the accumulated distance passes the map's mean supporting-path
//!    length (an MTR's extent), every neighbour of a possible MTR becomes
//!    possible (one ring of the adjacency graph). A cleared MTR next to a
//!    possible one is possible again — the group may have walked back in —
//!    but not at the first spread after it was cleared: to get in, the
//!    group must walk about an MTR's extent, one spread's distance. (Without
//!    that rule, once nearly every MTR is possible, what the camera has just
//!    cleared is possible again a few steps later, and the nearest goal
//!    pulls the camera back to it: it dithers in one place.)
//! 3. **Negative information:** an MTR is cleared when the camera, from
//!    its pose this step, sees two of three points of its supporting path
//!    (at 10 %, 50 % and 90 % of it) under the runtime's `sees` rule — the
//!    path is the spine of the region, so a group there would be in view —
//!    or stands on its midpoint.
//! 4. **Never empty:** if everything possible has been cleared, the
//!    frontier is spread at once; if that adds nothing (the whole graph
//!    was swept), every MTR is possible again.
//! 5. **Goal:** among the possible MTRs the camera can reach over the MTR
//!    graph, the one minimising `max(0, |mid − anchor| − R) + ½·max(|mid −
//!    camera|, hops · L)` (mid = its path's midpoint, anchor = the
//!    dead-reckoned last position, R = v_T^max · blind time, the distance
//!    the group can have walked, hops = its hop count from the camera's
//!    MTRs, L = the mean path length): the sweep starts where the group
//!    most likely went; as R grows, every MTR the group can have reached
//!    counts alike and the camera sweeps what is nearest to it — nearest by
//!    the way there, not through a wall. (Nearest as the crow flies, the
//!    camera chose two midpoints behind a wall in turn and shuttled below
//!    them.) When the camera stands on no MTR, straight-line distance.
//!    The goal is kept until it is cleared (seen or arrived at), another
//!    costs under 0.8× as much, or it is out of reach: the camera has not
//!    come half a cell nearer to it in [`SEARCH_STALL`] steps (a camera
//!    sent to a midpoint behind a wall could otherwise shuttle between two
//!    waypoints for good).
//! 6. **Move:** a breadth-first search over the MTR adjacency from the
//!    MTRs at the camera's cell to the goal gives the next hop; the camera
//!    heads for the point of that hop's path nearest the goal by the route
//!    search of [`crate::route`] (straight when in line of sight), at v_C.
//!    It looks at the goal's midpoint, and sweeps its cone (α/2 per step)
//!    once it stands there.
//!
//! Memory: two bitsets (possible, and cleared since the last spread) and a
//! few numbers in the planner value; the
//! breadth-first search uses the planner's scratch place (shared with the
//! LP and the route search, used one at a time). Maps with more than
//! [`SEARCH_MTRS`] MTRs: the rest are not searched (`Status::SEARCH_LIMITED`).
// Index loops walk parallel fixed arrays.
#![allow(clippy::needless_range_loop)]

/// Most MTRs the search keeps a belief over.
pub const SEARCH_MTRS: usize = 2048;
/// Steps without coming half a cell nearer the goal after which the goal
/// counts as out of reach and is dropped: 50 cells of travel at the default
/// camera speed, room for a detour round an obstacle, but an end to a camera
/// that shuttles between two waypoints the route search gives in turn.
/// [Unit: steps]
pub const SEARCH_STALL: u32 = 100;
/// Blind steps before the search takes over from the ghosts (the ghosts'
/// dead reckoning is the better guess just after the group turned a
/// corner). [Unit: steps]
pub const SEARCH_AFTER: u32 = 10;

const WORDS: usize = SEARCH_MTRS / 32;
const NONE: u16 = u16::MAX;

/// A set of MTR ids below [`SEARCH_MTRS`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct MtrSet([u32; WORDS]);

impl MtrSet {
    pub(crate) const EMPTY: MtrSet = MtrSet([0; WORDS]);

    pub(crate) fn contains(&self, m: u32) -> bool {
        let m = m as usize;
        self.0.get(m / 32).is_some_and(|w| w & (1 << (m % 32)) != 0)
    }

    pub(crate) fn insert(&mut self, m: u32) {
        let m = m as usize;
        if let Some(w) = self.0.get_mut(m / 32) {
            *w |= 1 << (m % 32);
        }
    }

    pub(crate) fn remove(&mut self, m: u32) {
        let m = m as usize;
        if let Some(w) = self.0.get_mut(m / 32) {
            *w &= !(1 << (m % 32));
        }
    }

    pub(crate) fn is_empty(&self) -> bool {
        self.0.iter().all(|&w| w == 0)
    }

    pub(crate) fn count(&self) -> u32 {
        self.0.iter().map(|w| w.count_ones()).sum()
    }

    /// Every id in `0..n`.
    pub(crate) fn fill(&mut self, n: u32) {
        *self = MtrSet::EMPTY;
        for m in 0..n.min(SEARCH_MTRS as u32) {
            self.insert(m);
        }
    }
}

/// What the search is doing, for debug drawing and experiments.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SearchInfo {
    /// The MTR the camera is heading for.
    pub goal: Option<u32>,
    /// MTRs the group may be in (the belief's size).
    pub possible: u32,
}

/// The belief and the search's own memory (in the planner value).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Belief {
    /// The group may be in these MTRs' regions.
    pub(crate) possible: MtrSet,
    /// Cleared since the last spread: the next spread leaves them clear.
    pub(crate) recent: MtrSet,
    /// Steps since a target was last in view. [Unit: steps]
    pub(crate) blind: u32,
    /// The search is running (started this blind spell).
    pub(crate) active: bool,
    /// Distance the group may have walked since the last spread. [Unit: world units]
    pub(crate) walked: f32,
    /// The MTR the camera is heading for (`u32::MAX`: none yet).
    pub(crate) goal: u32,
    /// Nearest the camera has come to the goal's midpoint. [Unit: world units]
    pub(crate) goal_best: f32,
    /// Steps since the camera last came half a cell nearer the goal. [Unit: steps]
    pub(crate) stall: u32,
}

impl Belief {
    pub(crate) const NEW: Belief = Belief {
        possible: MtrSet::EMPTY,
        recent: MtrSet::EMPTY,
        blind: 0,
        active: false,
        walked: 0.0,
        goal: u32::MAX,
        goal_best: f32::INFINITY,
        stall: 0,
    };
}

/// The breadth-first search's working memory (in the planner's scratch
/// place; nothing in it outlives one call).
#[derive(Clone, Debug)]
pub(crate) struct SearchScratch {
    /// Predecessor of each MTR on the search tree (`NONE`: not reached).
    pub(crate) parent: [u16; SEARCH_MTRS],
    /// The queue of the search, then the frontier copy of a spread.
    pub(crate) queue: [u16; SEARCH_MTRS],
}

impl SearchScratch {
    /// All zero (see `Lp::zeroed`); every use fills what it reads first.
    pub(crate) const fn zeroed() -> Self {
        SearchScratch {
            parent: [0; SEARCH_MTRS],
            queue: [0; SEARCH_MTRS],
        }
    }

    /// The first MTR after one of `starts` on a shortest hop path to
    /// `goal` over `neighbours` (ids below `n`); `goal` itself when a start
    /// is the goal; `None` when unreachable.
    pub(crate) fn next_hop<I, F>(
        &mut self,
        n: u32,
        starts: I,
        goal: u32,
        neighbours: F,
    ) -> Option<u32>
    where
        I: Iterator<Item = u32>,
        F: Fn(u32, &mut dyn FnMut(u32)),
    {
        let n = (n as usize).min(SEARCH_MTRS);
        if goal as usize >= n {
            return None;
        }
        self.parent[..n].fill(NONE);
        let (mut head, mut tail) = (0usize, 0usize);
        for s in starts {
            if (s as usize) < n
                && let Some(ps) = self.parent.get_mut(s as usize)
                && *ps == NONE
            {
                if s == goal {
                    return Some(goal);
                }
                *ps = s as u16;
                if let Some(q) = self.queue.get_mut(tail) {
                    *q = s as u16;
                    tail += 1;
                }
            }
        }
        let mut found = false;
        while head < tail && !found {
            let Some(&m) = self.queue.get(head) else {
                break;
            };
            let m = u32::from(m);
            head += 1;
            let parent = &mut self.parent;
            let queue = &mut self.queue;
            neighbours(m, &mut |m2| {
                let i = m2 as usize;
                if found || i >= n || tail >= n {
                    return;
                }
                let (Some(pi), Some(q)) = (parent.get_mut(i), queue.get_mut(tail)) else {
                    return;
                };
                if *pi != NONE {
                    return;
                }
                *pi = m as u16;
                *q = m2 as u16;
                tail += 1;
                if m2 == goal {
                    found = true;
                }
            });
        }
        if !found {
            return None;
        }
        // Walk back to the hop right after a start (a start is its own parent).
        let parent_of = |k: u32| self.parent.get(k as usize).map(|&p| u32::from(p));
        let mut k = goal;
        for _ in 0..n {
            let p = parent_of(k)?;
            if parent_of(p)? == p {
                return Some(k);
            }
            k = p;
        }
        None
    }

    /// Hop counts over `neighbours` from the MTRs in `starts` (ids below
    /// `n`): afterwards [`SearchScratch::depth`] gives each MTR's, `None`
    /// where it cannot be reached. Overwrites what
    /// [`SearchScratch::next_hop`] left, and the other way round.
    pub(crate) fn depths<I, F>(&mut self, n: u32, starts: I, neighbours: F)
    where
        I: Iterator<Item = u32>,
        F: Fn(u32, &mut dyn FnMut(u32)),
    {
        let n = (n as usize).min(SEARCH_MTRS);
        self.parent[..n].fill(NONE);
        let (mut head, mut tail) = (0usize, 0usize);
        for s in starts {
            if (s as usize) < n
                && let Some(ps) = self.parent.get_mut(s as usize)
                && *ps == NONE
            {
                *ps = 0;
                if let Some(q) = self.queue.get_mut(tail) {
                    *q = s as u16;
                    tail += 1;
                }
            }
        }
        while head < tail {
            let Some(&m) = self.queue.get(head) else {
                break;
            };
            let m = u32::from(m);
            head += 1;
            let dm = self.parent.get(m as usize).copied().unwrap_or(NONE);
            let d = dm.saturating_add(1).min(NONE - 1);
            let parent = &mut self.parent;
            let queue = &mut self.queue;
            neighbours(m, &mut |m2| {
                let i = m2 as usize;
                if i >= n || tail >= n {
                    return;
                }
                let (Some(pi), Some(q)) = (parent.get_mut(i), queue.get_mut(tail)) else {
                    return;
                };
                if *pi != NONE {
                    return;
                }
                *pi = d;
                *q = m2 as u16;
                tail += 1;
            });
        }
    }

    /// The hop count [`SearchScratch::depths`] found for `m`.
    pub(crate) fn depth(&self, m: u32) -> Option<u32> {
        match self.parent.get(m as usize) {
            Some(&d) if d != NONE => Some(u32::from(d)),
            _ => None,
        }
    }

    /// One ring of spread: every neighbour of a member of `set` joins it,
    /// but for the members of `keep_out`.
    pub(crate) fn spread<F>(&mut self, n: u32, set: &mut MtrSet, keep_out: &MtrSet, neighbours: F)
    where
        F: Fn(u32, &mut dyn FnMut(u32)),
    {
        let n = (n as usize).min(SEARCH_MTRS);
        let mut k = 0;
        for m in 0..n {
            if set.contains(m as u32)
                && let Some(q) = self.queue.get_mut(k)
            {
                *q = m as u16;
                k += 1;
            }
        }
        for &m in self.queue.iter().take(k) {
            let m = u32::from(m);
            neighbours(m, &mut |m2| {
                if (m2 as usize) < n && !keep_out.contains(m2) {
                    set.insert(m2);
                }
            });
        }
    }
}
