//! `railride modes`.

use std::path::PathBuf;

use railride::Result;
use railride::model::VehicleModel;
use serde_json::json;

use super::{Out, emit, emit_json};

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
pub fn run(args: &Args, json: bool, out: Out<'_>) -> Result<()> {
    let model = VehicleModel::load(&args.vehicle, args.variant.as_deref())?;
    let first = model.carbody_first_bending_hz();
    if json {
        let modes: Vec<_> = model
            .modes()
            .iter()
            .map(|m| json!({"frequency_hz": m.frequency_hz, "damping_ratio": m.damping_ratio, "label": m.label}))
            .collect();
        return emit_json(
            out,
            &json!({
                "vehicle": model.name(),
                "variant": model.variant(),
                "modes": modes,
                "carbody_first_bending_hz": first,
            }),
        );
    }
    let mut text = format!(
        "vehicle {} (variant {}): {} system modes\n",
        model.name(),
        model.variant(),
        model.modes().len()
    );
    text.push_str(&format!(
        "{:>4}  {:>12}  {:>10}  {:>6}  {}\n",
        "#", "frequency_Hz", "damping_%", "share", "label"
    ));
    for (i, m) in model.modes().iter().enumerate() {
        text.push_str(&format!(
            "{:>4}  {:>12.4}  {:>10.3}  {:>6.2}  {}\n",
            i + 1,
            m.frequency_hz,
            100.0 * m.damping_ratio,
            m.share,
            m.label
        ));
    }
    match first {
        Some(f) => text.push_str(&format!("carbody first bending (symmetric): {f:.4} Hz\n")),
        None => text.push_str("carbody first bending (symmetric): none (rigid carbody)\n"),
    }
    emit(out, &text)
}
