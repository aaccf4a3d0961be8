//! Assembly of bodies and force elements into a [`LinearSystem`], and the recorded outputs.
//!
//! Bodies own coordinates, handed out by the [`Registry`] in the order the bodies are added:
//! the carbody (modal coordinates, or rigid bounce at the centre of mass and pitch), then per
//! bogie (front, rear) bounce at the pivot and pitch, then the wheelsets' bounce when the
//! contact is elastic, then each equipment item's bounce (and pitch). Nothing counts
//! coordinates by hand. Force elements ([`crate::model::elements`]) join a point of one body to
//! a point of another or to the track input along a [`Joint`]; each declares its internal
//! states, which the registry numbers after the coordinates are known.
//!
//! Time-domain equivalent of the hysteretic terms: with the undamped system modes
//! `K φ_i = ω_i² M φ_i` (`φᵀ M φ = 1`, internal states locked, i.e. `K` including the series
//! stiffnesses) and `η_i = φ_iᵀ K_h φ_i / ω_i²`, `C_h = M Φ diag(η_i ω_i) Φᵀ M`, so that mode `i`
//! has the viscous ratio `η_i/2` at its own frequency (exact for one mode; the off-diagonal modal
//! terms of `K_h` are dropped).

pub mod bars;
mod bogies;
mod carbody;
mod equipment;
mod list;
mod registry;

use nalgebra::{DMatrix, DVector};

pub use carbody::CarbodyRep;
pub use registry::Registry;

use super::Position;
use super::elements::{Element, Indices, Joint, Nonlinear, Stamp};
use super::params::{ElementParams, EquipmentParams, Supports};
use super::system::{ChannelGroup, InternalStates, LinearSystem, ModeClass, OutputDef, Quantity};
use crate::numeric::eigen::generalized_symmetric;

/// The assembled system with its classes, labels and outputs.
#[derive(Debug, Clone)]
pub struct Assembled {
    /// The system.
    pub system: LinearSystem,
    /// The class of each coordinate (what a mode dominated by it is).
    pub classes: Vec<ModeClass>,
    /// A label per coordinate (`classes[i].label()`).
    pub labels: Vec<String>,
    /// The recorded outputs.
    pub outputs: Vec<OutputDef>,
    /// Highest undamped natural frequency, Hz.
    pub max_frequency_hz: f64,
    /// The non-linear elements (empty for a linear vehicle).
    pub nonlinear: Vec<NonlinearPlaced>,
    /// The linear force elements in the order they were added (templates' first, then the
    /// `[[element]]` list).
    pub placed: Vec<Placed>,
}

/// A force element placed in the system: what it is, where it acts, its first internal state.
#[derive(Debug, Clone)]
pub struct Placed {
    /// Name of the element, e.g. `secondary-front damper`.
    pub name: String,
    /// The element.
    pub element: Element,
    /// Its deflection.
    pub joint: Joint,
    /// Where its internal states and node coordinates start.
    pub at: Indices,
}

/// A non-linear force element placed in the system (its linear part, if any, is a [`Placed`]).
#[derive(Debug, Clone)]
pub struct NonlinearPlaced {
    /// Name, e.g. `secondary-front bump stop`.
    pub name: String,
    /// Its law.
    pub law: Nonlinear,
    /// Its deflection.
    pub joint: Joint,
    /// The suspension force output (by name) its force input adds to: a stop's force and a
    /// rigidly mounted damper curve's correction add to the suspension's force; on bushes the
    /// correction acts through the stroke, already in the bush force.
    pub force_output: Option<String>,
}

/// The force elements of the system, with the numbering of their internal states.
#[derive(Debug, Clone, Default)]
pub struct Elements {
    /// The elements in the order they were added.
    pub placed: Vec<Placed>,
    /// Internal states numbered so far.
    pub internal: usize,
    /// The non-linear elements, in the order they were added.
    pub nonlinear: Vec<NonlinearPlaced>,
}

impl Elements {
    /// Adds `element` on `joint` (an element without node coordinates); returns its index.
    pub fn push(&mut self, name: impl Into<String>, element: Element, joint: Joint) -> usize {
        self.push_at(name, element, joint, 0)
    }

    /// Adds `element` on `joint`, its node coordinates from `q0`; returns its index.
    pub fn push_at(
        &mut self,
        name: impl Into<String>,
        element: Element,
        joint: Joint,
        q0: usize,
    ) -> usize {
        let z0 = self.internal;
        self.internal += element.internal_states();
        self.placed.push(Placed {
            name: name.into(),
            element,
            joint,
            at: Indices { z0, q0 },
        });
        self.placed.len() - 1
    }

    /// The deflection (m) of element `i` as an output.
    pub fn deflection(&self, i: usize, out: &mut OutputDef) {
        super::elements::add_deflection(&self.placed[i].joint, 1.0, out);
    }

    /// The summed force (N) of elements `ids` (parallel elements of one suspension).
    pub fn force(&self, ids: &[usize], out: &mut OutputDef) {
        for &i in ids {
            let p = &self.placed[i];
            p.element.add_force(&p.joint, p.at, out);
        }
    }
}

/// Sizes of the system: coordinates, internal states, track inputs.
#[derive(Debug, Clone, Copy)]
pub struct Sizes {
    /// Coordinates `n`.
    pub n: usize,
    /// Internal states `n_z`.
    pub nz: usize,
    /// Track inputs `n_w`.
    pub nw: usize,
}

impl Sizes {
    fn triple(self) -> (usize, usize, usize) {
        (self.n, self.nz, self.nw)
    }

    /// A zero output.
    pub fn output(
        self,
        name: String,
        group: ChannelGroup,
        field: String,
        unit: &'static str,
        quantity: Quantity,
        fill: impl FnOnce(&mut OutputDef),
    ) -> OutputDef {
        let mut o = OutputDef::zeros(name, group, field, unit, quantity, self.triple());
        fill(&mut o);
        o
    }
}

/// Assembles the system from the carbody, its supports, the suspended equipment and the
/// `[[element]]` list.
pub fn assemble(
    carbody: &CarbodyRep,
    supports: &Supports,
    positions: &[Position],
    equipment: &[EquipmentParams],
    list: &[ElementParams],
) -> Result<Assembled, crate::Error> {
    // Bodies: coordinates first.
    let mut reg = Registry::default();
    let body = carbody::add(&mut reg, carbody);
    let running = match supports {
        Supports::Bogies(b) => Some(bogies::add_bodies(&mut reg, b)),
        Supports::Ground(_) => None,
    };
    let items = equipment::add_bodies(&mut reg, equipment);
    let nodes = list::add_nodes(&mut reg, list);
    let n = reg.len();
    let nw = if running.is_some() { 4 } else { 0 };
    let mut sizes = Sizes { n, nz: 0, nw };

    // Force elements: where they act, and their internal states.
    let mut elements = Elements::default();
    let length = carbody.length_m();
    let carbody_point = |x: f64| body.point(carbody, x, n);
    if let Supports::Ground(springs) = supports {
        for g in springs {
            let joint = Joint {
                a: carbody_point(g.x_m),
                a0: DVector::zeros(0),
            };
            elements.push(g.spring.name.clone(), g.spring.element.clone(), joint);
        }
    }
    let suspension = match (&running, supports) {
        (Some(r), Supports::Bogies(b)) => Some(bogies::add_elements(
            &mut elements,
            r,
            b,
            length,
            &carbody_point,
            n,
        )),
        _ => None,
    };
    let mounts = equipment::add_elements(&mut elements, &items, equipment, &carbody_point, n);
    let ends = list::Bodies {
        running: running.as_ref(),
        supports,
        items: &items,
        equipment,
        length,
        nw,
    };
    let listed = list::add_elements(&mut elements, &ends, list, &nodes, &carbody_point, n);
    sizes.nz = elements.internal;

    // Stamps.
    let mut st = Stamp::zeros(n, sizes.nz, nw);
    carbody::stamp(carbody, &body, &mut st);
    for (i, m) in reg.masses() {
        st.m[(i, i)] += m;
    }
    for p in &elements.placed {
        p.element.stamp(&p.joint, p.at, &mut st);
    }
    let mut names = vec![String::new(); sizes.nz];
    for p in &elements.placed {
        for k in 0..p.element.internal_states() {
            names[p.at.z0 + k] = p.name.clone();
        }
    }

    // Outputs, typed.
    let mut outputs = Vec::new();
    for (ip, p) in positions.iter().enumerate() {
        let r = carbody_point(p.x_m);
        outputs.push(sizes.output(
            format!("{}_az_m_s2", p.name),
            ChannelGroup::CarbodyAcceleration,
            p.name.clone(),
            "m/s^2",
            Quantity::CarbodyAcceleration { position: ip },
            |o| o.qdd = r,
        ));
    }
    for (ip, p) in positions.iter().enumerate() {
        let r = carbody_point(p.x_m);
        outputs.push(sizes.output(
            format!("{}_w_m", p.name),
            ChannelGroup::CarbodyDisplacement,
            p.name.clone(),
            "m",
            Quantity::CarbodyDisplacement { position: ip },
            |o| o.q = r,
        ));
    }
    if let (Some(r), Some(s)) = (&running, &suspension) {
        bogies::outputs(r, s, &elements, sizes, &mut outputs);
    }
    equipment::outputs(&items, &mounts, &elements, sizes, &mut outputs);
    list::outputs(list, &listed, &elements, sizes, &mut outputs);

    let wheelset_offsets_m = match supports {
        Supports::Bogies(b) => {
            let xs = wheelset_positions(length, b);
            xs.iter().map(|x| x - xs[0]).collect()
        }
        Supports::Ground(_) => Vec::new(),
    };
    let (values, vectors) =
        generalized_symmetric(&st.k, &st.m).ok_or_else(|| crate::Error::Numerical {
            what: "system eigenproblem (mass matrix not positive definite)".into(),
        })?;
    let max_frequency_hz =
        values.last().copied().unwrap_or(0.0).max(0.0).sqrt() / (2.0 * std::f64::consts::PI);
    let damping_time = &st.c + hysteretic_equivalent(&st.m, &st.kh, &values, &vectors);
    let classes = reg.classes().to_vec();
    let labels = classes.iter().map(ModeClass::label).collect();
    let system = LinearSystem {
        mass: st.m,
        damping: st.c,
        hysteretic: st.kh,
        damping_time,
        stiffness: st.k,
        track_displacement: st.ed,
        track_velocity: st.ev,
        wheelset_offsets_m,
        coordinates: reg.coordinates().to_vec(),
        internal: InternalStates {
            damping: st.cz,
            stiffness: st.kzz,
            coupling: st.kqz,
            track_displacement: st.ezd,
            names,
        },
    };
    Ok(Assembled {
        system,
        classes,
        labels,
        outputs,
        max_frequency_hz,
        nonlinear: elements.nonlinear,
        placed: elements.placed,
    })
}

/// `C_h = M Φ diag(η_i ω_i) Φᵀ M` from the undamped modes `(λ_i = ω_i², φ_i)` (module docs).
pub(crate) fn hysteretic_equivalent(
    m: &DMatrix<f64>,
    kh: &DMatrix<f64>,
    values: &[f64],
    vectors: &DMatrix<f64>,
) -> DMatrix<f64> {
    let n = m.nrows();
    let mut ch = DMatrix::zeros(n, n);
    if kh.iter().any(|&v| v != 0.0) {
        let mphi = m * vectors;
        // A zero eigenvalue (a free node of an element, e.g. an inerter and damper in series)
        // is skipped like a negative one: its rounding must not divide.
        let floor = 1e-12 * values.last().copied().unwrap_or(0.0);
        for (i, &lam) in values.iter().enumerate() {
            if lam <= 0.0 || lam <= floor {
                continue;
            }
            let phi = vectors.column(i);
            let eta_i = phi.dot(&(kh * phi)) / lam;
            let col = mphi.column(i);
            ch += (col * col.transpose()) * (eta_i * lam.sqrt());
        }
    }
    ch
}

/// Wheelset positions along the carbody, m, leading first.
pub fn wheelset_positions(length: f64, b: &super::params::BogieParams) -> Vec<f64> {
    let mut xs = Vec::new();
    for pivot in [length / 2.0 - b.half_pivot_m, length / 2.0 + b.half_pivot_m] {
        xs.push(pivot - b.half_wheelbase_m);
        xs.push(pivot + b.half_wheelbase_m);
    }
    xs
}
