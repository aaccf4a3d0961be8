//! # railride — vertical ride comfort of railway coaches with a flexible carbody
//!
//! railride couples a flexible (Euler–Bernoulli or Timoshenko) carbody, optionally carrying an
//! anti-bending bar system, to lumped bogies, wheelsets and suspensions; excites it with synthetic
//! track irregularities; and computes weighted accelerations and comfort indices (EN 12299
//! `N_MV^Z`, ISO 2631 `a_w`, Sperling `Wz`).
//!
//! ```text
//! vehicles/*.toml ─┐                 ┌─ linear: modes, frf
//! tracks/*.toml  ──┼─ spec ─▶ model ─┼─ linear: spectrum   (spectral response)
//! CLI options   ───┘   (validated,   └─ sim: simulate ─▶ trace ─▶ signal/comfort ─▶ io
//!                       SI, modes)         ▲ track synthesis                (JSON, CSV, SVG, MCAP)
//!                                          sweep = many simulate/spectrum runs in parallel
//! ```
//!
//! The vehicle (side view, `x` from the front end, `z` up):
//!
//! ```text
//!   front                      carbody (beam, EI, m(x))                       rear
//!   x=0 ══════════════════════════════════════════════════════════════════ x=L
//!            │  bars ═══════════════════[anchor x1 ... anchor x2]═══ (e below NA)
//!          [k_s c_s]  secondary                               [k_s c_s]
//!        ┌────┴────┐  bogie (m_b, J_b)                     ┌────┴────┐
//!      [k_p]     [k_p] primary                          [k_p]     [k_p]
//!       (o)       (o)  wheelsets 1, 2                    (o)       (o)  3, 4
//!   ─────────────────────────── track η(s) ─────────────────────────────────
//! ```
//!
//! ## Layers
//!
//! Each module uses only the modules below it; every one may use `numeric` and `error`.
//! `tests/layers.rs` scans the imports and fails on a cycle at any level (the top-level
//! modules, or the files inside one).
//!
//! ```text
//!  (CLI crate)  the `railride` program, a crate of its own above the library
//!  api          facade for embedding (the Python package)       uses sim, linear, model,
//!                                                                    track, comfort
//!  io           files out: JSON, CSV, SVG, MCAP                 uses sim, model, comfort
//!  sim          runs: simulate, spectral, sweep, merge, design  uses linear, integrate,
//!                                                                    model, track, comfort
//!  linear       modes, FRF, spectral response, linearisation    uses integrate, model, track
//!  integrate    time steppers (exact block, non-linear, Newmark)  uses model
//!  model        vehicle files → validated, assembled systems    uses numeric
//!  track        irregularity models, synthesis, streaming       uses signal
//!  comfort      EN 12299 / ISO 2631 / Sperling accumulators     uses signal
//!  signal       weighting filters, FFT, Welch PSD
//!  study        distributions, designs, Sobol' indices, SRC     (no other module)
//!  numeric      eigen solver, golden section, SIMD lanes, page buffers
//!  error        the error types and the invalid-input record
//! ```
//!
//! `track` and `comfort` sit side by side (neither uses the other), and `model` uses neither.
//! One exception is left (listed in `tests/layers.rs`): `model` computes a vehicle's system
//! modes with `linear::modes` when it builds it (and sizes bars on them), which closes the
//! cycle `model → linear → integrate → model`; the callers above `model` should compute them.
#![warn(missing_docs)]

pub mod api;
pub mod comfort;
pub mod error;
pub mod identify;
pub mod input;
pub mod integrate;
pub mod io;
pub mod linear;
pub mod model;
pub mod numeric;
pub mod signal;
pub mod sim;
pub mod study;
pub mod track;

pub use error::{Error, Invalid, Result};
