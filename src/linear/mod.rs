//! Linear analysis of the assembled system: modes, frequency responses, spectral response.

pub mod spectrum;
