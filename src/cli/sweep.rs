//! `railride sweep`.

use std::path::PathBuf;

use railride::Result;

use super::Out;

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
    /// Variants: all, or a comma-separated list (base = no variant).
    #[arg(long, default_value = "all")]
    pub variants: String,
    /// Seeds per speed and variant.
    #[arg(long, default_value_t = 1)]
    pub seeds: u64,
    /// Method: time or spectral.
    #[arg(long, default_value = "time")]
    pub method: String,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Write one row per run and position to this CSV file.
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Write an SVG plot of comfort against speed.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Write traces of all runs to this MCAP file.
    #[arg(long)]
    pub mcap: Option<PathBuf>,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

/// Runs the command.
pub fn run(_args: &Args, _json: bool, _out: Out<'_>) -> Result<()> {
    Err(super::not_yet("sweep"))
}
