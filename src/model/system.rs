//! The assembled linear time-invariant vehicle system: the contract between the model (which
//! builds it) and the analyses (modes, frequency responses, spectral response, time integration).
//!
//! In the retained coordinates `q` (carbody modal coordinates, then bogie and wheelset
//! coordinates), with the vertical track profile `η_j(t)` under each wheelset `j`:
//!
//! ```text
//! M q̈ + C q̇ + K q + K_qz z = E_d η(t) + E_v η̇(t) + f(t)
//! C_z ż + K_zz z + K_qzᵀ q  = E_zd η(t)
//! ```
//! where `z` are the first-order internal states of force elements (massless nodes: a damper's
//! stroke behind its rubber bushes, an air spring's reservoir branch), see [`InternalStates`].
//!
//! In the frequency domain the stiffness is complex, `K + i·K_h`, where `K_h` collects the
//! hysteretic (loss-factor) terms; in the time domain `K_h` is replaced by the equivalent viscous
//! damping `C_h` (each undamped system mode keeps the damping ratio `η_i/2` at its own frequency),
//! already included in [`LinearSystem::damping_time`].
//!
//! Sign convention: `z` (and every displacement) is vertical, up positive; `x` runs from the front
//! end of the carbody (0) to its rear end (`L`); pitch rotations are `θ = ∂w/∂x`.

use nalgebra::{DMatrix, DVector};

/// The assembled `M, C, K` system and its input matrices. Immutable once built.
#[derive(Debug, Clone)]
pub struct LinearSystem {
    /// Mass matrix `M` (n × n), symmetric positive definite. Units follow the coordinates
    /// (kg for translations of lumped bodies, kg·m² for rotations, 1 for mass-normalised modes).
    pub mass: DMatrix<f64>,
    /// Viscous damping `C` (n × n): dampers and carbody modal damping, N·s/m in physical
    /// coordinates.
    pub damping: DMatrix<f64>,
    /// Hysteretic stiffness `K_h` (n × n): imaginary part of the complex stiffness (loss factors),
    /// used exactly in the frequency domain.
    pub hysteretic: DMatrix<f64>,
    /// Viscous damping for the time domain: `C + C_h`, with `C_h` the modal equivalent of `K_h`.
    pub damping_time: DMatrix<f64>,
    /// Stiffness `K` (n × n), symmetric positive semi-definite.
    pub stiffness: DMatrix<f64>,
    /// Track displacement input `E_d` (n × n_w): generalised force per metre of `η_j`.
    pub track_displacement: DMatrix<f64>,
    /// Track velocity input `E_v` (n × n_w): generalised force per m/s of `η̇_j`.
    pub track_velocity: DMatrix<f64>,
    /// Distance of each wheelset behind the leading one, m (`d_1 = 0`); wheelset `j` sees
    /// `η(t − d_j/v)`. Empty for ground-supported structures.
    pub wheelset_offsets_m: Vec<f64>,
    /// What each coordinate is (same order as the rows of `M`).
    pub coordinates: Vec<Coordinate>,
    /// First-order internal states of the force elements (none for Kelvin suspensions).
    pub internal: InternalStates,
}

/// First-order internal states `z` (n_z of them) of force elements:
/// `C_z ż + K_zz z + K_qzᵀ q = E_zd η`, and the coupling `K_qz z` on the second-order side.
/// The combined stiffness `[[K, K_qz], [K_qzᵀ, K_zz]]` is symmetric (it comes from an energy);
/// `C_z` is positive definite (every internal state has a damper). Units: m for the states
/// (strokes), N·s/m, N/m.
#[derive(Debug, Clone)]
pub struct InternalStates {
    /// `C_z` (n_z × n_z), N·s/m.
    pub damping: DMatrix<f64>,
    /// `K_zz` (n_z × n_z), N/m.
    pub stiffness: DMatrix<f64>,
    /// `K_qz` (n × n_z), the coupling to the coordinates.
    pub coupling: DMatrix<f64>,
    /// `E_zd` (n_z × n_w): force per metre of `η_j` on the internal states.
    pub track_displacement: DMatrix<f64>,
    /// What each internal state is, e.g. `secondary-front damper stroke`.
    pub names: Vec<String>,
}

impl InternalStates {
    /// No internal states, for a system of `n` coordinates and `nw` track inputs.
    pub fn none(n: usize, nw: usize) -> Self {
        InternalStates {
            damping: DMatrix::zeros(0, 0),
            stiffness: DMatrix::zeros(0, 0),
            coupling: DMatrix::zeros(n, 0),
            track_displacement: DMatrix::zeros(0, nw),
            names: Vec::new(),
        }
    }

    /// Number of internal states `n_z`.
    pub fn len(&self) -> usize {
        self.damping.nrows()
    }

    /// True when there are none.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

impl LinearSystem {
    /// Number of retained coordinates `n`.
    pub fn dof(&self) -> usize {
        self.mass.nrows()
    }

    /// Number of wheelsets (track inputs) `n_w`.
    pub fn wheelsets(&self) -> usize {
        self.wheelset_offsets_m.len()
    }

    /// Number of first-order internal states `n_z`.
    pub fn internal_states(&self) -> usize {
        self.internal.len()
    }

    /// Size of the first-order state `[q; q̇; z]`, `2n + n_z`.
    pub fn state_size(&self) -> usize {
        2 * self.dof() + self.internal_states()
    }

    /// Static equilibrium `(q, z)` on constant track elevations `eta`: `K q + K_qz z = E_d η`,
    /// `K_zz z + K_qzᵀ q = E_zd η` (the internal states relax, so a damper in series carries no
    /// static load). `None` when the static stiffness is singular (a free structure).
    pub fn static_equilibrium(&self, eta: &[f64]) -> Option<(DVector<f64>, DVector<f64>)> {
        let n = self.dof();
        let nz = self.internal_states();
        let eta = DVector::from_column_slice(eta);
        let mut k = DMatrix::zeros(n + nz, n + nz);
        k.view_mut((0, 0), (n, n)).copy_from(&self.stiffness);
        k.view_mut((0, n), (n, nz))
            .copy_from(&self.internal.coupling);
        k.view_mut((n, 0), (nz, n))
            .copy_from(&self.internal.coupling.transpose());
        k.view_mut((n, n), (nz, nz))
            .copy_from(&self.internal.stiffness);
        let mut rhs = DVector::zeros(n + nz);
        rhs.rows_mut(0, n)
            .copy_from(&(&self.track_displacement * &eta));
        rhs.rows_mut(n, nz)
            .copy_from(&(&self.internal.track_displacement * &eta));
        let x = if nz == 0 {
            k.cholesky()?.solve(&rhs)
        } else {
            k.lu().solve(&rhs)?
        };
        if !x.iter().all(|v| v.is_finite()) {
            return None;
        }
        Some((x.rows(0, n).into_owned(), x.rows(n, nz).into_owned()))
    }
}

/// What a retained coordinate describes.
#[derive(Debug, Clone, PartialEq)]
pub enum Coordinate {
    /// A carbody (free–free structure) mode, with its index in order of frequency (0-based,
    /// rigid modes first) and its free–free frequency, Hz.
    CarbodyMode {
        /// Index among the retained carbody modes.
        index: usize,
        /// Free–free natural frequency of the carbody mode, Hz.
        frequency_hz: f64,
    },
    /// Rigid-carbody bounce, m (rigid-carbody variant).
    CarbodyBounce,
    /// Rigid-carbody pitch, rad (rigid-carbody variant).
    CarbodyPitch,
    /// Bogie frame bounce, m (`bogie` 0 = front).
    BogieBounce {
        /// 0 front, 1 rear.
        bogie: usize,
    },
    /// Bogie frame pitch, rad.
    BogiePitch {
        /// 0 front, 1 rear.
        bogie: usize,
    },
    /// Wheelset bounce, m (elastic wheel–rail contact only; `wheelset` 0 = leading).
    WheelsetBounce {
        /// 0 = leading wheelset.
        wheelset: usize,
    },
    /// Suspended equipment bounce at its centre of mass, m.
    EquipmentBounce {
        /// Equipment name.
        name: String,
    },
    /// Suspended equipment pitch, rad.
    EquipmentPitch {
        /// Equipment name.
        name: String,
    },
    /// An element's internal node with inertia (e.g. between an inerter and a damper in
    /// series), m: the node's displacement relative to the element's `from` point.
    ElementNode {
        /// Element name.
        name: String,
    },
}

impl Coordinate {
    /// The class of motion this coordinate carries (what a system mode dominated by it is);
    /// `carbody_kind` is the free–free kind of a carbody mode coordinate.
    pub fn class(
        &self,
        carbody_kind: Option<crate::model::structure::CarbodyModeKind>,
    ) -> ModeClass {
        match self {
            Coordinate::CarbodyMode { .. } => {
                carbody_kind.map_or(ModeClass::CarbodyBounce, ModeClass::from)
            }
            Coordinate::CarbodyBounce => ModeClass::CarbodyBounce,
            Coordinate::CarbodyPitch => ModeClass::CarbodyPitch,
            Coordinate::BogieBounce { .. } => ModeClass::BogieBounce,
            Coordinate::BogiePitch { .. } => ModeClass::BogiePitch,
            Coordinate::WheelsetBounce { .. } => ModeClass::Wheelset,
            Coordinate::EquipmentBounce { name } => {
                ModeClass::EquipmentBounce { name: name.clone() }
            }
            Coordinate::EquipmentPitch { name } => ModeClass::EquipmentPitch { name: name.clone() },
            Coordinate::ElementNode { name } => ModeClass::ElementNode { name: name.clone() },
        }
    }
}

impl From<crate::model::structure::CarbodyModeKind> for ModeClass {
    fn from(kind: crate::model::structure::CarbodyModeKind) -> Self {
        use crate::model::structure::CarbodyModeKind as K;
        match kind {
            K::Bounce => ModeClass::CarbodyBounce,
            K::Pitch => ModeClass::CarbodyPitch,
            K::Bending { number, symmetric } => ModeClass::CarbodyBending { number, symmetric },
            K::Bar { .. } => ModeClass::Bar,
            K::Local { number } => ModeClass::CarbodyLocal { number },
        }
    }
}

/// The typed class of a coordinate and of the system modes it dominates.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum ModeClass {
    /// Carbody bounce (rigid translation).
    CarbodyBounce,
    /// Carbody pitch (rigid rotation).
    CarbodyPitch,
    /// Carbody bending mode `number` (1-based among bending modes).
    CarbodyBending {
        /// 1-based index among the bending modes.
        number: usize,
        /// Symmetric about mid-length.
        symmetric: bool,
    },
    /// A plate or local mode of an imported FE carbody (not beam-like).
    CarbodyLocal {
        /// 1-based index among the local modes.
        number: usize,
    },
    /// A local mode of the anti-bending bars.
    Bar,
    /// Bogie frame bounce.
    BogieBounce,
    /// Bogie frame pitch.
    BogiePitch,
    /// Wheelset bounce on the contact spring.
    Wheelset,
    /// Suspended equipment bounce.
    EquipmentBounce {
        /// Equipment name.
        name: String,
    },
    /// Suspended equipment pitch.
    EquipmentPitch {
        /// Equipment name.
        name: String,
    },
    /// An element's internal node (e.g. of an inerter and damper in series).
    ElementNode {
        /// Element name.
        name: String,
    },
}

impl ModeClass {
    /// A class of the carbody's own motion: its rigid bounce and pitch, its bending and local
    /// modes (the families `[system_damping]` and `railride identify` match modes in).
    pub fn is_carbody(&self) -> bool {
        matches!(
            self,
            ModeClass::CarbodyBounce
                | ModeClass::CarbodyPitch
                | ModeClass::CarbodyBending { .. }
                | ModeClass::CarbodyLocal { .. }
        )
    }

    /// The label at the interface (`modes` JSON): `carbody bounce`, `carbody bending 1
    /// (symmetric)`, `bar`, `bogie pitch`, `wheelset`, `equipment NAME bounce`, ….
    pub fn label(&self) -> String {
        match self {
            ModeClass::CarbodyBounce => "carbody bounce".into(),
            ModeClass::CarbodyPitch => "carbody pitch".into(),
            ModeClass::CarbodyBending { number, symmetric } => format!(
                "carbody bending {number} ({})",
                if *symmetric {
                    "symmetric"
                } else {
                    "antisymmetric"
                }
            ),
            ModeClass::CarbodyLocal { number } => format!("carbody plate/local mode {number}"),
            ModeClass::Bar => "bar".into(),
            ModeClass::BogieBounce => "bogie bounce".into(),
            ModeClass::BogiePitch => "bogie pitch".into(),
            ModeClass::Wheelset => "wheelset".into(),
            ModeClass::EquipmentBounce { name } => format!("equipment {name} bounce"),
            ModeClass::EquipmentPitch { name } => format!("equipment {name} pitch"),
            ModeClass::ElementNode { name } => format!("element {name} node"),
        }
    }

    /// True for symmetric carbody bending.
    pub fn is_symmetric_bending(&self) -> bool {
        matches!(
            self,
            ModeClass::CarbodyBending {
                symmetric: true,
                ..
            }
        )
    }
}

/// A recorded signal, linear in the coordinates, the internal states and the track input:
/// `y = q·c_q + q̇·c_qd + q̈·c_qdd + z·c_z + η·c_eta + η̇·c_etad` (dot products).
#[derive(Debug, Clone)]
pub struct OutputDef {
    /// Column name in the trace CSV, e.g. `centre_az_m_s2`, `bogie-front_bounce_m`.
    pub name: String,
    /// Group the channel belongs to (MCAP topic).
    pub group: ChannelGroup,
    /// Short field name inside its group, e.g. `centre` or `bounce_m`.
    pub field: String,
    /// Unit, e.g. `m/s^2`, `m`, `rad`, `N`.
    pub unit: &'static str,
    /// Coefficients on `q` (length n).
    pub q: DVector<f64>,
    /// Coefficients on `q̇` (length n).
    pub qd: DVector<f64>,
    /// Coefficients on `q̈` (length n).
    pub qdd: DVector<f64>,
    /// Coefficients on `η` (length n_w).
    pub eta: DVector<f64>,
    /// Coefficients on `η̇` (length n_w).
    pub etad: DVector<f64>,
    /// Coefficients on the internal states `z` (length n_z).
    pub z: DVector<f64>,
    /// What the signal is (typed: which position, body or element).
    pub quantity: Quantity,
}

impl OutputDef {
    /// A zero output for `n` coordinates, `nz` internal states and `nw` track inputs.
    pub fn zeros(
        name: String,
        group: ChannelGroup,
        field: String,
        unit: &'static str,
        quantity: Quantity,
        (n, nz, nw): (usize, usize, usize),
    ) -> Self {
        OutputDef {
            name,
            group,
            field,
            unit,
            q: DVector::zeros(n),
            qd: DVector::zeros(n),
            qdd: DVector::zeros(n),
            eta: DVector::zeros(nw),
            etad: DVector::zeros(nw),
            z: DVector::zeros(nz),
            quantity,
        }
    }
}

/// What a recorded signal is: the typed trace layout (no module assumes channels by position).
#[derive(Debug, Clone, PartialEq)]
pub enum Quantity {
    /// Vertical carbody acceleration at comfort position `position` (index into the vehicle's
    /// positions), m/s².
    CarbodyAcceleration {
        /// Index of the comfort position.
        position: usize,
    },
    /// Vertical carbody displacement at comfort position `position`, m.
    CarbodyDisplacement {
        /// Index of the comfort position.
        position: usize,
    },
    /// A body coordinate (bogie, wheelset or equipment motion), m or rad.
    Body,
    /// A force element's deflection, m.
    Deflection,
    /// A force element's (or suspension's) force, N.
    Force,
    /// The axial force of each anti-bending bar, N (tension > 0).
    BarForce,
    /// The axial stress of each anti-bending bar, Pa.
    BarStress,
    /// Anything else (user-built outputs).
    Other,
}

/// Groups of recorded channels; each is one MCAP topic.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ChannelGroup {
    /// Track elevation (m) and slope under each wheelset.
    TrackInput,
    /// Vertical carbody acceleration at each comfort position, m/s².
    CarbodyAcceleration,
    /// Vertical carbody displacement at each comfort position, m.
    CarbodyDisplacement,
    /// Front bogie bounce (m) and pitch (rad).
    BogieFront,
    /// Rear bogie bounce (m) and pitch (rad).
    BogieRear,
    /// Wheelset bounce (elastic contact only).
    Wheelset,
    /// Secondary suspension deflections (m) and forces (N).
    SuspensionSecondary,
    /// Primary suspension deflections (m) and forces (N).
    SuspensionPrimary,
    /// Non-linear elements (bump stops, damper curves): force (N), deflection (m) and flag
    /// (1: a stop closed, a curve past its knee) per element.
    SuspensionNonlinear,
    /// Suspended equipment: bounce (m), pitch (rad), mount deflections (m) and forces (N).
    Equipment,
    /// Anti-bending bars: axial force (N) and stress (Pa) of each bar, carbody rotations at the
    /// anchors (rad).
    Bars,
    /// `[[element]]`s: deflection (m) and force (N) per element.
    Element,
    /// EN 12299 continuous comfort `C_c(t)` per comfort position, m/s²; undefined (NaN in the
    /// trace, left out of the MCAP message, an empty CSV cell) until the first 5-s window is
    /// complete.
    ComfortContinuous,
}

impl ChannelGroup {
    /// The MCAP topic of the group (without a run prefix).
    pub fn topic(self) -> &'static str {
        match self {
            ChannelGroup::TrackInput => "/track/input",
            ChannelGroup::CarbodyAcceleration => "/carbody/acceleration",
            ChannelGroup::CarbodyDisplacement => "/carbody/displacement",
            ChannelGroup::BogieFront => "/bogie/front",
            ChannelGroup::BogieRear => "/bogie/rear",
            ChannelGroup::Wheelset => "/wheelset",
            ChannelGroup::SuspensionSecondary => "/suspension/secondary",
            ChannelGroup::SuspensionPrimary => "/suspension/primary",
            ChannelGroup::SuspensionNonlinear => "/suspension/nonlinear",
            ChannelGroup::Equipment => "/equipment",
            ChannelGroup::Bars => "/bars/force",
            ChannelGroup::Element => "/element",
            ChannelGroup::ComfortContinuous => "/comfort/continuous",
        }
    }
}
