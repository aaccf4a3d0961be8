//! Parameter studies (`railride study`): speeds × variants × parameter sets, where a set gives
//! values to parameter paths ([`crate::model::paths`]) from grids (cartesian) or from
//! distributions sampled by a design ([`crate::study`]). Every run is the sweep's: spectral or
//! time domain, the same comfort indices. Deterministic for any thread count and shard split:
//! the sets are drawn from the plan alone, runs are kept by index.
//!
//! What it answers ([`answer`]): per variant, speed, position and index the distribution of the
//! index over the sets and of each variant's paired benefit against `base` (the same set's
//! `base` run minus the variant's: positive is better), the probability that the variant is
//! better, standardised regression coefficients on the sampled parameters, first-order and
//! total Sobol' indices from a Saltelli design, and a one-at-a-time sweep of each sampled
//! parameter from its P5 to its P95 (the others at their medians: the tornado chart).

pub mod answer;
mod merge;
mod plan;
mod run;

pub use answer::{Answer, Oat, Sensitivity, StudyPosition, StudyRun};
pub use merge::merge;
pub use plan::{GridParam, ParamKind, SampledParam, StudyOptions, StudyParam, StudyPlan, sets};
pub use run::{Study, StudyOutput};

/// Largest number of parameter sets a study evaluates (sets × variants × speeds runs follow).
pub const MAX_SETS: usize = 1 << 16;
/// Largest number of runs (sets × variants × speeds × seeds).
pub const MAX_RUNS: usize = 1 << 22;
