//! Validated physical parameters of a vehicle (SI), from a [`VehicleSpec`](crate::model::spec::VehicleSpec) and a variant.
//!
//! Every rule a vehicle file must satisfy is checked here; a broken rule is an [`Invalid`](crate::Invalid) naming
//! the file, the field, the value and the rule.

mod bars;
mod carbody;
pub(crate) mod check;
mod elements;
mod equipment;
mod resolve;
mod supports;

pub use elements::{ElementParams, End};
pub use resolve::{check_variant_names, expanded_spec, resolve};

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
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleParams {
    /// The carbody.
    pub carbody: CarbodyParams,
    /// The bar system, if any.
    pub bars: Option<BarParams>,
    /// What carries the carbody.
    pub supports: Supports,
    /// Comfort positions (defaults first).
    pub positions: Vec<super::Position>,
    /// Elastically suspended equipment on the carbody, in file order.
    pub equipment: Vec<EquipmentParams>,
    /// The `[[element]]`s, in file order (variant's additions last).
    pub elements: Vec<ElementParams>,
    /// Damping ratios of the assembled system's modes, if given.
    pub system_damping: Option<crate::model::damping::SystemDampingParams>,
}

/// Elastically suspended underframe equipment: a rigid mass on one or two mounts.
#[derive(Debug, Clone, PartialEq)]
pub struct EquipmentParams {
    /// Name (unique; modes `equipment NAME bounce|pitch`).
    pub name: String,
    /// Centre of mass along the carbody, m.
    pub x_m: f64,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Pitch inertia about the centre of mass, kg·m² (`None`: one mount, bounce only).
    pub pitch_inertia_kg_m2: Option<f64>,
    /// Mount positions along the carbody, m (one, or two at `x ± spacing/2`).
    pub mounts_x_m: Vec<f64>,
    /// The mounts (`equipment-NAME-mount-K`, a `kelvin` each from the template: stiffness
    /// given or from `mount_tuned_hz`, damping, loss factor).
    pub mounts: Vec<NamedElement>,
}

/// The carbody.
#[derive(Debug, Clone, PartialEq)]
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
    /// Modes imported from a 3-D FE model.
    Imported(ImportedParams),
}

/// A carbody whose modes come from a 3-D FE model: the line modes read from the file and the
/// import options.
#[derive(Debug, Clone, PartialEq)]
pub struct ImportedParams {
    /// The modes along the carbody line, SI.
    pub line: std::sync::Arc<crate::model::fe::LineModes>,
    /// Import options.
    pub options: crate::model::fe::ImportOptions,
}

impl CarbodyParams {
    /// Carbody length, m.
    pub fn length_m(&self) -> f64 {
        match self {
            CarbodyParams::Beam(b) | CarbodyParams::RigidFromBeam(b) => b.length_m,
            CarbodyParams::Rigid { length_m, .. } => *length_m,
            CarbodyParams::Imported(p) => p.options.length_m,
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
    /// Rotary inertia per length `ρI`, kg·m (0: left out).
    pub rotary_inertia_kg_m: f64,
}

/// The flexible carbody.
#[derive(Debug, Clone, PartialEq)]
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
#[derive(Debug, Clone, Default, PartialEq)]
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
#[derive(Debug, Clone, PartialEq)]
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
    /// The anchorage's compliance terms, when computed from `[bars.anchorage]`.
    pub anchorage: Option<crate::model::anchorage::AnchorageTerms>,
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
    /// The bar's section and material, when the bars are given (or sized) as a section.
    pub section: BarSection,
}

/// The bar's cross-section and material: what the sizing varies (the diameter) and what the
/// stress, buckling and fatigue checks need.
#[derive(Debug, Clone, PartialEq)]
pub struct BarSection {
    /// Solid (or tube outer) diameter, m; `None` when the bars are given by their axial
    /// stiffness, or not yet sized.
    pub diameter_m: Option<f64>,
    /// Tube wall thickness, m (`None`: solid).
    pub wall_thickness_m: Option<f64>,
    /// Material density, kg/m³ (`None`: massless bars).
    pub density_kg_m3: Option<f64>,
    /// Mass of the supports (the bar system's mass less the bars), all anchors together, kg.
    pub supports_mass_kg: f64,
    /// Elements along a bar when the bars are beams.
    pub beam_elements: Option<usize>,
    /// Yield strength, Pa.
    pub yield_strength_pa: Option<f64>,
    /// EN 1993-1-9 detail category `Δσ_C`, MPa.
    pub fatigue_detail_category_mpa: f64,
    /// Effective length factor `K` of the Euler load (1: pinned–pinned).
    pub buckling_length_factor: f64,
}

/// Default EN 1993-1-9 detail category, MPa.
pub const DEFAULT_DETAIL_CATEGORY_MPA: f64 = 71.0;

impl BarSection {
    /// Cross-section area (m²) at diameter `d` (m): `π·d²/4` solid, `π·t·(d − t)` for a tube of
    /// wall `t` (`d ≥ 2t`; at `d = 2t` both are the solid bar).
    pub fn area_at(&self, d: f64) -> f64 {
        match self.wall_thickness_m {
            Some(t) if d > 2.0 * t => std::f64::consts::PI * t * (d - t),
            _ => std::f64::consts::PI * d * d / 4.0,
        }
    }

    /// Second moment of area (m⁴) at diameter `d`: `π·(d⁴ − d_i⁴)/64`, `d_i = max(d − 2t, 0)`.
    pub fn second_moment_at(&self, d: f64) -> f64 {
        let di = self
            .wall_thickness_m
            .map_or(0.0, |t| (d - 2.0 * t).max(0.0));
        std::f64::consts::PI * (d.powi(4) - di.powi(4)) / 64.0
    }

    /// The diameter (m) with cross-section area `a` (m²), the inverse of [`area_at`](Self::area_at).
    pub fn diameter_for_area(&self, a: f64) -> f64 {
        let solid = (4.0 * a / std::f64::consts::PI).sqrt();
        match self.wall_thickness_m {
            Some(t) if solid > 2.0 * t => a / (std::f64::consts::PI * t) + t,
            _ => solid,
        }
    }

    /// The smallest diameter of the section's family (m): `2t` for a tube (the solid bar of that
    /// diameter), 0 for a solid bar (no bar).
    pub fn min_diameter_m(&self) -> f64 {
        self.wall_thickness_m.map_or(0.0, |t| 2.0 * t)
    }

    /// Current cross-section area, m².
    pub fn area_m2(&self) -> Option<f64> {
        self.diameter_m.map(|d| self.area_at(d))
    }
}

/// The bars as beams (all `count` bars together, moving in phase).
#[derive(Debug, Clone, Copy, PartialEq)]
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

    /// Diameter (m) of a bar of axial stiffness `k_bar` (N/m): `k_bar = E·A(d)/(x2 − x1)`, with
    /// the section's family (solid, or a tube of the given wall).
    pub fn diameter_for(&self, k_bar: f64) -> f64 {
        let span = self.x2_m - self.x1_m;
        match self.section.wall_thickness_m {
            // Solid: `d = √(4·k_bar·L/(π·E))`, in this order (the report's historic rounding).
            None => (4.0 * k_bar * span / (std::f64::consts::PI * self.youngs_modulus_pa)).sqrt(),
            Some(_) => self
                .section
                .diameter_for_area(k_bar * span / self.youngs_modulus_pa),
        }
    }

    /// The bars resized to diameter `d` (m): axial stiffness `E·A/L` in series with the anchors,
    /// mass `count·ρ·A·L` (lumped half at each anchor, or distributed on the bar beams), bending
    /// `count·E·I` of the beams — everything that follows the section, in one place (the file's
    /// sizing and every step of `design-bars` call it).
    pub fn sized(&self, d: f64) -> BarParams {
        let mut b = self.clone();
        let s = &mut b.section;
        s.diameter_m = Some(d);
        let (area, inertia) = (s.area_at(d), s.second_moment_at(d));
        let span = self.x2_m - self.x1_m;
        let count = f64::from(self.count);
        b.effective_stiffness_n_m = if area > 0.0 {
            BarParams::series(
                self.youngs_modulus_pa * area / span,
                self.anchor_stiffness_n_m,
            )
        } else {
            0.0
        };
        b.target_bending_hz = None;
        b.bar_mass_kg = s.density_kg_m3.map_or(0.0, |rho| count * rho * area * span);
        b.beam = match (s.beam_elements, s.density_kg_m3) {
            (Some(elements), Some(rho)) if area > 0.0 => Some(BarBeam {
                elements,
                bending_stiffness_n_m2: count * self.youngs_modulus_pa * inertia,
                mass_per_length_kg_m: count * rho * area,
            }),
            _ => None,
        };
        b.anchor_mass_kg = if b.beam.is_some() {
            s.supports_mass_kg / 2.0
        } else {
            (s.supports_mass_kg + b.bar_mass_kg) / 2.0
        };
        b
    }

    /// Cross-section area of one bar, m², when the section is known.
    pub fn area_m2(&self) -> Option<f64> {
        self.section.area_m2()
    }

    /// Euler buckling load of one bar between its anchors, N: `π²·E·I/(K·(x2 − x1))²`.
    pub fn euler_load_n(&self) -> Option<f64> {
        let d = self.section.diameter_m?;
        let kl = self.section.buckling_length_factor * (self.x2_m - self.x1_m);
        Some(
            std::f64::consts::PI.powi(2)
                * self.youngs_modulus_pa
                * self.section.second_moment_at(d)
                / (kl * kl),
        )
    }

    /// Highest effective stiffness reachable with infinitely stiff bars on these anchorages, N/m.
    pub fn max_effective_stiffness(&self) -> f64 {
        self.anchor_stiffness_n_m / 2.0
    }
}

/// What carries the carbody.
#[derive(Debug, Clone, PartialEq)]
// Built once per model and never in a loop: the size difference (the bogies' curves and stops)
// costs nothing worth a box.
#[allow(clippy::large_enum_variant)]
pub enum Supports {
    /// Two bogies with suspensions, wheelsets on the track.
    Bogies(BogieParams),
    /// Springs to the ground.
    Ground(Vec<GroundSpring>),
}

/// Bogies, suspensions and wheelsets: the `[bogies]` template expanded into named elements.
#[derive(Debug, Clone, PartialEq)]
pub struct BogieParams {
    /// Half pivot distance `a_c`, m.
    pub half_pivot_m: f64,
    /// Half wheelbase `a_b`, m.
    pub half_wheelbase_m: f64,
    /// Frame mass, kg.
    pub frame_mass_kg: f64,
    /// Frame pitch inertia, kg·m².
    pub frame_pitch_inertia_kg_m2: f64,
    /// Wheelset mass with elastic contact, kg (`None`: wheelsets rigid on the track).
    pub wheelset_mass_kg: Option<f64>,
    /// The secondary suspensions, front then rear (`secondary-front`, `secondary-rear`).
    pub secondary: Vec<Suspension>,
    /// The primary suspensions, wheelset 1 to 4 (`primary-1`, …).
    pub primary: Vec<Suspension>,
    /// The wheel–rail contact springs with elastic contact (`contact-1`, …), else empty.
    pub contact: Vec<NamedElement>,
}

/// One suspension of the template: its elements in parallel on one deflection, and the
/// non-linear laws on it.
#[derive(Debug, Clone, PartialEq)]
pub struct Suspension {
    /// Name, e.g. `secondary-front` (outputs `NAME_deflection_m`, `NAME_force_n`).
    pub name: String,
    /// The elements in parallel (a damper a curve acts on comes last).
    pub parts: Vec<NamedElement>,
    /// The dampers' force–velocity curve and its slope at zero `c₀` (N·s/m), the last part's
    /// linear damping.
    pub curve: Option<(crate::model::elements::DamperCurve, f64)>,
    /// Its bump stops (both sides together).
    pub stop: Option<crate::model::elements::BumpStop>,
}

/// A force element with the name a template gave it (`secondary-front-damper`,
/// `equipment-converter-mount-1`), addressable by that name.
#[derive(Debug, Clone)]
pub struct NamedElement {
    /// Name.
    pub name: String,
    /// The element.
    pub element: crate::model::elements::Element,
}

impl NamedElement {
    /// `element` named `name`.
    pub fn new(name: impl Into<String>, element: crate::model::elements::Element) -> Self {
        NamedElement {
            name: name.into(),
            element,
        }
    }
}

impl PartialEq for NamedElement {
    fn eq(&self, other: &Self) -> bool {
        self.name == other.name && elements::same_element(&self.element, &other.element)
    }
}

/// A spring to the ground (`ground-spring-N`).
#[derive(Debug, Clone, PartialEq)]
pub struct GroundSpring {
    /// Position, m.
    pub x_m: f64,
    /// The spring (a `kelvin` from the template).
    pub spring: NamedElement,
}

/// Where a placed element acts: its two ends as a vehicle file names them (`carbody`,
/// `bogie-front`, `wheelset-2`, `equipment-NAME`, `ground`; `track` for a contact spring's
/// rail) and its point along the carbody, m.
#[derive(Debug, Clone, PartialEq)]
pub struct ElementEnds {
    /// The placed element's name (`secondary-front-damper`, `element-NAME`).
    pub name: String,
    /// First end (the deflection is `w_from − w_to`).
    pub from: String,
    /// Second end.
    pub to: String,
    /// Point along the carbody, m (`None`: a list element joining two points that need none).
    pub x_m: Option<f64>,
}

impl VehicleParams {
    /// Every force element the templates made (`[bogies]`' suspensions and contact springs,
    /// ground springs, equipment mounts), in template order.
    pub fn template_elements(&self) -> Vec<&NamedElement> {
        let mut out: Vec<&NamedElement> = Vec::new();
        match &self.supports {
            Supports::Bogies(b) => {
                for s in b.secondary.iter().chain(&b.primary) {
                    out.extend(&s.parts);
                }
                out.extend(&b.contact);
            }
            Supports::Ground(springs) => out.extend(springs.iter().map(|g| &g.spring)),
        }
        for e in &self.equipment {
            out.extend(&e.mounts);
        }
        out
    }

    /// The ends of every element the templates and the list place, in no particular order:
    /// what `railride model` prints beside each element (the template's geometry: a secondary
    /// at its pivot `L/2 ∓ p/2`, a primary at its wheelset `pivot ∓ w/2`, a mount at its `x`).
    pub fn element_ends(&self) -> Vec<ElementEnds> {
        let ends = |name: &str, from: String, to: String, x_m: Option<f64>| ElementEnds {
            name: name.to_string(),
            from,
            to,
            x_m,
        };
        let length = self.carbody.length_m();
        let mut out = Vec::new();
        match &self.supports {
            Supports::Bogies(b) => {
                let pivots = [length / 2.0 - b.half_pivot_m, length / 2.0 + b.half_pivot_m];
                let bogie = |i: usize| End::Bogie(i).label();
                for (i, s) in b.secondary.iter().enumerate() {
                    for p in &s.parts {
                        out.push(ends(&p.name, "carbody".into(), bogie(i), Some(pivots[i])));
                    }
                }
                for (j, s) in b.primary.iter().enumerate() {
                    let side = if j % 2 == 0 { -1.0 } else { 1.0 };
                    let x = pivots[j / 2] + side * b.half_wheelbase_m;
                    for p in &s.parts {
                        let to = End::Wheelset(j).label();
                        out.push(ends(&p.name, bogie(j / 2), to, Some(x)));
                    }
                }
                for (j, c) in b.contact.iter().enumerate() {
                    let x =
                        pivots[j / 2] + if j % 2 == 0 { -1.0 } else { 1.0 } * b.half_wheelbase_m;
                    out.push(ends(
                        &c.name,
                        End::Wheelset(j).label(),
                        "track".into(),
                        Some(x),
                    ));
                }
            }
            Supports::Ground(springs) => {
                for g in springs {
                    let ground = End::Ground.label();
                    out.push(ends(&g.spring.name, "carbody".into(), ground, Some(g.x_m)));
                }
            }
        }
        for e in &self.equipment {
            for (m, x) in e.mounts.iter().zip(&e.mounts_x_m) {
                let to = End::Equipment(e.name.clone()).label();
                out.push(ends(&m.name, "carbody".into(), to, Some(*x)));
            }
        }
        for l in &self.elements {
            out.push(ends(
                &format!("element-{}", l.name),
                l.from.label(),
                l.to.label(),
                l.x_m,
            ));
        }
        out
    }
}
