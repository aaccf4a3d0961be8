//! Track irregularities: standard PSDs, seeded synthesis, measured profiles, isolated defects.
//!
//! ```text
//! tracks/NAME.toml ─▶ spec::TrackSpec ─▶ TrackModel ─┬─ psd_spatial(Ω), psd_time(f, v)   (spectral method)
//!   (serde, unknown        (validated, SI,           └─ synthesise(start, length, seed) ─▶ Profile
//!    keys rejected)         Send + Sync)                  elevation(s), slope(s)          (time domain)
//! ```
//!
//! - [`psd`]: ORE B176 / ERRI low and high level, FRA classes 1–6, TB/T 3352, tabulated; one-sided
//!   in Ω (rad/m); conversions to cycle/m and to time frequency at a speed.
//! - [`synth`]: random-phase inverse FFT over the band, ChaCha20-seeded, bit-reproducible.
//! - [`Profile`]: cubic Hermite between nodes with exact node slopes; slope = d(elevation)/ds;
//!   read per sample (the reference) or a block of steps at a time (the time loop).
//! - [`measured`]: a CSV of distance and elevation, resampled to the run's grid.
//! - [`defect`]: raised-cosine dips and bumps superposed on the profile.
//! - [`stream`]: the profile of a run of any length in bounded memory: the one-shot synthesis
//!   for a run that fits in one block, cross-faded independent blocks past it.
//! - [`check`]: Welch PSD of a profile per one-third-octave band against the target.
//!
//! All wheelsets read **one** profile, delayed by their distance behind the leading wheelset;
//! the simulator asks for a profile from −max offset so every wheelset starts on it.

pub mod check;
pub mod defect;
pub mod measured;
mod model;
mod profile;
pub mod psd;
pub mod spec;
pub mod stream;
pub mod synth;
mod validate;

pub use defect::{Defect, DefectShape};
pub use model::{
    DEFAULT_LAMBDA_MAX_M, DEFAULT_LAMBDA_MIN_M, DEFAULT_SAMPLES_PER_LAMBDA_MIN, Excitation,
    MIN_PERIOD_IN_LAMBDA_MAX, MIN_SAMPLES_PER_LAMBDA_MIN, TrackModel,
};
pub use profile::{Extension, Profile};
pub use psd::Psd;
pub use stream::ProfileStream;
