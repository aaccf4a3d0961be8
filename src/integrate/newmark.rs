//! HHT-α (Hilber–Hughes–Taylor) on the second-order form; α = 0 is Newmark's average
//! acceleration (trapezoidal) rule, unconditionally stable and second-order accurate.
//!
//! ```text
//! M a_{k+1} + (1−α)(C v_{k+1} + K d_{k+1}) + α(C v_k + K d_k) = (1−α) f_{k+1} + α f_k,
//! d_{k+1} = d_k + Δt v_k + Δt²((½−β) a_k + β a_{k+1}),  v_{k+1} = v_k + Δt((1−γ) a_k + γ a_{k+1}),
//! β = (1+α)²/4, γ = ½ + α,  f = E_d η + E_v η̇.
//! ```
//! Reference: H. M. Hilber, T. J. R. Hughes, R. L. Taylor, Earthquake Eng. Struct. Dyn. 5 (1977)
//! 283–292. The effective matrix is inverted once; a step is five small mat-vecs.
//!
//! First-order internal states `C_z ż + K_zz z + K_qzᵀ q = E_zd η` (force elements' massless
//! nodes) are advanced by the trapezoidal rule, coupled with the HHT step in one implicit solve:
//!
//! ```text
//! M a_{k+1} + (1−α)(C v_{k+1} + K d_{k+1} + K_qz z_{k+1}) + α(C v_k + K d_k + K_qz z_k) = …,
//! C_z (z_{k+1} − z_k)/Δt + ½ (K_zz (z_{k+1} + z_k) + K_qzᵀ (d_{k+1} + d_k)) = ½ E_zd (η_{k+1} + η_k),
//! ```
//! with `d_{k+1} = d̃ + βΔt² a_{k+1}` (`d̃` the Newmark predictor), so the unknowns
//! `[a_{k+1}; z_{k+1}]` solve one linear system whose matrix is inverted once. The coupling
//! term is weighted like the stiffness term it belongs to (HHT), the first-order equation with
//! the trapezoidal weights; both are second-order accurate and A-stable, so the combined scheme
//! is second order in displacement (tested against the exact integrator's convergence).

use nalgebra::{DMatrix, DVector};

use super::Integrator;
use super::exact::check_dt;
use crate::error::{Invalid, Result};
use crate::model::system::{LinearSystem, OutputDef};

/// The HHT-α integrator: model matrices, state `[d; v; a]`, force and scratch.
#[derive(Debug, Clone)]
pub struct NewmarkIntegrator {
    dt: f64,
    alpha: f64,
    beta: f64,
    gamma: f64,
    n: usize,
    nw: usize,
    nz: usize,
    c: DMatrix<f64>,
    k: DMatrix<f64>,
    input: DMatrix<f64>,
    /// Inverse of the effective matrix of the unknowns `[a_{k+1}; z_{k+1}]`.
    s_inv: DMatrix<f64>,
    /// `K_qz` (n × n_z).
    kqz: DMatrix<f64>,
    /// `K_qzᵀ` (n_z × n).
    kzq: DMatrix<f64>,
    /// `C_z/Δt − ½K_zz` (n_z × n_z): weight of `z_k` in the internal-state right-hand side.
    z_old: DMatrix<f64>,
    /// `E_zd` (n_z × n_w).
    ezd: DMatrix<f64>,
    /// Quasi-static internal states `[Z_q, Z_η]` for `set_state`.
    z_static: DMatrix<f64>,
    /// Internal states `z`.
    z: DVector<f64>,
    /// Right-hand side and solution of the coupled solve (n + n_z).
    rhs_full: DVector<f64>,
    sol_full: DVector<f64>,
    /// `d_k + d̃` (n).
    d_sum: DVector<f64>,
    /// `η_k` (n_w).
    eta_old: DVector<f64>,
    m_inv: DMatrix<f64>,
    out_s: DMatrix<f64>,
    out_u: DMatrix<f64>,
    /// `[d; v; a]`, length 3n.
    s: DVector<f64>,
    f: DVector<f64>,
    f_next: DVector<f64>,
    u: DVector<f64>,
    blend_d: DVector<f64>,
    blend_v: DVector<f64>,
    rhs: DVector<f64>,
}

impl NewmarkIntegrator {
    /// The HHT parameter α.
    pub fn alpha(&self) -> f64 {
        self.alpha
    }

    /// Builds the integrator for `system` at step `dt_s` with HHT parameter `alpha` in
    /// `[0, 1/3]`. The state starts at rest with zero input.
    pub fn new(
        system: &LinearSystem,
        outputs: &[OutputDef],
        dt_s: f64,
        alpha: f64,
    ) -> Result<Self> {
        check_dt(dt_s)?;
        if !(0.0..=1.0 / 3.0).contains(&alpha) {
            return Err(Invalid::option("hht_alpha", alpha, "must lie in [0, 1/3]").into());
        }
        let n = system.dof();
        let nw = system.wheelsets();
        let beta = (1.0 + alpha).powi(2) / 4.0;
        let gamma = 0.5 + alpha;
        let nz = system.internal_states();
        let c = system.damping_time.clone();
        let k = system.stiffness.clone();
        let eff = &system.mass + (&c * (gamma * dt_s) + &k * (beta * dt_s * dt_s)) * (1.0 - alpha);
        let not_spd = || {
            Invalid::new(
                "model",
                "mass matrix",
                "M",
                "must be symmetric positive definite",
            )
        };
        let st = &system.internal;
        let kqz = st.coupling.clone();
        let kzq = kqz.transpose();
        let s_inv = if nz == 0 {
            eff.cholesky().ok_or_else(not_spd)?.inverse()
        } else {
            let mut full = DMatrix::zeros(n + nz, n + nz);
            full.view_mut((0, 0), (n, n)).copy_from(&eff);
            full.view_mut((0, n), (n, nz))
                .copy_from(&(&kqz * (1.0 - alpha)));
            full.view_mut((n, 0), (nz, n))
                .copy_from(&(&kzq * (0.5 * beta * dt_s * dt_s)));
            full.view_mut((n, n), (nz, nz))
                .copy_from(&(&st.damping / dt_s + &st.stiffness * 0.5));
            full.try_inverse().ok_or_else(|| {
                Invalid::new(
                    "model",
                    "internal states",
                    "C_z",
                    "the coupled HHT/trapezoidal matrix must be non-singular",
                )
            })?
        };
        let z_old = &st.damping / dt_s - &st.stiffness * 0.5;
        let ezd = st.track_displacement.clone();
        let z_static = crate::integrate::state_space::StateSpace::new(system, &[])?.z_static;
        let m_inv = system
            .mass
            .clone()
            .cholesky()
            .ok_or_else(not_spd)?
            .inverse();
        let mut input = DMatrix::zeros(n, 2 * nw);
        input
            .view_mut((0, 0), (n, nw))
            .copy_from(&system.track_displacement);
        input
            .view_mut((0, nw), (n, nw))
            .copy_from(&system.track_velocity);
        let mut out_s = DMatrix::zeros(outputs.len(), 3 * n + nz);
        let mut out_u = DMatrix::zeros(outputs.len(), 2 * nw);
        for (i, o) in outputs.iter().enumerate() {
            for j in 0..n {
                out_s[(i, j)] = o.q[j];
                out_s[(i, n + j)] = o.qd[j];
                out_s[(i, 2 * n + j)] = o.qdd[j];
            }
            for j in 0..nz {
                out_s[(i, 3 * n + j)] = o.z[j];
            }
            for j in 0..nw {
                out_u[(i, j)] = o.eta[j];
                out_u[(i, nw + j)] = o.etad[j];
            }
        }
        Ok(NewmarkIntegrator {
            dt: dt_s,
            alpha,
            beta,
            gamma,
            n,
            nw,
            nz,
            c,
            k,
            input,
            s_inv,
            kqz,
            kzq,
            z_old,
            ezd,
            z_static,
            z: DVector::zeros(nz),
            rhs_full: DVector::zeros(n + nz),
            sol_full: DVector::zeros(n + nz),
            d_sum: DVector::zeros(n),
            eta_old: DVector::zeros(nw),
            m_inv,
            out_s,
            out_u,
            s: DVector::zeros(3 * n + nz),
            f: DVector::zeros(n),
            f_next: DVector::zeros(n),
            u: DVector::zeros(2 * nw),
            blend_d: DVector::zeros(n),
            blend_v: DVector::zeros(n),
            rhs: DVector::zeros(n),
        })
    }
}

impl Integrator for NewmarkIntegrator {
    fn set_state(&mut self, q: &[f64], qd: &[f64], u: &[f64]) {
        let n = self.n;
        self.u.copy_from_slice(u);
        self.s.rows_mut(0, n).copy_from_slice(q);
        self.s.rows_mut(n, n).copy_from_slice(qd);
        self.f.gemv(1.0, &self.input, &self.u, 0.0);
        if self.nz > 0 {
            // Internal states at their quasi-static value for (q, η).
            let nw = self.nw;
            let mut qe = DVector::zeros(n + nw);
            qe.rows_mut(0, n).copy_from_slice(q);
            qe.rows_mut(n, nw).copy_from_slice(&u[..nw]);
            self.z = &self.z_static * qe;
            self.eta_old.copy_from_slice(&u[..nw]);
        }
        // a₀ = M⁻¹ (f₀ − C v₀ − K d₀ − K_qz z₀)
        self.rhs.copy_from(&self.f);
        self.rhs.gemv(-1.0, &self.c, &self.s.rows(n, n), 1.0);
        self.rhs.gemv(-1.0, &self.k, &self.s.rows(0, n), 1.0);
        if self.nz > 0 {
            self.rhs.gemv(-1.0, &self.kqz, &self.z, 1.0);
        }
        let a0 = &self.m_inv * &self.rhs;
        self.s.rows_mut(2 * n, n).copy_from(&a0);
        let nz = self.nz;
        self.s.rows_mut(3 * n, nz).copy_from(&self.z);
    }

    fn step(&mut self, u_next: &[f64]) {
        let (n, dt, al) = (self.n, self.dt, self.alpha);
        self.u.copy_from_slice(u_next);
        self.f_next.gemv(1.0, &self.input, &self.u, 0.0);
        {
            let d = self.s.rows(0, n);
            let v = self.s.rows(n, n);
            let a = self.s.rows(2 * n, n);
            // blend = (1−α)·predictor + α·current
            for i in 0..n {
                let d_pred = d[i] + dt * v[i] + dt * dt * (0.5 - self.beta) * a[i];
                let v_pred = v[i] + dt * (1.0 - self.gamma) * a[i];
                self.blend_d[i] = (1.0 - al) * d_pred + al * d[i];
                self.blend_v[i] = (1.0 - al) * v_pred + al * v[i];
            }
        }
        for i in 0..n {
            self.rhs[i] = (1.0 - al) * self.f_next[i] + al * self.f[i];
        }
        self.rhs.gemv(-1.0, &self.c, &self.blend_v, 1.0);
        self.rhs.gemv(-1.0, &self.k, &self.blend_d, 1.0);
        if self.nz > 0 {
            let (nz, nw) = (self.nz, self.nw);
            self.rhs.gemv(-al, &self.kqz, &self.z, 1.0);
            // d_k + d̃ (the predictor), for the trapezoidal internal-state equation.
            for i in 0..n {
                let d = self.s[i];
                let pred = d + dt * self.s[n + i] + dt * dt * (0.5 - self.beta) * self.s[2 * n + i];
                self.d_sum[i] = d + pred;
            }
            self.rhs_full.rows_mut(0, n).copy_from(&self.rhs);
            let mut rz = self.rhs_full.rows_mut(n, nz);
            rz.gemv(1.0, &self.z_old, &self.z, 0.0);
            rz.gemv(-0.5, &self.kzq, &self.d_sum, 1.0);
            rz.gemv(0.5, &self.ezd, &self.u.rows(0, nw), 1.0);
            rz.gemv(0.5, &self.ezd, &self.eta_old, 1.0);
            self.sol_full.gemv(1.0, &self.s_inv, &self.rhs_full, 0.0);
            self.blend_d.copy_from(&self.sol_full.rows(0, n));
            self.z.copy_from(&self.sol_full.rows(n, nz));
            self.eta_old.copy_from(&self.u.rows(0, nw));
            self.s.rows_mut(3 * n, nz).copy_from(&self.z);
        } else {
            // a_{k+1} = S⁻¹ rhs, written into blend_d (no longer needed) to avoid allocation.
            self.blend_d.gemv(1.0, &self.s_inv, &self.rhs, 0.0);
        }
        for i in 0..n {
            let a_old = self.s[2 * n + i];
            let a_new = self.blend_d[i];
            self.s[i] +=
                dt * self.s[n + i] + dt * dt * ((0.5 - self.beta) * a_old + self.beta * a_new);
            self.s[n + i] += dt * ((1.0 - self.gamma) * a_old + self.gamma * a_new);
            self.s[2 * n + i] = a_new;
        }
        std::mem::swap(&mut self.f, &mut self.f_next);
    }

    fn outputs(&self, y: &mut [f64]) {
        let mut yv = nalgebra::DVectorViewMut::from_slice(y, self.out_s.nrows());
        yv.gemv(1.0, &self.out_s, &self.s, 0.0);
        if self.nw > 0 {
            yv.gemv(1.0, &self.out_u, &self.u, 1.0);
        }
    }

    fn q(&self) -> Vec<f64> {
        self.s.rows(0, self.n).iter().copied().collect()
    }

    fn qd(&self) -> Vec<f64> {
        self.s.rows(self.n, self.n).iter().copied().collect()
    }

    fn is_finite(&self) -> bool {
        self.s.iter().all(|v| v.is_finite()) && self.z.iter().all(|v| v.is_finite())
    }
}
