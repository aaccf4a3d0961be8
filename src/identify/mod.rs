//! Model updating from a test (`railride identify`): free parameters of a vehicle file
//! identified from measured modes and frequency responses by weighted least squares, with
//! their uncertainty, and the updated model checked on targets that were not fitted.
//!
//! ```text
//! TARGETS.toml ─▶ targets (validated; FRF curves read: curve)
//!                     │
//! VEHICLE.toml ─▶ problem: free paths set in the file, each target's variant built,
//!                     │    each target measured on it (measure) ─▶ weighted residuals
//!                     ▼
//!                 lm: Levenberg–Marquardt in ln x (bounds) ─▶ stats: (JᵀJ)⁻¹, correlation,
//!                     │                                        identifiability warnings
//!                     ▼
//!                 Report (+ validation targets) ─▶ output: the updated vehicle file
//! ```
//!
//! The pieces stand alone: [`lm::fit`] and [`stats::statistics`] work on any
//! [`lm::Evaluate`] (the tests check their coverage on closed-form models), [`problem::Problem`]
//! is the vehicle as such a model.

pub mod curve;
pub mod lm;
pub mod measure;
pub mod output;
pub mod problem;
pub mod stats;
pub mod targets;

use std::path::Path;

use serde::Serialize;

use crate::error::Result;
use lm::{Fit, LmOptions, Scale};
use measure::Measured;
use problem::Problem;
use stats::Statistics;
use targets::{FreeSpec, Quantity, Target, Targets};

/// One identified parameter.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ParameterReport {
    /// Its path.
    pub path: String,
    /// Its unit.
    pub unit: String,
    /// `log` or `linear`.
    pub scale: Scale,
    /// Lower bound (`None`: none).
    pub lo: Option<f64>,
    /// Upper bound (`None`: none).
    pub hi: Option<f64>,
    /// The vehicle file's value.
    pub start: f64,
    /// The identified value.
    pub value: f64,
    /// `100·(value − start)/start`, %.
    pub change_percent: f64,
    /// Standard error (`None` when not identifiable).
    pub standard_error: Option<f64>,
    /// 95 % interval.
    pub interval95: Option<[f64; 2]>,
    /// Ended on a bound.
    pub at_bound: bool,
    /// The targets' variants it acts in.
    pub variants: Vec<String>,
}

/// One measured value against the model, before and after the fit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TargetReport {
    /// The target's name.
    pub name: String,
    /// Its field in the targets file (`target[i]`).
    pub field: String,
    /// Its variant.
    pub variant: String,
    /// `frequency`, `damping`, `frf_peak`, `frf_curve`.
    pub kind: &'static str,
    /// What the row is (see [`measure::Value::quantity`]).
    pub quantity: &'static str,
    /// A curve row's frequency, Hz.
    pub at_hz: Option<f64>,
    /// Measured value.
    pub measured: f64,
    /// Its standard deviation.
    pub sigma: f64,
    /// The vehicle file's value (before the fit).
    pub model_start: f64,
    /// The updated model's value.
    pub model: f64,
    /// `(model_start − measured)/σ`.
    pub residual_start: f64,
    /// `(model − measured)/σ`.
    pub residual: f64,
    /// The model mode matched (label), for a modal target.
    pub mode: Option<String>,
    /// Its MAC, for a mode matched by shape.
    pub mac: Option<f64>,
}

/// A quantity the model derives from the parameters (not itself a parameter), before and
/// after: the bars' anchorage and effective stiffness, which the example frees through the
/// support's geometry.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DerivedReport {
    /// The variant.
    pub variant: String,
    /// What it is, e.g. `bars.anchor_stiffness_n_m`.
    pub quantity: &'static str,
    /// Its unit.
    pub unit: &'static str,
    /// With the file's values.
    pub start: f64,
    /// With the identified values.
    pub value: f64,
}

/// Targets evaluated on the updated model without being fitted.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Validation {
    /// The targets file.
    pub file: String,
    /// Its targets.
    pub targets: Vec<TargetReport>,
    /// `Σ r²` of them.
    pub chi2: f64,
}

/// What `railride identify` found.
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    /// The vehicle file.
    pub vehicle: String,
    /// The targets file.
    pub targets_file: String,
    /// Its description.
    pub description: Option<String>,
    /// The identified parameters.
    pub parameters: Vec<ParameterReport>,
    /// Each fitted value, measured against the model.
    pub targets: Vec<TargetReport>,
    /// Derived quantities that changed (the bars' stiffness chain).
    pub derived: Vec<DerivedReport>,
    /// Standard errors, correlations, identifiability.
    pub statistics: Statistics,
    /// `χ²` with the vehicle file's values.
    pub chi2_start: f64,
    /// `χ²` at the optimum.
    pub chi2: f64,
    /// Levenberg–Marquardt iterations.
    pub iterations: usize,
    /// Model evaluations (each builds every variant of the targets once).
    pub evaluations: usize,
    /// Why the iterations stopped.
    pub stop: lm::Stop,
    /// The `--validate` targets, if any.
    pub validation: Option<Validation>,
}

fn kind(t: &Target) -> &'static str {
    match t.quantity {
        Quantity::Frequency { .. } => "frequency",
        Quantity::Damping { .. } => "damping",
        Quantity::FrfPeak { .. } => "frf_peak",
        Quantity::FrfCurve { .. } => "frf_curve",
    }
}

fn target_rows(targets: &[Target], start: &[Measured], end: &[Measured]) -> Vec<TargetReport> {
    let mut rows = Vec::new();
    for (t, (s, e)) in targets.iter().zip(start.iter().zip(end)) {
        for (vs, ve) in s.values.iter().zip(&e.values) {
            rows.push(TargetReport {
                name: t.name.clone(),
                field: t.field.clone(),
                variant: t.variant_name().to_string(),
                kind: kind(t),
                quantity: ve.quantity,
                at_hz: ve.at_hz,
                measured: ve.measured,
                sigma: ve.sigma,
                model_start: vs.model,
                model: ve.model,
                residual_start: vs.residual,
                residual: ve.residual,
                mode: e.mode.as_ref().map(|m| m.0.clone()),
                mac: e.mac,
            });
        }
    }
    rows
}

/// The free parameters of `targets` and `flags`, with where each came from.
fn free_list(targets: &Targets, flags: &[FreeSpec]) -> Result<Vec<(FreeSpec, String, String)>> {
    let all = targets.free_with(flags)?;
    Ok(all
        .into_iter()
        .map(|f| {
            let flag = flags.iter().any(|g| g.path == f.path);
            let (from, field) = if flag {
                (crate::error::OPTIONS.to_string(), "free".to_string())
            } else {
                let i = targets
                    .free
                    .iter()
                    .position(|g| g.path == f.path)
                    .unwrap_or(0);
                (targets.source.clone(), format!("free[{i}].path"))
            };
            (f, from, field)
        })
        .collect())
}

/// Everything [`identify`] made: the report, the problem and the fit.
#[derive(Debug, Clone)]
pub struct Identified {
    /// The report.
    pub report: Report,
    /// The vehicle and targets as fitted.
    pub problem: Problem,
    /// The fit.
    pub fit: Fit,
}

/// Identifies the free parameters (`targets`' `[[free]]` with `flags` added or replacing by
/// path) of the vehicle file at `vehicle` from `targets`, and evaluates `validate`'s targets on
/// the updated model. Invalid input (a free path the vehicle does not have, bounds excluding
/// the start, a target naming a mode or variant it does not have) is an error before any fit.
pub fn identify(
    vehicle: &Path,
    targets: &Targets,
    flags: &[FreeSpec],
    validate: Option<&Targets>,
    options: &LmOptions,
) -> Result<Identified> {
    let text = crate::input::read_text(
        vehicle,
        crate::input::limits::MAX_TOML_BYTES,
        "vehicle file",
    )?;
    identify_text(text, vehicle, targets, flags, validate, options)
}

/// [`identify`] on vehicle-file text read from `vehicle`.
pub fn identify_text(
    text: String,
    vehicle: &Path,
    targets: &Targets,
    flags: &[FreeSpec],
    validate: Option<&Targets>,
    options: &LmOptions,
) -> Result<Identified> {
    let free = free_list(targets, flags)?;
    if free.is_empty() {
        return Err(crate::error::Invalid::new(
            &targets.source,
            "free",
            "none",
            "name the parameters to identify: [[free]] path = … in the targets file, or --free PATH[=LO:HI]",
        )
        .into());
    }
    let problem = Problem::new(
        text.clone(),
        vehicle,
        &targets.source,
        targets.targets.clone(),
        &free,
        true,
    )?;
    let params = problem.parameters();
    let start: Vec<f64> = params.iter().map(|p| p.start).collect();
    let measured_start = problem.measure(&start)?;
    let fit = lm::fit(&problem, &params, options)?;
    let measured_end = problem.measure(&fit.x)?;
    let statistics = stats::statistics(&fit, &params);
    let parameters = parameter_reports(&problem, &fit, &statistics);
    let validation = match validate {
        None => None,
        Some(v) => Some(validation(text, vehicle, &problem, &fit, v)?),
    };
    let derived = derived(&problem, &start, &fit.x)?;
    let report = Report {
        derived,
        vehicle: vehicle.display().to_string(),
        targets_file: targets.source.clone(),
        description: targets.description.clone(),
        parameters,
        targets: target_rows(&problem.targets, &measured_start, &measured_end),
        statistics,
        chi2_start: fit.chi2_start,
        chi2: fit.chi2,
        iterations: fit.iterations,
        // The fit's, and the report's: the targets and the derived values before and after.
        evaluations: fit.evaluations + 4,
        stop: fit.stop,
        validation,
    };
    Ok(Identified {
        report,
        problem,
        fit,
    })
}

fn parameter_reports(
    problem: &Problem,
    fit: &Fit,
    statistics: &Statistics,
) -> Vec<ParameterReport> {
    problem
        .free
        .iter()
        .enumerate()
        .map(|(k, f)| {
            let p = &f.parameter;
            ParameterReport {
                path: p.name.clone(),
                unit: f.unit.clone(),
                scale: p.scale,
                lo: (p.lo.is_finite() && !(p.scale == Scale::Log && p.lo == 0.0)).then_some(p.lo),
                hi: p.hi.is_finite().then_some(p.hi),
                start: p.start,
                value: fit.x[k],
                change_percent: 100.0 * (fit.x[k] - p.start) / p.start,
                standard_error: statistics.standard_error.as_ref().map(|s| s[k]),
                interval95: statistics.interval95.as_ref().map(|s| s[k]),
                at_bound: fit.at_bound[k],
                variants: problem
                    .variants
                    .iter()
                    .zip(&f.variants)
                    .filter(|(_, on)| **on)
                    .map(|(v, _)| v.as_deref().unwrap_or("base").to_string())
                    .collect(),
            }
        })
        .collect()
}

/// The `--validate` targets `v` at the file's values and at the identified ones.
fn validation(
    text: String,
    vehicle: &Path,
    problem: &Problem,
    fit: &Fit,
    v: &Targets,
) -> Result<Validation> {
    let free: Vec<(FreeSpec, String, String)> = problem
        .free
        .iter()
        .map(|f| {
            (
                FreeSpec {
                    path: f.parameter.name.clone(),
                    lo: None,
                    hi: None,
                    scale: None,
                },
                v.source.clone(),
                "free".to_string(),
            )
        })
        .collect();
    let other = Problem::new(text, vehicle, &v.source, v.targets.clone(), &free, false)?;
    let value = |name: &str| {
        problem
            .free
            .iter()
            .position(|f| f.parameter.name == name)
            .map(|k| fit.x[k])
    };
    let x_start: Vec<f64> = other.free.iter().map(|f| f.parameter.start).collect();
    let x_end: Vec<f64> = other
        .free
        .iter()
        .map(|f| value(&f.parameter.name).unwrap_or(f.parameter.start))
        .collect();
    let s = other.measure(&x_start)?;
    let e = other.measure(&x_end)?;
    let rows = target_rows(&other.targets, &s, &e);
    let chi2 = rows.iter().map(|r| r.residual * r.residual).sum();
    Ok(Validation {
        file: v.source.clone(),
        targets: rows,
        chi2,
    })
}

/// The bars' anchorage and effective stiffness in each variant, at `start` and at `x`, where
/// they changed.
fn derived(problem: &Problem, start: &[f64], x: &[f64]) -> Result<Vec<DerivedReport>> {
    let mut derived = Vec::new();
    for (k, (a, b)) in problem
        .models(start)?
        .iter()
        .zip(problem.models(x)?.iter())
        .enumerate()
    {
        if let (Some(a), Some(b)) = (a.bars(), b.bars()) {
            let variant = problem.variants[k].as_deref().unwrap_or("base").to_string();
            for (quantity, x, y) in [
                (
                    "bars.anchor_stiffness_n_m",
                    a.anchor_stiffness_n_m,
                    b.anchor_stiffness_n_m,
                ),
                (
                    "bars.effective_stiffness_n_m",
                    a.effective_stiffness_n_m,
                    b.effective_stiffness_n_m,
                ),
            ] {
                if x != y {
                    derived.push(DerivedReport {
                        variant: variant.clone(),
                        quantity,
                        unit: "N/m",
                        start: x,
                        value: y,
                    });
                }
            }
        }
    }
    Ok(derived)
}
