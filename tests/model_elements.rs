//! Force elements against closed forms: a mass on a Maxwell element (damper with series
//! stiffness) and on the three-element air spring, their frequency responses against the
//! analytic dynamic stiffness; a two-mass tuned absorber against its closed-form FRF and Den
//! Hartog's fixed points; HHT-α with first-order internal states at second order.

mod common;

use common::steppers::{Kind, Run};
use nalgebra::{Complex, DVector};
use railride::linear::frf::{force_response, track_response};
use railride::model::VehicleModel;
use railride::model::elements::{AirSpring, ForceElement, Indices, Joint, Kelvin, Maxwell, Stamp};
use railride::model::system::{ChannelGroup, Coordinate, LinearSystem, OutputDef, Quantity};

const PI: f64 = std::f64::consts::PI;

/// One mass `m` on `elements` to the moving base (`δ = x − η`).
fn base_mass(m: f64, elements: &[&dyn ForceElement]) -> LinearSystem {
    let nz: usize = elements.iter().map(|e| e.internal_states()).sum();
    let mut st = Stamp::zeros(1, nz, 1);
    st.m[(0, 0)] = m;
    let joint = Joint {
        a: DVector::from_element(1, 1.0),
        a0: DVector::from_element(1, -1.0),
    };
    let mut z0 = 0;
    for e in elements {
        e.stamp(&joint, Indices { z0, q0: 0 }, &mut st);
        z0 += e.internal_states();
    }
    st.into_system(vec![Coordinate::CarbodyBounce], vec![0.0])
}

fn output(sys: &LinearSystem, acceleration: bool) -> OutputDef {
    let mut o = OutputDef::zeros(
        "x".into(),
        ChannelGroup::CarbodyAcceleration,
        "x".into(),
        "m",
        Quantity::Other,
        (sys.dof(), sys.internal_states(), sys.wheelsets()),
    );
    if acceleration {
        o.qdd[0] = 1.0;
    } else {
        o.q[0] = 1.0;
    }
    o
}

fn rel(a: Complex<f64>, b: Complex<f64>) -> f64 {
    (a - b).norm() / b.norm()
}

/// Checks, over 0.1–200 Hz, the element's own `Z(ω)` against `z_exact`, the accelerance of the
/// mass on the element against `−ω²/(Z − ω²m)` and the base transmissibility against
/// `Z/(Z − ω²m)`, all within 1e-6 relative (the solves are exact; rounding is ~1e-13).
fn check_one_mass(element: &dyn ForceElement, m: f64, z_exact: impl Fn(f64) -> Complex<f64>) {
    let sys = base_mass(m, &[element]);
    let acc = output(&sys, true);
    let disp = output(&sys, false);
    let mut worst: f64 = 0.0;
    for i in 0..200 {
        let f = 0.1 * (2000.0f64).powf(i as f64 / 199.0);
        let w = 2.0 * PI * f;
        let z = z_exact(w);
        worst = worst.max(rel(element.dynamic_stiffness(w), z));
        let h = force_response(
            &sys,
            std::slice::from_ref(&acc),
            &DVector::from_element(1, 1.0),
            f,
        )[0];
        worst = worst.max(rel(h, Complex::new(-w * w, 0.0) / (z - w * w * m)));
        let t = track_response(&sys, std::slice::from_ref(&disp), f, 50.0)[0];
        worst = worst.max(rel(t, z / (z - w * w * m)));
    }
    eprintln!("worst relative error {worst:e}");
    assert!(worst < 1e-6, "worst relative error {worst}");
}

/// A mass on a damper with rubber bushes in series: `Z = iωc·k/(k + iωc)` (the massless node
/// between bush and damper is one first-order state, condensed exactly per frequency).
#[test]
fn one_mass_on_maxwell_element_matches_analytic_dynamic_stiffness() {
    let (k, c) = (6.0e6, 4.0e4);
    let e = Maxwell {
        series_stiffness_n_m: k,
        damping_n_s_m: c,
    };
    check_one_mass(&e, 1500.0, |w| {
        let iwc = Complex::new(0.0, w * c);
        iwc * k / (k + iwc)
    });
}

/// A mass on the three-element air spring: `Z = k_a + iωc_o·k_r/(k_r + iωc_o)`.
#[test]
fn one_mass_on_air_spring_matches_analytic_dynamic_stiffness() {
    let (ka, kr, co) = (1.0e6, 0.6e6, 5.0e4);
    let e = AirSpring {
        stiffness_n_m: ka,
        reservoir_stiffness_n_m: kr,
        orifice_damping_n_s_m: co,
    };
    check_one_mass(&e, 17000.0, |w| {
        let iwc = Complex::new(0.0, w * co);
        ka + iwc * kr / (kr + iwc)
    });
}

/// The air spring's limits: static stiffness `k_a`, `k_a + k_r` far above `f_o = k_r/(2πc_o)`.
#[test]
fn air_spring_limits() {
    let e = AirSpring {
        stiffness_n_m: 1.0e6,
        reservoir_stiffness_n_m: 0.6e6,
        orifice_damping_n_s_m: 5.0e4,
    };
    assert!((e.dynamic_stiffness(1e-6).re - 1.0e6).abs() < 1e-3);
    assert!((e.dynamic_stiffness(1e6).re - 1.6e6).abs() / 1.6e6 < 1e-6);
}

/// A primary mass `M` on a spring `K` with a tuned absorber `m` (spring `k`, damper `c`) on it,
/// written as a vehicle file: a rigid body on two ground springs (`K/2` each, symmetric, so a
/// force at the centre excites bounce only) and `[[equipment]]` with one mount at the centre.
/// Compared with the closed form `X/F = (k + iωc − ω²m)/((K − ω²M)(k + iωc − ω²m) − ω²m(k + iωc))`
/// (1e-6), and at Den Hartog's optimal tuning `f = 1/(1+μ)` every damping gives the same
/// `|X/X_st| = sqrt(1 + 2/μ)` at the two fixed points (1e-6).
#[test]
fn tuned_absorber_matches_closed_form_and_den_hartog_fixed_points() {
    let (big_m, big_k, mu): (f64, f64, f64) = (20000.0, 5.0e7, 0.1);
    let m = mu * big_m;
    let wn = (big_k / big_m).sqrt();
    let f_opt = 1.0 / (1.0 + mu);
    let fe_hz = f_opt * wn / (2.0 * PI);
    let zeta_opt = (3.0 * mu / (8.0 * (1.0 + mu).powi(3))).sqrt();
    // Fixed points: g⁴ − 2g²(1 + f² + μf²)/(2 + μ) + 2f²/(2 + μ) = 0 (Den Hartog §3.3).
    let (b, c0) = (
        2.0 * (1.0 + f_opt * f_opt + mu * f_opt * f_opt) / (2.0 + mu),
        2.0 * f_opt * f_opt / (2.0 + mu),
    );
    let disc = (b * b / 4.0 - c0).sqrt();
    let g_fixed = [(b / 2.0 - disc).sqrt(), (b / 2.0 + disc).sqrt()];
    let height = (1.0 + 2.0 / mu).sqrt();
    for zeta in [0.02, zeta_opt, 0.5] {
        let c = 2.0 * zeta * m * 2.0 * PI * fe_hz;
        let text = format!(
            "[carbody]\nrigid = true\nlength_m = 10.0\nmass_kg = {big_m}\npitch_inertia_kg_m2 = 1.0e5\n\
             [[ground_spring]]\nx_m = 2.0\nstiffness_n_m = {}\n[[ground_spring]]\nx_m = 8.0\nstiffness_n_m = {}\n\
             [[equipment]]\nname = \"absorber\"\nx_m = 5.0\nmass_kg = {m}\nmount_tuned_hz = {fe_hz}\nmount_damping_n_s_m = {c}\n",
            big_k / 2.0,
            big_k / 2.0
        );
        let model =
            VehicleModel::from_text(text, std::path::Path::new("absorber.toml"), None).unwrap();
        let force = model.point_force_input(5.0, "x").unwrap();
        let acc = model.acceleration_output(5.0, "x").unwrap();
        let k = m * (2.0 * PI * fe_hz).powi(2);
        let closed = |w: f64| {
            let a = Complex::new(k - w * w * m, w * c);
            let kc = Complex::new(k, w * c);
            a / ((big_k - w * w * big_m) * a - kc * (w * w * m))
        };
        let mut worst: f64 = 0.0;
        for i in 0..300 {
            let f = 0.2 * wn / (2.0 * PI) * (10.0f64).powf(i as f64 / 299.0);
            let w = 2.0 * PI * f;
            let h = force_response(model.system(), std::slice::from_ref(&acc), &force, f)[0];
            worst = worst.max(rel(h, closed(w) * (-w * w)));
        }
        assert!(worst < 1e-6, "ζ = {zeta}: worst {worst}");
        for g in g_fixed {
            let f = g * wn / (2.0 * PI);
            let w = 2.0 * PI * f;
            let h = force_response(model.system(), std::slice::from_ref(&acc), &force, f)[0];
            let ratio = (h / (-w * w)).norm() * big_k;
            eprintln!(
                "ζ = {zeta:.4}: fixed point g = {g:.5}: |X/X_st| = {ratio:.6} (Den Hartog {height:.6})"
            );
            assert!(
                (ratio - height).abs() / height < 1e-6,
                "{ratio} vs {height}"
            );
        }
    }
}

/// HHT-α (α = 0 and 0.1) with a first-order internal state (a mass on a spring ∥ Maxwell
/// damper, smooth base input `η = A(1 − cos ωt)`) converges at second order in displacement:
/// halving the step divides the error against a fine exact reference by 3.5–4.5.
#[test]
fn hht_with_internal_states_is_second_order() {
    let spring = Kelvin {
        stiffness_n_m: 4.0e5,
        damping_n_s_m: 0.0,
        loss_factor: 0.0,
    };
    let damper = Maxwell {
        series_stiffness_n_m: 2.0e6,
        damping_n_s_m: 2.0e4,
    };
    let sys = base_mass(1000.0, &[&spring, &damper]);
    let disp = output(&sys, false);
    let (amp, w) = (1e-3, 2.0 * PI * 4.0);
    let u = |t: f64| [amp * (1.0 - (w * t).cos()), amp * w * (w * t).sin()];
    let t_end = 1.0;
    let run = |kind: Kind, dt: f64| -> Vec<f64> {
        let mut integ = Run::new(kind, &sys, std::slice::from_ref(&disp), dt);
        integ.set_state(&[0.0], &[0.0], &u(0.0));
        let steps = (t_end / dt).round() as usize;
        let mut y = [0.0];
        let mut out = Vec::new();
        for k in 1..=steps {
            integ.step(&u(k as f64 * dt));
            integ.outputs(&mut y);
            out.push(y[0]);
        }
        out
    };
    let fine = 2e-3 / 64.0;
    let reference = run(Kind::Dense, fine);
    for alpha in [0.0, 0.1] {
        let errors: Vec<f64> = [2e-3, 1e-3, 5e-4]
            .iter()
            .map(|&dt| {
                let y = run(Kind::Newmark { alpha }, dt);
                let stride = (dt / fine).round() as usize;
                y.iter()
                    .enumerate()
                    .map(|(k, v)| (v - reference[(k + 1) * stride - 1]).abs())
                    .fold(0.0, f64::max)
            })
            .collect();
        eprintln!("α = {alpha}: errors at 2, 1, 0.5 ms: {errors:?}");
        for pair in errors.windows(2) {
            let ratio = pair[0] / pair[1];
            assert!(
                (3.5..4.5).contains(&ratio),
                "α = {alpha}: ratio {ratio} {errors:?}"
            );
        }
    }
}
