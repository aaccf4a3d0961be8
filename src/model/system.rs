//! The assembled linear time-invariant vehicle system: the contract between the model (which
//! builds it) and the analyses (modes, frequency responses, spectral response, time integration).
//!
//! In the retained coordinates `q` (carbody modal coordinates, then bogie and wheelset
//! coordinates), with the vertical track profile `η_j(t)` under each wheelset `j`:
//!
//! ```text
//! M q̈ + C q̇ + K q = E_d η(t) + E_v η̇(t) + f(t)
//! ```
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
}

/// A recorded signal, linear in the coordinates and the track input:
/// `y = q·c_q + q̇·c_qd + q̈·c_qdd + η·c_eta + η̇·c_etad` (dot products).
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
            ChannelGroup::ComfortContinuous => "/comfort/continuous",
        }
    }
}
