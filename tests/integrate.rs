//! Time integrators against closed forms and against each other, run on the steppers the
//! simulator ships (the exact block form in modal and dense coordinates, the non-linear form
//! with its element inactive, HHT-α) and on the plain dense oracle of `common::steppers`.

mod common;

use common::steppers::{Kind, Run, energy, state_outputs};
use nalgebra::{Complex, DMatrix, DVector};
use railride::model::system::LinearSystem;

/// Complex steady-state response `X` of the coordinates to `η = Re(e^{iωt})`.
fn steady_state(sys: &LinearSystem, omega: f64) -> DVector<Complex<f64>> {
    let i = Complex::new(0.0, 1.0);
    let n = sys.dof();
    let dyn_m = DMatrix::from_fn(n, n, |r, c| {
        Complex::new(
            sys.stiffness[(r, c)] - omega * omega * sys.mass[(r, c)],
            0.0,
        ) + i * omega * sys.damping[(r, c)]
    });
    let f = DVector::from_fn(n, |r, _| {
        Complex::new(sys.track_displacement[(r, 0)], 0.0) + i * omega * sys.track_velocity[(r, 0)]
    });
    dyn_m.lu().solve(&f).expect("regular dynamic stiffness")
}

/// Runs `steps` steps of a harmonic track `η = A cos(ωt)` from the exact steady state and
/// returns the largest deviation of the body acceleration from `Re(-ω² X A e^{iωt})`, relative
/// to its amplitude.
fn harmonic_error(kind: Kind, sys: &LinearSystem, f_hz: f64, dt: f64, steps: usize) -> f64 {
    harmonic_error_of(kind, sys, f_hz, dt, steps, true)
}

/// As [`harmonic_error`], for the body acceleration (`acceleration`) or displacement.
fn harmonic_error_of(
    kind: Kind,
    sys: &LinearSystem,
    f_hz: f64,
    dt: f64,
    steps: usize,
    acceleration: bool,
) -> f64 {
    let omega = 2.0 * std::f64::consts::PI * f_hz;
    let amp = 1e-3;
    let x = steady_state(sys, omega);
    let outputs = if acceleration {
        vec![common::accel_output(sys, 0)]
    } else {
        vec![common::disp_output(sys, 0)]
    };
    // Acceleration is −ω² times displacement.
    let gain = if acceleration { -omega * omega } else { 1.0 };
    let mut integ = Run::new(kind, sys, &outputs, dt);
    let u_at = |t: f64| [amp * (omega * t).cos(), -amp * omega * (omega * t).sin()];
    let q0: Vec<f64> = x.iter().map(|c| amp * c.re).collect();
    let qd0: Vec<f64> = x.iter().map(|c| amp * (-omega * c.im)).collect();
    integ.set_state(&q0, &qd0, &u_at(0.0));
    let expected_amp = gain.abs() * x[0].norm() * amp;
    let mut worst: f64 = 0.0;
    let mut y = [0.0];
    for k in 1..=steps {
        let t = k as f64 * dt;
        integ.step(&u_at(t));
        integ.outputs(&mut y);
        let expected = (gain * amp * x[0] * Complex::new(0.0, omega * t).exp()).re;
        worst = worst.max((y[0] - expected).abs() / expected_amp);
    }
    worst
}

/// Harmonic steady state: the exact integrator reproduces the closed-form frequency response
/// of a base-excited oscillator in amplitude and phase. Tolerance 0.5 % (the issue's): the only
/// approximation is the first-order hold on a sinusoidal input, whose interpolation error is
/// about (ωΔt)²/8 = 5·10⁻⁴ at 10 Hz and 1 kHz.
#[test]
fn exact_matches_harmonic_steady_state() {
    let sys = common::base_oscillator(1000.0, 2.0e3, 4.0e6); // f0 ≈ 10 Hz, ζ ≈ 1.6 %
    let car = common::quarter_car(400.0, 2.0e4, 1.5e3, 40.0, 2.0e5, 0.0);
    for kind in Kind::EXACT {
        for f in [1.0, 5.0, 10.07, 20.0] {
            let err = harmonic_error(kind, &sys, f, 1e-3, 3000);
            eprintln!("{kind:?}, oscillator, {f} Hz: relative error {err:.2e}");
            assert!(err < 5e-3, "{kind:?}, f = {f} Hz: relative error {err}");
        }
        for f in [1.1, 3.0, 11.5] {
            let err = harmonic_error(kind, &car, f, 1e-3, 3000);
            eprintln!("{kind:?}, quarter car, {f} Hz: relative error {err:.2e}");
            assert!(
                err < 5e-3,
                "{kind:?}, quarter car, f = {f} Hz: relative error {err}"
            );
        }
    }
}

/// The first-order-hold discretisation is exact for an input linear in time: a ramp of the
/// track under a static spring gives exactly the ramp response computed at a quarter of the
/// step, on every exact stepper; and the shipped ones give the oracle's numbers.
#[test]
fn exact_is_step_independent_for_piecewise_linear_input() {
    let sys = common::quarter_car(400.0, 2.0e4, 1.5e3, 40.0, 2.0e5, 3.0e2);
    let outputs = vec![common::disp_output(&sys, 0)];
    let oracle = ramp(Kind::Oracle, &sys, &outputs);
    for kind in Kind::EXACT {
        let (coarse, fine) = ramp(kind, &sys, &outputs);
        // Both are exact for a ramp; they differ only by round-off.
        assert!(
            (coarse - fine).abs() < 1e-12 * fine.abs().max(1e-6),
            "{kind:?}: {coarse} vs {fine}"
        );
        // The same discretisation as the oracle's, in other coordinates or summation order.
        assert!(
            (coarse - oracle.0).abs() < 1e-12 * oracle.0.abs().max(1e-6),
            "{kind:?}: {coarse} vs the oracle's {}",
            oracle.0
        );
    }
}

/// The displacement after a 2-s ramp at steps 10 ms and 2.5 ms.
fn ramp(
    kind: Kind,
    sys: &LinearSystem,
    outputs: &[railride::model::system::OutputDef],
) -> (f64, f64) {
    let run = |dt: f64, t_end: f64| {
        let mut integ = Run::new(kind, sys, outputs, dt);
        integ.set_state(&[0.0, 0.0], &[0.0, 0.0], &[0.0, 0.01]);
        let steps = (t_end / dt).round() as usize;
        for k in 1..=steps {
            let t = k as f64 * dt;
            integ.step(&[0.01 * t, 0.01]);
        }
        let mut y = [0.0];
        integ.outputs(&mut y);
        y[0]
    };
    (run(0.01, 2.0), run(0.0025, 2.0))
}

/// Exact and Newmark agree on a linear model, and Newmark's error falls at second order with
/// the step: halving Δt divides the error by ≈ 4 (accepted 3.5–4.5, the asymptotic range).
#[test]
fn newmark_converges_to_exact_at_second_order() {
    let sys = common::quarter_car(400.0, 2.0e4, 1.5e3, 40.0, 2.0e5, 1.0e2);
    let newmark = Kind::Newmark { alpha: 0.0 };
    let f = 3.0;
    let errors: Vec<f64> = [2e-3, 1e-3, 5e-4]
        .iter()
        .map(|&dt| harmonic_error(newmark, &sys, f, dt, (2.0 / dt) as usize))
        .collect();
    eprintln!("newmark errors at 2, 1, 0.5 ms: {errors:?}");
    for w in errors.windows(2) {
        let ratio = w[0] / w[1];
        assert!(
            (3.5..4.5).contains(&ratio),
            "error ratio {ratio} ({errors:?})"
        );
    }
    // At 1 kHz both are within 0.5 % of the closed form at 3 Hz, so they agree with each other.
    assert!(errors[1] < 5e-3, "{errors:?}");
    for kind in Kind::EXACT {
        let exact = harmonic_error(kind, &sys, f, 1e-3, 2000);
        assert!(exact < 5e-3, "{kind:?} {exact}");
    }
}

/// HHT-α with α > 0 keeps second-order displacements (error ratio ≈ 4 on halving the step);
/// its accelerations, which satisfy equilibrium at `t_{k+1−α}`, are first order (ratio ≈ 2),
/// as Hilber, Hughes and Taylor state.
#[test]
fn hht_alpha_is_second_order_in_displacement() {
    let sys = common::base_oscillator(1000.0, 2.0e3, 4.0e6);
    let hht = Kind::Newmark { alpha: 0.1 };
    let e1 = harmonic_error_of(hht, &sys, 2.0, 1e-3, 2000, false);
    let e2 = harmonic_error_of(hht, &sys, 2.0, 5e-4, 4000, false);
    let ratio = e1 / e2;
    assert!((3.5..4.5).contains(&ratio), "ratio {ratio}: {e1} {e2}");
}

/// Passivity: in free decay from any initial state the mechanical energy
/// `½ q̇ᵀMq̇ + ½ qᵀKq` never increases, for every stepper.
#[test]
fn free_decay_never_gains_energy() {
    let sys = common::quarter_car(400.0, 2.0e4, 1.5e3, 40.0, 2.0e5, 50.0);
    let outputs = state_outputs(&sys);
    let kinds = Kind::EXACT
        .into_iter()
        .chain([Kind::Newmark { alpha: 0.0 }]);
    for kind in kinds {
        let mut integ = Run::new(kind, &sys, &outputs, 1e-3);
        let rest = [0.0, 0.0];
        integ.set_state(&[0.01, -0.002], &[0.0, 0.3], &rest);
        let mut y = vec![0.0; outputs.len()];
        integ.observe(&rest, &mut y);
        let mut last = energy(&sys, &y);
        let start = last;
        assert!(start > 0.0, "{kind:?}");
        for _ in 0..5000 {
            integ.step(&rest);
            integ.outputs(&mut y);
            let e = energy(&sys, &y);
            assert!(
                e <= last * (1.0 + 1e-12),
                "{kind:?}: energy rose {last} → {e}"
            );
            last = e;
        }
        assert!(
            last < 0.5 * start,
            "{kind:?}: damped system must lose energy"
        );
    }
}

proptest::proptest! {
    /// Passivity for random positive damping and stiffness: the shipped exact steppers never
    /// gain energy in free decay.
    #[test]
    fn exact_free_decay_is_passive(k1 in 1e3f64..1e6, c1 in 0.0f64..1e4, k2 in 1e4f64..1e7, c2 in 0.0f64..1e3) {
        let sys = common::quarter_car(300.0, k1, c1, 30.0, k2, c2);
        let outputs = state_outputs(&sys);
        for kind in [Kind::Modal, Kind::Dense, Kind::Nonlinear] {
            let mut integ = Run::new(kind, &sys, &outputs, 1e-3);
            let rest = [0.0, 0.0];
            integ.set_state(&[0.01, 0.0], &[0.0, -0.1], &rest);
            let mut y = vec![0.0; outputs.len()];
            integ.observe(&rest, &mut y);
            let mut last = energy(&sys, &y);
            for _ in 0..500 {
                integ.step(&rest);
                integ.outputs(&mut y);
                let e = energy(&sys, &y);
                proptest::prop_assert!(e <= last * (1.0 + 1e-10) + 1e-18, "{:?}", kind);
                last = e;
            }
        }
    }
}
