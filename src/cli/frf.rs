//! `railride frf`.

use std::path::PathBuf;

use railride::Result;

use super::Out;

/// Options of `railride frf`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Vehicle file.
    pub vehicle: PathBuf,
    /// Variant name (default: the base vehicle).
    #[arg(long)]
    pub variant: Option<String>,
    /// Response position along the carbody, m.
    #[arg(long)]
    pub response_at: f64,
    /// Point-force position along the carbody, m (accelerance).
    #[arg(long, conflicts_with = "speed")]
    pub force_at: Option<f64>,
    /// Speed, km/h (acceleration per metre of track irregularity).
    #[arg(long)]
    pub speed: Option<f64>,
    /// Lowest frequency, Hz.
    #[arg(long, default_value_t = 0.5)]
    pub fmin: f64,
    /// Highest frequency, Hz.
    #[arg(long, default_value_t = 80.0)]
    pub fmax: f64,
    /// Number of frequency points (log-spaced).
    #[arg(long, default_value_t = 2000)]
    pub points: usize,
    /// Write `frequency_hz,magnitude,phase_deg` to this CSV file.
    #[arg(long)]
    pub csv: Option<PathBuf>,
}

/// Runs the command.
pub fn run(_args: &Args, _json: bool, _out: Out<'_>) -> Result<()> {
    Err(super::not_yet("frf"))
}
