//! Aggregation helpers: mean / standard deviation, and a log-bucketed
//! histogram of planning times so that medians and 99th percentiles over
//! hundreds of thousands of steps need no sample storage.

/// Mean and sample standard deviation (0 for fewer than 2 values).
pub fn mean_std(xs: &[f64]) -> (f64, f64) {
    if xs.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    let n = xs.len() as f64;
    let m = xs.iter().sum::<f64>() / n;
    if xs.len() < 2 {
        return (m, 0.0);
    }
    let v = xs.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (n - 1.0);
    (m, v.sqrt())
}

/// Histogram of durations in ns with buckets 2% wide (relative error ≤ 1%).
#[derive(Clone, Debug, PartialEq)]
pub struct TimeHist {
    counts: Vec<u64>,
    total: u64,
}

const RATIO: f64 = 1.02;
const BUCKETS: usize = 1300; // 1.02^1300 ≈ 1.5e11 ns

impl Default for TimeHist {
    fn default() -> Self {
        TimeHist {
            counts: vec![0; BUCKETS],
            total: 0,
        }
    }
}

impl TimeHist {
    fn bucket(ns: u32) -> usize {
        if ns <= 1 {
            return 0;
        }
        ((ns as f64).ln() / RATIO.ln())
            .floor()
            .min((BUCKETS - 1) as f64) as usize
    }
    /// Adds one sample.
    pub fn add(&mut self, ns: u32) {
        self.counts[Self::bucket(ns)] += 1;
        self.total += 1;
    }
    /// Adds another histogram.
    pub fn merge(&mut self, o: &TimeHist) {
        for (a, b) in self.counts.iter_mut().zip(&o.counts) {
            *a += b;
        }
        self.total += o.total;
    }
    /// Number of samples.
    pub fn len(&self) -> u64 {
        self.total
    }
    /// `true` without samples.
    pub fn is_empty(&self) -> bool {
        self.total == 0
    }
    /// The `q`-quantile (0..1) in µs (bucket geometric centre); NaN when empty.
    pub fn quantile_us(&self, q: f64) -> f64 {
        if self.total == 0 {
            return f64::NAN;
        }
        let rank = ((q * self.total as f64).ceil() as u64).clamp(1, self.total);
        let mut acc = 0u64;
        for (i, c) in self.counts.iter().enumerate() {
            acc += c;
            if acc >= rank {
                return RATIO.powf(i as f64 + 0.5) / 1000.0;
            }
        }
        f64::NAN
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_match_sorting_within_bucket_error() {
        let mut rng = crate::rng::Rng::new(1);
        let mut xs: Vec<u32> = (0..20_000)
            .map(|_| (rng.f32() * rng.f32() * 1e6) as u32 + 50)
            .collect();
        let mut h = TimeHist::default();
        xs.iter().for_each(|&x| h.add(x));
        xs.sort();
        for q in [0.5, 0.99] {
            let exact = xs[(q * xs.len() as f64).ceil() as usize - 1] as f64 / 1000.0;
            let got = h.quantile_us(q);
            assert!((got / exact - 1.0).abs() < 0.025, "q {q}: {got} vs {exact}");
        }
        assert_eq!(mean_std(&[1.0, 3.0]), (2.0, 2f64.sqrt()));
    }
}
