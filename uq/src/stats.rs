//! Sample statistics and the risk measures every method reports.

use serde::{Deserialize, Serialize};

/// Risk measures of one QoI, in the QoI's unit.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RiskMeasures {
    /// Mean E\[y\].
    pub mean: f64,
    /// Standard deviation √Var\[y\] (Bessel-corrected, ddof = 1, when estimated from a
    /// sample).
    pub std: f64,
    /// 95th percentile.
    pub p95: f64,
}

impl RiskMeasures {
    /// Relative errors |est − ref| / |ref| of each measure against a reference.
    pub fn relative_errors(&self, reference: &RiskMeasures) -> RiskMeasures {
        let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
        RiskMeasures {
            mean: rel(self.mean, reference.mean),
            std: rel(self.std, reference.std),
            p95: rel(self.p95, reference.p95),
        }
    }
    /// The three measures as an array `[mean, std, p95]`.
    pub fn as_array(&self) -> [f64; 3] {
        [self.mean, self.std, self.p95]
    }
}

/// Arithmetic mean Σx / n of a sample (NaN when it is empty).
pub fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}

/// Sample standard deviation with Bessel's correction (ddof = 1).
pub fn std_dev(x: &[f64]) -> f64 {
    let m = mean(x);
    let n = x.len() as f64;
    (x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / (n - 1.0)).sqrt()
}

/// Percentile `q` ∈ [0, 100] of already sorted data by linear interpolation between
/// order statistics: h = (n − 1) q/100, x_⌊h⌋ + (h − ⌊h⌋)(x_⌊h⌋+1 − x_⌊h⌋)
/// (Hyndman & Fan 1996 definition 7, numpy's default).
pub fn percentile_sorted(sorted: &[f64], q: f64) -> f64 {
    let n = sorted.len();
    if n == 0 {
        return f64::NAN;
    }
    let h = (n - 1) as f64 * q / 100.0;
    let lo = h.floor() as usize;
    if lo + 1 >= n {
        return sorted[n - 1];
    }
    sorted[lo] + (h - lo as f64) * (sorted[lo + 1] - sorted[lo])
}

/// Percentile of unsorted data (see [`percentile_sorted`]).
pub fn percentile(x: &[f64], q: f64) -> f64 {
    let mut s = x.to_vec();
    s.sort_by(|a, b| a.total_cmp(b));
    percentile_sorted(&s, q)
}

/// Mean, sample standard deviation and 95th percentile of a sample.
pub fn risk_from_samples(x: &[f64]) -> RiskMeasures {
    RiskMeasures {
        mean: mean(x),
        std: std_dev(x),
        p95: percentile(x, 95.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentile_matches_numpy_linear() {
        // numpy.percentile([3, 1, 4, 1, 5, 9, 2, 6], 95) = 7.949999999999999
        let x = [3.0, 1.0, 4.0, 1.0, 5.0, 9.0, 2.0, 6.0];
        assert!((percentile(&x, 95.0) - 7.95).abs() < 1e-12);
        assert_eq!(percentile(&x, 100.0), 9.0);
        assert_eq!(percentile(&x, 0.0), 1.0);
        assert!((std_dev(&[1.0, 2.0, 3.0, 4.0]) - 1.2909944487358056).abs() < 1e-15);
    }
}
