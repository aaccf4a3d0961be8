//! `railride sweep` and `railride merge`: speeds × variants × seeds in parallel, sharded
//! across machines if wanted, compared against the base vehicle.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};

use railride::io::atomic::AtomicFile;
use railride::sim::merge::merge;
use railride::sim::sweep::{BASE, Method, Shard, Sweep, SweepOutput, parse_speeds};
use railride::track::TrackModel;
use railride::{Invalid, Result};

use super::table;
use super::{
    DEFAULT_TRACK, DEFAULT_VEHICLE, Out, emit, emit_json, output_option, resolve_data_file,
};

/// Options of `railride sweep`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Vehicle file (default: vehicles/coach.toml).
    pub vehicle: Option<PathBuf>,
    /// Track file (default: tracks/ore-b176-low.toml).
    pub track: Option<PathBuf>,
    /// Speeds A:B:STEP, km/h.
    #[arg(long, default_value = "20:300:10")]
    pub speeds: String,
    /// Variants: `default` (the vehicle file's `sweep_variants`; the coach's bar variants),
    /// `all`, or a comma-separated list (base = no variant).
    #[arg(long, default_value = "default")]
    pub variants: String,
    #[command(flatten)]
    pub settings: super::settings::SetArgs,
    /// Seeds per speed and variant (seeds SEED, SEED+1, …).
    #[arg(long, default_value_t = 1, allow_negative_numbers = true, value_parser = super::whole_number::<u64>)]
    pub seeds: u64,
    /// First seed.
    #[arg(long, default_value_t = 1, allow_negative_numbers = true, value_parser = super::whole_number::<u64>)]
    pub seed: u64,
    /// Method: time or spectral.
    #[arg(long, default_value = "time")]
    pub method: String,
    /// Recorded duration per time-domain run, s.
    #[arg(long, allow_negative_numbers = true, default_value_t = 300.0)]
    pub duration: f64,
    /// Sample rate of time-domain runs, Hz.
    #[arg(long, allow_negative_numbers = true, default_value_t = 1000.0)]
    pub sample_rate: f64,
    /// Worker threads (default: all cores).
    #[arg(long, allow_negative_numbers = true, value_parser = super::whole_number::<usize>)]
    pub jobs: Option<usize>,
    /// Run only the K-th of N slices of the run list (join the outputs with `railride merge`).
    #[arg(long)]
    pub shard: Option<String>,
    /// The result files.
    #[command(flatten)]
    pub files: OutputFiles,
    /// Also plot the centre Wb-weighted PSD per variant at this speed (km/h) to
    /// `<plot>-psd.svg`.
    #[arg(long, allow_negative_numbers = true)]
    pub psd_speed: Option<f64>,
    /// The PSD plot's frequency axis.
    #[command(flatten)]
    pub axis: super::table::PlotAxisArgs,
    /// Write traces of all runs to this MCAP file (topics prefixed per run).
    #[arg(long)]
    pub mcap: Option<PathBuf>,
    /// Sample rate of what is written to MCAP, Hz (anti-aliased decimation).
    #[arg(long, allow_negative_numbers = true)]
    pub mcap_rate: Option<f64>,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

/// Options of `railride merge`.
#[derive(Debug, clap::Args)]
pub struct MergeArgs {
    /// Shard outputs (`railride sweep --shard K/N --output FILE`).
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// The result files.
    #[command(flatten)]
    pub out: OutputFiles,
}

/// The result files of `sweep` and `merge`.
#[derive(Debug, clap::Args)]
pub struct OutputFiles {
    /// Write the sweep's JSON document to this file (what `railride merge` reads).
    #[arg(long)]
    pub output: Option<PathBuf>,
    /// Write one row per run and position to this CSV file.
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Write an SVG plot of comfort against speed (one panel per position).
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

/// The result files, opened (so checked writable) before any run.
struct OpenFiles<'a> {
    output: Option<AtomicFile>,
    csv: Option<AtomicFile>,
    plot: Option<&'a Path>,
}

impl OutputFiles {
    /// Each output's flag and path, for [`super::check_paths`].
    fn flags(&self) -> Vec<(&'static str, Option<&Path>)> {
        vec![
            ("--output", self.output.as_deref()),
            ("--csv", self.csv.as_deref()),
            ("--plot", self.plot.as_deref()),
        ]
    }

    fn open(&self) -> Result<OpenFiles<'_>> {
        let create = |path: &Option<PathBuf>, option: &str| {
            output_option(path.as_deref().map(AtomicFile::create).transpose(), option)
        };
        let output = create(&self.output, "--output")?;
        let csv = create(&self.csv, "--csv")?;
        // The plot is written by the plotting code: check the path now, write it at the end.
        drop(create(&self.plot, "--plot")?);
        Ok(OpenFiles {
            output,
            csv,
            plot: self.plot.as_deref(),
        })
    }
}

/// Runs `railride sweep`.
pub fn run(args: &Args, json: bool, out: Out<'_>) -> Result<()> {
    let speeds = parse_speeds(&args.speeds)?;
    let method = Method::parse(&args.method)?;
    let shard = args.shard.as_deref().map(Shard::parse).transpose()?;
    let seeds = railride::sim::limits::seed_list(args.seed, args.seeds)?;
    let jobs = check_jobs(args.jobs)?;
    if let Some(s) = args.psd_speed {
        railride::sim::run::check_speed(s)
            .map_err(|_| Invalid::option("--psd-speed", s, "must be in [1, 500] km/h"))?;
        if args.files.plot.is_none() {
            return Err(Invalid::option("--psd-speed", s, "needs --plot FILE.svg").into());
        }
    }
    let axis = args
        .axis
        .axis(("--psd-speed KM/H (and --plot)", args.psd_speed.is_some()))?;
    let vehicle_path = resolve_data_file(args.vehicle.as_deref(), DEFAULT_VEHICLE);
    let track_path = resolve_data_file(args.track.as_deref(), DEFAULT_TRACK);
    let track = TrackModel::load(&track_path)?;
    let psd_plot = args
        .psd_speed
        .and(args.files.plot.as_deref())
        .map(psd_plot_path);
    let mut outputs = args.files.flags();
    outputs.push(("--mcap", args.mcap.as_deref()));
    outputs.push(("--psd-speed plot", psd_plot.as_deref()));
    super::check_paths(&outputs, &super::input_files(&vehicle_path, &track))?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .map_err(|e| Invalid::option("--jobs", jobs, format!("cannot start the threads: {e}")))?;
    // Outputs are checked writable before any run starts.
    let files = args.files.open()?;
    let mcap = super::sweep_mcap::SweepMcap::open(
        args.mcap.as_deref(),
        args.mcap_rate,
        args.sample_rate,
        method,
    )?;
    let sweep = pool.install(|| {
        Sweep::with_settings(
            &vehicle_path,
            track,
            &args.variants,
            speeds,
            seeds,
            method,
            args.duration,
            args.sample_rate,
            &args.settings.settings()?,
        )
    })?;

    let total = sweep.plan().runs().len();
    let todo = shard.map_or(total, |s| s.range(total).len());
    let bar = progress_bar(todo as u64, args.quiet);
    let result = pool.install(|| {
        sweep.run_with_sinks(
            shard,
            &|| bar.inc(1),
            &|key| match &mcap {
                Some(m) => m.sink_for(&sweep, key).map(Some),
                None => Ok(None),
            },
            &mut |sink| match (&mcap, sink) {
                (Some(m), Some(s)) => m.append(s),
                _ => Ok(()),
            },
        )
    });
    bar.finish_and_clear();
    let result = result?;
    if let Some(m) = mcap {
        m.close()?;
    }
    finish_outputs(&result, files)?;
    if let (Some(plot), Some(speed)) = (&args.files.plot, args.psd_speed) {
        let spectra = pool.install(|| sweep.centre_psd_wb(speed))?;
        super::sweep_plot::psd_plot(&psd_plot_path(plot), &result, speed, &spectra, &axis)?;
    }
    report(&result, json, out)
}

/// Runs `railride merge`.
pub fn run_merge(args: &MergeArgs, json: bool, out: Out<'_>) -> Result<()> {
    let inputs: Vec<&Path> = args.files.iter().map(PathBuf::as_path).collect();
    super::check_paths(&args.out.flags(), &inputs)?;
    let files = args.out.open()?;
    let parts = super::read_shards::<SweepOutput>(&args.files, "sweep")?;
    let merged = merge(parts)?;
    finish_outputs(&merged, files)?;
    report(&merged, json, out)
}

/// Most worker threads per core accepted by `--jobs`: more only adds memory (one batch of
/// runs in flight per thread) and contention, never speed.
pub const MAX_JOBS_PER_CORE: usize = 8;

/// `--jobs`: 0 (default) lets the pool use every core; more than
/// [`MAX_JOBS_PER_CORE`] × cores is refused.
pub(super) fn check_jobs(jobs: Option<usize>) -> Result<usize> {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    match jobs {
        None => Ok(0),
        Some(0) => Err(Invalid::option("--jobs", 0, "must be ≥ 1").into()),
        Some(j) if j > MAX_JOBS_PER_CORE * cores => Err(Invalid::option(
            "--jobs",
            j,
            format!(
                "must be ≤ {} ({MAX_JOBS_PER_CORE} per core on this machine's {cores} cores)",
                MAX_JOBS_PER_CORE * cores
            ),
        )
        .into()),
        Some(j) => Ok(j),
    }
}

fn psd_plot_path(plot: &Path) -> PathBuf {
    let stem = plot
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    plot.with_file_name(format!("{stem}-psd.svg"))
}

pub(super) fn progress_bar(len: u64, quiet: bool) -> indicatif::ProgressBar {
    use std::io::IsTerminal;
    if quiet || !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(len);
    if let Ok(style) = indicatif::ProgressStyle::with_template(
        "{spinner} {bar:40} {pos}/{len} runs, {elapsed} elapsed, ~{eta} left",
    ) {
        bar.set_style(style);
    }
    bar
}

fn finish_outputs(result: &SweepOutput, files: OpenFiles<'_>) -> Result<()> {
    let OpenFiles { output, csv, plot } = files;
    if let Some(mut file) = output {
        let text = serde_json::to_string_pretty(result).expect("sweep output serialises");
        file.write_all(text.as_bytes())
            .map_err(|e| railride::Error::write(file.path(), e))?;
        file.commit()?;
    }
    if let Some(mut file) = csv {
        let text = csv_rows(result);
        file.write_all(text.as_bytes())
            .map_err(|e| railride::Error::write(file.path(), e))?;
        file.commit()?;
    }
    if let Some(path) = plot {
        super::sweep_plot::comfort_plot(path, result)?;
    }
    Ok(())
}

/// One CSV row per run and position, with the seed mean and spread of `N_MV^Z`.
pub fn csv_rows(result: &SweepOutput) -> String {
    let mut s = String::from(
        "run,variant,speed_kmh,seed,position,x_m,rms_m_s2,rms_wb_m_s2,n_mvz,wz,a_w_iso,carbody_first_bending_hz,n_mvz_seed_mean,n_mvz_seed_sd,n_mvz_change_pct\n",
    );
    for r in &result.runs {
        for p in &r.positions {
            let cmp = result.comparison.iter().find(|c| {
                c.variant == r.variant && c.speed_kmh == r.speed_kmh && c.position == p.name
            });
            let opt = |x: Option<f64>| x.map(|v| v.to_string()).unwrap_or_default();
            let _ = writeln!(
                s,
                "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
                r.run,
                r.variant,
                r.speed_kmh,
                r.seed.map(|s| s.to_string()).unwrap_or_default(),
                p.name,
                p.x_m,
                p.rms_m_s2,
                p.rms_wb_m_s2,
                p.n_mvz,
                p.wz,
                p.a_w_iso,
                opt(r.carbody_first_bending_hz),
                opt(cmp.map(|c| c.n_mvz)),
                opt(cmp.map(|c| c.n_mvz_sd)),
                opt(cmp.and_then(|c| c.n_mvz_change_pct)),
            );
        }
    }
    s
}

/// One cell of the comparison table: `N_MV^Z` (± its spread over seeds) and, for a variant
/// other than the base, its change against the base.
fn comparison_cell(c: Option<&railride::sim::sweep::Comparison>, show_change: bool) -> String {
    let Some(c) = c else {
        return "-".into();
    };
    let spread = if c.seeds > 1 {
        format!("±{:.3}", c.n_mvz_sd)
    } else {
        String::new()
    };
    match c.n_mvz_change_pct {
        Some(p) if show_change => format!("{:.3}{spread} ({})", c.n_mvz, table::signed_percent(p)),
        _ => format!("{:.3}{spread}", c.n_mvz),
    }
}

fn report(result: &SweepOutput, json: bool, out: Out<'_>) -> Result<()> {
    if json {
        return emit_json(
            out,
            &serde_json::to_value(result).expect("sweep output serialises"),
        );
    }
    let plan = &result.plan;
    let mut s = String::new();
    let method = match plan.method {
        Method::Time => format!(
            "time domain, {} s per run at {} Hz",
            plan.duration_s, plan.sample_rate_hz
        ),
        Method::Spectral => "spectral method (a_P95 taken as the rms)".to_string(),
    };
    let head = vec![
        format!(
            "{} on {}: {} runs ({} speeds × {} variants × {} seeds)",
            plan.vehicle,
            plan.track,
            result.runs.len(),
            plan.speeds_kmh.len(),
            plan.variants.len(),
            plan.seeds.len(),
        ),
        method,
    ];
    s.push_str(&table::wrap_parts(&head, ", "));
    if let Some(sh) = result.shard {
        let _ = writeln!(
            s,
            "shard {}/{} of {} runs (merge the shards for the comparison)",
            sh.k, sh.n, result.total_runs
        );
    }
    let bending: Vec<String> = plan
        .variants
        .iter()
        .zip(&result.bending_hz)
        .map(|(v, f)| {
            format!(
                "{v} {}",
                f.map(|f| format!("{f:.2} Hz"))
                    .unwrap_or_else(|| "rigid".into())
            )
        })
        .collect();
    let mut bending = bending;
    if let Some(first) = bending.first_mut() {
        *first = format!("first bending: {first}");
    }
    s.push_str(&table::wrap_parts(&bending, ", "));
    if result.comparison.is_empty() {
        for r in &result.runs {
            for p in &r.positions {
                let _ = writeln!(
                    s,
                    "{:>4} {:<12} {:>6} km/h seed {:<3} {:<12} N_MV^Z {:.3}",
                    r.run,
                    r.variant,
                    r.speed_kmh,
                    r.seed.map_or("-".to_string(), |s| s.to_string()),
                    p.name,
                    p.n_mvz
                );
            }
        }
        return emit(out, &s);
    }
    let positions: Vec<String> = result
        .runs
        .first()
        .map(|r| r.positions.iter().map(|p| p.name.clone()).collect())
        .unwrap_or_default();
    let has_base = plan.variants.iter().any(|v| v == BASE);
    for pos in &positions {
        let _ = writeln!(
            s,
            "\nN_MV^Z at {pos}{}",
            if has_base {
                " (change against base)"
            } else {
                ""
            }
        );
        let cells: Vec<Vec<String>> = plan
            .variants
            .iter()
            .map(|v| {
                plan.speeds_kmh
                    .iter()
                    .map(|&speed| {
                        let c = result.comparison.iter().find(|c| {
                            &c.variant == v && c.speed_kmh == speed && &c.position == pos
                        });
                        comparison_cell(c, v != BASE)
                    })
                    .collect()
            })
            .collect();
        let widths: Vec<usize> = plan
            .variants
            .iter()
            .zip(&cells)
            .map(|(v, col)| {
                col.iter()
                    .chain(std::iter::once(v))
                    .map(|c| c.chars().count())
                    .max()
                    .unwrap_or(0)
                    + 1
            })
            .collect();
        let base = plan.variants.iter().position(|v| v == BASE);
        for (k, block) in table::column_blocks(7, &widths, base).iter().enumerate() {
            if k > 0 {
                s.push('\n');
            }
            let _ = write!(s, "{:>7}", "km/h");
            for &i in block {
                let _ = write!(s, " {:>w$}", plan.variants[i], w = widths[i]);
            }
            s.push('\n');
            for (j, &speed) in plan.speeds_kmh.iter().enumerate() {
                let _ = write!(s, "{:>7}", speed);
                for &i in block {
                    let _ = write!(s, " {:>w$}", cells[i][j], w = widths[i]);
                }
                s.push('\n');
            }
        }
    }
    emit(out, &s)
}
