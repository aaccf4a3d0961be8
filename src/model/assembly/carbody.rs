//! The carbody body: free–free beam modes or modes imported from a 3-D FE model (modal
//! coordinates, structural damping and loss factors of their own) or a rigid body (bounce at the
//! centre of mass and pitch).

use nalgebra::{DMatrix, DVector};

use super::registry::Registry;
use crate::model::elements::Stamp;
use crate::model::fe::ImportedModes;
use crate::model::structure::{CarbodyModeKind, CarbodyModes};
use crate::model::system::{Coordinate, ModeClass};

/// The carbody as the system sees it.
#[derive(Debug, Clone)]
pub enum CarbodyRep {
    /// Free–free modes of the flexible carbody.
    Modal(Box<CarbodyModes>),
    /// Free–free modes imported from a 3-D FE model.
    Imported(Box<ImportedModes>),
    /// A rigid carbody.
    Rigid {
        /// Length, m.
        length_m: f64,
        /// Mass, kg.
        mass_kg: f64,
        /// Centre of mass, m from the front end.
        cg_m: f64,
        /// Pitch inertia about the centre of mass, kg·m².
        pitch_inertia_kg_m2: f64,
    },
}

impl CarbodyRep {
    /// Number of carbody coordinates.
    pub fn dof(&self) -> usize {
        match self {
            CarbodyRep::Modal(m) => m.shapes.ncols(),
            CarbodyRep::Imported(m) => m.frequencies_hz.len(),
            CarbodyRep::Rigid { .. } => 2,
        }
    }

    /// Coefficients of the carbody vertical displacement at `x` (m) on the carbody coordinates.
    pub fn row(&self, x: f64) -> DVector<f64> {
        match self {
            CarbodyRep::Modal(m) => m.displacement_row(x),
            CarbodyRep::Imported(m) => m.displacement_row(x),
            CarbodyRep::Rigid { cg_m, .. } => DVector::from_vec(vec![1.0, x - cg_m]),
        }
    }

    /// Carbody length, m.
    pub fn length_m(&self) -> f64 {
        match self {
            CarbodyRep::Modal(m) => *m.structure.nodes_x.last().unwrap_or(&0.0),
            CarbodyRep::Imported(m) => m.length_m,
            CarbodyRep::Rigid { length_m, .. } => *length_m,
        }
    }

    /// The modal carbody's frequencies (Hz), damping ratios, mode kinds and modal hysteretic
    /// stiffness (`None` for a rigid carbody).
    pub fn modal(&self) -> Option<ModalView<'_>> {
        match self {
            CarbodyRep::Modal(m) => Some((
                &m.frequencies_hz,
                &m.damping_ratios,
                &m.kinds,
                &m.hysteretic,
            )),
            CarbodyRep::Imported(m) => Some((
                &m.frequencies_hz,
                &m.damping_ratios,
                &m.kinds,
                &m.hysteretic,
            )),
            CarbodyRep::Rigid { .. } => None,
        }
    }
}

/// A modal carbody's frequencies (Hz), damping ratios, mode kinds and modal hysteretic stiffness.
pub type ModalView<'a> = (
    &'a [f64],
    &'a [f64],
    &'a [CarbodyModeKind],
    &'a DMatrix<f64>,
);

/// Where the carbody's coordinates sit in the system.
#[derive(Debug, Clone, Copy)]
pub struct CarbodyBody {
    /// First coordinate.
    pub first: usize,
    /// Number of coordinates.
    pub count: usize,
}

impl CarbodyBody {
    /// The vertical displacement at `x` (m) on the system coordinates (length `n`).
    pub fn point(&self, carbody: &CarbodyRep, x: f64, n: usize) -> DVector<f64> {
        let mut v = DVector::zeros(n);
        v.rows_mut(self.first, self.count)
            .copy_from(&carbody.row(x));
        v
    }
}

/// Registers the carbody's coordinates.
pub fn add(reg: &mut Registry, carbody: &CarbodyRep) -> CarbodyBody {
    let first = reg.len();
    match carbody {
        CarbodyRep::Modal(_) | CarbodyRep::Imported(_) => {
            let (frequencies_hz, kinds) = carbody
                .modal()
                .map(|(f, _, k, _)| (f, k))
                .unwrap_or((&[], &[]));
            for i in 0..frequencies_hz.len() {
                let kind = kinds[i];
                reg.add(
                    Coordinate::CarbodyMode {
                        index: i,
                        frequency_hz: frequencies_hz[i],
                    },
                    ModeClass::from(kind),
                    None,
                );
            }
        }
        CarbodyRep::Rigid {
            mass_kg,
            pitch_inertia_kg_m2,
            ..
        } => {
            reg.add(
                Coordinate::CarbodyBounce,
                ModeClass::CarbodyBounce,
                Some(*mass_kg),
            );
            reg.add(
                Coordinate::CarbodyPitch,
                ModeClass::CarbodyPitch,
                Some(*pitch_inertia_kg_m2),
            );
        }
    }
    CarbodyBody {
        first,
        count: carbody.dof(),
    }
}

/// Stamps the modal carbody's own terms: unit modal mass, `ω_i²`, `2ζ_iω_i` and the modal
/// hysteretic matrix of the bars' and structure's loss factors.
pub fn stamp(carbody: &CarbodyRep, body: &CarbodyBody, st: &mut Stamp) {
    if let Some((frequencies_hz, damping_ratios, _, hysteretic)) = carbody.modal() {
        let o = body.first;
        for i in 0..body.count {
            st.m[(o + i, o + i)] = 1.0;
            let w = 2.0 * std::f64::consts::PI * frequencies_hz[i];
            st.k[(o + i, o + i)] = w * w;
            st.c[(o + i, o + i)] = 2.0 * damping_ratios[i] * w;
        }
        st.kh
            .view_mut((o, o), (body.count, body.count))
            .copy_from(hysteretic);
    }
}
