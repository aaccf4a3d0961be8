//! Weighted least squares by Levenberg–Marquardt, on any model that maps parameter values to
//! weighted residuals `rᵢ = (modelᵢ − measuredᵢ)/σᵢ` ([`Evaluate`]).
//!
//! Minimises `χ² = Σ rᵢ²` over the free parameters in their **fit variables** `u`: `u = ln x`
//! for a log-scaled (positive) parameter, so that a step is a relative change and the
//! parameter can never turn negative; `u = x` for a linear one. Bounds `lo ≤ x ≤ hi` become
//! bounds on `u`, kept by projecting each trial point onto them (a projected Levenberg–Marquardt
//! step; a parameter that ends on a bound is flagged, as its standard error then means little).
//!
//! Each iteration solves `(JᵀJ + λ·diag(JᵀJ)) δ = −Jᵀr` (Marquardt's scaling, so that the
//! damping is independent of the parameters' units), accepts the step when `χ²` decreases
//! (`λ ÷ 10`), else retries with `λ × 10`. It stops when an accepted step lowers `χ²` by less
//! than [`LmOptions::tolerance`] relative, when the step in `u` is below
//! [`LmOptions::step_tolerance`], or when no step lowers `χ²` any more.
//!
//! **Jacobian.** By finite differences in `u`, columns evaluated in parallel (each column on its
//! own, assembled in order: the result does not depend on the thread count). During the
//! iterations forward differences with step [`LmOptions::forward_step`] (`h = 10⁻⁶`: the
//! optimum step for forward differences is `√ε_f` with `ε_f` the model's relative noise, here
//! eigenvalues to ~1e-12); at the optimum, for the statistics, central differences with
//! [`LmOptions::central_step`] (`h = 10⁻⁴ ≈ ε_f^{1/3}`: error `O(h²)` ≈ 1e-8 relative). For a
//! linear parameter the step is `h·max(|x|, |x₀|)` (`h` when both are 0). A step that would leave the bounds is
//! taken one-sided, inward.
//!
//! Why not the `levenberg-marquardt` crate (MINPACK's `lmder` port) or `argmin`: neither
//! handles bounds, both want the Jacobian from the caller (which is the finite difference here
//! anyway), and the statistics need `J` at the optimum by a stated, more accurate rule than the
//! iterations' one; the algorithm itself is the forty lines of [`fit`].

use std::sync::atomic::{AtomicUsize, Ordering};

use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;

use crate::error::{Invalid, Result};

/// A model for the fit: weighted residuals at physical parameter values.
pub trait Evaluate: Sync {
    /// The weighted residuals `(model − measured)/σ` at parameter values `x` (physical units,
    /// in the order of the fit's parameters). Always the same length.
    fn evaluate(&self, x: &[f64]) -> Result<Vec<f64>>;
}

impl<F: Fn(&[f64]) -> Result<Vec<f64>> + Sync> Evaluate for F {
    fn evaluate(&self, x: &[f64]) -> Result<Vec<f64>> {
        self(x)
    }
}

/// How a parameter is varied.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Scale {
    /// `u = ln x` (the parameter is positive; a step is a relative change).
    Log,
    /// `u = x`.
    Linear,
}

/// One free parameter of the fit: start value and bounds in physical units.
#[derive(Debug, Clone, PartialEq)]
pub struct FreeParameter {
    /// Its name in messages (a parameter path).
    pub name: String,
    /// Start value.
    pub start: f64,
    /// Lower bound (may be `-∞` for a linear parameter, `0` for a log one meaning none).
    pub lo: f64,
    /// Upper bound (may be `+∞`).
    pub hi: f64,
    /// The fit variable.
    pub scale: Scale,
}

impl FreeParameter {
    /// The fit variable of value `x`.
    pub fn to_u(&self, x: f64) -> f64 {
        match self.scale {
            Scale::Log => x.ln(),
            Scale::Linear => x,
        }
    }

    /// The value of fit variable `u` (a bound exactly when `u` is on it: `exp(ln 8)` is not 8).
    pub fn to_x(&self, u: f64) -> f64 {
        let (ulo, uhi) = self.u_bounds();
        if u <= ulo {
            return self.lo;
        }
        if u >= uhi {
            return self.hi;
        }
        match self.scale {
            Scale::Log => u.exp(),
            Scale::Linear => u,
        }
    }

    /// The bounds in the fit variable.
    pub fn u_bounds(&self) -> (f64, f64) {
        (self.to_u(self.lo), self.to_u(self.hi))
    }

    /// Checks the start and bounds; `source`/`field` name where they came from.
    pub fn validate(&self, source: &str, field: &str) -> Result<()> {
        let bad =
            |value: String, rule: String| Err(Invalid::new(source, field, value, rule).into());
        if !self.start.is_finite() {
            return bad(
                self.start.to_string(),
                "the start value must be finite".into(),
            );
        }
        if self.lo.is_nan() || self.hi.is_nan() || self.lo >= self.hi {
            return bad(
                format!("{}:{}", self.lo, self.hi),
                "bounds must be lo < hi".into(),
            );
        }
        if self.scale == Scale::Log && (self.start <= 0.0 || self.lo < 0.0) {
            return bad(
                format!("start {} in {}:{}", self.start, self.lo, self.hi),
                "a log-scaled parameter must be positive, with 0 <= lo (give `scale = \"linear\"` for one that may change sign)".into(),
            );
        }
        if !(self.lo <= self.start && self.start <= self.hi) {
            return bad(
                format!("{}={}:{}", self.name, self.lo, self.hi),
                format!(
                    "the bounds must contain the start value {} (the model's value)",
                    self.start
                ),
            );
        }
        Ok(())
    }
}

/// Settings of [`fit`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LmOptions {
    /// Most iterations (Jacobians), default 100.
    pub max_iterations: usize,
    /// Stop when an accepted step lowers χ² by less than this fraction, default 1e-10.
    pub tolerance: f64,
    /// Stop when the largest step in the fit variables is below this, default 1e-10.
    pub step_tolerance: f64,
    /// Forward-difference step of the iterations' Jacobian (relative), default 1e-6.
    pub forward_step: f64,
    /// Central-difference step of the Jacobian at the optimum (relative), default 1e-4.
    pub central_step: f64,
    /// Initial damping `λ`, default 1e-3.
    pub lambda: f64,
}

impl Default for LmOptions {
    fn default() -> Self {
        LmOptions {
            max_iterations: 100,
            tolerance: 1e-10,
            step_tolerance: 1e-10,
            forward_step: 1e-6,
            central_step: 1e-4,
            lambda: 1e-3,
        }
    }
}

/// Why the iterations stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Stop {
    /// χ² stopped decreasing by more than the tolerance.
    Converged,
    /// The step fell below the step tolerance.
    SmallStep,
    /// No step lowered χ² (λ grew past 1e12): a minimum, to the model's precision.
    NoProgress,
    /// The residuals are zero to rounding.
    ZeroResidual,
    /// The iteration limit was reached (the fit may not have converged).
    IterationLimit,
}

/// The result of [`fit`].
#[derive(Debug, Clone)]
pub struct Fit {
    /// Identified values, physical units.
    pub x: Vec<f64>,
    /// The same in the fit variables.
    pub u: Vec<f64>,
    /// Weighted residuals at the optimum.
    pub residuals: Vec<f64>,
    /// `χ² = Σ rᵢ²` at the start.
    pub chi2_start: f64,
    /// `χ²` at the optimum.
    pub chi2: f64,
    /// `∂r/∂u` at the optimum by central differences (rows: residuals, columns: parameters).
    pub jacobian: DMatrix<f64>,
    /// Iterations made (Jacobians of the iterations).
    pub iterations: usize,
    /// Model evaluations, all told (iterations, trial steps, the final Jacobian).
    pub evaluations: usize,
    /// Why the iterations stopped.
    pub stop: Stop,
    /// Whether each parameter ended on a bound.
    pub at_bound: Vec<bool>,
}

struct Counted<'a> {
    model: &'a dyn Evaluate,
    params: &'a [FreeParameter],
    count: AtomicUsize,
    len: usize,
}

impl Counted<'_> {
    fn eval(&self, u: &[f64]) -> Result<Vec<f64>> {
        self.count.fetch_add(1, Ordering::Relaxed);
        let x: Vec<f64> = self.params.iter().zip(u).map(|(p, &u)| p.to_x(u)).collect();
        let r = self.model.evaluate(&x)?;
        if r.len() != self.len {
            return Err(crate::Error::Numerical {
                what: format!(
                    "the model gave {} residuals where it gave {} at the start",
                    r.len(),
                    self.len
                ),
            });
        }
        if let Some(i) = r.iter().position(|v| !v.is_finite()) {
            return Err(crate::Error::Numerical {
                what: format!("residual {i} is not finite at {x:?}"),
            });
        }
        Ok(r)
    }

    /// The step in `u_j` for a relative step `h`.
    fn step(&self, j: usize, u: f64, h: f64) -> f64 {
        let p = &self.params[j];
        match p.scale {
            Scale::Log => h,
            Scale::Linear => {
                let typical = u.abs().max(p.start.abs());
                h * if typical > 0.0 { typical } else { 1.0 }
            }
        }
    }

    /// Finite-difference Jacobian at `u` (residuals `r` there): forward, or central.
    fn jacobian(&self, u: &[f64], r: &[f64], h: f64, central: bool) -> Result<DMatrix<f64>> {
        let cols: Vec<Result<Vec<f64>>> = (0..u.len())
            .into_par_iter()
            .map(|j| {
                let (lo, hi) = self.params[j].u_bounds();
                let d = self.step(j, u[j], h);
                let at = |v: f64| {
                    let mut w = u.to_vec();
                    w[j] = v;
                    self.eval(&w)
                };
                let (up, down) = (u[j] + d <= hi, u[j] - d >= lo);
                if central && up && down {
                    let (a, b) = (at(u[j] + d)?, at(u[j] - d)?);
                    Ok(a.iter().zip(&b).map(|(a, b)| (a - b) / (2.0 * d)).collect())
                } else {
                    let s = if up { d } else { -d };
                    let a = at(u[j] + s)?;
                    Ok(a.iter().zip(r).map(|(a, r)| (a - r) / s).collect())
                }
            })
            .collect();
        let mut jac = DMatrix::zeros(r.len(), u.len());
        for (j, c) in cols.into_iter().enumerate() {
            jac.set_column(j, &DVector::from_vec(c?));
        }
        Ok(jac)
    }
}

fn chi2(r: &[f64]) -> f64 {
    r.iter().map(|v| v * v).sum()
}

/// An accepted step from `u` (residuals `r`, `χ²` `cost`, Jacobian `jac`): the trial point,
/// its residuals and `χ²`, and the step's size; `λ` raised until one lowers `χ²` (`None` past
/// 1e12) and lowered after it.
#[allow(clippy::too_many_arguments, clippy::type_complexity)]
fn damped_step(
    counted: &Counted<'_>,
    jac: &DMatrix<f64>,
    u: &[f64],
    r: &[f64],
    cost: f64,
    bounds: &[(f64, f64)],
    lambda: &mut f64,
    options: &LmOptions,
) -> Result<Option<(Vec<f64>, Vec<f64>, f64, f64)>> {
    let n = u.len();
    let a = jac.transpose() * jac;
    let g = jac.transpose() * DVector::from_column_slice(r);
    let dmax = (0..n).map(|i| a[(i, i)]).fold(0.0, f64::max);
    while *lambda <= 1e12 {
        let mut m = a.clone();
        for i in 0..n {
            m[(i, i)] += *lambda * a[(i, i)].max(1e-12 * dmax).max(1e-300);
        }
        let Some(chol) = m.cholesky() else {
            *lambda *= 10.0;
            continue;
        };
        let delta = chol.solve(&(-&g));
        let trial: Vec<f64> = (0..n)
            .map(|i| (u[i] + delta[i]).clamp(bounds[i].0, bounds[i].1))
            .collect();
        let step = (0..n).map(|i| (trial[i] - u[i]).abs()).fold(0.0, f64::max);
        if step <= options.step_tolerance {
            return Ok(Some((trial, r.to_vec(), cost, step)));
        }
        match counted.eval(&trial) {
            Ok(rt) if chi2(&rt) < cost => {
                let c = chi2(&rt);
                *lambda = (*lambda / 10.0).max(1e-12);
                return Ok(Some((trial, rt, c, step)));
            }
            Err(e @ crate::Error::Invalid(_)) => return Err(e),
            Ok(_) | Err(_) => *lambda *= 10.0,
        }
    }
    Ok(None)
}

/// Fits `params` of `model` (see the module docs). The start values and bounds must have been
/// validated ([`FreeParameter::validate`]). An error of the model at the start is returned; at
/// a trial point, an error is taken as a failed step (smaller steps are tried) unless it is
/// invalid input.
pub fn fit(model: &dyn Evaluate, params: &[FreeParameter], options: &LmOptions) -> Result<Fit> {
    let mut u: Vec<f64> = params.iter().map(|p| p.to_u(p.start)).collect();
    let bounds: Vec<(f64, f64)> = params.iter().map(FreeParameter::u_bounds).collect();
    let first = model.evaluate(&params.iter().map(|p| p.start).collect::<Vec<_>>())?;
    let counted = Counted {
        model,
        params,
        count: AtomicUsize::new(1),
        len: first.len(),
    };
    let mut r = first;
    if let Some(i) = r.iter().position(|v| !v.is_finite()) {
        return Err(crate::Error::Numerical {
            what: format!("residual {i} is not finite at the start"),
        });
    }
    let chi2_start = chi2(&r);
    let mut cost = chi2_start;
    let mut lambda = options.lambda;
    let mut iterations = 0;
    let mut stop = Stop::IterationLimit;
    let n = params.len();
    while iterations < options.max_iterations && n > 0 {
        if cost <= 1e-300 {
            stop = Stop::ZeroResidual;
            break;
        }
        iterations += 1;
        let jac = counted.jacobian(&u, &r, options.forward_step, false)?;
        let accepted = damped_step(&counted, &jac, &u, &r, cost, &bounds, &mut lambda, options)?;
        let Some((trial, rt, c, step)) = accepted else {
            stop = Stop::NoProgress;
            break;
        };
        let decrease = cost - c;
        u = trial;
        r = rt;
        cost = c;
        if step <= options.step_tolerance {
            stop = Stop::SmallStep;
            break;
        }
        if decrease <= options.tolerance * (cost + decrease) {
            stop = Stop::Converged;
            break;
        }
    }
    let jacobian = counted.jacobian(&u, &r, options.central_step, true)?;
    let at_bound = (0..n)
        .map(|i| {
            let (lo, hi) = bounds[i];
            let tol = 1e-9 * u[i].abs().max(1.0);
            (u[i] - lo).abs() <= tol || (hi - u[i]).abs() <= tol
        })
        .collect();
    Ok(Fit {
        x: params.iter().zip(&u).map(|(p, &u)| p.to_x(u)).collect(),
        u,
        residuals: r,
        chi2_start,
        chi2: cost,
        jacobian,
        iterations,
        evaluations: counted.count.load(Ordering::Relaxed),
        stop,
        at_bound,
    })
}
