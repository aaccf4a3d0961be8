//! Bump stop: an elastomer stop that closes a clearance. Force zero inside the clearance, then
//! linear (+ cubic when progressive) in the penetration, with a viscous term while in contact.
//!
//! With the element's deflection `δ` (upper point minus lower point, measured from the static
//! equilibrium, so the clearance is the one at tare load), the compression penetration is
//! `p = −δ − c` and, when a rebound stop is given, the rebound penetration `p_r = δ − c_r`.
//! In contact (`p > 0`) the stop pushes the points apart with
//!
//! ```text
//! f = k·p + k₃·p³ + c_d·ṗ,   clipped to f ≥ 0,
//! ```
//!
//! and `F = −f` in the element convention (`F` spring-like, generalised force `−a·F`; see
//! [`super`]), `F = +f_r` on rebound. **Why damping only in contact and never pulling:** an
//! elastomer stop is not attached to the other body: it can push, it cannot pull, so the force
//! is one-sided (`f ≥ 0`). Its damping is the material's hysteresis while it is squeezed: with
//! `c_d·ṗ` alone, the force would turn negative (sticky) while the stop springs back faster
//! than `k·p/c_d` near the release, and would act outside the contact; clipping at zero is the
//! Kelvin–Voigt contact law used by multibody codes (a unilateral constraint cannot do positive
//! work on separation). Undamped, the stop is conservative: energy `½k·p² + ¼k₃·p⁴`.

use nalgebra::Complex;

use super::{Element, ElementType, ForceElement, Indices, Joint, Nonlinear, Parameters, Stamp};
use crate::model::system::OutputDef;

/// `type = "bump_stop"`: `clearance_m` (≥ 0), `stiffness_n_m` (> 0), `progressive_n_m3`,
/// `damping_n_s_m` (≥ 0, default 0), `rebound_clearance_m` (≥ 0, optional: a rebound stop).
pub const TYPE: ElementType = ElementType {
    name: "bump_stop",
    keys: &[
        "clearance_m",
        "stiffness_n_m",
        "progressive_n_m3",
        "damping_n_s_m",
        "rebound_clearance_m",
    ],
    parse,
};

fn parse(p: &mut Parameters<'_>) -> crate::error::Result<Element> {
    let e = BumpStop {
        clearance_m: p.non_negative("clearance_m")?,
        stiffness_n_m: p.positive("stiffness_n_m")?,
        progressive_n_m3: p.non_negative_or("progressive_n_m3", 0.0)?,
        damping_n_s_m: p.non_negative_or("damping_n_s_m", 0.0)?,
        rebound_clearance_m: p.optional_non_negative("rebound_clearance_m")?,
    };
    p.finish(TYPE.name)?;
    Ok(std::sync::Arc::new(e))
}

/// In the element list the stop is its law alone: its linear part is an open stop (nothing in
/// `M, C, K`, `Z(ω) = 0`: the frequency domain sees it open, or its statistical linearisation
/// with `spectrum --linearise`), its force the law's, added to its force output by the time
/// integration.
impl ForceElement for BumpStop {
    fn type_name(&self) -> &'static str {
        TYPE.name
    }
    fn parameters(&self) -> Vec<(&'static str, f64)> {
        let mut v = vec![
            ("clearance_m", self.clearance_m),
            ("stiffness_n_m", self.stiffness_n_m),
            ("progressive_n_m3", self.progressive_n_m3),
            ("damping_n_s_m", self.damping_n_s_m),
        ];
        v.extend(self.rebound_clearance_m.map(|c| ("rebound_clearance_m", c)));
        v
    }
    fn internal_states(&self) -> usize {
        0
    }
    fn stamp(&self, _joint: &Joint, _at: Indices, _s: &mut Stamp) {}
    fn dynamic_stiffness(&self, _omega: f64) -> Complex<f64> {
        Complex::new(0.0, 0.0)
    }
    fn add_force(&self, _joint: &Joint, _at: Indices, _out: &mut OutputDef) {}
    fn law(&self, _at: Indices) -> Option<Nonlinear> {
        Some(Nonlinear::BumpStop(*self))
    }
}

/// One-sided stop on a suspension's deflection.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BumpStop {
    /// Clearance in compression from the static equilibrium, m, ≥ 0.
    pub clearance_m: f64,
    /// Contact stiffness `k`, N/m, > 0.
    pub stiffness_n_m: f64,
    /// Progressive (cubic) stiffness `k₃`, N/m³, ≥ 0.
    pub progressive_n_m3: f64,
    /// Viscous damping while in contact `c_d`, N·s/m, ≥ 0.
    pub damping_n_s_m: f64,
    /// Clearance in rebound (extension), m; `None`: no rebound stop.
    pub rebound_clearance_m: Option<f64>,
}

/// A stop's force and its gradient at one deflection and rate.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StopForce {
    /// Force in the element convention, N.
    pub force_n: f64,
    /// `∂F/∂δ`, N/m.
    pub d_deflection: f64,
    /// `∂F/∂δ̇`, N·s/m.
    pub d_rate: f64,
}

impl BumpStop {
    /// The signed penetration of the side nearer to contact, m: `> 0` closed (compression or
    /// rebound), `≤ 0` open; the side is `true` for compression.
    pub fn penetration(&self, deflection_m: f64) -> (f64, bool) {
        let pc = -deflection_m - self.clearance_m;
        match self.rebound_clearance_m {
            Some(cr) => {
                let pr = deflection_m - cr;
                if pr > pc { (pr, false) } else { (pc, true) }
            }
            None => (pc, true),
        }
    }

    /// Force and gradient at deflection `δ` (m) and rate `δ̇` (m/s).
    pub fn force(&self, deflection_m: f64, rate_m_s: f64) -> StopForce {
        let (p, compression) = self.penetration(deflection_m);
        if p <= 0.0 {
            return StopForce::default();
        }
        // Penetration rate: ṗ = −δ̇ in compression, +δ̇ on rebound; the sign `s` maps f to F.
        let s = if compression { -1.0 } else { 1.0 };
        let (k, k3, c) = (
            self.stiffness_n_m,
            self.progressive_n_m3,
            self.damping_n_s_m,
        );
        let f = k * p + k3 * p * p * p + c * s * rate_m_s;
        if f <= 0.0 {
            return StopForce::default();
        }
        StopForce {
            force_n: s * f,
            // ∂(s·f)/∂δ = s·(k + 3k₃p²)·∂p/∂δ = s·(…)·s.
            d_deflection: k + 3.0 * k3 * p * p,
            d_rate: c,
        }
    }

    /// The stop's elastic energy at deflection `δ`, J.
    pub fn energy(&self, deflection_m: f64) -> f64 {
        let (p, _) = self.penetration(deflection_m);
        if p <= 0.0 {
            0.0
        } else {
            0.5 * self.stiffness_n_m * p * p + 0.25 * self.progressive_n_m3 * p.powi(4)
        }
    }
}

impl BumpStop {
    /// The stop as a non-linear law: its whole force is the force input, with the share of
    /// its contact damping (which jumps at a closing).
    pub fn eval(&self, d: f64, r: f64) -> super::LawEval {
        let sf = self.force(d, r);
        let damping_share = if sf.force_n != 0.0 {
            (sf.d_rate * r / sf.force_n).clamp(0.0, 1.0)
        } else {
            0.0
        };
        super::LawEval {
            f: sf.force_n,
            d_deflection: sf.d_deflection,
            d_rate: sf.d_rate,
            damping_share,
        }
    }

    /// Gaussian linearisation at the deflection rms `sd` (m), about the static equilibrium:
    /// `k_eq = E[(k + 3k₃p²)·1_{p>0}]` for each side, `c_eq = c_d·P(contact)`
    /// (`crate::linear::linearise`).
    pub fn linearise(&self, sd: f64) -> super::LawEquivalent {
        use super::gaussian::stop_stiffness;
        let (kc, pc) = stop_stiffness(
            self.stiffness_n_m,
            self.progressive_n_m3,
            self.clearance_m,
            sd,
        );
        let (kr, pr) = match self.rebound_clearance_m {
            Some(cr) => stop_stiffness(self.stiffness_n_m, self.progressive_n_m3, cr, sd),
            None => (0.0, 0.0),
        };
        super::LawEquivalent {
            stiffness_n_m: kc + kr,
            damping_n_s_m: self.damping_n_s_m * (pc + pr),
            probability: pc + pr,
        }
    }
}
