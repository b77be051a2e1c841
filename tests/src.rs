//! Workspace-level integration and golden tests live in `tests/tests/`.
//!
//! This library holds only helpers shared by them: [`Rng`], a small
//! deterministic xorshift64 generator (same numbers on every machine, no
//! dependency), with samplers for adversarial floats, and
//! [`external_maps_dir`], where the shared set of third-party maps lives
//! (a test that needs it fails, saying so, where it is missing).

use std::path::PathBuf;

/// The shared external map set: `$MTR_EXTERNAL_MAPS` if set, else
/// `../shared/maps/external` beside the repository (where CI has it).
///
/// # Panics
/// When that folder does not exist, with a message saying where it was
/// looked for and how to provide it: the tests that use it fail rather than
/// pass without having run. The project's own copies in `maps/external/`
/// need no set-up.
pub fn external_maps_dir() -> PathBuf {
    let dir = match std::env::var_os("MTR_EXTERNAL_MAPS") {
        Some(d) => PathBuf::from(d),
        None => PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/maps/external"),
    };
    assert!(
        dir.is_dir(),
        "the shared external map set is missing: no folder {}; put the set at \
         ../shared/maps/external beside the repository (as CI does) or set \
         MTR_EXTERNAL_MAPS to its folder",
        dir.display()
    );
    dir
}

/// Every file one folder below `dir` (the external set keeps each source
/// repository's files in a folder of its own), sorted by path.
pub fn external_map_files(dir: &std::path::Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .into_iter()
        .flatten()
        .flatten()
        .flat_map(|d| std::fs::read_dir(d.path()).into_iter().flatten().flatten())
        .map(|e| e.path())
        .filter(|p| p.is_file())
        .collect();
    files.sort();
    files
}

/// xorshift64 (Marsaglia); a zero seed is replaced by a fixed non-zero one.
#[derive(Clone, Debug)]
pub struct Rng(pub u64);

impl Rng {
    /// A generator from `seed` (0 is mapped to a fixed non-zero seed).
    pub fn new(seed: u64) -> Rng {
        Rng(if seed == 0 {
            0x9e37_79b9_7f4a_7c15
        } else {
            seed
        })
    }
    /// Next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        if self.0 == 0 {
            self.0 = 0x9e37_79b9_7f4a_7c15;
        }
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
    /// Uniform in `0..n` (`0` when `n == 0`).
    pub fn below(&mut self, n: u64) -> u64 {
        if n == 0 { 0 } else { self.next_u64() % n }
    }
    /// Uniform in `[0, 1)`.
    pub fn unit(&mut self) -> f32 {
        (self.next_u64() >> 40) as f32 / (1u64 << 24) as f32
    }
    /// Uniform in `[lo, hi)`.
    pub fn range(&mut self, lo: f32, hi: f32) -> f32 {
        lo + self.unit() * (hi - lo)
    }
    /// A `true` with probability 1/`n`.
    pub fn one_in(&mut self, n: u64) -> bool {
        self.below(n) == 0
    }
    /// An adversarial float: NaN, ±inf, ±huge, ±tiny, ±0, subnormal, max,
    /// raw random bits, or (half the time) a plain value in `[lo, hi)`.
    pub fn nasty(&mut self, lo: f32, hi: f32) -> f32 {
        match self.below(24) {
            0 => f32::NAN,
            1 => f32::INFINITY,
            2 => f32::NEG_INFINITY,
            3 => 1e30,
            4 => -1e30,
            5 => f32::MAX,
            6 => f32::MIN,
            7 => 1e-30,
            8 => -1e-30,
            9 => 0.0,
            10 => -0.0,
            11 => f32::from_bits(1), // smallest subnormal
            12 => f32::from_bits(self.next_u64() as u32),
            13 => -self.range(lo, hi),
            14 => self.range(lo, hi) * 1e6,
            _ => self.range(lo, hi),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Rng;

    #[test]
    fn deterministic_and_in_range() {
        let mut a = Rng::new(7);
        let mut b = Rng::new(7);
        for _ in 0..1000 {
            assert_eq!(a.next_u64(), b.next_u64());
            let u = a.unit();
            b.unit();
            assert!((0.0..1.0).contains(&u));
            assert!(a.below(5) < 5);
            b.below(5);
        }
        assert_eq!(Rng::new(0).below(0), 0);
    }
}
