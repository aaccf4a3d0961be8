//! `railride design-bars`.

use std::path::PathBuf;

use railride::Result;

use super::Out;

/// Options of `railride design-bars`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Vehicle file.
    pub vehicle: PathBuf,
    /// Variant whose bar geometry is sized (default: the first variant with bars).
    #[arg(long)]
    pub variant: Option<String>,
    /// Target first bending frequency, Hz.
    #[arg(long)]
    pub target_frequency: f64,
}

/// Runs the command.
pub fn run(_args: &Args, _json: bool, _out: Out<'_>) -> Result<()> {
    Err(super::not_yet("design-bars"))
}
