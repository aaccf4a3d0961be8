//! Standardised regression coefficients (SRC): the least-squares fit of the standardised output
//! on the standardised parameters.
//!
//! With every parameter column and the output scaled to mean 0 and standard deviation 1, the
//! least-squares coefficients `β_j` of `y* = Σ β_j x_j*` are the SRCs: the change of the output,
//! in its standard deviations, per standard deviation of parameter `j`, the others held. For a
//! linear model of independent parameters `β_j = c_j σ_j / σ_y` and `β_j²` is the share of the
//! variance (the first-order Sobol' index); `R²` says how much of the output a linear model
//! explains (near 1: trust the SRCs; well below: use the Sobol' indices). Saltelli et al.,
//! *Global Sensitivity Analysis: The Primer* (Wiley 2008), §1.2.5. The fit is a singular value
//! decomposition (nalgebra), which reports collinear parameters rather than dividing by zero.

use crate::{Error, Invalid, Result};
use nalgebra::{DMatrix, DVector};

/// Smallest ratio of the least to the largest singular value of the standardised parameters
/// accepted: below, two parameters (or combinations) vary together and their coefficients
/// cannot be told apart.
const MIN_CONDITION_RATIO: f64 = 1e-10;

/// Standardised regression coefficients and the fit's coefficient of determination.
#[derive(Debug, Clone, PartialEq)]
pub struct Src {
    /// `β_j` for each parameter (column), dimensionless.
    pub coefficients: Vec<f64>,
    /// `R² = 1 − SS_res/SS_tot` of the linear fit, dimensionless, in [0, 1].
    pub r2: f64,
}

/// Mean and standard deviation (divisor `n − 1`) of `x`.
fn mean_std(x: impl Iterator<Item = f64> + Clone) -> (f64, f64) {
    let n = x.clone().count() as f64;
    let mean = x.clone().sum::<f64>() / n;
    let var = x.map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (mean, var.sqrt())
}

/// The SRCs of the output `y` on the parameters `x` (one row per run, one column per
/// parameter, as the runs were drawn). Invalid when the rows and outputs differ in number or
/// width, there are fewer than `k + 2` runs for `k` parameters, or a value is not finite; a
/// numerical failure when a parameter or the output is constant or the parameters are
/// collinear.
pub fn src<R: AsRef<[f64]>>(x: &[R], y: &[f64]) -> Result<Src> {
    let n = y.len();
    let k = x.first().map_or(0, |r| r.as_ref().len());
    if x.len() != n || k == 0 || x.iter().any(|r| r.as_ref().len() != k) {
        return Err(Invalid::option(
            "parameters",
            format!("{} rows for {n} outputs", x.len()),
            "one row of the same parameters per output",
        )
        .into());
    }
    if n < k + 2 {
        return Err(Invalid::option(
            "samples",
            n,
            format!(
                "a regression on {k} parameters needs at least {} runs",
                k + 2
            ),
        )
        .into());
    }
    if y.iter()
        .chain(x.iter().flat_map(|r| r.as_ref()))
        .any(|v| !v.is_finite())
    {
        return Err(Invalid::option("outputs", "a non-finite value", "must be finite").into());
    }
    let (my, sy) = mean_std(y.iter().copied());
    if sy <= 0.0 || !sy.is_finite() {
        return Err(Error::numerical(
            "regression: the output is constant (or its spread overflows)",
        ));
    }
    let mut z = DMatrix::zeros(n, k);
    for j in 0..k {
        let (m, s) = mean_std(x.iter().map(|r| r.as_ref()[j]));
        if s <= 0.0 || !s.is_finite() {
            return Err(Error::numerical(format!(
                "regression: parameter column {j} is constant (or its spread overflows)"
            )));
        }
        for (i, r) in x.iter().enumerate() {
            z[(i, j)] = (r.as_ref()[j] - m) / s;
        }
    }
    let ys = DVector::from_iterator(n, y.iter().map(|v| (v - my) / sy));
    let svd = z.clone().svd(true, true);
    let (smax, smin) = (svd.singular_values.max(), svd.singular_values.min());
    if smin <= MIN_CONDITION_RATIO * smax {
        return Err(Error::numerical(format!(
            "regression: the parameters are collinear (singular values {smin:e} to {smax:e})"
        )));
    }
    let beta = svd
        .solve(&ys, 0.0)
        .map_err(|e| Error::numerical(format!("regression: {e}")))?;
    let residual = &ys - &z * &beta;
    let r2 = 1.0 - residual.norm_squared() / ys.norm_squared();
    Ok(Src {
        coefficients: beta.iter().copied().collect(),
        r2,
    })
}
