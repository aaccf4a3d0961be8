//! System modes of `M q̈ + C q̇ + K q = 0` from the first-order state matrix, with the time-domain
//! damping `C + C_h` (so loss factors appear as the viscous ratio `η/2`).
//!
//! Eigenvalues `λ` of `A = [[0, I], [−M⁻¹K, −M⁻¹C]]` by the real Schur form; for each complex pair
//! (`Im λ > 0`) the mode shape `x` is the null vector of `λ²M + λC + K`, found by inverse
//! iteration. The natural frequency is `|λ|/2π`, the damping ratio `−Re λ/|λ|`. The label is the
//! label of the coordinates holding most of the mode's kinetic energy `Re(x̄ᵢ (M x)ᵢ)`.
//! Real eigenvalues (overdamped motions) are not listed.

use nalgebra::{Complex, DMatrix, DVector};

use crate::model::ModelError;
use crate::model::system::LinearSystem;

/// One system mode.
#[derive(Debug, Clone, PartialEq)]
pub struct SystemMode {
    /// Undamped natural frequency `|λ|/2π`, Hz.
    pub frequency_hz: f64,
    /// Damping ratio `−Re λ / |λ|`.
    pub damping_ratio: f64,
    /// Where the mode's kinetic energy sits, e.g. `carbody bending 1 (symmetric)`.
    pub label: String,
    /// Share of the kinetic energy in the coordinates carrying `label` (0–1).
    pub share: f64,
    /// Mode shape in the system coordinates (complex, normalised to unit largest entry).
    pub shape: DVector<Complex<f64>>,
}

/// The system modes, sorted by frequency. `labels` gives a label per coordinate.
pub fn system_modes(sys: &LinearSystem, labels: &[String]) -> Result<Vec<SystemMode>, ModelError> {
    let n = sys.dof();
    if n == 0 {
        return Ok(Vec::new());
    }
    let minv = sys
        .mass
        .clone()
        .cholesky()
        .ok_or_else(|| ModelError::Numerical("mass matrix not positive definite".into()))?;
    let mk = minv.solve(&sys.stiffness);
    let mc = minv.solve(&sys.damping_time);
    let mut a = DMatrix::zeros(2 * n, 2 * n);
    for i in 0..n {
        a[(i, n + i)] = 1.0;
    }
    a.view_mut((n, 0), (n, n)).copy_from(&(-mk));
    a.view_mut((n, n), (n, n)).copy_from(&(-mc));
    let schur = nalgebra::Schur::try_new(a, 1e-14, 100_000)
        .ok_or_else(|| ModelError::Numerical("state-matrix eigenvalues did not converge".into()))?;
    let eig = schur.complex_eigenvalues();
    let mut modes = Vec::new();
    for lam in eig.iter() {
        if lam.im <= 1e-9 * lam.norm().max(1e-30) {
            continue;
        }
        let x = null_vector(sys, *lam)?;
        let mx = sys.mass.map(|v| Complex::new(v, 0.0)) * &x;
        let energy: Vec<f64> = (0..n).map(|i| (x[i].conj() * mx[i]).re).collect();
        let total: f64 = energy.iter().sum();
        let mut best = (String::new(), f64::MIN);
        for label in labels {
            let e: f64 = (0..n)
                .filter(|&i| &labels[i] == label)
                .map(|i| energy[i])
                .sum();
            if e > best.1 {
                best = (label.clone(), e);
            }
        }
        let freq = lam.norm() / (2.0 * std::f64::consts::PI);
        modes.push(SystemMode {
            frequency_hz: freq,
            damping_ratio: -lam.re / lam.norm(),
            label: best.0,
            share: if total > 0.0 { best.1 / total } else { 0.0 },
            shape: x,
        });
    }
    modes.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
    Ok(modes)
}

/// Null vector of `λ²M + λC + K` by inverse iteration from a slightly shifted `λ`.
fn null_vector(sys: &LinearSystem, lam: Complex<f64>) -> Result<DVector<Complex<f64>>, ModelError> {
    let n = sys.dof();
    let s = lam * (1.0 + 1e-9);
    let q = sys.mass.map(|v| Complex::new(v, 0.0)) * (s * s)
        + sys.damping_time.map(|v| Complex::new(v, 0.0)) * s
        + sys.stiffness.map(|v| Complex::new(v, 0.0));
    let lu = q.lu();
    let mut x = DVector::from_fn(n, |i, _| {
        Complex::new(1.0 + 0.1 * i as f64, 0.05 * i as f64)
    });
    for _ in 0..3 {
        let Some(y) = lu.solve(&x) else {
            return Err(ModelError::Numerical(
                "mode shape inverse iteration failed".into(),
            ));
        };
        let big = y.iter().map(|v| v.norm()).fold(0.0, f64::max);
        if !(big.is_finite() && big > 0.0) {
            return Err(ModelError::Numerical(
                "mode shape inverse iteration failed".into(),
            ));
        }
        x = y.map(|v| v / big);
    }
    // Normalise: the largest entry real and positive.
    let (imax, _) =
        x.iter().enumerate().fold(
            (0, 0.0),
            |acc, (i, v)| if v.norm() > acc.1 { (i, v.norm()) } else { acc },
        );
    let ph = x[imax].conj() / x[imax].norm();
    Ok(x.map(|v| v * ph))
}
