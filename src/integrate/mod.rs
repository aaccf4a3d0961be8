//! Time integration of the assembled linear system ([`LinearSystem`]).
//!
//! The schemes share one model and one input convention; a run's is chosen once, as a
//! [`scheme::Scheme`], and stepped through its [`scheme::Stepper`]:
//! - exact (default): the state-space form discretised exactly for an input that is piecewise
//!   linear in time (first-order hold), `x_{k+1} = Φ x_k + Γ0 u_k + Γ1 u_{k+1}`, with `Φ, Γ0,
//!   Γ1` from one augmented matrix exponential ([`exact::Discretisation`]) computed once per
//!   simulator, stepped in block form ([`block::BlockForm`], modal or dense);
//! - exact with non-linear force inputs ([`nonlinear::NonlinearForm`]: bump stops, damper
//!   curves);
//! - [`newmark::NewmarkIntegrator`]: Newmark-β / HHT-α on the second-order form, for checking.
//!
//! The input at each time step is `u = [η_1 … η_nw, η̇_1 … η̇_nw]`: the track elevation (m) and its
//! time derivative (m/s) under each wheelset. Each step is a few dense mat-vec products on
//! buffers sized once; nothing allocates in the step.
//!
//! [`LinearSystem`]: crate::model::system::LinearSystem

pub mod block;
pub mod exact;
pub mod modal;
pub mod newmark;
pub mod nonlinear;
pub mod scheme;
pub mod state_space;

/// Which time integrator a run uses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum IntegratorKind {
    /// Exact state-space discretisation with first-order hold on the track input.
    Exact,
    /// HHT-α on the second-order form; `alpha` in `[0, 1/3]`, 0 is the trapezoidal rule
    /// (Newmark average acceleration, β = 1/4, γ = 1/2).
    Newmark {
        /// Numerical dissipation parameter α (Hilber–Hughes–Taylor), `0 ≤ α ≤ 1/3`.
        alpha: f64,
    },
}

impl IntegratorKind {
    /// Name used at the interface (`exact`, `newmark`).
    pub fn name(&self) -> &'static str {
        match self {
            IntegratorKind::Exact => "exact",
            IntegratorKind::Newmark { .. } => "newmark",
        }
    }
}

/// A time integrator of the assembled system stepped one sample at a time, owning only its
/// state and scratch (HHT-α; [`scheme::Stepper::Sample`] drives it).
pub trait Integrator: Send {
    /// Sets the state: coordinates `q`, velocities `q̇` and the input `u` at the current time.
    fn set_state(&mut self, q: &[f64], qd: &[f64], u: &[f64]);
    /// Advances one step to the input `u_next` (at `t + Δt`).
    fn step(&mut self, u_next: &[f64]);
    /// Writes the outputs (one per [`OutputDef`](crate::model::system::OutputDef) given at
    /// construction) at the current time into `y`.
    fn outputs(&self, y: &mut [f64]);
    /// Coordinates `q` at the current time.
    fn q(&self) -> Vec<f64>;
    /// Velocities `q̇` at the current time.
    fn qd(&self) -> Vec<f64>;
    /// True when every state component is finite.
    fn is_finite(&self) -> bool;
}
