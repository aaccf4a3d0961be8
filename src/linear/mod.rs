//! Linear analysis of the assembled system: modes, frequency responses, spectral response.

pub mod eigen;
pub mod frf;
pub mod golden;
pub mod linearise;
pub mod modes;
pub mod spectrum;
