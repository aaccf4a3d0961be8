//! Standard errors, correlations and identifiability from the Jacobian at the optimum.
//!
//! With weighted residuals `rᵢ = (modelᵢ − measuredᵢ)/σᵢ` the covariance of the fit variables is
//! `C = (JᵀWJ)⁻¹ = (JᵀJ)⁻¹` (`J = ∂r/∂u`, the weights inside). It is **not** scaled by the
//! reduced `χ²`: the targets' `σ` are stated measurement uncertainties, not relative weights, so
//! the linearised covariance is `(JᵀJ)⁻¹` as it stands (scaling would also be undefined for as
//! many targets as parameters, the usual test campaign, and it would turn the interval into a
//! Student-t one that the synthetic coverage test would not check). The reduced `χ²` is reported
//! and a warning raised when it is implausibly large for its degrees of freedom (the stated
//! uncertainties look too small, or the model cannot represent the test).
//!
//! Identifiability, from the column-scaled Jacobian `J·S⁻¹` (`S` its column norms, so that the
//! test is independent of the parameters' units) and its singular values `s`:
//! - a parameter whose column is zero acts on no target;
//! - the normal matrix is near-singular when its condition number `(s_max/s_min)²` exceeds
//!   [`CONDITION_LIMIT`]; the combination of parameters it cannot determine is the right singular
//!   vector of `s_min`;
//! - fewer residuals than free parameters, or a numerical rank below their number;
//! - a correlation above [`CORRELATION_LIMIT`] in magnitude.
//!
//! Rank-deficient fits get no standard errors (`None`): the linearised covariance does not
//! exist, and a pseudo-inverse's numbers would look like an answer.

use nalgebra::DMatrix;

use super::lm::{Fit, FreeParameter, Scale};

/// Condition number of the column-scaled normal matrix `JᵀJ` above which it is called
/// near-singular: with central differences to ~1e-8 relative, an exactly dependent pair of
/// columns shows up as ≳ 1e12; 1e8 is a correlation of `1 − 2·10⁻⁸`, past which the standard
/// errors are dominated by rounding and differencing noise.
pub const CONDITION_LIMIT: f64 = 1e8;
/// Correlation above which a pair of parameters is reported as poorly separable (the issue's
/// 0.95).
pub const CORRELATION_LIMIT: f64 = 0.95;
/// The normal quantile of a two-sided 95 % interval.
pub const Z95: f64 = 1.959_963_984_540_054;

/// What the Jacobian at the optimum says.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Statistics {
    /// Standard error of each parameter, physical units (delta method, `x·σ_u` for a log one);
    /// `None` when the fit is rank-deficient.
    pub standard_error: Option<Vec<f64>>,
    /// Standard error of each fit variable (`σ_u`; for a log parameter the relative error).
    pub standard_error_u: Option<Vec<f64>>,
    /// The 95 % interval of each parameter `[lo, hi]`, from `u ± 1.96σ_u` (so multiplicative
    /// for a log parameter).
    pub interval95: Option<Vec<[f64; 2]>>,
    /// Correlation matrix of the parameters (rows, `None` when rank-deficient).
    pub correlation: Option<Vec<Vec<f64>>>,
    /// Condition number of the column-scaled normal matrix (`∞` when singular).
    pub condition_number: f64,
    /// Numerical rank of the Jacobian.
    pub rank: usize,
    /// Number of weighted residuals.
    pub residuals: usize,
    /// Degrees of freedom `residuals − parameters` (may be ≤ 0).
    pub dof: i64,
    /// `χ²/dof`, when `dof > 0`.
    pub reduced_chi2: Option<f64>,
    /// Identifiability and goodness-of-fit warnings, each a sentence.
    pub warnings: Vec<String>,
}

/// Statistics of `fit` with its `params`.
pub fn statistics(fit: &Fit, params: &[FreeParameter]) -> Statistics {
    let j = &fit.jacobian;
    let (m, n) = (j.nrows(), j.ncols());
    let mut warnings = Vec::new();
    let names: Vec<&str> = params.iter().map(|p| p.name.as_str()).collect();
    let dof = m as i64 - n as i64;
    let reduced_chi2 = (dof > 0).then(|| fit.chi2 / dof as f64);
    if m < n {
        warnings.push(format!(
            "not identifiable: {n} free parameters from {m} measured value(s): at most {m} parameter(s) can be determined; free fewer parameters or add targets"
        ));
    }
    let norms: Vec<f64> = (0..n).map(|c| j.column(c).norm()).collect();
    for (c, &s) in norms.iter().enumerate() {
        if s == 0.0 {
            warnings.push(format!(
                "not identifiable: {} acts on none of the targets (every residual is unchanged when it changes)",
                names[c]
            ));
        }
    }
    let scaled = DMatrix::from_fn(m, n, |r, c| {
        if norms[c] > 0.0 {
            j[(r, c)] / norms[c]
        } else {
            0.0
        }
    });
    let (rank, condition_number, weakest) = if n == 0 || m == 0 {
        (0, f64::INFINITY, None)
    } else {
        let svd = scaled.clone().svd(false, true);
        let s = &svd.singular_values;
        let smax = s.max();
        let (kmin, smin) =
            s.iter().enumerate().fold(
                (0, f64::INFINITY),
                |a, (k, &v)| if v < a.1 { (k, v) } else { a },
            );
        let rank = s.iter().filter(|&&v| v > smax * 1e-8).count().min(m);
        let cond = if m < n || smin <= 0.0 {
            f64::INFINITY
        } else {
            (smax / smin).powi(2)
        };
        let weakest = svd
            .v_t
            .as_ref()
            .map(|vt| vt.row(kmin).iter().copied().collect::<Vec<f64>>());
        (rank, cond, weakest)
    };
    let singular = rank < n || condition_number > CONDITION_LIMIT || !condition_number.is_finite();
    if singular && m >= n && n > 0 {
        let combo = weakest.map(|v| combination(&v, params)).unwrap_or_default();
        warnings.push(format!(
            "not identifiable: the normal matrix JᵀJ is near-singular (condition number {condition_number:.3e} > {CONDITION_LIMIT:e}, rank {rank} of {n}): the targets do not determine the combination {combo} (scaled); standard errors are not given"
        ));
    }
    let mut out = Statistics {
        standard_error: None,
        standard_error_u: None,
        interval95: None,
        correlation: None,
        condition_number,
        rank,
        residuals: m,
        dof,
        reduced_chi2,
        warnings,
    };
    if !singular && n > 0 {
        covariance(&mut out, fit, params, &scaled, &norms);
    }
    for (k, &b) in fit.at_bound.iter().enumerate() {
        if b {
            out.warnings.push(format!(
                "{} ended on a bound ({}): the optimum may lie beyond it, and its standard error assumes it does not",
                names[k],
                fit.x[k]
            ));
        }
    }
    if let Some(rc) = reduced_chi2 {
        // χ²/ν has mean 1 and standard deviation √(2/ν): three of them above is a p-value
        // below ≈ 0.3 % for large ν (a little more for small ν, where the tail is longer).
        let limit = 1.0 + 3.0 * (2.0 / dof as f64).sqrt();
        if rc > limit {
            out.warnings.push(format!(
                "poor fit: χ²/dof = {rc:.3} > {limit:.3} (3 standard deviations above its mean 1 for {dof} degrees of freedom): the residuals exceed the stated uncertainties, so the standard errors are too small; check the targets' sigma or the model"
            ));
        }
    }
    if fit.stop == super::lm::Stop::IterationLimit {
        out.warnings.push(format!(
            "the fit stopped at the iteration limit ({} iterations) before converging",
            fit.iterations
        ));
    }
    out
}

/// The combination of fit variables a right singular vector `v` stands for, e.g.
/// `+0.71·ln(k) +0.71·ln(m)` (components below 0.05 left out, the largest positive).
fn combination(v: &[f64], params: &[FreeParameter]) -> String {
    let mut terms: Vec<(f64, usize)> = v
        .iter()
        .copied()
        .zip(0..)
        .filter(|(c, _)| c.abs() > 0.05)
        .collect();
    terms.sort_by(|a, b| b.0.abs().total_cmp(&a.0.abs()));
    let sign = if terms.first().is_some_and(|t| t.0 < 0.0) {
        -1.0
    } else {
        1.0
    };
    terms
        .iter()
        .map(|(c, k)| {
            let var = match params[*k].scale {
                Scale::Log => format!("ln({})", params[*k].name),
                Scale::Linear => params[*k].name.to_string(),
            };
            format!("{:+.2}·{var}", sign * c)
        })
        .collect::<Vec<_>>()
        .join(" ")
}

/// Standard errors, intervals and correlations from the column-scaled Jacobian `scaled`
/// (column norms `norms`), with the correlation warnings, into `out`.
fn covariance(
    out: &mut Statistics,
    fit: &Fit,
    params: &[FreeParameter],
    scaled: &DMatrix<f64>,
    norms: &[f64],
) {
    let n = params.len();
    let normal = scaled.transpose() * scaled;
    if let Some(inv) = normal.clone().try_inverse() {
        // C_u = S⁻¹ (J_sᵀ J_s)⁻¹ S⁻¹.
        let cov = DMatrix::from_fn(n, n, |a, b| inv[(a, b)] / (norms[a] * norms[b]));
        let se_u: Vec<f64> = (0..n).map(|a| cov[(a, a)].max(0.0).sqrt()).collect();
        let corr: Vec<Vec<f64>> = (0..n)
            .map(|a| (0..n).map(|b| cov[(a, b)] / (se_u[a] * se_u[b])).collect())
            .collect();
        for a in 0..n {
            for b in a + 1..n {
                if corr[a][b].abs() > CORRELATION_LIMIT {
                    out.warnings.push(format!(
                        "poorly identifiable: {} and {} are correlated {:+.4} (|ρ| > {CORRELATION_LIMIT}): the targets mostly determine a combination of them",
                        params[a].name, params[b].name, corr[a][b]
                    ));
                }
            }
        }
        let se: Vec<f64> = (0..n)
            .map(|a| match params[a].scale {
                Scale::Log => fit.x[a] * se_u[a],
                Scale::Linear => se_u[a],
            })
            .collect();
        let interval: Vec<[f64; 2]> = (0..n)
            .map(|a| {
                let p = &params[a];
                [
                    p.to_x(fit.u[a] - Z95 * se_u[a]),
                    p.to_x(fit.u[a] + Z95 * se_u[a]),
                ]
            })
            .collect();
        out.standard_error = Some(se);
        out.standard_error_u = Some(se_u);
        out.interval95 = Some(interval);
        out.correlation = Some(corr);
    }
}
