//! Exact discretisation of the state-space form for a first-order-hold input.
//!
//! For `ẋ = A x + B η` with `η` linear over each step of length `Δt`,
//!
//! ```text
//! x_{k+1} = Φ x_k + (Γ_a − Γ_b) η_k + Γ_b η_{k+1},
//! Φ = e^{AΔt},  Γ_a = ∫₀^Δt e^{As} ds B,  Γ_b = (1/Δt) ∫₀^Δt e^{As} (Δt − s) ds B,
//! ```
//!
//! all three read off one matrix exponential of the augmented matrix
//! `[[AΔt, BΔt, 0], [0, 0, I], [0, 0, 0]]` (its first block row is `[Φ, Γ_a, Γ_b]`).
//! Reference: G. F. Franklin, J. D. Powell, M. Workman, *Digital Control of Dynamic Systems*,
//! 3rd ed., §6.3 (triangle-hold equivalent).

use nalgebra::DMatrix;

use crate::error::{Invalid, Result};

/// The discrete-time transition matrices of one step.
#[derive(Debug, Clone)]
pub struct Discretisation {
    /// `Φ = e^{AΔt}` (2n × 2n).
    pub phi: DMatrix<f64>,
    /// Weight of `η_k` (2n × n_w).
    pub gamma0: DMatrix<f64>,
    /// Weight of `η_{k+1}` (2n × n_w).
    pub gamma1: DMatrix<f64>,
}

impl Discretisation {
    /// Discretises `ẋ = A x + B η` exactly for a first-order-hold input at step `dt_s`.
    pub fn first_order_hold(a: &DMatrix<f64>, b: &DMatrix<f64>, dt_s: f64) -> Self {
        let ns = a.nrows();
        let nw = b.ncols();
        let size = ns + 2 * nw;
        let mut aug = DMatrix::zeros(size, size);
        aug.view_mut((0, 0), (ns, ns)).copy_from(&(a * dt_s));
        aug.view_mut((0, ns), (ns, nw)).copy_from(&(b * dt_s));
        aug.view_mut((ns, ns + nw), (nw, nw)).fill_with_identity();
        let e = aug.exp();
        let phi = e.view((0, 0), (ns, ns)).into_owned();
        let gamma_a = e.view((0, ns), (ns, nw)).into_owned();
        let gamma_b = e.view((0, ns + nw), (ns, nw)).into_owned();
        Discretisation {
            phi,
            gamma0: &gamma_a - &gamma_b,
            gamma1: gamma_b,
        }
    }
}

/// A time step must be positive and finite.
pub(crate) fn check_dt(dt_s: f64) -> Result<()> {
    if dt_s.is_finite() && dt_s > 0.0 {
        Ok(())
    } else {
        Err(Invalid::option(
            "time step",
            dt_s,
            "must be a positive finite number of seconds",
        )
        .into())
    }
}
