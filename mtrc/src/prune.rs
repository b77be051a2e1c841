//! Dominated-MTR removal and the overlap relation.
//!
//! In: the MTRs of all edges, each a cell list sorted by cell index.
//! Out: which to keep, and for the kept ones the pairs that share a cell.
//! Invariant after [`dominated`]: no kept MTR's cell set is a subset of
//! another kept one's. An MTR A is *dominated* when `cells(A) ⊆ cells(B)` for
//! some other B (intervals play no part: B's cells already give the camera a
//! way to follow any target in A). Ties — equal cell sets — keep the lower
//! index. Empty MTRs are always removed. Every removed MTR is a subset of a
//! kept one (subset is transitive and the kept one of an equal pair has the
//! lower index), so coverage never drops.
//!
//! Cost: a cell → MTRs index; candidates for B are the MTRs holding A's
//! least-shared cell; each check is a merge of two sorted lists.

/// `keep[i]` is false when MTR `i` is dominated (or empty).
/// `cells[i]` must be sorted and free of duplicates. [Size: cells.len()]
pub fn dominated(cells: &[Vec<u32>], n_cells: usize) -> Vec<bool> {
    let index = cell_index(cells, n_cells);
    let mut keep = vec![true; cells.len()];
    for (a, ca) in cells.iter().enumerate() {
        if ca.is_empty() {
            keep[a] = false;
            continue;
        }
        // The cell of A held by the fewest MTRs.
        let pivot = ca
            .iter()
            .min_by_key(|&&c| index[c as usize].len())
            .copied()
            .unwrap_or(0);
        for &b in &index[pivot as usize] {
            let b = b as usize;
            if b == a || cells[b].len() < ca.len() {
                continue;
            }
            // Equal sets: only the higher index is dominated.
            if cells[b].len() == ca.len() && b > a {
                continue;
            }
            if is_subset(ca, &cells[b]) {
                keep[a] = false;
                break;
            }
        }
    }
    keep
}

/// For each cell, the MTRs (indices, increasing) that hold it. [Size: n_cells]
pub fn cell_index(cells: &[Vec<u32>], n_cells: usize) -> Vec<Vec<u32>> {
    let mut index = vec![Vec::new(); n_cells];
    for (m, cs) in cells.iter().enumerate() {
        for &c in cs {
            index[c as usize].push(m as u32);
        }
    }
    index
}

/// Is sorted `a` a subset of sorted `b`?
pub fn is_subset(a: &[u32], b: &[u32]) -> bool {
    let mut j = 0;
    for &x in a {
        while j < b.len() && b[j] < x {
            j += 1;
        }
        if j == b.len() || b[j] != x {
            return false;
        }
        j += 1;
    }
    true
}

/// Pairs `(i, j)`, `i < j`, of MTRs sharing at least one cell, sorted, unique.
pub fn overlaps(cells: &[Vec<u32>], n_cells: usize) -> Vec<(u32, u32)> {
    let mut index = cell_index(cells, n_cells);
    // Many cells share the same owner list: each distinct list once.
    index.retain(|ms| ms.len() > 1);
    index.sort_unstable();
    index.dedup();
    let mut pairs = Vec::new();
    for ms in &index {
        for (k, &i) in ms.iter().enumerate() {
            for &j in &ms[k + 1..] {
                pairs.push((i, j));
            }
        }
    }
    pairs.sort_unstable();
    pairs.dedup();
    pairs
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Brute-force oracle for `dominated`.
    fn oracle(cells: &[Vec<u32>]) -> Vec<bool> {
        let sets: Vec<std::collections::BTreeSet<u32>> =
            cells.iter().map(|c| c.iter().copied().collect()).collect();
        (0..cells.len())
            .map(|a| {
                !sets[a].is_empty()
                    && !(0..cells.len()).any(|b| {
                        b != a && sets[a].is_subset(&sets[b]) && (sets[a] != sets[b] || b < a)
                    })
            })
            .collect()
    }

    #[test]
    fn small_cases() {
        let cells = vec![
            vec![1, 2, 3],
            vec![2, 3],
            vec![1, 2, 3],
            vec![4],
            vec![],
            vec![3, 4],
        ];
        assert_eq!(
            dominated(&cells, 10),
            vec![true, false, false, false, false, true]
        );
        assert_eq!(
            overlaps(&cells, 10),
            vec![(0, 1), (0, 2), (0, 5), (1, 2), (1, 5), (2, 5), (3, 5)]
        );
    }

    #[test]
    fn random_against_oracle() {
        let mut s = 99u64;
        let mut rnd = |n: u64| {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            s % n
        };
        for _ in 0..300 {
            let m = 1 + rnd(8) as usize;
            let cells: Vec<Vec<u32>> = (0..m)
                .map(|_| {
                    let mut v: Vec<u32> = (0..rnd(6)).map(|_| rnd(8) as u32).collect();
                    v.sort_unstable();
                    v.dedup();
                    v
                })
                .collect();
            assert_eq!(dominated(&cells, 8), oracle(&cells), "{cells:?}");
        }
    }
}
