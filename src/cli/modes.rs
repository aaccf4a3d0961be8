//! `railride modes`.

use std::path::PathBuf;

use railride::Result;

use super::Out;

/// Options of `railride modes`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Vehicle file.
    pub vehicle: PathBuf,
    /// Variant name (default: the base vehicle).
    #[arg(long)]
    pub variant: Option<String>,
}

/// Runs the command.
pub fn run(_args: &Args, _json: bool, _out: Out<'_>) -> Result<()> {
    Err(super::not_yet("modes"))
}
