//! Command-line interface: clap at the edge, one file per command. The library never prints;
//! the commands here do. Exit status: 0 success, 2 invalid input or usage, 1 other failures.

mod channels;
mod comfort;
mod design_bars;
mod design_search;
mod frf;
mod identify;
mod model;
mod modes;
mod settings;
mod simulate;
mod spectrum;
mod study;
mod study_plot;
mod sweep;
mod sweep_mcap;
mod sweep_plot;
mod table;
mod track;

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use railride::Result;

/// railride — vertical ride comfort of railway coaches with a flexible carbody and anti-bending
/// bars.
#[derive(Debug, Parser)]
#[command(name = "railride", version, about, long_about = None)]
pub struct Cli {
    /// Print one JSON document on stdout instead of a human table.
    #[arg(long, global = true)]
    pub json: bool,
    #[command(subcommand)]
    pub command: Command,
}

/// The commands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// System modes: frequency, damping ratio, label.
    Modes(modes::Args),
    /// The expanded model: bodies, coordinates, force elements (`--toml`: as a vehicle file).
    Model(model::Args),
    /// Frequency response: accelerance for a point force, or acceleration per metre of track.
    Frf(frf::Args),
    /// Bar stiffness (and steel diameter) that puts the first bending mode at a target.
    DesignBars(design_bars::Args),
    /// Synthesise a track profile; `--check` compares it with the target PSD.
    Track(track::Args),
    /// One time-domain run of a vehicle over a track at a speed.
    Simulate(simulate::Args),
    /// Comfort indices from the spectral (frequency-domain) response.
    Spectrum(spectrum::Args),
    /// Comfort indices of an acceleration record (CSV or MCAP), e.g. a measurement.
    Comfort(comfort::Args),
    /// Speeds × variants × seeds, in parallel (one shard of them with --shard K/N).
    Sweep(sweep::Args),
    /// Speeds × variants × parameter sets (grids, Monte-Carlo, Sobol'): tolerances and
    /// sensitivities.
    Study(Box<study::Args>),
    /// Joins the outputs of sweep or study shards into the unsharded result.
    Merge(sweep::MergeArgs),
    /// Model updating: identify free parameters from measured modes and FRFs.
    Identify(identify::Args),
}

/// Parses the command line, runs the command, prints errors, returns the exit status.
pub fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let _ = e.print();
            return ExitCode::from(if e.use_stderr() { 2 } else { 0 });
        }
    };
    remove_temporaries_on_signal();
    quiet_guarded_panics();
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    let result = match &cli.command {
        Command::Modes(a) => modes::run(a, cli.json, &mut out),
        Command::Model(a) => model::run(a, cli.json, &mut out),
        Command::Frf(a) => frf::run(a, cli.json, &mut out),
        Command::DesignBars(a) if a.minimise.is_some() => design_search::run(a, cli.json, &mut out),
        Command::DesignBars(a) => design_bars::run(a, cli.json, &mut out),
        Command::Track(a) => track::run(a, cli.json, &mut out),
        Command::Simulate(a) => simulate::run(a, cli.json, &mut out),
        Command::Spectrum(a) => spectrum::run(a, cli.json, &mut out),
        Command::Comfort(a) => comfort::run(a, cli.json, &mut out),
        Command::Sweep(a) => sweep::run(a, cli.json, &mut out),
        Command::Study(a) => study::run(a, cli.json, &mut out),
        Command::Merge(a) if a.files.first().is_some_and(|f| study::is_study(f)) => {
            study::run_merge(a, cli.json, &mut out)
        }
        Command::Merge(a) => sweep::run_merge(a, cli.json, &mut out),
        Command::Identify(a) => identify::run(a, cli.json, &mut out),
    };
    let _ = out.flush();
    match result {
        Ok(()) => {
            name_written_files();
            ExitCode::SUCCESS
        }
        Err(mut e) => {
            if let Some(i) = e.invalid_mut() {
                name_flag(i);
            }
            eprintln!("railride: error: {e}");
            ExitCode::from(e.exit_code() as u8)
        }
    }
}

/// On every signal whose default action ends the process and that a handler may catch
/// (SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGUSR1, SIGUSR2, SIGALRM, SIGVTALRM, SIGPROF, SIGXCPU,
/// SIGXFSZ): remove every temporary output file (the older outputs under the requested names
/// stay as they were) and exit with 128 + the signal number (130, 143, 129, 131, …). SIGKILL
/// cannot be caught; SIGPIPE is ignored by Rust programs (a write then fails as an error). `signal-hook` runs the handler on an ordinary thread (a self-pipe behind the async-
/// signal-safe part), so it may take locks and remove files; hand-written `libc` code would
/// have to reimplement exactly that.
fn remove_temporaries_on_signal() {
    use signal_hook::consts::{
        SIGALRM, SIGHUP, SIGINT, SIGPROF, SIGQUIT, SIGTERM, SIGUSR1, SIGUSR2, SIGVTALRM, SIGXCPU,
        SIGXFSZ,
    };
    let Ok(mut signals) = signal_hook::iterator::Signals::new([
        SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGUSR1, SIGUSR2, SIGALRM, SIGVTALRM, SIGPROF, SIGXCPU,
        SIGXFSZ,
    ]) else {
        return;
    };
    std::thread::spawn(move || {
        if let Some(signal) = signals.forever().next() {
            let removed = railride::io::atomic::remove_temporaries();
            eprintln!(
                "railride: interrupted (signal {signal}): {removed} unfinished output file(s) removed"
            );
            std::process::exit(128 + signal);
        }
    });
}

/// A panic inside a dependency's parser that the library isolates
/// ([`railride::input::guarded`]) is reported as an invalid-input error: the default hook's
/// "thread panicked" text would wrongly say that railride panicked. Every other panic keeps
/// the default report.
fn quiet_guarded_panics() {
    let default = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        if !railride::input::panic_is_guarded() {
            default(info);
        }
    }));
}

/// The command-line flag of each option field the library reports (`speed_kmh` → `--speed`).
/// The library names fields only; this table is the one place that knows the flags.
pub const FLAGS: &[(&str, &str)] = &[
    ("speed_kmh", "--speed"),
    ("speeds_kmh", "--speeds"),
    ("duration_s", "--duration"),
    ("confirm_duration_s", "--confirm-duration"),
    (
        "design_grid",
        "--diameters / --anchors / --offset / --speeds",
    ),
    ("length_m", "--length"),
    ("sample_rate_hz", "--sample-rate"),
    ("settle_s", "--settle"),
    ("hht_alpha", "--hht-alpha"),
    ("integrator", "--integrator"),
    ("seed", "--seed"),
    ("seeds", "--seeds"),
    ("variant", "--variant"),
    ("variants", "--variants"),
    ("method", "--method"),
    ("shard", "--shard"),
    ("jobs", "--jobs"),
    ("target_bending_hz", "--target-frequency"),
    ("minimise", "--minimise"),
    ("objective", "--objective"),
    ("diameters_m", "--diameters"),
    ("anchor_half_spacing_m", "--anchors"),
    ("bar_offset_m", "--offset"),
    ("max_added_mass_kg", "--max-added-mass-kg"),
    ("wall_thickness_m", "--wall-thickness"),
    ("position", "--position"),
    ("mcap_rate_hz", "--mcap-rate"),
    ("check", "--check"),
    ("spacing_m", "--spacing"),
    ("length_m / spacing_m", "--length / --spacing"),
    ("response_at_m", "--response-at"),
    ("force_at_m", "--force-at"),
    ("fmin_hz", "--fmin"),
    ("fmax_hz", "--fmax"),
    ("points", "--points"),
    ("set", "--set"),
    ("param", "--param"),
    ("sample", "--sample"),
    ("samples", "--samples"),
    ("design", "--design"),
    ("sobol", "--sobol"),
    ("free", "--free"),
    ("output", "--output"),
];

/// Rewrites an invalid option as the user typed it: source `command line`, field its flag.
pub fn name_flag(i: &mut railride::Invalid) {
    if i.source != railride::error::OPTIONS {
        return;
    }
    i.source = "command line".to_string();
    if let Some((_, flag)) = FLAGS.iter().find(|(field, _)| *field == i.field) {
        i.field = (*flag).to_string();
    }
}

/// Parses a whole number option (seeds, counts): a clear rule instead of clap's
/// "unexpected argument '-1'" for a negative value.
pub fn whole_number<T: std::str::FromStr + Bounded>(text: &str) -> Result<T, String> {
    text.trim().parse::<T>().map_err(|_| {
        format!(
            "`{}` must be a whole number from {} to {}",
            railride::error::shorten(text, 40),
            T::MIN_TEXT,
            T::MAX_TEXT
        )
    })
}

/// The range of a whole-number option type, for [`whole_number`]'s message.
pub trait Bounded {
    /// Smallest value, as text.
    const MIN_TEXT: &'static str;
    /// Largest value, as text.
    const MAX_TEXT: &'static str;
}
impl Bounded for u64 {
    const MIN_TEXT: &'static str = "0";
    const MAX_TEXT: &'static str = "18446744073709551615";
}
impl Bounded for usize {
    const MIN_TEXT: &'static str = "0";
    const MAX_TEXT: &'static str = "18446744073709551615";
}

/// Checks a command's output paths before any work (the library's one mechanism,
/// [`railride::io::atomic::check_outputs`]): each names a new path or a regular file, no two are
/// the same file, none is an input. `outputs` pairs each flag with its path.
/// The checked outputs are remembered, so that [`main`] names on stderr every file a command
/// wrote once it has succeeded.
pub fn check_paths<P: AsRef<Path>>(outputs: &[(&str, Option<&Path>)], inputs: &[P]) -> Result<()> {
    let inputs: Vec<&Path> = inputs.iter().map(AsRef::as_ref).collect();
    railride::io::atomic::check_outputs(outputs, &inputs)?;
    let mut planned = PLANNED_OUTPUTS.lock().unwrap_or_else(|e| e.into_inner());
    for (flag, path) in outputs {
        if let Some(path) = path {
            planned.push((flag.to_string(), path.to_path_buf()));
        }
    }
    Ok(())
}

/// The outputs a command checked ([`check_paths`]), flag and path: the program's own record
/// (the library keeps none).
static PLANNED_OUTPUTS: std::sync::Mutex<Vec<(String, std::path::PathBuf)>> =
    std::sync::Mutex::new(Vec::new());

/// After a command succeeded: `railride: wrote PATH (FLAG)` on stderr for each output it
/// checked and wrote (stdout stays the command's result alone, so `--json` pipes cleanly).
fn name_written_files() {
    let planned = PLANNED_OUTPUTS.lock().unwrap_or_else(|e| e.into_inner());
    for (flag, path) in planned.iter() {
        if path.is_file() {
            eprintln!("railride: wrote {} ({flag})", path.display());
        }
    }
}

/// The input files of a run: the vehicle file and the FE modal files it reads, the track and
/// its measured profile, if any.
pub fn input_files(vehicle: &Path, track: &railride::track::TrackModel) -> Vec<PathBuf> {
    let mut v = vehicle_files(vehicle);
    v.extend(track_files(track));
    v
}

/// The vehicle file and the FE modal files it reads (`[carbody.fe_modes]`); a file that cannot
/// be read is left to the load to report.
pub fn vehicle_files(vehicle: &Path) -> Vec<PathBuf> {
    railride::model::input_files(vehicle).unwrap_or_else(|_| vec![vehicle.to_path_buf()])
}

/// The track file and its measured profile, if any.
pub fn track_files(track: &railride::track::TrackModel) -> Vec<PathBuf> {
    let mut v = vec![track.source_path().to_path_buf()];
    if let railride::track::Excitation::Measured { file, .. } = track.excitation() {
        v.push(file.clone());
    }
    v
}

/// Output stream of a command.
pub type Out<'a> = &'a mut dyn Write;

/// Writes to the command's output stream; a closed stdout is not an input error.
pub fn emit(out: Out<'_>, text: &str) -> Result<()> {
    match out.write_all(text.as_bytes()) {
        // The reader went away (`railride … | head`): nothing left to say to it.
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        Err(e) => Err(railride::Error::write(Path::new("<stdout>"), e)),
        Ok(()) => Ok(()),
    }
}

/// Prints a JSON document (pretty, one document, trailing newline).
pub fn emit_json(out: Out<'_>, value: &serde_json::Value) -> Result<()> {
    let mut text = serde_json::to_string_pretty(value).expect("JSON values serialise");
    text.push('\n');
    emit(out, &text)
}

/// Resolves a data file given on the command line, or the shipped default. A relative default
/// (`vehicles/coach.toml`) is looked up in the current directory, then in the source tree the
/// program was built from.
pub fn resolve_data_file(given: Option<&Path>, default: &str) -> PathBuf {
    if let Some(p) = given {
        return p.to_path_buf();
    }
    let local = PathBuf::from(default);
    if local.exists() {
        return local;
    }
    let built = Path::new(env!("CARGO_MANIFEST_DIR")).join(default);
    if built.exists() { built } else { local }
}

/// Reads shard outputs of `railride COMMAND --shard K/N --output FILE` (`command`: `sweep` or
/// `study`), each with its file's name; a file that is not one names itself, the line and
/// column.
pub fn read_shards<T: serde::de::DeserializeOwned>(
    files: &[PathBuf],
    command: &str,
) -> Result<Vec<(String, T)>> {
    let mut parts = Vec::new();
    for f in files {
        let text = railride::input::read_text(
            f,
            railride::input::limits::MAX_SHARD_BYTES,
            "shard output",
        )?;
        let part: T = serde_json::from_str(&text).map_err(|e| {
            railride::Invalid::new(
                f.display().to_string(),
                "document",
                format!("line {} column {}", e.line(), e.column()),
                format!(
                    "must be the JSON output of `railride {command} --shard K/N --output FILE` ({e})"
                ),
            )
        })?;
        parts.push((f.display().to_string(), part));
    }
    Ok(parts)
}

/// The default vehicle file.
pub const DEFAULT_VEHICLE: &str = "vehicles/coach.toml";
/// The default track file.
pub const DEFAULT_TRACK: &str = "tracks/ore-b176-low.toml";

/// Names the option an output file came from in an "unwritable output" error (the library
/// knows only the path).
pub fn output_option<T>(result: Result<T>, option: &str) -> Result<T> {
    fn rename(mut i: railride::Invalid, option: &str) -> railride::Invalid {
        if i.field == "output file" {
            i.field = option.to_string();
        }
        i
    }
    result.map_err(|e| match e {
        railride::Error::Invalid(i) => railride::Error::Invalid(rename(i, option)),
        other => other,
    })
}
