//! The vehicle model: carbody beam, anti-bending bars, suspensions, assembly into a
//! [`system::LinearSystem`].

mod error;
pub mod system;

pub use error::ModelError;
