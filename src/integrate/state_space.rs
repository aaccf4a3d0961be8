//! First-order (state-space) form of the second-order system, with the track-velocity input
//! eliminated so that the state equation needs only `η`:
//!
//! ```text
//! x = [q; z],  z = q̇ − M⁻¹E_v η
//! ẋ = A x + B η,  A = [0  I; −M⁻¹K  −M⁻¹C],  B = [M⁻¹E_v; M⁻¹(E_d − C M⁻¹E_v)]
//! ```
//!
//! With `η` piecewise linear in time the discretisation of this form is exact; `η̇` enters only
//! the outputs (`q̇ = z + M⁻¹E_v η`, `q̈ = ż + M⁻¹E_v η̇`). `C` is the time-domain damping
//! (`LinearSystem::damping_time`, hysteretic terms as equivalent viscous).

use nalgebra::{DMatrix, DVector};

use crate::error::{Invalid, Result};
use crate::model::system::{LinearSystem, OutputDef};

/// The continuous state-space model and the output map.
#[derive(Debug, Clone)]
pub struct StateSpace {
    /// State matrix `A` (2n × 2n), 1/s.
    pub a: DMatrix<f64>,
    /// Input matrix `B` (2n × n_w) on the track elevation.
    pub b: DMatrix<f64>,
    /// `M⁻¹E_v` (n × n_w): maps `η` into `q̇ − z`, and `η̇` into `q̈ − ż`.
    pub minv_ev: DMatrix<f64>,
    /// Output map on the state (n_out × 2n).
    pub out_x: DMatrix<f64>,
    /// Output map on the input `u = [η; η̇]` (n_out × 2 n_w).
    pub out_u: DMatrix<f64>,
}

impl StateSpace {
    /// Builds the state-space form of `system` with the given outputs.
    pub fn new(system: &LinearSystem, outputs: &[OutputDef]) -> Result<Self> {
        let n = system.dof();
        let nw = system.wheelsets();
        let chol = system.mass.clone().cholesky().ok_or_else(|| {
            Invalid::new(
                "model",
                "mass matrix",
                "M",
                "must be symmetric positive definite",
            )
        })?;
        let minv_k = chol.solve(&system.stiffness);
        let minv_c = chol.solve(&system.damping_time);
        let minv_ev = chol.solve(&system.track_velocity);
        let input = &system.track_displacement - &system.damping_time * &minv_ev;
        let minv_in = chol.solve(&input);

        let mut a = DMatrix::zeros(2 * n, 2 * n);
        a.view_mut((0, n), (n, n)).fill_with_identity();
        a.view_mut((n, 0), (n, n)).copy_from(&(-&minv_k));
        a.view_mut((n, n), (n, n)).copy_from(&(-&minv_c));
        let mut b = DMatrix::zeros(2 * n, nw);
        b.view_mut((0, 0), (n, nw)).copy_from(&minv_ev);
        b.view_mut((n, 0), (n, nw)).copy_from(&minv_in);

        // y = c_q q + c_qd q̇ + c_qdd q̈ + c_eta η + c_etad η̇, with
        // q̇ = z + M⁻¹E_v η and q̈ = ż + M⁻¹E_v η̇ = A_z x + B_z η + M⁻¹E_v η̇.
        let a_z = a.rows(n, n).into_owned();
        let b_z = b.rows(n, n).into_owned();
        let mut out_x = DMatrix::zeros(outputs.len(), 2 * n);
        let mut out_u = DMatrix::zeros(outputs.len(), 2 * nw);
        for (i, o) in outputs.iter().enumerate() {
            check_len(o, n, nw)?;
            let cq = o.q.transpose();
            let cqd = o.qd.transpose();
            let cqdd = o.qdd.transpose();
            let mut row_x = DMatrix::zeros(1, 2 * n);
            row_x.view_mut((0, 0), (1, n)).copy_from(&cq);
            row_x.view_mut((0, n), (1, n)).copy_from(&cqd);
            row_x += &cqdd * &a_z;
            out_x.row_mut(i).copy_from(&row_x.row(0));
            let eta = o.eta.transpose() + &cqd * &minv_ev + &cqdd * &b_z;
            let etad = o.etad.transpose() + &cqdd * &minv_ev;
            out_u.view_mut((i, 0), (1, nw)).copy_from(&eta);
            out_u.view_mut((i, nw), (1, nw)).copy_from(&etad);
        }
        Ok(StateSpace {
            a,
            b,
            minv_ev,
            out_x,
            out_u,
        })
    }

    /// Number of retained coordinates `n` (the state has 2n components).
    pub fn dof(&self) -> usize {
        self.a.nrows() / 2
    }

    /// Number of wheelsets (track inputs).
    pub fn wheelsets(&self) -> usize {
        self.b.ncols()
    }

    /// The state `x = [q; q̇ − M⁻¹E_v η]` for coordinates, velocities and input `u = [η; η̇]`.
    pub fn state_from(&self, q: &[f64], qd: &[f64], u: &[f64]) -> DVector<f64> {
        let n = self.dof();
        let nw = self.wheelsets();
        let eta = DVector::from_column_slice(&u[..nw]);
        let shift = &self.minv_ev * eta;
        let mut x = DVector::zeros(2 * n);
        for i in 0..n {
            x[i] = q[i];
            x[n + i] = qd[i] - shift[i];
        }
        x
    }
}

fn check_len(o: &OutputDef, n: usize, nw: usize) -> Result<()> {
    let ok = o.q.len() == n
        && o.qd.len() == n
        && o.qdd.len() == n
        && o.eta.len() == nw
        && o.etad.len() == nw;
    if ok {
        Ok(())
    } else {
        Err(Invalid::new(
            "model",
            format!("output {}", o.name),
            format!(
                "{}/{}/{}/{}/{}",
                o.q.len(),
                o.qd.len(),
                o.qdd.len(),
                o.eta.len(),
                o.etad.len()
            ),
            format!("coefficient vectors must have lengths n = {n} and n_w = {nw}"),
        )
        .into())
    }
}
