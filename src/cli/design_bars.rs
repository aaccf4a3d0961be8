//! `railride design-bars`.

use std::path::PathBuf;

use railride::Result;
use railride::model::design_bars;
use serde_json::json;

use super::{Out, emit, emit_json};

/// Options of `railride design-bars`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Vehicle file.
    pub vehicle: PathBuf,
    /// Variant whose bar geometry is sized (default: the first variant with bars).
    #[arg(long)]
    pub variant: Option<String>,
    /// Target first bending frequency, Hz.
    #[arg(long, allow_negative_numbers = true)]
    pub target_frequency: f64,
}

/// Runs the command.
pub fn run(args: &Args, json: bool, out: Out<'_>) -> Result<()> {
    let (variant, d) = design_bars(
        &args.vehicle,
        args.variant.as_deref(),
        args.target_frequency,
    )?;
    let name = args
        .vehicle
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    if json {
        return emit_json(
            out,
            &json!({
                "vehicle": name,
                "variant": variant,
                "target_frequency_hz": d.target_hz,
                "achieved_frequency_hz": d.achieved_hz,
                "effective_stiffness_n_m": d.effective_stiffness_n_m,
                "bar_axial_stiffness_n_m": d.axial_stiffness_n_m,
                "steel_diameter_m": d.diameter_m,
                "youngs_modulus_pa": d.youngs_modulus_pa,
                "zero_stiffness_frequency_hz": d.zero_stiffness_hz,
                "rigid_bar_limit_hz": d.limit_hz,
                "evaluations": d.evaluations,
                "anchorage": d.anchorage,
            }),
        );
    }
    let mut text = format!(
        "vehicle {name}, bar geometry of variant {variant}: target first bending {} Hz\n",
        d.target_hz
    );
    text.push_str(&format!(
        "  reached                          {:.4} Hz\n",
        d.achieved_hz
    ));
    text.push_str(&format!(
        "  effective axial stiffness / bar  {:.6e} N/m\n",
        d.effective_stiffness_n_m
    ));
    if let (Some(k), Some(dm)) = (d.axial_stiffness_n_m, d.diameter_m) {
        text.push_str(&format!("  bar axial stiffness / bar        {k:.6e} N/m\n"));
        text.push_str(&format!(
            "  solid bar diameter               {:.2} mm (E = {:.0} GPa)\n",
            dm * 1e3,
            d.youngs_modulus_pa / 1e9
        ));
    }
    text.push_str(&format!(
        "  range at this geometry           {:.4} Hz (zero stiffness) to {:.4} Hz (rigid bars)\n",
        d.zero_stiffness_hz, d.limit_hz
    ));
    if let Some(t) = d.anchorage {
        text.push_str(&format!(
            "  anchorage per bar end, m/N       leg bending {:.3e}, leg shear {:.3e}, sole bending {:.3e}, plate under the sole {:.3e}: k_anchor {:.4e} N/m\n",
            t.leg_bending_m_n, t.leg_shear_m_n, t.sole_bending_m_n, t.plate_local_m_n, t.stiffness_n_m
        ));
    }
    emit(out, &text)
}
