//! The summary of a set of values: mean, standard deviation, percentiles, and the fractions
//! below and above zero (of a paired benefit: the probability that a variant is better).
//!
//! Percentiles interpolate linearly between order statistics, numpy's default (`method =
//! 'linear'`, Hyndman & Fan's type 7): for `n` sorted values `x_0 ≤ … ≤ x_{n−1}`, the `p`-th
//! percentile is at rank `h = (n − 1)·p/100`, `x_⌊h⌋ + (h − ⌊h⌋)(x_⌊h⌋+1 − x_⌊h⌋)`.

use crate::{Invalid, Result};

/// Mean, spread, percentiles and signs of a set of values (in the values' unit, fractions
/// dimensionless).
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    /// Number of values.
    pub count: usize,
    /// Arithmetic mean.
    pub mean: f64,
    /// Sample standard deviation (divisor `n − 1`); 0 for a single value (no spread measured,
    /// kept finite for the outputs).
    pub std: f64,
    /// Smallest value.
    pub min: f64,
    /// 5th percentile.
    pub p5: f64,
    /// Median (50th percentile).
    pub p50: f64,
    /// 95th percentile.
    pub p95: f64,
    /// Largest value.
    pub max: f64,
    /// Fraction of the values below 0.
    pub fraction_negative: f64,
    /// Fraction of the values above 0 (of a paired benefit, the probability that it is
    /// positive).
    pub fraction_positive: f64,
}

impl Summary {
    /// The summary of `values`. Invalid when there is none or one is not finite (a failed run
    /// is left out by the caller, who counts it).
    pub fn of(values: &[f64]) -> Result<Summary> {
        if values.is_empty() {
            return Err(Invalid::option("values", 0, "a summary needs at least one value").into());
        }
        if let Some(v) = values.iter().find(|v| !v.is_finite()) {
            return Err(Invalid::option("values", v, "must be finite").into());
        }
        let n = values.len();
        let mut sorted = values.to_vec();
        sorted.sort_by(f64::total_cmp);
        let mean = values.iter().sum::<f64>() / n as f64;
        let std = if n > 1 {
            (values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
        } else {
            0.0
        };
        let fraction =
            |f: fn(&f64) -> bool| values.iter().filter(|v| f(v)).count() as f64 / n as f64;
        Ok(Summary {
            count: n,
            mean,
            std,
            min: sorted[0],
            p5: percentile(&sorted, 5.0),
            p50: percentile(&sorted, 50.0),
            p95: percentile(&sorted, 95.0),
            max: sorted[n - 1],
            fraction_negative: fraction(|v| *v < 0.0),
            fraction_positive: fraction(|v| *v > 0.0),
        })
    }
}

/// The `p`-th percentile (`p` in per cent, clamped to [0, 100]) of `sorted` (ascending, not
/// empty), interpolated linearly between order statistics as numpy's default.
pub fn percentile(sorted: &[f64], p: f64) -> f64 {
    debug_assert!(!sorted.is_empty());
    let h = (sorted.len() - 1) as f64 * p.clamp(0.0, 100.0) / 100.0;
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(sorted.len() - 1);
    sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// numpy's values, by hand: `np.percentile([1, 2, 3, 4, 10], [5, 50, 95])` = 1.2, 3, 8.8
    /// (ranks 0.2, 2 and 3.8), and `np.std(ddof=1)` = √((9 + 4 + 1 + 0 + 36)/4) = √12.5.
    #[test]
    fn matches_numpy_linear() {
        let s = Summary::of(&[10.0, 2.0, 4.0, 1.0, 3.0]).unwrap();
        assert!((s.p5 - 1.2).abs() < 1e-12 && s.p50 == 3.0 && (s.p95 - 8.8).abs() < 1e-12);
        assert!((s.std - 12.5f64.sqrt()).abs() < 1e-12 && s.mean == 4.0);
        assert_eq!((s.min, s.max, s.count), (1.0, 10.0, 5));
    }

    /// Signs: fractions of values below and above zero (zero is neither).
    #[test]
    fn fractions_of_sign() {
        let s = Summary::of(&[-1.0, 0.0, 2.0, 3.0]).unwrap();
        assert_eq!((s.fraction_negative, s.fraction_positive), (0.25, 0.5));
        let one = Summary::of(&[7.0]).unwrap();
        assert_eq!((one.std, one.p5, one.p95), (0.0, 7.0, 7.0));
        assert!(Summary::of(&[]).is_err() && Summary::of(&[1.0, f64::NAN]).is_err());
    }
}
