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
//! The registry of element types is [`Element`]: adding a type is one new module and one line
//! in that enum (plus the spec keys that create it).

pub mod air_spring;
pub mod bump_stop;
pub mod damper_curve;
pub mod kelvin;
pub mod maxwell;

use nalgebra::{Complex, DVector};

use super::system::OutputDef;

pub use air_spring::AirSpring;
pub use bump_stop::{BumpStop, StopForce};
pub use damper_curve::DamperCurve;
pub use kelvin::Kelvin;
pub use maxwell::Maxwell;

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

/// The linear force elements (the registry of element types).
#[derive(Debug, Clone, PartialEq)]
pub enum Element {
    /// Spring ∥ viscous damper ∥ loss factor.
    Kelvin(Kelvin),
    /// Damper with a stiffness in series (rubber end bushes).
    Maxwell(Maxwell),
    /// Three-element air spring: bag stiffness ∥ (reservoir stiffness in series with orifice).
    AirSpring(AirSpring),
}

/// What every element type provides.
pub trait ForceElement {
    /// Number of first-order internal states it adds.
    fn internal_states(&self) -> usize;
    /// Stamps its terms on `joint`, its internal states starting at index `z0`.
    fn stamp(&self, joint: &Joint, z0: usize, s: &mut Stamp);
    /// Exact dynamic stiffness `Z(ω) = F̂/δ̂` (N/m) at `omega` (rad/s), internal states
    /// condensed.
    fn dynamic_stiffness(&self, omega: f64) -> Complex<f64>;
    /// Adds its force `F` (N) on `joint` to an output's coefficients (internal states from
    /// `z0`).
    fn add_force(&self, joint: &Joint, z0: usize, out: &mut OutputDef);
}

impl Element {
    fn inner(&self) -> &dyn ForceElement {
        match self {
            Element::Kelvin(e) => e,
            Element::Maxwell(e) => e,
            Element::AirSpring(e) => e,
        }
    }
}

impl ForceElement for Element {
    fn internal_states(&self) -> usize {
        self.inner().internal_states()
    }
    fn stamp(&self, joint: &Joint, z0: usize, s: &mut Stamp) {
        self.inner().stamp(joint, z0, s)
    }
    fn dynamic_stiffness(&self, omega: f64) -> Complex<f64> {
        self.inner().dynamic_stiffness(omega)
    }
    fn add_force(&self, joint: &Joint, z0: usize, out: &mut OutputDef) {
        self.inner().add_force(joint, z0, out)
    }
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
