//! Time integration with non-linear force elements (bump stops, damper curves): the linear part
//! keeps its exact first-order-hold discretisation, the elements' forces enter as inputs with a
//! first-order hold too, and the end-of-step forces are solved implicitly by Newton's method on
//! the small vector of element forces (`docs/nonlinear.md`).
//!
//! ```text
//! ẋ = A x + B η + B_f f,        f = G(s),   s = S_x x + S_u [η; η̇] + S_f f
//! x_{k+1} = Φ x_k + Γ0 η_k + Γ1 η_{k+1} + Γf0 f_k + Γf1 f_{k+1}
//! s_{k+1} = s* + (S_x Γf1 + S_f) f_{k+1}          (s* known from step k)
//! R(f) = f − G(s* + J f) = 0,   Newton: (I − G'(s) J) Δf = −R
//! ```
//!
//! Each element senses two quantities, its deflection `δ` and a rate (`δ̇`, or the dashpot
//! stroke rate `ṡ` of a damper on bushes, which depends on the element's own force: `S_f`). The
//! Jacobian `J` is constant (n_f × n_f per sensed quantity), so a Newton iteration costs a few
//! n_f-sized products; the n_s-sized products happen once per step. With smooth characteristics
//! the scheme is the trapezoidal rule on the force input over an exact linear step: second
//! order. At a stop's contact or release inside a step the force's first-order hold is replaced
//! by the one with the same impulse and first moment as the force ramp that starts (or ends) at
//! the crossing instant located by linear interpolation of the penetration, a contact
//! damping's jump held as a step from that instant (module `law`): no energy is created at the
//! edge and there is no chatter.

mod form;
mod law;
mod solve;
mod step;
mod workspace;

pub use form::{MAX_CONTACT_OMEGA_DT, MAX_ITERATIONS, NonlinearForm, TOLERANCE};
pub use workspace::{ElementStats, NonlinearStats, NonlinearWorkspace};
