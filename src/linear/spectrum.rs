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
    /// Lowest frequency, Hz (default 0.4 Hz: the weightings' lower band limit, where the
    /// comfort integrals start).
    pub f_min_hz: f64,
    /// Highest frequency, Hz (default 100 Hz: the weightings' upper band limit).
    pub f_max_hz: f64,
    /// Largest spacing, Hz (default 0.04 Hz: the narrowest resonance of the shipped coach, the
    /// first bending mode at 8 Hz with 3.3 % damping, half-power width 0.53 Hz, gets 13 points;
    /// the carbody bounce, 0.25 Hz wide, 6; the grid-convergence test shows the indices settled
    /// to 0.3 %).
    pub max_df_hz: f64,
    /// Points per period `v/d_max` of the wheelsets' geometric filtering (default 12).
    pub points_per_geometric_period: f64,
}

impl Default for SpectralGrid {
    fn default() -> Self {
        SpectralGrid {
            f_min_hz: 0.4,
            f_max_hz: 100.0,
            max_df_hz: 0.04,
            points_per_geometric_period: 12.0,
        }
    }
}

impl SpectralGrid {
    /// The uniform grid over `[f_min, f_max] ∩ band_hz` (`band_hz`: where the track PSD is
    /// non-zero at this speed, `v/λ_max … v/λ_min`) for speed `v` (m/s) and wheelset spread
    /// `max_offset_m`: the spacing also resolves the geometric filtering of the wheelsets
    /// (period `v/d_max` in frequency) with `points_per_geometric_period` points a period.
    pub fn frequencies(
        &self,
        speed_m_s: f64,
        max_offset_m: f64,
        band_hz: (f64, f64),
    ) -> Result<Vec<f64>> {
        if !(self.f_min_hz > 0.0
            && self.f_max_hz > self.f_min_hz
            && self.max_df_hz > 0.0
            && self.points_per_geometric_period > 0.0)
        {
            return Err(Invalid::option(
                "spectral grid",
                format!(
                    "{}..{} Hz step {}",
                    self.f_min_hz, self.f_max_hz, self.max_df_hz
                ),
                "needs 0 < f_min < f_max and positive steps",
            )
            .into());
        }
        let lo = self.f_min_hz.max(band_hz.0);
        let hi = self.f_max_hz.min(band_hz.1);
        if hi <= lo || hi.is_nan() || lo.is_nan() {
            // The track has no content in the analysed band at this speed.
            return Ok(vec![self.f_min_hz, self.f_max_hz]);
        }
        let geometric = if max_offset_m > 0.0 {
            speed_m_s / max_offset_m / self.points_per_geometric_period
        } else {
            f64::INFINITY
        };
        let df = self.max_df_hz.min(geometric);
        let n = (((hi - lo) / df).ceil() as usize + 1).max(2);
        let step = (hi - lo) / (n - 1) as f64;
        Ok((0..n).map(|i| lo + i as f64 * step).collect())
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
    output_psd(
        vehicle,
        track,
        speed_m_s,
        frequency_hz,
        &vehicle.position_accelerations(),
    )
}

/// As [`acceleration_psd`] for the system `sys` in place of the vehicle's own (e.g. its
/// statistically linearised equivalent, [`crate::linear::linearise`]).
pub fn acceleration_psd_of(
    sys: &crate::model::system::LinearSystem,
    vehicle: &VehicleModel,
    track: &TrackModel,
    speed_m_s: f64,
    frequency_hz: &[f64],
) -> Result<Vec<Vec<f64>>> {
    output_psd_of(
        sys,
        track,
        speed_m_s,
        frequency_hz,
        &vehicle.position_accelerations(),
    )
}

/// One-sided PSDs of `outputs` (unit²/Hz) on the grid `frequency_hz`, for `track` at
/// `speed_m_s`: `|H(f)|²·G_track(f)` with `H` the output's exact frequency response.
pub fn output_psd(
    vehicle: &VehicleModel,
    track: &TrackModel,
    speed_m_s: f64,
    frequency_hz: &[f64],
    outputs: &[crate::model::system::OutputDef],
) -> Result<Vec<Vec<f64>>> {
    output_psd_of(vehicle.system(), track, speed_m_s, frequency_hz, outputs)
}

/// As [`output_psd`] for the system `sys`.
pub fn output_psd_of(
    sys: &crate::model::system::LinearSystem,
    track: &TrackModel,
    speed_m_s: f64,
    frequency_hz: &[f64],
    outputs: &[crate::model::system::OutputDef],
) -> Result<Vec<Vec<f64>>> {
    let np = outputs.len();
    let mut psd = vec![Vec::with_capacity(frequency_hz.len()); np];
    for &f in frequency_hz {
        let g = track_psd_time(track, f, speed_m_s)?;
        let h = track_response(sys, outputs, f, speed_m_s);
        for (p, hp) in psd.iter_mut().zip(&h) {
            p.push(hp.norm_sqr() * g);
        }
    }
    Ok(psd)
}

/// The track's one-sided PSD in time at `f` Hz and `speed_m_s`; an error naming the track file
/// for a measured profile (the spectral method needs a PSD).
pub fn track_psd_time(track: &TrackModel, f: f64, speed_m_s: f64) -> Result<f64> {
    track.psd_time(f, speed_m_s).ok_or_else(|| {
        Invalid::new(
            track.source_path().display().to_string(),
            "profile",
            "measured",
            "the spectral method needs a track given by a PSD",
        )
        .into()
    })
}
