//! The anchorage compliance of a bar end from the geometry of its support (`[bars.anchorage]`):
//! a T-shaped support whose sole is screwed to the carbody and whose leg holds the bar end at
//! the bar axis. The bar force `F` along the bar, acting at the bar axis, deflects the bar end
//! by `c·F` with four compliances in series (`docs/anchorage.md` gives the derivations):
//!
//! - **leg bending**, a cantilever plate of height `h` (sole to bar axis) clamped along its root:
//!   `c_lb = h³/(3·E_s'·I_l)`, `I_l = b_l·t_l³/12`, `E_s' = E_s/(1 − ν_s²)` (the root clamp
//!   forbids anticlastic curvature: cylindrical bending; Roark's Formulas, table 8.1 case 1a);
//! - **leg shear**: `c_ls = h/(κ·G_s·A_l)`, `κ = 5/6` (rectangle), `A_l = b_l·t_l`,
//!   `G_s = E_s/(2(1 + ν_s))` (Timoshenko beam);
//! - **sole bending**: the leg's moment `F·h_s` (`h_s = h + t_sole/2`, to the sole's mid-plane)
//!   acts on the sole, a plate strip of width `b_sole` clamped at the two fastener lines a pitch
//!   `p` apart, through the leg's root (a rigid segment of length `t_l` in the middle): rotation
//!   from [`insert_rotation`] (Timoshenko halves, `E_s'`, `κGA`); `c_sb = h_s²·θ/M`;
//! - **local plate deformation** under the sole: the carbody plate (thickness `t_p`, modulus
//!   `E_p`, Poisson `ν_p`) takes the moment `F·e` (`e` the bar offset from the plate's neutral
//!   plane) through the sole's footprint, modelled as a rigid disc of the footprint's area
//!   (`a = √(b_sole·l_sole/π)`) in an annular plate clamped at `b = w_p/2` (half the plate's
//!   width: beyond it the free-edged plate carries the moment as the beam the carbody model
//!   already is). Kirchhoff plate, `cos φ` solution of the biharmonic equation:
//!   `θ = M/(4πD)·[ln(b/a) − (b² − a²)/(b² + a²)]`, `D = E_p t_p³/(12(1 − ν_p²))`
//!   (Timoshenko & Woinowsky-Krieger, *Theory of Plates and Shells*, §19, rigid insert under a
//!   couple), less the rotation a beam of the same stiffness `D·w_p` clamped at `±b` with the
//!   sole as a rigid segment would have ([`insert_rotation`]) — that part is the carbody beam's
//!   own bending, already in the model; at the lever `e`: `c_pl = e²·(θ_plate − θ_beam)/M`.
//!
//! `k_anchor = 1/(c_lb + c_ls + c_sb + c_pl)` per bar end, in series with the bar.

use serde::Serialize;

use super::beam::section_element;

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
    // Leg and sole are plates clamped along their whole width (b ≫ t): the clamp forbids the
    // anticlastic curvature, so they bend cylindrically with the plate modulus E/(1 − ν²).
    let es_plate = es / (1.0 - g.support_poisson.powi(2));
    let i_leg = g.leg_width_m * g.leg_thickness_m.powi(3) / 12.0;
    let a_leg = g.leg_width_m * g.leg_thickness_m;
    let leg_bending = h.powi(3) / (3.0 * es_plate * i_leg);
    let leg_shear = h / (RECTANGLE_SHEAR_COEFFICIENT * gs * a_leg);
    let hs = h + g.sole_thickness_m / 2.0;
    let i_sole = g.sole_width_m * g.sole_thickness_m.powi(3) / 12.0;
    let a_sole = g.sole_width_m * g.sole_thickness_m;
    let sole_bending = hs
        * hs
        * insert_rotation(
            es_plate * i_sole,
            Some(RECTANGLE_SHEAR_COEFFICIENT * gs * a_sole),
            g.fastener_pitch_m,
            g.leg_thickness_m.min(g.fastener_pitch_m),
        );
    let d =
        g.plate_modulus_pa * g.plate_thickness_m.powi(3) / (12.0 * (1.0 - g.plate_poisson.powi(2)));
    let a = (g.sole_width_m * g.sole_length_m / std::f64::consts::PI).sqrt();
    let b = g.plate_width_m / 2.0;
    let plate_local = if b > a {
        let bracket = (b / a).ln() - (b * b - a * a) / (b * b + a * a);
        let annulus = bracket / (4.0 * std::f64::consts::PI * d);
        // Less what the carbody beam already has over the same region: a strip of the plate's
        // width and stiffness D, clamped at ±b, with the sole as a rigid central segment.
        let beam = insert_rotation(
            d * g.plate_width_m,
            None,
            2.0 * b,
            g.sole_length_m.min(2.0 * b),
        );
        g.offset_m.powi(2) * (annulus - beam).max(0.0)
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

/// Rotation per unit couple (rad/(N·m)) of a rigid central segment of length `c` in a beam of
/// span `span` clamped at both ends (bending stiffness `ei`, shear stiffness `kga` or
/// Euler–Bernoulli). Each flexible half (length `a = (span − c)/2`) is one exact Timoshenko
/// element (`beam::section_element`) clamped at its far end and driven at its near end by the
/// segment's rotation `θ` and displacement `θ·c/2`; the couple balances both halves' end moments
/// and shear forces: `M = 2·[k_θθ θ + k_θw θc/2 + (k_wθ θ + k_ww θc/2)·c/2]`. With `c → 0` and no
/// shear it is `span/(16 EI)`.
pub fn insert_rotation(ei: f64, kga: Option<f64>, span: f64, c: f64) -> f64 {
    let a = (span - c) / 2.0;
    let (k, _) = section_element(a, ei, kga, 0.0, 0.0);
    // Near-end DOFs (w1, θ1); the far end (w2, θ2) is clamped.
    let (kww, kwt, ktt) = (k[(0, 0)], k[(0, 1)], k[(1, 1)]);
    let d = c / 2.0;
    let per_theta = 2.0 * (ktt + kwt * d + (kwt + kww * d) * d);
    1.0 / per_theta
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
        // 0.047³/(3·230.77e9·2.25e-8) = 6.665e-9 (plate modulus 210e9/(1 − 0.09))
        assert!((t.leg_bending_m_n / 6.665e-9 - 1.0).abs() < 1e-3, "{t:?}");
        // 0.047/(5/6 · 80.77e9 · 1.2e-3) = 5.819e-10
        assert!((t.leg_shear_m_n / 5.819e-10 - 1.0).abs() < 1e-3, "{t:?}");
        // Timoshenko halves a = 17.5 mm, EI = 332.3 N·m², κGA = 3.23e7 N, rigid 15 mm segment:
        // 0.050² · 3.144e-6 = 7.860e-9
        assert!((t.sole_bending_m_n / 7.860e-9 - 1.0).abs() < 1e-3, "{t:?}");
        // a = 0.04514, b = 0.2: annulus 2.594e-6, beam strip 1.437e-6 rad/(N·m); ·0.0036 = 4.167e-9
        assert!((t.plate_local_m_n / 4.167e-9 - 1.0).abs() < 1e-3, "{t:?}");
        // The rigid-insert rotation reduces to span/(16 EI) for a point couple on a slender beam.
        assert!((insert_rotation(2.0, None, 3.0, 0.0) - 3.0 / 32.0).abs() < 1e-12);
        assert!((t.stiffness_n_m * t.total_m_n - 1.0).abs() < 1e-12);
    }
}
