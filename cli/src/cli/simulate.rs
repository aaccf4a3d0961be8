//! `railride simulate`: one time-domain run.

use std::path::PathBuf;

use railride::integrate::IntegratorKind;
use railride::io::csv::CsvSink;
use railride::io::mcap::{McapOptions, McapSink};
use railride::model::VehicleModel;
use railride::sim::run::{RunOptions, Simulator};
use railride::sim::trace::TraceSink;
use railride::track::TrackModel;
use railride::{Invalid, Result};

use super::channels::{Selected, Selection};
use super::{DEFAULT_TRACK, DEFAULT_VEHICLE, Out, output_option, resolve_data_file};

/// Options of `railride simulate`.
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
    /// Recorded duration, s (default 300, the EN 12299 5-minute zone).
    #[arg(long, allow_negative_numbers = true, conflicts_with = "length")]
    pub duration: Option<f64>,
    /// Recorded track length, m (instead of --duration).
    #[arg(long, allow_negative_numbers = true)]
    pub length: Option<f64>,
    /// Seed of the track synthesis.
    #[arg(long, default_value_t = 1, allow_negative_numbers = true, value_parser = super::whole_number::<u64>)]
    pub seed: u64,
    /// Sample rate, Hz.
    #[arg(long, allow_negative_numbers = true, default_value_t = 1000.0)]
    pub sample_rate: f64,
    /// Integrator: exact (state-space, first-order hold) or newmark (HHT-α).
    #[arg(long, default_value = "exact")]
    pub integrator: String,
    /// HHT-α parameter of the newmark integrator, in [0, 1/3] (0: average acceleration).
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.0)]
    pub hht_alpha: f64,
    /// Settling time simulated and discarded before the record, s (default: automatic).
    #[arg(long, allow_negative_numbers = true)]
    pub settle: Option<f64>,
    /// Write the trace to this CSV file: every channel at the sample rate unless --channels
    /// selects, about 0.8 MB per simulated second at 1 kHz for the coach (250 MB for 300 s).
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Channels of the trace written to --csv and --mcap: a comma list of CSV column names or
    /// MCAP topics, `*` matching any characters (e.g. `/carbody/acceleration,bogie-front_*`).
    #[arg(long)]
    pub channels: Option<String>,
    /// Write raw and weighted acceleration PSDs per position to this CSV file.
    #[arg(long)]
    pub psd_csv: Option<PathBuf>,
    /// Plot the raw and Wb-weighted acceleration PSD per position (Welch of the trace) to this
    /// SVG file.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// The PSD plot's frequency axis.
    #[command(flatten)]
    pub axis: super::table::PlotAxisArgs,
    /// Write the trace to this MCAP file (every channel unless --channels selects; about 0.55
    /// MB per simulated second at 1 kHz for the coach, zstd-compressed).
    #[arg(long)]
    pub mcap: Option<PathBuf>,
    /// Sample rate of what is written to MCAP, Hz (anti-aliased decimation).
    #[arg(long, allow_negative_numbers = true)]
    pub mcap_rate: Option<f64>,
    /// Threads (default: all cores): with two or more, the vehicle file's other variants are
    /// checked beside the load, the track synthesis shares its transforms out, and a run
    /// without a trace evaluates comfort on a second thread while the first steps; 1 does
    /// everything on one. The results are the same bits.
    #[arg(long, allow_negative_numbers = true, value_parser = super::whole_number::<usize>)]
    pub jobs: Option<usize>,
}

/// Parses `--integrator`.
pub fn integrator_kind(name: &str, alpha: f64) -> Result<IntegratorKind> {
    match name {
        "exact" => Ok(IntegratorKind::Exact),
        "newmark" => Ok(IntegratorKind::Newmark { alpha }),
        other => {
            Err(Invalid::option("--integrator", other, "must be one of: exact, newmark").into())
        }
    }
}

/// Runs the command.
pub fn run(args: &Args, json: bool, out: Out<'_>) -> Result<()> {
    let jobs = super::sweep::check_jobs(args.jobs)?;
    // One process, one run: this command's pool (`--jobs 1`: one thread), and the command runs
    // on one of its threads, so that the work it hands the pool (the track synthesis' parts)
    // is taken back by this thread when the other is slow to wake (1–2 ms on a virtual
    // machine), rather than waited for. The text goes to `out` once the run is done.
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .map_err(|e| Invalid::option("--jobs", jobs, format!("cannot start the threads: {e}")))?;
    let mut text = Vec::new();
    let ran = pool.install(|| run_in_pool(args, json, &mut text));
    super::emit(out, &String::from_utf8_lossy(&text))?;
    ran
}

/// [`run`] on a thread of its pool, the text into `out`.
fn run_in_pool(args: &Args, json: bool, out: Out<'_>) -> Result<()> {
    let vehicle_path = resolve_data_file(args.vehicle.as_deref(), DEFAULT_VEHICLE);
    let track_path = resolve_data_file(args.track.as_deref(), DEFAULT_TRACK);
    let integrator = integrator_kind(&args.integrator, args.hht_alpha)?;
    let mut options = RunOptions {
        speed_kmh: args.speed,
        duration_s: args.duration.unwrap_or(300.0),
        sample_rate_hz: args.sample_rate,
        seed: args.seed,
        integrator,
        settle_s: args.settle,
    };
    railride::sim::run::check_speed(args.speed)?;
    if let Some(length) = args.length {
        if !(length.is_finite() && length > 0.0) {
            return Err(Invalid::option("--length", length, "must be > 0 m").into());
        }
        options.duration_s = length / options.speed_m_s();
    }
    options.validate().map_err(|mut e| {
        // A duration computed from --length is reported against --length.
        if let (Some(length), Some(i)) = (args.length, e.invalid_mut())
            && i.field == "duration_s"
        {
            *i = Invalid::option("--length", length, format!("{} (as a duration)", i.rule));
        }
        e
    })?;
    // With `--jobs 1` the checks are made in the load, on this thread.
    let (vehicle, checks) = VehicleModel::load_checking_aside(
        &vehicle_path,
        args.variant.as_deref(),
        &args.settings.settings()?,
    )?;
    // While the vehicle file's other variants are checked: the track, the output paths, the
    // discretisation, the track synthesis. A failed check is reported first, as a failed load
    // would be.
    let prepared = (|| {
        let track = TrackModel::load(&track_path)?;
        super::check_paths(
            &[
                ("--csv", args.csv.as_deref()),
                ("--mcap", args.mcap.as_deref()),
                ("--psd-csv", args.psd_csv.as_deref()),
                ("--plot", args.plot.as_deref()),
            ],
            &super::input_files(&vehicle_path, &track),
        )?;
        let threads = rayon::current_num_threads();
        let sim = Simulator::new(&vehicle, options.sample_rate_hz, integrator)?
            .with_pipeline(threads > 1);
        Ok::<_, railride::Error>((track, sim))
    })();
    // The track synthesis too (on the pool), before the checks' result is needed.
    let profile = prepared
        .as_ref()
        .ok()
        .map(|(track, sim)| sim.track_profile(track, &options));
    checks.wait()?;
    let (track, sim) = prepared?;
    let profile = profile.expect("made when the preparation succeeded")?;

    let selection = args.channels.as_deref().map(Selection::parse).transpose()?;
    if selection.is_some() && args.csv.is_none() && args.mcap.is_none() {
        return Err(
            Invalid::option("--channels", "given", "needs --csv FILE or --mcap FILE").into(),
        );
    }
    // Outputs are opened (and so checked writable) before the run starts.
    railride::io::mcap::check_rate(args.mcap_rate, options.sample_rate_hz)?;
    let mut csv = output_option(
        args.csv.as_deref().map(CsvSink::create).transpose(),
        "--csv",
    )?;
    let mut mcap = match &args.mcap {
        Some(path) => Some(output_option(
            McapSink::create(
                path,
                McapOptions {
                    rate_hz: args.mcap_rate,
                    topic_prefix: String::new(),
                },
            ),
            "--mcap",
        )?),
        None => {
            if args.mcap_rate.is_some() {
                return Err(Invalid::option("--mcap-rate", "given", "needs --mcap FILE").into());
            }
            None
        }
    };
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
    // The spectra (and so the Wb-weighted Welch PSDs) only for --psd-csv, --plot and --mcap.
    let mut spectra_sink = railride::sim::trace::SpectraSink::default();
    let (mut csv_selected, mut mcap_selected) = (None, None);
    let mut sinks: Vec<&mut dyn TraceSink> = Vec::new();
    for (file, selected) in [
        (
            csv.as_mut().map(|s| s as &mut dyn TraceSink),
            &mut csv_selected,
        ),
        (
            mcap.as_mut().map(|s| s as &mut dyn TraceSink),
            &mut mcap_selected,
        ),
    ] {
        match (file, &selection) {
            (Some(s), Some(sel)) => sinks.push(selected.insert(Selected::new(sel, s))),
            (Some(s), None) => sinks.push(s),
            (None, _) => {}
        }
    }
    if psd_csv.is_some() || args.plot.is_some() {
        sinks.push(&mut spectra_sink);
    }
    let mut tee = railride::sim::trace::Tee::new(sinks);
    let result = sim.run_on(&track, &options, profile, &mut tee)?;
    drop(tee);
    drop((csv_selected, mcap_selected));
    // The CSV sink renames its file into place at the end of the run; MCAP on close.
    drop(csv);
    if let Some(s) = mcap {
        s.close()?;
    }
    let spectra = spectra_sink.spectra;
    if let Some(file) = psd_csv {
        railride::io::psd_csv::write_psd_csv(file, &spectra)?;
    }
    if let Some(path) = &args.plot {
        super::table::psd_plot(
            path,
            &format!(
                "{} ({}) on {} at {} km/h: acceleration PSD (Welch, 5-s segments)",
                result.vehicle, result.variant, result.track, result.speed_kmh
            ),
            &spectra,
            &axis,
        )?;
    }
    super::table::report(
        &mut *out,
        json,
        &result,
        || {
            super::table::wrap_parts(
                &[
                    format!(
                        "{} ({}) on {} at {} km/h: {} s recorded at {} Hz after {:.1} s settling",
                        result.vehicle,
                        result.variant,
                        result.track,
                        result.speed_kmh,
                        result.duration_s,
                        result.sample_rate_hz,
                        result.settle_s,
                    ),
                    format!("{} integrator", result.integrator),
                    format!("seed {}", result.seed),
                ],
                ", ",
            ) + &result
                .nonlinear
                .as_ref()
                .map(nonlinear_text)
                .unwrap_or_default()
        },
        result.carbody_first_bending_hz,
        &result.positions,
    )?;
    match (&result.bars, json) {
        (Some(b), false) => super::emit(out, &super::table::bars_text(b)),
        _ => Ok(()),
    }
}

/// The non-linear elements' record for the text output.
fn nonlinear_text(s: &railride::integrate::nonlinear::NonlinearStats) -> String {
    let mut t = format!(
        "non-linear elements: {:.3} Newton iterations per step (at most {}, {} steps unconverged), a bump stop closed in {:.2} % of the steps\n",
        s.mean_iterations,
        s.max_iterations,
        s.unconverged_steps,
        100.0 * s.closed_share
    );
    t.push_str("  element                          contacts  in contact  largest force\n");
    for e in &s.elements {
        let what = e.active_label;
        t.push_str(&format!(
            "  {:32} {:8}  {:8.2} %  {:10.0} N  ({what})\n",
            e.name,
            e.contacts,
            100.0 * e.active_share,
            e.max_force_n
        ));
    }
    t
}
