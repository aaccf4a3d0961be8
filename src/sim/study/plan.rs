//! A study's definition: its parameters (grids and sampled distributions), its options, and
//! the parameter sets they give — drawn from the plan alone, so every shard draws the same.

use serde::{Deserialize, Serialize};

use crate::error::{Invalid, Result};
use crate::model::paths::Setting;
use crate::sim::sweep::{Method, SweepInputs};
use crate::study::design::{Design, unit_points};
use crate::study::{Distribution, saltelli};

/// A parameter on a grid: `PATH=A:B:N` (N values from A to B, evenly or, with `log`,
/// geometrically spaced) or `PATH=a,b,c`.
#[derive(Debug, Clone, PartialEq)]
pub struct GridParam {
    /// The parameter's path.
    pub path: String,
    /// Its values.
    pub values: Vec<f64>,
}

impl GridParam {
    /// Parses `PATH=A:B:N` or `PATH=a,b,c` (`field` names it in errors).
    pub fn parse(text: &str, log: bool, field: &str) -> Result<GridParam> {
        let bad = |rule: &str| -> crate::Error { Invalid::option(field, text, rule).into() };
        let (path, values) = text
            .split_once('=')
            .ok_or_else(|| bad("must be PATH=A:B:N or PATH=a,b,c"))?;
        let path = path.trim();
        Setting::parse(&format!("{path}=0"), field)?;
        let number = |s: &str| -> Result<f64> {
            match s.trim().parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => Err(bad("values must be finite numbers")),
            }
        };
        let values: Vec<f64> = if values.contains(':') {
            let parts: Vec<&str> = values.split(':').collect();
            let [a, b, n] = parts[..] else {
                return Err(bad("a range must be A:B:N"));
            };
            let (a, b) = (number(a)?, number(b)?);
            let n: usize = n
                .trim()
                .parse()
                .ok()
                .filter(|n| (2..=crate::sim::study::MAX_SETS).contains(n))
                .ok_or_else(|| bad("N must be a whole number from 2 to 65536"))?;
            if log && (a <= 0.0 || b <= 0.0) {
                return Err(bad("a --log range needs A > 0 and B > 0"));
            }
            (0..n)
                .map(|i| {
                    let t = i as f64 / (n - 1) as f64;
                    if log {
                        a * (b / a).powf(t)
                    } else {
                        a + t * (b - a)
                    }
                })
                .collect()
        } else {
            values.split(',').map(number).collect::<Result<_>>()?
        };
        if values.is_empty() || values.len() > crate::sim::study::MAX_SETS {
            return Err(bad("must give 1 to 65536 values"));
        }
        Ok(GridParam {
            path: path.to_string(),
            values,
        })
    }
}

/// A sampled parameter: `PATH~normal(μ,σ)`, `uniform(a,b)`, `lognormal(μ,σ)`,
/// `triangular(a,c,b)` ([`Distribution`]).
#[derive(Debug, Clone, PartialEq)]
pub struct SampledParam {
    /// The parameter's path.
    pub path: String,
    /// Its distribution.
    pub distribution: Distribution,
    /// The distribution as written.
    pub text: String,
}

impl SampledParam {
    /// Parses `PATH~DISTRIBUTION` (`field` names it in errors).
    pub fn parse(text: &str, field: &str) -> Result<SampledParam> {
        let (path, dist) = text.split_once('~').ok_or_else(|| {
            crate::Error::from(Invalid::option(
                field,
                text,
                "must be PATH~DISTRIBUTION, e.g. carbody.mass_kg~normal(34000,1700)",
            ))
        })?;
        let path = path.trim();
        Setting::parse(&format!("{path}=0"), field)?;
        Ok(SampledParam {
            path: path.to_string(),
            distribution: Distribution::parse(dist, field)?,
            text: dist.trim().to_string(),
        })
    }
}

/// What a study varies and how.
#[derive(Debug, Clone)]
pub struct StudyOptions {
    /// Variants: `default`, `all` or a comma list (as a sweep's).
    pub variants: String,
    /// Speeds, km/h.
    pub speeds_kmh: Vec<f64>,
    /// Spectral or time domain.
    pub method: Method,
    /// Seeds of each time-domain run (its index is their mean).
    pub seeds: Vec<u64>,
    /// Time domain: recorded duration, s.
    pub duration_s: f64,
    /// Time domain: sample rate, Hz.
    pub sample_rate_hz: f64,
    /// Grid parameters (cartesian product, the first outermost).
    pub grid: Vec<GridParam>,
    /// Sampled parameters.
    pub sampled: Vec<SampledParam>,
    /// Number of draws (a Saltelli design: base rows, `samples·(d + 2)` sets).
    pub samples: usize,
    /// The design of the draws.
    pub design: Design,
    /// A Saltelli design, for Sobol' indices.
    pub sobol: bool,
    /// The design's seed.
    pub seed: u64,
    /// Settings applied to every set.
    pub settings: Vec<Setting>,
}

/// How a study parameter varies.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ParamKind {
    /// On a grid.
    Grid,
    /// Drawn from a distribution.
    Sampled,
}

/// A parameter of a study, as its plan records it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StudyParam {
    /// Its path.
    pub path: String,
    /// Grid or sampled.
    pub kind: ParamKind,
    /// Grid values (grid).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub values: Vec<f64>,
    /// The distribution as written (sampled).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub distribution: Option<String>,
}

/// A study's definition: everything that determines its results.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StudyPlan {
    /// Vehicle name.
    pub vehicle: String,
    /// Track name.
    pub track: String,
    /// Speeds, km/h.
    pub speeds_kmh: Vec<f64>,
    /// Variants (`base`: the vehicle without variant).
    pub variants: Vec<String>,
    /// Spectral or time.
    pub method: Method,
    /// Time domain: the seeds of each run (empty for the spectral method).
    pub seeds: Vec<u64>,
    /// Time domain: duration, s.
    pub duration_s: Option<f64>,
    /// Time domain: sample rate, Hz.
    pub sample_rate_hz: Option<f64>,
    /// The parameters: grid ones first, then sampled ones; a set's values are in this order.
    pub parameters: Vec<StudyParam>,
    /// Draws (Saltelli: base rows).
    pub samples: usize,
    /// The design's name.
    pub design: String,
    /// A Saltelli design (Sobol' indices).
    pub sobol: bool,
    /// The design's seed.
    pub seed: u64,
    /// Settings applied to every set (`PATH=VALUE`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub settings: Vec<String>,
    /// Parameter sets drawn or gridded (the statistics' population).
    pub sets: usize,
    /// One-at-a-time sets after them: the medians, then each sampled parameter at its P5 and
    /// P95 (none with a grid or without sampled parameters).
    pub oat_sets: usize,
    /// Content hashes of the input files and of this plan's options.
    pub inputs: SweepInputs,
}

impl StudyPlan {
    /// Runs per set: variants × speeds × seeds (1 seed for the spectral method).
    pub fn runs_per_set(&self) -> usize {
        self.variants.len() * self.speeds_kmh.len() * self.seeds.len().max(1)
    }

    /// Runs in all.
    pub fn total_runs(&self) -> usize {
        (self.sets + self.oat_sets) * self.runs_per_set()
    }

    /// The (set, variant, speed, seed) of run `index`: set-major, then variant, speed, seed.
    pub fn key(&self, index: usize) -> (usize, usize, usize, usize) {
        let seeds = self.seeds.len().max(1);
        let speeds = self.speeds_kmh.len();
        let per_variant = speeds * seeds;
        let set = index / self.runs_per_set();
        let rest = index % self.runs_per_set();
        (
            set,
            rest / per_variant,
            (rest % per_variant) / seeds,
            rest % seeds,
        )
    }

    /// The sampled parameters' distributions, in order.
    pub fn distributions(&self) -> Result<Vec<Distribution>> {
        self.parameters
            .iter()
            .filter_map(|p| p.distribution.as_ref())
            .map(|d| Distribution::parse(d, "plan.parameters.distribution"))
            .collect()
    }

    /// The number of grid parameters (they come first in a set).
    pub fn grid_parameters(&self) -> usize {
        self.parameters
            .iter()
            .filter(|p| p.kind == ParamKind::Grid)
            .count()
    }
}

/// Every parameter set of `plan`, in set order: the grid's cartesian product (first parameter
/// outermost) × the draws, then the one-at-a-time sets.
pub fn sets(plan: &StudyPlan) -> Result<Vec<Vec<f64>>> {
    let dists = plan.distributions()?;
    let d = dists.len();
    let mut combos: Vec<Vec<f64>> = vec![Vec::new()];
    for p in plan.parameters.iter().filter(|p| p.kind == ParamKind::Grid) {
        combos = combos
            .into_iter()
            .flat_map(|c| {
                p.values.iter().map(move |v| {
                    let mut c = c.clone();
                    c.push(*v);
                    c
                })
            })
            .collect();
    }
    let draws: Vec<Vec<f64>> = if d == 0 {
        vec![Vec::new()]
    } else {
        let design = Design::parse(&plan.design, "design")?;
        let points = if plan.sobol {
            saltelli::sample(design, plan.samples, d, plan.seed)?
        } else {
            unit_points(design, plan.samples, d, plan.seed)?
        };
        points
            .iter()
            .map(|u| dists.iter().zip(u).map(|(g, &u)| g.quantile(u)).collect())
            .collect()
    };
    let mut out = Vec::with_capacity(combos.len() * draws.len());
    for c in &combos {
        for r in &draws {
            out.push(c.iter().chain(r).copied().collect());
        }
    }
    if plan.oat_sets > 0 {
        let median: Vec<f64> = dists.iter().map(|g| g.percentile(50.0)).collect();
        out.push(median.clone());
        for (i, g) in dists.iter().enumerate() {
            for p in [5.0, 95.0] {
                let mut s = median.clone();
                s[i] = g.percentile(p);
                out.push(s);
            }
        }
    }
    Ok(out)
}
