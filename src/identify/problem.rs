//! The vehicle as a model for the fit: free parameter paths set in the vehicle file's text,
//! each target's variant built, and the targets measured on it ([`super::measure`]).
//!
//! A free parameter acts in every variant of the targets that has its path (a parameter of the
//! plate is shared by the test without bars and the test with bars; the anchorage exists only
//! in the bars variant); it must exist in at least one, with one value in all of them (its
//! start). Every evaluation builds each variant once, from the file's text with the settings
//! applied ([`VehicleModel::from_text_set`], validated as the file is: a trial value the file
//! would refuse fails that step, and the fit takes a shorter one).

use std::path::{Path, PathBuf};

use rayon::prelude::*;

use super::lm::{Evaluate, FreeParameter};
use super::measure::{Measured, measure};
use super::targets::{FreeSpec, Target};
use crate::error::{Invalid, Result};
use crate::model::VehicleModel;
use crate::model::paths::{self, Setting};

/// A free parameter resolved on the vehicle.
#[derive(Debug, Clone, PartialEq)]
pub struct Free {
    /// The fit's view: name (the path), start, bounds, scale.
    pub parameter: FreeParameter,
    /// Its unit.
    pub unit: String,
    /// The variants (of [`Problem::variants`]) it exists in.
    pub variants: Vec<bool>,
}

/// The vehicle file, the targets and the free parameters.
#[derive(Debug, Clone)]
pub struct Problem {
    text: String,
    path: PathBuf,
    /// The targets file, for messages.
    pub source: String,
    /// The targets.
    pub targets: Vec<Target>,
    /// The variants the targets use, in order of first use (`None`: base).
    pub variants: Vec<Option<String>>,
    /// The free parameters.
    pub free: Vec<Free>,
}

/// Edit distance (for the closest paths in a message).
fn distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for j in 0..b.len() {
            let cur = row[j + 1];
            row[j + 1] = (prev + usize::from(ca != b[j]))
                .min(row[j] + 1)
                .min(cur + 1);
            prev = cur;
        }
    }
    row[b.len()]
}

impl Problem {
    /// Resolves `free` (from `free_source`, a targets file or the command line; `fields` names
    /// each entry there) on the vehicle file `text` read from `path`, for `targets`. Not
    /// `strict` (the validation targets, at the identified values): a parameter in none of the
    /// targets' variants is left out, and neither its start nor its bounds are checked.
    pub fn new(
        text: String,
        path: &Path,
        source: &str,
        targets: Vec<Target>,
        free: &[(FreeSpec, String, String)],
        strict: bool,
    ) -> Result<Problem> {
        let vehicle = path.display().to_string();
        let spec = crate::model::parse_spec(&text, &vehicle)?;
        let mut variants: Vec<Option<String>> = Vec::new();
        for t in &targets {
            if !variants.contains(&t.variant) {
                variants.push(t.variant.clone());
            }
        }
        let names: Vec<String> = spec.variant.iter().map(|v| v.name.clone()).collect();
        for t in &targets {
            if let Some(v) = &t.variant
                && !names.contains(v)
            {
                return Err(Invalid::new(
                    source,
                    format!("{}.variant", t.field),
                    v,
                    format!(
                        "is not a variant of {vehicle}; its variants are: base{}",
                        names.iter().map(|n| format!(", {n}")).collect::<String>()
                    ),
                )
                .into());
            }
        }
        let lists = variants
            .iter()
            .map(|v| paths::parameters(&spec, v.as_deref(), &vehicle))
            .collect::<Result<Vec<_>>>()?;
        let mut resolved = Vec::new();
        for (f, from, field) in free {
            resolved.extend(resolve_free(
                f, from, field, &lists, &variants, &vehicle, strict,
            )?);
        }
        Ok(Problem {
            text,
            path: path.to_path_buf(),
            source: source.to_string(),
            targets,
            variants,
            free: resolved,
        })
    }

    /// The fit's parameters.
    pub fn parameters(&self) -> Vec<FreeParameter> {
        self.free.iter().map(|f| f.parameter.clone()).collect()
    }

    /// The settings of variant `k` at values `x`.
    fn settings(&self, k: usize, x: &[f64]) -> Vec<Setting> {
        self.free
            .iter()
            .zip(x)
            .filter(|(f, _)| f.variants[k])
            .map(|(f, &v)| Setting {
                path: f.parameter.name.clone(),
                value: v,
            })
            .collect()
    }

    /// The models of every variant at `x`, in [`Problem::variants`] order.
    pub fn models(&self, x: &[f64]) -> Result<Vec<VehicleModel>> {
        (0..self.variants.len())
            .into_par_iter()
            .map(|k| {
                VehicleModel::from_text_set(
                    self.text.clone(),
                    &self.path,
                    self.variants[k].as_deref(),
                    &self.settings(k, x),
                )
            })
            .collect()
    }

    /// Every target measured at `x`.
    pub fn measure(&self, x: &[f64]) -> Result<Vec<Measured>> {
        let models = self.models(x)?;
        self.targets
            .iter()
            .map(|t| {
                let k = self
                    .variants
                    .iter()
                    .position(|v| *v == t.variant)
                    .unwrap_or(0);
                measure(&models[k], t, &self.source)
            })
            .collect()
    }

    /// The vehicle file's text.
    pub fn text(&self) -> &str {
        &self.text
    }

    /// The vehicle file.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

impl Evaluate for Problem {
    fn evaluate(&self, x: &[f64]) -> Result<Vec<f64>> {
        Ok(self
            .measure(x)?
            .iter()
            .flat_map(|m| m.values.iter().map(|v| v.residual))
            .collect())
    }
}

/// `f` (from `from` at `field`) on the parameter lists of the targets' `variants`; `None` when
/// no variant has it and not `strict`.
fn resolve_free(
    f: &FreeSpec,
    from: &str,
    field: &str,
    lists: &[Vec<paths::Parameter>],
    variants: &[Option<String>],
    vehicle: &str,
    strict: bool,
) -> Result<Option<Free>> {
    let found: Vec<Option<&paths::Parameter>> = lists
        .iter()
        .map(|l| l.iter().find(|p| p.path == f.path))
        .collect();
    let Some(first) = found.iter().flatten().next() else {
        if !strict {
            return Ok(None);
        }
        let mut all: Vec<&str> = lists.iter().flatten().map(|p| p.path.as_str()).collect();
        all.sort_by_key(|p| (distance(p, &f.path), *p));
        all.dedup();
        return Err(Invalid::new(
            from,
            field,
            &f.path,
            format!(
                "is not a numeric parameter of {vehicle} in the targets' variants ({}); closest: {}",
                variants.iter().map(|v| v.as_deref().unwrap_or("base")).collect::<Vec<_>>().join(", "),
                all.iter().take(4).copied().collect::<Vec<_>>().join(", ")
            ),
        )
        .into());
    };
    if first.integer {
        return Err(Invalid::new(
            from,
            field,
            &f.path,
            "is a count (a whole number): a fit varies its parameters continuously",
        )
        .into());
    }
    for (k, p) in found.iter().enumerate() {
        if let Some(p) = p
            && strict
            && p.value != first.value
        {
            return Err(Invalid::new(
                from,
                field,
                &f.path,
                format!(
                    "has different values in the targets' variants ({} in {}, {} in {}): a shared free parameter must start from one value",
                    first.value,
                    variants[found.iter().position(Option::is_some).unwrap_or(0)].as_deref().unwrap_or("base"),
                    p.value,
                    variants[k].as_deref().unwrap_or("base"),
                ),
            )
            .into());
        }
    }
    let (lo, hi) = f.bounds();
    let parameter = FreeParameter {
        name: f.path.clone(),
        start: first.value,
        lo,
        hi,
        scale: f.scale(),
    };
    if strict {
        parameter.validate(from, field)?;
    }
    Ok(Some(Free {
        parameter,
        unit: first.unit.to_string(),
        variants: found.iter().map(Option::is_some).collect(),
    }))
}
