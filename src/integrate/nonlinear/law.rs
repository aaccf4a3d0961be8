//! The elements' laws as seen by the stepper: the force from the two sensed quantities, its
//! gradient, and a stop's crossing of its clearance within a step.

use crate::model::elements::Nonlinear;

/// Force input `f` (N) and its gradient on the sensed deflection and rate.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Eval {
    pub f: f64,
    pub d_deflection: f64,
    pub d_rate: f64,
    /// The share of `f` from a stop's contact damping (`c_d·ṗ`), which jumps at a closing.
    pub damping_share: f64,
}

/// The force input of `law` at deflection `d` (m) and rate `r` (m/s): a stop's whole force, a
/// curve's correction `F(r) − c₀·r`.
pub(crate) fn eval(law: &Nonlinear, d: f64, r: f64) -> Eval {
    match law {
        Nonlinear::BumpStop(s) => {
            let sf = s.force(d, r);
            let damping_share = if sf.force_n != 0.0 {
                (sf.d_rate * r / sf.force_n).clamp(0.0, 1.0)
            } else {
                0.0
            };
            Eval {
                f: sf.force_n,
                d_deflection: sf.d_deflection,
                d_rate: sf.d_rate,
                damping_share,
            }
        }
        Nonlinear::DamperCurve { curve, c0, .. } => {
            let (f, slope) = curve.force(r);
            Eval {
                f: f - c0 * r,
                d_deflection: 0.0,
                d_rate: slope - c0,
                damping_share: 0.0,
            }
        }
    }
}

/// The element's whole force (N) for the trace, its force input being `f`: a stop's force, a
/// curve's `F(r)`.
pub(crate) fn total_force(law: &Nonlinear, f: f64, r: f64) -> f64 {
    match law {
        Nonlinear::BumpStop(_) => f,
        Nonlinear::DamperCurve { c0, .. } => f + c0 * r,
    }
}

/// The element's flag: a stop closed, a curve past its knee.
pub(crate) fn active(law: &Nonlinear, d: f64, r: f64, f: f64) -> bool {
    match law {
        Nonlinear::BumpStop(_) => f != 0.0,
        Nonlinear::DamperCurve { curve, .. } => {
            let _ = d;
            curve.beyond_knee(r)
        }
    }
}

/// How a step's force input is held for one element.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Hold {
    /// First-order hold between `f_k` and `f_{k+1}`.
    Linear,
    /// A stop closes at the fraction `θ` of the step: the force is 0 until `θ`, then its
    /// elastic part ramps to its end value and its damping part `c_d·ṗ` (share `ρ` of
    /// `f_{k+1}`) steps up at `θ`; held as the line with the same impulse and first moment:
    /// ramp `(−θ(1−θ), 1−θ²)`, step `((1−θ)(1−3θ), (1−θ)(1+3θ))`, weighted `1−ρ` and `ρ`.
    Contact(f64, f64),
    /// A stop opens at `θ`: a ramp from `f_k` to 0 at `θ`, then 0;
    /// `(a, b) = (θ(2−θ), −θ(1−θ))·f_k`.
    Release(f64),
}

impl Hold {
    /// The hold with the damping share `rho` of the end-of-step force (a closing only).
    pub(crate) fn with_damping_share(self, rho: f64) -> Hold {
        match self {
            Hold::Contact(t, _) => Hold::Contact(t, rho),
            h => h,
        }
    }

    /// The hold of a stop whose penetration goes from `p0` to `p1` over the step.
    pub(crate) fn of(law: &Nonlinear, p0: f64, p1: f64) -> Hold {
        if !matches!(law, Nonlinear::BumpStop(_)) {
            return Hold::Linear;
        }
        if p0 <= 0.0 && p1 > 0.0 {
            Hold::Contact(p0 / (p0 - p1), 0.0)
        } else if p0 > 0.0 && p1 <= 0.0 {
            Hold::Release(p0 / (p0 - p1))
        } else {
            Hold::Linear
        }
    }

    /// The weights of the step's `(Γf0, Γf1)` columns on `f_k` (constant part) and on
    /// `f_{k+1}` (unknown): `((a_k, b_k), (a_1, b_1))`.
    pub(crate) fn weights(self) -> ((f64, f64), (f64, f64)) {
        match self {
            Hold::Linear => ((1.0, 0.0), (0.0, 1.0)),
            Hold::Contact(t, rho) => {
                let ramp = (-t * (1.0 - t), 1.0 - t * t);
                let step = ((1.0 - t) * (1.0 - 3.0 * t), (1.0 - t) * (1.0 + 3.0 * t));
                (
                    (0.0, 0.0),
                    (
                        (1.0 - rho) * ramp.0 + rho * step.0,
                        (1.0 - rho) * ramp.1 + rho * step.1,
                    ),
                )
            }
            Hold::Release(t) => ((t * (2.0 - t), -t * (1.0 - t)), (0.0, 0.0)),
        }
    }
}

/// A stop's penetration at deflection `d` (positive: closed); 0 for other laws.
pub(crate) fn penetration(law: &Nonlinear, d: f64) -> f64 {
    match law {
        Nonlinear::BumpStop(s) => s.penetration(d).0,
        Nonlinear::DamperCurve { .. } => 0.0,
    }
}
