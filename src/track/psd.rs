//! Standard vertical-profile PSDs, one-sided in the spatial angular frequency Ω (rad/m), and
//! their unit conversions.
//!
//! Notation: Ω in rad/m; n = Ω/2π in cycle/m; λ = 2π/Ω in m; f in Hz; ω = 2πf = vΩ; v in m/s.
//! All spectra here are **one-sided**: σ² = ∫₀^∞ S(Ω) dΩ.
//!
//! References (see `tracks/README.md`): ORE B176 / ERRI (as in GENSYS and SIMPACK); FRA classes
//! (Hamid & Yang, Transp. Res. Rec. 838, 1981, as coded in TTB-2D); TB/T 3352-2014.

use std::f64::consts::PI;

/// ORE B176 `Ω_c`, rad/m.
pub const ORE_OMEGA_C: f64 = 0.8246;
/// ORE B176 `Ω_r`, rad/m.
pub const ORE_OMEGA_R: f64 = 0.0206;
/// ORE B176 vertical amplitude, low level (good track), m·rad.
pub const ORE_A_V_LOW: f64 = 4.032e-7;
/// ORE B176 vertical amplitude, high level (poor track), m·rad.
pub const ORE_A_V_HIGH: f64 = 1.080e-6;
/// FRA shape factor `k` (dimensionless).
pub const FRA_K: f64 = 0.25;
/// FRA `Ω_c`, rad/m.
pub const FRA_OMEGA_C: f64 = 0.8245;
/// FRA vertical amplitude `A_v` of classes 1 … 6, cm²·rad/m.
pub const FRA_A_V_CM2: [f64; 6] = [1.2107, 1.0181, 0.6816, 0.5376, 0.2095, 0.0339];
/// TB/T 3352-2014 vertical: `(upper end of the n range [1/m], A [mm²·m^(1−k)], k)`.
pub const TBT3352_SEGMENTS: [(f64, f64, f64); 4] = [
    (0.0187, 1.0544e-5, 3.3891),
    (0.0474, 3.5588e-3, 1.9271),
    (0.1533, 1.9784e-2, 1.3643),
    (f64::INFINITY, 3.9488e-4, 3.4516),
];

/// A one-sided spatial PSD of the vertical profile (not band-limited).
#[derive(Debug, Clone, PartialEq)]
pub enum Psd {
    /// ORE B176 / ERRI: `S = A·Ωc²/((Ω²+Ωr²)(Ω²+Ωc²))`.
    OreB176 {
        /// `A_v`, m·rad.
        a_v_m_rad: f64,
        /// `Ω_c`, rad/m.
        omega_c_rad_per_m: f64,
        /// `Ω_r`, rad/m.
        omega_r_rad_per_m: f64,
    },
    /// FRA: `S = k·A·Ωc²/(Ω²(Ω²+Ωc²))·10⁻⁴` (A in cm²·rad/m, S in m²/(rad/m)).
    Fra {
        /// `A_v`, cm²·rad/m.
        a_v_cm2_rad_per_m: f64,
        /// `Ω_c`, rad/m.
        omega_c_rad_per_m: f64,
    },
    /// TB/T 3352-2014: `S_n = A/n^k` mm²/(1/m), four segments ([`TBT3352_SEGMENTS`]).
    Tbt3352,
    /// Tabulated, log–log interpolation; 0 outside the table.
    Tabulated {
        /// ln Ω, Ω in rad/m, strictly increasing.
        ln_omega: Vec<f64>,
        /// ln S, S in m²/(rad/m).
        ln_s: Vec<f64>,
    },
}

impl Psd {
    /// ORE B176 low level.
    pub fn ore_b176_low() -> Psd {
        Psd::ore_b176(ORE_A_V_LOW)
    }

    /// ORE B176 high level.
    pub fn ore_b176_high() -> Psd {
        Psd::ore_b176(ORE_A_V_HIGH)
    }

    /// ORE B176 with amplitude `a_v_m_rad` (m·rad) and the standard `Ω_c`, `Ω_r`.
    pub fn ore_b176(a_v_m_rad: f64) -> Psd {
        Psd::OreB176 {
            a_v_m_rad,
            omega_c_rad_per_m: ORE_OMEGA_C,
            omega_r_rad_per_m: ORE_OMEGA_R,
        }
    }

    /// FRA class 1 … 6 (`None` outside).
    pub fn fra_class(class: usize) -> Option<Psd> {
        let a = *FRA_A_V_CM2.get(class.checked_sub(1)?)?;
        Some(Psd::Fra {
            a_v_cm2_rad_per_m: a,
            omega_c_rad_per_m: FRA_OMEGA_C,
        })
    }

    /// One-sided spatial PSD `S(Ω)`, m²/(rad/m), at `omega_rad_per_m` (0 for Ω ≤ 0 or NaN).
    pub fn spatial(&self, omega: f64) -> f64 {
        if omega.is_nan() || omega <= 0.0 || omega.is_infinite() {
            return 0.0;
        }
        let o2 = omega * omega;
        match self {
            Psd::OreB176 {
                a_v_m_rad,
                omega_c_rad_per_m: oc,
                omega_r_rad_per_m: or,
            } => a_v_m_rad * oc * oc / ((o2 + or * or) * (o2 + oc * oc)),
            Psd::Fra {
                a_v_cm2_rad_per_m,
                omega_c_rad_per_m: oc,
            } => FRA_K * a_v_cm2_rad_per_m * oc * oc / (o2 * (o2 + oc * oc)) * 1e-4,
            Psd::Tbt3352 => {
                let n = omega / (2.0 * PI);
                let &(_, a, k) = TBT3352_SEGMENTS
                    .iter()
                    .find(|(upper, _, _)| n < *upper)
                    .unwrap_or(&TBT3352_SEGMENTS[3]);
                // mm²/(1/m) → m²/(rad/m): ×10⁻⁶ / 2π.
                a / n.powf(k) * 1e-6 / (2.0 * PI)
            }
            Psd::Tabulated { ln_omega, ln_s } => {
                let u = omega.ln();
                let (first, last) = (ln_omega[0], ln_omega[ln_omega.len() - 1]);
                if u < first || u > last {
                    return 0.0;
                }
                let j = ln_omega
                    .partition_point(|&x| x <= u)
                    .clamp(1, ln_omega.len() - 1);
                let t = (u - ln_omega[j - 1]) / (ln_omega[j] - ln_omega[j - 1]);
                (ln_s[j - 1] + t * (ln_s[j] - ln_s[j - 1])).exp()
            }
        }
    }

    /// One-sided PSD per cycle/m, `S_n(n) = 2π·S(2πn)`, m²/(cycle/m).
    pub fn spatial_per_cycle(&self, n_cycle_per_m: f64) -> f64 {
        2.0 * PI * self.spatial(2.0 * PI * n_cycle_per_m)
    }

    /// One-sided time PSD at speed `v` (m/s): `G(f) = 2π·S(2πf/v)/v`, m²/Hz.
    pub fn time_per_hz(&self, frequency_hz: f64, speed_m_s: f64) -> f64 {
        time_psd_per_hz(self.spatial(2.0 * PI * frequency_hz / speed_m_s), speed_m_s)
    }

    /// One-sided time PSD at speed `v` (m/s) per rad/s: `G(ω) = S(ω/v)/v`, m²/(rad/s).
    pub fn time_per_rad_s(&self, omega_rad_s: f64, speed_m_s: f64) -> f64 {
        self.spatial(omega_rad_s / speed_m_s) / speed_m_s
    }

    /// Wavenumbers (rad/m) where the PSD has a kink (segment joins, table points): numerical
    /// integration splits there.
    pub fn breakpoints(&self) -> Vec<f64> {
        match self {
            Psd::Tbt3352 => TBT3352_SEGMENTS[..3]
                .iter()
                .map(|(n, _, _)| 2.0 * PI * n)
                .collect(),
            Psd::Tabulated { ln_omega, .. } => ln_omega.iter().map(|u| u.exp()).collect(),
            _ => Vec::new(),
        }
    }

    /// Variance `∫ S dΩ` over `[omega_lo, omega_hi]` (rad/m), m², by composite Gauss–Legendre
    /// quadrature in ln Ω, split at the [`breakpoints`](Psd::breakpoints).
    pub fn band_variance(&self, omega_lo: f64, omega_hi: f64) -> f64 {
        if omega_hi.is_nan() || omega_lo.is_nan() || omega_hi <= omega_lo || omega_lo <= 0.0 {
            return 0.0;
        }
        let mut edges = vec![omega_lo];
        edges.extend(
            self.breakpoints()
                .into_iter()
                .filter(|&b| b > omega_lo && b < omega_hi),
        );
        edges.push(omega_hi);
        edges
            .windows(2)
            .map(|w| integrate_log(|o| self.spatial(o), w[0], w[1]))
            .sum()
    }

    /// A short human label, e.g. `ORE B176 (A_v = 4.032e-7 m·rad)`.
    pub fn label(&self) -> String {
        match self {
            Psd::OreB176 { a_v_m_rad, .. } => {
                let level = if *a_v_m_rad == ORE_A_V_LOW {
                    " low level"
                } else if *a_v_m_rad == ORE_A_V_HIGH {
                    " high level"
                } else {
                    ""
                };
                format!("ORE B176{level} (A_v = {a_v_m_rad:e} m·rad)")
            }
            Psd::Fra {
                a_v_cm2_rad_per_m, ..
            } => match FRA_A_V_CM2.iter().position(|a| a == a_v_cm2_rad_per_m) {
                Some(i) => format!("FRA class {}", i + 1),
                None => format!("FRA (A_v = {a_v_cm2_rad_per_m} cm²·rad/m)"),
            },
            Psd::Tbt3352 => "TB/T 3352-2014 vertical".to_string(),
            Psd::Tabulated { ln_omega, .. } => format!("tabulated ({} points)", ln_omega.len()),
        }
    }
}

/// Converts a spatial PSD value `S(Ω)` (m²/(rad/m), read at Ω = 2πf/v) to the time PSD
/// `G(f) = 2π·S/v`, m²/Hz, at speed `v` (m/s).
pub fn time_psd_per_hz(s_m2_per_rad_per_m: f64, speed_m_s: f64) -> f64 {
    2.0 * PI * s_m2_per_rad_per_m / speed_m_s
}

/// Closed-form variance of the ORE B176 spectrum over `[omega_lo, omega_hi]` (rad/m), m²:
/// `A·Ωc²/(Ωc²−Ωr²)·[atan(Ω/Ωr)/Ωr − atan(Ω/Ωc)/Ωc]` between the limits (partial fractions).
pub fn ore_b176_band_variance(a_v: f64, oc: f64, or: f64, omega_lo: f64, omega_hi: f64) -> f64 {
    let f = |o: f64| (o / or).atan() / or - (o / oc).atan() / oc;
    a_v * oc * oc / (oc * oc - or * or) * (f(omega_hi) - f(omega_lo))
}

/// `∫ f(Ω) dΩ` over `[a, b]` (0 < a < b) with 64 panels of 8-point Gauss–Legendre in ln Ω.
fn integrate_log(f: impl Fn(f64) -> f64, a: f64, b: f64) -> f64 {
    const X: [f64; 4] = [
        0.183_434_642_495_649_8,
        0.525_532_409_916_329,
        0.796_666_477_413_626_7,
        0.960_289_856_497_536_3,
    ];
    const W: [f64; 4] = [
        0.362_683_783_378_362,
        0.313_706_645_877_887_3,
        0.222_381_034_453_374_5,
        0.101_228_536_290_376_3,
    ];
    const PANELS: usize = 64;
    let (ua, ub) = (a.ln(), b.ln());
    let h = (ub - ua) / PANELS as f64;
    let mut sum = 0.0;
    for p in 0..PANELS {
        let mid = ua + (p as f64 + 0.5) * h;
        for (x, w) in X.iter().zip(W) {
            for u in [mid - 0.5 * h * x, mid + 0.5 * h * x] {
                let o = u.exp();
                sum += w * f(o) * o * 0.5 * h;
            }
        }
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Quadrature: Gauss–Legendre in ln Ω integrates a power law exactly enough (closed form).
    #[test]
    fn quadrature_power_law() {
        // ∫₁¹⁰ Ω⁻³ dΩ = (1 − 10⁻²)/2; smooth in ln Ω, so 64×8 points give ~1e-15.
        let got = integrate_log(|o| o.powi(-3), 1.0, 10.0);
        assert!((got - 0.495).abs() < 1e-13, "{got}");
    }
}
