//! A study's answers: per variant, speed, position and index, the distribution of the index
//! over the parameter sets, each variant's paired benefit against `base`, the sensitivities
//! (standardised regression coefficients; Sobol' indices from a Saltelli design) and the
//! one-at-a-time sweep. The estimators are [`crate::study`]'s, tested there on closed forms.

use serde::{Deserialize, Serialize};

use super::plan::StudyPlan;
use crate::error::Result;
use crate::sim::sweep::BASE;
use crate::study::{Summary, saltelli, src};

/// Comfort indices at one position of one study run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StudyPosition {
    /// Position name.
    pub name: String,
    /// EN 12299 `N_MV^Z`.
    pub n_mvz: f64,
    /// Wb-weighted rms, m/s².
    pub rms_wb_m_s2: f64,
    /// Sperling `Wz`.
    pub wz: f64,
    /// ISO 2631 `a_w`, m/s².
    pub a_w_iso: f64,
}

/// One run: a set, a variant, a speed (and a seed).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StudyRun {
    /// Index in the full run list.
    pub run: usize,
    /// Parameter set.
    pub set: usize,
    /// Variant.
    pub variant: String,
    /// Speed, km/h.
    pub speed_kmh: f64,
    /// Seed (time domain).
    pub seed: Option<u64>,
    /// The model's first carbody bending frequency, Hz.
    pub carbody_first_bending_hz: Option<f64>,
    /// Indices per position (empty when the run failed).
    pub positions: Vec<StudyPosition>,
    /// Why the run failed: the set made the model invalid, or a numerical step failed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
}

/// The indices a study answers for, by their field names.
pub const INDICES: [&str; 4] = ["n_mvz", "rms_wb_m_s2", "wz", "a_w_iso"];

fn index_of(p: &StudyPosition, index: &str) -> f64 {
    match index {
        "n_mvz" => p.n_mvz,
        "rms_wb_m_s2" => p.rms_wb_m_s2,
        "wz" => p.wz,
        _ => p.a_w_iso,
    }
}

/// Mean, spread and percentiles of a set of values ([`Summary`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Stats {
    /// Values summarised.
    pub count: usize,
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation.
    pub std: f64,
    /// 5th percentile.
    pub p5: f64,
    /// Median.
    pub p50: f64,
    /// 95th percentile.
    pub p95: f64,
}

impl Stats {
    fn of(values: &[f64]) -> Option<(Stats, Summary)> {
        let s = Summary::of(values).ok()?;
        Some((
            Stats {
                count: s.count,
                mean: s.mean,
                std: s.std,
                p5: s.p5,
                p50: s.p50,
                p95: s.p95,
            },
            s,
        ))
    }
}

/// How much the answer depends on one parameter.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Sensitivity {
    /// The parameter's path.
    pub path: String,
    /// Standardised regression coefficient (None: too few sets, or collinear).
    pub src: Option<f64>,
    /// First-order Sobol' index (Saltelli designs).
    pub s1: Option<f64>,
    /// Half-width of its 95 % bootstrap interval.
    pub s1_conf: Option<f64>,
    /// Total Sobol' index.
    pub st: Option<f64>,
    /// Half-width of its 95 % bootstrap interval.
    pub st_conf: Option<f64>,
}

/// One sampled parameter at its P5 and its P95, the others at their medians.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Oat {
    /// The parameter's path.
    pub path: String,
    /// Its P5 and P95.
    pub values: [f64; 2],
    /// The index there (None: the run failed).
    pub index: [Option<f64>; 2],
    /// The benefit there (variants against `base`).
    pub benefit: [Option<f64>; 2],
}

/// The answer for one variant, speed, position and index.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Answer {
    /// Variant.
    pub variant: String,
    /// Speed, km/h.
    pub speed_kmh: f64,
    /// Position.
    pub position: String,
    /// The index (`n_mvz`, `rms_wb_m_s2`, `wz`, `a_w_iso`).
    pub index: String,
    /// Sets left out because a run of theirs failed (this variant's, or `base`'s for the
    /// benefit).
    pub failed_sets: usize,
    /// The index over the sets.
    pub value: Option<Stats>,
    /// The paired benefit, `base` − variant, in the index's unit (positive: better).
    pub benefit: Option<Stats>,
    /// The benefit in per cent of `base`.
    pub benefit_pct: Option<Stats>,
    /// The fraction of sets in which the variant is better than `base`.
    pub probability_better: Option<f64>,
    /// Sensitivities of the index, one per parameter.
    pub sensitivity: Vec<Sensitivity>,
    /// Sensitivities of the benefit.
    pub benefit_sensitivity: Vec<Sensitivity>,
    /// The index with every sampled parameter at its median.
    pub oat_median: Option<f64>,
    /// The one-at-a-time sweep (the tornado chart).
    pub oat: Vec<Oat>,
}

/// The answers of a whole study from its runs (in run order, all of them).
pub fn answers(plan: &StudyPlan, sets: &[Vec<f64>], runs: &[StudyRun]) -> Result<Vec<Answer>> {
    let positions: Vec<String> = runs
        .iter()
        .find(|r| r.error.is_none())
        .map(|r| r.positions.iter().map(|p| p.name.clone()).collect())
        .unwrap_or_default();
    let base = plan.variants.iter().position(|v| v == BASE);
    let mut out = Vec::new();
    for (v, variant) in plan.variants.iter().enumerate() {
        for (k, &speed_kmh) in plan.speeds_kmh.iter().enumerate() {
            for (j, position) in positions.iter().enumerate() {
                for index in INDICES {
                    let y =
                        |variant: usize, set: usize| value(plan, runs, set, variant, k, j, index);
                    out.push(answer(
                        plan,
                        sets,
                        v,
                        base.filter(|b| *b != v),
                        &y,
                        AnswerAt {
                            variant,
                            speed_kmh,
                            position,
                            index,
                        },
                    ));
                }
            }
        }
    }
    Ok(out)
}

struct AnswerAt<'a> {
    variant: &'a str,
    speed_kmh: f64,
    position: &'a str,
    index: &'a str,
}

/// The seed mean of `index` at position `j` in the runs of (set, variant, speed); NaN when
/// one failed.
fn value(
    plan: &StudyPlan,
    runs: &[StudyRun],
    set: usize,
    variant: usize,
    speed: usize,
    j: usize,
    index: &str,
) -> f64 {
    let seeds = plan.seeds.len().max(1);
    let first = ((set * plan.variants.len() + variant) * plan.speeds_kmh.len() + speed) * seeds;
    let mut sum = 0.0;
    for r in &runs[first..first + seeds] {
        match r.positions.get(j) {
            Some(p) if r.error.is_none() => sum += index_of(p, index),
            _ => return f64::NAN,
        }
    }
    sum / seeds as f64
}

fn answer(
    plan: &StudyPlan,
    sets: &[Vec<f64>],
    v: usize,
    base: Option<usize>,
    y: &dyn Fn(usize, usize) -> f64,
    at: AnswerAt<'_>,
) -> Answer {
    let n = plan.sets;
    let ys: Vec<f64> = (0..n).map(|s| y(v, s)).collect();
    let benefit: Option<Vec<f64>> = base.map(|b| (0..n).map(|s| y(b, s) - ys[s]).collect());
    let pct: Option<Vec<f64>> = base.map(|b| {
        (0..n)
            .map(|s| 100.0 * (y(b, s) - ys[s]) / y(b, s))
            .collect()
    });
    let finite = |v: &[f64]| {
        v.iter()
            .copied()
            .filter(|x| x.is_finite())
            .collect::<Vec<_>>()
    };
    let failed_sets = benefit
        .as_deref()
        .unwrap_or(&ys)
        .iter()
        .filter(|x| !x.is_finite())
        .count();
    let value = Stats::of(&finite(&ys)).map(|(s, _)| s);
    let b_stats = benefit.as_deref().and_then(|b| Stats::of(&finite(b)));
    let oat_median = (plan.oat_sets > 0)
        .then(|| y(v, n))
        .filter(|x| x.is_finite());
    let oat = oat(plan, v, base, y);
    Answer {
        variant: at.variant.to_string(),
        speed_kmh: at.speed_kmh,
        position: at.position.to_string(),
        index: at.index.to_string(),
        failed_sets,
        value,
        probability_better: b_stats.as_ref().map(|(_, s)| s.fraction_positive),
        benefit: b_stats.map(|(s, _)| s),
        benefit_pct: pct
            .as_deref()
            .and_then(|p| Stats::of(&finite(p)))
            .map(|(s, _)| s),
        sensitivity: sensitivity(plan, sets, &ys),
        benefit_sensitivity: benefit
            .as_deref()
            .map(|b| sensitivity(plan, sets, b))
            .unwrap_or_default(),
        oat_median,
        oat,
    }
}

/// SRCs on every parameter (sets with a finite output), and with a Saltelli design the Sobol'
/// indices of the sampled parameters.
fn sensitivity(plan: &StudyPlan, sets: &[Vec<f64>], y: &[f64]) -> Vec<Sensitivity> {
    let kept: Vec<usize> = (0..y.len()).filter(|&s| y[s].is_finite()).collect();
    let x: Vec<&[f64]> = kept.iter().map(|&s| sets[s].as_slice()).collect();
    let yk: Vec<f64> = kept.iter().map(|&s| y[s]).collect();
    let srcs = src(&x, &yk).ok();
    let sobol = if plan.sobol {
        let d = plan.parameters.len();
        saltelli::analyze(y, d, saltelli::DEFAULT_RESAMPLES, plan.seed).ok()
    } else {
        None
    };
    plan.parameters
        .iter()
        .enumerate()
        .map(|(i, p)| Sensitivity {
            path: p.path.clone(),
            src: srcs.as_ref().map(|s| s.coefficients[i]),
            s1: sobol.as_ref().map(|s| s.s1[i]),
            s1_conf: sobol.as_ref().map(|s| s.s1_conf[i]),
            st: sobol.as_ref().map(|s| s.st[i]),
            st_conf: sobol.as_ref().map(|s| s.st_conf[i]),
        })
        .collect()
}

/// The one-at-a-time sets: after the median set `n`, parameter `i` at its P5 (set `n + 1 + 2i`)
/// and its P95 (`n + 2 + 2i`).
fn oat(
    plan: &StudyPlan,
    v: usize,
    base: Option<usize>,
    y: &dyn Fn(usize, usize) -> f64,
) -> Vec<Oat> {
    if plan.oat_sets == 0 {
        return Vec::new();
    }
    let n = plan.sets;
    let some = |x: f64| x.is_finite().then_some(x);
    let grid = plan.grid_parameters();
    let dists = plan.distributions().unwrap_or_default();
    plan.parameters[grid..]
        .iter()
        .zip(&dists)
        .enumerate()
        .map(|(i, (p, g))| {
            let sets = [n + 1 + 2 * i, n + 2 + 2 * i];
            Oat {
                path: p.path.clone(),
                values: [g.percentile(5.0), g.percentile(95.0)],
                index: sets.map(|s| some(y(v, s))),
                benefit: sets.map(|s| base.and_then(|b| some(y(b, s) - y(v, s)))),
            }
        })
        .collect()
}
