//! The vehicle model: carbody beam, anti-bending bars, suspensions, assembly into a
//! [`system::LinearSystem`].
//!
//! Data flow: `vehicles/*.toml` → [`spec::VehicleSpec`] (serde, unknown keys rejected) →
//! [`params::VehicleParams`] (validated, SI, variant applied) → [`VehicleModel`] (carbody
//! free–free modes, assembled `M, C, K, K_h`, inputs, outputs, system modes; immutable,
//! `Send + Sync`).
//!
//! Frames and signs, stated once: `x` runs along the carbody from its front end (0) to its rear
//! end (`L`), m; `z` and every displacement is vertical, up positive; rotations are
//! `θ = ∂w/∂x` (a pitch rotation raises points behind the reference). Bogie pivots at
//! `L/2 ∓ a_c`, wheelsets at `∓ a_b` from their pivot; wheelset 1 leads.

pub mod anchorage;
pub mod assembly;
pub mod beam;
pub mod damping;
pub mod design;
pub mod elements;
pub mod fe;
pub mod params;
pub mod paths;
pub mod spec;
pub mod structure;
pub mod system;
mod vehicle;

pub use design::{BarDesign, design_bars};
pub use vehicle::{
    Parts, VehicleFile, VehicleModel, build, expanded_toml, input_files, parse_spec, read_spec,
};

/// A named comfort position on the carbody.
#[derive(Debug, Clone, PartialEq)]
pub struct Position {
    /// Name, e.g. `centre`, `front-bogie`.
    pub name: String,
    /// Position along the carbody, m from the front end.
    pub x_m: f64,
}
