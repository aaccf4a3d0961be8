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

use nalgebra::{DMatrix, DVector};

use super::Integrator;
use super::state_space::StateSpace;
use crate::error::{Invalid, Result};
use crate::model::system::{LinearSystem, OutputDef};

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

/// The exact integrator: state, the input at the current step, and scratch.
#[derive(Debug, Clone)]
pub struct ExactIntegrator {
    ss: StateSpace,
    disc: Discretisation,
    x: DVector<f64>,
    scratch: DVector<f64>,
    u: DVector<f64>,
}

impl ExactIntegrator {
    /// Builds the integrator (computes `Φ, Γ0, Γ1` once). The state starts at rest with zero
    /// input.
    pub fn new(system: &LinearSystem, outputs: &[OutputDef], dt_s: f64) -> Result<Self> {
        check_dt(dt_s)?;
        let ss = StateSpace::new(system, outputs)?;
        let disc = Discretisation::first_order_hold(&ss.a, &ss.b, dt_s);
        Ok(Self::from_parts(ss, disc))
    }

    /// Builds the integrator from a state-space model and its discretisation (so that runs at
    /// the same step share one computation).
    pub fn from_parts(ss: StateSpace, disc: Discretisation) -> Self {
        let ns = ss.a.nrows();
        let nu = 2 * ss.wheelsets();
        ExactIntegrator {
            ss,
            disc,
            x: DVector::zeros(ns),
            scratch: DVector::zeros(ns),
            u: DVector::zeros(nu),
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

impl Integrator for ExactIntegrator {
    fn set_state(&mut self, q: &[f64], qd: &[f64], u: &[f64]) {
        self.x = self.ss.state_from(q, qd, u);
        self.u.copy_from_slice(u);
    }

    fn step(&mut self, u_next: &[f64]) {
        let nw = self.ss.wheelsets();
        self.scratch.gemv(1.0, &self.disc.phi, &self.x, 0.0);
        if nw > 0 {
            self.scratch
                .gemv(1.0, &self.disc.gamma0, &self.u.rows(0, nw), 1.0);
            self.u.copy_from_slice(u_next);
            self.scratch
                .gemv(1.0, &self.disc.gamma1, &self.u.rows(0, nw), 1.0);
        }
        std::mem::swap(&mut self.x, &mut self.scratch);
    }

    fn outputs(&self, y: &mut [f64]) {
        let mut yv = nalgebra::DVectorViewMut::from_slice(y, self.ss.out_x.nrows());
        yv.gemv(1.0, &self.ss.out_x, &self.x, 0.0);
        if !self.u.is_empty() {
            yv.gemv(1.0, &self.ss.out_u, &self.u, 1.0);
        }
    }

    fn q(&self) -> Vec<f64> {
        self.x.rows(0, self.ss.dof()).iter().copied().collect()
    }

    fn qd(&self) -> Vec<f64> {
        let n = self.ss.dof();
        let nw = self.ss.wheelsets();
        let shift = &self.ss.minv_ev * self.u.rows(0, nw);
        (0..n).map(|i| self.x[n + i] + shift[i]).collect()
    }

    fn is_finite(&self) -> bool {
        self.x.iter().all(|v| v.is_finite())
    }
}
