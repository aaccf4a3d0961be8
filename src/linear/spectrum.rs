//! Spectral (frequency-domain) response to a stationary random track.
//!
//! For a track of one-sided time PSD `G_η(f)` at speed `v`, the one-sided acceleration PSD at
//! an output is `G_a(f) = |Σ_j H_j(f)·e^{−iωτ_j}|²·G_η(f)`, `τ_j = d_j/v` (all wheelsets on one
//! profile, coherent, not the sum of the four response PSDs). `H` uses the exact complex
//! stiffness `K + i·K_h`. This gives the expected rms and comfort without randomness and is the
//! value the time-domain result converges to.

use crate::error::{Invalid, Result};
use crate::linear::frf::track_response;
use crate::model::VehicleModel;
use crate::track::TrackModel;

/// The frequency grid of the spectral method.
#[derive(Debug, Clone, PartialEq)]
pub struct SpectralGrid {
    /// Lowest frequency, Hz (default 0.05 Hz: below the 0.4 Hz band limit of every weighting).
    pub f_min_hz: f64,
    /// Highest frequency, Hz (default 100 Hz: the weightings' upper band limit).
    pub f_max_hz: f64,
    /// Largest spacing, Hz (default 0.02 Hz: a 2 %-damped 8 Hz resonance, half-power width
    /// 0.32 Hz, gets 16 points).
    pub max_df_hz: f64,
}

impl Default for SpectralGrid {
    fn default() -> Self {
        SpectralGrid {
            f_min_hz: 0.05,
            f_max_hz: 100.0,
            max_df_hz: 0.02,
        }
    }
}

impl SpectralGrid {
    /// The uniform grid for speed `v` (m/s) and wheelset spread `max_offset_m`: the spacing
    /// also resolves the geometric filtering of the wheelsets (period `v/d_max` in frequency)
    /// with at least 16 points a period.
    pub fn frequencies(&self, speed_m_s: f64, max_offset_m: f64) -> Result<Vec<f64>> {
        if !(self.f_min_hz > 0.0 && self.f_max_hz > self.f_min_hz && self.max_df_hz > 0.0) {
            return Err(Invalid::option(
                "spectral grid",
                format!(
                    "{}..{} Hz step {}",
                    self.f_min_hz, self.f_max_hz, self.max_df_hz
                ),
                "needs 0 < f_min < f_max and a positive step",
            )
            .into());
        }
        let geometric = if max_offset_m > 0.0 {
            speed_m_s / max_offset_m / 16.0
        } else {
            f64::INFINITY
        };
        let df = self.max_df_hz.min(geometric);
        let n = ((self.f_max_hz - self.f_min_hz) / df).ceil() as usize + 1;
        let step = (self.f_max_hz - self.f_min_hz) / (n - 1) as f64;
        Ok((0..n).map(|i| self.f_min_hz + i as f64 * step).collect())
    }
}

/// One-sided vertical acceleration PSDs, (m/s²)²/Hz, at each comfort position of `vehicle`
/// (in `positions()` order) on the grid `frequency_hz`, for `track` at `speed_m_s`.
pub fn acceleration_psd(
    vehicle: &VehicleModel,
    track: &TrackModel,
    speed_m_s: f64,
    frequency_hz: &[f64],
) -> Result<Vec<Vec<f64>>> {
    let np = vehicle.positions().len();
    // The first outputs are the comfort-position accelerations, in position order.
    let outputs: Vec<_> = vehicle.outputs().into_iter().take(np).collect();
    let sys = vehicle.system();
    let mut psd = vec![Vec::with_capacity(frequency_hz.len()); np];
    for &f in frequency_hz {
        let g = track.psd_time(f, speed_m_s).ok_or_else(|| {
            Invalid::new(
                track.source_path().display().to_string(),
                "profile",
                "measured",
                "the spectral method needs a track given by a PSD",
            )
        })?;
        let h = track_response(sys, &outputs, f, speed_m_s);
        for (p, hp) in psd.iter_mut().zip(&h) {
            p.push(hp.norm_sqr() * g);
        }
    }
    Ok(psd)
}
