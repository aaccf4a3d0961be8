//! The discretised system with non-linear force inputs (immutable, shared by runs) and a run's
//! workspace (state, forces, scratch and statistics, sized once).

use nalgebra::{DMatrix, DVector};
use serde::Serialize;

use super::law::{self, Eval, Hold};
use super::solve::solve_in_place;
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

/// The exact step of the linear part with the non-linear elements' force inputs.
#[derive(Debug, Clone)]
pub struct NonlinearForm {
    ns: usize,
    nw: usize,
    nf: usize,
    n_out: usize,
    laws: Vec<Nonlinear>,
    names: Vec<String>,
    phi: DMatrix<f64>,
    g0: DMatrix<f64>,
    g1: DMatrix<f64>,
    gf0: DMatrix<f64>,
    gf1: DMatrix<f64>,
    /// Sensed `[δ_i, rate_i]` per element (2 n_f rows): from the state, the input `[η; η̇]`,
    /// the end-of-step forces.
    sx: DMatrix<f64>,
    su: DMatrix<f64>,
    sf: DMatrix<f64>,
    /// `S_x Γf0`, `S_x Γf1` (2 n_f × n_f).
    sg0: DMatrix<f64>,
    sg1: DMatrix<f64>,
    /// Outputs, row-major: on the state (n_out × n_s), the input (n_out × 2 n_w), the forces
    /// (n_out × n_f).
    out_x: Vec<f64>,
    out_u: Vec<f64>,
    out_f: Vec<f64>,
}

/// What a run's non-linear elements did (over the recorded steps).
#[derive(Debug, Clone, Default, Serialize, PartialEq)]
pub struct NonlinearStats {
    /// Steps taken.
    pub steps: u64,
    /// Mean Newton iterations per step.
    pub mean_iterations: f64,
    /// Most Newton iterations in a step.
    pub max_iterations: u64,
    /// Steps that did not converge within the iteration cap (0 expected).
    pub unconverged_steps: u64,
    /// Share of steps with at least one bump stop closed.
    pub closed_share: f64,
    /// Per element.
    pub elements: Vec<ElementStats>,
    #[serde(skip)]
    iterations: u64,
    #[serde(skip)]
    closed_steps: u64,
}

/// One non-linear element's record.
#[derive(Debug, Clone, Default, Serialize, PartialEq)]
pub struct ElementStats {
    /// Element name.
    pub name: String,
    /// `bump_stop` or `damper_curve`.
    pub kind: &'static str,
    /// Share of the steps in contact (a stop) or past the knee (a curve).
    pub active_share: f64,
    /// Contacts (a stop closing) or knee crossings (a curve leaving its zero-velocity slope).
    pub contacts: u64,
    /// Largest absolute force, N.
    pub max_force_n: f64,
    #[serde(skip)]
    active_steps: u64,
}

/// A run's state and scratch.
#[derive(Debug, Clone)]
pub struct NonlinearWorkspace {
    x: DVector<f64>,
    xn: DVector<f64>,
    u_prev: DVector<f64>,
    u: DVector<f64>,
    f_prev: DVector<f64>,
    f: DVector<f64>,
    s_prev: DVector<f64>,
    s: DVector<f64>,
    s_base: DVector<f64>,
    hold: Vec<Hold>,
    ev: Vec<Eval>,
    jac: Vec<f64>,
    rhs: Vec<f64>,
    active: Vec<bool>,
    /// Hold weights on the unknown forces, per element (scratch).
    w1: Vec<(f64, f64)>,
    /// Outputs of the block (rows × L, row-major): the linear outputs, then per element its
    /// force, deflection and flag.
    y: Vec<f64>,
    count: usize,
    stats: NonlinearStats,
}

impl NonlinearWorkspace {
    /// The outputs of the last block: slot `o`, its first `count` values.
    pub fn output(&self, o: usize) -> &[f64] {
        &self.y[o * L..o * L + self.count]
    }
    /// True when the state is finite.
    pub fn is_finite(&self) -> bool {
        self.x.iter().all(|v| v.is_finite())
    }
    /// The physical state `x`.
    pub fn state(&self) -> &[f64] {
        self.x.as_slice()
    }
    /// The element force inputs at the current step.
    pub fn forces(&self) -> &[f64] {
        self.f.as_slice()
    }
    /// The statistics since the last [`reset_stats`](Self::reset_stats).
    pub fn stats(&self) -> NonlinearStats {
        let mut s = self.stats.clone();
        let n = s.steps.max(1) as f64;
        s.mean_iterations = s.iterations as f64 / n;
        s.closed_share = s.closed_steps as f64 / n;
        for e in &mut s.elements {
            e.active_share = e.active_steps as f64 / n;
        }
        s
    }
    /// Starts the statistics afresh (at the start of the record).
    pub fn reset_stats(&mut self) {
        self.stats.steps = 0;
        self.stats.iterations = 0;
        self.stats.max_iterations = 0;
        self.stats.unconverged_steps = 0;
        self.stats.closed_steps = 0;
        for e in &mut self.stats.elements {
            e.active_steps = 0;
            e.contacts = 0;
            e.max_force_n = 0.0;
        }
    }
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
        let chol = system.mass.clone().cholesky().ok_or_else(|| {
            Invalid::new(
                "model",
                "mass matrix",
                "M",
                "must be symmetric positive definite",
            )
        })?;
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
            match &e.law {
                Nonlinear::DamperCurve {
                    series: Some((iz, _)),
                    ..
                } => {
                    // On the stroke equation: C_z ż = … − g·e_iz; senses ṡ = ż_iz.
                    let col = -cz_inv.column(*iz);
                    bf.view_mut((2 * n, i), (col.len(), 1)).copy_from(&col);
                    let r = 2 * n + iz;
                    sx.row_mut(2 * i + 1).copy_from(&ss.a.row(r));
                    su.view_mut((2 * i + 1, 0), (1, nw)).copy_from(&ss.b.row(r));
                }
                _ => {
                    // Generalised force −a·F on M q̈; senses δ̇ = a·(v + M⁻¹E_v η) + a₀·η̇.
                    let col = -chol.solve(a);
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
            if let Nonlinear::DamperCurve {
                series: Some((iz, _)),
                ..
            } = &elements[i].law
            {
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
                        kind: match law {
                            Nonlinear::BumpStop(_) => "bump_stop",
                            Nonlinear::DamperCurve { .. } => "damper_curve",
                        },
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
                let e = law::eval(&self.laws[i], ws.s[2 * i], ws.s[2 * i + 1]);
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
            ws.active[i] = law::active(&self.laws[i], ws.s[2 * i], ws.s[2 * i + 1], ws.f[i]);
        }
        ws.count = 0;
    }

    /// `I − G'·∂s/∂f` into `ws.jac` (row-major), the hold weights `w1` per element on the
    /// unknown forces (empty: only the direct dependence `S_f`).
    fn jacobian(&self, ws: &mut NonlinearWorkspace, w1: &[(f64, f64)]) {
        let nf = self.nf;
        for i in 0..nf {
            let e = ws.ev[i];
            for j in 0..nf {
                let (a1, b1) = w1.get(j).copied().unwrap_or((0.0, 0.0));
                let ds = |r: usize| a1 * self.sg0[(r, j)] + b1 * self.sg1[(r, j)] + self.sf[(r, j)];
                let g = e.d_deflection * ds(2 * i) + e.d_rate * ds(2 * i + 1);
                ws.jac[i * nf + j] = f64::from(u8::from(i == j)) - g;
            }
        }
    }

    /// One step to the input `u_next = [η; η̇]`; returns the Newton iterations.
    fn step(&self, ws: &mut NonlinearWorkspace, w1: &mut [(f64, f64)]) -> (usize, bool) {
        let (nw, nf) = (self.nw, self.nf);
        // The known part: Φ x_k + Γ0 η_k + Γ1 η_{k+1}.
        ws.xn.gemv(1.0, &self.phi, &ws.x, 0.0);
        ws.xn.gemv(1.0, &self.g0, &ws.u_prev.rows(0, nw), 1.0);
        ws.xn.gemv(1.0, &self.g1, &ws.u.rows(0, nw), 1.0);
        ws.s_base.gemv(1.0, &self.sx, &ws.xn, 0.0);
        ws.s_base.gemv(1.0, &self.su, &ws.u, 1.0);
        ws.f.copy_from(&ws.f_prev);
        for h in ws.hold.iter_mut() {
            *h = Hold::Linear;
        }
        let mut iterations = 0;
        let mut converged = false;
        while iterations < MAX_ITERATIONS {
            // s for the current forces and holds, then the holds for that s.
            let mut changed = false;
            for _ in 0..3 {
                self.sense(ws);
                changed = false;
                for i in 0..nf {
                    let p0 = law::penetration(&self.laws[i], ws.s_prev[2 * i]);
                    let p1 = law::penetration(&self.laws[i], ws.s[2 * i]);
                    let h = Hold::of(&self.laws[i], p0, p1);
                    if std::mem::discriminant(&h) != std::mem::discriminant(&ws.hold[i]) {
                        changed = true;
                    }
                    let rho = match ws.hold[i] {
                        Hold::Contact(_, r) => r,
                        _ => 0.0,
                    };
                    ws.hold[i] = h.with_damping_share(rho);
                }
                if !changed {
                    break;
                }
            }
            let mut worst: f64 = 0.0;
            for i in 0..nf {
                let e = law::eval(&self.laws[i], ws.s[2 * i], ws.s[2 * i + 1]);
                ws.ev[i] = e;
                ws.rhs[i] = -(ws.f[i] - e.f);
                worst = worst.max(ws.rhs[i].abs());
                // A closing's damping share, from the current iterate (frozen in the Jacobian).
                let h = ws.hold[i].with_damping_share(e.damping_share);
                if let (Hold::Contact(_, r0), Hold::Contact(_, r1)) = (ws.hold[i], h) {
                    changed |= (r0 - r1).abs() > 1e-9;
                }
                ws.hold[i] = h;
            }
            if worst <= TOLERANCE * (1.0 + ws.f.amax()) && !changed {
                converged = true;
                break;
            }
            iterations += 1;
            for (i, w) in w1.iter_mut().enumerate() {
                *w = ws.hold[i].weights().1;
            }
            self.jacobian(ws, w1);
            if !solve_in_place(&mut ws.jac, &mut ws.rhs) {
                break;
            }
            for i in 0..nf {
                ws.f[i] += ws.rhs[i];
            }
        }
        // The end state with the converged forces and holds.
        for i in 0..nf {
            let ((ak, bk), (a1, b1)) = ws.hold[i].weights();
            let (fk, f1) = (ws.f_prev[i], ws.f[i]);
            let (a, b) = (ak * fk + a1 * f1, bk * fk + b1 * f1);
            ws.xn.axpy(a, &self.gf0.column(i), 1.0);
            ws.xn.axpy(b, &self.gf1.column(i), 1.0);
        }
        std::mem::swap(&mut ws.x, &mut ws.xn);
        ws.s.gemv(1.0, &self.sx, &ws.x, 0.0);
        ws.s.gemv(1.0, &self.su, &ws.u, 1.0);
        ws.s.gemv(1.0, &self.sf, &ws.f, 1.0);
        (iterations, converged)
    }

    /// `s = s_base + Σ S_xΓ(hold) f` for the current forces and holds.
    fn sense(&self, ws: &mut NonlinearWorkspace) {
        ws.s.copy_from(&ws.s_base);
        for i in 0..self.nf {
            let ((ak, bk), (a1, b1)) = ws.hold[i].weights();
            let (fk, f1) = (ws.f_prev[i], ws.f[i]);
            let (a, b) = (ak * fk + a1 * f1, bk * fk + b1 * f1);
            ws.s.axpy(a, &self.sg0.column(i), 1.0);
            ws.s.axpy(b, &self.sg1.column(i), 1.0);
            ws.s.axpy(f1, &self.sf.column(i), 1.0);
        }
    }

    /// Advances `count` ≤ L steps to the inputs `eta`, `etad` (state-major, `eta[j·L + k]`),
    /// computing the outputs `rows` (indices below [`rows`](Self::rows)) into slots.
    pub fn advance(
        &self,
        ws: &mut NonlinearWorkspace,
        eta: &[f64],
        etad: &[f64],
        count: usize,
        rows: &[usize],
    ) {
        assert!(count <= L);
        let (nw, nf) = (self.nw, self.nf);
        let mut w1 = std::mem::take(&mut ws.w1);
        for k in 0..count {
            ws.u_prev.copy_from(&ws.u);
            for j in 0..nw {
                ws.u[j] = eta[j * L + k];
                ws.u[nw + j] = etad[j * L + k];
            }
            let (it, ok) = self.step(ws, &mut w1);
            let st = &mut ws.stats;
            st.steps += 1;
            st.iterations += it as u64;
            st.max_iterations = st.max_iterations.max(it as u64);
            st.unconverged_steps += u64::from(!ok);
            let mut closed = false;
            for i in 0..nf {
                let (d, r, f) = (ws.s[2 * i], ws.s[2 * i + 1], ws.f[i]);
                let act = law::active(&self.laws[i], d, r, f);
                let e = &mut st.elements[i];
                e.active_steps += u64::from(act);
                e.contacts += u64::from(act && !ws.active[i]);
                let total = law::total_force(&self.laws[i], f, r);
                e.max_force_n = e.max_force_n.max(total.abs());
                ws.active[i] = act;
                closed |= act && matches!(self.laws[i], Nonlinear::BumpStop(_));
            }
            st.closed_steps += u64::from(closed);
            ws.f_prev.copy_from(&ws.f);
            ws.s_prev.copy_from(&ws.s);
            for (slot, &o) in rows.iter().enumerate() {
                ws.y[slot * L + k] = self.row_value(ws, o);
            }
        }
        ws.w1 = w1;
        ws.count = count;
    }

    /// The outputs `rows` at the current state without stepping, into slot column 0.
    pub fn observe(&self, ws: &mut NonlinearWorkspace, rows: &[usize]) {
        for (slot, &o) in rows.iter().enumerate() {
            ws.y[slot * L] = self.row_value(ws, o);
        }
        ws.count = 1;
    }

    fn row_value(&self, ws: &NonlinearWorkspace, o: usize) -> f64 {
        let (ns, nu, nf) = (self.ns, 2 * self.nw, self.nf);
        if o < self.n_out {
            let dot = |m: &[f64], n: usize, v: &[f64]| -> f64 {
                m[o * n..(o + 1) * n]
                    .iter()
                    .zip(v)
                    .map(|(a, b)| a * b)
                    .sum()
            };
            return dot(&self.out_x, ns, ws.x.as_slice())
                + dot(&self.out_u, nu, ws.u.as_slice())
                + dot(&self.out_f, nf, ws.f.as_slice());
        }
        let i = (o - self.n_out) / 3;
        let (d, r, f) = (ws.s[2 * i], ws.s[2 * i + 1], ws.f[i]);
        match (o - self.n_out) % 3 {
            0 => law::total_force(&self.laws[i], f, r),
            1 => d,
            _ => f64::from(u8::from(law::active(&self.laws[i], d, r, f))),
        }
    }
}
