//! Fatigue damage for an EN 1993-1-9:2005 (Fig. 7.1) S–N curve of direct stress ranges.
//!
//! Detail category `Δσ_C` (MPa, the range at `N_C = 2·10⁶` cycles):
//! - `N = 2·10⁶·(Δσ_C/Δσ)³` for `Δσ ≥ Δσ_D = (2/5)^{1/3}·Δσ_C` (the constant-amplitude
//!   fatigue limit, at `5·10⁶` cycles);
//! - `N = 5·10⁶·(Δσ_D/Δσ)⁵` for `Δσ_L ≤ Δσ < Δσ_D`, `Δσ_L = (5/100)^{1/5}·Δσ_D` (the cut-off,
//!   at `10⁸` cycles);
//! - no damage below the cut-off.
//!
//! Partial factors `γ_Ff = γ_Mf = 1` (the damage of the stress history as recorded; a
//! designer applies them to the result). Damage is Miner's sum `D = Σ n_i/N_i`.

/// The S–N curve of one detail category.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SnCurve {
    /// `Δσ_C`, Pa.
    pub category_pa: f64,
    /// `Δσ_D`, Pa.
    pub fatigue_limit_pa: f64,
    /// `Δσ_L`, Pa.
    pub cut_off_pa: f64,
}

impl SnCurve {
    /// The curve of detail category `category_mpa`.
    pub fn en1993(category_mpa: f64) -> Self {
        let c = category_mpa * 1e6;
        let d = (2.0f64 / 5.0).powf(1.0 / 3.0) * c;
        SnCurve {
            category_pa: c,
            fatigue_limit_pa: d,
            cut_off_pa: (5.0f64 / 100.0).powf(0.2) * d,
        }
    }

    /// Endurance (cycles) at the stress range `range_pa`; `∞` below the cut-off.
    pub fn cycles(&self, range_pa: f64) -> f64 {
        if range_pa >= self.fatigue_limit_pa {
            2e6 * (self.category_pa / range_pa).powi(3)
        } else if range_pa >= self.cut_off_pa {
            5e6 * (self.fatigue_limit_pa / range_pa).powi(5)
        } else {
            f64::INFINITY
        }
    }

    /// Miner's damage of counted ranges (Pa).
    pub fn damage(&self, counted: &[super::rainflow::Counted]) -> f64 {
        counted.iter().map(|c| c.count / self.cycles(c.range)).sum()
    }
}
