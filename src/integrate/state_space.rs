//! First-order (state-space) form of the second-order system with its first-order internal
//! states, the track-velocity input eliminated so that the state equation needs only `η`:
//!
//! ```text
//! x = [q; v; z],  v = q̇ − M⁻¹E_v η   (state size 2n + n_z)
//! ẋ = A x + B η,
//! A = [ 0          I       0          ]    B = [ M⁻¹E_v                ]
//!     [ −M⁻¹K     −M⁻¹C   −M⁻¹K_qz    ]        [ M⁻¹(E_d − C M⁻¹E_v)   ]
//!     [ −C_z⁻¹K_qzᵀ  0    −C_z⁻¹K_zz  ]        [ C_z⁻¹E_zd             ]
//! ```
//!
//! from `M q̈ + C q̇ + K q + K_qz z = E_d η + E_v η̇` and `C_z ż + K_zz z + K_qzᵀ q = E_zd η`
//! (the internal states see no `η̇`, so they need no shift). With `η` piecewise linear in time
//! the discretisation of this form is exact; `η̇` enters only the outputs (`q̇ = v + M⁻¹E_v η`,
//! `q̈ = v̇ + M⁻¹E_v η̇`). `C` is the time-domain damping (`LinearSystem::damping_time`,
//! hysteretic terms as equivalent viscous). This is the one place where the continuous
//! first-order system is formed.

use nalgebra::{DMatrix, DVector};

use crate::error::{Invalid, Result};
use crate::model::system::{LinearSystem, OutputDef};

/// The continuous state-space model and the output map.
#[derive(Debug, Clone)]
pub struct StateSpace {
    /// State matrix `A` ((2n + n_z) × (2n + n_z)), 1/s.
    pub a: DMatrix<f64>,
    /// Input matrix `B` ((2n + n_z) × n_w) on the track elevation.
    pub b: DMatrix<f64>,
    /// `M⁻¹E_v` (n × n_w): maps `η` into `q̇ − v`, and `η̇` into `q̈ − v̇`.
    pub minv_ev: DMatrix<f64>,
    /// Output map on the state (n_out × (2n + n_z)).
    pub out_x: DMatrix<f64>,
    /// Output map on the input `u = [η; η̇]` (n_out × 2 n_w).
    pub out_u: DMatrix<f64>,
    /// Quasi-static internal states for given `q` and `η`: `z = K_zz⁻¹(E_zd η − K_qzᵀ q)`, as
    /// `[Z_q, Z_η]` (n_z × (n + n_w)); empty when there are no internal states.
    pub z_static: DMatrix<f64>,
}

impl StateSpace {
    /// Builds the state-space form of `system` with the given outputs.
    pub fn new(system: &LinearSystem, outputs: &[OutputDef]) -> Result<Self> {
        let n = system.dof();
        let nw = system.wheelsets();
        let nz = system.internal_states();
        let ns = 2 * n + nz;
        let chol = mass_cholesky(system)?;
        let minv_k = chol.solve(&system.stiffness);
        let minv_c = chol.solve(&system.damping_time);
        let minv_ev = chol.solve(&system.track_velocity);
        let input = &system.track_displacement - &system.damping_time * &minv_ev;
        let minv_in = chol.solve(&input);

        let mut a = DMatrix::zeros(ns, ns);
        a.view_mut((0, n), (n, n)).fill_with_identity();
        a.view_mut((n, 0), (n, n)).copy_from(&(-&minv_k));
        a.view_mut((n, n), (n, n)).copy_from(&(-&minv_c));
        let mut b = DMatrix::zeros(ns, nw);
        b.view_mut((0, 0), (n, nw)).copy_from(&minv_ev);
        b.view_mut((n, 0), (n, nw)).copy_from(&minv_in);
        let mut z_static = DMatrix::zeros(nz, n + nw);
        if nz > 0 {
            let st = &system.internal;
            let cz = st.damping.clone().lu();
            let bad = || {
                Invalid::new(
                    "model",
                    "internal-state damping",
                    "C_z",
                    "must be non-singular (every internal state needs a damper)",
                )
            };
            let minv_kqz = chol.solve(&st.coupling);
            a.view_mut((n, 2 * n), (n, nz)).copy_from(&(-&minv_kqz));
            let kzq = st.coupling.transpose();
            let zq = cz.solve(&kzq).ok_or_else(bad)?;
            let zz = cz.solve(&st.stiffness).ok_or_else(bad)?;
            let ze = cz.solve(&st.track_displacement).ok_or_else(bad)?;
            a.view_mut((2 * n, 0), (nz, n)).copy_from(&(-zq));
            a.view_mut((2 * n, 2 * n), (nz, nz)).copy_from(&(-zz));
            b.view_mut((2 * n, 0), (nz, nw)).copy_from(&ze);
            let kzz = st.stiffness.clone().lu();
            let sq = kzz.solve(&kzq).ok_or_else(bad)?;
            let se = kzz.solve(&st.track_displacement).ok_or_else(bad)?;
            z_static.view_mut((0, 0), (nz, n)).copy_from(&(-sq));
            z_static.view_mut((0, n), (nz, nw)).copy_from(&se);
        }

        // y = c_q q + c_qd q̇ + c_qdd q̈ + c_z z + c_eta η + c_etad η̇, with
        // q̇ = v + M⁻¹E_v η and q̈ = v̇ + M⁻¹E_v η̇ = A_v x + B_v η + M⁻¹E_v η̇.
        let a_v = a.rows(n, n).into_owned();
        let b_v = b.rows(n, n).into_owned();
        let mut out_x = DMatrix::zeros(outputs.len(), ns);
        let mut out_u = DMatrix::zeros(outputs.len(), 2 * nw);
        for (i, o) in outputs.iter().enumerate() {
            check_len(o, n, nz, nw)?;
            let cqd = o.qd.transpose();
            let cqdd = o.qdd.transpose();
            let mut row_x = DMatrix::zeros(1, ns);
            row_x.view_mut((0, 0), (1, n)).copy_from(&o.q.transpose());
            row_x.view_mut((0, n), (1, n)).copy_from(&cqd);
            row_x
                .view_mut((0, 2 * n), (1, nz))
                .copy_from(&o.z.transpose());
            row_x += &cqdd * &a_v;
            out_x.row_mut(i).copy_from(&row_x.row(0));
            let eta = o.eta.transpose() + &cqd * &minv_ev + &cqdd * &b_v;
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
            z_static,
        })
    }

    /// Number of retained coordinates `n`.
    pub fn dof(&self) -> usize {
        self.minv_ev.nrows()
    }

    /// Number of first-order internal states `n_z`.
    pub fn internal_states(&self) -> usize {
        self.a.nrows() - 2 * self.dof()
    }

    /// Size of the state, `2n + n_z`.
    pub fn state_size(&self) -> usize {
        self.a.nrows()
    }

    /// Number of wheelsets (track inputs).
    pub fn wheelsets(&self) -> usize {
        self.b.ncols()
    }

    /// The state `x = [q; q̇ − M⁻¹E_v η; z]` for coordinates, velocities and input
    /// `u = [η; η̇]`, the internal states at their quasi-static value for `q` and `η` (exact at
    /// a static equilibrium).
    pub fn state_from(&self, q: &[f64], qd: &[f64], u: &[f64]) -> DVector<f64> {
        let n = self.dof();
        let nw = self.wheelsets();
        let nz = self.internal_states();
        let eta = DVector::from_column_slice(&u[..nw]);
        let shift = &self.minv_ev * &eta;
        let mut x = DVector::zeros(self.state_size());
        for i in 0..n {
            x[i] = q[i];
            x[n + i] = qd[i] - shift[i];
        }
        if nz > 0 {
            let mut qe = DVector::zeros(n + nw);
            qe.rows_mut(0, n).copy_from_slice(q);
            qe.rows_mut(n, nw).copy_from(&eta);
            x.rows_mut(2 * n, nz).copy_from(&(&self.z_static * qe));
        }
        x
    }
}

fn check_len(o: &OutputDef, n: usize, nz: usize, nw: usize) -> Result<()> {
    let ok = o.q.len() == n
        && o.qd.len() == n
        && o.qdd.len() == n
        && o.z.len() == nz
        && o.eta.len() == nw
        && o.etad.len() == nw;
    if ok {
        Ok(())
    } else {
        Err(Invalid::new(
            "model",
            format!("output {}", o.name),
            format!(
                "{}/{}/{}/{}/{}/{}",
                o.q.len(),
                o.qd.len(),
                o.qdd.len(),
                o.z.len(),
                o.eta.len(),
                o.etad.len()
            ),
            format!("coefficient vectors must have lengths n = {n}, n_z = {nz} and n_w = {nw}"),
        )
        .into())
    }
}

/// The Cholesky factor of `system`'s mass matrix; an error if it is not positive definite.
pub(crate) fn mass_cholesky(
    system: &LinearSystem,
) -> Result<nalgebra::linalg::Cholesky<f64, nalgebra::Dyn>> {
    system.mass.clone().cholesky().ok_or_else(|| {
        Invalid::new(
            "model",
            "mass matrix",
            "M",
            "must be symmetric positive definite",
        )
        .into()
    })
}
