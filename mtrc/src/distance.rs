//! Exact Euclidean distance transform and feature transform of a [`Grid`].
//!
//! In: an occupancy grid. Out: a [`DistanceField`] giving, for every cell,
//! the squared Euclidean distance from its centre to the centre of the
//! nearest blocked cell, and which cell that is (the *feature transform*).
//!
//! **Border rule.** Cells outside the grid count as blocked (the same rule as
//! [`Grid::is_blocked`]): the grid is surrounded by a one-cell ring of virtual
//! obstacle cells at columns `-1` and `width`, rows `-1` and `height`. So the
//! distance of a free cell on the grid edge is 1, and the medial axis built on
//! this field stays inside the grid. A nearest obstacle on that virtual ring
//! has no cell index: [`DistanceField::nearest`] is `u32::MAX` there, and
//! [`DistanceField::feature`] still gives its `(column, row)`.
//!
//! **Method.** Felzenszwalb & Huttenlocher, "Distance transforms of sampled
//! functions" (Theory of Computing 8, 2012): a first pass along every column
//! finds the nearest blocked row (two linear scans), a second pass along every
//! row takes the lower envelope of the parabolas `(x − q)² + g(q)`, carrying
//! the argmin so that the nearest cell comes out with the distance. All
//! arithmetic is in exact integers (breakpoints of the envelope are compared
//! as fractions by cross-multiplication), so `dist2` is the exact squared
//! distance, not an approximation. Time and memory are O(width · height).
//! Ties between equally near obstacle cells are broken deterministically
//! (by the envelope order), never by thread timing: rows are computed in
//! parallel but each row only writes its own slice.
//!
//! Invariant kept: for every cell `i`, `dist2[i]` equals the squared distance
//! (in cells²) from cell `i`'s centre to `feature[i]`'s centre, `feature[i]`
//! is a blocked cell or a virtual border cell, and no blocked or border cell
//! is nearer. Blocked cells have `dist2 = 0` and are their own feature.

use crate::map::Grid;
use rayon::prelude::*;

/// Distance and feature transform of a grid. [Size of every vector: width·height, row-major]
#[derive(Clone, Debug, PartialEq)]
pub struct DistanceField {
    /// Number of columns. [Unit: cells]
    pub width: u32,
    /// Number of rows. [Unit: cells]
    pub height: u32,
    /// Squared distance from the cell centre to the nearest blocked cell
    /// centre (virtual border cells included); an exact integer stored as
    /// `f64`. [Unit: cells²]
    pub dist2: Vec<f64>,
    /// Index of the nearest blocked cell, or `u32::MAX` when the nearest
    /// obstacle is a virtual cell outside the grid (see [`DistanceField::feature`]).
    pub nearest: Vec<u32>,
    /// `(column, row)` of the nearest blocked cell; may be `-1`, `width` or
    /// `height` for the virtual border ring. [Unit: cells]
    pub feature: Vec<[i32; 2]>,
}

impl DistanceField {
    /// Distance of cell `i`'s centre to the nearest obstacle centre. [Unit: cells]
    pub fn dist(&self, i: usize) -> f64 {
        self.dist2[i].sqrt()
    }
}

/// Exact squared Euclidean distance transform plus feature transform; see the
/// module docs for the border rule and the invariant. O(width · height).
pub fn distance_transform(grid: &Grid) -> DistanceField {
    let w = grid.width as usize;
    let h = grid.height as usize;
    let n = w * h;
    if n == 0 {
        return DistanceField {
            width: grid.width,
            height: grid.height,
            dist2: Vec::new(),
            nearest: Vec::new(),
            feature: Vec::new(),
        };
    }
    // Padded grid: one virtual blocked cell on every side. Padded column
    // `pc = c + 1`, padded row `pr = r + 1`.
    let pw = w + 2;
    let ph = h + 2;
    let blocked = |pc: usize, pr: usize| -> bool {
        pc == 0 || pr == 0 || pc == pw - 1 || pr == ph - 1 || grid.blocked[(pr - 1) * w + (pc - 1)]
    };

    // Pass 1 (columns): nearest blocked padded row in the same column, for
    // the h inner rows and all pw padded columns. Row-major scans.
    let mut up = vec![0u32; pw * ph];
    for pr in 0..ph {
        for pc in 0..pw {
            up[pr * pw + pc] = if blocked(pc, pr) {
                pr as u32
            } else {
                up[(pr - 1) * pw + pc]
            };
        }
    }
    let mut near_row = up; // reuse: becomes the nearest blocked row
    let mut down = vec![(ph - 1) as u32; pw];
    for pr in (0..ph).rev() {
        for pc in 0..pw {
            if blocked(pc, pr) {
                down[pc] = pr as u32;
            }
            let u = near_row[pr * pw + pc];
            let d = down[pc];
            // Prefer the row above on a tie (deterministic).
            near_row[pr * pw + pc] = if (pr as u32 - u) <= (d - pr as u32) {
                u
            } else {
                d
            };
        }
    }

    // Pass 2 (rows): lower envelope per inner row, in parallel by row.
    let mut dist2 = vec![0f64; n];
    let mut nearest = vec![0u32; n];
    let mut feature = vec![[0i32; 2]; n];
    dist2
        .par_chunks_mut(w)
        .zip(nearest.par_chunks_mut(w))
        .zip(feature.par_chunks_mut(w))
        .enumerate()
        .for_each_init(
            || Envelope::new(pw),
            |env, (r, ((d_row, n_row), f_row))| {
                let pr = r + 1;
                let rows = &near_row[pr * pw..(pr + 1) * pw];
                for (pc, f) in env.f.iter_mut().enumerate() {
                    let dr = rows[pc] as i64 - pr as i64;
                    *f = dr * dr;
                }
                env.run();
                for c in 0..w {
                    let pc = c + 1;
                    let q = env.arg[pc] as usize;
                    let fc = q as i32 - 1;
                    let fr = rows[q] as i32 - 1;
                    d_row[c] = env.d[pc] as f64;
                    f_row[c] = [fc, fr];
                    n_row[c] = if fc >= 0 && fr >= 0 && (fc as usize) < w && (fr as usize) < h {
                        (fr as usize * w + fc as usize) as u32
                    } else {
                        u32::MAX
                    };
                }
            },
        );
    DistanceField {
        width: grid.width,
        height: grid.height,
        dist2,
        nearest,
        feature,
    }
}

/// Scratch space for one 1-D lower envelope of parabolas (FH 2012, §2.1),
/// with exact rational breakpoints.
struct Envelope {
    /// Input: `f[q]`, finite. [Unit: cells²]
    f: Vec<i64>,
    /// Output: `min_q (x − q)² + f[q]`. [Unit: cells²]
    d: Vec<i64>,
    /// Output: the argmin `q`.
    arg: Vec<u32>,
    /// Parabola indices of the envelope.
    v: Vec<usize>,
    /// Breakpoints `z[k] = num / den` (den > 0), `den == 0` meaning ±∞.
    z: Vec<(i64, i64)>,
}

const NEG_INF: (i64, i64) = (-1, 0);
const POS_INF: (i64, i64) = (1, 0);

impl Envelope {
    fn new(n: usize) -> Envelope {
        Envelope {
            f: vec![0; n],
            d: vec![0; n],
            arg: vec![0; n],
            v: vec![0; n],
            z: vec![NEG_INF; n + 1],
        }
    }

    fn run(&mut self) {
        let n = self.f.len();
        let f = &self.f;
        let mut k = 0usize;
        self.v[0] = 0;
        self.z[0] = NEG_INF;
        self.z[1] = POS_INF;
        for q in 1..n {
            let qi = q as i64;
            let s = loop {
                let p = self.v[k] as i64;
                let num = (f[q] + qi * qi) - (f[p as usize] + p * p);
                let den = 2 * (qi - p);
                // s <= z[k] ?
                let zk = self.z[k];
                let le = if zk.1 == 0 {
                    zk.0 > 0
                } else {
                    num * zk.1 <= zk.0 * den
                };
                if le {
                    // z[0] = −∞, so this never runs with k == 0.
                    k -= 1;
                } else {
                    break (num, den);
                }
            };
            k += 1;
            self.v[k] = q;
            self.z[k] = s;
            self.z[k + 1] = POS_INF;
        }
        k = 0;
        for x in 0..n {
            let xi = x as i64;
            loop {
                let z = self.z[k + 1];
                // z < x ?
                let lt = if z.1 == 0 { z.0 < 0 } else { z.0 < xi * z.1 };
                if lt {
                    k += 1;
                } else {
                    break;
                }
            }
            let q = self.v[k];
            let dq = xi - q as i64;
            self.d[x] = dq * dq + f[q];
            self.arg[x] = q as u32;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Small deterministic PRNG (xorshift64*), so tests need no dependency.
    pub(crate) struct Rng(u64);
    impl Rng {
        pub(crate) fn new(seed: u64) -> Rng {
            Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
        }
        pub(crate) fn next(&mut self) -> u64 {
            self.0 ^= self.0 >> 12;
            self.0 ^= self.0 << 25;
            self.0 ^= self.0 >> 27;
            self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
        }
        pub(crate) fn below(&mut self, n: u64) -> u64 {
            self.next() % n
        }
    }

    fn random_grid(rng: &mut Rng, w: u32, h: u32, density_pct: u64) -> Grid {
        let mut g = Grid::new_free(w, h, 1.0, [0.0, 0.0]);
        for b in g.blocked.iter_mut() {
            *b = rng.below(100) < density_pct;
        }
        g
    }

    /// Brute force: min over all blocked cells and the virtual border ring.
    fn brute(grid: &Grid) -> Vec<i64> {
        let (w, h) = (grid.width as i64, grid.height as i64);
        let mut obstacles = Vec::new();
        for r in -1..=h {
            for c in -1..=w {
                if grid.is_blocked(c, r) {
                    obstacles.push((c, r));
                }
            }
        }
        let mut out = Vec::new();
        for r in 0..h {
            for c in 0..w {
                let best = obstacles
                    .iter()
                    .map(|&(oc, or)| (oc - c).pow(2) + (or - r).pow(2))
                    .min()
                    .unwrap();
                out.push(best);
            }
        }
        out
    }

    fn check(grid: &Grid) {
        let df = distance_transform(grid);
        let want = brute(grid);
        let w = grid.width as i64;
        for (i, &want_i) in want.iter().enumerate() {
            let (c, r) = (i as i64 % w, i as i64 / w);
            assert_eq!(df.dist2[i], want_i as f64, "dist2 at cell ({c}, {r})");
            let [fc, fr] = df.feature[i];
            assert!(
                grid.is_blocked(fc as i64, fr as i64),
                "feature of ({c}, {r}) is not blocked"
            );
            let d2 = (fc as i64 - c).pow(2) + (fr as i64 - r).pow(2);
            assert_eq!(
                d2, want_i,
                "feature of ({c}, {r}) is not at the exact distance"
            );
            let inside = fc >= 0 && fr >= 0 && (fc as i64) < w && (fr as i64) < grid.height as i64;
            if inside {
                assert_eq!(df.nearest[i] as i64, fr as i64 * w + fc as i64);
            } else {
                assert_eq!(df.nearest[i], u32::MAX);
            }
            if grid.blocked[i] {
                assert_eq!(df.dist2[i], 0.0);
                assert_eq!(df.nearest[i] as usize, i);
            }
        }
    }

    #[test]
    fn matches_brute_force_on_random_grids() {
        let mut rng = Rng::new(7);
        for case in 0..300 {
            let w = 1 + rng.below(24) as u32;
            let h = 1 + rng.below(24) as u32;
            let density = [0, 1, 3, 10, 30, 60, 95][case % 7];
            let g = random_grid(&mut rng, w, h, density);
            check(&g);
        }
    }

    #[test]
    fn matches_brute_force_on_a_larger_sparse_grid() {
        let mut rng = Rng::new(11);
        let g = random_grid(&mut rng, 97, 61, 1);
        check(&g);
    }

    #[test]
    fn empty_and_all_free_grids() {
        let g = Grid::new_free(0, 0, 1.0, [0.0, 0.0]);
        let df = distance_transform(&g);
        assert!(df.dist2.is_empty());
        // All free 5×3: distance is to the border ring.
        let g = Grid::new_free(5, 3, 1.0, [0.0, 0.0]);
        let df = distance_transform(&g);
        assert_eq!(df.dist2[g.index(2, 1)], 4.0);
        assert_eq!(df.dist2[g.index(0, 0)], 1.0);
        assert!(df.nearest.iter().all(|&n| n == u32::MAX));
    }

    #[test]
    fn same_result_with_one_and_two_threads() {
        let mut rng = Rng::new(13);
        let g = random_grid(&mut rng, 300, 200, 4);
        let run = |t: usize| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(t)
                .build()
                .unwrap()
                .install(|| distance_transform(&g))
        };
        assert_eq!(run(1), run(2));
    }

    #[test]
    fn deterministic() {
        let mut rng = Rng::new(3);
        let g = random_grid(&mut rng, 130, 70, 5);
        assert_eq!(distance_transform(&g), distance_transform(&g));
    }
}
