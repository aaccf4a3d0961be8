//! The numerical core of parameter studies, with no knowledge of vehicles: distributions of the
//! parameters, designs on the unit hypercube, Saltelli sampling and Sobol' indices, standardised
//! regression coefficients and summaries. It uses only `numeric` and `error`, so it is tested on
//! closed-form functions (`tests/study_estimators.rs`: Ishigami, linear models) through the
//! same code the model studies run.
//!
//! ```text
//!  --sample 'PATH~normal(mu,sigma)' ─▶ Distribution::parse
//!  --design lhs|sobol|random, seed  ─▶ design::unit_points (n × d in (0,1))  ─┐
//!  saltelli::sample (n·(d+2) × d)   ─▶  quantile(u) per parameter ─▶ model ──┼─▶ y
//!                      summary::Summary::of(y), regression::src(x, y), saltelli::analyze(y)
//! ```
//!
//! - [`distribution`]: [`Distribution`] (`normal`, `uniform`, `lognormal`, `triangular`), its
//!   text form, quantile, mean and standard deviation;
//! - [`design`]: [`Design`] (`random`, `lhs`, `sobol`) and [`design::unit_points`], seeded and
//!   the same on every machine; the unscrambled Sobol' sequence ([`design::sobol`]);
//! - [`saltelli`]: the Saltelli sample for first-order and total indices and, with
//!   [`saltelli::analyze`], the indices and their bootstrap intervals (SALib's conventions);
//! - [`regression`]: standardised regression coefficients and `R²`;
//! - [`summary`]: mean, standard deviation, P5/P50/P95 and the fractions below and above zero.
//!
//! Seeds: every random use of a seed reads its own ChaCha12 stream (`rng`), so the same seed
//! for the design and for the bootstrap does not correlate them.

pub mod design;
pub mod distribution;
mod normal;
pub mod points;
pub mod regression;
mod rng;
pub mod saltelli;
pub mod sobol_directions;
pub mod sobol_indices;
pub mod sobol_sequence;
pub mod summary;

pub use design::Design;
pub use distribution::Distribution;
pub use points::Points;
pub use regression::{Src, src};
pub use saltelli::SobolIndices;
pub use summary::Summary;

/// The standard normal quantile `Φ⁻¹(p)` (Wichura's AS 241), for `p` in (0, 1).
pub fn inverse_normal(p: f64) -> f64 {
    normal::inverse_normal(p)
}
