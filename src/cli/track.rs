//! `railride track`.

use std::path::PathBuf;

use railride::Result;

use super::Out;

/// Options of `railride track`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Track file.
    pub track: PathBuf,
    /// Profile length, m.
    #[arg(long)]
    pub length: f64,
    /// Seed of the synthesis.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Grid spacing, m (default: from the shortest wavelength).
    #[arg(long)]
    pub spacing: Option<f64>,
    /// Write `x_m,z_m` to this CSV file.
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Compare the Welch PSD and variance of the profile with the target.
    #[arg(long)]
    pub check: bool,
}

/// Runs the command.
pub fn run(_args: &Args, _json: bool, _out: Out<'_>) -> Result<()> {
    Err(super::not_yet("track"))
}
