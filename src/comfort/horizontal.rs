//! Horizontal axes (x longitudinal, y lateral) and the EN 12299 mean comfort standard method.
//!
//! EN 12299:2009 weights floor accelerations in x and y by Wd (`docs/comfort.md` §1.1) and
//! combines the 95th percentiles of the consecutive 5-s rms values of the three axes:
//!
//! `N_MV = 6·sqrt((a_XP95^Wd)² + (a_YP95^Wd)² + (a_ZP95^Wb)²)`
//!
//! The vertical term comes from [`ComfortAccumulator`](super::ComfortAccumulator) (Wb); this
//! module accumulates the horizontal ones by the same rules: causal digital Wd (matched
//! discretisation), consecutive non-overlapping 5-s blocks, the 95th percentile by linear
//! interpolation (numpy's default), `Cc(t)` as the 5-s moving rms.

use serde::Serialize;

use crate::comfort::stats::quantile_linear;
use crate::comfort::windows::FiveSecondWindows;
use crate::comfort::{P95, block_len, en12299_scale};
use crate::error::Invalid;
use crate::signal::{SosFilter, Weighting};

/// Streaming Wd statistics of one horizontal acceleration (m/s²). Memory: the block rms list
/// (8 bytes per 5 s) and a 5-s ring of squared weighted samples.
#[derive(Debug, Clone)]
pub struct HorizontalAccumulator {
    fs_hz: f64,
    source: String,
    wd: SosFilter,
    n: u64,
    sum_sq: f64,
    sum_sq_wd: f64,
    /// 5-s blocks and the `Cc(t)` window of the Wd-weighted signal.
    windows: FiveSecondWindows,
    first_nonfinite: Option<(u64, f64)>,
}

/// Comfort statistics of one horizontal axis.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HorizontalComfort {
    /// Unweighted rms acceleration, m/s².
    pub rms_m_s2: f64,
    /// EN 12299 Wd-weighted rms acceleration over the whole record, m/s².
    pub rms_wd_m_s2: f64,
    /// 95th percentile of the consecutive 5-s Wd-weighted rms values, m/s².
    pub a_p95_wd_m_s2: f64,
    /// Number of complete 5-s blocks.
    pub n_blocks: usize,
    /// Largest continuous comfort `Cc(t)` (5-s moving Wd rms), m/s².
    pub cc_max_m_s2: f64,
    /// Record length, s.
    pub duration_s: f64,
}

/// EN 12299 mean comfort, standard method, and its three terms.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MeanComfort {
    /// `N_MV = 6·sqrt(a_XP95² + a_YP95² + a_ZP95²)` (dimensionless).
    pub n_mv: f64,
    /// Words of the EN 12299 scale for `n_mv`.
    pub n_mv_scale: &'static str,
    /// `a_XP95^Wd`, m/s².
    pub a_xp95_wd_m_s2: f64,
    /// `a_YP95^Wd`, m/s².
    pub a_yp95_wd_m_s2: f64,
    /// `a_ZP95^Wb`, m/s².
    pub a_zp95_wb_m_s2: f64,
}

impl MeanComfort {
    /// `N_MV` from the three 95th percentiles (m/s²).
    pub fn from_p95(a_xp95_wd: f64, a_yp95_wd: f64, a_zp95_wb: f64) -> MeanComfort {
        let n_mv = 6.0 * (a_xp95_wd.powi(2) + a_yp95_wd.powi(2) + a_zp95_wb.powi(2)).sqrt();
        MeanComfort {
            n_mv,
            n_mv_scale: en12299_scale(n_mv),
            a_xp95_wd_m_s2: a_xp95_wd,
            a_yp95_wd_m_s2: a_yp95_wd,
            a_zp95_wb_m_s2: a_zp95_wb,
        }
    }
}

impl HorizontalAccumulator {
    /// A new Wd evaluation at `fs_hz` (Hz). Errors when the rate is not above what Wd needs
    /// (its 100 Hz band limit: `fs > 200 Hz`).
    pub fn new(fs_hz: f64) -> crate::Result<Self> {
        if !(fs_hz.is_finite() && fs_hz > 0.0) {
            return Err(crate::Error::from(Invalid::new(
                "comfort",
                "fs_hz",
                fs_hz,
                "sample rate must be finite and > 0",
            )));
        }
        let wd = Weighting::EnWd.digital(fs_hz)?;
        let n_block = block_len(fs_hz);
        Ok(HorizontalAccumulator {
            fs_hz,
            source: "comfort".into(),
            wd,
            n: 0,
            sum_sq: 0.0,
            sum_sq_wd: 0.0,
            windows: FiveSecondWindows::new(n_block),
            first_nonfinite: None,
        })
    }

    /// Name the axis (or file) in error messages.
    pub fn with_source(mut self, source: impl Into<String>) -> Self {
        self.source = source.into();
        self
    }

    /// Add one sample (m/s²); returns the Wd-weighted sample (NaN for a non-finite input,
    /// which makes [`finish`](Self::finish) fail).
    pub fn push(&mut self, a_m_s2: f64) -> f64 {
        if !a_m_s2.is_finite() {
            if self.first_nonfinite.is_none() {
                self.first_nonfinite = Some((self.n, a_m_s2));
            }
            return f64::NAN;
        }
        let w = self.wd.process(a_m_s2);
        self.n += 1;
        self.sum_sq += a_m_s2 * a_m_s2;
        let w2 = w * w;
        self.sum_sq_wd += w2;
        self.windows.push(w2);
        w
    }

    /// Current `Cc(t)` (5-s moving Wd rms), m/s²; `None` before 5 s of samples.
    pub fn continuous_comfort(&self) -> Option<f64> {
        self.windows.continuous()
    }

    /// The statistics so far. Errors on a non-finite sample or a record shorter than 5 s.
    pub fn finish(&self) -> crate::Result<HorizontalComfort> {
        let invalid = |field: String, value: String, rule: String| -> crate::Error {
            crate::Error::from(Invalid::new(&self.source, field, value, rule))
        };
        if let Some((i, v)) = self.first_nonfinite {
            return Err(invalid(
                format!("a_m_s2[{i}]"),
                v.to_string(),
                "acceleration samples must be finite".into(),
            ));
        }
        let Some(p95) = quantile_linear(self.windows.blocks(), P95) else {
            return Err(invalid(
                "a_m_s2".into(),
                format!("{} samples ({:.3} s)", self.n, self.n as f64 / self.fs_hz),
                format!(
                    "record must hold at least one 5-s comfort block ({} samples at {} Hz)",
                    self.windows.len(),
                    self.fs_hz
                ),
            ));
        };
        let n = self.n as f64;
        let (rms, rms_wd) = ((self.sum_sq / n).sqrt(), (self.sum_sq_wd / n).sqrt());
        for (name, v) in [
            ("rms_m_s2", rms),
            ("rms_wd_m_s2", rms_wd),
            ("a_p95_wd_m_s2", p95),
        ] {
            if !v.is_finite() {
                return Err(invalid(
                    name.into(),
                    v.to_string(),
                    "the comfort index is not finite: the accelerations are too large for their sums of squares (|a| must stay far below 1e150 m/s²)".into(),
                ));
            }
        }
        Ok(HorizontalComfort {
            rms_m_s2: rms,
            rms_wd_m_s2: rms_wd,
            a_p95_wd_m_s2: p95,
            n_blocks: self.windows.blocks().len(),
            cc_max_m_s2: self.windows.cc_max(),
            duration_s: n / self.fs_hz,
        })
    }
}
