//! `railride spectrum`: comfort indices from the spectral response.

use std::path::PathBuf;

use railride::Result;
use railride::linear::spectrum::SpectralGrid;
use railride::model::VehicleModel;
use railride::sim::spectral::spectral_run_with;
use railride::track::TrackModel;

use super::{DEFAULT_TRACK, DEFAULT_VEHICLE, Out, output_option, resolve_data_file};

/// Options of `railride spectrum`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Vehicle file (default: vehicles/coach.toml).
    pub vehicle: Option<PathBuf>,
    /// Track file (default: tracks/ore-b176-low.toml).
    pub track: Option<PathBuf>,
    /// Speed, km/h.
    #[arg(long, allow_negative_numbers = true)]
    pub speed: f64,
    /// Variant name (default: the base vehicle).
    #[arg(long)]
    pub variant: Option<String>,
    #[command(flatten)]
    pub settings: super::settings::SetArgs,
    /// Write raw and weighted acceleration PSDs per position to this CSV file.
    #[arg(long)]
    pub psd_csv: Option<PathBuf>,
    /// Plot the raw and Wb-weighted acceleration PSD per position to this SVG file.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// The PSD plot's frequency axis.
    #[command(flatten)]
    pub axis: super::table::PlotAxisArgs,
    /// Non-linear elements (bump stops, damper curves) by statistical linearisation at the
    /// response rms, iterated to convergence (default: their linear part, stops open, curves at
    /// their slope at zero).
    #[arg(long)]
    pub linearise: bool,
}

/// Runs the command.
pub fn run(args: &Args, json: bool, out: Out<'_>) -> Result<()> {
    railride::sim::run::check_speed(args.speed)?;
    let vehicle_path = resolve_data_file(args.vehicle.as_deref(), DEFAULT_VEHICLE);
    let track_path = resolve_data_file(args.track.as_deref(), DEFAULT_TRACK);
    let track = TrackModel::load(&track_path)?;
    super::check_paths(
        &[
            ("--psd-csv", args.psd_csv.as_deref()),
            ("--plot", args.plot.as_deref()),
        ],
        &super::input_files(&vehicle_path, &track),
    )?;
    let psd_csv = output_option(
        args.psd_csv
            .as_deref()
            .map(railride::io::atomic::AtomicFile::create)
            .transpose(),
        "--psd-csv",
    )?;
    let axis = args.axis.axis(("--plot FILE", args.plot.is_some()))?;
    if let Some(p) = &args.plot {
        drop(output_option(
            railride::io::atomic::AtomicFile::create(p),
            "--plot",
        )?);
    }
    let vehicle = VehicleModel::load_set(
        &vehicle_path,
        args.variant.as_deref(),
        &args.settings.settings()?,
    )?;
    let result = spectral_run_with(
        &vehicle,
        &track,
        args.speed,
        &SpectralGrid::default(),
        args.linearise,
    )?;
    if let Some(file) = psd_csv {
        railride::io::psd_csv::write_psd_csv(file, &result.spectra)?;
    }
    if let Some(path) = &args.plot {
        super::table::psd_plot(
            path,
            &format!(
                "{} ({}) on {} at {} km/h: acceleration PSD (spectral method)",
                result.vehicle, result.variant, result.track, result.speed_kmh
            ),
            &result.spectra,
            &axis,
        )?;
    }
    super::table::report(
        &mut *out,
        json,
        &result,
        || {
            format!(
                "{} ({}) on {} at {} km/h: spectral method, {} points over {:.2}–{:.2} Hz (a_P95 taken as the rms){}\n",
                result.vehicle,
                result.variant,
                result.track,
                result.speed_kmh,
                result.frequency_points,
                result.frequency_range_hz.0,
                result.frequency_range_hz.1,
                linearisation_text(&result),
            )
        },
        result.carbody_first_bending_hz,
        &result.positions,
    )?;
    match (result.bar_force_rms_n, json) {
        (Some(f), false) => super::emit(
            out,
            &format!("\nbars: axial force rms {f:.4e} N each (transfer function)\n"),
        ),
        _ => Ok(()),
    }
}

/// The note on non-linear elements and the equivalents found, for the text output.
fn linearisation_text(result: &railride::sim::spectral::SpectralResult) -> String {
    let mut s = String::new();
    if let Some(note) = &result.nonlinear_note {
        s.push_str(&format!("\nnon-linear elements: {note}"));
    }
    if let Some(l) = &result.linearisation {
        for e in &l.elements {
            s.push_str(&format!(
                "\n  {:32} rms deflection {:.2} mm, rate {:.3} m/s: k_eq {:.0} N/m, c_eq {:.0} N·s/m, P {:.4}",
                e.name,
                e.deflection_rms_m * 1e3,
                e.rate_rms_m_s,
                e.stiffness_n_m,
                e.damping_n_s_m,
                e.probability
            ));
        }
    }
    s
}
