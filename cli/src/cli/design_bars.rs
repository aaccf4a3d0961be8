//! `railride design-bars`.

use std::path::PathBuf;

use railride::Result;
use railride::model::design::section_reach;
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
    #[command(flatten)]
    pub settings: super::settings::SetArgs,
    /// Target first bending frequency, Hz (or `--minimise`).
    #[arg(long, allow_negative_numbers = true)]
    pub target_frequency: Option<f64>,
    /// Design over a speed range instead: the comfort index minimised (n_mvz, wz, a_w_iso).
    #[arg(long)]
    pub minimise: Option<String>,
    /// Comfort position of the index (default centre).
    #[arg(long, default_value = "centre")]
    pub position: String,
    /// Speeds A:B:STEP, km/h.
    #[arg(long, default_value = "160:300:10")]
    pub speeds: String,
    /// Track file (default: tracks/ore-b176-low.toml).
    #[arg(long)]
    pub track: Option<PathBuf>,
    /// Cap on the bars' total mass, kg.
    #[arg(long, allow_negative_numbers = true)]
    pub max_added_mass_kg: Option<f64>,
    /// Bar diameters A:B:STEP, m (default 0.005 to 0.300 in 5 mm steps; from 2·wall for a tube).
    #[arg(long)]
    pub diameters: Option<String>,
    /// Anchor half-spacings A:B:STEP (or H), m: the anchor pair at L/2 ∓ h, searched with the
    /// diameter (default: the file's anchors).
    #[arg(long, allow_hyphen_values = true)]
    pub anchors: Option<String>,
    /// Bar offsets below the neutral axis A:B:STEP (or E), m, searched with the diameter
    /// (default: the file's offset).
    #[arg(long, allow_hyphen_values = true)]
    pub offset: Option<String>,
    /// Tube wall thickness, m: size a tube of this wall instead of the file's section.
    #[arg(long, allow_negative_numbers = true)]
    pub wall_thickness: Option<f64>,
    /// mean (equal weights over the speeds) or max.
    #[arg(long, default_value = "mean")]
    pub objective: String,
    /// Worker threads (default: all cores).
    #[arg(long, allow_negative_numbers = true, value_parser = super::whole_number::<usize>)]
    pub jobs: Option<usize>,
    /// Folder for the SVG plots (objective against diameter, Pareto front).
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Recorded duration of each time-domain confirmation run, s.
    #[arg(long, allow_negative_numbers = true, default_value_t = 120.0)]
    pub confirm_duration: f64,
    /// Seed of the confirmation runs' track.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
}

/// Runs the command for a target frequency (`--minimise` goes to `design_search`).
pub fn run(args: &Args, json: bool, out: Out<'_>) -> Result<()> {
    let Some(target) = args.target_frequency else {
        return Err(railride::Invalid::option(
            "--target-frequency",
            "missing",
            "give --target-frequency HZ (or --minimise INDEX --speeds A:B:STEP)",
        )
        .into());
    };
    let (variant, p, d) = design_bars(
        &args.vehicle,
        args.variant.as_deref(),
        target,
        &args.settings.settings()?,
    )?;
    let reach = if d.mass_consistent {
        Some(section_reach(&p)?)
    } else {
        None
    };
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
                "mass_consistent": d.mass_consistent,
                "diameter_m": d.diameter_m,
                "wall_thickness_m": d.bars.section.wall_thickness_m,
                "bar_mass_per_bar_kg": d.bar_mass_per_bar_kg,
                "bar_mass_total_kg": d.bar_mass_total_kg,
                "carbody_mass_kg": d.carbody_mass_kg,
                "added_mass_share": d.bar_mass_total_kg / d.carbody_mass_kg,
                "k_bar_n_m": d.axial_stiffness_n_m,
                "k_eff_n_m": d.effective_stiffness_n_m,
                "frequency_with_bar_mass_hz": d.achieved_hz,
                "frequency_without_bar_mass_hz": d.massless_hz,
                "euler_load_n": d.bars.euler_load_n(),
                "reach": reach.map(|r| json!({
                    "min_diameter_m": r.min_diameter_m,
                    "min_hz": r.min_hz,
                    "peak_diameter_m": r.peak_diameter_m,
                    "peak_hz": r.peak_hz,
                    "peak_bar_mass_kg": r.peak_bar_mass_kg,
                    "peak_at_bound": r.at_bound,
                })),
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
        let shape = match d.bars.section.wall_thickness_m {
            Some(t) => format!("tube, wall {:.2} mm, outer diameter", t * 1e3),
            None => "solid bar diameter".to_string(),
        };
        text.push_str(&format!(
            "  {shape:<32} {:.2} mm (E = {:.0} GPa)\n",
            dm * 1e3,
            d.youngs_modulus_pa / 1e9
        ));
    }
    if d.mass_consistent {
        text.push_str(&format!(
            "  bar mass                         {:.1} kg per bar, {:.1} kg in all ({:.2} % of the carbody's {:.0} kg)\n",
            d.bar_mass_per_bar_kg,
            d.bar_mass_total_kg,
            100.0 * d.bar_mass_total_kg / d.carbody_mass_kg,
            d.carbody_mass_kg
        ));
        text.push_str(&format!(
            "  same k_eff, bars' mass left out  {:.4} Hz\n",
            d.massless_hz
        ));
    } else {
        text.push_str(
            "  bars massless (no density_kg_m3): the section's mass is not in the model\n",
        );
    }
    if let Some(r) = reach {
        text.push_str(&format!(
            "  highest reachable with this section {:.4} Hz at {:.2} mm ({:.1} kg per bar){}\n",
            r.peak_hz,
            r.peak_diameter_m * 1e3,
            r.peak_bar_mass_kg,
            if r.at_bound {
                ", at the bound of bars as heavy as the carbody"
            } else {
                ""
            }
        ));
    }
    if let Some(pe) = d.bars.euler_load_n() {
        text.push_str(&format!(
            "  Euler load between the anchors   {:.4e} N (K = {})\n",
            pe, d.bars.section.buckling_length_factor
        ));
    }
    if d.mass_consistent {
        text.push_str(&format!(
            "  range at this geometry           {:.4} Hz (no bars) to the highest above; {:.4} Hz with massless rigid bars\n",
            d.zero_stiffness_hz, d.limit_hz
        ));
    } else {
        text.push_str(&format!(
            "  range at this geometry           {:.4} Hz (zero stiffness) to {:.4} Hz (rigid bars)\n",
            d.zero_stiffness_hz, d.limit_hz
        ));
    }
    if let Some(t) = d.anchorage {
        text.push_str(&format!(
            "  anchorage per bar end, m/N       leg bending {:.3e}, leg shear {:.3e}, sole bending {:.3e}, plate under the sole {:.3e}: k_anchor {:.4e} N/m\n",
            t.leg_bending_m_n, t.leg_shear_m_n, t.sole_bending_m_n, t.plate_local_m_n, t.stiffness_n_m
        ));
    }
    emit(out, &text)
}
