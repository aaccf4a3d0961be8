//! Linear analysis of the assembled system: modes, frequency responses, spectral response.

pub mod eigen;
pub mod frf;
pub mod golden;
pub mod modes;
pub mod spectrum;
