//! [`VehicleModel`]: a vehicle file read, validated and built — carbody modes, assembled system,
//! outputs and system modes. Immutable, `Send + Sync`.

use std::path::{Path, PathBuf};

mod load;

pub use load::VehicleFile;

use nalgebra::DVector;

use super::Position;
use super::assembly::{self, CarbodyRep};
use super::damping::{self, SystemDampingReport};
use super::params::{BarParams, CarbodyParams, Supports, VehicleParams};
use super::spec::VehicleSpec;
use super::structure::{self, CarbodyModeKind};
use super::system::{ChannelGroup, LinearSystem, OutputDef, Quantity};
use crate::error::{Invalid, Result};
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
    /// What system-mode damping did, per mode and source (`None` without it).
    pub system_damping: Option<SystemDampingReport>,
}

/// Reads and parses a vehicle file.
pub fn read_spec(path: &Path) -> Result<(String, VehicleSpec)> {
    let text = load::read_text(path)?;
    let spec = parse_spec(&text, &path.display().to_string())?;
    Ok((text, spec))
}

/// The files the vehicle file at `path` reads: itself and the FE modal files of
/// `[carbody.fe_modes]` (`file`, `static_file`), resolved as the load resolves them (relative to
/// the vehicle file). An output must be none of them.
pub fn input_files(path: &Path) -> Result<Vec<std::path::PathBuf>> {
    let (_, spec) = read_spec(path)?;
    let dir = path.parent().unwrap_or(Path::new(""));
    let mut files = vec![path.to_path_buf()];
    if let Some(fe) = &spec.carbody.fe_modes {
        files.push(dir.join(&fe.file));
        files.extend(fe.static_file.iter().map(|s| dir.join(s)));
    }
    Ok(files)
}

/// Parses vehicle-file text; `source` names it in errors (the field by its path in the file).
pub fn parse_spec(text: &str, source: &str) -> Result<VehicleSpec> {
    crate::error::parse_toml(text, source, "vehicle file")
}

/// The vehicle file that the variant `variant` of the file at `path` amounts to, as TOML: the
/// templates and the element list with the variant's overrides applied
/// ([`crate::model::params::expanded_spec`]). Parsed as if it were the file at `path` (relative
/// paths inside it resolve the same way), it builds the same model.
/// `settings` ([`crate::model::paths`]) are written into it; a path the variant has not is
/// refused.
pub fn expanded_toml(
    path: &Path,
    variant: Option<&str>,
    settings: &[super::paths::Setting],
) -> Result<String> {
    let (_, spec) = read_spec(path)?;
    let source = path.display().to_string();
    super::paths::check_settings(&spec, &[variant], settings, &source)?;
    let expanded = if settings.is_empty() {
        super::params::expanded_spec(&spec, variant, &source)?
    } else {
        let applied = super::paths::apply(&spec, variant, settings, &source)?;
        // Validated as the load validates it, errors naming the setting.
        super::paths::resolve_with(&spec, variant, settings, &source)?;
        applied.spec
    };
    toml::to_string(&expanded).map_err(|e| {
        crate::Error::from(Invalid::new(
            source,
            "vehicle file",
            "expanded model",
            format!("cannot be written as TOML: {e}"),
        ))
    })
}

/// Where the carbody is supported (bogie pivots or ground springs), m: the points the carbody
/// mesh has nodes at.
pub(crate) fn support_points(p: &VehicleParams) -> Vec<f64> {
    let length = p.carbody.length_m();
    match &p.supports {
        Supports::Bogies(b) => vec![length / 2.0 - b.half_pivot_m, length / 2.0 + b.half_pivot_m],
        Supports::Ground(g) => g.iter().map(|s| s.x_m).collect(),
    }
}

/// Builds the carbody, assembles the system and computes its modes.
pub fn build(p: &VehicleParams) -> Result<Parts> {
    let length = p.carbody.length_m();
    let support_points = support_points(p);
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
    let mut assembled = assembly::assemble(
        &carbody,
        &p.supports,
        &p.positions,
        &p.equipment,
        &p.elements,
    )?;
    if let Some(b) = &p.bars {
        let bars = assembly::bars::outputs(&carbody, b, &assembled.system);
        assembled.outputs.extend(bars);
    }
    let system_damping = match &p.system_damping {
        Some(sd) => Some(damping::apply(&mut assembled, &carbody, sd)?),
        None => None,
    };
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
        system_damping,
    })
}

impl VehicleModel {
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

    /// System-mode damping per undamped system mode and source (`None` when the file gives no
    /// `[system_damping]`).
    pub fn system_damping(&self) -> Option<&SystemDampingReport> {
        self.parts.system_damping.as_ref()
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

    /// The linear force elements as placed (templates' first, then the `[[element]]` list,
    /// named `element-NAME`).
    pub fn placed_elements(&self) -> &[crate::model::assembly::Placed] {
        &self.parts.assembled.placed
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
