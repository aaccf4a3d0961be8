//! The anchorage compliance of a bar end from the geometry of its support (`[bars.anchorage]`):
//! a T-shaped support whose sole is screwed to the carbody and whose leg holds the bar end at
//! the bar axis. The bar force `F` along the bar, acting at the bar axis, deflects the bar end
//! by `c·F` with four compliances in series (`docs/anchorage.md` gives the derivations):
//!
//! - **leg bending**, a cantilever of height `h` (sole to bar axis) clamped in the sole:
//!   `c_lb = h³/(3·E_s·I_l)`, `I_l = b_l·t_l³/12` (Euler–Bernoulli; Roark's Formulas, table 8.1
//!   case 1a);
//! - **leg shear**: `c_ls = h/(κ·G_s·A_l)`, `κ = 5/6` (rectangle), `A_l = b_l·t_l`,
//!   `G_s = E_s/(2(1 + ν_s))` (Timoshenko beam);
//! - **sole bending**: the leg's moment `F·h_s` (`h_s = h + t_sole/2`, to the sole's mid-plane)
//!   acts at the middle of the sole, a strip of width `b_sole` clamped at the two fastener lines
//!   a pitch `p` apart: its rotation is `M·p/(16·E_s·I_sole)` (clamped–clamped beam under a central
//!   couple, Roark table 8.1 case 3e), `I_sole = b_sole·t_sole³/12`; at the lever `h_s`:
//!   `c_sb = h_s²·p/(16·E_s·I_sole)`;
//! - **local plate deformation** under the sole: the carbody plate (thickness `t_p`, modulus
//!   `E_p`, Poisson `ν_p`) takes the moment `F·e` (`e` the bar offset from the plate's neutral
//!   plane) through the sole's footprint, modelled as a rigid disc of the footprint's area
//!   (`a = √(b_sole·l_sole/π)`) in an annular plate clamped at `b = w_p/2` (half the plate's
//!   width: beyond it the free-edged plate carries the moment as the beam the carbody model
//!   already is). Kirchhoff plate, `cos φ` solution of the biharmonic equation:
//!   `θ = M/(4πD)·[ln(b/a) − (b² − a²)/(b² + a²)]`, `D = E_p t_p³/(12(1 − ν_p²))`
//!   (Timoshenko & Woinowsky-Krieger, *Theory of Plates and Shells*, §19, rigid insert under a
//!   couple), at the lever `e`: `c_pl = e²·θ/M`.
//!
//! `k_anchor = 1/(c_lb + c_ls + c_sb + c_pl)` per bar end, in series with the bar.

use serde::Serialize;

/// The support's geometry and materials (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnchorageGeometry {
    /// Leg height from the sole's lower face to the bar axis `h`, m.
    pub leg_height_m: f64,
    /// Leg thickness along the bar `t_l`, m.
    pub leg_thickness_m: f64,
    /// Leg width across the bar `b_l`, m.
    pub leg_width_m: f64,
    /// Sole length along the bar `l_sole`, m.
    pub sole_length_m: f64,
    /// Sole width across the bar `b_sole`, m.
    pub sole_width_m: f64,
    /// Sole thickness `t_sole`, m.
    pub sole_thickness_m: f64,
    /// Distance between the fastener lines along the bar `p`, m.
    pub fastener_pitch_m: f64,
    /// Young's modulus of the support, Pa.
    pub support_modulus_pa: f64,
    /// Poisson ratio of the support.
    pub support_poisson: f64,
    /// Carbody plate thickness under the sole `t_p`, m.
    pub plate_thickness_m: f64,
    /// Carbody plate modulus `E_p`, Pa.
    pub plate_modulus_pa: f64,
    /// Carbody plate Poisson ratio `ν_p`.
    pub plate_poisson: f64,
    /// Width of the carbody plate `w_p`, m.
    pub plate_width_m: f64,
    /// Offset of the bar axis from the plate's neutral plane `e`, m.
    pub offset_m: f64,
}

/// The compliance terms at the bar axis, per bar end, m/N.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AnchorageTerms {
    /// Leg bending.
    pub leg_bending_m_n: f64,
    /// Leg shear.
    pub leg_shear_m_n: f64,
    /// Sole bending between the fasteners.
    pub sole_bending_m_n: f64,
    /// Local deformation of the carbody plate under the sole.
    pub plate_local_m_n: f64,
    /// Sum of the terms.
    pub total_m_n: f64,
    /// `1/total`, N/m.
    pub stiffness_n_m: f64,
}

/// Shear coefficient of a rectangular section.
pub const RECTANGLE_SHEAR_COEFFICIENT: f64 = 5.0 / 6.0;

/// The four compliance terms of a support.
pub fn compliance(g: &AnchorageGeometry) -> AnchorageTerms {
    let h = g.leg_height_m;
    let es = g.support_modulus_pa;
    let gs = es / (2.0 * (1.0 + g.support_poisson));
    let i_leg = g.leg_width_m * g.leg_thickness_m.powi(3) / 12.0;
    let a_leg = g.leg_width_m * g.leg_thickness_m;
    let leg_bending = h.powi(3) / (3.0 * es * i_leg);
    let leg_shear = h / (RECTANGLE_SHEAR_COEFFICIENT * gs * a_leg);
    let hs = h + g.sole_thickness_m / 2.0;
    let i_sole = g.sole_width_m * g.sole_thickness_m.powi(3) / 12.0;
    let sole_bending = hs * hs * g.fastener_pitch_m / (16.0 * es * i_sole);
    let d =
        g.plate_modulus_pa * g.plate_thickness_m.powi(3) / (12.0 * (1.0 - g.plate_poisson.powi(2)));
    let a = (g.sole_width_m * g.sole_length_m / std::f64::consts::PI).sqrt();
    let b = g.plate_width_m / 2.0;
    let plate_local = if b > a {
        let bracket = (b / a).ln() - (b * b - a * a) / (b * b + a * a);
        g.offset_m.powi(2) * bracket / (4.0 * std::f64::consts::PI * d)
    } else {
        0.0
    };
    let total = leg_bending + leg_shear + sole_bending + plate_local;
    AnchorageTerms {
        leg_bending_m_n: leg_bending,
        leg_shear_m_n: leg_shear,
        sole_bending_m_n: sole_bending,
        plate_local_m_n: plate_local,
        total_m_n: total,
        stiffness_n_m: 1.0 / total,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The demonstrator's support (`vehicles/demonstrator.toml`): each term against its formula
    /// evaluated by hand (1e-3: rounding of the hand values).
    #[test]
    fn demonstrator_terms_match_hand_values() {
        let g = AnchorageGeometry {
            leg_height_m: 0.047,
            leg_thickness_m: 0.015,
            leg_width_m: 0.08,
            sole_length_m: 0.08,
            sole_width_m: 0.08,
            sole_thickness_m: 0.006,
            fastener_pitch_m: 0.05,
            support_modulus_pa: 210e9,
            support_poisson: 0.3,
            plate_thickness_m: 0.014,
            plate_modulus_pa: 70e9,
            plate_poisson: 0.33,
            plate_width_m: 0.4,
            offset_m: 0.06,
        };
        let t = compliance(&g);
        // 0.047³/(3·210e9·2.25e-8) = 7.324e-9
        assert!((t.leg_bending_m_n / 7.324e-9 - 1.0).abs() < 1e-3, "{t:?}");
        // 0.047/(5/6 · 80.77e9 · 1.2e-3) = 5.820e-10
        assert!((t.leg_shear_m_n / 5.820e-10 - 1.0).abs() < 1e-3, "{t:?}");
        // 0.050²·0.05/(16·210e9·1.44e-9) = 2.583e-8
        assert!((t.sole_bending_m_n / 2.583e-8 - 1.0).abs() < 1e-3, "{t:?}");
        // a = 0.04514, b = 0.2: bracket 0.5856; D = 17 963 N·m; 0.0036·0.5856/(4π·17963) = 9.339e-9
        assert!((t.plate_local_m_n / 9.339e-9 - 1.0).abs() < 2e-3, "{t:?}");
        assert!((t.stiffness_n_m * t.total_m_n - 1.0).abs() < 1e-12);
    }
}
