//! Outputs: atomic files, CSV, MCAP, SVG plots.

pub mod atomic;
mod error;

pub use error::IoError;
