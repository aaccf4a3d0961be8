//! A curated facade over the library for embedding (the Python package `railride` is built on
//! it): owned, shareable models (`Arc`) instead of borrows, options checked once when they are
//! made, and data instead of file paths where data will do (a vehicle or track from TOML text).
//!
//! Every function here is a thin composition of the library's own entry points
//! ([`VehicleModel`], [`TrackModel`], [`Simulator`], [`spectral_run`], [`Sweep`],
//! [`ComfortAccumulator`](crate::comfort::ComfortAccumulator)); the CLI calls the same ones, so
//! the numbers are the CLI's. Errors are the crate [`Error`](crate::Error): invalid input names
//! the field (the CLI's option names, e.g. `--speed`), the value and the rule.

mod frf;
mod run;

use std::path::Path;
use std::sync::Arc;

pub use frf::{FrfInput, FrfOptions, FrfResult, frf};
pub use run::{
    Simulation, SweepOptions, TrackProfile, comfort_signal, comfort_signals, simulate, spectrum,
    sweep, track_profile,
};

use crate::error::Result;
use crate::linear::modes::SystemMode;
use crate::model::VehicleModel;
use crate::track::TrackModel;

/// A vehicle (one variant of one vehicle file), built once and shared (cheap to clone).
#[derive(Debug, Clone)]
pub struct Vehicle {
    model: Arc<VehicleModel>,
    variants: Arc<Vec<String>>,
}

impl Vehicle {
    /// Loads `path` with `variant` (`None` or `base`: the base vehicle).
    pub fn load(path: &Path, variant: Option<&str>) -> Result<Vehicle> {
        let text = std::fs::read_to_string(path).map_err(|source| crate::Error::Read {
            path: path.to_path_buf(),
            source,
        })?;
        Vehicle::from_toml(text, path, variant)
    }

    /// Builds vehicle-file `text`; `name` (a path or a name such as `coach.toml`) names it in
    /// errors and gives the model its name (the file stem).
    pub fn from_toml(text: String, name: &Path, variant: Option<&str>) -> Result<Vehicle> {
        let spec = crate::model::parse_spec(&text, &name.display().to_string())?;
        let variants = spec.variant.iter().map(|v| v.name.clone()).collect();
        let model = VehicleModel::from_text(text, name, variant)?;
        Ok(Vehicle {
            model: Arc::new(model),
            variants: Arc::new(variants),
        })
    }

    /// Wraps a built model.
    pub fn from_model(model: VehicleModel, variants: Vec<String>) -> Vehicle {
        Vehicle {
            model: Arc::new(model),
            variants: Arc::new(variants),
        }
    }

    /// The same vehicle file with another variant (`None`/`base`: the base vehicle).
    pub fn with_variant(&self, variant: Option<&str>) -> Result<Vehicle> {
        Vehicle::from_toml(
            self.model.source_text().to_string(),
            self.model.source_path(),
            variant,
        )
    }

    /// The model.
    pub fn model(&self) -> &VehicleModel {
        &self.model
    }

    /// The shared model.
    pub fn shared(&self) -> Arc<VehicleModel> {
        Arc::clone(&self.model)
    }

    /// The variants the file defines (not including `base`), in file order.
    pub fn variants(&self) -> &[String] {
        &self.variants
    }

    /// The system modes, sorted by frequency.
    pub fn modes(&self) -> &[SystemMode] {
        self.model.modes()
    }

    /// First symmetric bending frequency of the carbody in the coupled vehicle, Hz (`None`:
    /// rigid carbody).
    pub fn first_bending_hz(&self) -> Option<f64> {
        self.model.carbody_first_bending_hz()
    }
}

/// A track, validated once and shared (cheap to clone).
#[derive(Debug, Clone)]
pub struct Track {
    model: Arc<TrackModel>,
}

impl Track {
    /// Loads a track file.
    pub fn load(path: &Path) -> Result<Track> {
        Ok(Track {
            model: Arc::new(TrackModel::load(path)?),
        })
    }

    /// Parses track-file `text`; `name` names it (stem = track name) and anchors a measured
    /// profile's relative CSV path.
    pub fn from_toml(text: &str, name: &Path) -> Result<Track> {
        Ok(Track {
            model: Arc::new(TrackModel::parse(text, name)?),
        })
    }

    /// The model.
    pub fn model(&self) -> &TrackModel {
        &self.model
    }
}
