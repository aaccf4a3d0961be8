//! Real block-diagonalisation of a (non-symmetric) real state matrix `A`:
//! `A T = T Λ_A`, `Λ_A` real block-diagonal, by invariant subspaces.
//!
//! nalgebra gives the eigenvalues of a real non-symmetric matrix (real Schur form) but no
//! eigenvectors, so the subspaces are computed here:
//!
//! 1. **Eigenvalues** from the real Schur form (`nalgebra::Schur`). A real Schur form returns a
//!    complex pair as exact conjugates and a real eigenvalue with a zero imaginary part.
//! 2. **Clusters.** Eigenvalues closer than [`CLUSTER_REL`] (relative) are joined (transitively)
//!    into one cluster and get one invariant subspace together: individual eigenvectors of
//!    nearly repeated eigenvalues are ill-determined (their sensitivity grows as 1/gap), the
//!    subspace they span is not. A cluster that reaches the real axis (it holds a real
//!    eigenvalue, or eigenvalues on both sides) is its own conjugate and has a real subspace of
//!    its own dimension; any other cluster is taken in the upper half-plane, and its complex
//!    subspace `V` together with the conjugate cluster's `V̄` spans the real subspace
//!    `span(Re V, Im V)` of twice its dimension.
//! 3. **Subspaces by block inverse iteration**: `V ← (A − μI)⁻¹ V`, orthonormalised (QR) each
//!    time, from fixed start vectors, with μ the cluster's mean shifted by a relative 10⁻¹⁰ so
//!    that `A − μI` stays invertible. Each iteration shrinks the other eigenvalues' components
//!    by `|λ_c − μ| / |λ_other − μ|` ≤ (cluster spread + shift) / gap; clusters are at least
//!    [`CLUSTER_REL`] apart, so [`ITERATIONS`] iterations reach rounding.
//! 4. **Columns.** A complex unit vector `v = x + iy` of a cluster gives two real columns
//!    `[x, y]`, rotated by a phase so that `x ⟂ y` (best conditioned); for an eigenvector
//!    `A[x y] = [x y]·[[a, b], [−b, a]]`, λ = a + ib. A real cluster gives its orthonormal basis.
//!
//! The caller forms `T⁻¹ Φ T` (Φ = e^{AΔt} has the same invariant subspaces) and checks that
//! what lies outside the blocks is rounding ([`super::ModalForm`]).

use nalgebra::{Complex, DMatrix, Schur};

type C64 = Complex<f64>;

/// Eigenvalues closer than this (relative to the larger modulus) share one invariant subspace.
/// Their individual eigenvectors would be determined only to ≈ ε/gap; at 10⁻⁴ that is
/// ≈ 10⁻¹² while a cluster's dense block costs a few more operations per step than 2×2 ones.
pub const CLUSTER_REL: f64 = 1e-4;
/// Block inverse-iteration sweeps per cluster (convergence factor ≤ 10⁻⁶ per sweep, see the
/// module docs; 6 sweeps leave a margin for clusters whose spread approaches the gap).
pub const ITERATIONS: usize = 6;
/// Relative offset of the inverse-iteration shift from the cluster mean.
const SHIFT_REL: f64 = 1e-10;

/// An invariant subspace of `A`: its columns in `T` and the eigenvalues it holds.
#[derive(Debug, Clone)]
pub struct Cluster {
    /// First column in `T`.
    pub start: usize,
    /// Number of columns (real dimension).
    pub size: usize,
    /// True when built from complex vectors (columns in `[Re v, Im v]` pairs).
    pub complex: bool,
    /// Eigenvalues of the cluster (upper half-plane only for a complex cluster), 1/s.
    pub eigenvalues: Vec<C64>,
}

/// `A T = T Λ_A` with `Λ_A` block-diagonal over the clusters.
#[derive(Debug, Clone)]
pub struct Decomposition {
    /// The transform, `x = T w` (columns of unit norm per vector).
    pub t: DMatrix<f64>,
    /// Its inverse.
    pub t_inv: DMatrix<f64>,
    /// The clusters, consecutive in `T`'s columns.
    pub clusters: Vec<Cluster>,
    /// 1-norm condition number `‖T‖₁‖T⁻¹‖₁`.
    pub condition: f64,
}

/// Why a matrix was not block-diagonalised.
#[derive(Debug, Clone, PartialEq)]
pub enum Refusal {
    /// The Schur iteration did not converge.
    Schur,
    /// The subspaces found do not span the state space (`T` singular or not finite).
    Singular,
}

/// Block-diagonalises `a` (square, real); see the module docs.
pub fn decompose(a: &DMatrix<f64>) -> Result<Decomposition, Refusal> {
    let n = a.nrows();
    if n == 0 {
        return Ok(Decomposition {
            t: DMatrix::zeros(0, 0),
            t_inv: DMatrix::zeros(0, 0),
            clusters: Vec::new(),
            condition: 1.0,
        });
    }
    let schur = Schur::try_new(a.clone(), f64::EPSILON, 100 * n.max(10)).ok_or(Refusal::Schur)?;
    let eig: Vec<C64> = schur.complex_eigenvalues().iter().copied().collect();
    if eig.iter().any(|l| !(l.re.is_finite() && l.im.is_finite())) {
        return Err(Refusal::Schur);
    }
    let scale = eig
        .iter()
        .map(|l| l.norm())
        .fold(0.0, f64::max)
        .max(f64::MIN_POSITIVE);
    let groups = clusters_of(&eig, scale);

    let mut t = DMatrix::<f64>::zeros(n, n);
    let mut clusters = Vec::new();
    let mut col = 0;
    for (k, members) in groups.iter().enumerate() {
        let lams: Vec<C64> = members.iter().map(|&i| eig[i]).collect();
        let self_conjugate = lams.iter().any(|l| l.im == 0.0)
            || (lams.iter().any(|l| l.im > 0.0) && lams.iter().any(|l| l.im < 0.0));
        if !self_conjugate && lams[0].im < 0.0 {
            continue; // the conjugate cluster carries this one
        }
        let m = lams.len();
        let mean = lams.iter().sum::<C64>() / m as f64;
        let offset = SHIFT_REL * (mean.norm() + 1e-6 * scale);
        let size = if self_conjugate { m } else { 2 * m };
        if col + size > n {
            return Err(Refusal::Singular);
        }
        if self_conjugate {
            let q = real_subspace(a, mean.re + offset, m, k);
            t.view_mut((0, col), (n, m)).copy_from(&q);
        } else {
            let v = complex_subspace(a, mean + C64::new(offset, offset), m, k);
            for c in 0..m {
                let (x, y) = orthogonal_parts(&v.column(c).into_owned());
                t.column_mut(col + 2 * c).copy_from(&x);
                t.column_mut(col + 2 * c + 1).copy_from(&y);
            }
        }
        clusters.push(Cluster {
            start: col,
            size,
            complex: !self_conjugate,
            eigenvalues: lams,
        });
        col += size;
    }
    if col != n || t.iter().any(|v| !v.is_finite()) {
        return Err(Refusal::Singular);
    }
    let t_inv = t.clone().lu().try_inverse().ok_or(Refusal::Singular)?;
    if t_inv.iter().any(|v| !v.is_finite()) {
        return Err(Refusal::Singular);
    }
    let condition = norm1(&t) * norm1(&t_inv);
    Ok(Decomposition {
        t,
        t_inv,
        clusters,
        condition,
    })
}

/// 1-norm (largest column sum of magnitudes).
pub fn norm1(m: &DMatrix<f64>) -> f64 {
    m.column_iter()
        .map(|c| c.iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// Groups of eigenvalue indices, transitively closer than [`CLUSTER_REL`], in order of first
/// member (the Schur order: deterministic).
fn clusters_of(eig: &[C64], scale: f64) -> Vec<Vec<usize>> {
    let n = eig.len();
    let mut parent: Vec<usize> = (0..n).collect();
    fn root(p: &mut [usize], mut i: usize) -> usize {
        while p[i] != i {
            p[i] = p[p[i]];
            i = p[i];
        }
        i
    }
    for i in 0..n {
        for j in i + 1..n {
            let d = (eig[i] - eig[j]).norm();
            if d <= CLUSTER_REL * eig[i].norm().max(eig[j].norm()).max(1e-12 * scale) {
                let (ri, rj) = (root(&mut parent, i), root(&mut parent, j));
                if ri != rj {
                    parent[rj.max(ri)] = rj.min(ri);
                }
            }
        }
    }
    let mut groups: Vec<Vec<usize>> = Vec::new();
    let mut slot = vec![usize::MAX; n];
    for i in 0..n {
        let r = root(&mut parent, i);
        if slot[r] == usize::MAX {
            slot[r] = groups.len();
            groups.push(Vec::new());
        }
        groups[slot[r]].push(i);
    }
    groups
}

/// Fixed, machine-independent start values (a 64-bit LCG's top bits in [−0.5, 0.5)).
fn start_values(count: usize, seed: usize) -> impl Iterator<Item = f64> {
    let mut s = 0x9E37_79B9_7F4A_7C15u64 ^ (seed as u64).wrapping_mul(0xD1B5_4A32_D192_ED03);
    (0..count).map(move |_| {
        s = s
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    })
}

/// Orthonormal basis (n × m) of the real invariant subspace near the real shift `mu`.
fn real_subspace(a: &DMatrix<f64>, mu: f64, m: usize, seed: usize) -> DMatrix<f64> {
    let n = a.nrows();
    let shifted = a - DMatrix::<f64>::identity(n, n) * mu;
    let lu = shifted.lu();
    let mut v = DMatrix::from_iterator(n, m, start_values(n * m, seed));
    for _ in 0..ITERATIONS {
        if !lu.solve_mut(&mut v) {
            return DMatrix::from_element(n, m, f64::NAN);
        }
        v = v.qr().q();
    }
    v
}

/// Orthonormal basis (n × m, complex) of the invariant subspace near the complex shift `mu`.
fn complex_subspace(a: &DMatrix<f64>, mu: C64, m: usize, seed: usize) -> DMatrix<C64> {
    let n = a.nrows();
    let shifted = a.map(|x| C64::new(x, 0.0)) - DMatrix::<C64>::identity(n, n) * mu;
    let lu = shifted.lu();
    let re: Vec<f64> = start_values(2 * n * m, seed).collect();
    let mut v = DMatrix::from_fn(n, m, |i, j| {
        C64::new(re[2 * (j * n + i)], re[2 * (j * n + i) + 1])
    });
    for _ in 0..ITERATIONS {
        if !lu.solve_mut(&mut v) {
            return DMatrix::from_element(n, m, C64::new(f64::NAN, 0.0));
        }
        v = v.qr().q();
    }
    v
}

/// The real and imaginary parts of `v·e^{iθ}`, θ chosen so that they are orthogonal; the pair
/// is scaled to unit Frobenius norm.
fn orthogonal_parts(
    v: &nalgebra::DVector<C64>,
) -> (nalgebra::DVector<f64>, nalgebra::DVector<f64>) {
    let x = v.map(|c| c.re);
    let y = v.map(|c| c.im);
    // Re(v e^{iθ})ᵀ Im(v e^{iθ}) = ½ sin 2θ (‖x‖² − ‖y‖²) + cos 2θ xᵀy = 0.
    let theta = 0.5 * (-2.0 * x.dot(&y)).atan2(x.norm_squared() - y.norm_squared());
    let (s, c) = theta.sin_cos();
    let xr = &x * c - &y * s;
    let yr = &x * s + &y * c;
    let norm = (xr.norm_squared() + yr.norm_squared()).sqrt();
    (xr / norm, yr / norm)
}
