//! `railride simulate`.

use std::path::PathBuf;

use railride::Result;

use super::Out;

/// Options of `railride simulate`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Vehicle file (default: vehicles/coach.toml).
    pub vehicle: Option<PathBuf>,
    /// Track file (default: tracks/ore-b176-low.toml).
    pub track: Option<PathBuf>,
    /// Speed, km/h.
    #[arg(long)]
    pub speed: f64,
    /// Variant name (default: the base vehicle).
    #[arg(long)]
    pub variant: Option<String>,
    /// Recorded duration, s (default 300, the EN 12299 5-minute zone).
    #[arg(long, conflicts_with = "length")]
    pub duration: Option<f64>,
    /// Recorded track length, m (instead of --duration).
    #[arg(long)]
    pub length: Option<f64>,
    /// Seed of the track synthesis.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Sample rate, Hz.
    #[arg(long, default_value_t = 1000.0)]
    pub sample_rate: f64,
    /// Integrator: exact (state-space, first-order hold) or newmark.
    #[arg(long, default_value = "exact")]
    pub integrator: String,
    /// Write the trace to this CSV file.
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Write raw and weighted acceleration PSDs per position to this CSV file.
    #[arg(long)]
    pub psd_csv: Option<PathBuf>,
    /// Write the trace to this MCAP file.
    #[arg(long)]
    pub mcap: Option<PathBuf>,
    /// Sample rate of what is written to MCAP, Hz (anti-aliased decimation).
    #[arg(long)]
    pub mcap_rate: Option<f64>,
}

/// Runs the command.
pub fn run(_args: &Args, _json: bool, _out: Out<'_>) -> Result<()> {
    Err(super::not_yet("simulate"))
}
