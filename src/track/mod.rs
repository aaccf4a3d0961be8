//! Track irregularities: standard PSDs, seeded synthesis, measured profiles, isolated defects.

mod error;

pub use error::TrackError;
