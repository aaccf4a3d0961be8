//! Model updating from a test (`railride identify`): free parameters of a vehicle file
//! identified from measured modes and frequency responses by weighted least squares, with
//! their uncertainty, and the updated model checked on targets that were not fitted.
//!
//! ```text
//! TARGETS.toml ─▶ targets (validated; FRF curves read: curve)
//!                     │
//! VEHICLE.toml ─▶ problem: free paths set in the file, each target's variant built,
//!                     │    each target measured on it (measure) ─▶ weighted residuals
//!                     ▼
//!                 lm: Levenberg–Marquardt in ln x (bounds) ─▶ stats: (JᵀJ)⁻¹, correlation,
//!                     │                                        identifiability warnings
//!                     ▼
//!                 Report (+ validation targets) ─▶ output: the updated vehicle file
//! ```
//!
//! The pieces stand alone: [`lm::fit`] and [`stats::statistics`] work on any
//! [`lm::Evaluate`] (the tests check their coverage on closed-form models), [`problem::Problem`]
//! is the vehicle as such a model.

pub mod curve;
pub mod lm;
pub mod measure;
pub mod stats;
pub mod targets;
