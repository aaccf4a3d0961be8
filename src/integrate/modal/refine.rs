//! One step of refinement of a block diagonalisation (first-order perturbation theory).
//!
//! With `Λ = T⁻¹ΦT` split into its kept diagonal blocks `Λ_II` and the off-block rest `E`, the
//! transform `T' = T(I + X)` with `X_II = 0` and, for every pair of blocks I ≠ J, the Sylvester
//! equation `X_IJ Λ_JJ − Λ_II X_IJ = E_IJ` gives `T'⁻¹ΦT' = Λ_D + O(‖E‖·‖X‖)`: the off-block
//! part drops from `‖E‖` to second order (down to the rounding of forming `T'⁻¹ΦT'`,
//! ≈ cond(T)·ε). The equation is solvable when the two blocks share no eigenvalue — blocks of
//! distinct clusters, or of one split cluster of exactly repeated eigenvalues, where `E_IJ`
//! is rounding already; a pair whose `E_IJ` is negligible or whose solve is singular or not
//! small is left alone. The eigenvalues inside each block are unchanged to first order.

use nalgebra::DMatrix;

/// `X` for `lam` with kept blocks `blocks` (start, size); `None` entries are skipped pairs.
/// Only pairs with `max|E_IJ| > floor` are solved, and a solution is kept when
/// `max|X_IJ| ≤ 10⁻⁶`.
pub fn correction(lam: &DMatrix<f64>, blocks: &[(usize, usize)], floor: f64) -> DMatrix<f64> {
    let n = lam.nrows();
    let mut x = DMatrix::zeros(n, n);
    for &(ri, ni) in blocks {
        for &(rj, nj) in blocks {
            if ri == rj {
                continue;
            }
            let e = lam.view((ri, rj), (ni, nj));
            if e.iter().all(|v| v.abs() <= floor) {
                continue;
            }
            // vec(X) column-major, index b·ni + a for X[a, b]:
            // Σ_c X[a,c] Λ_JJ[c,b] − Σ_c Λ_II[a,c] X[c,b] = E[a,b].
            let m = ni * nj;
            let mut k = DMatrix::zeros(m, m);
            for a in 0..ni {
                for b in 0..nj {
                    let row = b * ni + a;
                    for c in 0..nj {
                        k[(row, c * ni + a)] += lam[(rj + c, rj + b)];
                    }
                    for c in 0..ni {
                        k[(row, b * ni + c)] -= lam[(ri + a, ri + c)];
                    }
                }
            }
            let rhs = DMatrix::from_fn(m, 1, |r, _| e[(r % ni, r / ni)]);
            let Some(sol) = k.lu().solve(&rhs) else {
                continue;
            };
            if !sol.iter().all(|v| v.is_finite() && v.abs() <= 1e-6) {
                continue;
            }
            for a in 0..ni {
                for b in 0..nj {
                    x[(ri + a, rj + b)] = sol[(b * ni + a, 0)];
                }
            }
        }
    }
    x
}
