//! Validation of the `[psd]` and `[[defect]]` tables of a track file into model values.

use std::f64::consts::PI;

use super::defect::{Defect, DefectShape};
use super::psd::{
    FRA_A_V_CM2, FRA_OMEGA_C, ORE_A_V_HIGH, ORE_A_V_LOW, ORE_OMEGA_C, ORE_OMEGA_R, Psd,
};
use super::spec::{DefectSpec, PsdSpec};
use crate::error::{Error, Invalid, Result};

/// Largest track elevation (measured profile row, defect depth) accepted, m: track
/// irregularities are millimetres to centimetres; a metre is already no railway.
pub const MAX_ELEVATION_M: f64 = 1.0;
/// Largest band rms of a PSD track accepted, m (ORE B176 high is 2 mm over 1–150 m).
pub const MAX_BAND_RMS_M: f64 = 0.1;
/// Largest distance along the track accepted (defect position, profile rows), m.
pub const MAX_DISTANCE_M: f64 = 1e7;
/// Shortest and longest wavelengths a band may have, m: the synthesis grid is λ_min/10 and its
/// period at least 10 λ_max, so these bound the profile's size.
pub const LAMBDA_RANGE_M: (f64, f64) = (0.1, 1000.0);

/// Validates a `[psd]` table.
pub(crate) fn psd_model(spec: &PsdSpec, src: &str) -> Result<Psd> {
    let bad = |field: &str, value: &dyn std::fmt::Display, rule: &str| -> Error {
        Invalid::new(src, field, value, rule).into()
    };
    let positive = |field: &str, v: f64| -> Result<f64> {
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(bad(field, &v, "must be finite and > 0"))
        }
    };
    match spec {
        PsdSpec::OreB176 {
            level,
            a_v_m_rad,
            omega_c_rad_per_m,
            omega_r_rad_per_m,
        } => {
            let a = match (level.as_deref(), a_v_m_rad) {
                (Some(_), Some(_)) => {
                    return Err(bad(
                        "psd.a_v_m_rad",
                        &"given with psd.level",
                        "give one of level and a_v_m_rad",
                    ));
                }
                (None, None) => {
                    return Err(bad(
                        "psd.level",
                        &"missing",
                        "give `low`, `high` or psd.a_v_m_rad",
                    ));
                }
                (Some("low"), None) => ORE_A_V_LOW,
                (Some("high"), None) => ORE_A_V_HIGH,
                (Some(other), None) => {
                    return Err(bad("psd.level", &other, "must be `low` or `high`"));
                }
                (None, Some(a)) => positive("psd.a_v_m_rad", *a)?,
            };
            let oc = positive(
                "psd.omega_c_rad_per_m",
                omega_c_rad_per_m.unwrap_or(ORE_OMEGA_C),
            )?;
            let or = positive(
                "psd.omega_r_rad_per_m",
                omega_r_rad_per_m.unwrap_or(ORE_OMEGA_R),
            )?;
            if or >= oc {
                return Err(bad(
                    "psd.omega_r_rad_per_m",
                    &or,
                    &format!("must be < psd.omega_c_rad_per_m = {oc}"),
                ));
            }
            Ok(Psd::OreB176 {
                a_v_m_rad: a,
                omega_c_rad_per_m: oc,
                omega_r_rad_per_m: or,
            })
        }
        PsdSpec::Fra {
            class,
            a_v_cm2_rad_per_m,
            omega_c_rad_per_m,
        } => {
            let a = match (class, a_v_cm2_rad_per_m) {
                (Some(_), Some(_)) => {
                    return Err(bad(
                        "psd.a_v_cm2_rad_per_m",
                        &"given with psd.class",
                        "give one of class and a_v_cm2_rad_per_m",
                    ));
                }
                (None, None) => {
                    return Err(bad(
                        "psd.class",
                        &"missing",
                        "give a class 1–6 or psd.a_v_cm2_rad_per_m",
                    ));
                }
                (Some(c), None) => match usize::try_from(*c)
                    .ok()
                    .and_then(|c| FRA_A_V_CM2.get(c.wrapping_sub(1)))
                {
                    Some(a) => *a,
                    None => return Err(bad("psd.class", c, "must be 1, 2, 3, 4, 5 or 6")),
                },
                (None, Some(a)) => positive("psd.a_v_cm2_rad_per_m", *a)?,
            };
            let oc = positive(
                "psd.omega_c_rad_per_m",
                omega_c_rad_per_m.unwrap_or(FRA_OMEGA_C),
            )?;
            Ok(Psd::Fra {
                a_v_cm2_rad_per_m: a,
                omega_c_rad_per_m: oc,
            })
        }
        PsdSpec::Tbt3352 {} => Ok(Psd::Tbt3352),
        PsdSpec::Tabulated {
            omega_rad_per_m,
            s_m2_per_rad_per_m,
            n_cycle_per_m,
            s_m2_per_cycle_per_m,
        } => {
            let (w, s, wname, sname, to_omega, to_s_omega) = match (
                omega_rad_per_m,
                s_m2_per_rad_per_m,
                n_cycle_per_m,
                s_m2_per_cycle_per_m,
            ) {
                (Some(w), Some(s), None, None) => (
                    w,
                    s,
                    "psd.omega_rad_per_m",
                    "psd.s_m2_per_rad_per_m",
                    1.0,
                    1.0,
                ),
                (None, None, Some(w), Some(s)) => (
                    w,
                    s,
                    "psd.n_cycle_per_m",
                    "psd.s_m2_per_cycle_per_m",
                    2.0 * PI,
                    1.0 / (2.0 * PI),
                ),
                _ => {
                    return Err(bad(
                        "psd",
                        &"tabulated",
                        "give omega_rad_per_m with s_m2_per_rad_per_m, or n_cycle_per_m with s_m2_per_cycle_per_m",
                    ));
                }
            };
            if w.len() != s.len() || w.len() < 2 {
                return Err(bad(
                    sname,
                    &format!("{} values for {} wavenumbers", s.len(), w.len()),
                    "needs as many values as wavenumbers, at least 2",
                ));
            }
            for (i, &x) in w.iter().enumerate() {
                positive(&format!("{wname}[{i}]"), x)?;
                if i > 0 && x <= w[i - 1] {
                    return Err(bad(&format!("{wname}[{i}]"), &x, "must increase strictly"));
                }
            }
            for (i, &v) in s.iter().enumerate() {
                positive(&format!("{sname}[{i}]"), v)?;
            }
            Ok(Psd::Tabulated {
                ln_omega: w.iter().map(|x| (x * to_omega).ln()).collect(),
                ln_s: s.iter().map(|v| (v * to_s_omega).ln()).collect(),
            })
        }
    }
}

/// Validates one `[[defect]]`.
pub(crate) fn defect_model(spec: &DefectSpec, index: usize, src: &str) -> Result<Defect> {
    let field = |name: &str| format!("defect[{index}].{name}");
    let shape = match spec.shape.as_str() {
        "dip" => DefectShape::Dip,
        "bump" => DefectShape::Bump,
        other => {
            return Err(Invalid::new(src, field("shape"), other, "must be `dip` or `bump`").into());
        }
    };
    if !(spec.position_m.is_finite() && spec.position_m.abs() <= MAX_DISTANCE_M) {
        return Err(Invalid::new(
            src,
            field("position_m"),
            spec.position_m,
            format!("must be finite, within ±{MAX_DISTANCE_M:e} m"),
        )
        .into());
    }
    // A defect is a local fault of the rail: centimetres to metres deep at most, a few
    // centimetres to kilometres long.
    for (name, v, lo, hi) in [
        ("length_m", spec.length_m, 0.01, 1e4),
        ("depth_m", spec.depth_m, 0.0, MAX_ELEVATION_M),
    ] {
        if !(v.is_finite() && v > lo && v <= hi) {
            return Err(Invalid::new(
                src,
                field(name),
                v,
                format!("must be finite, > {lo} and ≤ {hi} m"),
            )
            .into());
        }
    }
    Ok(Defect {
        shape,
        position_m: spec.position_m,
        length_m: spec.length_m,
        depth_m: spec.depth_m,
    })
}
