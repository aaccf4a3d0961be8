//! `railride frf`.

use std::path::PathBuf;

use railride::api::{FrfInput, FrfOptions, FrfResult, Vehicle, frf};
use railride::io::atomic::AtomicFile;
use railride::io::plot::{FrfSeries, plot_frf};
use railride::{Invalid, Result};

use super::{Out, emit, emit_json, output_option};

/// Options of `railride frf`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Vehicle file.
    pub vehicle: PathBuf,
    /// Variant name (default: the base vehicle).
    #[arg(long)]
    pub variant: Option<String>,
    #[command(flatten)]
    pub settings: super::settings::SetArgs,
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
    /// Plot the magnitude (log–log, peaks annotated) to this SVG file.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Overlay these variants in the plot (comma list, `base` = no variant).
    #[arg(long, conflicts_with = "variant")]
    pub variants: Option<String>,
}

/// Runs the command.
pub fn run(args: &Args, json: bool, out: Out<'_>) -> Result<()> {
    let input = match (args.force_at, args.speed) {
        (Some(x), _) => FrfInput::Force { at_m: x },
        (None, Some(v)) => FrfInput::Track { speed_kmh: v },
        (None, None) => {
            return Err(Invalid::option(
                "--force-at/--speed",
                "none",
                "give --force-at X (accelerance) or --speed KMH (track input)",
            )
            .into());
        }
    };
    let options = FrfOptions {
        response_at_m: args.response_at,
        input,
        fmin_hz: args.fmin,
        fmax_hz: args.fmax,
        points: args.points,
    };
    let (lo, hi) = railride::api::FREQUENCY_RANGE_HZ;
    for (flag, f) in [("--fmin", args.fmin), ("--fmax", args.fmax)] {
        if !(lo..=hi).contains(&f) {
            return Err(Invalid::option(
                flag,
                f,
                format!("must be a frequency in [{lo}, {hi:e}] Hz"),
            )
            .into());
        }
    }
    options.validate().map_err(to_flag)?;
    super::check_paths(
        &[
            ("--csv", args.csv.as_deref()),
            ("--plot", args.plot.as_deref()),
        ],
        &super::vehicle_files(&args.vehicle),
    )?;
    if args.variants.is_some() && args.plot.is_none() {
        return Err(Invalid::option(
            "--variants",
            args.variants.as_deref().unwrap_or(""),
            "needs --plot FILE.svg (the overlay is a plot)",
        )
        .into());
    }
    if let Some(p) = &args.plot {
        drop(output_option(AtomicFile::create(p), "--plot")?);
    }
    let vehicle = Vehicle::load_set(
        &args.vehicle,
        args.variant.as_deref(),
        &args.settings.settings()?,
    )?;
    let r = frf(&vehicle, &options).map_err(to_flag)?;
    if let Some(path) = &args.csv {
        let mut text = String::from("frequency_hz,magnitude,phase_deg\n");
        for i in 0..r.frequency_hz.len() {
            text.push_str(&format!(
                "{:.9e},{:.9e},{:.6}\n",
                r.frequency_hz[i], r.magnitude[i], r.phase_deg[i]
            ));
        }
        railride::io::atomic::write_atomic(path, text.as_bytes())?;
    }
    if let Some(path) = &args.plot {
        plot(path, args, &vehicle, &options, &r)?;
    }
    if json {
        return emit_json(out, &serde_json::to_value(&r).expect("FRF serialises"));
    }
    let unit = r.unit;
    let what = match input {
        FrfInput::Force { at_m } => format!("accelerance, force at x = {at_m} m"),
        FrfInput::Track { speed_kmh } => {
            format!("acceleration per metre of track irregularity at {speed_kmh} km/h")
        }
    };
    let mut text = format!(
        "vehicle {} (variant {}): {what}, response at x = {} m, {}-{} Hz, {} points, unit {unit}\n",
        r.vehicle, r.variant, args.response_at, args.fmin, args.fmax, args.points
    );
    if let Some(note) = &r.nonlinear_note {
        text.push_str(&format!("non-linear elements: {note}\n"));
    }
    text.push_str(&format!(
        "{:>4}  {:>12}  {:>14}\n",
        "peak", "frequency_Hz", "magnitude"
    ));
    for (i, p) in r.peaks.iter().enumerate() {
        text.push_str(&format!(
            "{:>4}  {:>12.4}  {:>14.6e}\n",
            i + 1,
            p.frequency_hz,
            p.magnitude
        ));
    }
    emit(out, &text)
}

/// Most peaks labelled per line of the plot.
const PLOT_PEAK_LABELS: usize = 6;

/// `--plot`: the magnitude of this variant, or of each of `--variants`, overlaid.
fn plot(
    path: &std::path::Path,
    args: &Args,
    vehicle: &Vehicle,
    options: &FrfOptions,
    r: &FrfResult,
) -> Result<()> {
    let series_of = |label: String, r: &FrfResult| FrfSeries {
        label,
        frequency_hz: r.frequency_hz.clone(),
        magnitude: r.magnitude.clone(),
        peaks: r
            .peaks
            .iter()
            .map(|p| (p.frequency_hz, p.magnitude))
            .collect(),
    };
    let series = match &args.variants {
        None => vec![series_of(r.variant.clone(), r)],
        Some(list) => list
            .split(',')
            .map(str::trim)
            .map(|v| {
                let other = vehicle.with_variant((v != "base").then_some(v))?;
                let label = match other.first_bending_hz() {
                    Some(f) => format!("{v} (bending {f:.2} Hz)"),
                    None => v.to_string(),
                };
                Ok(series_of(label, &frf(&other, options)?))
            })
            .collect::<Result<Vec<_>>>()?,
    };
    let (title, y_label) = match options.input {
        FrfInput::Force { at_m } => (
            format!(
                "{}: accelerance, force at x = {at_m} m, response at x = {} m",
                r.vehicle, r.response_at_m
            ),
            "accelerance |a/F| (m/(N·s²))",
        ),
        FrfInput::Track { speed_kmh } => (
            format!(
                "{}: acceleration per metre of track, x = {} m, {speed_kmh} km/h",
                r.vehicle, r.response_at_m
            ),
            "|a/η| ((m/s²)/m)",
        ),
    };
    plot_frf(path, &title, y_label, &series, PLOT_PEAK_LABELS)
}

/// The library names the option fields (`fmin_hz`, `speed_kmh`, …); the command line calls
/// them by their flags (the one table, [`super::FLAGS`]), model errors included.
fn to_flag(e: railride::Error) -> railride::Error {
    match e {
        railride::Error::Invalid(mut i) => {
            super::name_flag(&mut i);
            railride::Error::Invalid(i)
        }
        other => other,
    }
}
