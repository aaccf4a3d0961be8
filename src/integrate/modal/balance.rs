//! Diagonal balancing of the state matrix before its modal decomposition (Parlett & Reinsch,
//! *Balancing a matrix for calculation of eigenvalues and eigenvectors*, Numer. Math. 13, 1969;
//! LAPACK `dgebal` with scaling only).
//!
//! The state `x = [q; v; z]` mixes displacements, velocities (≈ ω·q, ω up to 2π·300 rad/s) and
//! element internal states, so rows and columns of `A` differ in size by orders of magnitude and
//! the eigenvector matrix `T` inherits that spread in its condition number. With a diagonal
//! `D` of powers of two, `A_b = D⁻¹ A D` has the same eigenvalues, its rows and columns of
//! similar 1-norm, and its modal transform `T_b` gives `T = D T_b`, `T⁻¹ = T_b⁻¹ D⁻¹` exactly
//! (scaling by a power of two is exact in binary floating point). Rounding in the stepping
//! coordinates then reaches the balanced state amplified by `cond(T_b)`, which is what the
//! fallback threshold is applied to.

use nalgebra::DMatrix;

const RADIX: f64 = 2.0;

/// `(D⁻¹ A D, d)` with `D = diag(d)`, `d` powers of two, such that every row and column of
/// `D⁻¹ A D` (off-diagonal part) has a similar 1-norm.
pub fn balance(a: &DMatrix<f64>) -> (DMatrix<f64>, Vec<f64>) {
    let n = a.nrows();
    let mut m = a.clone();
    let mut d = vec![1.0; n];
    // Bounded: each sweep that changes something reduces Σ(c + r) by ≥ 5 % for some row.
    for _ in 0..100 {
        let mut done = true;
        for i in 0..n {
            let c: f64 = (0..n).filter(|&j| j != i).map(|j| m[(j, i)].abs()).sum();
            let r: f64 = (0..n).filter(|&j| j != i).map(|j| m[(i, j)].abs()).sum();
            if c == 0.0 || r == 0.0 || !(c.is_finite() && r.is_finite()) {
                continue;
            }
            let s = c + r;
            let (mut f, mut cs) = (1.0, c);
            while cs < r / RADIX {
                f *= RADIX;
                cs *= RADIX * RADIX;
            }
            while cs > r * RADIX {
                f /= RADIX;
                cs /= RADIX * RADIX;
            }
            if (cs + r) / f < 0.95 * s {
                done = false;
                d[i] *= f;
                // Column i times f, row i divided by f.
                for j in 0..n {
                    m[(j, i)] *= f;
                    m[(i, j)] /= f;
                }
            }
        }
        if done {
            break;
        }
    }
    (m, d)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn balancing_is_an_exact_diagonal_similarity() {
        // A badly scaled 3×3: the balanced matrix is D⁻¹AD to the bit and better scaled.
        let a =
            DMatrix::from_row_slice(3, 3, &[0.0, 1.0, 0.0, 0.0, 0.0, 1.0, -4.0e6, -3.0e4, -20.0]);
        let (b, d) = balance(&a);
        for i in 0..3 {
            assert_eq!(d[i], 2f64.powi(d[i].log2().round() as i32), "powers of two");
            for j in 0..3 {
                assert_eq!(b[(i, j)], a[(i, j)] / d[i] * d[j]);
            }
        }
        let spread = |m: &DMatrix<f64>| {
            let norms: Vec<f64> = (0..3)
                .map(|i| {
                    (0..3)
                        .filter(|&j| j != i)
                        .map(|j| m[(i, j)].abs())
                        .sum::<f64>()
                })
                .collect();
            norms.iter().cloned().fold(0.0, f64::max)
                / norms.iter().cloned().fold(f64::MAX, f64::min)
        };
        assert!(
            spread(&b) < spread(&a) / 100.0,
            "{} vs {}",
            spread(&b),
            spread(&a)
        );
    }
}
