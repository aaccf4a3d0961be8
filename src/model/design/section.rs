//! Sizing the bar *section* with its mass: the diameter `d` is the variable, and at every
//! evaluation the bars are rebuilt by [`BarParams::sized`] (axial stiffness `E·A(d)/L` in
//! series with the anchorages, `1/k_eff = 1/k_bar + 2/k_anchor`; mass `count·ρ·A(d)·L` lumped
//! at the anchors or distributed on the bar beams; bar beams' `count·E·I(d)`), and the first
//! symmetric bending frequency is taken from the full coupled model.
//!
//! Why the frequency need not rise for ever: the stiffness a bar adds saturates (rigid bars,
//! or `k_eff → k_anchor/2` on elastic anchorages) while its mass grows as `d²` without bound, so
//! `f(d)` rises from the bare carbody (`d` = 0), peaks at a finite diameter and falls again. The
//! reachable range is `[f(d_min), f_peak]`.
//!
//! Search. The diameters are scanned on a geometric grid from `d_cap/1000` to `d_cap`, the
//! diameter whose bars weigh as much as the carbody (a bound no design reaches); the sizing takes
//! the first grid interval that crosses the target and bisects it (on the rising branch, so the
//! diameter found grows monotonically with the target); the peak is refined by golden-section
//! search around the best grid point (the branch is unimodal there).

use super::{BarDesign, Evaluations, FREQUENCY_TOLERANCE, carbody_mass_kg, massless_at};
use crate::error::{Invalid, Result};
use crate::model::params::{BarParams, VehicleParams};
use crate::numeric::golden::golden_max;

/// Points of the diameter grid.
const GRID: usize = 48;
/// Ratio of the largest to the smallest grid diameter.
const GRID_SPAN: f64 = 1000.0;

/// The frequencies a section family reaches on the model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SectionReach {
    /// Smallest diameter of the family (0 solid, `2t` tube), m.
    pub min_diameter_m: f64,
    /// First bending frequency at the smallest diameter, Hz.
    pub min_hz: f64,
    /// Diameter of the highest frequency, m.
    pub peak_diameter_m: f64,
    /// The highest first bending frequency bars of this section reach, Hz.
    pub peak_hz: f64,
    /// Mass of one bar at the peak, kg.
    pub peak_bar_mass_kg: f64,
    /// Whether the peak lies at the grid's upper bound (bars as heavy as the carbody).
    pub at_bound: bool,
}

/// The first bending frequency (Hz) with the bars of `p` resized to diameter `d` (m).
pub fn frequency_at(ev: &Evaluations, p: &VehicleParams, bars: &BarParams, d: f64) -> Result<f64> {
    let mut q = p.clone();
    let b = bars.sized(d);
    let k = b.effective_stiffness_n_m;
    q.bars = Some(b);
    ev.first_bending_at(&q, k)
}

fn bars_of(p: &VehicleParams) -> Result<&BarParams> {
    p.bars.as_ref().ok_or_else(|| crate::Error::Numerical {
        what: "section sizing without bars".into(),
    })
}

/// The grid diameters, ascending, and the smallest of the family.
fn grid(p: &VehicleParams, bars: &BarParams) -> Result<(f64, Vec<f64>)> {
    let rho = bars.section.density_kg_m3.unwrap_or(0.0);
    let span = bars.x2_m - bars.x1_m;
    let area = carbody_mass_kg(p)? / (f64::from(bars.count) * rho * span);
    let d_cap = bars.section.diameter_for_area(area);
    let d_min = bars.section.min_diameter_m();
    let d0 = (d_cap / GRID_SPAN).max(d_min * 1.001);
    let ratio = (d_cap / d0).powf(1.0 / (GRID - 1) as f64);
    Ok((
        d_min,
        (0..GRID).map(|i| d0 * ratio.powi(i as i32)).collect(),
    ))
}

/// The range a section family reaches on the model of `p` (scan and golden-section peak).
pub fn section_reach(p: &VehicleParams) -> Result<SectionReach> {
    reach(&Evaluations::new(), p)
}

/// [`section_reach`] with the evaluations already made in `ev`.
fn reach(ev: &Evaluations, p: &VehicleParams) -> Result<SectionReach> {
    let bars = bars_of(p)?;
    let (d_min, ds) = grid(p, bars)?;
    let min_hz = frequency_at(ev, p, bars, d_min)?;
    let fs: Vec<f64> = ds
        .iter()
        .map(|&d| frequency_at(ev, p, bars, d))
        .collect::<Result<_>>()?;
    let best = (0..fs.len()).fold(0, |b, i| if fs[i] > fs[b] { i } else { b });
    let at_bound = best + 1 == ds.len();
    let (peak_diameter_m, peak_hz) = if at_bound {
        (ds[best], fs[best])
    } else {
        let lo = if best == 0 { d_min } else { ds[best - 1] };
        golden_max(|d| frequency_at(ev, p, bars, d), lo, ds[best + 1], 1e-7)?.best
    };
    let (peak_diameter_m, peak_hz) = if fs[best] > peak_hz {
        (ds[best], fs[best])
    } else {
        (peak_diameter_m, peak_hz)
    };
    Ok(SectionReach {
        min_diameter_m: d_min,
        min_hz,
        peak_diameter_m,
        peak_hz,
        peak_bar_mass_kg: bars.sized(peak_diameter_m).bar_mass_kg / f64::from(bars.count),
        at_bound,
    })
}

/// The bracket `[d_lo, d_hi]` crossing `target_hz` on the rising branch (with its frequencies),
/// or the target refused with the limit named (the scan stops at the first crossing).
pub(super) fn bracket(
    ev: &Evaluations,
    p: &VehicleParams,
    target_hz: f64,
    source: &str,
    field: &str,
) -> Result<(f64, f64, f64, f64, usize)> {
    let bad =
        |rule: String| -> crate::Error { Invalid::new(source, field, target_hz, rule).into() };
    if !(target_hz.is_finite() && target_hz > 0.0) {
        return Err(bad("must be a finite frequency > 0 Hz".into()));
    }
    let bars = bars_of(p)?;
    let (d_min, ds) = grid(p, bars)?;
    let f_min = frequency_at(ev, p, bars, d_min)?;
    let mut evaluations = 1;
    if target_hz < f_min * (1.0 - FREQUENCY_TOLERANCE) {
        return Err(bad(format!(
            "target is below the {f_min:.4} Hz of the carbody with the thinnest bars of this section (diameter {:.1} mm)",
            d_min * 1e3
        )));
    }
    let (mut d_lo, mut f_lo) = (d_min, f_min);
    for &d in &ds {
        let f = frequency_at(ev, p, bars, d)?;
        evaluations += 1;
        if f >= target_hz {
            return Ok((d_lo, f_lo, d, f, evaluations));
        }
        if f < f_lo {
            break; // past the peak, below the target: refused below with the peak named
        }
        (d_lo, f_lo) = (d, f);
    }
    let reach = reach(ev, p)?;
    if target_hz <= reach.peak_hz * (1.0 + FREQUENCY_TOLERANCE) {
        // Within the bisection's tolerance of the peak.
        return Ok((
            reach.peak_diameter_m,
            reach.peak_hz,
            reach.peak_diameter_m,
            reach.peak_hz,
            evaluations,
        ));
    }
    let rigid = massless_at(ev, p, bars.max_effective_stiffness())?;
    Err(bad(format!(
        "target is above the {:.4} Hz that bars of this section reach at most (diameter {:.1} mm, {:.1} kg per bar{}; a heavier bar lowers the frequency again); massless rigid bars on these anchorages would reach {rigid:.4} Hz",
        reach.peak_hz,
        reach.peak_diameter_m * 1e3,
        reach.peak_bar_mass_kg,
        if reach.at_bound {
            ", bars as heavy as the carbody"
        } else {
            ""
        }
    )))
}

/// Sizes the bars' section of `p` (diameter, with its mass) for `target_hz`.
pub(super) fn size_section(
    ev: &Evaluations,
    p: &VehicleParams,
    target_hz: f64,
    source: &str,
    field: &str,
) -> Result<BarDesign> {
    let bars = bars_of(p)?;
    let (mut lo, mut f_lo, mut hi, mut f_hi, mut evaluations) =
        bracket(ev, p, target_hz, source, field)?;
    let (mut d, mut f) = if (f_hi - target_hz).abs() <= (target_hz - f_lo).abs() {
        (hi, f_hi)
    } else {
        (lo, f_lo)
    };
    while (f - target_hz).abs() > FREQUENCY_TOLERANCE * target_hz && evaluations < 200 {
        d = 0.5 * (lo + hi);
        f = frequency_at(ev, p, bars, d)?;
        evaluations += 1;
        if f < target_hz {
            (lo, f_lo) = (d, f);
        } else {
            (hi, f_hi) = (d, f);
        }
    }
    let _ = (f_lo, f_hi);
    let sized = bars.sized(d);
    let k_eff = sized.effective_stiffness_n_m;
    let count = f64::from(bars.count);
    let zero_stiffness_hz = frequency_at(ev, p, bars, bars.section.min_diameter_m())?;
    let limit_hz = massless_at(ev, p, bars.max_effective_stiffness())?;
    let massless_hz = massless_at(ev, p, k_eff)?;
    Ok(BarDesign {
        target_hz,
        achieved_hz: f,
        effective_stiffness_n_m: k_eff,
        axial_stiffness_n_m: Some(
            bars.youngs_modulus_pa * sized.section.area_at(d) / (bars.x2_m - bars.x1_m),
        ),
        diameter_m: Some(d),
        youngs_modulus_pa: bars.youngs_modulus_pa,
        zero_stiffness_hz,
        limit_hz,
        evaluations,
        anchorage: bars.anchorage,
        bar_mass_per_bar_kg: sized.bar_mass_kg / count,
        bar_mass_total_kg: sized.bar_mass_kg,
        carbody_mass_kg: carbody_mass_kg(p)?,
        massless_hz,
        mass_consistent: true,
        bars: sized,
    })
}
