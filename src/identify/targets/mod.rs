//! The targets file (`railride identify VEHICLE TARGETS.toml`): what was measured, with its
//! uncertainty and the variant it belongs to, and optionally which parameters to free.
//!
//! ```toml
//! description = "hammer test of the demonstrator"
//! [[free]]
//! path = "carbody.bending_stiffness_n_m2"   # a parameter path (`railride model --parameters`)
//! lo = 3000.0                               # optional bounds, physical units
//! hi = 13000.0
//! # scale = "log" (default: the parameter is positive, steps are relative) or "linear"
//!
//! [[target]]
//! name = "first bending, no bars"           # optional (default `target[i]`)
//! variant = "base"                           # optional (default the base vehicle)
//! kind = "frequency"                         # frequency | damping | frf_peak | frf_curve
//! mode = "carbody symmetric"                 # a mode class as `railride modes` labels it,
//! order = 1                                  #   or a family, and its order (default 1)
//! value = 9.012                              # Hz (a damping ratio for kind = "damping")
//! relative_sigma = 0.005                     # or `sigma` in the value's unit
//! ```
//!
//! A mode may instead be named by its measured shape: `sensors_m = [x…]` (positions along the
//! carbody, m) and `shape = [w…]` (real amplitudes there); the model's mode with the largest MAC
//! against it is taken (it must reach `min_mac`, default 0.8).
//!
//! `kind = "frf_peak"`: `force_at_m`, `response_at_m`, the search band `fmin_hz`/`fmax_hz`,
//! the peak's `frequency_hz` with `frequency_sigma_hz` or `frequency_relative_sigma`, and its
//! `magnitude` (accelerance, m/(N·s²)) with `magnitude_sigma` or `magnitude_relative_sigma`:
//! the highest peak of the model's accelerance in the band is compared.
//!
//! `kind = "frf_curve"`: `file` (a CSV, [`super::curve`], relative to the targets file),
//! `force_at_m`, `response_at_m`, optional `fmin_hz`/`fmax_hz` (rows outside are not used),
//! `magnitude_relative_sigma` (each row's residual is `ln(|H_model|/|H_measured|)/σ_rel`: the
//! relative error of a magnitude, to first order, and fair over decades), and, when the file
//! has phases, optionally `phase_sigma_deg` (the phase difference, wrapped to ±180°, over it).

use std::path::Path;

use serde::Deserialize;

use super::curve::MeasuredCurve;

mod check;
use super::lm::Scale;
use crate::error::{Invalid, Result};

/// Largest targets file read, bytes (a hand-written file is a few kB).
pub const MAX_TARGETS_BYTES: u64 = 4 << 20;

/// The targets file as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TargetsSpec {
    /// What the test was.
    #[serde(default)]
    pub description: Option<String>,
    /// Free parameters (the command line's `--free` adds to them or replaces one by path).
    #[serde(default)]
    pub free: Vec<FreeSpec>,
    /// The measured quantities.
    #[serde(default)]
    pub target: Vec<TargetSpec>,
}

/// `[[free]]`: a parameter to identify.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FreeSpec {
    /// The parameter's path.
    pub path: String,
    /// Lower bound, physical units (default: 0 for a log-scaled parameter, −∞ for a linear one).
    #[serde(default)]
    pub lo: Option<f64>,
    /// Upper bound (default +∞).
    #[serde(default)]
    pub hi: Option<f64>,
    /// `log` (default) or `linear`.
    #[serde(default)]
    pub scale: Option<ScaleSpec>,
}

/// How a free parameter is varied, as written.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ScaleSpec {
    /// Relative steps, positive values.
    Log,
    /// Absolute steps.
    Linear,
}

impl FreeSpec {
    /// Parses a `--free PATH[=lo:hi]` value (either bound may be left empty).
    pub fn parse_flag(text: &str) -> Result<FreeSpec> {
        let bad = |rule: &str| Invalid::option("free", text, rule.to_string());
        let (path, range) = match text.split_once('=') {
            Some((p, r)) => (p.trim(), Some(r.trim())),
            None => (text.trim(), None),
        };
        if path.is_empty() {
            return Err(bad(
                "must be PATH or PATH=LO:HI, e.g. carbody.bending_stiffness_n_m2=3000:13000",
            )
            .into());
        }
        let (mut lo, mut hi) = (None, None);
        if let Some(r) = range {
            let Some((a, b)) = r.split_once(':') else {
                return Err(bad(
                    "the bounds must be LO:HI (either may be empty), e.g. =3000:13000",
                )
                .into());
            };
            let num = |s: &str| -> Result<Option<f64>> {
                let s = s.trim();
                if s.is_empty() {
                    return Ok(None);
                }
                s.parse::<f64>()
                    .ok()
                    .filter(|v| !v.is_nan())
                    .map(Some)
                    .ok_or_else(|| bad("the bounds LO:HI must be numbers").into())
            };
            lo = num(a)?;
            hi = num(b)?;
        }
        Ok(FreeSpec {
            path: path.to_string(),
            lo,
            hi,
            scale: None,
        })
    }

    /// The scale (default log).
    pub fn scale(&self) -> Scale {
        match self.scale {
            Some(ScaleSpec::Linear) => Scale::Linear,
            _ => Scale::Log,
        }
    }

    /// The bounds with their defaults.
    pub fn bounds(&self) -> (f64, f64) {
        let lo_default = match self.scale() {
            Scale::Log => 0.0,
            Scale::Linear => f64::NEG_INFINITY,
        };
        (
            self.lo.unwrap_or(lo_default),
            self.hi.unwrap_or(f64::INFINITY),
        )
    }
}

/// The kind of a target, as written.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum KindSpec {
    /// A modal frequency, Hz.
    Frequency,
    /// A modal damping ratio.
    Damping,
    /// An FRF peak's frequency and magnitude.
    FrfPeak,
    /// A measured FRF curve.
    FrfCurve,
}

/// `[[target]]` as written (which fields each kind takes: the module docs).
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct TargetSpec {
    pub name: Option<String>,
    pub variant: Option<String>,
    pub kind: Option<KindSpec>,
    pub mode: Option<String>,
    pub order: Option<usize>,
    pub sensors_m: Option<Vec<f64>>,
    pub shape: Option<Vec<f64>>,
    pub min_mac: Option<f64>,
    pub value: Option<f64>,
    pub sigma: Option<f64>,
    pub relative_sigma: Option<f64>,
    pub force_at_m: Option<f64>,
    pub response_at_m: Option<f64>,
    pub fmin_hz: Option<f64>,
    pub fmax_hz: Option<f64>,
    pub frequency_hz: Option<f64>,
    pub frequency_sigma_hz: Option<f64>,
    pub frequency_relative_sigma: Option<f64>,
    pub magnitude: Option<f64>,
    pub magnitude_sigma: Option<f64>,
    pub magnitude_relative_sigma: Option<f64>,
    pub file: Option<String>,
    pub phase_sigma_deg: Option<f64>,
}

/// Which mode a modal target means.
#[derive(Debug, Clone, PartialEq)]
pub enum ModeRef {
    /// By class label (or family) and 1-based order.
    Class {
        /// `carbody bending 1 (symmetric)`, `bar`, `carbody symmetric`, ….
        label: String,
        /// 1-based order among the modes of that class.
        order: usize,
    },
    /// By the largest MAC with a measured shape.
    Shape {
        /// Sensor positions along the carbody, m.
        sensors_m: Vec<f64>,
        /// Measured real amplitudes there.
        shape: Vec<f64>,
        /// Least MAC accepted.
        min_mac: f64,
    },
}

/// What a target measures, validated (SI).
#[derive(Debug, Clone, PartialEq)]
pub enum Quantity {
    /// A modal frequency.
    Frequency {
        /// The mode.
        mode: ModeRef,
        /// Measured, Hz.
        value_hz: f64,
        /// Its standard deviation, Hz.
        sigma_hz: f64,
    },
    /// A modal damping ratio.
    Damping {
        /// The mode.
        mode: ModeRef,
        /// Measured ratio.
        value: f64,
        /// Its standard deviation.
        sigma: f64,
    },
    /// The highest accelerance peak in a band.
    FrfPeak {
        /// Force position, m.
        force_at_m: f64,
        /// Response position, m.
        response_at_m: f64,
        /// Search band, Hz.
        band_hz: [f64; 2],
        /// Measured peak frequency, Hz, and its σ.
        frequency_hz: [f64; 2],
        /// Measured peak magnitude, m/(N·s²), and its σ.
        magnitude: [f64; 2],
    },
    /// A measured accelerance curve.
    FrfCurve {
        /// Force position, m.
        force_at_m: f64,
        /// Response position, m.
        response_at_m: f64,
        /// The file as given (relative to the targets file).
        file: String,
        /// The rows used.
        curve: MeasuredCurve,
        /// Relative σ of the magnitudes.
        magnitude_relative_sigma: f64,
        /// σ of the phases, degrees, when fitted.
        phase_sigma_deg: Option<f64>,
    },
}

/// One measured target.
#[derive(Debug, Clone, PartialEq)]
pub struct Target {
    /// Its name in the report.
    pub name: String,
    /// Its field in the file, `target[i]`.
    pub field: String,
    /// The variant (`None`: the base vehicle).
    pub variant: Option<String>,
    /// What it measures.
    pub quantity: Quantity,
}

impl Target {
    /// The variant's name, `base` when none.
    pub fn variant_name(&self) -> &str {
        self.variant.as_deref().unwrap_or("base")
    }

    /// How many weighted residuals it gives.
    pub fn residual_count(&self) -> usize {
        match &self.quantity {
            Quantity::Frequency { .. } | Quantity::Damping { .. } => 1,
            Quantity::FrfPeak { .. } => 2,
            Quantity::FrfCurve {
                curve,
                phase_sigma_deg,
                ..
            } => curve.frequency_hz.len() * if phase_sigma_deg.is_some() { 2 } else { 1 },
        }
    }
}

/// A targets file, validated.
#[derive(Debug, Clone, PartialEq)]
pub struct Targets {
    /// The file, for messages.
    pub source: String,
    /// Its description.
    pub description: Option<String>,
    /// The free parameters it names.
    pub free: Vec<FreeSpec>,
    /// The targets, in file order.
    pub targets: Vec<Target>,
}

impl Targets {
    /// Reads and validates the targets file at `path` (curve files relative to it). At least
    /// one target is required.
    pub fn read(path: &Path) -> Result<Targets> {
        let text = crate::input::read_text(path, MAX_TARGETS_BYTES, "targets file")?;
        Targets::parse(
            &text,
            &path.display().to_string(),
            path.parent().unwrap_or(Path::new("")),
        )
    }

    /// Parses targets-file text; `source` names it, curve files are read relative to `dir`.
    pub fn parse(text: &str, source: &str, dir: &Path) -> Result<Targets> {
        let spec: TargetsSpec = crate::error::parse_toml(text, source, "targets file")?;
        if spec.target.is_empty() {
            return Err(Invalid::new(
                source,
                "target",
                "none",
                "a targets file needs at least one [[target]]",
            )
            .into());
        }
        for (i, f) in spec.free.iter().enumerate() {
            check_free(f, source, &format!("free[{i}]"))?;
            if let Some(j) = spec.free[..i].iter().position(|g| g.path == f.path) {
                return Err(Invalid::new(
                    source,
                    format!("free[{i}].path"),
                    &f.path,
                    format!("is already free[{j}]"),
                )
                .into());
            }
        }
        let targets = spec
            .target
            .iter()
            .enumerate()
            .map(|(i, t)| check::target(t, i, source, dir))
            .collect::<Result<Vec<_>>>()?;
        Ok(Targets {
            source: source.to_string(),
            description: spec.description,
            free: spec.free,
            targets,
        })
    }

    /// The free parameters: the file's, with `flags` (`--free`) added, or replacing the
    /// file's entry of the same path.
    pub fn free_with(&self, flags: &[FreeSpec]) -> Result<Vec<FreeSpec>> {
        let mut out = self.free.clone();
        for f in flags {
            check_free(f, crate::error::OPTIONS, "free")?;
            match out.iter_mut().find(|g| g.path == f.path) {
                Some(g) => *g = f.clone(),
                None => out.push(f.clone()),
            }
        }
        Ok(out)
    }
}

fn check_free(f: &FreeSpec, source: &str, field: &str) -> Result<()> {
    let (lo, hi) = f.bounds();
    if lo.is_nan() || hi.is_nan() || lo >= hi {
        return Err(Invalid::new(
            source,
            field,
            format!("{}={lo}:{hi}", f.path),
            "the bounds must be lo < hi",
        )
        .into());
    }
    if f.scale() == Scale::Log && lo < 0.0 {
        return Err(Invalid::new(
            source,
            format!("{field}.lo"),
            lo,
            "a log-scaled parameter is positive: lo must be >= 0 (or give scale = \"linear\")",
        )
        .into());
    }
    Ok(())
}
