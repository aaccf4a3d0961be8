//! The bars as beams on an imported carbody: each bar (all `count` together, moving in phase) is
//! `elements` Euler–Bernoulli elements between the anchors, whose end nodes take the carbody's
//! `w` and `θ = ∂w/∂x` at the anchor sections from the line's spline (`w(x_a) = Σ φ_i(x_a) q_i`,
//! the same for `θ`), and whose interior nodes are new coordinates appended to the modal ones —
//! the same bar as the beam carbody's (`beam::assemble`), coupled in modal space. The bars'
//! axial coupling (with its residual flexibility) stays as it is; the bar's bending end
//! stiffness, small beside the carbody's (EI 84 N·m² against 6403 on the demonstrator), is
//! coupled to the kept modes without a residual (`docs/fe-import.md`).

use nalgebra::{DMatrix, DVector};

use super::LineSpline;
use crate::model::beam::section_element;
use crate::model::params::{BarBeam, BarParams};

/// The bar beam's matrices in the augmented coordinates `(q, interior bar DOFs)`.
pub struct BarBeamCoupling {
    /// Stations of the interior bar nodes, m.
    interior_x: Vec<f64>,
    /// Mass matrix of the bars alone (augmented size), for the bars' share of a mode.
    pub m_bar: DMatrix<f64>,
}

impl BarBeamCoupling {
    /// Adds the bars to `k`, `kh`, `m` (modal size `nk` on entry, augmented on return).
    pub fn add(
        base: &LineSpline,
        b: &BarParams,
        bb: &BarBeam,
        k: &mut DMatrix<f64>,
        kh: &mut DMatrix<f64>,
        m: &mut DMatrix<f64>,
    ) -> BarBeamCoupling {
        let nk = k.nrows();
        let ne = bb.elements;
        let le = (b.x2_m - b.x1_m) / ne as f64;
        let na = nk + 2 * (ne - 1);
        // Bar node DOFs (w, θ) on the augmented coordinates.
        let row = |j: usize, rotation: bool| -> DVector<f64> {
            let mut r = DVector::zeros(na);
            if j == 0 || j == ne {
                let x = if j == 0 { b.x1_m } else { b.x2_m };
                let v = if rotation {
                    base.slope(x)
                } else {
                    base.value(x)
                };
                r.rows_mut(0, nk).copy_from_slice(&v);
            } else {
                r[nk + 2 * (j - 1) + usize::from(rotation)] = 1.0;
            }
            r
        };
        let grow = |a: &DMatrix<f64>| {
            let mut g = DMatrix::zeros(na, na);
            g.view_mut((0, 0), (nk, nk)).copy_from(a);
            g
        };
        *k = grow(k);
        *kh = grow(kh);
        *m = grow(m);
        let mut m_bar = DMatrix::zeros(na, na);
        let (ke, me) = section_element(
            le,
            bb.bending_stiffness_n_m2,
            None,
            bb.mass_per_length_kg_m,
            0.0,
        );
        for j in 0..ne {
            // T: the element's four DOFs (w1, θ1, w2, θ2) on the augmented coordinates.
            let t = DMatrix::from_columns(&[
                row(j, false),
                row(j, true),
                row(j + 1, false),
                row(j + 1, true),
            ]);
            let ke = DMatrix::from_iterator(4, 4, ke.iter().copied());
            let me = DMatrix::from_iterator(4, 4, me.iter().copied());
            let kt = &t * ke * t.transpose();
            let mt = &t * me * t.transpose();
            *k += &kt;
            *kh += &kt * b.loss_factor;
            *m += &mt;
            m_bar += &mt;
        }
        BarBeamCoupling {
            interior_x: (1..ne).map(|j| b.x1_m + le * j as f64).collect(),
            m_bar,
        }
    }

    /// A motion of the carbody in modal coordinates `v` extended with the interior bar nodes
    /// following it (`w`, `θ` of the line's spline at their stations): the rigid modes.
    pub fn follow(&self, base: &LineSpline, v: &DVector<f64>) -> DVector<f64> {
        let nk = v.len();
        let mut out = DVector::zeros(nk + 2 * self.interior_x.len());
        out.rows_mut(0, nk).copy_from(v);
        for (j, &x) in self.interior_x.iter().enumerate() {
            let w: f64 = base.value(x).iter().zip(v.iter()).map(|(a, b)| a * b).sum();
            let t: f64 = base.slope(x).iter().zip(v.iter()).map(|(a, b)| a * b).sum();
            out[nk + 2 * j] = w;
            out[nk + 2 * j + 1] = t;
        }
        out
    }

    /// The bars' mass, kg (their distributed mass between the anchors).
    pub fn mass(b: &BarParams, bb: &BarBeam) -> f64 {
        bb.mass_per_length_kg_m * (b.x2_m - b.x1_m)
    }
}
