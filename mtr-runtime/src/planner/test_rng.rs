//! The unit tests' random source: xorshift64, seeded per test, so every
//! test sees the same cases on every run and target.

use super::BINS;

pub(crate) struct Rng(pub(crate) u64);

impl Rng {
    pub(crate) fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }

    /// Uniform in `[0, 1)`, 24 bits.
    pub(crate) fn f(&mut self) -> f32 {
        (self.next() >> 40) as f32 / (1u64 << 24) as f32
    }

    /// A path parameter, often exactly on a bin centre or a bin edge.
    pub(crate) fn param(&mut self) -> f32 {
        let b = BINS as f32;
        match self.next() % 4 {
            0 => ((self.next() % BINS as u64) as f32 + 0.5) / b,
            1 => (self.next() % (BINS as u64 + 1)) as f32 / b,
            _ => self.f(),
        }
    }
}
