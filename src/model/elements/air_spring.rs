//! Linear three-element air spring: the bag's stiffness `k_a` in parallel with a branch of the
//! reservoir stiffness `k_r` in series with the orifice damping `c_o` (the linearised model of
//! Nishimura; Berg, Vehicle System Dynamics 29 suppl., 1998, without friction). The branch's
//! massless node is one first-order internal state (the orifice "stroke" `s`,
//! `c_o·ṡ = k_r·(δ − s)`); the force is `F = k_a·δ + k_r·(δ − s)`.
//!
//! Exact dynamic stiffness: `Z(ω) = k_a + iωc_o·k_r/(k_r + iωc_o)`: static stiffness `k_a`,
//! `k_a + k_r` at high frequency, most dissipation near `f_o = k_r/(2πc_o)`.

use nalgebra::Complex;

use super::{ForceElement, Joint, Kelvin, Maxwell, Stamp};
use crate::model::system::OutputDef;

/// A three-element air spring.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AirSpring {
    /// Bag stiffness `k_a`, N/m, > 0.
    pub stiffness_n_m: f64,
    /// Reservoir stiffness `k_r`, N/m, > 0.
    pub reservoir_stiffness_n_m: f64,
    /// Orifice damping `c_o`, N·s/m, > 0.
    pub orifice_damping_n_s_m: f64,
}

impl AirSpring {
    fn bag(&self) -> Kelvin {
        Kelvin {
            stiffness_n_m: self.stiffness_n_m,
            damping_n_s_m: 0.0,
            loss_factor: 0.0,
        }
    }
    fn branch(&self) -> Maxwell {
        Maxwell {
            series_stiffness_n_m: self.reservoir_stiffness_n_m,
            damping_n_s_m: self.orifice_damping_n_s_m,
        }
    }
}

impl ForceElement for AirSpring {
    fn internal_states(&self) -> usize {
        1
    }
    fn stamp(&self, joint: &Joint, z0: usize, s: &mut Stamp) {
        self.bag().stamp(joint, z0, s);
        self.branch().stamp(joint, z0, s);
    }
    fn dynamic_stiffness(&self, omega: f64) -> Complex<f64> {
        self.bag().dynamic_stiffness(omega) + self.branch().dynamic_stiffness(omega)
    }
    fn add_force(&self, joint: &Joint, z0: usize, out: &mut OutputDef) {
        self.bag().add_force(joint, z0, out);
        self.branch().add_force(joint, z0, out);
    }
}
