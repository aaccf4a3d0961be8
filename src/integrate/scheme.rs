//! One stepper per scheme, chosen once: a [`Scheme`] is what a prepared simulator holds (the
//! exact discretisation in block form, the exact linear part with non-linear force inputs, or
//! HHT-α), and [`Scheme::start`] gives a run its [`Stepper`] at an initial state. The time loop
//! (`sim::stepping`) and the integrator tests drive every scheme through the same [`Stepper`]
//! calls, a block of up to [`BLOCK_STEPS`] steps at a time.

use super::Integrator;
use super::IntegratorKind;
use super::block::{BLOCK_STEPS as L, BlockForm, BlockWorkspace};
use super::modal::StepperInfo;
use super::newmark::NewmarkIntegrator;
use super::nonlinear::{NonlinearForm, NonlinearWorkspace};
use super::state_space::StateSpace;

/// How the runs of a prepared system step (immutable, shared read-only by runs).
// One per prepared simulator, built once and never moved in a loop: the variants' sizes (a few
// hundred bytes of matrix headers) do not matter.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone)]
pub enum Scheme {
    /// Exact discretisation (first-order hold), modal or dense block products.
    Exact(BlockForm),
    /// Exact linear part with non-linear force inputs, Newton on the forces per step.
    Nonlinear {
        /// The form.
        form: NonlinearForm,
        /// What the run reports as its stepper.
        info: StepperInfo,
    },
    /// HHT-α on the second-order form, one sample at a time: the integrator at rest, copied
    /// for each run.
    Newmark(NewmarkIntegrator),
}

impl Scheme {
    /// The integrator kind the scheme implements (the non-linear form is the exact one).
    pub fn kind(&self) -> IntegratorKind {
        match self {
            Scheme::Exact(_) | Scheme::Nonlinear { .. } => IntegratorKind::Exact,
            Scheme::Newmark(integ) => IntegratorKind::Newmark {
                alpha: integ.alpha(),
            },
        }
    }

    /// The exact schemes' stepping form (modal, dense or non-linear, and why); `None` for
    /// HHT-α.
    pub fn info(&self) -> Option<&StepperInfo> {
        match self {
            Scheme::Exact(form) => Some(form.info()),
            Scheme::Nonlinear { info, .. } => Some(info),
            Scheme::Newmark(_) => None,
        }
    }

    /// Rows a stepper computes: the outputs, then for the non-linear form 3 per element
    /// (force N, deflection m, flag).
    pub fn rows(&self, outputs: usize) -> usize {
        match self {
            Scheme::Nonlinear { form, .. } => form.rows(),
            _ => outputs,
        }
    }

    /// A run's stepper at coordinates `q`, velocities `qd` and the input `η`, `η̇` (one value
    /// per wheelset) at the current time; `ss` is the state-space form the scheme was built
    /// from, `outputs` its number of outputs.
    pub fn start(
        &self,
        ss: &StateSpace,
        outputs: usize,
        (q, qd): (&[f64], &[f64]),
        (eta, etad): (&[f64], &[f64]),
    ) -> Stepper<'_> {
        let mut u = eta.to_vec();
        u.extend_from_slice(etad);
        match self {
            Scheme::Exact(form) => {
                // x = [q; q̇ − M⁻¹E_v η].
                let x = ss.state_from(q, qd, &u);
                let mut ws = Box::new(form.workspace());
                form.set_state(&mut ws, x.as_slice(), eta, etad);
                Stepper::Block { form, ws }
            }
            Scheme::Nonlinear { form, .. } => {
                let x = ss.state_from(q, qd, &u);
                let mut ws = Box::new(form.workspace());
                form.set_state(&mut ws, x.as_slice(), &u);
                Stepper::Nonlinear { form, ws }
            }
            Scheme::Newmark(integ) => {
                let mut integ = Box::new(integ.clone());
                integ.set_state(q, qd, &u);
                Stepper::sample(integ, outputs, eta.len())
            }
        }
    }
}

/// What advances a run's state over a block: a scheme's form with the run's workspace.
pub enum Stepper<'f> {
    /// Exact discretisation, block products.
    Block {
        /// The form.
        form: &'f BlockForm,
        /// The run's state and scratch.
        ws: Box<BlockWorkspace>,
    },
    /// Exact linear part with non-linear force inputs (Newton per step).
    Nonlinear {
        /// The form.
        form: &'f NonlinearForm,
        /// The run's state and scratch.
        ws: Box<NonlinearWorkspace>,
    },
    /// Any [`Integrator`], one sample at a time.
    Sample {
        /// The integrator with the run's state.
        integ: Box<dyn Integrator>,
        /// Outputs of the block, output-major (n_y × L).
        y: Vec<f64>,
        /// One step's input.
        u: Vec<f64>,
        /// One step's outputs.
        out: Vec<f64>,
        /// Steps in the last block.
        count: usize,
    },
}

impl Stepper<'_> {
    /// A sample-by-sample stepper around `integ` with `n_out` outputs and `nw` wheelsets.
    pub fn sample(integ: Box<dyn Integrator>, n_out: usize, nw: usize) -> Self {
        Stepper::Sample {
            integ,
            y: vec![0.0; n_out * L],
            u: vec![0.0; 2 * nw],
            out: vec![0.0; n_out],
            count: 0,
        }
    }

    /// Advances `count` ≤ [`BLOCK_STEPS`](super::block::BLOCK_STEPS) steps to the inputs `eta`,
    /// `etad` (wheelset-major: `eta[j·L + k]` is wheelset j at the block's step k), then
    /// computes the outputs `rows` at each of those steps, slot `o` for `rows[o]` (read with
    /// [`output`](Self::output)).
    pub fn advance(&mut self, eta: &[f64], etad: &[f64], count: usize, rows: &[usize]) {
        match self {
            Stepper::Block { form, ws } => form.advance(ws, eta, etad, count, rows),
            Stepper::Nonlinear { form, ws } => form.advance(ws, eta, etad, count, rows),
            Stepper::Sample {
                integ,
                y,
                u,
                out,
                count: c,
            } => {
                let nw = u.len() / 2;
                for b in 0..count {
                    for j in 0..nw {
                        u[j] = eta[j * L + b];
                        u[nw + j] = etad[j * L + b];
                    }
                    integ.step(u);
                    if !rows.is_empty() {
                        integ.outputs(out);
                        for (slot, &o) in rows.iter().enumerate() {
                            y[slot * L + b] = out[o];
                        }
                    }
                }
                *c = count;
            }
        }
    }

    /// The outputs `rows` at the current state (no step), into column 0 (`eta`, `etad` hold
    /// the current input in their column 0).
    pub fn observe(&mut self, eta: &[f64], etad: &[f64], rows: &[usize]) {
        match self {
            Stepper::Block { form, ws } => form.observe(ws, eta, etad, rows),
            Stepper::Nonlinear { form, ws } => form.observe(ws, rows),
            Stepper::Sample {
                integ,
                y,
                out,
                count,
                ..
            } => {
                integ.outputs(out);
                for (slot, &o) in rows.iter().enumerate() {
                    y[slot * L] = out[o];
                }
                *count = 1;
            }
        }
    }

    /// Slot `o` of the last block's outputs (or of the last observation).
    pub fn output(&self, o: usize) -> &[f64] {
        match self {
            Stepper::Block { ws, .. } => ws.output(o),
            Stepper::Nonlinear { ws, .. } => ws.output(o),
            Stepper::Sample { y, count, .. } => &y[o * L..o * L + count],
        }
    }

    /// The record starts: statistics count from here.
    pub fn start_record(&mut self) {
        if let Stepper::Nonlinear { ws, .. } = self {
            ws.reset_stats();
        }
    }

    /// True when every state component is finite.
    pub fn is_finite(&self) -> bool {
        match self {
            Stepper::Block { ws, .. } => ws.is_finite(),
            Stepper::Nonlinear { ws, .. } => ws.is_finite(),
            Stepper::Sample { integ, .. } => integ.is_finite(),
        }
    }
}
