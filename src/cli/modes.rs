//! `railride modes`.

use std::path::PathBuf;

use railride::Result;
use railride::model::VehicleModel;
use railride::model::assembly::CarbodyRep;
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

/// The bars' stiffness chain and anchorage terms (`null` without bars).
pub fn bars_json(model: &VehicleModel) -> serde_json::Value {
    match model.bars() {
        None => serde_json::Value::Null,
        Some(b) => json!({
            "count": b.count,
            "effective_stiffness_n_m": b.effective_stiffness_n_m,
            "anchor_stiffness_n_m": if b.anchor_stiffness_n_m.is_finite() { Some(b.anchor_stiffness_n_m) } else { None },
            "anchorage": b.anchorage,
        }),
    }
}

/// What the FE import kept (`null` unless the carbody is imported).
fn fe_json(model: &VehicleModel) -> serde_json::Value {
    match model.carbody() {
        CarbodyRep::Imported(c) => json!({
            "mass_from_rigid_modes_kg": c.file_mass_kg,
            "elastic_modes_kept": c.elastic_kept,
            "elastic_modes_residual": c.elastic_residual,
            "modes_not_moving_the_line": c.uncoupled,
            "residual_flexibility_rad_n_m": c.residual_flexibility_rad_n_m,
        }),
        _ => serde_json::Value::Null,
    }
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
                "bars": bars_json(&model),
                "fe_import": fe_json(&model),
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
