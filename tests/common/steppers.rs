//! The shipped steppers behind one small interface for the integrator tests, and the oracle:
//! one plain dense exact stepper (`x ← Φ x + Γ0 u_k + Γ1 u_{k+1}`, `y = C x + D u`, nalgebra
//! products, nothing else) that lives here only, so the shipped ones are checked against the
//! textbook form of the same discretisation.

use nalgebra::{DMatrix, DVector};
use railride::integrate::block::{BLOCK_STEPS as L, FormChoice, block_form};
use railride::integrate::exact::Discretisation;
use railride::integrate::modal::StepperInfo;
use railride::integrate::newmark::NewmarkIntegrator;
use railride::integrate::nonlinear::NonlinearForm;
use railride::integrate::scheme::{Scheme, Stepper};
use railride::integrate::state_space::StateSpace;
use railride::model::assembly::NonlinearPlaced;
use railride::model::elements::{BumpStop, Joint, Nonlinear};
use railride::model::system::{LinearSystem, OutputDef};

/// Which stepper.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Kind {
    /// The exact block form in modal coordinates (asserted: the form chosen is modal).
    Modal,
    /// The exact block form with the dense transition.
    Dense,
    /// The non-linear form with one bump stop whose clearance (10 m) is never reached.
    Nonlinear,
    /// HHT-α.
    Newmark {
        /// α.
        alpha: f64,
    },
    /// The plain dense oracle of this file.
    Oracle,
}

impl Kind {
    /// The shipped exact steppers and the oracle.
    pub const EXACT: [Kind; 4] = [Kind::Modal, Kind::Dense, Kind::Nonlinear, Kind::Oracle];
}

/// A stepper driven one step at a time.
pub enum Run {
    /// A shipped scheme's stepper (it borrows the scheme, leaked: tests only).
    Shipped {
        stepper: Stepper<'static>,
        ss: StateSpace,
        scheme: &'static Scheme,
        n_out: usize,
        eta: Vec<f64>,
        etad: Vec<f64>,
        rows: Vec<usize>,
    },
    /// The oracle.
    Oracle(Oracle),
}

impl Run {
    /// The stepper `kind` for `sys` with `outputs` at step `dt`, at rest with zero input.
    pub fn new(kind: Kind, sys: &LinearSystem, outputs: &[OutputDef], dt: f64) -> Run {
        let ss = StateSpace::new(sys, outputs).unwrap();
        let disc = Discretisation::first_order_hold(&ss.a, &ss.b, dt);
        let scheme = match kind {
            Kind::Oracle => return Run::Oracle(Oracle::new(ss, disc)),
            Kind::Modal => {
                let form = block_form(&ss, &disc, FormChoice::Auto);
                assert_eq!(form.info().form, "modal", "{:?}", form.info());
                Scheme::Exact(form)
            }
            Kind::Dense => Scheme::Exact(block_form(&ss, &disc, FormChoice::Dense)),
            Kind::Nonlinear => {
                let n = sys.dof();
                let mut a = DVector::zeros(n);
                a[0] = 1.0;
                let stop = NonlinearPlaced {
                    name: "inactive stop".into(),
                    law: Nonlinear::BumpStop(BumpStop {
                        // Never reached; soft enough for the step limit of a stiff stop
                        // (ω_c·Δt ≤ 0.49) at every step the tests take.
                        clearance_m: 10.0,
                        stiffness_n_m: 1e3,
                        progressive_n_m3: 0.0,
                        damping_n_s_m: 1e3,
                        rebound_clearance_m: Some(10.0),
                    }),
                    joint: Joint {
                        a,
                        a0: DVector::zeros(sys.wheelsets()),
                    },
                    force_output: None,
                };
                let form = NonlinearForm::new(sys, &ss, outputs, &[stop], dt).unwrap();
                let info = StepperInfo {
                    form: "nonlinear".into(),
                    states: ss.state_size(),
                    condition: None,
                    reason: None,
                };
                Scheme::Nonlinear { form, info }
            }
            Kind::Newmark { alpha } => {
                Scheme::Newmark(NewmarkIntegrator::new(sys, outputs, dt, alpha).unwrap())
            }
        };
        let scheme: &'static Scheme = Box::leak(Box::new(scheme));
        let n = sys.dof();
        let nw = sys.wheelsets();
        let zeros = vec![0.0; n];
        let stepper = scheme.start(
            &ss,
            outputs.len(),
            (&zeros, &zeros),
            (&vec![0.0; nw], &vec![0.0; nw]),
        );
        Run::Shipped {
            stepper,
            ss,
            scheme,
            n_out: outputs.len(),
            eta: vec![0.0; nw * L],
            etad: vec![0.0; nw * L],
            rows: (0..outputs.len()).collect(),
        }
    }

    /// Sets coordinates `q`, velocities `qd` and the input `u = [η; η̇]` at the current time.
    pub fn set_state(&mut self, q: &[f64], qd: &[f64], u: &[f64]) {
        match self {
            Run::Shipped {
                stepper,
                ss,
                scheme,
                n_out,
                ..
            } => {
                let nw = u.len() / 2;
                *stepper = scheme.start(ss, *n_out, (q, qd), (&u[..nw], &u[nw..]));
            }
            Run::Oracle(o) => o.set_state(q, qd, u),
        }
    }

    /// One step to the input `u_next = [η; η̇]` at `t + Δt`.
    pub fn step(&mut self, u_next: &[f64]) {
        match self {
            Run::Shipped {
                stepper,
                eta,
                etad,
                rows,
                ..
            } => {
                load_input(u_next, eta, etad);
                stepper.advance(eta, etad, 1, rows);
            }
            Run::Oracle(o) => o.step(u_next),
        }
    }

    /// The outputs after the last step (or, before any step, at the state set: then the
    /// shipped steppers observe with the input last given).
    pub fn outputs(&self, y: &mut [f64]) {
        match self {
            Run::Shipped { stepper, .. } => {
                for (o, v) in y.iter_mut().enumerate() {
                    *v = stepper.output(o)[0];
                }
            }
            Run::Oracle(o) => o.outputs(y),
        }
    }

    /// The outputs at the current state without stepping, the input `u = [η; η̇]` held.
    pub fn observe(&mut self, u: &[f64], y: &mut [f64]) {
        match self {
            Run::Shipped {
                stepper,
                eta,
                etad,
                rows,
                ..
            } => {
                load_input(u, eta, etad);
                stepper.observe(eta, etad, rows);
            }
            Run::Oracle(_) => {}
        }
        self.outputs(y);
    }
}

/// The plain dense exact stepper: state, the input at the current step, scratch.
pub struct Oracle {
    ss: StateSpace,
    disc: Discretisation,
    x: DVector<f64>,
    u: DVector<f64>,
}

impl Oracle {
    fn new(ss: StateSpace, disc: Discretisation) -> Oracle {
        let ns = ss.a.nrows();
        let nu = 2 * ss.wheelsets();
        Oracle {
            ss,
            disc,
            x: DVector::zeros(ns),
            u: DVector::zeros(nu),
        }
    }

    fn set_state(&mut self, q: &[f64], qd: &[f64], u: &[f64]) {
        self.x = self.ss.state_from(q, qd, u);
        self.u.copy_from_slice(u);
    }

    fn step(&mut self, u_next: &[f64]) {
        let nw = self.ss.wheelsets();
        let eta = |u: &DVector<f64>| u.rows(0, nw).into_owned();
        let next = DVector::from_column_slice(u_next);
        self.x = &self.disc.phi * &self.x
            + &self.disc.gamma0 * eta(&self.u)
            + &self.disc.gamma1 * eta(&next);
        self.u = next;
    }

    fn outputs(&self, y: &mut [f64]) {
        let out: DVector<f64> = &self.ss.out_x * &self.x + &self.ss.out_u * &self.u;
        y.copy_from_slice(out.as_slice());
    }
}

/// Outputs: every coordinate's displacement, then every coordinate's velocity (for energies).
pub fn state_outputs(sys: &LinearSystem) -> Vec<OutputDef> {
    let n = sys.dof();
    let mut outs: Vec<OutputDef> = (0..n).map(|i| super::disp_output(sys, i)).collect();
    for i in 0..n {
        let mut o = super::disp_output(sys, i);
        o.qd = o.q.clone();
        o.q = DVector::zeros(n);
        o.name = format!("q{i}_vel");
        outs.push(o);
    }
    outs
}

/// Mechanical energy `½ q̇ᵀMq̇ + ½ qᵀKq` from [`state_outputs`]' values.
pub fn energy(sys: &LinearSystem, y: &[f64]) -> f64 {
    let n = sys.dof();
    let q = DVector::from_column_slice(&y[..n]);
    let v = DVector::from_column_slice(&y[n..2 * n]);
    let m: &DMatrix<f64> = &sys.mass;
    0.5 * (v.transpose() * m * &v)[0] + 0.5 * (q.transpose() * &sys.stiffness * &q)[0]
}

/// `u = [η; η̇]` into the shipped steppers' lane buffers (lane 0 of each wheelset).
fn load_input(u: &[f64], eta: &mut [f64], etad: &mut [f64]) {
    let nw = u.len() / 2;
    for j in 0..nw {
        eta[j * L] = u[j];
        etad[j * L] = u[nw + j];
    }
}
