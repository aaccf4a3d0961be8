//! The validated track: a band-limited PSD (or a measured profile) plus isolated defects.

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use super::defect::Defect;
use super::measured::MeasuredProfile;
use super::profile::{Extension, Profile};
use super::psd::Psd;
use super::spec::{PSD_TYPES, TrackSpec};
use super::synth;
use super::validate::{defect_model, psd_model};
use crate::error::{Error, Invalid, Result};
use crate::numeric::memory::PagePool;

/// Default shortest wavelength of the band, m.
pub const DEFAULT_LAMBDA_MIN_M: f64 = 1.0;
/// Default longest wavelength of the band, m.
pub const DEFAULT_LAMBDA_MAX_M: f64 = 150.0;
/// Default grid spacing as a fraction of the shortest wavelength (10 samples per λ_min).
pub const DEFAULT_SAMPLES_PER_LAMBDA_MIN: f64 = 10.0;
/// Coarsest grid allowed: this many samples per shortest wavelength.
pub const MIN_SAMPLES_PER_LAMBDA_MIN: f64 = 4.0;
/// The synthesis period is at least this many longest wavelengths (resolution of the band's
/// long-wavelength end), whatever the requested length.
pub const MIN_PERIOD_IN_LAMBDA_MAX: f64 = 10.0;

/// What drives the profile.
#[derive(Debug, Clone)]
pub enum Excitation {
    /// A one-sided PSD synthesised over a wavelength band.
    Random {
        /// The spectrum (not band-limited).
        psd: Psd,
        /// Shortest wavelength λ_min, m.
        lambda_min_m: f64,
        /// Longest wavelength λ_max, m.
        lambda_max_m: f64,
    },
    /// A measured profile, resampled to the run's grid.
    Measured {
        /// The CSV it came from.
        file: PathBuf,
        /// Its rows.
        profile: MeasuredProfile,
    },
}

/// A validated track: immutable, SI, `Send + Sync`, shared read-only by parallel runs.
#[derive(Debug, Clone)]
pub struct TrackModel {
    name: String,
    source_path: PathBuf,
    source_text: String,
    description: Option<String>,
    excitation: Excitation,
    defects: Vec<Defect>,
}

impl TrackModel {
    /// Reads and validates a track file (`tracks/NAME.toml`).
    pub fn load(path: &Path) -> Result<TrackModel> {
        let text =
            crate::input::read_text(path, crate::input::limits::MAX_TOML_BYTES, "track file")?;
        TrackModel::parse(&text, path)
    }

    /// Parses and validates track-file text; `path` names it (stem = track name) and anchors a
    /// measured profile's relative CSV path.
    pub fn parse(text: &str, path: &Path) -> Result<TrackModel> {
        let src = path.display().to_string();
        // Unknown PSD type: list the valid ones (serde's message would too, less plainly).
        if let Ok(table) = text.parse::<toml::Table>()
            && let Some(psd) = table.get("psd").and_then(|p| p.as_table())
        {
            let ty = psd.get("type");
            if !ty
                .and_then(|t| t.as_str())
                .is_some_and(|t| PSD_TYPES.contains(&t))
            {
                let value = ty.map_or("missing".to_string(), |t| t.to_string());
                return Err(Invalid::new(
                    src,
                    "psd.type",
                    value,
                    format!("must be one of: {}", PSD_TYPES.join(", ")),
                )
                .into());
            }
        }
        let spec: TrackSpec = crate::error::parse_toml(text, &src, "track file")?;
        TrackModel::from_spec(&spec, path, text)
    }

    /// Validates a parsed spec. `path` names the track and anchors relative paths; `text` is kept
    /// as [`source_text`](Self::source_text).
    pub fn from_spec(spec: &TrackSpec, path: &Path, text: &str) -> Result<TrackModel> {
        let src = path.display().to_string();
        let bad = |field: &str, value: &dyn std::fmt::Display, rule: &str| -> Error {
            Invalid::new(src.clone(), field, value, rule).into()
        };
        let positive = |field: &str, v: f64| -> Result<f64> {
            if v.is_finite() && v > 0.0 {
                Ok(v)
            } else {
                Err(bad(field, &v, "must be finite and > 0"))
            }
        };
        let excitation = match (&spec.psd, &spec.profile) {
            (Some(_), Some(_)) => {
                return Err(bad(
                    "psd, profile",
                    &"both",
                    "give exactly one of [psd] and [profile]",
                ));
            }
            (None, None) => {
                return Err(bad(
                    "psd",
                    &"missing",
                    "give exactly one of [psd] and [profile]",
                ));
            }
            (Some(psd), None) => {
                let psd = psd_model(psd, &src)?;
                let band = spec.band.as_ref();
                let lmin = band
                    .and_then(|b| b.lambda_min_m)
                    .unwrap_or(DEFAULT_LAMBDA_MIN_M);
                let lmax = band
                    .and_then(|b| b.lambda_max_m)
                    .unwrap_or(DEFAULT_LAMBDA_MAX_M);
                let (lo, hi) = super::validate::LAMBDA_RANGE_M;
                for (field, v) in [("band.lambda_min_m", lmin), ("band.lambda_max_m", lmax)] {
                    positive(field, v)?;
                    if !(lo..=hi).contains(&v) {
                        return Err(bad(field, &v, &format!("must lie in [{lo}, {hi}] m")));
                    }
                }
                if lmin >= lmax {
                    return Err(bad(
                        "band.lambda_min_m",
                        &lmin,
                        &format!("must be < band.lambda_max_m = {lmax}"),
                    ));
                }
                if let Psd::Tabulated { ln_omega, .. } = &psd {
                    let (o_lo, o_hi) = (ln_omega[0].exp(), ln_omega[ln_omega.len() - 1].exp());
                    let (b_lo, b_hi) = (2.0 * PI / lmax, 2.0 * PI / lmin);
                    if b_lo < o_lo * (1.0 - 1e-12) || b_hi > o_hi * (1.0 + 1e-12) {
                        return Err(bad(
                            "band",
                            &format!("{lmin}–{lmax} m (Ω {b_lo:.6}–{b_hi:.6} rad/m)"),
                            &format!("must lie inside the table (Ω {o_lo:.6}–{o_hi:.6} rad/m)"),
                        ));
                    }
                }
                Excitation::Random {
                    psd,
                    lambda_min_m: lmin,
                    lambda_max_m: lmax,
                }
            }
            (None, Some(m)) => {
                if spec.band.is_some() {
                    return Err(bad(
                        "band",
                        &"given",
                        "a measured profile is used as measured: remove [band]",
                    ));
                }
                let scale = match m.elevation_unit.as_deref() {
                    None | Some("m") => 1.0,
                    Some("mm") => 1e-3,
                    Some(other) => {
                        return Err(bad("profile.elevation_unit", &other, "must be `m` or `mm`"));
                    }
                };
                let file = path.parent().unwrap_or(Path::new("")).join(&m.file);
                let profile = MeasuredProfile::read(&file, scale).map_err(|e| match e {
                    Error::Read { path, source } => bad(
                        "profile.file",
                        &path.display(),
                        &format!("cannot read the profile CSV: {source}"),
                    ),
                    other => other,
                })?;
                Excitation::Measured { file, profile }
            }
        };
        let defects = spec
            .defect
            .iter()
            .enumerate()
            .map(|(i, d)| defect_model(d, i, &src))
            .collect::<Result<Vec<_>>>()?;
        let name = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "track".to_string());
        let model = TrackModel {
            name,
            source_path: path.to_path_buf(),
            source_text: text.to_string(),
            description: spec.description.clone(),
            excitation,
            defects,
        };
        if let Some(variance) = model.band_variance_m2() {
            let rms = variance.sqrt();
            let max = super::validate::MAX_BAND_RMS_M;
            if !(rms.is_finite() && rms <= max) {
                return Err(bad(
                    "psd",
                    &format!("band rms {rms:e} m"),
                    &format!("the irregularity's rms over the band must be finite and ≤ {max} m"),
                ));
            }
        }
        Ok(model)
    }

    /// The track name: the file stem, e.g. `ore-b176-low`.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The file it was read from.
    pub fn source_path(&self) -> &Path {
        &self.source_path
    }

    /// The file's text, as read (attached to MCAP outputs).
    pub fn source_text(&self) -> &str {
        &self.source_text
    }

    /// The file's `description`, if any.
    pub fn description(&self) -> Option<&str> {
        self.description.as_deref()
    }

    /// What drives the profile.
    pub fn excitation(&self) -> &Excitation {
        &self.excitation
    }

    /// The isolated defects.
    pub fn defects(&self) -> &[Defect] {
        &self.defects
    }

    /// The PSD (not band-limited); `None` for a measured profile.
    pub fn psd(&self) -> Option<&Psd> {
        match &self.excitation {
            Excitation::Random { psd, .. } => Some(psd),
            Excitation::Measured { .. } => None,
        }
    }

    /// A short human label: the PSD and band, or the measured file.
    pub fn label(&self) -> String {
        match &self.excitation {
            Excitation::Random {
                psd,
                lambda_min_m,
                lambda_max_m,
            } => format!("{}, band {lambda_min_m}–{lambda_max_m} m", psd.label()),
            Excitation::Measured { file, profile } => format!(
                "measured profile {} ({} rows, {}–{} m)",
                file.display(),
                profile.x_m.len(),
                profile.start_m(),
                profile.end_m()
            ),
        }
    }

    /// The wavelength band (λ_min, λ_max), m. For a measured profile: (2 × its mean row spacing,
    /// its length), the band the record can resolve.
    pub fn band_m(&self) -> (f64, f64) {
        match &self.excitation {
            Excitation::Random {
                lambda_min_m,
                lambda_max_m,
                ..
            } => (*lambda_min_m, *lambda_max_m),
            Excitation::Measured { profile, .. } => (
                2.0 * profile.mean_spacing_m(),
                profile.end_m() - profile.start_m(),
            ),
        }
    }

    /// The band as spatial angular frequencies (Ω_lo, Ω_hi) = (2π/λ_max, 2π/λ_min), rad/m.
    pub fn band_rad_per_m(&self) -> (f64, f64) {
        let (lmin, lmax) = self.band_m();
        (2.0 * PI / lmax, 2.0 * PI / lmin)
    }

    /// One-sided spatial PSD S(Ω), m²/(rad/m), band-limited (0 outside the band, band edges
    /// included); `None` for a measured profile.
    pub fn psd_spatial(&self, omega_rad_per_m: f64) -> Option<f64> {
        let psd = self.psd()?;
        let (lo, hi) = self.band_rad_per_m();
        Some(if omega_rad_per_m >= lo && omega_rad_per_m <= hi {
            psd.spatial(omega_rad_per_m)
        } else {
            0.0
        })
    }

    /// One-sided time PSD at speed v: G(f) = 2π·S(2πf/v)/v, m²/Hz (band-limited); `None` for a
    /// measured profile.
    pub fn psd_time(&self, frequency_hz: f64, speed_m_s: f64) -> Option<f64> {
        let s = self.psd_spatial(2.0 * PI * frequency_hz / speed_m_s)?;
        Some(super::psd::time_psd_per_hz(s, speed_m_s))
    }

    /// Target variance over the band, ∫ S dΩ (numerical), m²; `None` for a measured profile.
    pub fn band_variance_m2(&self) -> Option<f64> {
        let psd = self.psd()?;
        let (lo, hi) = self.band_rad_per_m();
        Some(psd.band_variance(lo, hi))
    }

    /// Default grid spacing, m: λ_min/10 for a PSD, the mean row spacing for a measured profile.
    pub fn default_spacing_m(&self) -> f64 {
        match &self.excitation {
            Excitation::Random { lambda_min_m, .. } => {
                lambda_min_m / DEFAULT_SAMPLES_PER_LAMBDA_MIN
            }
            Excitation::Measured { profile, .. } => profile.mean_spacing_m(),
        }
    }

    /// A profile covering at least `[start_m, start_m + length_m]`, m (the simulator starts at
    /// −max wheelset offset). A PSD track is synthesised with `seed` (see [`synth`](super::synth))
    /// on a periodic grid of N points (the smallest even 2^a·3^b·5^c with
    /// `N·Δx ≥ max(length, 10·λ_max)`, so a run spans about one period); a measured profile
    /// is resampled (its first elevation held before its first row; it must reach
    /// `start + length`). `spacing_m` defaults to [`default_spacing_m`](Self::default_spacing_m).
    pub fn synthesise(
        &self,
        start_m: f64,
        length_m: f64,
        seed: u64,
        spacing_m: Option<f64>,
    ) -> Result<Profile> {
        self.synthesise_in(&PagePool::default(), start_m, length_m, seed, spacing_m)
    }

    /// [`synthesise`](Self::synthesise) with the synthesis' large buffers from `pool` (a
    /// run's or a sweep's workspace).
    pub fn synthesise_in(
        &self,
        pool: &PagePool,
        start_m: f64,
        length_m: f64,
        seed: u64,
        spacing_m: Option<f64>,
    ) -> Result<Profile> {
        if !start_m.is_finite() {
            return Err(Invalid::option("start_m", start_m, "must be finite").into());
        }
        if !(length_m.is_finite() && length_m > 0.0) {
            return Err(Invalid::option("length_m", length_m, "must be finite and > 0").into());
        }
        let spacing = spacing_m.unwrap_or_else(|| self.default_spacing_m());
        if !(spacing.is_finite() && spacing > 0.0) {
            return Err(Invalid::option("spacing_m", spacing, "must be finite and > 0").into());
        }
        match &self.excitation {
            Excitation::Random {
                psd,
                lambda_min_m,
                lambda_max_m,
            } => {
                check_spacing_for_band(spacing, *lambda_min_m)?;
                let period = length_m.max(MIN_PERIOD_IN_LAMBDA_MAX * lambda_max_m);
                let n = synth::grid_points(period, spacing);
                if n > synth::MAX_POINTS {
                    return Err(Invalid::option(
                        "length_m / spacing_m",
                        format!("{length_m} m / {spacing} m"),
                        format!("needs more than {} grid points", synth::MAX_POINTS),
                    )
                    .into());
                }
                let (z, m) = synth::random_phase_series(
                    |o| psd.spatial(o),
                    self.band_rad_per_m(),
                    n,
                    spacing,
                    seed,
                    pool,
                );
                if z.iter().chain(m.iter()).any(|v| !v.is_finite()) {
                    return Err(Invalid::new(
                        self.source_path.display().to_string(),
                        "psd",
                        self.label(),
                        "gives a non-finite profile",
                    )
                    .into());
                }
                Ok(Profile::new(
                    start_m,
                    spacing,
                    z,
                    m,
                    self.defects.clone(),
                    Extension::Periodic,
                ))
            }
            Excitation::Measured { file, profile } => {
                let span = profile.end_m() - profile.start_m();
                if spacing > span {
                    return Err(Invalid::option(
                        "spacing_m",
                        spacing,
                        format!("must be ≤ the measured profile's length {span} m"),
                    )
                    .into());
                }
                if span / spacing > synth::MAX_POINTS as f64 {
                    return Err(Invalid::option(
                        "spacing_m",
                        spacing,
                        format!("needs more than {} grid points", synth::MAX_POINTS),
                    )
                    .into());
                }
                let end = start_m + length_m;
                if end > profile.end_m() + 1e-9 * span.max(1.0) {
                    return Err(Invalid::new(
                        file.display().to_string(),
                        "rows",
                        format!("{}–{} m", profile.start_m(), profile.end_m()),
                        format!("the measured profile must reach the end of the run, {end} m"),
                    )
                    .into());
                }
                let (z, m) = profile.resample(spacing);
                Ok(Profile::new(
                    profile.start_m(),
                    spacing,
                    z,
                    m,
                    self.defects.clone(),
                    Extension::Hold,
                ))
            }
        }
    }
}

/// A grid spacing must resolve the shortest wavelength of the band with
/// `MIN_SAMPLES_PER_LAMBDA_MIN` points.
pub(crate) fn check_spacing_for_band(spacing_m: f64, lambda_min_m: f64) -> Result<()> {
    let coarsest = lambda_min_m / MIN_SAMPLES_PER_LAMBDA_MIN;
    if spacing_m > coarsest {
        return Err(Invalid::option(
            "spacing_m",
            spacing_m,
            format!(
                "too coarse for the band: must be ≤ λ_min/{MIN_SAMPLES_PER_LAMBDA_MIN} = {coarsest} m"
            ),
        )
        .into());
    }
    Ok(())
}
