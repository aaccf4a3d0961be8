//! Assembly of the carbody (modal or rigid) with bogies, wheelsets, suspensions or ground
//! springs into a [`LinearSystem`], and the recorded outputs.
//!
//! Coordinates, in order: carbody (modal coordinates, or rigid bounce at the centre of mass and
//! pitch), then per bogie (front, rear) bounce at the pivot and pitch, then the wheelsets' bounce
//! when the contact is elastic. A spring between two points with relative displacement
//! `δ = a·q + a₀·η` (upper minus lower, m) adds `k·a·aᵀ` to `K` and `−k·a·a₀ᵀ` to `E_d`; a damper
//! likewise to `C` and `E_v`; a loss factor `η_l` adds `η_l·k·a·aᵀ` to `K_h`.
//!
//! Time-domain equivalent of the hysteretic terms: with the undamped system modes
//! `K φ_i = ω_i² M φ_i` (`φᵀ M φ = 1`) and `η_i = φ_iᵀ K_h φ_i / ω_i²`,
//! `C_h = M Φ diag(η_i ω_i) Φᵀ M`, so that mode `i` has the viscous ratio `η_i/2` at its own
//! frequency (exact for one mode; the off-diagonal modal terms of `K_h` are dropped).

use nalgebra::{DMatrix, DVector};

use super::fe::ImportedModes;
use super::params::{BogieParams, Supports};
use super::structure::{CarbodyModeKind, CarbodyModes};
use super::system::{ChannelGroup, Coordinate, LinearSystem, OutputDef};
use super::{ModelError, Position};
use crate::linear::eigen::generalized_symmetric;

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

/// The assembled system with its labels and outputs.
#[derive(Debug, Clone)]
pub struct Assembled {
    /// The system.
    pub system: LinearSystem,
    /// A label per coordinate (what its energy means: `carbody bounce`, `bogie pitch`, ...).
    pub labels: Vec<String>,
    /// The recorded outputs.
    pub outputs: Vec<OutputDef>,
    /// Highest undamped natural frequency, Hz.
    pub max_frequency_hz: f64,
}

struct Builder {
    m: DMatrix<f64>,
    k: DMatrix<f64>,
    c: DMatrix<f64>,
    kh: DMatrix<f64>,
    ed: DMatrix<f64>,
    ev: DMatrix<f64>,
}

impl Builder {
    fn spring(&mut self, a: &DVector<f64>, a0: &DVector<f64>, k: f64, c: f64, loss: f64) {
        let aat = a * a.transpose();
        self.k += &aat * k;
        self.c += &aat * c;
        self.kh += &aat * (loss * k);
        if !a0.is_empty() {
            let aa0 = a * a0.transpose();
            self.ed -= &aa0 * k;
            self.ev -= &aa0 * c;
        }
    }
}

/// Wheelset positions along the carbody, m, leading first.
pub fn wheelset_positions(length: f64, b: &BogieParams) -> Vec<f64> {
    let mut xs = Vec::new();
    for pivot in [length / 2.0 - b.half_pivot_m, length / 2.0 + b.half_pivot_m] {
        xs.push(pivot - b.half_wheelbase_m);
        xs.push(pivot + b.half_wheelbase_m);
    }
    xs
}

/// Assembles the system.
pub fn assemble(
    carbody: &CarbodyRep,
    supports: &Supports,
    positions: &[Position],
) -> Result<Assembled, ModelError> {
    let nc = carbody.dof();
    let length = carbody.length_m();
    let (n, nw, bogies) = match supports {
        Supports::Bogies(b) => (
            nc + 4 + if b.elastic_wheelset.is_some() { 4 } else { 0 },
            4,
            Some(*b),
        ),
        Supports::Ground(_) => (nc, 0, None),
    };
    let mut bld = Builder {
        m: DMatrix::zeros(n, n),
        k: DMatrix::zeros(n, n),
        c: DMatrix::zeros(n, n),
        kh: DMatrix::zeros(n, n),
        ed: DMatrix::zeros(n, nw),
        ev: DMatrix::zeros(n, nw),
    };
    let mut coordinates = Vec::with_capacity(n);
    let mut labels = Vec::with_capacity(n);
    match carbody {
        CarbodyRep::Modal(_) | CarbodyRep::Imported(_) => {
            let (freqs, zetas, kinds, hysteretic) = carbody
                .modal()
                .ok_or_else(|| ModelError::Numerical("modal carbody without modes".into()))?;
            for i in 0..nc {
                bld.m[(i, i)] = 1.0;
                let w = 2.0 * std::f64::consts::PI * freqs[i];
                bld.k[(i, i)] = w * w;
                bld.c[(i, i)] = 2.0 * zetas[i] * w;
                coordinates.push(Coordinate::CarbodyMode {
                    index: i,
                    frequency_hz: freqs[i],
                });
                labels.push(kinds[i].label());
            }
            bld.kh.view_mut((0, 0), (nc, nc)).copy_from(hysteretic);
        }
        CarbodyRep::Rigid {
            mass_kg,
            pitch_inertia_kg_m2,
            ..
        } => {
            bld.m[(0, 0)] = *mass_kg;
            bld.m[(1, 1)] = *pitch_inertia_kg_m2;
            coordinates.extend([Coordinate::CarbodyBounce, Coordinate::CarbodyPitch]);
            labels.extend(["carbody bounce".to_string(), "carbody pitch".to_string()]);
        }
    }
    let embed = |row: DVector<f64>| -> DVector<f64> {
        let mut v = DVector::zeros(n);
        v.rows_mut(0, nc).copy_from(&row);
        v
    };
    let unit = |i: usize| -> DVector<f64> {
        let mut v = DVector::zeros(n);
        v[i] = 1.0;
        v
    };
    let no_track = DVector::zeros(nw);
    let mut outputs = Vec::new();
    for p in positions {
        let r = embed(carbody.row(p.x_m));
        outputs.push(output(
            format!("{}_az_m_s2", p.name),
            ChannelGroup::CarbodyAcceleration,
            p.name.clone(),
            "m/s^2",
            n,
            nw,
            |o| o.qdd = r.clone(),
        ));
    }
    for p in positions {
        let r = embed(carbody.row(p.x_m));
        outputs.push(output(
            format!("{}_w_m", p.name),
            ChannelGroup::CarbodyDisplacement,
            p.name.clone(),
            "m",
            n,
            nw,
            |o| o.q = r.clone(),
        ));
    }
    let mut wheelset_offsets_m = Vec::new();
    match supports {
        Supports::Ground(springs) => {
            for g in springs {
                let a = embed(carbody.row(g.x_m));
                bld.spring(
                    &a,
                    &no_track,
                    g.stiffness_n_m,
                    g.damping_n_s_m,
                    g.loss_factor,
                );
            }
        }
        Supports::Bogies(b) => {
            let b = bogies.unwrap_or(*b);
            let xs = wheelset_positions(length, &b);
            wheelset_offsets_m = xs.iter().map(|x| x - xs[0]).collect();
            let mut primary = Vec::new();
            for (bi, side) in ["front", "rear"].into_iter().enumerate() {
                let (zb, pb) = (nc + 2 * bi, nc + 2 * bi + 1);
                bld.m[(zb, zb)] = b.frame_mass_kg;
                bld.m[(pb, pb)] = b.frame_pitch_inertia_kg_m2;
                coordinates.push(Coordinate::BogieBounce { bogie: bi });
                coordinates.push(Coordinate::BogiePitch { bogie: bi });
                labels.push("bogie bounce".into());
                labels.push("bogie pitch".into());
                let pivot = length / 2.0
                    + if bi == 0 {
                        -b.half_pivot_m
                    } else {
                        b.half_pivot_m
                    };
                let a = embed(carbody.row(pivot)) - unit(zb);
                bld.spring(&a, &no_track, b.k_secondary, b.c_secondary, 0.0);
                let group = if bi == 0 {
                    ChannelGroup::BogieFront
                } else {
                    ChannelGroup::BogieRear
                };
                let (u_zb, u_pb) = (unit(zb), unit(pb));
                outputs.push(output(
                    format!("bogie-{side}_bounce_m"),
                    group,
                    "bounce_m".into(),
                    "m",
                    n,
                    nw,
                    |o| o.q = u_zb.clone(),
                ));
                outputs.push(output(
                    format!("bogie-{side}_pitch_rad"),
                    group,
                    "pitch_rad".into(),
                    "rad",
                    n,
                    nw,
                    |o| o.q = u_pb.clone(),
                ));
                let sec_def = a.clone();
                outputs.push(output(
                    format!("secondary-{side}_deflection_m"),
                    ChannelGroup::SuspensionSecondary,
                    format!("{side}_deflection_m"),
                    "m",
                    n,
                    nw,
                    |o| o.q = sec_def.clone(),
                ));
                let (ks, cs) = (b.k_secondary, b.c_secondary);
                outputs.push(output(
                    format!("secondary-{side}_force_n"),
                    ChannelGroup::SuspensionSecondary,
                    format!("{side}_force_n"),
                    "N",
                    n,
                    nw,
                    |o| {
                        o.q = &sec_def * ks;
                        o.qd = &sec_def * cs;
                    },
                ));
                for s in [-b.half_wheelbase_m, b.half_wheelbase_m] {
                    let j = primary.len();
                    let upper = unit(zb) + unit(pb) * s;
                    primary.push((j, upper));
                }
            }
            for (j, upper) in primary {
                let mut a0 = DVector::zeros(nw);
                let a = match b.elastic_wheelset {
                    Some((mw, kc)) => {
                        let zw = nc + 4 + j;
                        bld.m[(zw, zw)] = mw;
                        coordinates.push(Coordinate::WheelsetBounce { wheelset: j });
                        labels.push("wheelset".into());
                        let mut e = DVector::zeros(nw);
                        e[j] = -1.0;
                        bld.spring(&unit(zw), &e, kc, 0.0, 0.0);
                        let u = unit(zw);
                        outputs.push(output(
                            format!("wheelset-{}_bounce_m", j + 1),
                            ChannelGroup::Wheelset,
                            format!("{}_bounce_m", j + 1),
                            "m",
                            n,
                            nw,
                            |o| o.q = u.clone(),
                        ));
                        &upper - unit(zw)
                    }
                    None => {
                        a0[j] = -1.0;
                        upper.clone()
                    }
                };
                bld.spring(&a, &a0, b.k_primary, b.c_primary, 0.0);
                let (kp, cp) = (b.k_primary, b.c_primary);
                outputs.push(output(
                    format!("primary-{}_deflection_m", j + 1),
                    ChannelGroup::SuspensionPrimary,
                    format!("{}_deflection_m", j + 1),
                    "m",
                    n,
                    nw,
                    |o| {
                        o.q = a.clone();
                        o.eta = a0.clone();
                    },
                ));
                outputs.push(output(
                    format!("primary-{}_force_n", j + 1),
                    ChannelGroup::SuspensionPrimary,
                    format!("{}_force_n", j + 1),
                    "N",
                    n,
                    nw,
                    |o| {
                        o.q = &a * kp;
                        o.qd = &a * cp;
                        o.eta = &a0 * kp;
                        o.etad = &a0 * cp;
                    },
                ));
            }
        }
    }
    // Order the outputs: accelerations, displacements, bogies, wheelsets, secondary, primary.
    outputs.sort_by_key(|o| match o.group {
        ChannelGroup::CarbodyAcceleration => 0,
        ChannelGroup::CarbodyDisplacement => 1,
        ChannelGroup::BogieFront => 2,
        ChannelGroup::BogieRear => 3,
        ChannelGroup::Wheelset => 4,
        ChannelGroup::SuspensionSecondary => 5,
        ChannelGroup::SuspensionPrimary => 6,
        ChannelGroup::TrackInput => 7,
        ChannelGroup::ComfortContinuous => 8,
    });
    let (values, vectors) = generalized_symmetric(&bld.k, &bld.m).ok_or_else(|| {
        ModelError::Numerical("system eigenproblem (mass matrix not positive definite)".into())
    })?;
    let max_frequency_hz =
        values.last().copied().unwrap_or(0.0).max(0.0).sqrt() / (2.0 * std::f64::consts::PI);
    let mut ch = DMatrix::zeros(n, n);
    if bld.kh.iter().any(|&v| v != 0.0) {
        let mphi = &bld.m * &vectors;
        for (i, &lam) in values.iter().enumerate() {
            if lam <= 0.0 {
                continue;
            }
            let phi = vectors.column(i);
            let eta_i = phi.dot(&(&bld.kh * phi)) / lam;
            let col = mphi.column(i);
            ch += (col * col.transpose()) * (eta_i * lam.sqrt());
        }
    }
    let damping_time = &bld.c + ch;
    let system = LinearSystem {
        mass: bld.m,
        damping: bld.c,
        hysteretic: bld.kh,
        damping_time,
        stiffness: bld.k,
        track_displacement: bld.ed,
        track_velocity: bld.ev,
        wheelset_offsets_m,
        coordinates,
    };
    Ok(Assembled {
        system,
        labels,
        outputs,
        max_frequency_hz,
    })
}

/// A zero output definition filled by `fill`.
#[allow(clippy::too_many_arguments)]
fn output(
    name: String,
    group: ChannelGroup,
    field: String,
    unit: &'static str,
    n: usize,
    nw: usize,
    fill: impl FnOnce(&mut OutputDef),
) -> OutputDef {
    let mut o = OutputDef {
        name,
        group,
        field,
        unit,
        q: DVector::zeros(n),
        qd: DVector::zeros(n),
        qdd: DVector::zeros(n),
        eta: DVector::zeros(nw),
        etad: DVector::zeros(nw),
    };
    fill(&mut o);
    o
}
