//! Comfort indices per carbody position: EN 12299 `N_MV^Z`, continuous comfort `Cc(t)`,
//! ISO 2631-1 `a_w`, Sperling `Wz`.
//!
//! Two ways in:
//! - **time traces** ([`ComfortAccumulator`], [`evaluate`]): the vertical acceleration is
//!   filtered causally by the digital weightings (default matched discretisation, within
//!   0.25 % of the analog |W| up to 80 Hz at 1 kHz; EN 12299 Wb, ISO 2631-1 Wk,
//!   Sperling B_S); `rms`, weighted rms, consecutive 5-s block rms of the Wb signal, their 95th
//!   percentile (linear interpolation, numpy's default) and Welch PSDs (raw; Wb-weighted when
//!   asked for) are accumulated;
//! - **spectra** ([`from_psd`]): the weighted mean squares are `∫ |W(f)|² G(f) df` with the exact
//!   analog `|W|` over [`SPECTRAL_BAND_HZ`], and `a_ZP95^Wb` is taken as the Wb-weighted rms
//!   (flagged by `p95_from_rms`).
//!
//! Formulas: `N_MV^Z = 6·a_ZP95^Wb`; `a_w = rms(Wk·a)`; `Wz = (√2·100·rms(B_S·a))^0.3`. See
//! `docs/comfort.md` for the editions of the standards and every choice made here.

mod accumulator;
mod group;
mod horizontal;
pub mod record;
mod scales;
mod spectral;
mod stats;
mod windows;

pub use accumulator::{ComfortAccumulator, evaluate};
pub use group::ComfortGroup;
pub use horizontal::{HorizontalAccumulator, HorizontalComfort, MeanComfort};
pub use scales::{
    EN12299_BANDS, en12299_scale, iso2631_scale, sperling_comfort_scale, sperling_quality_scale,
};
pub use spectral::{from_psd, from_psd_in_band};
pub use stats::{
    block_rms, integrate_band, quantile_linear, sperling_f_vertical, sperling_wz_lines,
    sperling_wz_rms, weight_psd, weighted_mean_square,
};

use crate::signal::Psd;

/// Length of one EN 12299 rms block and of the `Cc(t)` moving window, s.
pub const BLOCK_S: f64 = 5.0;

/// Quantile of the block rms values used for `a_ZP95` (0.95).
pub const P95: f64 = 0.95;

/// Frequency band of every spectral integral (the spectral method and the line form of `Wz`),
/// Hz: the band limits of the EN 12299 / ISO 2631 weightings, `f1 = 0.4` to `f2 = 100`.
pub const SPECTRAL_BAND_HZ: (f64, f64) = (0.4, 100.0);

/// Samples in one 5-s block at `fs_hz`: `round(5·fs)`.
pub fn block_len(fs_hz: f64) -> usize {
    (BLOCK_S * fs_hz).round() as usize
}

/// Welch segment length used for the comfort PSDs of time traces: one 5-s block
/// (`round(5·fs)` samples, resolution 0.2 Hz), overlap half a segment.
pub fn comfort_welch_segment(fs_hz: f64) -> (usize, usize) {
    let n = block_len(fs_hz);
    (n, n / 2)
}

/// Comfort indices at one position.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PositionComfort {
    /// `time` (from a trace) or `spectral` (from a PSD).
    pub method: &'static str,
    /// Unweighted rms acceleration, m/s².
    pub rms_m_s2: f64,
    /// EN 12299 Wb-weighted rms acceleration over the whole record, m/s².
    pub rms_wb_m_s2: f64,
    /// EN 12299 mean comfort, vertical only: `N_MV^Z = 6·a_ZP95^Wb` (dimensionless).
    pub n_mvz: f64,
    /// Words of the EN 12299 scale for `n_mvz`.
    pub n_mvz_scale: &'static str,
    /// 95th percentile of the consecutive 5-s Wb-weighted rms values, m/s² (spectral method:
    /// the Wb-weighted rms, see `p95_from_rms`).
    pub a_zp95_wb_m_s2: f64,
    /// True when `a_zp95_wb_m_s2` is the rms standing in for the 95th percentile (spectral
    /// method; under-states `N_MV^Z` by roughly 10 % for Gaussian response).
    pub p95_from_rms: bool,
    /// ISO 2631-1 overall Wk-weighted rms, m/s².
    pub a_w_iso: f64,
    /// Words of the ISO 2631-1 Annex C reaction scale for `a_w_iso`.
    pub a_w_iso_scale: &'static str,
    /// Sperling ride-comfort index, rms form on the B_S-weighted signal (dimensionless).
    pub wz: f64,
    /// Words of the Sperling ride-comfort scale for `wz`.
    pub wz_scale: &'static str,
    /// Sperling index, spectral-line form, for comparison (resolution dependent).
    pub wz_lines: Option<f64>,
    /// Sperling B_S-weighted rms, m/s².
    pub rms_bs_m_s2: f64,
    /// Record length, s (time method).
    pub duration_s: Option<f64>,
    /// Number of complete 5-s blocks (time method; 0 for spectral).
    pub n_blocks: usize,
    /// Largest continuous comfort `Cc(t)` (5-s moving Wb rms), m/s² (time method).
    pub cc_max_m_s2: Option<f64>,
    /// The consecutive 5-s Wb-weighted rms values, m/s² (time method; not serialised).
    #[serde(skip_serializing)]
    pub block_rms_wb_m_s2: Vec<f64>,
    /// Acceleration PSD, (m/s²)²/Hz: Welch of the trace, or the input PSD (not serialised).
    #[serde(skip_serializing)]
    pub psd: Option<Psd>,
    /// Wb-weighted acceleration PSD, (m/s²)²/Hz: Welch of the Wb-filtered trace, or `|Wb|²·G`
    /// (not serialised).
    #[serde(skip_serializing)]
    pub psd_wb: Option<Psd>,
}
