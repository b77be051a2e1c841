//! A bounded, allocation-free route through free space, for bringing the
//! camera onto a supporting path (at start, or after losing the group).
//!
//! **In:** start and goal points. **Out:** the next waypoint to head for.
//! When the goal is in line of sight the waypoint is the goal. Otherwise an
//! A* search over the 8-connected free cells (a diagonal move needs both
//! side cells free), with at most [`ROUTE_NODES`] nodes held in fixed
//! arrays (a node table with open addressing and a binary heap), runs from
//! the start cell; if the goal cell is not reached within that budget, the
//! expanded node closest to the goal (by straight-line distance) stands in
//! for it. The waypoint is the farthest cell centre along the found path
//! (checked from its far end, at most 64 checks) that the start sees, so
//! the camera cuts corners where it can. Deterministic: ties in the heap
//! are broken by insertion order. O(ROUTE_NODES · log ROUTE_NODES).
// `!(a <= b)` is deliberate: it also rejects NaN. Index loops walk
// parallel fixed arrays.
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::needless_range_loop)]
#![deny(clippy::indexing_slicing)]

use crate::fmath::sqrt;
use crate::map::MtrMap;

/// Most search nodes. Memory ≈ 24 B per node (node, heap entry) + 4 B per
/// table slot (two per node) + one bit per node.
pub const ROUTE_NODES: usize = 256;
const TABLE: usize = 2 * ROUTE_NODES;
const NONE: u32 = u32::MAX;
const EMPTY_NODE: Node = Node {
    cell: NONE,
    parent: NONE,
    g: 0.0,
};

#[derive(Clone, Copy, Debug)]
struct Node {
    cell: u32,
    parent: u32,
    g: f32,
}

/// Fixed working memory of the route search.
#[derive(Clone, Debug)]
pub struct Router {
    nodes: [Node; ROUTE_NODES],
    /// Bit `k` set: node `k` is closed.
    closed: [u32; ROUTE_NODES / 32],
    n: usize,
    table: [u32; TABLE],
    heap: [(f32, u32, u32); ROUTE_NODES],
    heap_len: usize,
    seq: u32,
}

impl Default for Router {
    fn default() -> Self {
        Self::new()
    }
}

impl Router {
    /// A router whose every byte is zero (see `Lp::zeroed`): every search
    /// clears the table and the counters it uses before it starts, and
    /// writes a node before reading it, so this is as good as [`Router::new`].
    pub(crate) const fn zeroed() -> Self {
        const Z: Node = Node {
            cell: 0,
            parent: 0,
            g: 0.0,
        };
        Router {
            nodes: [Z; ROUTE_NODES],
            closed: [0; ROUTE_NODES / 32],
            n: 0,
            table: [0; TABLE],
            heap: [(0.0, 0, 0); ROUTE_NODES],
            heap_len: 0,
            seq: 0,
        }
    }

    /// Empty router.
    pub const fn new() -> Self {
        Router {
            nodes: [EMPTY_NODE; ROUTE_NODES],
            closed: [0; ROUTE_NODES / 32],
            n: 0,
            table: [NONE; TABLE],
            heap: [(0.0, 0, 0); ROUTE_NODES],
            heap_len: 0,
            seq: 0,
        }
    }

    /// Node `k` (an empty one when out of range, which cannot happen: ids
    /// are handed out below `ROUTE_NODES`).
    fn node(&self, k: u32) -> Node {
        self.nodes.get(k as usize).copied().unwrap_or(EMPTY_NODE)
    }

    fn is_closed(&self, k: u32) -> bool {
        let k = k as usize;
        self.closed
            .get(k / 32)
            .is_some_and(|w| w & (1 << (k % 32)) != 0)
    }

    fn close(&mut self, k: u32) {
        let k = k as usize;
        if let Some(w) = self.closed.get_mut(k / 32) {
            *w |= 1 << (k % 32);
        }
    }

    fn slot(&self, cell: u32) -> usize {
        let mut i = (cell.wrapping_mul(0x9E37_79B1) as usize) % TABLE;
        for _ in 0..TABLE {
            let k = self.table.get(i).copied().unwrap_or(NONE);
            if k == NONE || self.node(k).cell == cell {
                return i;
            }
            i = (i + 1) % TABLE;
        }
        i
    }

    fn push(&mut self, f: f32, node: u32) {
        if self.heap_len >= ROUTE_NODES {
            return;
        }
        self.seq = self.seq.wrapping_add(1);
        let mut i = self.heap_len;
        let Some(slot) = self.heap.get_mut(i) else {
            return;
        };
        *slot = (f, self.seq, node);
        self.heap_len += 1;
        while i > 0 {
            let p = (i - 1) / 2;
            if self.heap_less(i, p) {
                self.heap_swap(i, p);
                i = p;
            } else {
                break;
            }
        }
    }

    fn pop(&mut self) -> Option<u32> {
        if self.heap_len == 0 {
            return None;
        }
        let top = self.heap.first()?.2;
        self.heap_len -= 1;
        self.heap_swap(0, self.heap_len);
        let mut i = 0;
        loop {
            let (l, r) = (2 * i + 1, 2 * i + 2);
            let mut m = i;
            if l < self.heap_len && self.heap_less(l, m) {
                m = l;
            }
            if r < self.heap_len && self.heap_less(r, m) {
                m = r;
            }
            if m == i {
                break;
            }
            self.heap_swap(i, m);
            i = m;
        }
        Some(top)
    }

    /// Swaps heap entries `a` and `b` (nothing when either is out of range).
    fn heap_swap(&mut self, a: usize, b: usize) {
        if let (Some(&x), Some(&y)) = (self.heap.get(a), self.heap.get(b)) {
            if let Some(p) = self.heap.get_mut(a) {
                *p = y;
            }
            if let Some(p) = self.heap.get_mut(b) {
                *p = x;
            }
        }
    }

    /// Heap entry `a` orders before entry `b` (false when out of range).
    fn heap_less(&self, a: usize, b: usize) -> bool {
        match (self.heap.get(a), self.heap.get(b)) {
            (Some(&x), Some(&y)) => less(x, y),
            _ => false,
        }
    }

    /// The next waypoint from `start` toward `goal`; `None` when `start` is
    /// not in a free cell or nothing is reachable.
    pub fn next_waypoint(
        &mut self,
        map: &MtrMap,
        start: [f32; 2],
        goal: [f32; 2],
    ) -> Option<[f32; 2]> {
        if map.line_of_sight(start, goal) {
            return Some(goal);
        }
        let sc = map.cell_at(start).filter(|&c| map.is_free(c))?;
        let gc = map.cell_at(goal);
        let w = map.width() as i64;
        let hgt = map.height() as i64;
        let gp = goal;
        let hdist = |p: [f32; 2]| {
            let (dx, dy) = (p[0] - gp[0], p[1] - gp[1]);
            sqrt(dx * dx + dy * dy)
        };
        self.table = [NONE; TABLE];
        self.closed = [0; ROUTE_NODES / 32];
        self.n = 0;
        self.heap_len = 0;
        self.seq = 0;
        let root = self.nodes.first_mut()?;
        *root = Node {
            cell: sc,
            parent: NONE,
            g: 0.0,
        };
        self.n = 1;
        let s0 = self.slot(sc);
        if let Some(t) = self.table.get_mut(s0) {
            *t = 0;
        }
        self.push(hdist(map.cell_center(sc)), 0);
        let cs = map.cell_size();
        let mut best = 0u32;
        let mut best_h = f32::INFINITY;
        while let Some(k) = self.pop() {
            let Some(&node) = self.nodes.get(k as usize) else {
                continue;
            };
            if self.is_closed(k) {
                continue;
            }
            self.close(k);
            let hp = hdist(map.cell_center(node.cell));
            if hp < best_h {
                best_h = hp;
                best = k;
            }
            if Some(node.cell) == gc {
                best = k;
                break;
            }
            let (Some(cx), Some(cy)) = (
                (node.cell as i64).checked_rem(w),
                (node.cell as i64).checked_div(w),
            ) else {
                continue;
            };
            for (dx, dy) in [
                (1i64, 0i64),
                (-1, 0),
                (0, 1),
                (0, -1),
                (1, 1),
                (1, -1),
                (-1, 1),
                (-1, -1),
            ] {
                let (nx, ny) = (cx + dx, cy + dy);
                if nx < 0 || ny < 0 || nx >= w || ny >= hgt {
                    continue;
                }
                let nc = (ny * w + nx) as u32;
                if !map.is_free(nc) {
                    continue;
                }
                if dx != 0 && dy != 0 {
                    let a = (cy * w + nx) as u32;
                    let b = (ny * w + cx) as u32;
                    if !map.is_free(a) || !map.is_free(b) {
                        continue;
                    }
                }
                let step = if dx != 0 && dy != 0 {
                    core::f32::consts::SQRT_2 * cs
                } else {
                    cs
                };
                let g = node.g + step;
                let sl = self.slot(nc);
                let existing = self.table.get(sl).copied().unwrap_or(NONE);
                if existing != NONE {
                    let closed = self.is_closed(existing);
                    let Some(e) = self.nodes.get_mut(existing as usize) else {
                        continue;
                    };
                    if closed || e.g <= g {
                        continue;
                    }
                    e.g = g;
                    e.parent = k;
                    self.push(g + hdist(map.cell_center(nc)), existing);
                    continue;
                }
                let (Some(slot), Some(t)) = (self.nodes.get_mut(self.n), self.table.get_mut(sl))
                else {
                    // Out of nodes: the search stays bounded.
                    continue;
                };
                let id = self.n as u32;
                *slot = Node {
                    cell: nc,
                    parent: k,
                    g,
                };
                *t = id;
                self.n += 1;
                self.push(g + hdist(map.cell_center(nc)), id);
            }
        }
        if best == 0 {
            return None;
        }
        // Walk back from `best`; the farthest path cell seen from `start` wins.
        let mut k = best;
        let mut checks = 0;
        let mut first_step = best;
        while k != NONE && k != 0 {
            let p = map.cell_center(self.node(k).cell);
            if checks < 64 {
                checks += 1;
                if map.line_of_sight(start, p) {
                    return Some(p);
                }
            }
            first_step = k;
            k = self.node(k).parent;
        }
        Some(map.cell_center(self.node(first_step).cell))
    }
}

fn less(a: (f32, u32, u32), b: (f32, u32, u32)) -> bool {
    a.0 < b.0 || (a.0 == b.0 && a.1 < b.1)
}
