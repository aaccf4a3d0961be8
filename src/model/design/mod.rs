//! Bar design: the effective axial stiffness per bar (and the bar's section) that puts the
//! first symmetric bending frequency of the coupled system at a target, by bisection on the
//! model.
//!
//! - Massless bars (no `density_kg_m3`): the frequency depends on the effective stiffness
//!   alone and rises monotonically with it toward the limit of rigid bars at the given geometry
//!   (rigid anchors: `θ(x1) = θ(x2)`; elastic anchors: `k_eff = k_a/2`); the bisection runs on
//!   the stiffness and the diameter is reported.
//! - Bars of a material (`density_kg_m3`): the *section* is sized ([`section`]): the diameter is
//!   the variable, and the axial stiffness `E·A/L` (in series with the anchorages), the mass
//!   `ρ·A·L` and the bending `E·I` of bar beams all follow it in every evaluation of the model.

use std::path::Path;

mod memo;
mod section;

pub use memo::Evaluations;
pub use section::{SectionReach, section_reach};

use super::params::{self, BarParams, CarbodyParams, VehicleParams};
use super::vehicle::{read_spec, support_points};
use crate::error::{Invalid, Result};

/// Relative tolerance of the bisection on the frequency (0.01 %, inside the 0.1 % asked).
pub const FREQUENCY_TOLERANCE: f64 = 1e-4;

/// The result of a bar design.
#[derive(Debug, Clone)]
pub struct BarDesign {
    /// Target first bending frequency, Hz.
    pub target_hz: f64,
    /// First bending frequency reached, Hz.
    pub achieved_hz: f64,
    /// Effective axial stiffness per bar (bar and anchorages in series), N/m.
    pub effective_stiffness_n_m: f64,
    /// Axial stiffness of the bar alone, N/m (`None` when the anchorages cannot reach it).
    pub axial_stiffness_n_m: Option<f64>,
    /// Solid diameter of the bar, m (Young's modulus of the file, or steel).
    pub diameter_m: Option<f64>,
    /// Young's modulus used for the diameter, Pa.
    pub youngs_modulus_pa: f64,
    /// First bending frequency with bars of zero stiffness (their masses kept), Hz.
    pub zero_stiffness_hz: f64,
    /// First bending frequency with rigid bars at this geometry and anchorage, Hz.
    pub limit_hz: f64,
    /// Model evaluations of the bisection.
    pub evaluations: usize,
    /// The anchorage's compliance terms, when computed from the support's geometry.
    pub anchorage: Option<crate::model::anchorage::AnchorageTerms>,
    /// The bars as sized (section, mass, stiffness).
    pub bars: BarParams,
    /// Mass of one bar, kg (0 for massless bars).
    pub bar_mass_per_bar_kg: f64,
    /// Mass of all bars, kg.
    pub bar_mass_total_kg: f64,
    /// Mass of the carbody without the bar system, kg.
    pub carbody_mass_kg: f64,
    /// First bending frequency at the same effective stiffness with the bars' own mass (and the
    /// bar beams) left out, Hz.
    pub massless_hz: f64,
    /// Whether the section (with its mass) was sized, rather than a massless stiffness.
    pub mass_consistent: bool,
}

/// First symmetric bending frequency (Hz) with an effective stiffness `k` per bar (N/m).
pub fn first_bending_at(p: &VehicleParams, k: f64) -> Result<f64> {
    Evaluations::new().first_bending_at(p, k)
}

/// The bracket of a bar sizing: the frequencies with bars of zero stiffness and with rigid bars,
/// and the stiffness scale of the bisection.
struct Bracket {
    k_ref: f64,
    u_max: f64,
    f_lo: f64,
    f_hi: f64,
}

impl Bracket {
    fn k_of(&self, u: f64) -> f64 {
        if u >= 1.0 {
            f64::INFINITY
        } else {
            self.k_ref * u / (1.0 - u)
        }
    }
}

/// Checks that `target_hz` can be reached by sizing the bars of `p` (between the first bending
/// frequency with bars of zero stiffness and with rigid bars); two model builds (found in `ev`
/// when another variant made them), no bisection.
pub fn check_reachable(
    ev: &Evaluations,
    p: &VehicleParams,
    target_hz: f64,
    source: &str,
    field: &str,
) -> Result<()> {
    if has_mass(p) {
        return section::bracket(ev, p, target_hz, source, field).map(|_| ());
    }
    bracket(ev, p, target_hz, source, field).map(|_| ())
}

/// Whether the bars of `p` are a section of a material (sized with their mass).
fn has_mass(p: &VehicleParams) -> bool {
    p.bars
        .as_ref()
        .is_some_and(|b| b.section.density_kg_m3.is_some())
}

/// Mass of the carbody without the bar system, kg: of the structure [`build`] assembles (the
/// same mesh, the mass its free–free modes report), without solving for modes.
///
/// [`build`]: super::vehicle::build
pub fn carbody_mass_kg(p: &VehicleParams) -> Result<f64> {
    Ok(match &p.carbody {
        CarbodyParams::Beam(b) | CarbodyParams::RigidFromBeam(b) => {
            let s = super::beam::assemble(b, None, &support_points(p));
            super::structure::rigid_modes(&s).0
        }
        CarbodyParams::Imported(ip) => {
            super::fe::imported::build(&ip.line, &ip.options, None, "carbody.fe_modes.file")?
                .mass_kg
        }
        CarbodyParams::Rigid { mass_kg, .. } => *mass_kg,
    })
}

/// First bending frequency (Hz) of `p` as given, bars' mass and bar beams left out.
fn massless_at(ev: &Evaluations, p: &VehicleParams, k: f64) -> Result<f64> {
    let mut q = p.clone();
    if let Some(b) = q.bars.as_mut() {
        b.bar_mass_kg = 0.0;
        b.beam = None;
        b.anchor_mass_kg = b.section.supports_mass_kg / 2.0;
    }
    ev.first_bending_at(&q, k)
}

fn bracket(
    ev: &Evaluations,
    p: &VehicleParams,
    target_hz: f64,
    source: &str,
    field: &str,
) -> Result<Bracket> {
    let bad = |value: f64, rule: String| -> crate::Error {
        Invalid::new(source, field, value, rule).into()
    };
    if !(target_hz.is_finite() && target_hz > 0.0) {
        return Err(bad(target_hz, "must be a finite frequency > 0 Hz".into()));
    }
    let Some(bars) = p.bars.as_ref() else {
        return Err(bad(
            target_hz,
            "the vehicle (variant) has no bars to size".into(),
        ));
    };
    // Stiffness scale: the bar coupling equal to the carbody's rotational stiffness over the span
    // (a beam's mean EI/span; for an imported carbody the inverse modal flexibility between the
    // anchors, Σ g_i²/ω_i²). It only scales the bisection variable.
    let rotational = match &p.carbody {
        CarbodyParams::Beam(beam) => {
            beam.segments
                .iter()
                .map(|s| s.bending_stiffness_n_m2 * (s.to_m - s.from_m))
                .sum::<f64>()
                / beam.length_m
                / (bars.x2_m - bars.x1_m)
        }
        CarbodyParams::Imported(ip) => {
            let m = super::fe::imported::build(&ip.line, &ip.options, None, "carbody.fe_modes")?;
            let (g2, g1) = (m.rotation_row(bars.x2_m), m.rotation_row(bars.x1_m));
            let d: f64 = (2..m.frequencies_hz.len())
                .map(|i| {
                    (g2[i] - g1[i]).powi(2) / (std::f64::consts::TAU * m.frequencies_hz[i]).powi(2)
                })
                .sum();
            1.0 / d
        }
        _ => {
            return Err(bad(
                target_hz,
                "bars can only be sized on a flexible carbody".into(),
            ));
        }
    };
    let k_ref = rotational / (bars.offset_m * bars.offset_m * f64::from(bars.count));
    let k_max = bars.max_effective_stiffness();
    let k_of = |u: f64| {
        if u >= 1.0 {
            f64::INFINITY
        } else {
            k_ref * u / (1.0 - u)
        }
    };
    let u_max = if k_max.is_finite() {
        k_max / (k_max + k_ref)
    } else {
        1.0
    };
    let f_lo = ev.first_bending_at(p, 0.0)?;
    let f_hi = ev.first_bending_at(p, k_of(u_max))?;
    let limit_text = if k_max.is_finite() {
        format!(
            "the {f_hi:.4} Hz that rigid bars on these anchorages ({:.4e} N/m per end) reach",
            bars.anchor_stiffness_n_m
        )
    } else {
        format!("the {f_hi:.4} Hz that rigid bars on rigid anchors at this geometry reach")
    };
    if target_hz > f_hi * (1.0 + FREQUENCY_TOLERANCE) {
        return Err(bad(target_hz, format!("target is above {limit_text}")));
    }
    if target_hz < f_lo * (1.0 - FREQUENCY_TOLERANCE) {
        return Err(bad(
            target_hz,
            format!("target is below the {f_lo:.4} Hz of the carbody with bars of zero stiffness"),
        ));
    }
    Ok(Bracket {
        k_ref,
        u_max,
        f_lo,
        f_hi,
    })
}

/// Sizes the bars of `p` for `target_hz`. `source` and `field` name the target in errors;
/// `ev` holds the evaluations already made on this file's models.
pub fn size_bars(
    ev: &Evaluations,
    p: &VehicleParams,
    target_hz: f64,
    source: &str,
    field: &str,
) -> Result<BarDesign> {
    if has_mass(p) {
        return section::size_section(ev, p, target_hz, source, field);
    }
    let br = bracket(ev, p, target_hz, source, field)?;
    let (u_max, f_lo, f_hi) = (br.u_max, br.f_lo, br.f_hi);
    let k_of = |u: f64| br.k_of(u);
    let bars = p.bars.as_ref().ok_or_else(|| crate::Error::Numerical {
        what: "bar sizing without bars".into(),
    })?;
    let mut evaluations = 2;
    let (mut lo, mut hi) = (0.0, u_max);
    let (mut u, mut f) = if (target_hz - f_hi).abs() <= FREQUENCY_TOLERANCE * target_hz {
        (u_max, f_hi)
    } else {
        (0.0, f_lo)
    };
    while (f - target_hz).abs() > FREQUENCY_TOLERANCE * target_hz && evaluations < 200 {
        u = 0.5 * (lo + hi);
        f = ev.first_bending_at(p, k_of(u))?;
        evaluations += 1;
        if f < target_hz { lo = u } else { hi = u }
    }
    let k_eff = k_of(u);
    let axial = bars.bar_stiffness_for(k_eff);
    let mut sized = bars.clone();
    sized.effective_stiffness_n_m = k_eff;
    sized.target_bending_hz = None;
    sized.section.diameter_m = axial
        .filter(|k| k.is_finite())
        .map(|k| bars.diameter_for(k));
    Ok(BarDesign {
        target_hz,
        achieved_hz: f,
        effective_stiffness_n_m: k_eff,
        axial_stiffness_n_m: axial,
        diameter_m: axial
            .filter(|k| k.is_finite())
            .map(|k| bars.diameter_for(k)),
        youngs_modulus_pa: bars.youngs_modulus_pa,
        zero_stiffness_hz: f_lo,
        limit_hz: f_hi,
        evaluations,
        anchorage: bars.anchorage,
        bar_mass_per_bar_kg: 0.0,
        bar_mass_total_kg: 0.0,
        carbody_mass_kg: carbody_mass_kg(p)?,
        massless_hz: f,
        mass_consistent: false,
        bars: sized,
    })
}

/// A design reports the frequency it reached: one that missed the target (the bisection ran
/// out of evaluations: the frequency is not monotonic in the stiffness, or not continuous) is
/// an error, never a reported design.
pub(super) fn check_reached(
    target_hz: f64,
    reached_hz: f64,
    evaluations: usize,
    source: &str,
    field: &str,
) -> Result<()> {
    if (reached_hz - target_hz).abs() > FREQUENCY_TOLERANCE * target_hz || !reached_hz.is_finite() {
        return Err(Invalid::new(
            source,
            field,
            target_hz,
            format!(
                "cannot be reached: after {evaluations} evaluations the first bending frequency is {reached_hz:.4} Hz, not within {} % of the target (the frequency does not vary continuously with the bar stiffness here)",
                FREQUENCY_TOLERANCE * 100.0
            ),
        )
        .into());
    }
    Ok(())
}

/// [`check_reached`] for a vehicle file's `target_bending_hz` in `variant`: the refusal names
/// the variant and says what to give instead.
pub(super) fn check_reached_at_load(
    target_hz: f64,
    reached_hz: f64,
    evaluations: usize,
    source: &str,
    variant: &str,
) -> Result<()> {
    check_reached(
        target_hz,
        reached_hz,
        evaluations,
        source,
        "bars.target_bending_hz",
    )
    .map_err(|e| match e {
        crate::Error::Invalid(mut inv) => {
            inv.rule = format!(
                "in variant `{variant}`: {}; give the bars' axial_stiffness_n_m (or their section) instead, choose another target, or change the model (mode_cutoff_hz, the mesh) and check with `railride modes`",
                inv.rule
            );
            crate::Error::Invalid(inv)
        }
        other => other,
    })
}

/// `railride design-bars`: sizes the bars of `variant` (default: the first variant with bars,
/// else the base vehicle) of the file at `path` for `target_hz`; returns the variant's name, its
/// parameters (bars unsized) and the design.
pub fn design_bars(
    path: &Path,
    variant: Option<&str>,
    target_hz: f64,
    settings: &[crate::model::paths::Setting],
) -> Result<(String, VehicleParams, BarDesign)> {
    let (chosen, _, p) = design_params(path, variant, settings)?;
    let d = size_bars(
        &Evaluations::new(),
        &p,
        target_hz,
        "options",
        "target_bending_hz",
    )?;
    check_reached(
        target_hz,
        d.achieved_hz,
        d.evaluations,
        "options",
        "target_bending_hz",
    )?;
    Ok((chosen, p, d))
}

/// The variant whose bars are designed (`variant`, else the first variant with bars, else the
/// base vehicle), the file's text and the variant's parameters (with `settings` applied) with
/// the bars unsized.
pub fn design_params(
    path: &Path,
    variant: Option<&str>,
    settings: &[crate::model::paths::Setting],
) -> Result<(String, String, VehicleParams)> {
    let (text, spec) = read_spec(path)?;
    let source = path.display().to_string();
    let chosen = match variant {
        Some(v) => v.to_string(),
        None => spec
            .variant
            .iter()
            .find(|v| v.bars.is_some() || (!v.remove_bars && spec.bars.is_some()))
            .map(|v| v.name.clone())
            .or_else(|| spec.bars.as_ref().map(|_| "base".to_string()))
            .ok_or_else(|| {
                Invalid::new(
                    source.as_str(),
                    "bars",
                    "none",
                    "the file has no bars in any variant to size",
                )
            })?,
    };
    params::resolve(&spec, Some(&chosen), &source)?;
    crate::model::paths::check_settings(&spec, &[Some(&chosen)], settings, &source)?;
    let mut p = crate::model::paths::resolve_with(&spec, Some(&chosen), settings, &source)?;
    if let Some(b) = p.bars.as_mut() {
        b.target_bending_hz = None;
    }
    Ok((chosen, text, p))
}
