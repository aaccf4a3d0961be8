//! `railride frf`.

use std::path::PathBuf;

use nalgebra::Complex;
use railride::linear::frf::{self, Peak};
use railride::model::VehicleModel;
use railride::{Invalid, Result};
use serde_json::json;

use super::{Out, emit, emit_json};

/// Options of `railride frf`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Vehicle file.
    pub vehicle: PathBuf,
    /// Variant name (default: the base vehicle).
    #[arg(long)]
    pub variant: Option<String>,
    /// Response position along the carbody, m.
    #[arg(long, allow_negative_numbers = true)]
    pub response_at: f64,
    /// Point-force position along the carbody, m (accelerance).
    #[arg(long, allow_negative_numbers = true, conflicts_with = "speed")]
    pub force_at: Option<f64>,
    /// Speed, km/h (acceleration per metre of track irregularity).
    #[arg(long, allow_negative_numbers = true)]
    pub speed: Option<f64>,
    /// Lowest frequency, Hz.
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.5)]
    pub fmin: f64,
    /// Highest frequency, Hz.
    #[arg(long, allow_negative_numbers = true, default_value_t = 80.0)]
    pub fmax: f64,
    /// Number of frequency points (log-spaced).
    #[arg(long, default_value_t = 2000, allow_negative_numbers = true, value_parser = super::whole_number::<usize>)]
    pub points: usize,
    /// Write `frequency_hz,magnitude,phase_deg` to this CSV file.
    #[arg(long)]
    pub csv: Option<PathBuf>,
}

/// Most frequency points accepted.
const MAX_POINTS: usize = 1_000_000;
/// The frequency range a response may be asked for, Hz: from far below the lowest suspension
/// mode to far above the highest mode cut-off accepted (10 kHz).
const FREQUENCY_RANGE_HZ: (f64, f64) = (1e-3, 1e5);

fn check_options(a: &Args) -> Result<()> {
    let (lo, hi) = FREQUENCY_RANGE_HZ;
    for (flag, f) in [("--fmin", a.fmin), ("--fmax", a.fmax)] {
        if !(lo..=hi).contains(&f) {
            return Err(Invalid::option(
                flag,
                f,
                format!("must be a frequency in [{lo}, {hi:e}] Hz"),
            )
            .into());
        }
    }
    if !(a.fmax.is_finite() && a.fmax > a.fmin) {
        return Err(Invalid::option(
            "--fmax",
            a.fmax,
            format!("must be finite and > --fmin = {}", a.fmin),
        )
        .into());
    }
    if !(2..=MAX_POINTS).contains(&a.points) {
        return Err(Invalid::option(
            "--points",
            a.points,
            format!("must be between 2 and {MAX_POINTS}"),
        )
        .into());
    }
    match (a.force_at, a.speed) {
        (None, None) => Err(Invalid::option(
            "--force-at/--speed",
            "none",
            "give --force-at X (accelerance) or --speed KMH (track input)",
        )
        .into()),
        (_, Some(v)) => railride::sim::run::check_speed(v),
        _ => Ok(()),
    }
}

/// Runs the command.
pub fn run(args: &Args, json: bool, out: Out<'_>) -> Result<()> {
    check_options(args)?;
    super::check_paths(&[("--csv", args.csv.as_deref())], &[&args.vehicle])?;
    let model = VehicleModel::load(&args.vehicle, args.variant.as_deref())?;
    let sys = model.system();
    let response = [model.acceleration_output(args.response_at, "--response-at")?];
    let force = match args.force_at {
        Some(x) => Some(model.point_force_input(x, "--force-at")?),
        None => None,
    };
    let speed_m_s = args.speed.map(|v| v / 3.6);
    if speed_m_s.is_some() && !model.has_track_input() {
        return Err(Invalid::option(
            "--speed",
            args.speed.unwrap_or(0.0),
            "this vehicle stands on ground springs: it has no track input (use --force-at)",
        )
        .into());
    }
    let h = |f: f64| -> Complex<f64> {
        match (&force, speed_m_s) {
            (Some(fv), _) => frf::force_response(sys, &response, fv, f)[0],
            (None, Some(v)) => frf::track_response(sys, &response, f, v)[0],
            (None, None) => Complex::new(f64::NAN, 0.0),
        }
    };
    let freqs = frf::log_grid(args.fmin, args.fmax, args.points);
    let values: Vec<Complex<f64>> = freqs.iter().map(|&f| h(f)).collect();
    let mags: Vec<f64> = values.iter().map(|v| v.norm()).collect();
    let phases: Vec<f64> = values.iter().map(|v| v.arg().to_degrees()).collect();
    if mags.iter().any(|m| !m.is_finite()) {
        return Err(railride::model::ModelError::Numerical(
            "frequency response is not finite (singular dynamic stiffness)".into(),
        )
        .into());
    }
    let peaks: Vec<Peak> = frf::peaks(&freqs, &mags, |f| h(f).norm());
    let (input, unit) = if force.is_some() {
        ("force", "m/(N s^2)")
    } else {
        ("track", "(m/s^2)/m")
    };
    if let Some(path) = &args.csv {
        let mut text = String::from("frequency_hz,magnitude,phase_deg\n");
        for i in 0..freqs.len() {
            text.push_str(&format!(
                "{:.9e},{:.9e},{:.6}\n",
                freqs[i], mags[i], phases[i]
            ));
        }
        railride::io::atomic::write_atomic(path, text.as_bytes())?;
    }
    if json {
        return emit_json(
            out,
            &json!({
                "vehicle": model.name(),
                "variant": model.variant(),
                "input": input,
                "force_at_m": args.force_at,
                "speed_kmh": args.speed,
                "response_at_m": args.response_at,
                "unit": unit,
                "peaks": peaks.iter().map(|p| json!({"frequency_hz": p.frequency_hz, "magnitude": p.magnitude})).collect::<Vec<_>>(),
                "carbody_first_bending_hz": model.carbody_first_bending_hz(),
                "frequency_hz": freqs,
                "magnitude": mags,
                "phase_deg": phases,
            }),
        );
    }
    let what = match (args.force_at, args.speed) {
        (Some(x), _) => format!("accelerance, force at x = {x} m"),
        (_, Some(v)) => format!("acceleration per metre of track irregularity at {v} km/h"),
        _ => String::new(),
    };
    let mut text = format!(
        "vehicle {} (variant {}): {what}, response at x = {} m, {}-{} Hz, {} points, unit {unit}\n",
        model.name(),
        model.variant(),
        args.response_at,
        args.fmin,
        args.fmax,
        args.points
    );
    text.push_str(&format!(
        "{:>4}  {:>12}  {:>14}\n",
        "peak", "frequency_Hz", "magnitude"
    ));
    for (i, p) in peaks.iter().enumerate() {
        text.push_str(&format!(
            "{:>4}  {:>12.4}  {:>14.6e}\n",
            i + 1,
            p.frequency_hz,
            p.magnitude
        ));
    }
    if let Some(path) = &args.csv {
        text.push_str(&format!("wrote {}\n", path.display()));
    }
    emit(out, &text)
}
