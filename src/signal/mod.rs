//! Signal processing: Welch PSD, second-order-section filters, comfort weightings.
//!
//! - [`welch`] / [`WelchAccumulator`]: one-sided PSD equal to `scipy.signal.welch` (periodic
//!   Hann, constant detrend, density scaling) for a given segment length and overlap.
//! - [`AnalogSos`] / [`SosFilter`]: analog second-order sections and their causal digital
//!   cascade, by [`Discretisation::Matched`] (default: matched-z poles and zeros, numerator
//!   fitted to the analog magnitude) or [`Discretisation::PrewarpedBilinear`] (textbook).
//! - [`Weighting`]: EN 12299 Wb/Wd/Wc, ISO 2631-1 Wk, ISO 2631-4 Wb, Sperling B_S/B_W with exact
//!   `|W(f)|` and digital filters.
//! - [`FilterBank`]: several cascades run side by side, a block of samples at a time (the same
//!   bits as each [`SosFilter`] alone).

mod bank;
mod biquad;
pub mod fft;
mod matched;
pub mod plan;
mod sos;
mod weighting;
mod welch;

pub use bank::FilterBank;
pub use biquad::{AnalogSection, Biquad};
pub use sos::{AnalogSos, Discretisation, SosFilter};
pub use weighting::Weighting;
pub use welch::{Psd, WelchAccumulator, WelchLanes, push_slices_together, welch};
