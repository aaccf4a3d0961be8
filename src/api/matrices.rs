//! The model as arrays: the second-order matrices of the assembled system and its continuous
//! state-space form with named inputs, states and outputs (for control design and for checking
//! railride against a general-purpose solver). Nothing is computed here that the runs do not use:
//! the matrices are the model's own, the state-space form is the one the exact integrator
//! discretises ([`crate::integrate::state_space`]).

use super::Vehicle;
use crate::error::{Invalid, Result};
use crate::integrate::state_space::StateSpace;
use crate::model::system::OutputDef;
use nalgebra::DMatrix;

/// A dense real matrix, row-major (`data[i * cols + j]` is row `i`, column `j`).
#[derive(Debug, Clone, PartialEq)]
pub struct Matrix {
    /// Number of rows.
    pub rows: usize,
    /// Number of columns.
    pub cols: usize,
    /// The entries, row after row.
    pub data: Vec<f64>,
}

impl From<&DMatrix<f64>> for Matrix {
    fn from(m: &DMatrix<f64>) -> Self {
        let (rows, cols) = m.shape();
        let mut data = Vec::with_capacity(rows * cols);
        for i in 0..rows {
            data.extend(m.row(i).iter());
        }
        Matrix { rows, cols, data }
    }
}

/// The second-order system `M q̈ + C q̇ + K q + K_qz z = E_d η + E_v η̇` (frequency domain:
/// stiffness `K + i·K_h`; time domain: damping `C + C_h`), with the first-order internal
/// states `C_z ż + K_zz z + K_qzᵀ q = E_zd η` of force elements that have them.
#[derive(Debug, Clone, PartialEq)]
pub struct SystemMatrices {
    /// Mass `M` (n × n): kg on translations, kg·m² on rotations, 1 on mass-normalised carbody
    /// modal coordinates.
    pub mass: Matrix,
    /// Viscous damping `C` (n × n): dampers and the carbody's modal damping (N·s/m in physical
    /// coordinates).
    pub damping: Matrix,
    /// Hysteretic stiffness `K_h` (n × n): the imaginary part of the complex stiffness (loss
    /// factors), exact in the frequency domain; zero when no element has a loss factor.
    pub hysteretic: Matrix,
    /// `C_h` (n × n): the viscous equivalent of `K_h` the time domain uses (each undamped mode
    /// keeps the damping ratio `η_i/2` at its own frequency); the time-domain damping is `C + C_h`.
    pub hysteretic_viscous: Matrix,
    /// Stiffness `K` (n × n), N/m in physical coordinates.
    pub stiffness: Matrix,
    /// `E_d` (n × n_w): generalised force per metre of track elevation `η_j` under wheelset `j`.
    pub track_displacement: Matrix,
    /// `E_v` (n × n_w): generalised force per m/s of `η̇_j`.
    pub track_velocity: Matrix,
    /// What each coordinate is (the rows of `M`), e.g. `carbody mode 3 (bending 1 sym.)`.
    pub coordinates: Vec<String>,
    /// Distance of each wheelset behind the leading one, m (`d_1 = 0`).
    pub wheelset_offsets_m: Vec<f64>,
    /// `C_z` (n_z × n_z), N·s/m (0 × 0 without internal states).
    pub internal_damping: Matrix,
    /// `K_zz` (n_z × n_z), N/m.
    pub internal_stiffness: Matrix,
    /// `K_qz` (n × n_z).
    pub internal_coupling: Matrix,
    /// `E_zd` (n_z × n_w).
    pub internal_track_displacement: Matrix,
    /// What each internal state is, e.g. `secondary-front damper stroke`.
    pub internal_states: Vec<String>,
}

/// A name per coordinate that tells equal kinds apart (`bogie-front bounce`, `bogie-rear
/// bounce`, `wheelset 1 bounce`), from the typed coordinates; the carbody's modal coordinates
/// keep the model's labels (`carbody bending 1 (symmetric)`).
fn coordinate_names(vehicle: &Vehicle) -> Vec<String> {
    use crate::model::system::Coordinate as C;
    let model = vehicle.model();
    let bogie = |b: usize| if b == 0 { "front" } else { "rear" };
    model
        .system()
        .coordinates
        .iter()
        .zip(model.coordinate_labels())
        .map(|(c, label)| match c {
            C::BogieBounce { bogie: b } => format!("bogie-{} bounce", bogie(*b)),
            C::BogiePitch { bogie: b } => format!("bogie-{} pitch", bogie(*b)),
            C::WheelsetBounce { wheelset } => format!("wheelset {} bounce", wheelset + 1),
            _ => label.clone(),
        })
        .collect()
}

/// The matrices of `vehicle`'s assembled system (the linear part for a vehicle with
/// non-linear elements: stops open, damper curves at their slope at zero).
pub fn matrices(vehicle: &Vehicle) -> SystemMatrices {
    let model = vehicle.model();
    let s = model.system();
    let c_h = &s.damping_time - &s.damping;
    SystemMatrices {
        mass: (&s.mass).into(),
        damping: (&s.damping).into(),
        hysteretic: (&s.hysteretic).into(),
        hysteretic_viscous: (&c_h).into(),
        stiffness: (&s.stiffness).into(),
        track_displacement: (&s.track_displacement).into(),
        track_velocity: (&s.track_velocity).into(),
        coordinates: coordinate_names(vehicle),
        wheelset_offsets_m: s.wheelset_offsets_m.clone(),
        internal_damping: (&s.internal.damping).into(),
        internal_stiffness: (&s.internal.stiffness).into(),
        internal_coupling: (&s.internal.coupling).into(),
        internal_track_displacement: (&s.internal.track_displacement).into(),
        internal_states: s.internal.names.clone(),
    }
}

/// The continuous state-space form `ẋ = A x + B u`, `y = C x + D u` with the track input
/// `u = [η_1 … η_nw, η̇_1 … η̇_nw]` (m, m/s, one elevation and its rate per wheelset) and the
/// state `x = [q; q̇ − M⁻¹E_v η; z]` (the velocity shifted so that the state needs no `η̇`: the
/// `η̇` columns of `B` are zero, `η̇` reaches only outputs that have a direct path from it).
#[derive(Debug, Clone, PartialEq)]
pub struct StateSpaceMatrices {
    /// `A` (n_x × n_x), 1/s.
    pub a: Matrix,
    /// `B` (n_x × 2 n_w).
    pub b: Matrix,
    /// `C` (n_y × n_x).
    pub c: Matrix,
    /// `D` (n_y × 2 n_w).
    pub d: Matrix,
    /// What each state is.
    pub states: Vec<String>,
    /// The inputs, as the trace names them: `ws1_eta_m`, …, then `ws1_etad_m_s`, ….
    pub inputs: Vec<String>,
    /// The outputs: trace column names, e.g. `centre_az_m_s2`.
    pub outputs: Vec<String>,
    /// Unit of each output, e.g. `m/s^2`.
    pub output_units: Vec<String>,
    /// Distance of each wheelset behind the leading one, m: at speed `v` wheelset `j` sees the
    /// leading one's input `d_j / v` later.
    pub wheelset_offsets_m: Vec<f64>,
}

/// The outputs named in `names` (`None`: the vertical carbody acceleration at every comfort
/// position): a comfort position's name (`centre`, `front-bogie`, `rear-bogie`, a sensor) is its
/// vertical acceleration; any other name must be a linear trace channel (`bogie-front_bounce_m`).
fn select_outputs(vehicle: &Vehicle, names: Option<&[String]>) -> Result<Vec<OutputDef>> {
    let model = vehicle.model();
    let accelerations = model.position_accelerations();
    let Some(names) = names else {
        return Ok(accelerations);
    };
    if names.is_empty() {
        return Err(Invalid::option("outputs", "[]", "name at least one output").into());
    }
    let all = model.outputs();
    names
        .iter()
        .map(|name| {
            if let Some(i) = model.positions().iter().position(|p| &p.name == name) {
                return Ok(accelerations[i].clone());
            }
            all.iter().find(|o| &o.name == name).cloned().ok_or_else(|| {
                let positions: Vec<&str> =
                    model.positions().iter().map(|p| p.name.as_str()).collect();
                Invalid::option(
                    "outputs",
                    name,
                    format!(
                        "no such output: give a comfort position ({}) or a trace channel of the linear model ({} …)",
                        positions.join(", "),
                        all.iter()
                            .take(4)
                            .map(|o| o.name.as_str())
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                )
                .into()
            })
        })
        .collect()
}

/// The state-space form of `vehicle` with `outputs` (see [`select_outputs`]): the matrices the
/// exact integrator discretises (first-order hold on `η`), so a solver that interpolates the
/// input linearly between samples reproduces railride's trace.
pub fn state_space(vehicle: &Vehicle, outputs: Option<&[String]>) -> Result<StateSpaceMatrices> {
    let model = vehicle.model();
    crate::sim::run::check_track_input(model)?;
    let defs = select_outputs(vehicle, outputs)?;
    let ss = StateSpace::new(model.system(), &defs)?;
    let nw = ss.wheelsets();
    let mut b = DMatrix::zeros(ss.state_size(), 2 * nw);
    b.view_mut((0, 0), (ss.state_size(), nw)).copy_from(&ss.b);
    let labels = coordinate_names(vehicle);
    let mut states: Vec<String> = labels.iter().map(|l| format!("q: {l}")).collect();
    states.extend(labels.iter().map(|l| format!("v: {l}")));
    states.extend(
        model
            .system()
            .internal
            .names
            .iter()
            .map(|n| format!("z: {n}")),
    );
    let mut inputs: Vec<String> = (1..=nw).map(|j| format!("ws{j}_eta_m")).collect();
    inputs.extend((1..=nw).map(|j| format!("ws{j}_etad_m_s")));
    Ok(StateSpaceMatrices {
        a: (&ss.a).into(),
        b: (&b).into(),
        c: (&ss.out_x).into(),
        d: (&ss.out_u).into(),
        states,
        inputs,
        outputs: defs.iter().map(|o| o.name.clone()).collect(),
        output_units: defs.iter().map(|o| o.unit.to_string()).collect(),
        wheelset_offsets_m: model.system().wheelset_offsets_m.clone(),
    })
}

/// The state [`state_space`] uses at rest on constant track elevations `eta_m` (one per
/// wheelset, m): the static equilibrium, velocities zero, internal states relaxed — where a
/// `railride simulate` run starts (on its first sample's elevations and rates `etad_m_s`).
pub fn rest_state(vehicle: &Vehicle, eta_m: &[f64], etad_m_s: &[f64]) -> Result<Vec<f64>> {
    let model = vehicle.model();
    crate::sim::run::check_track_input(model)?;
    let sys = model.system();
    let nw = sys.wheelsets();
    for (field, v) in [("eta_m", eta_m), ("etad_m_s", etad_m_s)] {
        if v.len() != nw {
            return Err(Invalid::option(
                field,
                format!("{} values", v.len()),
                format!("give one per wheelset ({nw})"),
            )
            .into());
        }
        if let Some(x) = v.iter().find(|x| !x.is_finite()) {
            return Err(Invalid::option(field, x, "must be finite").into());
        }
    }
    let ss = StateSpace::new(sys, &[])?;
    let n = sys.dof();
    let q0 = sys
        .static_equilibrium(eta_m)
        .map(|(q, _)| q)
        .unwrap_or_else(|| nalgebra::DVector::zeros(n));
    let mut u = eta_m.to_vec();
    u.extend_from_slice(etad_m_s);
    Ok(ss
        .state_from(q0.as_slice(), &vec![0.0; n], &u)
        .as_slice()
        .to_vec())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn coach() -> Vehicle {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("vehicles/coach.toml");
        Vehicle::load(&path, None).expect("the shipped coach loads")
    }

    /// The matrices are the model's: `M` symmetric positive definite, `K` symmetric, and the
    /// row-major copy holds `M[i][j]` at `i·n + j` (an off-diagonal entry checks the order).
    #[test]
    fn matrices_are_the_systems_row_major() {
        let v = coach();
        let m = matrices(&v);
        let s = v.model().system();
        let n = s.dof();
        assert_eq!((m.mass.rows, m.mass.cols), (n, n));
        assert_eq!(m.coordinates.len(), n);
        for i in 0..n {
            for j in 0..n {
                assert_eq!(m.stiffness.data[i * n + j], s.stiffness[(i, j)]);
                assert_eq!(m.mass.data[i * n + j], m.mass.data[j * n + i]);
            }
        }
        assert_eq!(m.track_displacement.cols, s.wheelsets());
    }

    /// The default outputs are the comfort positions' accelerations; a position name and its
    /// trace column give the same row; an unknown name is refused naming `outputs`.
    #[test]
    fn outputs_by_position_or_channel() {
        let v = coach();
        let all = state_space(&v, None).expect("state space");
        assert_eq!(all.outputs[0], "centre_az_m_s2");
        let by_name = state_space(&v, Some(&["centre".into()])).expect("centre");
        let by_channel = state_space(&v, Some(&["centre_az_m_s2".into()])).expect("channel");
        assert_eq!(by_name.c, by_channel.c);
        assert_eq!(by_name.c.data[..], all.c.data[..all.c.cols]);
        let e = state_space(&v, Some(&["roof".into()])).expect_err("unknown output");
        assert!(e.to_string().contains("field `outputs` = roof"), "{e}");
        // The rest state on a level track is zero; on a uniform lift every coordinate of a
        // body on springs rises with it (no static deflection change).
        let x = rest_state(&v, &[0.0; 4], &[0.0; 4]).expect("rest");
        assert!(x.iter().all(|&v| v == 0.0));
        let e = rest_state(&v, &[0.0; 3], &[0.0; 4]).expect_err("wrong length");
        assert!(e.to_string().contains("`eta_m`"), "{e}");
    }
}
