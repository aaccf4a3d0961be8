//! `railride study`: speeds × variants × parameter sets (grids, Monte-Carlo draws, Saltelli
//! designs), in parallel, shardable; the answers (distributions, paired benefits,
//! sensitivities) as a table, JSON, CSV and plots. `railride merge` joins its shards.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};

use railride::io::atomic::AtomicFile;
use railride::sim::study::{GridParam, SampledParam, Study, StudyOptions, StudyOutput, merge};
use railride::sim::sweep::{Method, Shard, parse_speeds};
use railride::study::Design;
use railride::track::TrackModel;
use railride::{Invalid, Result};

use super::{
    DEFAULT_TRACK, DEFAULT_VEHICLE, Out, emit, emit_json, output_option, resolve_data_file,
};

/// Options of `railride study`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Vehicle file (default: vehicles/coach.toml).
    pub vehicle: Option<PathBuf>,
    /// Track file (default: tracks/ore-b176-low.toml).
    pub track: Option<PathBuf>,
    /// Speeds A:B:STEP or one speed, km/h.
    #[arg(long, default_value = "250")]
    pub speeds: String,
    /// Variants: `default` (the file's sweep_variants), `all`, or a comma list (base = none).
    #[arg(long, default_value = "base,bars-12hz")]
    pub variants: String,
    /// A grid parameter: PATH=A:B:N (N values, evenly spaced; geometric with --log) or
    /// PATH=a,b,c; repeatable (cartesian product).
    #[arg(long = "param", value_name = "PATH=A:B:N")]
    pub param: Vec<String>,
    /// Space A:B:N grids geometrically.
    #[arg(long)]
    pub log: bool,
    /// A sampled parameter: 'PATH~normal(μ,σ)', uniform(a,b), lognormal(μ,σ) (of ln x) or
    /// triangular(a,c,b); repeatable.
    #[arg(long = "sample", value_name = "PATH~DIST")]
    pub sample: Vec<String>,
    /// Draws of the sampled parameters (with --sobol: base rows, N·(d+2) sets).
    #[arg(long, default_value_t = 256, value_parser = super::whole_number::<usize>)]
    pub samples: usize,
    /// Design of the draws: lhs, sobol (scrambled Sobol' points) or random.
    #[arg(long, default_value = "lhs")]
    pub design: String,
    /// A Saltelli design: first-order and total Sobol' indices of the sampled parameters.
    #[arg(long)]
    pub sobol: bool,
    /// Seed of the design (the same draws for every variant: benefits are paired).
    #[arg(long, default_value_t = 1, allow_negative_numbers = true, value_parser = super::whole_number::<u64>)]
    pub seed: u64,
    #[command(flatten)]
    pub settings: super::settings::SetArgs,
    /// Method: spectral or time.
    #[arg(long, default_value = "spectral")]
    pub method: String,
    /// Time method: seeds per run (SEED+1, …; the index is their mean).
    #[arg(long, default_value_t = 1, value_parser = super::whole_number::<u64>)]
    pub seeds: u64,
    /// Time method: recorded duration per run, s.
    #[arg(long, allow_negative_numbers = true, default_value_t = 60.0)]
    pub duration: f64,
    /// Time method: sample rate, Hz.
    #[arg(long, allow_negative_numbers = true, default_value_t = 1000.0)]
    pub sample_rate: f64,
    /// Worker threads (default: all cores).
    #[arg(long, allow_negative_numbers = true, value_parser = super::whole_number::<usize>)]
    pub jobs: Option<usize>,
    /// Run only the K-th of N slices of the run list (join with `railride merge`).
    #[arg(long)]
    pub shard: Option<String>,
    /// Write the study's JSON document (what `railride merge` reads).
    #[arg(long)]
    pub output: Option<PathBuf>,
    /// Write one row per run (parameters and each position's indices as columns).
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Write plots of N_MV at the first position at the highest speed to this directory:
    /// tornado-VARIANT.svg, scatter-VARIANT.svg, benefit-VARIANT.svg.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

/// Runs `railride study`.
pub fn run(args: &Args, json: bool, out: Out<'_>) -> Result<()> {
    let options = options(args)?;
    let shard = args.shard.as_deref().map(Shard::parse).transpose()?;
    let jobs = super::sweep::check_jobs(args.jobs)?;
    let vehicle_path = resolve_data_file(args.vehicle.as_deref(), DEFAULT_VEHICLE);
    let track = TrackModel::load(&resolve_data_file(args.track.as_deref(), DEFAULT_TRACK))?;
    if let (Some(p), Some(_)) = (&args.plot, &shard) {
        return Err(Invalid::option(
            "--plot",
            p.display(),
            "plots need the whole study: plot after `railride merge`, or run without --shard",
        )
        .into());
    }
    let inputs = super::input_files(&vehicle_path, &track);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .map_err(|e| Invalid::option("--jobs", jobs, format!("cannot start the threads: {e}")))?;
    // Loading validates the file and the options (milliseconds); the outputs are checked
    // after it, before any run, with the plots named after the variants it found.
    let study = pool.install(|| Study::new(&vehicle_path, track, options))?;
    let plots = plot_files(args.plot.as_deref(), &study.plan().variants);
    let mut outputs = vec![
        ("--output", args.output.as_deref()),
        ("--csv", args.csv.as_deref()),
    ];
    outputs.extend(plots.iter().map(|p| ("--plot", Some(p.as_path()))));
    super::check_paths(&outputs, &inputs)?;
    let create = |p: &Option<PathBuf>, flag: &str| {
        output_option(p.as_deref().map(AtomicFile::create).transpose(), flag)
    };
    let output = create(&args.output, "--output")?;
    let csv = create(&args.csv, "--csv")?;
    let total = study.plan().total_runs();
    let todo = shard.map_or(total, |s| s.range(total).len());
    let bar = super::sweep::progress_bar(todo as u64, args.quiet);
    let result = pool.install(|| study.run(shard, &|| bar.inc(1)))?;
    bar.finish_and_clear();
    finish(&result, output, csv, args.plot.as_deref())?;
    report(&result, json, out)
}

/// `railride merge` of study shards.
pub fn run_merge(args: &super::sweep::MergeArgs, json: bool, out: Out<'_>) -> Result<()> {
    let inputs: Vec<&Path> = args.files.iter().map(PathBuf::as_path).collect();
    let flags = [
        ("--output", args.out.output.as_deref()),
        ("--csv", args.out.csv.as_deref()),
    ];
    if let Some(p) = &args.out.plot {
        return Err(Invalid::option(
            "--plot",
            p.display(),
            "a study's plots come from `railride study --plot DIR`",
        )
        .into());
    }
    super::check_paths(&flags, &inputs)?;
    let create =
        |p: Option<&Path>, flag: &str| output_option(p.map(AtomicFile::create).transpose(), flag);
    let output = create(args.out.output.as_deref(), "--output")?;
    let csv = create(args.out.csv.as_deref(), "--csv")?;
    let parts = super::read_shards::<StudyOutput>(&args.files, "study")?;
    let merged = merge(parts)?;
    finish(&merged, output, csv, None)?;
    report(&merged, json, out)
}

/// Whether the shard file `path` is a study's output (its `kind`); a sweep's otherwise.
pub fn is_study(path: &Path) -> bool {
    let Ok(text) = railride::input::read_text(
        path,
        railride::input::limits::MAX_SHARD_BYTES,
        "shard output",
    ) else {
        return false;
    };
    #[derive(serde::Deserialize)]
    struct Kind {
        kind: Option<String>,
    }
    serde_json::from_str::<Kind>(&text).is_ok_and(|k| k.kind.as_deref() == Some("study"))
}

fn options(args: &Args) -> Result<StudyOptions> {
    let method = Method::parse(&args.method)?;
    Ok(StudyOptions {
        variants: args.variants.clone(),
        speeds_kmh: parse_speeds(&args.speeds)?,
        method,
        seeds: railride::sim::limits::seed_list(args.seed, args.seeds)?,
        duration_s: args.duration,
        sample_rate_hz: args.sample_rate,
        grid: args
            .param
            .iter()
            .map(|p| GridParam::parse(p, args.log, "param"))
            .collect::<Result<_>>()?,
        sampled: args
            .sample
            .iter()
            .map(|s| SampledParam::parse(s, "sample"))
            .collect::<Result<_>>()?,
        samples: args.samples,
        design: Design::parse(&args.design, "design")?,
        sobol: args.sobol,
        seed: args.seed,
        settings: args.settings.settings()?,
    })
}

/// The plot files in `dir` (created if missing) for `variants`: a tornado chart and scatter
/// panels each, a benefit histogram for each variant beside `base`.
fn plot_files(dir: Option<&Path>, variants: &[String]) -> Vec<PathBuf> {
    let Some(dir) = dir else { return Vec::new() };
    let _ = std::fs::create_dir_all(dir);
    let with_base = variants.iter().any(|v| v == "base");
    let mut out = Vec::new();
    for v in variants {
        for kind in ["tornado", "scatter", "benefit"] {
            if kind != "benefit" || (with_base && v != "base") {
                out.push(dir.join(format!("{kind}-{v}.svg")));
            }
        }
    }
    out
}

fn write(file: Option<AtomicFile>, text: impl FnOnce() -> String) -> Result<()> {
    if let Some(mut f) = file {
        f.write_all(text().as_bytes())
            .map_err(|e| railride::Error::write(f.path(), e))?;
        f.commit()?;
    }
    Ok(())
}

fn finish(
    r: &StudyOutput,
    output: Option<AtomicFile>,
    csv: Option<AtomicFile>,
    plot: Option<&Path>,
) -> Result<()> {
    write(output, || {
        serde_json::to_string_pretty(r).expect("study output serialises")
    })?;
    write(csv, || csv_rows(r))?;
    if let Some(dir) = plot {
        super::study_plot::plots(dir, r)?;
    }
    Ok(())
}

/// One row per run: its set's parameter values, then each position's indices.
pub fn csv_rows(r: &StudyOutput) -> String {
    let mut s = String::from("run,set,oat,variant,speed_kmh,seed");
    for p in &r.plan.parameters {
        let _ = write!(s, ",{}", p.path);
    }
    let names: Vec<String> = r
        .runs
        .iter()
        .find(|x| x.error.is_none())
        .map(|x| x.positions.iter().map(|p| p.name.clone()).collect())
        .unwrap_or_default();
    for n in &names {
        let _ = write!(s, ",{n}_n_mvz,{n}_rms_wb_m_s2,{n}_wz,{n}_a_w_iso");
    }
    s.push_str(",carbody_first_bending_hz,error\n");
    for run in &r.runs {
        let seed = run.seed.map(|x| x.to_string()).unwrap_or_default();
        let oat = run.set >= r.plan.sets;
        let _ = write!(
            s,
            "{},{},{oat},{},{},{seed}",
            run.run, run.set, run.variant, run.speed_kmh
        );
        for v in &r.sets[run.set] {
            let _ = write!(s, ",{v}");
        }
        for j in 0..names.len() {
            match run.positions.get(j) {
                Some(p) => {
                    let _ = write!(s, ",{},{},{},{}", p.n_mvz, p.rms_wb_m_s2, p.wz, p.a_w_iso);
                }
                None => s.push_str(",,,,"),
            }
        }
        let bending = run
            .carbody_first_bending_hz
            .map(|x| x.to_string())
            .unwrap_or_default();
        let error = run.error.as_deref().unwrap_or("").replace(['"', '\n'], "'");
        let _ = writeln!(s, ",{bending},\"{error}\"");
    }
    s
}

fn report(r: &StudyOutput, json: bool, out: Out<'_>) -> Result<()> {
    if json {
        let value = serde_json::to_value(r).expect("study output serialises");
        return emit_json(out, &value);
    }
    emit(out, &super::study_plot::table(r))
}
