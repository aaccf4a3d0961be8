//! Command-line interface: clap at the edge, one file per command. The library never prints;
//! the commands here do. Exit status: 0 success, 2 invalid input or usage, 1 other failures.

mod comfort;
mod design_bars;
mod frf;
mod modes;
mod simulate;
mod spectrum;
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
    /// Joins the outputs of sweep shards into the unsharded result.
    Merge(sweep::MergeArgs),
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
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    let result = match &cli.command {
        Command::Modes(a) => modes::run(a, cli.json, &mut out),
        Command::Frf(a) => frf::run(a, cli.json, &mut out),
        Command::DesignBars(a) => design_bars::run(a, cli.json, &mut out),
        Command::Track(a) => track::run(a, cli.json, &mut out),
        Command::Simulate(a) => simulate::run(a, cli.json, &mut out),
        Command::Spectrum(a) => spectrum::run(a, cli.json, &mut out),
        Command::Comfort(a) => comfort::run(a, cli.json, &mut out),
        Command::Sweep(a) => sweep::run(a, cli.json, &mut out),
        Command::Merge(a) => sweep::run_merge(a, cli.json, &mut out),
    };
    let _ = out.flush();
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("railride: error: {e}");
            ExitCode::from(e.exit_code() as u8)
        }
    }
}

/// Output stream of a command.
pub type Out<'a> = &'a mut dyn Write;

/// Writes to the command's output stream; a closed stdout is not an input error.
pub fn emit(out: Out<'_>, text: &str) -> Result<()> {
    match out.write_all(text.as_bytes()) {
        // The reader went away (`railride … | head`): nothing left to say to it.
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        Err(e) => Err(railride::io::IoError::write(Path::new("<stdout>"), e).into()),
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
        railride::Error::Output(railride::io::IoError::Invalid(i)) => {
            railride::Error::Invalid(rename(i, option))
        }
        other => other,
    })
}
