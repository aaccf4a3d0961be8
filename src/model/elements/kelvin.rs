//! Spring ∥ viscous damper ∥ hysteretic loss (the Kelvin–Voigt element): `F = k·δ + c·δ̇` in
//! time (the loss factor as equivalent viscous damping, see the assembly), and exactly
//! `Z(ω) = k·(1 + i·η) + i·ω·c` in frequency. No internal state.

use nalgebra::Complex;

use super::{ForceElement, Joint, Stamp, add_deflection, add_deflection_rate};
use crate::model::system::OutputDef;

/// A spring, damper and loss factor in parallel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kelvin {
    /// Stiffness `k`, N/m.
    pub stiffness_n_m: f64,
    /// Viscous damping `c`, N·s/m.
    pub damping_n_s_m: f64,
    /// Loss factor `η` (hysteretic, on `k`).
    pub loss_factor: f64,
}

impl ForceElement for Kelvin {
    fn internal_states(&self) -> usize {
        0
    }
    fn stamp(&self, joint: &Joint, _z0: usize, s: &mut Stamp) {
        s.kelvin(
            joint,
            self.stiffness_n_m,
            self.damping_n_s_m,
            self.loss_factor,
        );
    }
    fn dynamic_stiffness(&self, omega: f64) -> Complex<f64> {
        Complex::new(
            self.stiffness_n_m,
            self.loss_factor * self.stiffness_n_m + omega * self.damping_n_s_m,
        )
    }
    fn add_force(&self, joint: &Joint, _z0: usize, out: &mut OutputDef) {
        add_deflection(joint, self.stiffness_n_m, &mut *out);
        add_deflection_rate(joint, self.damping_n_s_m, out);
    }
}
