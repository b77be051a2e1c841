//! Grid navigation the simulator computes for itself from occupancy alone:
//! connected components (where a flock can go) and goal distance fields
//! (how the flock finds its way round obstacles to a goal).
//!
//! In: an [`Env`]. Out: per-cell component labels and BFS/Dijkstra distances.
//! Invariant: moves are 4-connected, plus diagonals only when both side cells
//! are free (a target never squeezes through a diagonal pinch — the same
//! pinch the visibility rule forbids).
use crate::env::Env;
use crate::geom::V2;
use std::collections::BinaryHeap;

/// Component label of each cell (`u32::MAX` for blocked) and the label with
/// the most cells.
#[derive(Clone, Debug)]
pub struct Components {
    /// Label per cell. [Size: width·height]
    pub label: Vec<u32>,
    /// Cells per label.
    pub sizes: Vec<u32>,
}

impl Components {
    /// Labels the 4-connected free components.
    pub fn new(env: &dyn Env) -> Components {
        let (w, h) = (env.width() as usize, env.height() as usize);
        let mut label = vec![u32::MAX; w * h];
        let mut sizes = Vec::new();
        let mut stack = Vec::new();
        for start in 0..w * h {
            if label[start] != u32::MAX || !env.is_free(start as u32) {
                continue;
            }
            let id = sizes.len() as u32;
            let mut n = 0u32;
            label[start] = id;
            stack.push(start);
            while let Some(i) = stack.pop() {
                n += 1;
                let (c, r) = (i % w, i / w);
                let mut push = |j: usize| {
                    if label[j] == u32::MAX && env.is_free(j as u32) {
                        label[j] = id;
                        stack.push(j);
                    }
                };
                if c > 0 {
                    push(i - 1);
                }
                if c + 1 < w {
                    push(i + 1);
                }
                if r > 0 {
                    push(i - w);
                }
                if r + 1 < h {
                    push(i + w);
                }
            }
            sizes.push(n);
        }
        Components { label, sizes }
    }

    /// The label with the most cells, `None` for a grid with no free cell.
    pub fn largest(&self) -> Option<u32> {
        (0..self.sizes.len() as u32).max_by_key(|&i| (self.sizes[i as usize], u32::MAX - i))
    }
}

/// Shortest-path distance (in cells) from every cell to a goal cell, with
/// 8-neighbour moves (diagonal `√2`, only past two free side cells).
#[derive(Clone, Debug)]
pub struct DistField {
    /// Distance per cell, `f32::INFINITY` where unreachable. [Unit: cells] [Size: width·height]
    pub dist: Vec<f32>,
    width: u32,
}

#[derive(PartialEq)]
struct Item(f32, u32);
impl Eq for Item {}
impl PartialOrd for Item {
    fn partial_cmp(&self, o: &Self) -> Option<core::cmp::Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Item {
    fn cmp(&self, o: &Self) -> core::cmp::Ordering {
        o.0.total_cmp(&self.0).then(o.1.cmp(&self.1))
    }
}

/// The 8 neighbours of `i` that a move may reach.
pub fn neighbours(env: &dyn Env, i: u32, mut f: impl FnMut(u32, f32)) {
    let (w, h) = (env.width() as i64, env.height() as i64);
    let (c, r) = ((i as i64) % w, (i as i64) / w);
    let free =
        |c: i64, r: i64| c >= 0 && r >= 0 && c < w && r < h && env.is_free((r * w + c) as u32);
    for (dc, dr) in [
        (1, 0),
        (-1, 0),
        (0, 1),
        (0, -1),
        (1, 1),
        (1, -1),
        (-1, 1),
        (-1, -1),
    ] {
        let (nc, nr) = (c + dc, r + dr);
        if !free(nc, nr) {
            continue;
        }
        if dc != 0 && dr != 0 && !(free(c + dc, r) && free(c, r + dr)) {
            continue;
        }
        let cost = if dc != 0 && dr != 0 {
            core::f32::consts::SQRT_2
        } else {
            1.0
        };
        f((nr * w + nc) as u32, cost);
    }
}

impl DistField {
    /// Dijkstra from `goal` over free cells.
    pub fn new(env: &dyn Env, goal: u32) -> DistField {
        let n = env.len() as usize;
        let mut dist = vec![f32::INFINITY; n];
        let mut heap = BinaryHeap::new();
        if env.is_free(goal) {
            dist[goal as usize] = 0.0;
            heap.push(Item(0.0, goal));
        }
        while let Some(Item(d, i)) = heap.pop() {
            if d > dist[i as usize] {
                continue;
            }
            neighbours(env, i, |j, c| {
                let nd = d + c;
                if nd < dist[j as usize] {
                    dist[j as usize] = nd;
                    heap.push(Item(nd, j));
                }
            });
        }
        DistField {
            dist,
            width: env.width(),
        }
    }

    /// Distance at the cell of `p` (infinite outside or in a blocked cell).
    pub fn at(&self, env: &dyn Env, p: V2) -> f32 {
        env.cell_at(p)
            .map_or(f32::INFINITY, |c| self.dist[c as usize])
    }

    /// The direction (unit vector) a target at `p` should head to get
    /// closer to the goal: toward the centre of the best neighbour cell, or
    /// straight at `goal_pos` once in the goal cell or with a clear view of it.
    pub fn direction(&self, env: &dyn Env, p: V2, goal_pos: V2) -> V2 {
        let Some(c) = env.cell_at(p) else {
            return [0.0, 0.0];
        };
        let here = self.dist[c as usize];
        if here == 0.0 || (here < 6.0 && env.line_of_sight(p, goal_pos)) {
            return crate::geom::unit(crate::geom::sub(goal_pos, p));
        }
        let mut best = (here, c);
        neighbours(env, c, |j, _| {
            let d = self.dist[j as usize];
            if d < best.0 {
                best = (d, j);
            }
        });
        if best.1 == c {
            return [0.0, 0.0];
        }
        let _ = self.width;
        crate::geom::unit(crate::geom::sub(env.cell_center(best.1), p))
    }
}
