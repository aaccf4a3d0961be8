//! [`VehicleModel`]: a vehicle file read, validated and built — carbody modes, assembled system,
//! outputs and system modes. Immutable, `Send + Sync`.

use std::path::{Path, PathBuf};

use nalgebra::DVector;

use super::Position;
use super::assembly::{self, CarbodyRep};
use super::params::{self, BarParams, CarbodyParams, Supports, VehicleParams};
use super::spec::VehicleSpec;
use super::structure::{self, CarbodyModeKind};
use super::system::{ChannelGroup, LinearSystem, OutputDef, Quantity};
use crate::error::{Error, Invalid, Result};
use crate::linear::modes::{SystemMode, system_modes};

/// A built vehicle model (one variant of one vehicle file).
#[derive(Debug, Clone)]
pub struct VehicleModel {
    name: String,
    variant: String,
    source_path: PathBuf,
    source_text: String,
    params: VehicleParams,
    parts: Parts,
}

/// What [`build`] makes from parameters.
#[derive(Debug, Clone)]
pub struct Parts {
    /// The carbody as coupled.
    pub carbody: CarbodyRep,
    /// The assembled system, labels and outputs.
    pub assembled: assembly::Assembled,
    /// System modes, by frequency.
    pub modes: Vec<SystemMode>,
    /// First symmetric carbody bending frequency of the system, Hz.
    pub first_bending_hz: Option<f64>,
}

/// Reads and parses a vehicle file.
pub fn read_spec(path: &Path) -> Result<(String, VehicleSpec)> {
    let text = std::fs::read_to_string(path).map_err(|source| Error::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let spec = parse_spec(&text, &path.display().to_string())?;
    Ok((text, spec))
}

/// Parses vehicle-file text; `source` names it in errors (the field by its path in the file).
pub fn parse_spec(text: &str, source: &str) -> Result<VehicleSpec> {
    crate::error::parse_toml(text, source, "vehicle file")
}

/// Builds the carbody, assembles the system and computes its modes.
pub fn build(p: &VehicleParams) -> Result<Parts> {
    let length = p.carbody.length_m();
    let support_points: Vec<f64> = match &p.supports {
        Supports::Bogies(b) => vec![length / 2.0 - b.half_pivot_m, length / 2.0 + b.half_pivot_m],
        Supports::Ground(g) => g.iter().map(|s| s.x_m).collect(),
    };
    let carbody = match &p.carbody {
        CarbodyParams::Beam(b) => CarbodyRep::Modal(Box::new(structure::free_free_modes(
            b,
            p.bars.as_ref(),
            &support_points,
        )?)),
        CarbodyParams::RigidFromBeam(b) => {
            let s = super::beam::assemble(b, p.bars.as_ref(), &support_points);
            let (mass, cg, inertia, _, _) = structure::rigid_modes(&s);
            CarbodyRep::Rigid {
                length_m: length,
                mass_kg: mass,
                cg_m: cg,
                pitch_inertia_kg_m2: inertia,
            }
        }
        CarbodyParams::Imported(ip) => CarbodyRep::Imported(Box::new(super::fe::imported::build(
            &ip.line,
            &ip.options,
            p.bars.as_ref(),
            "carbody.fe_modes.file",
        )?)),
        CarbodyParams::Rigid {
            length_m,
            mass_kg,
            pitch_inertia_kg_m2,
        } => CarbodyRep::Rigid {
            length_m: *length_m,
            mass_kg: *mass_kg,
            cg_m: length_m / 2.0,
            pitch_inertia_kg_m2: *pitch_inertia_kg_m2,
        },
    };
    let mut assembled = assembly::assemble(&carbody, &p.supports, &p.positions, &p.equipment)?;
    if let Some(b) = &p.bars {
        let bars = assembly::bars::outputs(&carbody, b, &assembled.system);
        assembled.outputs.extend(bars);
    }
    let modes = system_modes(&assembled.system, &assembled.classes)?;
    let first_bending_hz = modes
        .iter()
        .find(|m| m.class.is_symmetric_bending())
        .map(|m| m.frequency_hz);
    Ok(Parts {
        carbody,
        assembled,
        modes,
        first_bending_hz,
    })
}

impl VehicleModel {
    /// Reads, parses, validates and builds `path` with `variant` (`None` or `base`: the base
    /// vehicle). An unknown variant is invalid input listing the valid ones.
    pub fn load(path: &Path, variant: Option<&str>) -> Result<VehicleModel> {
        let text = std::fs::read_to_string(path).map_err(|source| Error::Read {
            path: path.to_path_buf(),
            source,
        })?;
        VehicleModel::from_text(text, path, variant)
    }

    /// Parses, validates and builds vehicle-file text as if read from `path` (which names the
    /// file in errors and gives the model its name).
    pub fn from_text(text: String, path: &Path, variant: Option<&str>) -> Result<VehicleModel> {
        let source = path.display().to_string();
        let spec = parse_spec(&text, &source)?;
        // Every variant must be valid, whichever is built: its parameters, and whether a bar
        // target frequency can be reached (two model builds each, no bisection).
        params::resolve(&spec, None, &source)?;
        for (i, v) in spec.variant.iter().enumerate() {
            let p = params::resolve(&spec, Some(&v.name), &source)?;
            if v.name != variant.unwrap_or("base")
                && let Some(target) = p.bars.as_ref().and_then(|b| b.target_bending_hz)
                && matches!(p.carbody, CarbodyParams::Beam(_))
            {
                let field = if v.bars_target_bending_hz.is_some() {
                    format!("variant[{i}].bars_target_bending_hz")
                } else if v.bars.is_some() {
                    format!("variant[{i}].bars.target_bending_hz")
                } else {
                    format!("variant[{i}] (bars.target_bending_hz)")
                };
                super::design::check_reachable(&p, target, &source, &field)?;
            }
        }
        let p = params::resolve(&spec, variant, &source)?;
        let name = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        VehicleModel::from_params(p, name, variant.unwrap_or("base"), path, text)
    }

    /// Builds a model from validated parameters (bars with a target frequency are sized first).
    pub fn from_params(
        mut p: VehicleParams,
        name: String,
        variant: &str,
        path: &Path,
        text: String,
    ) -> Result<VehicleModel> {
        let flexible = matches!(
            p.carbody,
            CarbodyParams::Beam(_) | CarbodyParams::Imported(_)
        );
        if let Some(target) = p
            .bars
            .as_ref()
            .and_then(|b| b.target_bending_hz)
            .filter(|_| flexible)
        {
            let design = super::design::size_bars(
                &p,
                target,
                &path.display().to_string(),
                "bars.target_bending_hz",
            )?;
            if let Some(b) = p.bars.as_mut() {
                // The bars as sized: stiffness, and for a section its diameter, mass and beams.
                *b = BarParams {
                    target_bending_hz: Some(target),
                    ..design.bars
                };
            }
        }
        let parts = build(&p)?;
        Ok(VehicleModel {
            name,
            variant: variant.to_string(),
            source_path: path.to_path_buf(),
            source_text: text,
            params: p,
            parts,
        })
    }

    /// The variants in the file, in file order (not including `base`).
    pub fn variant_names(path: &Path) -> Result<Vec<String>> {
        let (_, spec) = read_spec(path)?;
        Ok(spec.variant.iter().map(|v| v.name.clone()).collect())
    }

    /// File stem, e.g. `coach`.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Variant name, `base` when none.
    pub fn variant(&self) -> &str {
        &self.variant
    }

    /// The vehicle file.
    pub fn source_path(&self) -> &Path {
        &self.source_path
    }

    /// The vehicle file's text.
    pub fn source_text(&self) -> &str {
        &self.source_text
    }

    /// The validated parameters the model was built from (bars sized).
    pub fn params(&self) -> &VehicleParams {
        &self.params
    }

    /// The bars, if any (effective stiffness after sizing).
    pub fn bars(&self) -> Option<&BarParams> {
        self.params.bars.as_ref()
    }

    /// The assembled system.
    pub fn system(&self) -> &LinearSystem {
        &self.parts.assembled.system
    }

    /// A label per coordinate.
    pub fn coordinate_labels(&self) -> &[String] {
        &self.parts.assembled.labels
    }

    /// The carbody as coupled (free–free modes or rigid).
    pub fn carbody(&self) -> &CarbodyRep {
        &self.parts.carbody
    }

    /// The comfort positions (defaults first: `centre`, `front-bogie`, `rear-bogie`).
    pub fn positions(&self) -> &[Position] {
        &self.params.positions
    }

    /// The recorded channels: vertical acceleration per comfort position first (in
    /// [`Self::positions`] order), then displacements, bogies, wheelsets, suspensions,
    /// equipment. Each says what it is ([`OutputDef::quantity`]).
    pub fn outputs(&self) -> Vec<OutputDef> {
        self.parts.assembled.outputs.clone()
    }

    /// The vertical carbody acceleration output of each comfort position, in
    /// [`Self::positions`] order (found by their typed quantity, not by place).
    pub fn position_accelerations(&self) -> Vec<OutputDef> {
        (0..self.positions().len())
            .filter_map(|ip| {
                self.parts
                    .assembled
                    .outputs
                    .iter()
                    .find(|o| o.quantity == Quantity::CarbodyAcceleration { position: ip })
                    .cloned()
            })
            .collect()
    }

    /// System modes, by frequency.
    pub fn modes(&self) -> &[SystemMode] {
        &self.parts.modes
    }

    /// Frequency of the lowest system mode dominated by symmetric carbody bending, Hz
    /// (`None` for a rigid carbody).
    pub fn carbody_first_bending_hz(&self) -> Option<f64> {
        self.parts.first_bending_hz
    }

    /// The non-linear force elements (bump stops, damper curves); empty for a linear vehicle.
    /// The linear system holds their linear part (stops open, curves' slope at zero).
    pub fn nonlinear(&self) -> &[crate::model::assembly::NonlinearPlaced] {
        &self.parts.assembled.nonlinear
    }

    /// Highest undamped natural frequency of the assembled system, Hz.
    pub fn max_frequency_hz(&self) -> f64 {
        self.parts.assembled.max_frequency_hz
    }

    /// True when the vehicle runs on a track (false for ground-supported structures).
    pub fn has_track_input(&self) -> bool {
        matches!(self.params.supports, Supports::Bogies(_))
    }

    /// Carbody length, m.
    pub fn length_m(&self) -> f64 {
        self.params.carbody.length_m()
    }

    fn check_x(&self, field: &str, x: f64) -> Result<()> {
        let l = self.length_m();
        if x.is_finite() && (0.0..=l).contains(&x) {
            Ok(())
        } else {
            Err(Invalid::option(
                field,
                x,
                format!("must lie on the carbody, 0 <= x <= L = {l} m"),
            )
            .into())
        }
    }

    /// Generalised force of a unit vertical point force (N, up positive) at `x` (m) on the
    /// carbody. Invalid when `x` is off the carbody (`field` names the option).
    pub fn point_force_input(&self, x: f64, field: &str) -> Result<DVector<f64>> {
        self.check_x(field, x)?;
        let mut f = DVector::zeros(self.system().dof());
        let row = self.parts.carbody.row(x);
        f.rows_mut(0, row.len()).copy_from(&row);
        Ok(f)
    }

    /// The vertical carbody acceleration (m/s²) at `x` (m) as an output.
    pub fn acceleration_output(&self, x: f64, field: &str) -> Result<OutputDef> {
        let f = self.point_force_input(x, field)?;
        let sys = self.system();
        let mut o = OutputDef::zeros(
            format!("x{x}_az_m_s2"),
            ChannelGroup::CarbodyAcceleration,
            format!("x{x}"),
            "m/s^2",
            Quantity::Other,
            (sys.dof(), sys.internal_states(), sys.wheelsets()),
        );
        o.qdd = f;
        Ok(o)
    }

    /// The free–free carbody mode kinds (empty for a rigid carbody).
    pub fn carbody_mode_kinds(&self) -> Vec<CarbodyModeKind> {
        match &self.parts.carbody {
            CarbodyRep::Modal(m) => m.kinds.clone(),
            CarbodyRep::Imported(m) => m.kinds.clone(),
            CarbodyRep::Rigid { .. } => Vec::new(),
        }
    }
}
