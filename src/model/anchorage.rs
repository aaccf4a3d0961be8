//! The anchorage compliance of a bar end from the geometry of its support (`[bars.anchorage]`):
//! a T-shaped support whose sole is screwed to the carbody and whose leg holds the bar end at
//! the bar axis. The bar force `F` along the bar, acting at the bar axis, deflects the bar end
//! by `c·F` with four compliances in series (`docs/anchorage.md` gives the derivations):
//!
//! - **leg bending**, a cantilever plate of height `h` (sole to bar axis) clamped along its root:
//!   `c_lb = h³/(3·E_s'·I_l)`, `I_l = b_l·t_l³/12`, `E_s' = E_s/(1 − ν_s²)` (the root clamp
//!   forbids anticlastic curvature: cylindrical bending; Roark's Formulas, table 8.1 case 1a);
//! - **leg shear**: `c_ls = h/(κ·G_s·A_l)`, `κ = 5/6` (rectangle), `A_l = b_l·t_l`,
//!   `G_s = E_s/(2(1 + ν_s))` (Timoshenko beam; bending and shear split as Timoshenko splits
//!   the slope, `u' = Ω + γ`, with `Ω` the section's rotation);
//! - **sole bending**: the sole, a strip of width `b_sole` clamped at the two fastener lines a
//!   pitch `p` apart, carries the leg's force `F` at the lever `h` below its lower face; the leg's
//!   root (length `t_l`) is bonded to that face only, so the sole's sections over the root lag
//!   the root's rotation (they shear through the thickness): [`bonded_root_compliance`]
//!   (Timoshenko halves with stretching, `E_s'`, `κGA`; bending about the bonded face over the
//!   root);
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
//!   own bending, already in the model; at the lever `e`: `e²·(θ_plate − θ_beam)/M`; plus the
//!   lag of the plate's sections under the sole, which is bonded to the plate's upper face only
//!   ([`root_shear_lag_compliance`]: the sole's strip model in the plate's material, the
//!   footprint's width `b_sole`, root `l_sole`, clamped at `±b`).
//!
//! `k_anchor = 1/(c_lb + c_ls + c_sb + c_pl)` per bar end, in series with the bar.

use serde::Serialize;

use nalgebra::{Matrix3, Vector3};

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
    let sole_bending = bonded_root_compliance(&BondedStrip {
        modulus_pa: es_plate,
        shear_modulus_pa: gs,
        width_m: g.sole_width_m,
        thickness_m: g.sole_thickness_m,
        span_m: g.fastener_pitch_m,
        root_m: g.leg_thickness_m.min(g.fastener_pitch_m),
        lever_m: h,
    });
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
        // The plate under the sole is bonded to it on one face only: its sections there lag
        // the sole as the sole's own sections lag the leg's root (same strip model, the
        // plate's material, the footprint's width, clamped at ±b).
        let lag = root_shear_lag_compliance(&BondedStrip {
            modulus_pa: g.plate_modulus_pa / (1.0 - g.plate_poisson.powi(2)),
            shear_modulus_pa: g.plate_modulus_pa / (2.0 * (1.0 + g.plate_poisson)),
            width_m: g.sole_width_m,
            thickness_m: g.plate_thickness_m,
            span_m: 2.0 * b,
            root_m: g.sole_length_m.min(2.0 * b),
            lever_m: g.offset_m - g.plate_thickness_m / 2.0,
        });
        g.offset_m.powi(2) * (annulus - beam).max(0.0) + lag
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

/// A strip (the sole) clamped at both ends, with a rigid body (the leg) bonded to one face over
/// a central length: the data of [`bonded_root_compliance`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BondedStrip {
    /// Modulus of the strip in bending and stretching, Pa (`E/(1 − ν²)` for a wide strip).
    pub modulus_pa: f64,
    /// Shear modulus, Pa.
    pub shear_modulus_pa: f64,
    /// Width `b`, m.
    pub width_m: f64,
    /// Thickness `t`, m.
    pub thickness_m: f64,
    /// Span between the clamped ends `p`, m.
    pub span_m: f64,
    /// Length of the bonded root `c` (the leg's thickness), m.
    pub root_m: f64,
    /// Distance from the bonded face to the load `h`, m.
    pub lever_m: f64,
}

/// Compliance (m/N) at the load point of a rigid body bonded to one face of a clamped–clamped
/// strip over a central length `c`, for a force parallel to the strip at a distance `h` from
/// that face (the leg's bar force on the sole). The strip is a Timoshenko beam with its
/// stretching (`u = u₀ + (z − z_m)β`, shear strain `β + w'`):
/// - over the bonded root the face follows the rigid body (translation `U`, rotation `Ω`:
///   `w = −Ωx`, `u₀ − (t/2)β = U − Ωt`), the through-thickness fibres stay straight but the
///   sections may lag the body (`β ≠ Ω`, the root shears): the energy
///   `½∫[E b t³/3 · β'² + κGbt (β − Ω)²]dx` (bending about the bonded face) gives
///   `β = Ω + A cosh λx`, `λ² = κGbt/(E b t³/3)`, and `½A²·κGbt·sinh(λc)/λ` over the root;
/// - each free half (`a = (p − c)/2`) is one exact Timoshenko element and a bar, clamped at the
///   far end, driven by the root's edge (`u₀`, `w`, `β` continuous).
///
/// The energy in `(U, Ω, A)` is minimised (symmetry: both halves alike), and the compliance is
/// `δ/F` with `δ = U − Ω(t + h)`. With the root rigid through the thickness (`G → ∞`) it is the
/// rigid central segment of [`insert_rotation`] with the load's lever to the mid-plane, plus
/// the halves' stretch.
pub fn bonded_root_compliance(s: &BondedStrip) -> f64 {
    strip_compliance(s, false)
}

/// The part of [`bonded_root_compliance`] that comes from the root's sections lagging the
/// bonded body (the root's shear through the thickness): the compliance less that of the same
/// strip with the root rigid through its thickness (`A = 0`), m/N.
pub fn root_shear_lag_compliance(s: &BondedStrip) -> f64 {
    strip_compliance(s, false) - strip_compliance(s, true)
}

fn strip_compliance(s: &BondedStrip, rigid_root: bool) -> f64 {
    let (e, t, b) = (s.modulus_pa, s.thickness_m, s.width_m);
    let kga = RECTANGLE_SHEAR_COEFFICIENT * s.shear_modulus_pa * b * t;
    let ei_face = e * b * t.powi(3) / 3.0;
    let lambda = (kga / ei_face).sqrt();
    let c = s.root_m / 2.0;
    let a = (s.span_m - s.root_m) / 2.0;
    let (k, _) = section_element(a, e * b * t.powi(3) / 12.0, Some(kga), 0.0, 0.0);
    let ea = e * b * t / a;
    // The near end of a half, DOFs (u₀, w, θ = −β) in terms of r = (U, Ω, A):
    let ch = (lambda * c).cosh();
    let tr = Matrix3::new(
        1.0,
        -t + t / 2.0,
        t / 2.0 * ch,
        0.0,
        -c,
        0.0,
        0.0,
        -1.0,
        -ch,
    );
    let kh = Matrix3::new(
        ea,
        0.0,
        0.0,
        0.0,
        k[(0, 0)],
        k[(0, 1)],
        0.0,
        k[(1, 0)],
        k[(1, 1)],
    );
    let mut kt = 2.0 * tr.transpose() * kh * tr;
    kt[(2, 2)] += kga * (2.0 * lambda * c).sinh() / lambda;
    let mut f = Vector3::new(1.0, -(t + s.lever_m), 0.0);
    if rigid_root {
        // A = 0: a unit diagonal keeps the system regular and A at zero.
        kt.row_mut(2).fill(0.0);
        kt.column_mut(2).fill(0.0);
        kt[(2, 2)] = 1.0;
        f[2] = 0.0;
    }
    match kt.cholesky() {
        Some(ch) => f.dot(&ch.solve(&f)),
        None => f64::INFINITY,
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
        // Bonded root, by a second method: the same strip as 1600 linear Timoshenko-and-bar
        // elements with the root's nodes tied to the rigid body by Lagrange multipliers
        // (numpy, converged to 1e-6): 9.9807e-9.
        assert!((t.sole_bending_m_n / 9.9807e-9 - 1.0).abs() < 1e-4, "{t:?}");
        // a = 0.04514, b = 0.2: annulus 2.594e-6, beam strip 1.437e-6 rad/(N·m); ·0.0036 =
        // 4.167e-9; the plate's root lag under the sole (8 cm strip, 14 mm, clamped at ±0.2 m,
        // root 8 cm, lever 53 mm), by the same second method: 1.7047e-9.
        assert!(
            (t.plate_local_m_n / (4.167e-9 + 1.7047e-9) - 1.0).abs() < 1e-3,
            "{t:?}"
        );
        // The rigid-insert rotation reduces to span/(16 EI) for a point couple on a slender beam.
        assert!((insert_rotation(2.0, None, 3.0, 0.0) - 3.0 / 32.0).abs() < 1e-12);
        assert!((t.stiffness_n_m * t.total_m_n - 1.0).abs() < 1e-12);
    }

    /// With the root rigid through its thickness the bonded strip is the rigid central segment
    /// of `insert_rotation` (lever to the mid-plane `h + t/2`) plus the halves' stretch
    /// `a/(2EA)`: two code paths, one mechanics (1e-9).
    #[test]
    fn rigid_root_is_the_rigid_segment() {
        let s = BondedStrip {
            modulus_pa: 230.77e9,
            shear_modulus_pa: 80.77e9,
            width_m: 0.08,
            thickness_m: 0.006,
            span_m: 0.05,
            root_m: 0.015,
            lever_m: 0.047,
        };
        let (e, b, t) = (s.modulus_pa, s.width_m, s.thickness_m);
        let kga = RECTANGLE_SHEAR_COEFFICIENT * s.shear_modulus_pa * b * t;
        let a = (s.span_m - s.root_m) / 2.0;
        let hs = s.lever_m + t / 2.0;
        let rigid = hs * hs * insert_rotation(e * b * t.powi(3) / 12.0, Some(kga), 0.05, 0.015)
            + a / (2.0 * e * b * t);
        let lagging = bonded_root_compliance(&s);
        let rigid_root = lagging - root_shear_lag_compliance(&s);
        assert!(
            (rigid_root / rigid - 1.0).abs() < 1e-9,
            "{rigid_root} vs {rigid}"
        );
        // The lag only adds compliance; it lives in a boundary layer of width 1/λ ∝ G^(−1/2) at
        // the root's edges, so 1e4 times the shear modulus leaves about 1e-2 of it.
        assert!(lagging > rigid);
        let stiff = BondedStrip {
            shear_modulus_pa: s.shear_modulus_pa * 1e4,
            ..s
        };
        let ratio = root_shear_lag_compliance(&stiff) / root_shear_lag_compliance(&s);
        assert!((0.5e-2..1.5e-2).contains(&ratio), "{ratio}");
    }
}
