//! Generates the four bundled environments of the paper (Vo and Lien 2010,
//! Fig. 5) as GeoJSON polygon maps: `disc`, `bars`, `islands`, `rss`.
//!
//! `cargo run -p mtrc --example gen_envs -- maps` rewrites
//! `maps/{disc,bars,islands,rss}.geojson`. Deterministic: a fixed-seed
//! xorshift generator and fixed-precision coordinates, so the files are the
//! same bytes on every run. The design choices (sizes, gaps, why) are in
//! `maps/README.md`.
use core::f64::consts::{PI, TAU};
use core::fmt::Write as _;
use std::path::PathBuf;

type P = [f64; 2];

/// xorshift64* in [0, 1).
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn circle(c: P, r: f64, n: usize) -> Vec<P> {
    (0..n)
        .map(|i| {
            let a = i as f64 / n as f64 * TAU;
            [c[0] + r * a.cos(), c[1] + r * a.sin()]
        })
        .collect()
}

fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<P> {
    vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1]]
}

/// A closed ring written GeoJSON style (first vertex repeated), 3 decimals.
fn ring_json(r: &[P]) -> String {
    let mut s = String::from("[");
    for p in r.iter().chain(r.first()) {
        let _ = write!(s, "[{:.3},{:.3}],", p[0], p[1]);
    }
    s.pop();
    s.push(']');
    s
}

fn feature(role: &str, name: &str, ring: &[P]) -> String {
    format!(
        "{{\"type\":\"Feature\",\"properties\":{{\"role\":\"{role}\",\"name\":\"{name}\"}},\"geometry\":{{\"type\":\"Polygon\",\"coordinates\":[{}]}}}}",
        ring_json(ring)
    )
}

fn collection(title: &str, boundary: &[P], obstacles: &[Vec<P>]) -> String {
    let mut f = vec![feature("boundary", "boundary", boundary)];
    for (i, o) in obstacles.iter().enumerate() {
        f.push(feature("obstacle", &format!("obstacle {i}"), o));
    }
    format!(
        "{{\"type\":\"FeatureCollection\",\"name\":\"{title}\",\"features\":[\n{}\n]}}\n",
        f.join(",\n")
    )
}

/// disc: a round arena of radius 48 with three small round pillars.
fn disc() -> String {
    let boundary = circle([50.0, 50.0], 48.0, 160);
    let pillars = vec![
        circle([34.0, 40.0], 3.0, 24),
        circle([64.0, 34.0], 2.5, 24),
        circle([56.0, 66.0], 3.5, 24),
    ];
    collection("disc", &boundary, &pillars)
}

/// bars: three fences of long parallel bars (3 wide) across a 110 x 90 box;
/// each fence leaves narrow gaps of 3 units, at staggered heights.
fn bars() -> String {
    let boundary = rect(0.0, 0.0, 110.0, 90.0);
    let mut obstacles = Vec::new();
    // (fence x, gap centres); ends leave a 3-unit gap to the wall too.
    let fences: [(f64, &[f64]); 3] = [
        (28.0, &[30.0, 62.0]),
        (55.0, &[46.0]),
        (82.0, &[24.0, 58.0]),
    ];
    for (x, gaps) in fences {
        let mut y = 3.0;
        let mut cuts: Vec<f64> = gaps.to_vec();
        cuts.push(87.0 + 1.5);
        for g in cuts {
            let top = g - 1.5;
            if top > y {
                obstacles.push(rect(x - 1.5, y, x + 1.5, top));
            }
            y = g + 1.5;
        }
    }
    collection("bars", &boundary, &obstacles)
}

/// islands: up to 90 small irregular obstacles (radius 2-4.5) in a 100 x 100
/// box, 3-4.5 apart (centre distance minus radii) and 3 from the wall.
fn islands() -> String {
    let boundary = rect(0.0, 0.0, 100.0, 100.0);
    let mut rng = Rng(0x5eed_1a1a_2010_0001);
    let mut placed: Vec<(P, f64)> = Vec::new();
    let mut obstacles = Vec::new();
    let mut tries = 0;
    while placed.len() < 90 && tries < 400_000 {
        tries += 1;
        let r = 2.0 + 2.5 * rng.next();
        let c = [
            3.0 + r + rng.next() * (94.0 - 2.0 * r),
            3.0 + r + rng.next() * (94.0 - 2.0 * r),
        ];
        let gap = 3.0 + 1.5 * rng.next();
        if placed
            .iter()
            .any(|(q, rq)| ((q[0] - c[0]).powi(2) + (q[1] - c[1]).powi(2)).sqrt() < r + rq + gap)
        {
            continue;
        }
        placed.push((c, r));
        // Star-shaped about its centre, so always simple: 7-11 vertices at
        // jittered angles, radii 0.55-1.0 of r.
        let n = 7 + (rng.next() * 5.0) as usize;
        let ring: Vec<P> = (0..n)
            .map(|i| {
                let a = (i as f64 + 0.35 * (rng.next() - 0.5)) / n as f64 * TAU;
                let rad = r * (0.55 + 0.45 * rng.next());
                [c[0] + rad * a.cos(), c[1] + rad * a.sin()]
            })
            .collect();
        obstacles.push(ring);
    }
    collection("islands", &boundary, &obstacles)
}

/// rss: one long sinuous passage 5 wide: seven wavy lanes joined by
/// half-circle turns, in a 100 x 100 box; the passage is the boundary.
fn rss() -> String {
    let width = 5.0;
    let (x0, x1, amp, wave) = (12.0, 88.0, 2.5, 38.0);
    let lanes = 7;
    let pitch = 12.0;
    let y_of = |k: usize, x: f64| 12.0 + k as f64 * pitch + amp * (TAU * (x - x0) / wave).sin();
    // Centreline.
    let mut c: Vec<P> = Vec::new();
    for k in 0..lanes {
        let steps = 76;
        let fwd = k % 2 == 0;
        for i in 0..=steps {
            let t = i as f64 / steps as f64;
            let x = if fwd {
                x0 + t * (x1 - x0)
            } else {
                x1 - t * (x1 - x0)
            };
            c.push([x, y_of(k, x)]);
        }
        if k + 1 < lanes {
            // Half circle from the end of lane k to the start of lane k+1.
            let xe = if fwd { x1 } else { x0 };
            let (ya, yb) = (y_of(k, xe), y_of(k + 1, xe));
            let centre = [xe, (ya + yb) / 2.0];
            let rad = (yb - ya) / 2.0;
            for i in 1..16 {
                let a = -PI / 2.0 + PI * i as f64 / 16.0;
                let dx = rad * a.cos();
                c.push([
                    if fwd { xe + dx } else { xe - dx },
                    centre[1] + rad * a.sin(),
                ]);
            }
        }
    }
    // Offset both sides by width/2 along vertex normals (averaged tangents).
    let n = c.len();
    let mut left = Vec::with_capacity(n);
    let mut right = Vec::with_capacity(n);
    for i in 0..n {
        let a = c[i.saturating_sub(1)];
        let b = c[(i + 1).min(n - 1)];
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let len = (dx * dx + dy * dy).sqrt();
        let (nx, ny) = (-dy / len, dx / len);
        left.push([c[i][0] + nx * width / 2.0, c[i][1] + ny * width / 2.0]);
        right.push([c[i][0] - nx * width / 2.0, c[i][1] - ny * width / 2.0]);
    }
    right.reverse();
    left.extend(right);
    collection("rss", &left, &[])
}

fn main() {
    let dir = PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| "maps".into()));
    for (name, text) in [
        ("disc", disc()),
        ("bars", bars()),
        ("islands", islands()),
        ("rss", rss()),
    ] {
        let path = dir.join(format!("{name}.geojson"));
        if let Err(e) = mtrc::fsutil::write_atomic(&path, text.as_bytes()) {
            eprintln!("error: {}: {e}", path.display());
            std::process::exit(1);
        }
        eprintln!("wrote {}", path.display());
    }
}
