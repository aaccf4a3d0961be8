//! Validated physical parameters of a vehicle (SI), from a [`VehicleSpec`] and a variant.
//!
//! Every rule a vehicle file must satisfy is checked here; a broken rule is an [`Invalid`] naming
//! the file, the field, the value and the rule.

use super::spec::{BarsSpec, BogiesSpec, CarbodySpec, VariantSpec, VehicleSpec};
use crate::error::{Invalid, Result};

/// Default number of carbody elements.
pub const DEFAULT_ELEMENTS: usize = 40;
/// Default number of elements along a bar modelled as a beam.
pub const DEFAULT_BAR_ELEMENTS: usize = 8;
/// Default cut-off of the retained free–free elastic modes, Hz: well above the 80 Hz end of the
/// comfort band, so that truncation does not affect responses inside it.
pub const DEFAULT_MODE_CUTOFF_HZ: f64 = 300.0;
/// Default modal damping ratio of the carbody's elastic modes.
pub const DEFAULT_MODAL_DAMPING: f64 = 0.02;
/// Young's modulus of steel used to report a bar diameter when the file gives none, Pa.
pub const STEEL_YOUNGS_MODULUS_PA: f64 = 210e9;

/// The validated parameters of one vehicle variant.
#[derive(Debug, Clone)]
pub struct VehicleParams {
    /// The carbody.
    pub carbody: CarbodyParams,
    /// The bar system, if any.
    pub bars: Option<BarParams>,
    /// What carries the carbody.
    pub supports: Supports,
    /// Comfort positions (defaults first).
    pub positions: Vec<super::Position>,
}

/// The carbody.
#[derive(Debug, Clone)]
pub enum CarbodyParams {
    /// A flexible free–free beam.
    Beam(BeamParams),
    /// A rigid body given by its mass and inertia (centre of mass at `L/2`).
    Rigid {
        /// Length, m.
        length_m: f64,
        /// Mass, kg.
        mass_kg: f64,
        /// Pitch inertia about the centre of mass, kg·m².
        pitch_inertia_kg_m2: f64,
    },
    /// A rigid body with the mass distribution of a beam (the `rigid` variant of a flexible coach).
    RigidFromBeam(BeamParams),
}

impl CarbodyParams {
    /// Carbody length, m.
    pub fn length_m(&self) -> f64 {
        match self {
            CarbodyParams::Beam(b) | CarbodyParams::RigidFromBeam(b) => b.length_m,
            CarbodyParams::Rigid { length_m, .. } => *length_m,
        }
    }
}

/// A beam segment with uniform properties.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    /// Start, m.
    pub from_m: f64,
    /// End, m.
    pub to_m: f64,
    /// Mass per length, kg/m.
    pub mass_per_length_kg_m: f64,
    /// Bending stiffness `EI`, N·m².
    pub bending_stiffness_n_m2: f64,
    /// Shear stiffness `κGA`, N (`None`: Euler–Bernoulli).
    pub shear_stiffness_n: Option<f64>,
}

/// The flexible carbody.
#[derive(Debug, Clone)]
pub struct BeamParams {
    /// Length `L`, m.
    pub length_m: f64,
    /// Segments covering `[0, L]` in order.
    pub segments: Vec<Segment>,
    /// Point masses `(x, m)`: m, kg.
    pub point_masses: Vec<(f64, f64)>,
    /// Number of finite elements.
    pub elements: usize,
    /// Highest retained elastic mode, Hz.
    pub mode_cutoff_hz: f64,
    /// Modal damping of the elastic modes.
    pub damping: ModalDamping,
}

/// Modal damping ratios of the carbody's elastic modes.
#[derive(Debug, Clone, Default)]
pub struct ModalDamping {
    /// For modes without a value of their own.
    pub default: f64,
    /// By elastic mode index in order of frequency.
    pub all: Vec<f64>,
    /// By index among the symmetric bending modes (precedence over `all`).
    pub symmetric: Vec<f64>,
    /// By index among the antisymmetric bending modes (precedence over `all`).
    pub antisymmetric: Vec<f64>,
    /// By index among the bars' local modes (precedence over `all`).
    pub bar: Vec<f64>,
}

/// The anti-bending bar system.
#[derive(Debug, Clone)]
pub struct BarParams {
    /// Number of bars.
    pub count: u32,
    /// Front anchor section, m.
    pub x1_m: f64,
    /// Rear anchor section, m.
    pub x2_m: f64,
    /// Offset below the neutral axis `e`, m.
    pub offset_m: f64,
    /// Effective axial stiffness per bar `k_eff`, N/m (`∞`: rigid bars on rigid anchors). When
    /// `target_bending_hz` is set this is solved for when the model is built.
    pub effective_stiffness_n_m: f64,
    /// Size the bars for this first bending frequency, Hz.
    pub target_bending_hz: Option<f64>,
    /// Anchorage stiffness per bar end, N/m (`∞` when rigid).
    pub anchor_stiffness_n_m: f64,
    /// Young's modulus, Pa (given, or steel).
    pub youngs_modulus_pa: f64,
    /// Mass of the bars themselves (all of them), kg.
    pub bar_mass_kg: f64,
    /// Mass lumped at each anchor section, kg.
    pub anchor_mass_kg: f64,
    /// Loss factor (hysteretic).
    pub loss_factor: f64,
    /// The bars as beams: `(elements, EI of all bars together N·m², mass per length of all bars
    /// together kg/m)`.
    pub beam: Option<BarBeam>,
}

/// The bars as beams (all `count` bars together, moving in phase).
#[derive(Debug, Clone, Copy)]
pub struct BarBeam {
    /// Elements along a bar.
    pub elements: usize,
    /// `count · E · I`, N·m².
    pub bending_stiffness_n_m2: f64,
    /// `count · ρ · A`, kg/m.
    pub mass_per_length_kg_m: f64,
}

impl BarParams {
    /// Effective stiffness per bar for a bar axial stiffness `k_bar` (N/m):
    /// `1/k_eff = 1/k_bar + 2/k_anchor`.
    pub fn series(k_bar: f64, anchor: f64) -> f64 {
        1.0 / (1.0 / k_bar + 2.0 / anchor)
    }

    /// Bar axial stiffness `k_bar` (N/m) giving an effective stiffness `k_eff`; `None` when
    /// `k_eff` needs stiffer anchorages than those given.
    pub fn bar_stiffness_for(&self, k_eff: f64) -> Option<f64> {
        let c = 1.0 / k_eff - 2.0 / self.anchor_stiffness_n_m;
        (c > 0.0).then(|| 1.0 / c)
    }

    /// Solid diameter (m) of a bar of axial stiffness `k_bar` (N/m): `k_bar = E·π·d²/4 / (x2 − x1)`.
    pub fn diameter_for(&self, k_bar: f64) -> f64 {
        (4.0 * k_bar * (self.x2_m - self.x1_m) / (std::f64::consts::PI * self.youngs_modulus_pa))
            .sqrt()
    }

    /// Highest effective stiffness reachable with infinitely stiff bars on these anchorages, N/m.
    pub fn max_effective_stiffness(&self) -> f64 {
        self.anchor_stiffness_n_m / 2.0
    }
}

/// What carries the carbody.
#[derive(Debug, Clone)]
pub enum Supports {
    /// Two bogies with suspensions, wheelsets on the track.
    Bogies(BogieParams),
    /// Springs to the ground.
    Ground(Vec<GroundSpring>),
}

/// Bogies, suspensions and wheelsets.
#[derive(Debug, Clone, Copy)]
pub struct BogieParams {
    /// Half pivot distance `a_c`, m.
    pub half_pivot_m: f64,
    /// Half wheelbase `a_b`, m.
    pub half_wheelbase_m: f64,
    /// Frame mass, kg.
    pub frame_mass_kg: f64,
    /// Frame pitch inertia, kg·m².
    pub frame_pitch_inertia_kg_m2: f64,
    /// Secondary stiffness per bogie, N/m.
    pub k_secondary: f64,
    /// Secondary damping per bogie, N·s/m.
    pub c_secondary: f64,
    /// Primary stiffness per wheelset, N/m.
    pub k_primary: f64,
    /// Primary damping per wheelset, N·s/m.
    pub c_primary: f64,
    /// Elastic wheelsets: `(mass kg, contact stiffness N/m)`; `None`: rigid on the track.
    pub elastic_wheelset: Option<(f64, f64)>,
}

/// A spring to the ground.
#[derive(Debug, Clone, Copy)]
pub struct GroundSpring {
    /// Position, m.
    pub x_m: f64,
    /// Stiffness, N/m.
    pub stiffness_n_m: f64,
    /// Loss factor.
    pub loss_factor: f64,
    /// Viscous damping, N·s/m.
    pub damping_n_s_m: f64,
}

/// Field checks against the file they came from.
pub(crate) struct Check<'a> {
    pub source: &'a str,
}

impl Check<'_> {
    fn err(&self, field: &str, value: impl std::fmt::Display, rule: &str) -> Invalid {
        Invalid::new(self.source, field, value, rule)
    }
    fn finite(&self, field: &str, v: f64) -> Result<f64> {
        if v.is_finite() {
            Ok(v)
        } else {
            Err(self.err(field, v, "must be a finite number").into())
        }
    }
    fn positive(&self, field: &str, v: f64) -> Result<f64> {
        self.finite(field, v)?;
        if v > 0.0 {
            Ok(v)
        } else {
            Err(self.err(field, v, "must be > 0").into())
        }
    }
    fn non_negative(&self, field: &str, v: f64) -> Result<f64> {
        self.finite(field, v)?;
        if v >= 0.0 {
            Ok(v)
        } else {
            Err(self.err(field, v, "must be >= 0").into())
        }
    }
    fn ratio(&self, field: &str, v: f64) -> Result<f64> {
        self.non_negative(field, v)?;
        if v < 1.0 {
            Ok(v)
        } else {
            Err(self.err(field, v, "must be < 1").into())
        }
    }
    fn on_body(&self, field: &str, v: f64, length: f64) -> Result<f64> {
        self.finite(field, v)?;
        if (0.0..=length).contains(&v) {
            Ok(v)
        } else {
            Err(self
                .err(
                    field,
                    v,
                    &format!("must lie on the carbody, 0 <= x <= L = {length} m"),
                )
                .into())
        }
    }
    fn opt_positive(&self, field: &str, v: Option<f64>) -> Result<Option<f64>> {
        v.map(|v| self.positive(field, v)).transpose()
    }
    fn ratios(&self, field: &str, v: &Option<Vec<f64>>) -> Result<Vec<f64>> {
        let mut out = Vec::new();
        for (i, &z) in v.iter().flatten().enumerate() {
            out.push(self.ratio(&format!("{field}[{i}]"), z)?);
        }
        Ok(out)
    }
}

/// Applies the variant `name` (`None`: the base vehicle) to the file's spec and validates the
/// result.
pub fn resolve(spec: &VehicleSpec, variant: Option<&str>, source: &str) -> Result<VehicleParams> {
    let check = Check { source };
    check_variant_names(spec, source)?;
    let mut carbody = spec.carbody.clone();
    let mut bars = spec.bars.clone();
    let mut bars_field = "bars".to_string();
    let mut rigid = false;
    if let Some(name) = variant.filter(|n| *n != "base") {
        let Some((i, v)) = spec
            .variant
            .iter()
            .enumerate()
            .find(|(_, v)| v.name == name)
        else {
            let names: Vec<&str> = spec.variant.iter().map(|v| v.name.as_str()).collect();
            return Err(Invalid::option(
                "--variant",
                name,
                format!("must be one of: base, {}", names.join(", ")),
            )
            .into());
        };
        apply_variant(
            v,
            i,
            &mut carbody,
            &mut bars,
            &mut bars_field,
            &mut rigid,
            &check,
        )?;
    }
    let beam_or_rigid = carbody_params(&carbody, &check)?;
    let length = beam_or_rigid.length_m();
    let carbody = match beam_or_rigid {
        CarbodyParams::Beam(b) if rigid => CarbodyParams::RigidFromBeam(b),
        other => other,
    };
    let bars = match &bars {
        Some(b) => Some(bar_params(b, &bars_field, length, &check)?),
        None => None,
    };
    if bars.is_some()
        && !matches!(
            carbody,
            CarbodyParams::Beam(_) | CarbodyParams::RigidFromBeam(_)
        )
    {
        return Err(check
            .err(
                &bars_field,
                "[bars]",
                "bars need a flexible carbody (beam data)",
            )
            .into());
    }
    let supports = supports(spec, length, &check)?;
    let positions = positions(spec, &supports, length, &check)?;
    Ok(VehicleParams {
        carbody,
        bars,
        supports,
        positions,
    })
}

fn check_variant_names(spec: &VehicleSpec, source: &str) -> Result<()> {
    for (i, v) in spec.variant.iter().enumerate() {
        let field = format!("variant[{i}].name");
        if v.name.trim().is_empty() || v.name == "base" {
            return Err(Invalid::new(
                source,
                field,
                format!("{:?}", v.name),
                "must be a non-empty name other than `base`",
            )
            .into());
        }
        if spec.variant[..i].iter().any(|w| w.name == v.name) {
            return Err(
                Invalid::new(source, field, &v.name, "must be unique among the variants").into(),
            );
        }
    }
    Ok(())
}

fn apply_variant(
    v: &VariantSpec,
    i: usize,
    carbody: &mut CarbodySpec,
    bars: &mut Option<BarsSpec>,
    bars_field: &mut String,
    rigid: &mut bool,
    check: &Check<'_>,
) -> Result<()> {
    let prefix = format!("variant[{i}]");
    if v.remove_bars {
        if v.bars.is_some() {
            return Err(check
                .err(
                    &format!("{prefix}.remove_bars"),
                    true,
                    "cannot be combined with `bars`",
                )
                .into());
        }
        *bars = None;
    }
    if let Some(b) = &v.bars {
        *bars = Some(b.clone());
        *bars_field = format!("{prefix}.bars");
    }
    let resizes = [
        v.bars_diameter_m.is_some(),
        v.bars_axial_stiffness_n_m.is_some(),
        v.bars_target_bending_hz.is_some(),
    ];
    if resizes.iter().filter(|&&r| r).count() > 1 {
        return Err(check
            .err(
                &prefix,
                "bars_diameter_m/bars_axial_stiffness_n_m/bars_target_bending_hz",
                "give at most one bar sizing",
            )
            .into());
    }
    if resizes.iter().any(|&r| r) {
        let Some(b) = bars.as_mut() else {
            return Err(check
                .err(
                    &format!("{prefix}.bars_*"),
                    "resize",
                    "there are no bars to resize",
                )
                .into());
        };
        if let Some(d) = v.bars_diameter_m {
            b.diameter_m = Some(check.positive(&format!("{prefix}.bars_diameter_m"), d)?);
            b.axial_stiffness_n_m = None;
            b.target_bending_hz = None;
        }
        if let Some(k) = v.bars_axial_stiffness_n_m {
            b.axial_stiffness_n_m =
                Some(check.positive(&format!("{prefix}.bars_axial_stiffness_n_m"), k)?);
            b.target_bending_hz = None;
        }
        if let Some(f) = v.bars_target_bending_hz {
            b.target_bending_hz =
                Some(check.positive(&format!("{prefix}.bars_target_bending_hz"), f)?);
            b.axial_stiffness_n_m = None;
        }
    }
    *rigid = v.rigid_carbody;
    if v.modal_damping_default.is_some() {
        carbody.modal_damping_default = v.modal_damping_default;
    }
    for (dst, src) in [
        (&mut carbody.modal_damping, &v.modal_damping),
        (
            &mut carbody.modal_damping_symmetric,
            &v.modal_damping_symmetric,
        ),
        (
            &mut carbody.modal_damping_antisymmetric,
            &v.modal_damping_antisymmetric,
        ),
        (&mut carbody.modal_damping_bar, &v.modal_damping_bar),
    ] {
        if src.is_some() {
            dst.clone_from(src);
        }
    }
    Ok(())
}

fn carbody_params(c: &CarbodySpec, check: &Check<'_>) -> Result<CarbodyParams> {
    let length = check.positive("carbody.length_m", c.length_m)?;
    let has_beam = c.bending_stiffness_n_m2.is_some() || !c.segment.is_empty();
    if c.rigid {
        if has_beam {
            return Err(check.err("carbody.rigid", true, "a rigid carbody takes mass_kg and pitch_inertia_kg_m2, not beam data (use a `rigid_carbody` variant)").into());
        }
        let mass = c.mass_kg.ok_or_else(|| {
            check.err(
                "carbody.mass_kg",
                "missing",
                "a rigid carbody needs its mass",
            )
        })?;
        let inertia = c.pitch_inertia_kg_m2.ok_or_else(|| {
            check.err(
                "carbody.pitch_inertia_kg_m2",
                "missing",
                "a rigid carbody needs its pitch inertia",
            )
        })?;
        return Ok(CarbodyParams::Rigid {
            length_m: length,
            mass_kg: check.positive("carbody.mass_kg", mass)?,
            pitch_inertia_kg_m2: check.positive("carbody.pitch_inertia_kg_m2", inertia)?,
        });
    }
    if c.pitch_inertia_kg_m2.is_some() {
        return Err(check
            .err(
                "carbody.pitch_inertia_kg_m2",
                c.pitch_inertia_kg_m2.unwrap_or(0.0),
                "only for a rigid carbody (the beam's inertia follows from its mass distribution)",
            )
            .into());
    }
    if c.mass_kg.is_some() && c.mass_per_length_kg_m.is_some() {
        return Err(check
            .err(
                "carbody.mass_kg",
                c.mass_kg.unwrap_or(0.0),
                "give mass_kg or mass_per_length_kg_m, not both",
            )
            .into());
    }
    let uniform_m = match (c.mass_kg, c.mass_per_length_kg_m) {
        (Some(m), _) => Some(check.positive("carbody.mass_kg", m)? / length),
        (_, Some(m)) => Some(check.positive("carbody.mass_per_length_kg_m", m)?),
        _ => None,
    };
    let uniform_ei =
        check.opt_positive("carbody.bending_stiffness_n_m2", c.bending_stiffness_n_m2)?;
    let uniform_kga = check.opt_positive("carbody.shear_stiffness_n", c.shear_stiffness_n)?;
    let mut segments = Vec::new();
    if c.segment.is_empty() {
        let m = uniform_m.ok_or_else(|| {
            check.err(
                "carbody.mass_kg",
                "missing",
                "a flexible carbody needs mass_kg, mass_per_length_kg_m or segments",
            )
        })?;
        let ei = uniform_ei.ok_or_else(|| check.err("carbody.bending_stiffness_n_m2", "missing", "a flexible carbody needs its bending stiffness (or set rigid = true with mass and inertia)"))?;
        segments.push(Segment {
            from_m: 0.0,
            to_m: length,
            mass_per_length_kg_m: m,
            bending_stiffness_n_m2: ei,
            shear_stiffness_n: uniform_kga,
        });
    } else {
        if c.mass_kg.is_some() {
            return Err(check
                .err(
                    "carbody.mass_kg",
                    c.mass_kg.unwrap_or(0.0),
                    "with segments give mass_per_length_kg_m (per segment or uniform)",
                )
                .into());
        }
        let mut at = 0.0;
        for (i, s) in c.segment.iter().enumerate() {
            let f = |name: &str| format!("carbody.segment[{i}].{name}");
            let from = check.finite(&f("from_m"), s.from_m)?;
            let to = check.finite(&f("to_m"), s.to_m)?;
            if (from - at).abs() > 1e-9 * length {
                return Err(check
                    .err(
                        &f("from_m"),
                        from,
                        &format!("segments must cover [0, L] in order: expected {at}"),
                    )
                    .into());
            }
            if to <= from || to > length * (1.0 + 1e-12) {
                return Err(check
                    .err(
                        &f("to_m"),
                        to,
                        &format!("must satisfy from_m < to_m <= L = {length}"),
                    )
                    .into());
            }
            let m = match s.mass_per_length_kg_m {
                Some(m) => check.positive(&f("mass_per_length_kg_m"), m)?,
                None => uniform_m.ok_or_else(|| {
                    check.err(
                        &f("mass_per_length_kg_m"),
                        "missing",
                        "needed (no uniform value)",
                    )
                })?,
            };
            let ei = match s.bending_stiffness_n_m2 {
                Some(v) => check.positive(&f("bending_stiffness_n_m2"), v)?,
                None => uniform_ei.ok_or_else(|| {
                    check.err(
                        &f("bending_stiffness_n_m2"),
                        "missing",
                        "needed (no uniform value)",
                    )
                })?,
            };
            let kga = match s.shear_stiffness_n {
                Some(v) => Some(check.positive(&f("shear_stiffness_n"), v)?),
                None => uniform_kga,
            };
            segments.push(Segment {
                from_m: from,
                to_m: to,
                mass_per_length_kg_m: m,
                bending_stiffness_n_m2: ei,
                shear_stiffness_n: kga,
            });
            at = to;
        }
        if (at - length).abs() > 1e-9 * length {
            return Err(check
                .err(
                    &format!("carbody.segment[{}].to_m", c.segment.len() - 1),
                    at,
                    &format!("segments must end at L = {length}"),
                )
                .into());
        }
        if segments.iter().any(|s| s.shear_stiffness_n.is_some())
            && segments.iter().any(|s| s.shear_stiffness_n.is_none())
        {
            return Err(check
                .err(
                    "carbody.segment",
                    "shear_stiffness_n",
                    "give κGA for every segment or none",
                )
                .into());
        }
    }
    let mut point_masses = Vec::new();
    for (i, p) in c.point_mass.iter().enumerate() {
        let x = check.on_body(&format!("carbody.point_mass[{i}].x_m"), p.x_m, length)?;
        let m = check.positive(&format!("carbody.point_mass[{i}].mass_kg"), p.mass_kg)?;
        point_masses.push((x, m));
    }
    let elements = c.elements.unwrap_or(DEFAULT_ELEMENTS);
    if !(2..=2000).contains(&elements) {
        return Err(check
            .err("carbody.elements", elements, "must be between 2 and 2000")
            .into());
    }
    let mode_cutoff_hz = check.positive(
        "carbody.mode_cutoff_hz",
        c.mode_cutoff_hz.unwrap_or(DEFAULT_MODE_CUTOFF_HZ),
    )?;
    let damping = ModalDamping {
        default: check.ratio(
            "carbody.modal_damping_default",
            c.modal_damping_default.unwrap_or(DEFAULT_MODAL_DAMPING),
        )?,
        all: check.ratios("carbody.modal_damping", &c.modal_damping)?,
        symmetric: check.ratios(
            "carbody.modal_damping_symmetric",
            &c.modal_damping_symmetric,
        )?,
        antisymmetric: check.ratios(
            "carbody.modal_damping_antisymmetric",
            &c.modal_damping_antisymmetric,
        )?,
        bar: check.ratios("carbody.modal_damping_bar", &c.modal_damping_bar)?,
    };
    Ok(CarbodyParams::Beam(BeamParams {
        length_m: length,
        segments,
        point_masses,
        elements,
        mode_cutoff_hz,
        damping,
    }))
}

fn bar_params(b: &BarsSpec, prefix: &str, length: f64, check: &Check<'_>) -> Result<BarParams> {
    let f = |name: &str| format!("{prefix}.{name}");
    if b.count == 0 {
        return Err(check.err(&f("count"), 0, "must be >= 1").into());
    }
    let x1 = check.on_body(&f("x1_m"), b.x1_m, length)?;
    let x2 = check.on_body(&f("x2_m"), b.x2_m, length)?;
    if x1 >= x2 {
        return Err(check
            .err(&f("x2_m"), x2, &format!("must be > x1_m = {x1}"))
            .into());
    }
    let span = x2 - x1;
    let offset = check.positive(&f("offset_m"), b.offset_m)?;
    let youngs = check.opt_positive(&f("youngs_modulus_pa"), b.youngs_modulus_pa)?;
    let diameter = check.opt_positive(&f("diameter_m"), b.diameter_m)?;
    let axial = check.opt_positive(&f("axial_stiffness_n_m"), b.axial_stiffness_n_m)?;
    let target = check.opt_positive(&f("target_bending_hz"), b.target_bending_hz)?;
    let anchor = check
        .opt_positive(&f("anchor_stiffness_n_m"), b.anchor_stiffness_n_m)?
        .unwrap_or(f64::INFINITY);
    let density = check.opt_positive(&f("density_kg_m3"), b.density_kg_m3)?;
    let system_mass = b
        .system_mass_kg
        .map(|m| check.non_negative(&f("system_mass_kg"), m))
        .transpose()?;
    let loss_factor = check.non_negative(&f("loss_factor"), b.loss_factor.unwrap_or(0.0))?;
    if target.is_some() && axial.is_some() {
        return Err(check
            .err(
                &f("target_bending_hz"),
                target.unwrap_or(0.0),
                "give target_bending_hz or axial_stiffness_n_m, not both",
            )
            .into());
    }
    if diameter.is_some() && youngs.is_none() {
        return Err(check
            .err(&f("youngs_modulus_pa"), "missing", "needed with diameter_m")
            .into());
    }
    let area = diameter.map(|d| std::f64::consts::PI * d * d / 4.0);
    let k_bar = match (axial, area, youngs) {
        (Some(k), _, _) => Some(k),
        (None, Some(a), Some(e)) => Some(e * a / span),
        _ => None,
    };
    if k_bar.is_none() && target.is_none() {
        return Err(check.err(prefix, "[bars]", "size the bars: give diameter_m (with youngs_modulus_pa), axial_stiffness_n_m or target_bending_hz").into());
    }
    let bar_mass = match (area, density) {
        (Some(a), Some(rho)) => f64::from(b.count) * rho * a * span,
        _ => 0.0,
    };
    let beam = match &b.beam {
        None => None,
        Some(bs) => {
            let (Some(a), Some(e), Some(rho), Some(d)) = (area, youngs, density, diameter) else {
                return Err(check
                    .err(
                        &f("beam"),
                        "[beam]",
                        "a bar beam needs diameter_m, youngs_modulus_pa and density_kg_m3",
                    )
                    .into());
            };
            let elements = bs.elements.unwrap_or(DEFAULT_BAR_ELEMENTS);
            if !(2..=200).contains(&elements) {
                return Err(check
                    .err(&f("beam.elements"), elements, "must be between 2 and 200")
                    .into());
            }
            let i = std::f64::consts::PI * d.powi(4) / 64.0;
            Some(BarBeam {
                elements,
                bending_stiffness_n_m2: f64::from(b.count) * e * i,
                mass_per_length_kg_m: f64::from(b.count) * rho * a,
            })
        }
    };
    // Mass lumped at each anchor section: the supports (system mass less the bars) and, unless
    // the bars are beams carrying their own distributed mass, half the bars' mass.
    let anchor_mass = match system_mass {
        Some(total) => {
            if total < bar_mass {
                return Err(check
                    .err(
                        &f("system_mass_kg"),
                        total,
                        &format!("must be >= the bars' own mass {bar_mass:.4} kg"),
                    )
                    .into());
            }
            if beam.is_some() {
                (total - bar_mass) / 2.0
            } else {
                total / 2.0
            }
        }
        None => {
            if beam.is_some() {
                0.0
            } else {
                bar_mass / 2.0
            }
        }
    };
    Ok(BarParams {
        count: b.count,
        x1_m: x1,
        x2_m: x2,
        offset_m: offset,
        effective_stiffness_n_m: k_bar
            .map(|k| BarParams::series(k, anchor))
            .unwrap_or(f64::NAN),
        target_bending_hz: target,
        anchor_stiffness_n_m: anchor,
        youngs_modulus_pa: youngs.unwrap_or(STEEL_YOUNGS_MODULUS_PA),
        bar_mass_kg: bar_mass,
        anchor_mass_kg: anchor_mass,
        loss_factor,
        beam,
    })
}

fn supports(spec: &VehicleSpec, length: f64, check: &Check<'_>) -> Result<Supports> {
    match (&spec.bogies, spec.ground_spring.is_empty()) {
        (Some(_), false) => Err(check
            .err(
                "ground_spring",
                "[[ground_spring]]",
                "give [bogies] or [[ground_spring]], not both",
            )
            .into()),
        (None, true) => Err(check
            .err(
                "bogies",
                "missing",
                "the carbody needs supports: [bogies] or [[ground_spring]]",
            )
            .into()),
        (Some(b), true) => Ok(Supports::Bogies(bogies(b, length, check)?)),
        (None, false) => {
            let mut springs = Vec::new();
            for (i, g) in spec.ground_spring.iter().enumerate() {
                let f = |n: &str| format!("ground_spring[{i}].{n}");
                springs.push(GroundSpring {
                    x_m: check.on_body(&f("x_m"), g.x_m, length)?,
                    stiffness_n_m: check.positive(&f("stiffness_n_m"), g.stiffness_n_m)?,
                    loss_factor: check
                        .non_negative(&f("loss_factor"), g.loss_factor.unwrap_or(0.0))?,
                    damping_n_s_m: check
                        .non_negative(&f("damping_n_s_m"), g.damping_n_s_m.unwrap_or(0.0))?,
                });
            }
            Ok(Supports::Ground(springs))
        }
    }
}

fn bogies(b: &BogiesSpec, length: f64, check: &Check<'_>) -> Result<BogieParams> {
    let pivot = check.positive("bogies.pivot_distance_m", b.pivot_distance_m)?;
    if pivot > length {
        return Err(check
            .err(
                "bogies.pivot_distance_m",
                pivot,
                &format!("pivots must lie on the carbody: <= L = {length}"),
            )
            .into());
    }
    let elastic = match (b.wheelset_mass_kg, b.contact_stiffness_n_m) {
        (None, None) => None,
        (Some(m), Some(k)) => Some((
            check.positive("bogies.wheelset_mass_kg", m)?,
            check.positive("bogies.contact_stiffness_n_m", k)?,
        )),
        (Some(_), None) => {
            return Err(check
                .err(
                    "bogies.contact_stiffness_n_m",
                    "missing",
                    "needed with wheelset_mass_kg (elastic contact)",
                )
                .into());
        }
        (None, Some(_)) => {
            return Err(check
                .err(
                    "bogies.wheelset_mass_kg",
                    "missing",
                    "needed with contact_stiffness_n_m (elastic contact)",
                )
                .into());
        }
    };
    Ok(BogieParams {
        half_pivot_m: pivot / 2.0,
        half_wheelbase_m: check.positive("bogies.wheelbase_m", b.wheelbase_m)? / 2.0,
        frame_mass_kg: check.positive("bogies.frame_mass_kg", b.frame_mass_kg)?,
        frame_pitch_inertia_kg_m2: check.positive(
            "bogies.frame_pitch_inertia_kg_m2",
            b.frame_pitch_inertia_kg_m2,
        )?,
        k_secondary: check.positive("bogies.secondary_stiffness_n_m", b.secondary_stiffness_n_m)?,
        c_secondary: check
            .non_negative("bogies.secondary_damping_n_s_m", b.secondary_damping_n_s_m)?,
        k_primary: check.positive("bogies.primary_stiffness_n_m", b.primary_stiffness_n_m)?,
        c_primary: check.non_negative("bogies.primary_damping_n_s_m", b.primary_damping_n_s_m)?,
        elastic_wheelset: elastic,
    })
}

fn positions(
    spec: &VehicleSpec,
    supports: &Supports,
    length: f64,
    check: &Check<'_>,
) -> Result<Vec<super::Position>> {
    use super::Position;
    let mut out = vec![Position {
        name: "centre".into(),
        x_m: length / 2.0,
    }];
    if let Supports::Bogies(b) = supports {
        out.push(Position {
            name: "front-bogie".into(),
            x_m: length / 2.0 - b.half_pivot_m,
        });
        out.push(Position {
            name: "rear-bogie".into(),
            x_m: length / 2.0 + b.half_pivot_m,
        });
    }
    for (i, p) in spec.position.iter().enumerate() {
        let name_ok = !p.name.is_empty()
            && p.name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_');
        if !name_ok {
            return Err(check
                .err(
                    &format!("position[{i}].name"),
                    format!("{:?}", p.name),
                    "must be non-empty, letters, digits, `-` or `_`",
                )
                .into());
        }
        if out.iter().any(|q| q.name == p.name) {
            return Err(check
                .err(
                    &format!("position[{i}].name"),
                    &p.name,
                    "must be unique (centre, front-bogie, rear-bogie are defaults)",
                )
                .into());
        }
        let x = check.on_body(&format!("position[{i}].x_m"), p.x_m, length)?;
        out.push(Position {
            name: p.name.clone(),
            x_m: x,
        });
    }
    Ok(out)
}
