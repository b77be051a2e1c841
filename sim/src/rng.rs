//! A small deterministic pseudo-random generator (SplitMix64), so that every
//! run is reproducible from its seed without an external `rand` dependency.
//!
//! In: a `u64` seed. Out: a stream of `u64`, `f32` in `[0, 1)`, ranges, disc
//! samples. Invariant: the stream depends only on the seed (no global state,
//! no thread or time input), so results are the same whatever the thread count.

/// SplitMix64 (Steele, Lea, Flood 2014): 64-bit state, passes BigCrush, tiny.
#[derive(Clone, Debug)]
pub struct Rng {
    state: u64,
}

impl Rng {
    /// A generator started from `seed`.
    pub fn new(seed: u64) -> Rng {
        Rng { state: seed }
    }

    /// A generator for sub-stream `stream` of `seed` (independent streams for
    /// runs, flocks and cameras that do not shift when another one draws).
    pub fn derive(seed: u64, stream: u64) -> Rng {
        let mut r = Rng::new(seed ^ stream.wrapping_mul(0xD1B5_4A32_D192_ED03));
        r.next_u64();
        Rng::new(r.next_u64() ^ stream)
    }

    /// Next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `[0, 1)`, 24 bits of precision.
    pub fn f32(&mut self) -> f32 {
        (self.next_u64() >> 40) as f32 * (1.0 / (1u64 << 24) as f32)
    }

    /// Uniform in `[lo, hi)`.
    pub fn range(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * self.f32()
    }

    /// Uniform integer in `0..n` (`n > 0`; returns 0 for `n == 0`).
    pub fn below(&mut self, n: u64) -> u64 {
        if n == 0 {
            return 0;
        }
        // Lemire's multiply-shift; the tiny bias is irrelevant here.
        ((self.next_u64() as u128 * n as u128) >> 64) as u64
    }

    /// A point uniformly distributed in the disc of radius `r` round `c`.
    pub fn in_disc(&mut self, c: [f32; 2], r: f32) -> [f32; 2] {
        let rho = r * self.f32().sqrt();
        let th = self.range(0.0, core::f32::consts::TAU);
        [c[0] + rho * th.cos(), c[1] + rho * th.sin()]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reproducible_and_uniformish() {
        let mut a = Rng::new(7);
        let mut b = Rng::new(7);
        for _ in 0..100 {
            assert_eq!(a.next_u64(), b.next_u64());
        }
        let mut r = Rng::derive(1, 2);
        let n = 100_000;
        let mut sum = 0.0f64;
        let mut buckets = [0u32; 10];
        for _ in 0..n {
            let x = r.f32();
            assert!((0.0..1.0).contains(&x));
            sum += x as f64;
            buckets[(x * 10.0) as usize] += 1;
        }
        assert!((sum / n as f64 - 0.5).abs() < 0.01);
        for b in buckets {
            assert!((b as f64 - 10_000.0).abs() < 500.0, "{buckets:?}");
        }
        assert_ne!(Rng::derive(1, 2).next_u64(), Rng::derive(1, 3).next_u64());
    }

    #[test]
    fn disc_samples_inside() {
        let mut r = Rng::new(3);
        for _ in 0..1000 {
            let p = r.in_disc([1.0, 2.0], 0.5);
            assert!(((p[0] - 1.0).powi(2) + (p[1] - 2.0).powi(2)).sqrt() <= 0.5001);
        }
    }
}
