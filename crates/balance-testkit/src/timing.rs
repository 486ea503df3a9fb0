//! Quantiles and one-line timing summaries of the benches' sequence
//! statistics and the examples (per-call times in microseconds).

use std::fmt;

/// The `f` quantile (0 to 1) of sorted samples, by the lower index.
pub fn quantile(sorted: &[f64], f: f64) -> f64 {
    sorted[((sorted.len() - 1) as f64 * f) as usize]
}

/// Median, p99 and maximum of per-call times (us).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Summary {
    /// Median (us).
    pub median: f64,
    /// 99th percentile (us).
    pub p99: f64,
    /// Maximum (us).
    pub max: f64,
    /// Number of samples.
    pub n: usize,
}

impl Summary {
    /// The summary of `samples` (sorted here).
    ///
    /// # Panics
    /// On no samples.
    pub fn of(mut samples: Vec<f64>) -> Self {
        samples.sort_by(f64::total_cmp);
        Self {
            median: quantile(&samples, 0.5),
            p99: quantile(&samples, 0.99),
            max: samples[samples.len() - 1],
            n: samples.len(),
        }
    }
}

impl fmt::Display for Summary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "median {:.3} us, p99 {:.3} us, max {:.3} us",
            self.median, self.p99, self.max
        )
    }
}
