//! Runs: one time-domain simulation, spectral runs, sweeps.

mod error;
pub mod trace;

pub use error::SimError;
