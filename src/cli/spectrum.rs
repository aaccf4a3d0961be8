//! `railride spectrum`.

use std::path::PathBuf;

use railride::Result;

use super::Out;

/// Options of `railride spectrum`.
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
    /// Write raw and weighted acceleration PSDs per position to this CSV file.
    #[arg(long)]
    pub psd_csv: Option<PathBuf>,
}

/// Runs the command.
pub fn run(_args: &Args, _json: bool, _out: Out<'_>) -> Result<()> {
    Err(super::not_yet("spectrum"))
}
