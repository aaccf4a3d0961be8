//! Free–free modal reduction of the carbody structure: the two rigid modes (translation and
//! rotation about the centre of mass) and the elastic modes below the cut-off, mass-normalised,
//! each classified as symmetric or antisymmetric bending or as a local mode of the bars.

use nalgebra::{DMatrix, DVector};

use super::beam::{self, Structure};
use super::params::{BarParams, BeamParams, ModalDamping};
use crate::numeric::eigen::generalized_symmetric;

/// What a free–free carbody mode is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CarbodyModeKind {
    /// Rigid translation (bounce).
    Bounce,
    /// Rigid rotation about the centre of mass (pitch).
    Pitch,
    /// Elastic bending mode `number` (1-based among bending modes), symmetric or not about
    /// mid-length.
    Bending {
        /// 1-based index among the bending modes.
        number: usize,
        /// Symmetric about `L/2`.
        symmetric: bool,
    },
    /// A local bending mode of the bars (most of its kinetic energy in the bars).
    Bar {
        /// 1-based index among the bar modes.
        number: usize,
    },
    /// A mode of an imported FE carbody that is not beam-like (a plate or local mode: its
    /// cross-sections distort; `fe::imported`).
    Local {
        /// 1-based index among the local modes.
        number: usize,
    },
}

/// The retained free–free modes of the carbody structure.
#[derive(Debug, Clone)]
pub struct CarbodyModes {
    /// The finite-element structure.
    pub structure: Structure,
    /// Mode shapes (structural DOFs × retained modes), `Φᵀ M Φ = I`; rigid modes first.
    pub shapes: DMatrix<f64>,
    /// Free–free natural frequencies, Hz (0 for the rigid modes).
    pub frequencies_hz: Vec<f64>,
    /// What each mode is.
    pub kinds: Vec<CarbodyModeKind>,
    /// Modal damping ratio of each mode (0 for the rigid modes).
    pub damping_ratios: Vec<f64>,
    /// Hysteretic stiffness in modal coordinates `Φᵀ K_h Φ`.
    pub hysteretic: DMatrix<f64>,
    /// Total mass, kg.
    pub mass_kg: f64,
    /// Centre of mass, m from the front end.
    pub cg_m: f64,
    /// Pitch inertia about the centre of mass, kg·m².
    pub pitch_inertia_kg_m2: f64,
    /// Frequency of the first elastic mode above the cut-off (not retained), Hz, if any.
    pub first_dropped_hz: Option<f64>,
}

impl CarbodyModes {
    /// Coefficients of the carbody displacement `w(x)` (m) on the modal coordinates.
    pub fn displacement_row(&self, x: f64) -> DVector<f64> {
        let coeffs = self.structure.displacement_coefficients(x);
        DVector::from_fn(self.shapes.ncols(), |j, _| {
            coeffs.iter().map(|&(d, n)| n * self.shapes[(d, j)]).sum()
        })
    }
}

/// Rigid-body properties `(mass kg, cg m, pitch inertia about cg kg·m²)` and the two
/// mass-normalised rigid modes of a structure.
pub fn rigid_modes(s: &Structure) -> (f64, f64, f64, DVector<f64>, DVector<f64>) {
    let n = s.dof_x.len();
    let t = DVector::from_fn(n, |i, _| if s.dof_is_rotation[i] { 0.0 } else { 1.0 });
    let rx = DVector::from_fn(n, |i, _| {
        if s.dof_is_rotation[i] {
            1.0
        } else {
            s.dof_x[i]
        }
    });
    let mt = &s.m * &t;
    let mass = t.dot(&mt);
    let cg = rx.dot(&mt) / mass;
    let r = &rx - &t * cg;
    let inertia = r.dot(&(&s.m * &r));
    (mass, cg, inertia, t / mass.sqrt(), r / inertia.sqrt())
}

/// Computes the free–free modes of the carbody with its bars and lumped masses.
/// `support_points` become mesh nodes.
pub fn free_free_modes(
    beam_params: &BeamParams,
    bars: Option<&BarParams>,
    support_points: &[f64],
) -> Result<CarbodyModes, crate::Error> {
    let s = beam::assemble(beam_params, bars, support_points);
    let n = s.dof_x.len();
    // Rigid bars on rigid anchors: θ(x2) = θ(x1), eliminated by q = T q_r.
    let t = match s.rigid_bars {
        None => None,
        Some((t1, t2)) => {
            let mut t = DMatrix::zeros(n, n - 1);
            let mut c = 0;
            for i in 0..n {
                if i == t2 {
                    continue;
                }
                t[(i, c)] = 1.0;
                if i == t1 {
                    t[(t2, c)] = 1.0;
                }
                c += 1;
            }
            Some(t)
        }
    };
    let reduced = t
        .as_ref()
        .map(|t| (t.transpose() * &s.k * t, t.transpose() * &s.m * t));
    let (kr, mr) = reduced.as_ref().map_or((&s.k, &s.m), |(k, m)| (k, m));
    let (values, vectors) =
        generalized_symmetric(kr, mr).ok_or_else(|| crate::Error::Numerical {
            what: "carbody eigenproblem (mass matrix not positive definite)".into(),
        })?;
    // Without the constraint the transformation is the identity and is not formed.
    let vectors = match &t {
        Some(t) => t * vectors,
        None => vectors,
    };
    if values.len() < 3 {
        return Err(crate::Error::Numerical {
            what: "carbody has fewer than three DOFs".into(),
        });
    }
    // A connected free–free beam has exactly two rigid modes (eigenvalues 0 up to round-off);
    // they are replaced by the exact rigid modes below.
    if values[2] <= 0.0 {
        return Err(crate::Error::Numerical {
            what: format!(
                "carbody free–free eigenproblem: third eigenvalue {:.3e} is not positive",
                values[2]
            ),
        });
    }
    let (mass, cg, inertia, r1, r2) = rigid_modes(&s);
    let two_pi = 2.0 * std::f64::consts::PI;
    let mut columns = vec![r1, r2];
    let mut freqs = vec![0.0, 0.0];
    let mut first_dropped_hz = None;
    for (i, &lam) in values.iter().enumerate().skip(2) {
        let f = lam.max(0.0).sqrt() / two_pi;
        if f > beam_params.mode_cutoff_hz {
            first_dropped_hz = Some(f);
            break;
        }
        columns.push(vectors.column(i).into_owned());
        freqs.push(f);
    }
    let length = beam_params.length_m;
    let mut kinds = vec![CarbodyModeKind::Bounce, CarbodyModeKind::Pitch];
    let (mut n_bend, mut n_bar) = (0, 0);
    for col in columns.iter_mut().skip(2) {
        // Deterministic sign: the front end moves up.
        let w = |x: f64| -> f64 {
            s.displacement_coefficients(x)
                .iter()
                .map(|&(d, n)| n * col[d])
                .sum()
        };
        let samples: Vec<f64> = (0..=200).map(|i| w(length * i as f64 / 200.0)).collect();
        let (flip, symmetric) = classify_shape(&samples);
        if flip {
            *col *= -1.0;
        }
        let bar_share = s
            .m_bar
            .as_ref()
            .map(|mb| col.dot(&(mb * &*col)))
            .unwrap_or(0.0);
        if bar_share > 0.5 {
            n_bar += 1;
            kinds.push(CarbodyModeKind::Bar { number: n_bar });
        } else {
            n_bend += 1;
            kinds.push(CarbodyModeKind::Bending {
                number: n_bend,
                symmetric,
            });
        }
    }
    let shapes = DMatrix::from_columns(&columns);
    let damping_ratios = modal_damping(&kinds, &beam_params.damping);
    let hysteretic = shapes.transpose() * &s.kh * &shapes;
    Ok(CarbodyModes {
        structure: s,
        shapes,
        frequencies_hz: freqs,
        kinds,
        damping_ratios,
        hysteretic,
        mass_kg: mass,
        cg_m: cg,
        pitch_inertia_kg_m2: inertia,
        first_dropped_hz,
    })
}

/// Orientation and symmetry of a bending mode from `w` sampled uniformly over `[0, L]`:
/// `(flip, symmetric)` — flip so that the front end moves up (a deterministic sign), and whether
/// the shape is symmetric about `L/2` (positive correlation with its mirror image).
pub fn classify_shape(samples: &[f64]) -> (bool, bool) {
    let lead = samples
        .iter()
        .copied()
        .find(|v| v.abs() > 1e-9)
        .unwrap_or(1.0);
    let n = samples.len();
    let mirror: f64 = (0..n).map(|i| samples[i] * samples[n - 1 - i]).sum();
    (lead < 0.0, mirror > 0.0)
}

/// Damping ratio of each mode: its class list (symmetric, antisymmetric, bar) by index in the
/// class, else the list by elastic-mode index, else the default; rigid modes 0.
pub fn modal_damping(kinds: &[CarbodyModeKind], d: &ModalDamping) -> Vec<f64> {
    let (mut sym, mut anti, mut bar, mut elastic) = (0, 0, 0, 0);
    kinds
        .iter()
        .map(|k| {
            let class = match *k {
                CarbodyModeKind::Bounce | CarbodyModeKind::Pitch => return 0.0,
                CarbodyModeKind::Bending {
                    symmetric: true, ..
                } => {
                    sym += 1;
                    d.symmetric.get(sym - 1)
                }
                CarbodyModeKind::Bending {
                    symmetric: false, ..
                } => {
                    anti += 1;
                    d.antisymmetric.get(anti - 1)
                }
                CarbodyModeKind::Bar { .. } => {
                    bar += 1;
                    d.bar.get(bar - 1)
                }
                CarbodyModeKind::Local { .. } => None,
            };
            elastic += 1;
            class
                .or(d.all.get(elastic - 1))
                .copied()
                .unwrap_or(d.default)
        })
        .collect()
}
