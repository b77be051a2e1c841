//! `MtrMap::line_of_sight` against an independent oracle: the project's grid rule
//! evaluated cell by cell and vertex by vertex in exact integer arithmetic
//! (segment/open-square clipping; quadrant sides from corner cross
//! products), on random grids and random segments whose endpoints lie on
//! a 1/16-cell lattice (so grid vertices and edges are hit often).
use mtr_format::write::{FileInput, write};
use mtr_runtime::MtrMap;

struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
    fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
}

fn grid_file(w: u32, h: u32, blocked: &[bool]) -> Vec<u8> {
    write(&FileInput {
        name: "t",
        source_hash: 0,
        lambda: 1.0,
        width: w,
        height: h,
        cell_size: 1.0,
        origin: [0.0, 0.0],
        blocked,
        mtrs: &[],
        overlaps: &[],
    })
    .unwrap()
}

/// Scale of the oracle's integer lattice per cell.
const S: i64 = 16;

fn oracle(w: i64, h: i64, blocked: &[bool], a: [i64; 2], b: [i64; 2]) -> bool {
    let bl = |c: i64, r: i64| c < 0 || r < 0 || c >= w || r >= h || blocked[(r * w + c) as usize];
    let inside = |p: [i64; 2]| p[0] >= 0 && p[1] >= 0 && p[0] <= w * S && p[1] <= h * S;
    if !inside(a) || !inside(b) {
        return false;
    }
    let d = [b[0] - a[0], b[1] - a[1]];
    // Interior test: parameter interval of the open slab c < x < c+1, as
    // rationals num/den with den = |d| (> 0) or unbounded.
    // Represent t as fraction over common denominator D = lcm-free: use
    // t = u / (dx·dy stuff)… simpler: compare with cross-multiplication.
    for r in 0..h {
        for c in 0..w {
            if !bl(c, r) {
                continue;
            }
            if seg_hits_open_square(a, d, c * S, r * S) {
                return false;
            }
        }
    }
    if d == [0, 0] {
        return true;
    }
    for l in 0..=h {
        for k in 0..=w {
            let v = [k * S, l * S];
            // On the closed segment?
            let rel = [v[0] - a[0], v[1] - a[1]];
            if rel[0] * d[1] - rel[1] * d[0] != 0 {
                continue;
            }
            let dot = rel[0] * d[0] + rel[1] * d[1];
            if dot < 0 || dot > d[0] * d[0] + d[1] * d[1] {
                continue;
            }
            // Side of each quadrant: all corners on one side (cross ≥ 0 or
            // ≤ 0, not all 0).
            let side = |qc: i64, qr: i64| -> i32 {
                let (x0, y0) = (qc * S, qr * S);
                let mut pos = false;
                let mut neg = false;
                for (cx, cy) in [(x0, y0), (x0 + S, y0), (x0, y0 + S), (x0 + S, y0 + S)] {
                    let cr = d[0] * (cy - v[1]) - d[1] * (cx - v[0]);
                    pos |= cr > 0;
                    neg |= cr < 0;
                }
                match (pos, neg) {
                    (true, false) => 1,
                    (false, true) => -1,
                    _ => 0, // split by the line
                }
            };
            let q = [(k - 1, l - 1), (k, l), (k, l - 1), (k - 1, l)]; // SW, NE, SE, NW
            for (p0, p1) in [(q[0], q[1]), (q[2], q[3])] {
                let s0 = side(p0.0, p0.1);
                let s1 = side(p1.0, p1.1);
                if s0 * s1 < 0 && bl(p0.0, p0.1) && bl(p1.0, p1.1) {
                    return false;
                }
            }
        }
    }
    true
}

/// Does the closed segment a + t·d, t ∈ [0, 1], meet the open square
/// (x0, x0+S) × (y0, y0+S)? Exact: t as rationals compared by
/// cross-multiplication over the positive denominator.
fn seg_hits_open_square(a: [i64; 2], d: [i64; 2], x0: i64, y0: i64) -> bool {
    // Each slab gives an open interval (lo, hi) of t in units of 1/den.
    // Work with t scaled by D = |dx|·|dy| (or 1) to stay integral.
    let adx = d[0].abs().max(1);
    let ady = d[1].abs().max(1);
    let den = adx * ady; // t = num / den
    let slab = |p: i64, dp: i64, lo_edge: i64, ad_other: i64| -> Option<(i64, i64)> {
        if dp == 0 {
            return if p > lo_edge && p < lo_edge + S {
                Some((i64::MIN / 4, i64::MAX / 4))
            } else {
                None
            };
        }
        // t at x = e: (e − p)/dp → num over den: (e − p)·sign·ad_other
        let t1 = (lo_edge - p) * dp.signum() * ad_other;
        let t2 = (lo_edge + S - p) * dp.signum() * ad_other;
        Some((t1.min(t2), t1.max(t2)))
    };
    let Some((lx, hx)) = slab(a[0], d[0], x0, ady) else {
        return false;
    };
    let Some((ly, hy)) = slab(a[1], d[1], y0, adx) else {
        return false;
    };
    let lo = lx.max(ly);
    let hi = hx.min(hy);
    lo < hi && lo < den && hi > 0
}

#[test]
fn matches_oracle_on_random_grids() {
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let mut checked = 0;
    let mut blocked_count = 0;
    for _ in 0..300 {
        let w = 1 + rng.below(7) as i64;
        let h = 1 + rng.below(7) as i64;
        let density = rng.below(60);
        let blocked: Vec<bool> = (0..w * h).map(|_| rng.below(100) < density).collect();
        let bytes = grid_file(w as u32, h as u32, &blocked);
        let m = MtrMap::from_bytes(&bytes).unwrap();
        for _ in 0..200 {
            // Coarse lattice (half cells) half of the time to hit vertices.
            let coarse = rng.below(2) == 0;
            let pt = |rng: &mut Rng| -> [i64; 2] {
                if coarse {
                    [
                        (rng.below(2 * w as u64 + 3) as i64 - 1) * S / 2,
                        (rng.below(2 * h as u64 + 3) as i64 - 1) * S / 2,
                    ]
                } else {
                    [
                        rng.below((w * S + 1) as u64) as i64,
                        rng.below((h * S + 1) as u64) as i64,
                    ]
                }
            };
            let a = pt(&mut rng);
            let b = if rng.below(10) == 0 { a } else { pt(&mut rng) };
            let want = oracle(w, h, &blocked, a, b);
            let fa = [a[0] as f32 / S as f32, a[1] as f32 / S as f32];
            let fb = [b[0] as f32 / S as f32, b[1] as f32 / S as f32];
            let got = m.line_of_sight(fa, fb);
            assert_eq!(got, want, "grid {w}x{h} {blocked:?} a={fa:?} b={fb:?}");
            assert_eq!(m.line_of_sight(fb, fa), want, "reverse: a={fa:?} b={fb:?}");
            checked += 1;
            blocked_count += usize::from(!want);
        }
    }
    assert!(
        blocked_count > checked / 10 && blocked_count < checked * 9 / 10,
        "{blocked_count}/{checked}"
    );
}

#[test]
fn named_cases() {
    // 2x2 grid with a diagonal pinch: cells (0,0) and (1,1) blocked.
    let blocked = [true, false, false, true];
    let bytes = grid_file(2, 2, &blocked);
    let m = MtrMap::from_bytes(&bytes).unwrap();
    // Through the pinch vertex (1,1) from (1,0)-cell to (0,1)-cell: blocked.
    assert!(!m.line_of_sight([1.5, 0.5], [0.5, 1.5]));
    // Grazing the corner of one blocked cell only: allowed.
    let bytes1 = grid_file(2, 2, &[true, false, false, false]);
    let m1 = MtrMap::from_bytes(&bytes1).unwrap();
    assert!(m1.line_of_sight([1.5, 0.5], [0.5, 1.5]));
    // Along an edge of a blocked cell: allowed.
    assert!(m1.line_of_sight([1.0, 0.5], [1.0, 2.0]));
    // Starting on the grid border next to a blocked cell: the outside
    // counts as blocked, so vertex (1, 0) is a pinch.
    assert!(!m1.line_of_sight([1.0, 0.0], [1.0, 2.0]));
    // Through the interior: blocked.
    assert!(!m1.line_of_sight([0.5, 0.5], [1.5, 1.5]));
    assert!(!m1.line_of_sight([0.2, 0.2], [0.2, 0.2]));
    // Outside or NaN: false.
    assert!(!m1.line_of_sight([-0.1, 1.5], [1.5, 1.5]));
    assert!(!m1.line_of_sight([f32::NAN, 1.5], [1.5, 1.5]));
    assert!(m1.line_of_sight([1.5, 1.5], [1.5, 1.5]));
}
