//! The spectral method at the run level: comfort indices from the acceleration PSD of the
//! frequency response (no randomness), in the same shape as a time-domain run.

use serde::Serialize;

use crate::comfort;
use crate::error::Result;
use crate::linear::linearise::{Linearisation, linearise};
use crate::linear::spectrum::{SpectralGrid, output_psd_of};
use crate::model::VehicleModel;
use crate::sim::run::{PositionResult, check_speed};
use crate::sim::trace::PositionSpectrum;
use crate::track::TrackModel;

/// The result of `railride spectrum` (and of a spectral sweep run).
#[derive(Debug, Clone, Serialize)]
pub struct SpectralResult {
    /// Vehicle name.
    pub vehicle: String,
    /// Variant name.
    pub variant: String,
    /// Track name.
    pub track: String,
    /// Speed, km/h.
    pub speed_kmh: f64,
    /// Always `spectral`.
    pub method: &'static str,
    /// Frequency range of the grid, Hz: the weighting band (0.4–100 Hz) where the track has
    /// content at this speed (`v/λ_max … v/λ_min`).
    pub frequency_range_hz: (f64, f64),
    /// Number of frequency points.
    pub frequency_points: usize,
    /// First symmetric bending frequency of the carbody in the coupled vehicle, Hz.
    pub carbody_first_bending_hz: Option<f64>,
    /// For a vehicle with non-linear elements: what the frequency domain used (the linear part,
    /// or the statistical linearisation).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub nonlinear_note: Option<String>,
    /// The statistical linearisation (`--linearise`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub linearisation: Option<Linearisation>,
    /// Results per comfort position (`a_P95` taken as the rms: flagged in each).
    pub positions: Vec<PositionResult>,
    /// rms axial force of each bar, N, from its transfer function: `√∫ |H_F(f)|²·G(f) df` over
    /// the grid (trapezoidal rule; vehicles with elastic bars).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bar_force_rms_n: Option<f64>,
    /// The PSDs per position (not in the JSON; `--psd-csv` writes them).
    #[serde(skip)]
    pub spectra: Vec<PositionSpectrum>,
}

/// Runs the spectral method for `vehicle` on `track` at `speed_kmh`.
pub fn spectral_run(
    vehicle: &VehicleModel,
    track: &TrackModel,
    speed_kmh: f64,
    grid: &SpectralGrid,
) -> Result<SpectralResult> {
    spectral_run_with(vehicle, track, speed_kmh, grid, false)
}

/// The note the frequency domain gives for a vehicle with non-linear elements, using its linear
/// part; `None` for a linear vehicle.
pub fn linear_part_note(vehicle: &VehicleModel) -> Option<String> {
    (!vehicle.nonlinear().is_empty()).then(|| {
        format!(
            "linear part of {} non-linear elements: bump stops open, damper curves at their slope at zero velocity",
            vehicle.nonlinear().len()
        )
    })
}

/// As [`spectral_run`]; with `linearised`, the non-linear elements by statistical linearisation
/// at the response rms ([`crate::linear::linearise`]) instead of their linear part.
pub fn spectral_run_with(
    vehicle: &VehicleModel,
    track: &TrackModel,
    speed_kmh: f64,
    grid: &SpectralGrid,
    linearised: bool,
) -> Result<SpectralResult> {
    check_speed(speed_kmh)?;
    crate::sim::run::check_track_input(vehicle)?;
    let v = speed_kmh / 3.6;
    let max_offset = vehicle
        .system()
        .wheelset_offsets_m
        .iter()
        .copied()
        .fold(0.0, f64::max);
    let (lambda_min, lambda_max) = track.band_m();
    let freq = grid.frequencies(v, max_offset, (v / lambda_max, v / lambda_min))?;
    let (sys, linearisation) = if linearised && !vehicle.nonlinear().is_empty() {
        let (sys, l) = linearise(vehicle, track, v, &freq)?;
        (std::borrow::Cow::Owned(sys), Some(l))
    } else {
        (std::borrow::Cow::Borrowed(vehicle.system()), None)
    };
    let nonlinear_note = match &linearisation {
        Some(l) => Some(format!(
            "statistical linearisation of {} non-linear elements at the response rms ({} iterations, {}converged to {:e})",
            l.elements.len(),
            l.iterations,
            if l.converged { "" } else { "NOT " },
            l.tolerance
        )),
        None => linear_part_note(vehicle),
    };
    let force: Vec<_> = vehicle
        .outputs()
        .into_iter()
        .filter(|o| o.quantity == crate::model::system::Quantity::BarForce)
        .collect();
    // One frequency response for the accelerations and the bar force.
    let mut outputs = vehicle.position_accelerations();
    let np = outputs.len();
    outputs.extend(force.iter().take(1).cloned());
    let mut psd = output_psd_of(&sys, track, v, &freq, &outputs)?;
    let bar_psd = psd.split_off(np);
    let bar_force_rms_n = if bar_psd.is_empty() {
        None
    } else {
        let g = &bar_psd[0];
        let var: f64 = (1..freq.len())
            .map(|i| 0.5 * (g[i] + g[i - 1]) * (freq[i] - freq[i - 1]))
            .sum();
        Some(var.sqrt())
    };
    let mut positions = Vec::new();
    let mut spectra = Vec::new();
    for (p, g) in vehicle.positions().iter().zip(psd) {
        let c = comfort::from_psd(&freq, &g)?;
        let psd_wb = c
            .psd_wb
            .as_ref()
            .map(|w| w.density.clone())
            .unwrap_or_default();
        spectra.push(PositionSpectrum {
            position: p.name.clone(),
            frequency_hz: freq.clone(),
            psd: g,
            psd_wb,
        });
        positions.push(PositionResult {
            name: p.name.clone(),
            x_m: p.x_m,
            comfort: c,
        });
    }
    Ok(SpectralResult {
        vehicle: vehicle.name().to_string(),
        variant: vehicle.variant().to_string(),
        track: track.name().to_string(),
        speed_kmh,
        method: if linearisation.is_some() {
            "spectral-linearised"
        } else {
            "spectral"
        },
        nonlinear_note,
        linearisation,
        frequency_range_hz: (freq[0], freq[freq.len() - 1]),
        frequency_points: freq.len(),
        carbody_first_bending_hz: vehicle.carbody_first_bending_hz(),
        positions,
        bar_force_rms_n,
        spectra,
    })
}
