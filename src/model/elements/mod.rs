//! Force elements: each joins a point of one body to a point of another body (or to the track
//! input) and is one module with its parameters, the first-order internal states it adds, its
//! stamp into the system matrices, its exact complex dynamic stiffness and its outputs.
//!
//! Every element here acts along one relative displacement, its *deflection*
//! `δ = a·q + a₀·η` (upper point minus lower point, m; `a` on the coordinates, `a₀` on the track
//! elevations under the wheelsets), and transmits one force `F` (N, positive in compression: it
//! pushes the upper point up). The generalised force on the coordinates is `−a·F` and the work
//! is consistent with the energy `½·k·δ²` of a spring.
//!
//! An element with internal states `z` (massless nodes, e.g. the stroke of a damper mounted on
//! rubber bushes) adds the first-order equations `C_z ż + K_zz z + K_qzᵀ q = E_zd η` and the
//! coupling `K_qz z` to the second-order equations (see
//! [`InternalStates`](crate::model::system::InternalStates)). In the frequency domain its
//! dynamic stiffness is exact: `Z(ω) = F̂/δ̂`, the internal state condensed.
//!
//! The registry of element types is [`TYPES`]: adding a type is one new module and one line
//! there. Each type's module owns its parameters (read and validated through [`Parameters`]),
//! its stamp, its exact `Z(ω)` and its force output; an `[[element]]` of a vehicle file names
//! its type, and the `[bogies]` and `[[equipment]]` templates build the same types.

pub mod air_spring;
pub mod bump_stop;
pub mod damper_curve;
mod gaussian;
pub mod inerter;
pub mod inerter_damper;
pub mod kelvin;
pub mod maxwell;
mod parameters;

use nalgebra::{Complex, DVector};

use super::system::OutputDef;

pub use air_spring::AirSpring;
pub use bump_stop::{BumpStop, StopForce};
pub use damper_curve::DamperCurve;
pub use kelvin::Kelvin;
pub use maxwell::Maxwell;
pub use parameters::Parameters;

/// The deflection of an element: `δ = a·q + a₀·η`, m.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// Coefficients on the coordinates `q` (length n).
    pub a: DVector<f64>,
    /// Coefficients on the track elevations `η` (length n_w).
    pub a0: DVector<f64>,
}

/// The matrices an element stamps into, sized once for the whole system (n coordinates, n_z
/// internal states, n_w track inputs).
#[derive(Debug, Clone)]
pub struct Stamp {
    /// `M` (n × n).
    pub m: nalgebra::DMatrix<f64>,
    /// `C` (n × n).
    pub c: nalgebra::DMatrix<f64>,
    /// `K` (n × n).
    pub k: nalgebra::DMatrix<f64>,
    /// `K_h` (n × n).
    pub kh: nalgebra::DMatrix<f64>,
    /// `E_d` (n × n_w).
    pub ed: nalgebra::DMatrix<f64>,
    /// `E_v` (n × n_w).
    pub ev: nalgebra::DMatrix<f64>,
    /// `C_z` (n_z × n_z).
    pub cz: nalgebra::DMatrix<f64>,
    /// `K_zz` (n_z × n_z).
    pub kzz: nalgebra::DMatrix<f64>,
    /// `K_qz` (n × n_z).
    pub kqz: nalgebra::DMatrix<f64>,
    /// `E_zd` (n_z × n_w).
    pub ezd: nalgebra::DMatrix<f64>,
}

impl Stamp {
    /// Zero matrices for `n` coordinates, `nz` internal states and `nw` track inputs.
    pub fn zeros(n: usize, nz: usize, nw: usize) -> Self {
        use nalgebra::DMatrix;
        Stamp {
            m: DMatrix::zeros(n, n),
            c: DMatrix::zeros(n, n),
            k: DMatrix::zeros(n, n),
            kh: DMatrix::zeros(n, n),
            ed: DMatrix::zeros(n, nw),
            ev: DMatrix::zeros(n, nw),
            cz: DMatrix::zeros(nz, nz),
            kzz: DMatrix::zeros(nz, nz),
            kqz: DMatrix::zeros(n, nz),
            ezd: DMatrix::zeros(nz, nw),
        }
    }

    /// The stamped matrices as a system (no hysteretic-to-viscous equivalent: for systems
    /// without loss factors, e.g. hand-built reference models in tests); `coordinates` says what
    /// each coordinate is, `wheelset_offsets_m` the track inputs' distances.
    pub fn into_system(
        self,
        coordinates: Vec<super::system::Coordinate>,
        wheelset_offsets_m: Vec<f64>,
    ) -> super::system::LinearSystem {
        let nz = self.cz.nrows();
        super::system::LinearSystem {
            damping_time: self.c.clone(),
            mass: self.m,
            damping: self.c,
            hysteretic: self.kh,
            stiffness: self.k,
            track_displacement: self.ed,
            track_velocity: self.ev,
            wheelset_offsets_m,
            coordinates,
            internal: super::system::InternalStates {
                damping: self.cz,
                stiffness: self.kzz,
                coupling: self.kqz,
                track_displacement: self.ezd,
                names: (0..nz).map(|i| format!("z{i}")).collect(),
            },
        }
    }

    /// A spring `k` (N/m), damper `c` (N·s/m) and loss factor `loss` acting on `joint`:
    /// `k·a·aᵀ` to `K`, `c·a·aᵀ` to `C`, `loss·k·a·aᵀ` to `K_h`, `−k·a·a₀ᵀ` to `E_d`,
    /// `−c·a·a₀ᵀ` to `E_v`.
    pub fn kelvin(&mut self, joint: &Joint, k: f64, c: f64, loss: f64) {
        let a = &joint.a;
        let aat = a * a.transpose();
        self.k += &aat * k;
        self.c += &aat * c;
        self.kh += &aat * (loss * k);
        if !joint.a0.is_empty() {
            let aa0 = a * joint.a0.transpose();
            self.ed -= &aa0 * k;
            self.ev -= &aa0 * c;
        }
    }

    /// A spring `k` (N/m) in series with a damper `c` (N·s/m) on `joint`, with the damper's
    /// stroke `s` as internal state `iz`: energy `½k(δ − s)²`, dissipation `½c·ṡ²`, so
    /// `K += k·a·aᵀ`, `K_qz[:, iz] = −k·a`, `K_zz = k`, `C_z = c`, `E_d −= k·a·a₀ᵀ`,
    /// `E_zd = k·a₀ᵀ`. The transmitted force is `k·(δ − s) = c·ṡ`.
    pub fn series(&mut self, joint: &Joint, k: f64, c: f64, iz: usize) {
        self.kelvin(joint, k, 0.0, 0.0);
        let a = &joint.a;
        for i in 0..a.len() {
            self.kqz[(i, iz)] -= k * a[i];
        }
        self.kzz[(iz, iz)] += k;
        self.cz[(iz, iz)] += c;
        for j in 0..joint.a0.len() {
            self.ezd[(iz, j)] += k * joint.a0[j];
        }
    }
}

/// A linear force element, shared read-only (the model is immutable and crosses threads).
pub type Element = std::sync::Arc<dyn ForceElement>;

/// Where an element's extra unknowns start in the system: its first internal state `z0` and
/// its first node coordinate `q0` (an internal node with inertia, e.g. between an inerter and
/// a damper in series).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Indices {
    /// Index of its first first-order internal state.
    pub z0: usize,
    /// Index of its first node coordinate.
    pub q0: usize,
}

/// What every element type provides: everything the model, the frequency domain and the
/// outputs need of it. One implementation per module; the type is known to the rest of the
/// program only through this trait and the registry [`TYPES`].
pub trait ForceElement: std::fmt::Debug + Send + Sync {
    /// The type's name in a vehicle file (`type = "…"` of an `[[element]]`).
    fn type_name(&self) -> &'static str;
    /// Its parameters, each as its key in a vehicle file and its value (SI), in a fixed order:
    /// what `railride model` prints and what loads back to the same element.
    fn parameters(&self) -> Vec<(&'static str, f64)>;
    /// Number of node coordinates it adds (second-order, with inertia); default none.
    fn node_coordinates(&self) -> usize {
        0
    }
    /// Number of first-order internal states it adds.
    fn internal_states(&self) -> usize;
    /// Why it cannot act on a joint that has a rigid track input (`δ` containing the track
    /// elevation `η`), when it cannot; default: it can.
    fn track_refusal(&self) -> Option<&'static str> {
        None
    }
    /// Stamps its terms on `joint`, its extra unknowns at `at`.
    fn stamp(&self, joint: &Joint, at: Indices, s: &mut Stamp);
    /// Exact dynamic stiffness `Z(ω) = F̂/δ̂` (N/m) at `omega` (rad/s), internal states and
    /// nodes condensed.
    fn dynamic_stiffness(&self, omega: f64) -> Complex<f64>;
    /// Adds its force `F` (N) on `joint` to an output's coefficients.
    fn add_force(&self, joint: &Joint, at: Indices, out: &mut OutputDef);
    /// The series (bush) stiffness of a damper mounted through bushes, N/m: its internal
    /// state `z0` is then the dashpot stroke (a damper curve acts through it).
    fn series_stiffness(&self) -> Option<f64> {
        None
    }
    /// Its non-linear law, for a type whose force is not linear (a bump stop): the time
    /// integration's force input, its statistical linearisation, its run-summary statistics
    /// ([`Nonlinear`]); `at` is where its extra unknowns start. Default: linear, none.
    fn law(&self, _at: Indices) -> Option<Nonlinear> {
        None
    }
}

/// One element type of the registry: its name in a vehicle file, its parameter keys and the
/// function that reads and validates its parameters.
#[derive(Debug, Clone, Copy)]
pub struct ElementType {
    /// `type = "…"` in a vehicle file.
    pub name: &'static str,
    /// The parameter keys it takes.
    pub keys: &'static [&'static str],
    /// Reads and validates its parameters.
    pub parse: fn(&mut Parameters<'_>) -> crate::error::Result<Element>,
}

/// The registry of element types: adding a type is one module and one line here.
#[rustfmt::skip]
pub const TYPES: &[ElementType] = &[
    kelvin::TYPE,
    maxwell::TYPE,
    air_spring::TYPE,
    inerter::TYPE,
    inerter_damper::TYPE,
    bump_stop::TYPE,
];

/// The registered type called `name`.
pub fn element_type(name: &str) -> Option<&'static ElementType> {
    TYPES.iter().find(|t| t.name == name)
}

/// The non-linear force laws (bump stops, damper curves). Their linear part (an open stop:
/// nothing; a curve: its slope at zero, as the damper in [`Element`]) is in the linear system;
/// the law gives the rest, as a force input of the time integration
/// ([`crate::integrate::nonlinear`]).
#[derive(Debug, Clone, PartialEq)]
pub enum Nonlinear {
    /// A one-sided stop on the joint's deflection.
    BumpStop(BumpStop),
    /// A damper curve `F(v)` in place of a linear damper of damping `c₀` (its slope at zero):
    /// the force input is `g(v) = F(v) − c₀·v`. `series`: the Maxwell damper's stroke state
    /// (index among the internal states) and bush stiffness, when the damper is on bushes (then
    /// `v` is the stroke rate `ṡ` and `g` acts on the stroke equation).
    DamperCurve {
        /// The curve.
        curve: DamperCurve,
        /// Linear part's damping `c₀`, N·s/m.
        c0: f64,
        /// `(internal state, bush stiffness N/m)` of a damper on bushes.
        series: Option<(usize, f64)>,
    },
}

/// A non-linear law's force input `f` (N) and its gradient on the sensed deflection and rate.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct LawEval {
    /// Force input, N.
    pub f: f64,
    /// `∂f/∂δ`, N/m.
    pub d_deflection: f64,
    /// `∂f/∂(rate)`, N·s/m.
    pub d_rate: f64,
    /// The share of `f` from a contact's damping, which jumps at a closing (0 for smooth laws).
    pub damping_share: f64,
}

/// A law's statistical (Gaussian) linearisation at the rms of its sensed quantities.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LawEquivalent {
    /// Equivalent stiffness, N/m.
    pub stiffness_n_m: f64,
    /// Equivalent damping, N·s/m.
    pub damping_n_s_m: f64,
    /// Probability of contact (a stop) or of being past the knee (a curve).
    pub probability: f64,
}

/// What every non-linear law provides; [`Nonlinear`] is their registry (the one place that
/// matches on the kind).
impl Nonlinear {
    /// The law's type name (`bump_stop`, `damper_curve`).
    pub fn type_name(&self) -> &'static str {
        match self {
            Nonlinear::BumpStop(_) => "bump_stop",
            Nonlinear::DamperCurve { .. } => "damper_curve",
        }
    }

    /// What its flag means in a run summary (`in contact`, `past knee`).
    pub fn active_label(&self) -> &'static str {
        match self {
            Nonlinear::BumpStop(_) => "in contact",
            Nonlinear::DamperCurve { .. } => "past knee",
        }
    }

    /// True for a contact law: its force switches on and off at a clearance, the crossing is
    /// located inside a step ([`Self::penetration`]) and counts in the run's closed share.
    pub fn is_contact(&self) -> bool {
        matches!(self, Nonlinear::BumpStop(_))
    }

    /// The force input at deflection `d` (m) and rate `r` (m/s): a stop's whole force, a
    /// curve's correction `F(r) − c₀·r`.
    pub fn eval(&self, d: f64, r: f64) -> LawEval {
        match self {
            Nonlinear::BumpStop(s) => s.eval(d, r),
            Nonlinear::DamperCurve { curve, c0, .. } => curve.eval_correction(*c0, r),
        }
    }

    /// The element's whole force (N) for the trace, its force input being `f`.
    pub fn total_force(&self, f: f64, r: f64) -> f64 {
        match self {
            Nonlinear::BumpStop(_) => f,
            Nonlinear::DamperCurve { c0, .. } => f + c0 * r,
        }
    }

    /// The element's flag: a stop closed, a curve past its knee.
    pub fn active(&self, _d: f64, r: f64, f: f64) -> bool {
        match self {
            Nonlinear::BumpStop(_) => f != 0.0,
            Nonlinear::DamperCurve { curve, .. } => curve.beyond_knee(r),
        }
    }

    /// A contact law's stiffness at the closing, N/m (what the step must resolve:
    /// `integrate::nonlinear::MAX_CONTACT_OMEGA_DT`); `None` for others.
    pub fn contact_stiffness(&self) -> Option<f64> {
        match self {
            Nonlinear::BumpStop(s) => Some(s.stiffness_n_m),
            Nonlinear::DamperCurve { .. } => None,
        }
    }

    /// A contact law's signed penetration at deflection `d` (positive: closed); 0 for others.
    pub fn penetration(&self, d: f64) -> f64 {
        match self {
            Nonlinear::BumpStop(s) => s.penetration(d).0,
            Nonlinear::DamperCurve { .. } => 0.0,
        }
    }

    /// The internal state whose rate the law senses (the dashpot stroke of a damper on
    /// bushes; its force input then acts on that state's equation), else `None` (it senses
    /// the deflection rate and acts on the joint).
    pub fn stroke_state(&self) -> Option<usize> {
        match self {
            Nonlinear::DamperCurve {
                series: Some((iz, _)),
                ..
            } => Some(*iz),
            _ => None,
        }
    }

    /// Statistical linearisation at the rms `sd` of the deflection (m) and `sr` of the rate
    /// (m/s), Gaussian (`crate::linear::linearise`).
    pub fn linearise(&self, sd: f64, sr: f64) -> LawEquivalent {
        match self {
            Nonlinear::BumpStop(s) => s.linearise(sd),
            Nonlinear::DamperCurve { curve, .. } => curve.linearise(sr),
        }
    }

    /// Puts the equivalent `(k, c)` into `sys`: a stop's added on its joint; a curve's in place
    /// of its slope at zero (on the joint, or on the stroke state on bushes).
    pub fn stamp_equivalent(
        &self,
        sys: &mut super::system::LinearSystem,
        joint: &Joint,
        k: f64,
        c: f64,
    ) {
        match self {
            Nonlinear::BumpStop(_) => add_kelvin(sys, joint, k, c),
            Nonlinear::DamperCurve { c0, series, .. } => match series {
                Some((iz, _)) => sys.internal.damping[(*iz, *iz)] += c - c0,
                None => add_kelvin(sys, joint, 0.0, c - c0),
            },
        }
    }
}

/// Adds a spring `k` and damper `c` on `joint` to a built system (both damping matrices).
pub fn add_kelvin(sys: &mut super::system::LinearSystem, joint: &Joint, k: f64, c: f64) {
    let a = &joint.a;
    let aat = a * a.transpose();
    sys.stiffness += &aat * k;
    sys.damping += &aat * c;
    sys.damping_time += &aat * c;
    if !joint.a0.is_empty() {
        let aa0 = a * joint.a0.transpose();
        sys.track_displacement -= &aa0 * k;
        sys.track_velocity -= &aa0 * c;
    }
}

/// Adds `scale·δ` (the deflection of `joint`) to an output's displacement coefficients.
pub fn add_deflection(joint: &Joint, scale: f64, out: &mut OutputDef) {
    out.q.axpy(scale, &joint.a, 1.0);
    if !joint.a0.is_empty() {
        out.eta.axpy(scale, &joint.a0, 1.0);
    }
}

/// Adds `scale·δ̇` to an output's velocity coefficients.
pub fn add_deflection_rate(joint: &Joint, scale: f64, out: &mut OutputDef) {
    out.qd.axpy(scale, &joint.a, 1.0);
    if !joint.a0.is_empty() {
        out.etad.axpy(scale, &joint.a0, 1.0);
    }
}
