//! `tracks/*.toml` as written (serde, unknown keys rejected). Validated into a
//! [`TrackModel`](super::TrackModel) by [`TrackModel::from_spec`](super::TrackModel::from_spec).
//!
//! ```toml
//! description = "ORE B176 / ERRI low level (good track)"
//! [psd]
//! type = "ore-b176"       # ore-b176 | fra | tbt3352 | tabulated
//! level = "low"           # or a_v_m_rad = 4.032e-7
//! [band]
//! lambda_min_m = 1.0      # defaults 1 m and 150 m
//! lambda_max_m = 150.0
//! [[defect]]
//! shape = "dip"           # dip | bump
//! position_m = 500.0      # centre of the defect
//! length_m = 10.0
//! depth_m = 0.004
//! ```
//! or, instead of `[psd]`, a measured profile: `[profile] file = "measured.csv"`.

use serde::Deserialize;

/// The names accepted for `psd.type`, in the order the documentation lists them.
pub const PSD_TYPES: [&str; 4] = ["ore-b176", "fra", "tbt3352", "tabulated"];

/// A whole track file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrackSpec {
    /// Free text shown in reports.
    #[serde(default)]
    pub description: Option<String>,
    /// The irregularity spectrum (exactly one of `psd` and `profile`).
    #[serde(default)]
    pub psd: Option<PsdSpec>,
    /// A measured profile (exactly one of `psd` and `profile`).
    #[serde(default)]
    pub profile: Option<MeasuredSpec>,
    /// The wavelength band of the synthesis (PSD tracks only); default 1–150 m.
    #[serde(default)]
    pub band: Option<BandSpec>,
    /// Isolated defects superposed on the profile.
    #[serde(default)]
    pub defect: Vec<DefectSpec>,
}

/// The PSD, by type.
#[derive(Debug, Clone, Deserialize)]
#[serde(tag = "type", rename_all = "kebab-case", deny_unknown_fields)]
pub enum PsdSpec {
    /// ORE B176 / ERRI vertical profile `A·Ωc²/((Ω²+Ωr²)(Ω²+Ωc²))`, m²/(rad/m), one-sided.
    #[serde(rename = "ore-b176")]
    OreB176 {
        /// `low` (good track) or `high` (poor track); exclusive with `a_v_m_rad`.
        #[serde(default)]
        level: Option<String>,
        /// Amplitude `A_v`, m·rad.
        #[serde(default)]
        a_v_m_rad: Option<f64>,
        /// `Ω_c`, rad/m (default 0.8246).
        #[serde(default)]
        omega_c_rad_per_m: Option<f64>,
        /// `Ω_r`, rad/m (default 0.0206).
        #[serde(default)]
        omega_r_rad_per_m: Option<f64>,
    },
    /// FRA (US) vertical profile `k·A·Ωc²/(Ω²(Ω²+Ωc²))`, k = 0.25, cm²/(rad/m) → m²/(rad/m).
    Fra {
        /// Class 1 (worst) … 6 (best); exclusive with `a_v_cm2_rad_per_m`.
        #[serde(default)]
        class: Option<i64>,
        /// Amplitude `A_v`, cm²·rad/m.
        #[serde(default)]
        a_v_cm2_rad_per_m: Option<f64>,
        /// `Ω_c`, rad/m (default 0.8245).
        #[serde(default)]
        omega_c_rad_per_m: Option<f64>,
    },
    /// TB/T 3352-2014 Chinese ballastless high-speed track, vertical (fixed coefficients).
    Tbt3352 {},
    /// A tabulated one-sided PSD, interpolated log–log. Give either
    /// `omega_rad_per_m` + `s_m2_per_rad_per_m`, or `n_cycle_per_m` + `s_m2_per_cycle_per_m`.
    Tabulated {
        /// Spatial angular frequencies, rad/m, strictly increasing.
        #[serde(default)]
        omega_rad_per_m: Option<Vec<f64>>,
        /// PSD values, m²/(rad/m), > 0.
        #[serde(default)]
        s_m2_per_rad_per_m: Option<Vec<f64>>,
        /// Spatial frequencies, cycle/m, strictly increasing.
        #[serde(default)]
        n_cycle_per_m: Option<Vec<f64>>,
        /// PSD values, m²/(cycle/m), > 0.
        #[serde(default)]
        s_m2_per_cycle_per_m: Option<Vec<f64>>,
    },
}

/// A measured profile: a CSV file of distance and elevation.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeasuredSpec {
    /// CSV file, relative to the track file: two columns, distance (m) and elevation; an optional
    /// header line; `#` comment lines; distance strictly increasing.
    pub file: String,
    /// Unit of the elevation column: `m` (default) or `mm`.
    #[serde(default)]
    pub elevation_unit: Option<String>,
}

/// The wavelength band.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BandSpec {
    /// Shortest wavelength, m (default 1).
    #[serde(default)]
    pub lambda_min_m: Option<f64>,
    /// Longest wavelength, m (default 150).
    #[serde(default)]
    pub lambda_max_m: Option<f64>,
}

/// An isolated defect: a raised-cosine dip or bump.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DefectSpec {
    /// `dip` (down) or `bump` (up).
    pub shape: String,
    /// Distance of the centre (deepest point) of the defect, m.
    pub position_m: f64,
    /// Length of the defect, m (> 0).
    pub length_m: f64,
    /// Depth (dip) or height (bump) at the centre, m (> 0).
    pub depth_m: f64,
}
