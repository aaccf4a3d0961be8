//! Frequency responses of a vehicle: accelerance for a point force, or acceleration per metre
//! of track irregularity (the numbers of `railride frf`).

use nalgebra::Complex;
use serde::Serialize;

use super::Vehicle;
use crate::error::{Invalid, Result};
use crate::linear::frf as lin;

/// The input of a frequency response.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FrfInput {
    /// A unit vertical point force at `x` (m) on the carbody: accelerance, m/(N·s²).
    Force {
        /// Position of the force, m from the front end.
        at_m: f64,
    },
    /// The track at `speed_kmh`: carbody acceleration per metre of irregularity, (m/s²)/m.
    Track {
        /// Speed, km/h.
        speed_kmh: f64,
    },
}

/// Most frequency points accepted.
pub const MAX_POINTS: usize = 1_000_000;
/// The frequency range a response may be asked for, Hz: from far below the lowest suspension
/// mode to far above the highest mode cut-off accepted (10 kHz).
pub const FREQUENCY_RANGE_HZ: (f64, f64) = (1e-3, 1e5);

/// What to compute (fields named after `railride frf`'s options in errors).
#[derive(Debug, Clone, PartialEq)]
pub struct FrfOptions {
    /// Response position along the carbody, m.
    pub response_at_m: f64,
    /// The input.
    pub input: FrfInput,
    /// Lowest frequency, Hz (default 0.5).
    pub fmin_hz: f64,
    /// Highest frequency, Hz (default 80).
    pub fmax_hz: f64,
    /// Number of log-spaced points (default 2000).
    pub points: usize,
}

impl FrfOptions {
    /// Options with the CLI's defaults for the frequency grid.
    pub fn new(response_at_m: f64, input: FrfInput) -> FrfOptions {
        FrfOptions {
            response_at_m,
            input,
            fmin_hz: 0.5,
            fmax_hz: 80.0,
            points: 2000,
        }
    }

    /// Checks the options that do not depend on the vehicle.
    pub fn validate(&self) -> Result<()> {
        let (lo, hi) = FREQUENCY_RANGE_HZ;
        for (flag, f) in [("fmin_hz", self.fmin_hz), ("fmax_hz", self.fmax_hz)] {
            if !(lo..=hi).contains(&f) {
                return Err(Invalid::option(
                    flag,
                    f,
                    format!("must be a frequency in [{lo}, {hi:e}] Hz"),
                )
                .into());
            }
        }
        if !(self.fmax_hz.is_finite() && self.fmax_hz > self.fmin_hz) {
            return Err(Invalid::option(
                "fmax_hz",
                self.fmax_hz,
                format!(
                    "must be finite and greater than the lowest frequency, {} Hz",
                    self.fmin_hz
                ),
            )
            .into());
        }
        if !(2..=MAX_POINTS).contains(&self.points) {
            return Err(Invalid::option(
                "points",
                self.points,
                format!("must be between 2 and {MAX_POINTS}"),
            )
            .into());
        }
        if let FrfInput::Track { speed_kmh } = self.input {
            crate::sim::run::check_speed(speed_kmh)?;
        }
        Ok(())
    }
}

/// A resonance peak of the magnitude.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FrfPeak {
    /// Peak frequency (refined between grid points), Hz.
    pub frequency_hz: f64,
    /// Magnitude at the peak (unit of the response).
    pub magnitude: f64,
}

/// A frequency response (the JSON of `railride frf`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrfResult {
    /// Vehicle name.
    pub vehicle: String,
    /// Variant name.
    pub variant: String,
    /// `force` or `track`.
    pub input: &'static str,
    /// Force position, m (force input).
    pub force_at_m: Option<f64>,
    /// Speed, km/h (track input).
    pub speed_kmh: Option<f64>,
    /// Response position, m.
    pub response_at_m: f64,
    /// `m/(N s^2)` or `(m/s^2)/m`.
    pub unit: &'static str,
    /// Resonance peaks in increasing frequency.
    pub peaks: Vec<FrfPeak>,
    /// First symmetric bending frequency of the carbody, Hz.
    pub carbody_first_bending_hz: Option<f64>,
    /// Frequencies, Hz (log-spaced).
    pub frequency_hz: Vec<f64>,
    /// Magnitudes.
    pub magnitude: Vec<f64>,
    /// Phases, degrees.
    pub phase_deg: Vec<f64>,
    /// For a vehicle with non-linear elements: the FRF is its linear part's (stops open, damper
    /// curves at their slope at zero velocity).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub nonlinear_note: Option<String>,
}

/// The frequency response of `vehicle` for `options`.
pub fn frf(vehicle: &Vehicle, options: &FrfOptions) -> Result<FrfResult> {
    options.validate()?;
    let model = vehicle.model();
    let sys = model.system();
    let response = [model.acceleration_output(options.response_at_m, "response_at_m")?];
    let (force, speed_m_s) = match options.input {
        FrfInput::Force { at_m } => (Some(model.point_force_input(at_m, "force_at_m")?), None),
        FrfInput::Track { speed_kmh } => {
            if !model.has_track_input() {
                return Err(Invalid::option(
                    "speed_kmh",
                    speed_kmh,
                    "this vehicle stands on ground springs: it has no track input (use --force-at)",
                )
                .into());
            }
            (None, Some(speed_kmh / 3.6))
        }
    };
    let h = |f: f64| -> Complex<f64> {
        match (&force, speed_m_s) {
            (Some(fv), _) => lin::force_response(sys, &response, fv, f)[0],
            (None, Some(v)) => lin::track_response(sys, &response, f, v)[0],
            (None, None) => Complex::new(f64::NAN, 0.0),
        }
    };
    let freqs = lin::log_grid(options.fmin_hz, options.fmax_hz, options.points);
    let values: Vec<Complex<f64>> = freqs.iter().map(|&f| h(f)).collect();
    let mags: Vec<f64> = values.iter().map(|v| v.norm()).collect();
    let phases: Vec<f64> = values.iter().map(|v| v.arg().to_degrees()).collect();
    if mags.iter().any(|m| !m.is_finite()) {
        return Err(crate::Error::Numerical {
            what: "frequency response is not finite (singular dynamic stiffness)".into(),
        });
    }
    let peaks = lin::peaks(&freqs, &mags, |f| h(f).norm())
        .into_iter()
        .map(|p| FrfPeak {
            frequency_hz: p.frequency_hz,
            magnitude: p.magnitude,
        })
        .collect();
    let (input, unit, force_at_m, speed_kmh) = match options.input {
        FrfInput::Force { at_m } => ("force", "m/(N s^2)", Some(at_m), None),
        FrfInput::Track { speed_kmh } => ("track", "(m/s^2)/m", None, Some(speed_kmh)),
    };
    Ok(FrfResult {
        vehicle: model.name().to_string(),
        variant: model.variant().to_string(),
        input,
        force_at_m,
        speed_kmh,
        response_at_m: options.response_at_m,
        unit,
        peaks,
        carbody_first_bending_hz: model.carbody_first_bending_hz(),
        frequency_hz: freqs,
        magnitude: mags,
        phase_deg: phases,
        nonlinear_note: crate::sim::spectral::linear_part_note(model),
    })
}
