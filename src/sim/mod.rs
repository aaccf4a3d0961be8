//! Runs: one time-domain simulation, spectral runs, sweeps.

pub mod bars;
pub mod design;
pub mod fingerprint;
pub mod limits;
pub mod merge;
pub mod run;
pub mod spectral;
mod stepping;
pub mod study;
pub mod sweep;
pub mod trace;
