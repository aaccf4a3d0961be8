//! Signal processing: Welch PSD, second-order-section filters, comfort weightings.

mod error;

pub use error::SignalError;
