//! The bar system's parameters.

use super::check::Check;
use super::{BarBeam, BarParams, DEFAULT_BAR_ELEMENTS, STEEL_YOUNGS_MODULUS_PA};
use crate::error::Result;
use crate::model::anchorage::{AnchorageGeometry, compliance};
use crate::model::spec::BarsSpec;

pub(super) fn bar_params(
    b: &BarsSpec,
    prefix: &str,
    length: f64,
    check: &Check<'_>,
) -> Result<BarParams> {
    let f = |name: &str| format!("{prefix}.{name}");
    check.count(&f("count"), b.count as usize, 1, 100)?;
    let x1 = check.on_body(&f("x1_m"), b.x1_m, length)?;
    let x2 = check.on_body(&f("x2_m"), b.x2_m, length)?;
    if x1 >= x2 {
        return Err(check
            .err(&f("x2_m"), x2, &format!("must be > x1_m = {x1}"))
            .into());
    }
    let span = x2 - x1;
    let offset = check.positive(&f("offset_m"), b.offset_m)?;
    let youngs = check.opt_positive(&f("youngs_modulus_pa"), b.youngs_modulus_pa)?;
    let diameter = check.opt_positive(&f("diameter_m"), b.diameter_m)?;
    let axial = check.opt_positive(&f("axial_stiffness_n_m"), b.axial_stiffness_n_m)?;
    let target = check.opt_positive(&f("target_bending_hz"), b.target_bending_hz)?;
    let given = check.opt_positive(&f("anchor_stiffness_n_m"), b.anchor_stiffness_n_m)?;
    let anchorage = match &b.anchorage {
        None => None,
        Some(a) => {
            if given.is_some() {
                return Err(check
                    .err(
                        &f("anchorage"),
                        "[anchorage]",
                        "give anchor_stiffness_n_m or [anchorage], not both",
                    )
                    .into());
            }
            let g = |name: &str, v: f64| check.positive(&f(&format!("anchorage.{name}")), v);
            let poisson = |name: &str, v: Option<f64>| -> Result<f64> {
                let v = v.unwrap_or(0.3);
                if !(v.is_finite() && (0.0..0.5).contains(&v)) {
                    return Err(check
                        .err(&f(&format!("anchorage.{name}")), v, "must be in [0, 0.5)")
                        .into());
                }
                Ok(v)
            };
            let geometry = AnchorageGeometry {
                leg_height_m: g("leg_height_m", a.leg_height_m)?,
                leg_thickness_m: g("leg_thickness_m", a.leg_thickness_m)?,
                leg_width_m: g("leg_width_m", a.leg_width_m)?,
                sole_length_m: g("sole_length_m", a.sole_length_m)?,
                sole_width_m: g("sole_width_m", a.sole_width_m)?,
                sole_thickness_m: g("sole_thickness_m", a.sole_thickness_m)?,
                fastener_pitch_m: g("fastener_pitch_m", a.fastener_pitch_m)?,
                support_modulus_pa: g(
                    "support_modulus_pa",
                    a.support_modulus_pa.unwrap_or(STEEL_YOUNGS_MODULUS_PA),
                )?,
                support_poisson: poisson("support_poisson", a.support_poisson)?,
                plate_thickness_m: g("plate_thickness_m", a.plate_thickness_m)?,
                plate_modulus_pa: g("plate_modulus_pa", a.plate_modulus_pa)?,
                plate_poisson: poisson("plate_poisson", a.plate_poisson)?,
                plate_width_m: g("plate_width_m", a.plate_width_m)?,
                offset_m: offset,
            };
            Some(compliance(&geometry))
        }
    };
    let anchor = given
        .or(anchorage.map(|t| t.stiffness_n_m))
        .unwrap_or(f64::INFINITY);
    let density = check.opt_positive(&f("density_kg_m3"), b.density_kg_m3)?;
    let system_mass = b
        .system_mass_kg
        .map(|m| check.non_negative(&f("system_mass_kg"), m))
        .transpose()?;
    let loss_factor = check.non_negative(&f("loss_factor"), b.loss_factor.unwrap_or(0.0))?;
    if target.is_some() && axial.is_some() {
        return Err(check
            .err(
                &f("target_bending_hz"),
                target.unwrap_or(0.0),
                "give target_bending_hz or axial_stiffness_n_m, not both",
            )
            .into());
    }
    if diameter.is_some() && youngs.is_none() {
        return Err(check
            .err(&f("youngs_modulus_pa"), "missing", "needed with diameter_m")
            .into());
    }
    let area = diameter.map(|d| std::f64::consts::PI * d * d / 4.0);
    let k_bar = match (axial, area, youngs) {
        (Some(k), _, _) => Some(k),
        (None, Some(a), Some(e)) => Some(e * a / span),
        _ => None,
    };
    if k_bar.is_none() && target.is_none() {
        return Err(check.err(prefix, "[bars]", "size the bars: give diameter_m (with youngs_modulus_pa), axial_stiffness_n_m or target_bending_hz").into());
    }
    let bar_mass = match (area, density) {
        (Some(a), Some(rho)) => f64::from(b.count) * rho * a * span,
        _ => 0.0,
    };
    let beam = match &b.beam {
        None => None,
        Some(bs) => {
            let (Some(a), Some(e), Some(rho), Some(d)) = (area, youngs, density, diameter) else {
                return Err(check
                    .err(
                        &f("beam"),
                        "[beam]",
                        "a bar beam needs diameter_m, youngs_modulus_pa and density_kg_m3",
                    )
                    .into());
            };
            let elements = bs.elements.unwrap_or(DEFAULT_BAR_ELEMENTS);
            check.count(
                &f("beam.elements"),
                elements,
                2,
                super::check::MAX_BAR_ELEMENTS,
            )?;
            let i = std::f64::consts::PI * d.powi(4) / 64.0;
            Some(BarBeam {
                elements,
                bending_stiffness_n_m2: f64::from(b.count) * e * i,
                mass_per_length_kg_m: f64::from(b.count) * rho * a,
            })
        }
    };
    // Mass lumped at each anchor section: the supports (system mass less the bars) and, unless
    // the bars are beams carrying their own distributed mass, half the bars' mass.
    let anchor_mass = match system_mass {
        Some(total) => {
            if total < bar_mass {
                return Err(check
                    .err(
                        &f("system_mass_kg"),
                        total,
                        &format!("must be >= the bars' own mass {bar_mass:.4} kg"),
                    )
                    .into());
            }
            if beam.is_some() {
                (total - bar_mass) / 2.0
            } else {
                total / 2.0
            }
        }
        None => {
            if beam.is_some() {
                0.0
            } else {
                bar_mass / 2.0
            }
        }
    };
    Ok(BarParams {
        count: b.count,
        x1_m: x1,
        x2_m: x2,
        offset_m: offset,
        effective_stiffness_n_m: k_bar
            .map(|k| BarParams::series(k, anchor))
            .unwrap_or(f64::NAN),
        target_bending_hz: target,
        anchor_stiffness_n_m: anchor,
        anchorage,
        youngs_modulus_pa: youngs.unwrap_or(STEEL_YOUNGS_MODULUS_PA),
        bar_mass_kg: bar_mass,
        anchor_mass_kg: anchor_mass,
        loss_factor,
        beam,
    })
}
