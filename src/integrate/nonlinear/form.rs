//! The discretised system with non-linear force inputs (immutable, shared by runs): built from
//! the linear part's state-space form and the elements, with one augmented exponential.

use nalgebra::{DMatrix, DVector};

use super::law::{Eval, Hold};
use super::solve::solve_in_place;
use super::workspace::{ElementStats, NonlinearStats, NonlinearWorkspace};
use crate::error::{Invalid, Result};
use crate::integrate::block::BLOCK_STEPS as L;
use crate::integrate::exact::Discretisation;
use crate::integrate::state_space::StateSpace;
use crate::model::assembly::NonlinearPlaced;
use crate::model::elements::Nonlinear;
use crate::model::system::{LinearSystem, OutputDef};

/// Newton iterations allowed per step before the step is counted as not converged.
pub const MAX_ITERATIONS: usize = 30;
/// Convergence: `|R|∞ ≤ TOLERANCE·(1 N + |f|∞)` on the force residual.
pub const TOLERANCE: f64 = 1e-10;

/// Largest `ω_c·Δt` of a closed stop the stepper accepts, `ω_c = sqrt(k·aᵀM⁻¹a)` its contact
/// frequency (rad/s): the stop's stiffness `k` on the effective mass `1/(aᵀM⁻¹a)` it acts on.
///
/// **Derivation.** A stiff closed stop dominates the motion along its joint, so there the step
/// is that of one mass `m` under the force `f = −k·δ`: the linear part is exact (a free mass)
/// and the force is held first-order over the step, which gives
/// `δ_{k+1} = δ_k + Δt·δ̇_k + Δt²·(f_k/3 + f_{k+1}/6)/m`, `δ̇_{k+1} = δ̇_k + Δt·(f_k + f_{k+1})/(2m)`:
/// Newmark's linear-acceleration scheme (β = 1/6, γ = 1/2). Its amplification has
/// `cos ω̄Δt = 1 − Ω²/(2(1 + Ω²/6))`, `Ω = ω_c·Δt`, so `ω̄/ω_c = 1 − Ω²/24 + O(Ω⁴)`: the contact
/// lasts `Ω²/24` too long, and the contact impulse and the energy are carried at that
/// frequency; past `Ω = sqrt(12)` the step is unstable (the state grows without bound, which is
/// what a stiff stop at the documented maximum did: 2.4e10 m/s² with exit 0). We accept a
/// contact frequency within 1 %: `Ω²/24 ≤ 0.01`, `Ω ≤ sqrt(0.24) = 0.49`, about 13 steps per
/// contact period (`tests/nonlinear_elements.rs` checks the contact time within 1 % just inside
/// the limit and the refusal just outside). The progressive term `k₃` raises the tangent
/// stiffness with the penetration; the check is on `k`, the stiffness at the closing.
pub const MAX_CONTACT_OMEGA_DT: f64 = 0.489_897_948_556_635_6; // sqrt(0.24)

/// The exact step of the linear part with the non-linear elements' force inputs.
#[derive(Debug, Clone)]
pub struct NonlinearForm {
    pub(super) ns: usize,
    pub(super) nw: usize,
    pub(super) nf: usize,
    pub(super) n_out: usize,
    pub(super) laws: Vec<Nonlinear>,
    pub(super) names: Vec<String>,
    pub(super) phi: DMatrix<f64>,
    pub(super) g0: DMatrix<f64>,
    pub(super) g1: DMatrix<f64>,
    pub(super) gf0: DMatrix<f64>,
    pub(super) gf1: DMatrix<f64>,
    /// Sensed `[δ_i, rate_i]` per element (2 n_f rows): from the state, the input `[η; η̇]`,
    /// the end-of-step forces.
    pub(super) sx: DMatrix<f64>,
    pub(super) su: DMatrix<f64>,
    pub(super) sf: DMatrix<f64>,
    /// `S_x Γf0`, `S_x Γf1` (2 n_f × n_f).
    pub(super) sg0: DMatrix<f64>,
    pub(super) sg1: DMatrix<f64>,
    /// Outputs, row-major: on the state (n_out × n_s), the input (n_out × 2 n_w), the forces
    /// (n_out × n_f).
    pub(super) out_x: Vec<f64>,
    pub(super) out_u: Vec<f64>,
    pub(super) out_f: Vec<f64>,
}

/// Refuses a stop of stiffness `k` (N/m) on the inverse effective mass `inv_mass` (`aᵀM⁻¹a`,
/// 1/kg) whose contact the step `dt_s` does not resolve ([`MAX_CONTACT_OMEGA_DT`]).
fn check_contact(name: &str, k: f64, inv_mass: f64, dt_s: f64) -> Result<()> {
    let omega = (k * inv_mass).sqrt();
    // A NaN (a non-finite mass or stiffness) is refused too.
    if omega.is_nan() || omega * dt_s > MAX_CONTACT_OMEGA_DT {
        let fs = 1.0 / dt_s;
        let mass = 1.0 / inv_mass;
        let f_c = omega / (2.0 * std::f64::consts::PI);
        let fs_min = omega / MAX_CONTACT_OMEGA_DT;
        let k_max = (MAX_CONTACT_OMEGA_DT / dt_s).powi(2) * mass;
        return Err(Invalid::option(
            "sample_rate_hz",
            format!("{fs} Hz"),
            format!(
                "element `{name}` (bump stop, stiffness_n_m = {k:e} N/m on an effective mass of {mass:.0} kg) closes at a contact frequency of {f_c:.0} Hz, which a step of 1/{fs} s does not resolve: the stepper needs ω_c·Δt ≤ {MAX_CONTACT_OMEGA_DT:.2} (contact frequency within 1 %, about 13 steps per contact period); raise the sample rate to at least {fs_min:.0} Hz or lower the stop's stiffness_n_m to at most {k_max:.3e} N/m"
            ),
        )
        .into());
    }
    Ok(())
}

fn row_major(m: &DMatrix<f64>) -> Vec<f64> {
    m.transpose().as_slice().to_vec()
}

impl NonlinearForm {
    /// Builds the form for `system` (its state-space form `ss` with `outputs`) and its
    /// non-linear `elements` at step `dt_s`.
    pub fn new(
        system: &LinearSystem,
        ss: &StateSpace,
        outputs: &[OutputDef],
        elements: &[NonlinearPlaced],
        dt_s: f64,
    ) -> Result<Self> {
        let n = ss.dof();
        let nw = ss.wheelsets();
        let ns = ss.state_size();
        let nf = elements.len();
        let chol = crate::integrate::state_space::mass_cholesky(system)?;
        let cz_inv = if ss.internal_states() > 0 {
            system
                .internal
                .damping
                .clone()
                .try_inverse()
                .ok_or_else(|| {
                    Invalid::new(
                        "model",
                        "internal-state damping",
                        "C_z",
                        "must be non-singular",
                    )
                })?
        } else {
            DMatrix::zeros(0, 0)
        };
        let mut bf = DMatrix::zeros(ns, nf);
        let mut sx = DMatrix::zeros(2 * nf, ns);
        let mut su = DMatrix::zeros(2 * nf, 2 * nw);
        let mut sf = DMatrix::zeros(2 * nf, nf);
        for (i, e) in elements.iter().enumerate() {
            let a = &e.joint.a;
            // δ = a·q + a₀·η.
            sx.view_mut((2 * i, 0), (1, n)).copy_from(&a.transpose());
            if !e.joint.a0.is_empty() {
                su.view_mut((2 * i, 0), (1, nw))
                    .copy_from(&e.joint.a0.transpose());
            }
            match e.law.stroke_state() {
                Some(iz) => {
                    // On the stroke equation: C_z ż = … − g·e_iz; senses ṡ = ż_iz.
                    let col = -cz_inv.column(iz);
                    bf.view_mut((2 * n, i), (col.len(), 1)).copy_from(&col);
                    let r = 2 * n + iz;
                    sx.row_mut(2 * i + 1).copy_from(&ss.a.row(r));
                    su.view_mut((2 * i + 1, 0), (1, nw)).copy_from(&ss.b.row(r));
                }
                None => {
                    // Generalised force −a·F on M q̈; senses δ̇ = a·(v + M⁻¹E_v η) + a₀·η̇.
                    let col = -chol.solve(a);
                    if let Some(k) = e.law.contact_stiffness() {
                        check_contact(&e.name, k, -a.dot(&col), dt_s)?;
                    }
                    bf.view_mut((n, i), (n, 1)).copy_from(&col);
                    sx.view_mut((2 * i + 1, n), (1, n))
                        .copy_from(&a.transpose());
                    let shift = a.transpose() * &ss.minv_ev;
                    su.view_mut((2 * i + 1, 0), (1, nw)).copy_from(&shift);
                    if !e.joint.a0.is_empty() {
                        su.view_mut((2 * i + 1, nw), (1, nw))
                            .copy_from(&e.joint.a0.transpose());
                    }
                }
            }
        }
        // The rates' direct dependence on the forces (ṡ through B_f's stroke rows).
        for i in 0..nf {
            if let Some(iz) = elements[i].law.stroke_state() {
                for j in 0..nf {
                    sf[(2 * i + 1, j)] = bf[(2 * n + iz, j)];
                }
            }
        }
        let mut b_aug = DMatrix::zeros(ns, nw + nf);
        b_aug.view_mut((0, 0), (ns, nw)).copy_from(&ss.b);
        b_aug.view_mut((0, nw), (ns, nf)).copy_from(&bf);
        let disc = Discretisation::first_order_hold(&ss.a, &b_aug, dt_s);
        let g0 = disc.gamma0.columns(0, nw).into_owned();
        let g1 = disc.gamma1.columns(0, nw).into_owned();
        let gf0 = disc.gamma0.columns(nw, nf).into_owned();
        let gf1 = disc.gamma1.columns(nw, nf).into_owned();
        // Outputs: y = C x + D u + D_f f, D_f from q̈'s share of v̇ (accelerations) and the
        // suspension force outputs the elements add to.
        let n_out = outputs.len();
        let mut out_f = DMatrix::zeros(n_out, nf);
        let bf_v = bf.rows(n, n).into_owned();
        for (o, def) in outputs.iter().enumerate() {
            let row = def.qdd.transpose() * &bf_v;
            out_f.row_mut(o).copy_from(&row);
        }
        for (i, e) in elements.iter().enumerate() {
            if let Some(name) = &e.force_output
                && let Some(o) = outputs.iter().position(|d| &d.name == name)
            {
                out_f[(o, i)] += 1.0;
            }
        }
        Ok(NonlinearForm {
            ns,
            nw,
            nf,
            n_out,
            laws: elements.iter().map(|e| e.law.clone()).collect(),
            names: elements.iter().map(|e| e.name.clone()).collect(),
            phi: disc.phi,
            sg0: &sx * &gf0,
            sg1: &sx * &gf1,
            g0,
            g1,
            gf0,
            gf1,
            sx,
            su,
            sf,
            out_x: row_major(&ss.out_x),
            out_u: row_major(&ss.out_u),
            out_f: row_major(&out_f),
        })
    }

    /// Number of non-linear elements.
    pub fn elements(&self) -> usize {
        self.nf
    }

    /// Element names.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Rows the form computes: the linear outputs, then 3 per element (force N, deflection m,
    /// flag).
    pub fn rows(&self) -> usize {
        self.n_out + 3 * self.nf
    }

    /// A workspace at rest.
    pub fn workspace(&self) -> NonlinearWorkspace {
        let (ns, nw, nf) = (self.ns, self.nw, self.nf);
        NonlinearWorkspace {
            x: DVector::zeros(ns),
            xn: DVector::zeros(ns),
            u_prev: DVector::zeros(2 * nw),
            u: DVector::zeros(2 * nw),
            f_prev: DVector::zeros(nf),
            f: DVector::zeros(nf),
            s_prev: DVector::zeros(2 * nf),
            s: DVector::zeros(2 * nf),
            s_base: DVector::zeros(2 * nf),
            hold: vec![Hold::Linear; nf],
            ev: vec![Eval::default(); nf],
            jac: vec![0.0; nf * nf],
            rhs: vec![0.0; nf],
            active: vec![false; nf],
            w1: vec![(0.0, 0.0); nf],
            y: vec![0.0; self.rows() * L],
            count: 0,
            stats: NonlinearStats {
                elements: self
                    .laws
                    .iter()
                    .zip(&self.names)
                    .map(|(law, name)| ElementStats {
                        name: name.clone(),
                        kind: law.type_name(),
                        active_label: law.active_label(),
                        ..Default::default()
                    })
                    .collect(),
                ..Default::default()
            },
        }
    }

    /// Sets the physical state `x` and the input `u = [η; η̇]`; the forces are solved for that
    /// state (a consistent start).
    pub fn set_state(&self, ws: &mut NonlinearWorkspace, x: &[f64], u: &[f64]) {
        ws.x.copy_from_slice(x);
        ws.u_prev.copy_from_slice(u);
        ws.u.copy_from_slice(u);
        // s = S_x x + S_u u + S_f f: solve for f with the state fixed.
        ws.s_base.gemv(1.0, &self.sx, &ws.x, 0.0);
        ws.s_base.gemv(1.0, &self.su, &ws.u, 1.0);
        ws.f.fill(0.0);
        for _ in 0..MAX_ITERATIONS {
            ws.s.copy_from(&ws.s_base);
            ws.s.gemv(1.0, &self.sf, &ws.f, 1.0);
            let mut worst: f64 = 0.0;
            for i in 0..self.nf {
                let e = self.laws[i].eval(ws.s[2 * i], ws.s[2 * i + 1]);
                ws.ev[i] = e;
                ws.rhs[i] = -(ws.f[i] - e.f);
                worst = worst.max(ws.rhs[i].abs());
            }
            if worst <= TOLERANCE * (1.0 + ws.f.amax()) {
                break;
            }
            self.jacobian(ws, &[]);
            if !solve_in_place(&mut ws.jac, &mut ws.rhs) {
                break;
            }
            for i in 0..self.nf {
                ws.f[i] += ws.rhs[i];
            }
        }
        ws.f_prev.copy_from(&ws.f);
        ws.s_prev.copy_from(&ws.s);
        for i in 0..self.nf {
            ws.active[i] = self.laws[i].active(ws.s[2 * i], ws.s[2 * i + 1], ws.f[i]);
        }
        ws.count = 0;
    }
}
