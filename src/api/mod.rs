//! A curated facade over the library for embedding (the Python package `railride` is built on
//! it): owned, shareable models (`Arc`) instead of borrows, options checked once when they are
//! made, and data instead of file paths where data will do (a vehicle or track from TOML text).
//!
//! Every function here is a thin composition of the library's own entry points
//! ([`VehicleModel`], [`TrackModel`], [`Simulator`], [`spectral_run`], [`Sweep`],
//! [`ComfortAccumulator`](crate::comfort::ComfortAccumulator)); the CLI calls the same ones, so
//! the numbers are the CLI's. Errors are the crate [`Error`](crate::Error): invalid input names
//! the field (`speed_kmh`, the options' field names; the CLI maps them to its flags and the
//! Python package to its arguments), the value and the rule.

mod frf;
mod matrices;
mod run;

use std::path::Path;
use std::sync::Arc;

pub use frf::{FREQUENCY_RANGE_HZ, FrfInput, FrfOptions, FrfResult, frf};
pub use matrices::{Matrix, StateSpaceMatrices, SystemMatrices, matrices, rest_state, state_space};
pub use run::{
    Simulation, SweepOptions, TrackProfile, comfort_signal, comfort_signals, simulate, spectrum,
    spectrum_with, study, sweep, track_profile,
};

// The option and result types an embedding needs beside the functions above, so that it can
// be written against this module alone (the Python extension is).
pub use crate::comfort::record::Axis;
pub use crate::error::{Error, Invalid};
pub use crate::identify::{Report as IdentifyReport, output::updated_vehicle};
pub use crate::integrate::IntegratorKind;
pub use crate::io::record::{RecordOptions, STANDARD_GRAVITY_M_S2, TimeSource, evaluate_file};
pub use crate::model::paths::{Parameter, Setting};
pub use crate::sim::run::RunOptions;
pub use crate::sim::study::{GridParam, SampledParam, StudyOptions, StudyOutput};
pub use crate::sim::sweep::{Method, parse_speeds};
pub use crate::study::Design;

use crate::error::Result;
use crate::linear::modes::SystemMode;
use crate::model::VehicleModel;
use crate::track::TrackModel;

/// A vehicle (one variant of one vehicle file), built once and shared (cheap to clone).
#[derive(Debug, Clone)]
pub struct Vehicle {
    model: Arc<VehicleModel>,
    variants: Arc<Vec<String>>,
    settings: Arc<Vec<Setting>>,
}

impl Vehicle {
    /// Loads `path` with `variant` (`None` or `base`: the base vehicle).
    pub fn load(path: &Path, variant: Option<&str>) -> Result<Vehicle> {
        Vehicle::load_set(path, variant, &[])
    }

    /// As [`load`](Self::load), with parameter `settings` applied
    /// ([`crate::model::paths`]).
    pub fn load_set(path: &Path, variant: Option<&str>, settings: &[Setting]) -> Result<Vehicle> {
        let text =
            crate::input::read_text(path, crate::input::limits::MAX_TOML_BYTES, "vehicle file")?;
        Vehicle::from_toml_set(text, path, variant, settings)
    }

    /// Builds vehicle-file `text`; `name` (a path or a name such as `coach.toml`) names it in
    /// errors and gives the model its name (the file stem).
    pub fn from_toml(text: String, name: &Path, variant: Option<&str>) -> Result<Vehicle> {
        Vehicle::from_toml_set(text, name, variant, &[])
    }

    /// As [`from_toml`](Self::from_toml), with parameter `settings` applied.
    pub fn from_toml_set(
        text: String,
        name: &Path,
        variant: Option<&str>,
        settings: &[Setting],
    ) -> Result<Vehicle> {
        let spec = crate::model::parse_spec(&text, &name.display().to_string())?;
        let variants = spec.variant.iter().map(|v| v.name.clone()).collect();
        let model = VehicleModel::from_text_set(text, name, variant, settings)?;
        Ok(Vehicle {
            model: Arc::new(model),
            variants: Arc::new(variants),
            settings: Arc::new(settings.to_vec()),
        })
    }

    /// The parameter settings the vehicle was built with.
    pub fn settings(&self) -> &[Setting] {
        &self.settings
    }

    /// The numeric parameters of this variant with their paths, values and units.
    pub fn parameters(&self) -> Result<Vec<Parameter>> {
        let source = self.model.source_path().display().to_string();
        let spec = crate::model::parse_spec(self.model.source_text(), &source)?;
        let variant = Some(self.model.variant()).filter(|v| *v != "base");
        crate::model::paths::parameters(&spec, variant, &source)
    }

    /// Wraps a built model.
    pub fn from_model(model: VehicleModel, variants: Vec<String>) -> Vehicle {
        Vehicle {
            model: Arc::new(model),
            variants: Arc::new(variants),
            settings: Arc::new(Vec::new()),
        }
    }

    /// The same vehicle file with another variant (`None`/`base`: the base vehicle).
    pub fn with_variant(&self, variant: Option<&str>) -> Result<Vehicle> {
        Vehicle::from_toml_set(
            self.model.source_text().to_string(),
            self.model.source_path(),
            variant,
            &self.settings,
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

    /// The variants a plain sweep compares (`railride sweep`'s `--variants default`): the
    /// file's `sweep_variants`, or `base` and every variant when it names none.
    pub fn sweep_variants(&self) -> Result<Vec<String>> {
        let spec = crate::model::parse_spec(
            self.model.source_text(),
            &self.model.source_path().display().to_string(),
        )?;
        Ok(match spec.sweep_variants {
            Some(list) => list,
            None => std::iter::once("base".to_string())
                .chain(self.variants.iter().cloned())
                .collect(),
        })
    }

    /// The system modes, sorted by frequency.
    pub fn modes(&self) -> &[SystemMode] {
        self.model.modes()
    }

    /// The vertical carbody displacement of system mode `index` at each of `xs_m` (m along
    /// the carbody): `Σ φ_i(x)·ψ_i` over the carbody coordinates, turned to the phase of its
    /// largest value and normalised to a largest magnitude of 1 (a real shape for a lightly
    /// damped mode).
    pub fn mode_shape(&self, index: usize, xs_m: &[f64]) -> Result<Vec<f64>> {
        let modes = self.model.modes();
        let mode = modes.get(index).ok_or_else(|| {
            crate::Invalid::option(
                "mode",
                index,
                format!("the vehicle has {} modes", modes.len()),
            )
        })?;
        let mut w = Vec::with_capacity(xs_m.len());
        for &x in xs_m {
            let row = self.model.point_force_input(x, "x_m")?;
            w.push(
                row.iter()
                    .zip(mode.shape.iter())
                    .map(|(r, s)| s * *r)
                    .sum::<nalgebra::Complex<f64>>(),
            );
        }
        let largest = w
            .iter()
            .copied()
            .max_by(|a, b| a.norm().total_cmp(&b.norm()))
            .unwrap_or_default();
        if largest.norm() == 0.0 {
            return Ok(vec![0.0; w.len()]);
        }
        let turn = largest.conj() / largest.norm();
        Ok(w.iter().map(|v| (v * turn).re / largest.norm()).collect())
    }

    /// Bar anchor sections `x1, x2` along the carbody, m (empty without bars).
    pub fn bar_anchors_m(&self) -> Vec<f64> {
        self.model
            .bars()
            .map(|b| vec![b.x1_m, b.x2_m])
            .unwrap_or_default()
    }

    /// Where the carbody is supported, m: the bogie pivots `L/2 ∓ a_c`, or the ground springs.
    pub fn supports_m(&self) -> Vec<f64> {
        use crate::model::params::Supports;
        match &self.model.params().supports {
            Supports::Bogies(b) => {
                let mid = self.model.length_m() / 2.0;
                vec![mid - b.half_pivot_m, mid + b.half_pivot_m]
            }
            Supports::Ground(springs) => springs.iter().map(|s| s.x_m).collect(),
        }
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

/// Model updating ([`crate::identify`], `railride identify`): the free parameters (`free`:
/// `PATH[=LO:HI]`, added to or replacing the targets file's `[[free]]`) of the vehicle file at
/// `vehicle` fitted to the targets file at `targets`, `validate`'s targets evaluated on the
/// updated model; with `output`, the updated vehicle file written there (atomically).
pub fn identify(
    vehicle: &Path,
    targets: &Path,
    free: &[String],
    validate: Option<&Path>,
    output: Option<&Path>,
) -> Result<IdentifyReport> {
    use crate::identify::targets::{FreeSpec, Targets};
    let flags = free
        .iter()
        .map(|f| FreeSpec::parse_flag(f))
        .collect::<Result<Vec<_>>>()?;
    // The output must be none of the inputs (the vehicle file and the FE files it reads, the
    // targets files).
    let mut inputs = crate::model::input_files(vehicle).unwrap_or_else(|_| vec![vehicle.into()]);
    inputs.push(targets.into());
    inputs.extend(validate.map(Path::to_path_buf));
    let inputs: Vec<&Path> = inputs.iter().map(|p| p.as_path()).collect();
    crate::io::atomic::check_outputs(&[("output", output)], &inputs)?;
    let targets = Targets::read(targets)?;
    let validate = validate.map(Targets::read).transpose()?;
    let id = crate::identify::identify(
        vehicle,
        &targets,
        &flags,
        validate.as_ref(),
        &crate::identify::lm::LmOptions::default(),
    )?;
    if let Some(path) = output {
        let text = updated_vehicle(&id)?;
        crate::io::atomic::write_atomic(path, text.as_bytes())?;
    }
    Ok(id.report)
}
