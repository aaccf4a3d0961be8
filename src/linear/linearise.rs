//! Statistical (equivalent, Gaussian) linearisation of the non-linear elements at the response
//! rms, for the spectral method (`spectrum --linearise`).
//!
//! Each element's sensed quantity is taken as a zero-mean Gaussian process (the response of the
//! linearised vehicle to the Gaussian track, about the static equilibrium) with the rms given by
//! the spectral response of the current equivalent system. The equivalent coefficient is the
//! expectation of the force's gradient (Kazakov; Roberts & Spanos, *Random Vibration and
//! Statistical Linearization*, 1990, §5.3: for a Gaussian input `E[x·F(x)]/E[x²] = E[F'(x)]`):
//!
//! - damper curve: `c_eq = E[F'(v)] = Σ_j s_j·P(v ∈ segment j)`, `v ~ N(0, σ_v²)`, `σ_v` the
//!   stroke velocity's rms (`δ̇`, or the dashpot's `ṡ` on bushes); it replaces the linear part's
//!   slope at zero.
//! - bump stop, compression penetration `p = −δ − c > 0`: `k_eq = E[(k + 3k₃p²)·1_{p>0}]
//!   = k·Q(c/σ) + 3k₃·σ²·[(1 + a²)Q(a) − a·φ(a)]`, `a = c/σ`, `Q` the upper tail, `φ` the
//!   normal density; `c_eq = c_d·Q(c/σ)` (the clip at zero force is left out: it acts only at the
//!   edge of a contact); the same on rebound with its clearance.
//!
//! The equivalents change the rms, so the two are iterated (fixed point, from the linear part)
//! until every equivalent coefficient changes by less than [`TOLERANCE`] relative, at most
//! [`MAX_ITERATIONS`] times. A one-sided stop also shifts the mean deflection; Gaussian
//! linearisation about zero mean leaves that shift out (it is second order in the contact
//! probability).

use serde::Serialize;

use crate::error::Result;
use crate::linear::frf::track_response;
use crate::linear::spectrum::track_psd_time;
use crate::model::VehicleModel;
use crate::model::elements::{Joint, Nonlinear};
use crate::model::system::{ChannelGroup, LinearSystem, OutputDef, Quantity};
use crate::track::TrackModel;

/// Relative change of every equivalent coefficient at convergence.
pub const TOLERANCE: f64 = 1e-4;
/// Most fixed-point iterations.
pub const MAX_ITERATIONS: usize = 100;

/// One element's equivalent linear coefficients.
#[derive(Debug, Clone, Serialize)]
pub struct Equivalent {
    /// Element name.
    pub name: String,
    /// `bump_stop` or `damper_curve`.
    pub kind: &'static str,
    /// Rms of the deflection, m.
    pub deflection_rms_m: f64,
    /// Rms of the rate (stroke velocity), m/s.
    pub rate_rms_m_s: f64,
    /// Equivalent stiffness added, N/m.
    pub stiffness_n_m: f64,
    /// Equivalent damping (a stop's, added; a curve's, in place of the slope at zero), N·s/m.
    pub damping_n_s_m: f64,
    /// Probability of contact (a stop) or of being past the knee (a curve).
    pub probability: f64,
}

/// The outcome of the linearisation.
#[derive(Debug, Clone, Serialize)]
pub struct Linearisation {
    /// Fixed-point iterations made.
    pub iterations: usize,
    /// True when the tolerance was met within the cap.
    pub converged: bool,
    /// The relative tolerance.
    pub tolerance: f64,
    /// Per element.
    pub elements: Vec<Equivalent>,
}

fn normal_pdf(x: f64) -> f64 {
    (-0.5 * x * x).exp() / (2.0 * std::f64::consts::PI).sqrt()
}

/// Upper tail `Q(x) = P(N(0,1) > x)`.
fn normal_tail(x: f64) -> f64 {
    0.5 * libm_erfc(x / std::f64::consts::SQRT_2)
}

/// `erfc` by the Chebyshev fit of Numerical Recipes (2nd ed., §6.2, `erfcc`): relative error
/// below 1.2e-7 everywhere, far below the linearisation's tolerance.
fn libm_erfc(x: f64) -> f64 {
    let z = x.abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    let r = t
        * (-z * z - 1.265_512_23
            + t * (1.000_023_68
                + t * (0.374_091_96
                    + t * (0.096_784_18
                        + t * (-0.186_288_06
                            + t * (0.278_868_07
                                + t * (-1.135_203_98
                                    + t * (1.488_515_87
                                        + t * (-0.822_152_23 + t * 0.170_872_77)))))))))
            .exp();
    if x >= 0.0 { r } else { 2.0 - r }
}

/// `E[(k + 3k₃p²)·1_{p>0}]` and `P(p > 0)` for `p = X − c`, `X ~ N(0, σ²)`.
fn stop_stiffness(k: f64, k3: f64, c: f64, sigma: f64) -> (f64, f64) {
    if sigma <= 0.0 {
        return (0.0, 0.0);
    }
    let a = c / sigma;
    let q = normal_tail(a);
    // E[(X − c)²; X > c] = σ²·[(1 + a²)Q(a) − a·φ(a)].
    let m2 = sigma * sigma * ((1.0 + a * a) * q - a * normal_pdf(a));
    (k * q + 3.0 * k3 * m2.max(0.0), q)
}

/// `E[F'(v)]` and the probability of being off the zero segments for `v ~ N(0, σ²)`.
fn curve_damping(curve: &crate::model::elements::DamperCurve, sigma: f64) -> (f64, f64) {
    let (v, f) = curve.table();
    let n = v.len();
    let cdf = |x: f64| 1.0 - normal_tail(x / sigma);
    let mut c = 0.0;
    let mut beyond = 0.0;
    for j in 0..n - 1 {
        let lo = if j == 0 { 0.0 } else { cdf(v[j]) };
        let hi = if j == n - 2 { 1.0 } else { cdf(v[j + 1]) };
        let slope = (f[j + 1] - f[j]) / (v[j + 1] - v[j]);
        c += slope * (hi - lo);
        if !(v[j] <= 0.0 && v[j + 1] >= 0.0) {
            beyond += hi - lo;
        }
    }
    (c, beyond)
}

/// Adds a spring `k` and damper `c` on `joint` to the system (both damping matrices).
fn add_kelvin(sys: &mut LinearSystem, joint: &Joint, k: f64, c: f64) {
    let a = &joint.a;
    let aat = a * a.transpose();
    sys.stiffness += &aat * k;
    sys.damping += &aat * c;
    sys.damping_time += &aat * c;
    if !joint.a0.is_empty() {
        let aa0 = a * joint.a0.transpose();
        sys.track_displacement -= &aa0 * k;
        sys.track_velocity -= &aa0 * c;
    }
}

/// The rms of a response `o` to the track (spectral integral, trapezoid on `freq`), with the
/// response scaled by ω when `rate` (a velocity from a displacement output).
fn rms(
    sys: &LinearSystem,
    o: &OutputDef,
    track: &TrackModel,
    v: f64,
    freq: &[f64],
    rate: bool,
) -> Result<f64> {
    let mut var = 0.0;
    let mut prev: Option<(f64, f64)> = None;
    for &f in freq {
        let g = track_psd_time(track, f, v)?;
        let h = track_response(sys, std::slice::from_ref(o), f, v)[0];
        let w = if rate {
            2.0 * std::f64::consts::PI * f
        } else {
            1.0
        };
        let p = h.norm_sqr() * w * w * g;
        if let Some((f0, p0)) = prev {
            var += 0.5 * (p + p0) * (f - f0);
        }
        prev = Some((f, p));
    }
    Ok(var.sqrt())
}

/// The equivalent linear system of `vehicle` on `track` at `speed_m_s` (rms integrals on
/// `freq`), and what the linearisation found.
pub fn linearise(
    vehicle: &VehicleModel,
    track: &TrackModel,
    speed_m_s: f64,
    freq: &[f64],
) -> Result<(LinearSystem, Linearisation)> {
    let base = vehicle.system();
    let (n, nz, nw) = (base.dof(), base.internal_states(), base.wheelsets());
    let elements = vehicle.nonlinear();
    // Outputs: each element's deflection and its rate (δ̇, or the stroke s on bushes, its rate
    // from ω·|S|).
    let out = |fill: &dyn Fn(&mut OutputDef)| {
        let mut o = OutputDef::zeros(
            "sensed".into(),
            ChannelGroup::SuspensionNonlinear,
            "sensed".into(),
            "m",
            Quantity::Other,
            (n, nz, nw),
        );
        fill(&mut o);
        o
    };
    let sensed: Vec<(OutputDef, OutputDef)> = elements
        .iter()
        .map(|e| {
            let d = out(&|o| {
                o.q.copy_from(&e.joint.a);
                if !e.joint.a0.is_empty() {
                    o.eta.copy_from(&e.joint.a0);
                }
            });
            let r = match &e.law {
                Nonlinear::DamperCurve {
                    series: Some((iz, _)),
                    ..
                } => out(&|o| o.z[*iz] = 1.0),
                _ => d.clone(),
            };
            (d, r)
        })
        .collect();
    let mut coef = vec![(0.0_f64, 0.0_f64); elements.len()];
    let mut report = Vec::new();
    let mut sys = base.clone();
    let mut iterations = 0;
    let mut converged = false;
    while iterations < MAX_ITERATIONS {
        iterations += 1;
        report.clear();
        let mut next = Vec::with_capacity(elements.len());
        for (e, (d, r)) in elements.iter().zip(&sensed) {
            let sd = rms(&sys, d, track, speed_m_s, freq, false)?;
            let sr = rms(&sys, r, track, speed_m_s, freq, true)?;
            let (k, c, p, kind) = match &e.law {
                Nonlinear::BumpStop(s) => {
                    let (kc, pc) =
                        stop_stiffness(s.stiffness_n_m, s.progressive_n_m3, s.clearance_m, sd);
                    let (kr, pr) = match s.rebound_clearance_m {
                        Some(cr) => stop_stiffness(s.stiffness_n_m, s.progressive_n_m3, cr, sd),
                        None => (0.0, 0.0),
                    };
                    (kc + kr, s.damping_n_s_m * (pc + pr), pc + pr, "bump_stop")
                }
                Nonlinear::DamperCurve { curve, .. } => {
                    let (c, p) = curve_damping(curve, sr);
                    (0.0, c, p, "damper_curve")
                }
            };
            next.push((k, c));
            report.push(Equivalent {
                name: e.name.clone(),
                kind,
                deflection_rms_m: sd,
                rate_rms_m_s: sr,
                stiffness_n_m: k,
                damping_n_s_m: c,
                probability: p,
            });
        }
        let change = next
            .iter()
            .zip(&coef)
            .map(|(a, b)| {
                let dk = (a.0 - b.0).abs() / a.0.abs().max(b.0.abs()).max(1e-300);
                let dc = (a.1 - b.1).abs() / a.1.abs().max(b.1.abs()).max(1e-300);
                let dk = if a.0 == b.0 { 0.0 } else { dk };
                let dc = if a.1 == b.1 { 0.0 } else { dc };
                dk.max(dc)
            })
            .fold(0.0, f64::max);
        coef = next;
        sys = equivalent_system(base, elements, &coef);
        if change < TOLERANCE && iterations > 1 {
            converged = true;
            break;
        }
    }
    Ok((
        sys,
        Linearisation {
            iterations,
            converged,
            tolerance: TOLERANCE,
            elements: report,
        },
    ))
}

/// The linear part with each element's equivalent `(k, c)`: a stop's added on its joint, a
/// curve's in place of its slope at zero (on the joint, or on the stroke state on bushes).
fn equivalent_system(
    base: &LinearSystem,
    elements: &[crate::model::assembly::NonlinearPlaced],
    coef: &[(f64, f64)],
) -> LinearSystem {
    let mut sys = base.clone();
    for (e, &(k, c)) in elements.iter().zip(coef) {
        match &e.law {
            Nonlinear::BumpStop(_) => add_kelvin(&mut sys, &e.joint, k, c),
            Nonlinear::DamperCurve { c0, series, .. } => match series {
                Some((iz, _)) => sys.internal.damping[(*iz, *iz)] += c - c0,
                None => add_kelvin(&mut sys, &e.joint, 0.0, c - c0),
            },
        }
    }
    sys
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The tail and the stop's expectation against numbers from tables / quadrature.
    #[test]
    fn gaussian_expectations() {
        // Q(1) = 0.158655, Q(2) = 0.0227501 (tables).
        assert!((normal_tail(1.0) - 0.158_655_25).abs() < 1e-6);
        assert!((normal_tail(2.0) - 0.022_750_13).abs() < 1e-7);
        // E[(X−c)²; X>c] by midpoint quadrature, σ = 1, c = 0.5.
        let (c, s) = (0.5, 1.0);
        let h = 1e-4;
        let m2: f64 = (0..100_000)
            .map(|i| c + (i as f64 + 0.5) * h)
            .map(|x| (x - c) * (x - c) * normal_pdf(x) * h)
            .sum();
        let (k, _) = stop_stiffness(0.0, 1.0 / 3.0, c, s);
        assert!((k - m2).abs() < 1e-6, "{k} {m2}");
    }
}
