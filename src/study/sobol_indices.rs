//! First-order and total Sobol' indices from the outputs of a Saltelli sample, with bootstrap
//! confidence intervals.
//!
//! SALib is the reference for the conventions (`SALib.analyze.sobol.analyze`,
//! `calc_second_order=False`): the outputs are standardised, `(y − mean)/std` over all of them,
//! and with `f_A`, `f_B`, `f_ABi` the outputs of the rows of [`super::saltelli::sample`] and `V`
//! the variance (divisor `2N`) of `[f_A; f_B]`:
//!
//! - first order, Saltelli et al. 2010:
//!   `S_i = mean(f_B · (f_ABi − f_A)) / V`;
//! - total, Jansen 1999: `ST_i = mean((f_A − f_ABi)²) / (2V)`;
//! - confidence: `num_resamples` bootstrap resamples of the base rows (with replacement, the
//!   same rows for every parameter), each re-estimating both indices with its own `V`; the
//!   half-width of the interval is `z_{0.975} · std` of the resampled estimates (divisor
//!   `R − 1`), `z_{0.975}` = 1.959964 for the 95 % level.
//!
//! The bootstrap treats base rows as independent draws; for a random (Monte-Carlo) base that is
//! what they are and the intervals have about their nominal coverage. A Sobol' or Latin
//! hypercube base is more even than independent draws, its error smaller, and the same intervals
//! are conservative (`tests/study_estimators.rs` measures both).
//!
//! **Failed evaluations.** A non-finite output marks a failed run (a draw that makes the model
//! invalid): every base row with a failed run is left out (its `d + 2` outputs together, since
//! the estimators pair them), and [`SobolIndices::dropped_rows`] says how many. The indices are
//! then those of the output over the draws that succeed.

use super::normal::inverse_normal;
use super::rng::{Stream, below, generator};
use crate::{Error, Invalid, Result};

/// SALib's default number of bootstrap resamples.
pub const DEFAULT_RESAMPLES: usize = 100;
/// The confidence level of the intervals.
pub const CONFIDENCE: f64 = 0.95;

/// First-order and total Sobol' indices of each parameter, with the half-widths of their
/// confidence intervals at [`CONFIDENCE`] (the interval is `s1[i] ± s1_conf[i]`).
#[derive(Debug, Clone, PartialEq)]
pub struct SobolIndices {
    /// First-order index of each parameter, dimensionless.
    pub s1: Vec<f64>,
    /// Half-width of the confidence interval of `s1`.
    pub s1_conf: Vec<f64>,
    /// Total index of each parameter, dimensionless.
    pub st: Vec<f64>,
    /// Half-width of the confidence interval of `st`.
    pub st_conf: Vec<f64>,
    /// Base rows used (those whose every run succeeded).
    pub base_rows: usize,
    /// Base rows left out because one of their runs failed (a non-finite output).
    pub dropped_rows: usize,
}

/// The outputs of the kept base rows, standardised: `f_A`, `f_B`, and `f_AB[i]` per parameter.
struct Outputs {
    a: Vec<f64>,
    b: Vec<f64>,
    ab: Vec<Vec<f64>>,
}

/// The Sobol' indices from the outputs `y` of a Saltelli sample of `d` parameters, in the
/// sample's row order ([`super::saltelli::sample`]), with `resamples` bootstrap resamples drawn
/// from `seed` ([`DEFAULT_RESAMPLES`] is SALib's default). Invalid when `y` is not `N·(d + 2)`
/// long or `resamples < 2`; a numerical failure when fewer than 2 base rows succeed or the
/// output does not vary (the indices are then undefined).
pub fn analyze(y: &[f64], d: usize, resamples: usize, seed: u64) -> Result<SobolIndices> {
    if d == 0 || y.is_empty() || !y.len().is_multiple_of(d + 2) {
        return Err(Invalid::option(
            "outputs",
            y.len(),
            format!("a Saltelli sample of d = {d} parameters has N·(d + 2) outputs, N ≥ 2"),
        )
        .into());
    }
    if resamples < 2 {
        return Err(Invalid::option("resamples", resamples, "must be at least 2").into());
    }
    let (out, dropped_rows) = split(y, d)?;
    let n = out.a.len();
    let all: Vec<usize> = (0..n).collect();
    let (s1, st) = estimate(&out, &all);
    let mut rng = generator(seed, Stream::Bootstrap);
    let mut boot_s1 = vec![Vec::with_capacity(resamples); d];
    let mut boot_st = vec![Vec::with_capacity(resamples); d];
    let mut rows = vec![0usize; n];
    for _ in 0..resamples {
        for r in rows.iter_mut() {
            *r = below(&mut rng, n as u64) as usize;
        }
        let (b1, bt) = estimate(&out, &rows);
        for i in 0..d {
            boot_s1[i].push(b1[i]);
            boot_st[i].push(bt[i]);
        }
    }
    let z = inverse_normal(0.5 + CONFIDENCE / 2.0);
    let half = |boot: &[Vec<f64>]| boot.iter().map(|b| z * sample_std(b)).collect::<Vec<_>>();
    let indices = SobolIndices {
        s1,
        s1_conf: half(&boot_s1),
        st,
        st_conf: half(&boot_st),
        base_rows: n,
        dropped_rows,
    };
    let finite = [&indices.s1, &indices.s1_conf, &indices.st, &indices.st_conf]
        .iter()
        .all(|v| v.iter().all(|x| x.is_finite()));
    if !finite {
        return Err(Error::numerical(
            "Sobol' indices: a bootstrap resample has no variance (too few base rows)",
        ));
    }
    Ok(indices)
}

/// The outputs of the base rows whose every run succeeded, standardised, and the number left
/// out.
fn split(y: &[f64], d: usize) -> Result<(Outputs, usize)> {
    let kept: Vec<&[f64]> = y
        .chunks_exact(d + 2)
        .filter(|row| row.iter().all(|v| v.is_finite()))
        .collect();
    let dropped = y.len() / (d + 2) - kept.len();
    if kept.len() < 2 {
        return Err(Error::numerical(format!(
            "Sobol' indices: {} of {} base rows have every run finite; at least 2 are needed",
            kept.len(),
            y.len() / (d + 2)
        )));
    }
    let count = (kept.len() * (d + 2)) as f64;
    let mean = kept.iter().flat_map(|r| r.iter()).sum::<f64>() / count;
    let var = kept
        .iter()
        .flat_map(|r| r.iter())
        .map(|v| (v - mean).powi(2))
        .sum::<f64>()
        / count;
    let std = var.sqrt();
    if !(std > 0.0 && std.is_finite()) {
        return Err(Error::numerical(format!(
            "Sobol' indices: the output does not vary (standard deviation {std:e}), so its \
             variance has no parts to attribute"
        )));
    }
    let z = |v: f64| (v - mean) / std;
    let out = Outputs {
        a: kept.iter().map(|r| z(r[0])).collect(),
        b: kept.iter().map(|r| z(r[d + 1])).collect(),
        ab: (0..d)
            .map(|i| kept.iter().map(|r| z(r[i + 1])).collect())
            .collect(),
    };
    Ok((out, dropped))
}

/// First-order (Saltelli 2010) and total (Jansen) indices over the base rows `rows` (repeats
/// allowed, as in a bootstrap resample).
fn estimate(out: &Outputs, rows: &[usize]) -> (Vec<f64>, Vec<f64>) {
    let n = rows.len() as f64;
    let mean = rows.iter().map(|&r| out.a[r] + out.b[r]).sum::<f64>() / (2.0 * n);
    let var = rows
        .iter()
        .map(|&r| (out.a[r] - mean).powi(2) + (out.b[r] - mean).powi(2))
        .sum::<f64>()
        / (2.0 * n);
    let mut s1 = Vec::with_capacity(out.ab.len());
    let mut st = Vec::with_capacity(out.ab.len());
    for ab in &out.ab {
        let (mut first, mut total) = (0.0, 0.0);
        for &r in rows {
            first += out.b[r] * (ab[r] - out.a[r]);
            total += (out.a[r] - ab[r]).powi(2);
        }
        s1.push(first / n / var);
        st.push(0.5 * total / n / var);
    }
    (s1, st)
}

/// Standard deviation with divisor `n − 1` (numpy's `std(ddof=1)`, as SALib uses).
fn sample_std(x: &[f64]) -> f64 {
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A model of the first parameter alone, `y = x_1`, written out by hand for 4 base rows:
    /// `AB_1` equals `B` and `AB_2` equals `A`, so `S_2 = ST_2 = 0` exactly. With `a_1 = 0, 1,
    /// 2, 3` and `b_1 = 1, 3, 0, 2` (same mean, and `mean(a·b) = mean(a)·mean(b)`, so the
    /// estimators' sampling error vanishes) `S_1 = (3.5 − 2.25)/1.25 = 1` and `ST_1 = ½·10/4/1.25
    /// = 1`, to rounding.
    #[test]
    fn one_parameter_model_by_hand() {
        let (a1, b1) = ([0.0, 1.0, 2.0, 3.0], [1.0, 3.0, 0.0, 2.0]);
        let mut y = Vec::new();
        for r in 0..4 {
            y.extend([a1[r], b1[r], a1[r], b1[r]]); // A, AB_1, AB_2, B
        }
        let s = analyze(&y, 2, 10, 1).unwrap();
        assert!(
            (s.st[0] - 1.0).abs() < 1e-12 && s.st[1].abs() < 1e-15,
            "{s:?}"
        );
        assert!(
            (s.s1[0] - 1.0).abs() < 1e-12 && s.s1[1].abs() < 1e-15,
            "{s:?}"
        );
        assert_eq!((s.base_rows, s.dropped_rows), (4, 0));
    }

    /// A failed run drops its base row; malformed input is refused.
    #[test]
    fn failures_and_refusals() {
        let mut y: Vec<f64> = (0..12).map(|k| (k * 7 % 5) as f64).collect();
        y[5] = f64::NAN;
        let s = analyze(&y, 2, 10, 1).unwrap();
        assert_eq!((s.base_rows, s.dropped_rows), (2, 1));
        assert!(analyze(&y[..11], 2, 10, 1).is_err());
        assert!(analyze(&y, 2, 1, 1).is_err());
        assert!(analyze(&[1.0; 8], 2, 10, 1).is_err());
    }
}
