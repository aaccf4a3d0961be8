//! Isolated defects: raised-cosine dips and bumps superposed on the profile.

/// Direction of a defect.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DefectShape {
    /// The rail is lower inside the defect (a dipped joint, a settled spot).
    Dip,
    /// The rail is higher inside the defect.
    Bump,
}

/// A raised-cosine defect centred at `position_m`:
/// `η_d(s) = ±(h/2)·(1 + cos(2π(s − s₀)/L))` for `|s − s₀| ≤ L/2`, 0 elsewhere
/// (− for a dip, + for a bump). Continuous with a continuous slope at its ends.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Defect {
    /// Dip or bump.
    pub shape: DefectShape,
    /// Centre (deepest point) `s₀`, m.
    pub position_m: f64,
    /// Length `L`, m (> 0).
    pub length_m: f64,
    /// Depth or height `h` at the centre, m (> 0).
    pub depth_m: f64,
}

impl Defect {
    fn sign(&self) -> f64 {
        match self.shape {
            DefectShape::Dip => -1.0,
            DefectShape::Bump => 1.0,
        }
    }

    /// Elevation added by the defect at distance `s_m`, m.
    pub fn elevation(&self, s_m: f64) -> f64 {
        let d = s_m - self.position_m;
        if d.abs() > 0.5 * self.length_m || d.is_nan() {
            return 0.0;
        }
        let arg = 2.0 * std::f64::consts::PI * d / self.length_m;
        self.sign() * 0.5 * self.depth_m * (1.0 + arg.cos())
    }

    /// Slope `dη_d/ds` added by the defect at distance `s_m` (exact derivative of
    /// [`elevation`](Defect::elevation)), m/m.
    pub fn slope(&self, s_m: f64) -> f64 {
        let d = s_m - self.position_m;
        if d.abs() > 0.5 * self.length_m || d.is_nan() {
            return 0.0;
        }
        let k = 2.0 * std::f64::consts::PI / self.length_m;
        -self.sign() * 0.5 * self.depth_m * k * (k * d).sin()
    }
}
