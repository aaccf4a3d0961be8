//! Non-linear elements in the time domain against closed forms: a mass dropped on a bump stop
//! (contact time π·sqrt(m/k), rebound speed equal to the impact speed, energy kept), a mass
//! driven through a blow-off damper (the force–velocity loop follows the table, rigid and on
//! bushes), and the order of convergence in Δt (2 for the curve and for the stop).

use nalgebra::DVector;
use railride::integrate::block::BLOCK_STEPS as L;
use railride::integrate::nonlinear::{NonlinearForm, NonlinearWorkspace};
use railride::integrate::state_space::StateSpace;
use railride::model::assembly::NonlinearPlaced;
use railride::model::elements::{
    BumpStop, DamperCurve, ForceElement, Indices, Joint, Kelvin, Maxwell, Nonlinear, Stamp,
};
use railride::model::system::{Coordinate, LinearSystem};

const PI: f64 = std::f64::consts::PI;

fn joint() -> Joint {
    Joint {
        a: DVector::from_element(1, 1.0),
        a0: DVector::from_element(1, -1.0),
    }
}

/// One mass `m` on linear `elements` to the moving base (`δ = x − η`).
fn base_mass(m: f64, elements: &[&dyn ForceElement]) -> LinearSystem {
    let nz: usize = elements.iter().map(|e| e.internal_states()).sum();
    let mut st = Stamp::zeros(1, nz, 1);
    st.m[(0, 0)] = m;
    let mut z0 = 0;
    for e in elements {
        e.stamp(&joint(), Indices { z0, q0: 0 }, &mut st);
        z0 += e.internal_states();
    }
    st.into_system(vec![Coordinate::CarbodyBounce], vec![0.0])
}

fn placed(law: Nonlinear) -> NonlinearPlaced {
    NonlinearPlaced {
        name: "element".into(),
        law,
        joint: joint(),
        force_output: None,
    }
}

struct Sdof {
    form: NonlinearForm,
    ws: NonlinearWorkspace,
    eta: Vec<f64>,
    etad: Vec<f64>,
}

impl Sdof {
    fn new(sys: &LinearSystem, laws: Vec<Nonlinear>, dt: f64, x0: &[f64]) -> Sdof {
        Self::with_input(sys, laws, dt, x0, &[0.0, 0.0])
    }

    /// With the base input `u0 = [η, η̇]` at the start.
    fn with_input(
        sys: &LinearSystem,
        laws: Vec<Nonlinear>,
        dt: f64,
        x0: &[f64],
        u0: &[f64],
    ) -> Sdof {
        let ss = StateSpace::new(sys, &[]).unwrap();
        let elements: Vec<NonlinearPlaced> = laws.into_iter().map(placed).collect();
        let form = NonlinearForm::new(sys, &ss, &[], &elements, dt).unwrap();
        let mut ws = form.workspace();
        form.set_state(&mut ws, x0, u0);
        Sdof {
            form,
            ws,
            eta: vec![0.0; L],
            etad: vec![0.0; L],
        }
    }

    /// One step to the base input (η, η̇); returns element 0's (force, deflection, flag).
    fn step(&mut self, eta: f64, etad: f64) -> [f64; 3] {
        self.eta[0] = eta;
        self.etad[0] = etad;
        self.form
            .advance(&mut self.ws, &self.eta, &self.etad, 1, &[0, 1, 2]);
        [
            self.ws.output(0)[0],
            self.ws.output(1)[0],
            self.ws.output(2)[0],
        ]
    }

    fn state(&self) -> Vec<f64> {
        self.ws.state().to_vec()
    }
}

/// A free mass (no spring) falling at v₀ onto an undamped stop: it closes after travelling the
/// clearance, stays in contact for half a period π·sqrt(m/k), and leaves at v₀ upwards; the
/// energy ½mv² + ½k·p² stays at ½mv₀². Tolerances: contact instants from linear interpolation
/// of the sampled deflection (error O(Δt²) ≈ 1e-9 s at Δt = T/2000), energy 1e-6 relative as
/// asked (the crossing hold keeps the impulse and its moment, so the kink costs O(Δt³)).
#[test]
fn mass_dropped_on_bump_stop() {
    let (m, k, c, v0) = (1000.0, 1.0e6, 0.01, 1.0);
    let stop = BumpStop {
        clearance_m: c,
        stiffness_n_m: k,
        progressive_n_m3: 0.0,
        damping_n_s_m: 0.0,
        rebound_clearance_m: None,
    };
    let t_contact = PI * (m / k).sqrt();
    let dt = t_contact / 1999.0; // not a divisor of the event times
    let sys = base_mass(m, &[]);
    let mut s = Sdof::new(&sys, vec![Nonlinear::BumpStop(stop)], dt, &[0.0, -v0]);
    let e0 = 0.5 * m * v0 * v0;
    let mut prev_d = 0.0;
    let mut crossings = Vec::new();
    let mut worst_energy: f64 = 0.0;
    let n = ((c / v0 + t_contact + 0.02) / dt) as usize;
    for i in 1..=n {
        let [_, d, _] = s.step(0.0, 0.0);
        let x = s.state();
        let energy = 0.5 * m * x[1] * x[1] + stop.energy(d);
        worst_energy = worst_energy.max((energy - e0).abs() / e0);
        // Crossings of δ = −c.
        if (prev_d + c) * (d + c) < 0.0 {
            let frac = (prev_d + c) / (prev_d - d);
            crossings.push((i as f64 - 1.0 + frac) * dt);
        }
        prev_d = d;
    }
    let x = s.state();
    assert_eq!(crossings.len(), 2, "one contact: {crossings:?}");
    let closes = c / v0;
    let dur = crossings[1] - crossings[0];
    println!(
        "closes at {:.9} s (exact {closes:.9}), contact {:.9} s (exact {t_contact:.9}), rebound {:.9} m/s, energy {worst_energy:.2e}",
        crossings[0], dur, x[1]
    );
    assert!((crossings[0] - closes).abs() < 1e-6 * closes);
    assert!(
        (dur - t_contact).abs() < 1e-6 * t_contact,
        "contact time {dur}"
    );
    assert!((x[1] - v0).abs() < 1e-6 * v0, "rebound speed {}", x[1]);
    assert!(worst_energy < 1e-6, "energy error {worst_energy:e}");
    assert_eq!(s.ws.stats().elements[0].contacts, 1);
    assert_eq!(s.ws.stats().unconverged_steps, 0);
}

/// The same drop with damping: the stop never pulls (force ≥ 0 in compression throughout) and
/// the rebound is slower than the impact (energy lost, none created).
#[test]
fn damped_stop_never_pulls_and_dissipates() {
    let (m, v0) = (1000.0, 1.0);
    let stop = BumpStop {
        clearance_m: 0.0,
        stiffness_n_m: 1.0e6,
        progressive_n_m3: 1.0e10,
        damping_n_s_m: 2.0e4,
        rebound_clearance_m: None,
    };
    let dt = 1e-5;
    let sys = base_mass(m, &[]);
    let mut s = Sdof::new(&sys, vec![Nonlinear::BumpStop(stop)], dt, &[0.0, -v0]);
    for _ in 0..30_000 {
        let [f, _, _] = s.step(0.0, 0.0);
        // Compression force in the element convention is ≤ 0 (pushes the mass up).
        assert!(f <= 0.0, "the stop pulled: F = {f}");
    }
    let v = s.state()[1];
    assert!(v > 0.0 && v < v0, "rebound {v}");
}

/// The blow-off curve of the shipped variant (40 kN·s/m to 0.1 m/s, then 10 kN·s/m).
fn blow_off() -> DamperCurve {
    DamperCurve::from_table(&[0.0, 0.1, 0.5], &[0.0, 4000.0, 8000.0]).unwrap()
}

/// A heavy mass on a blow-off damper, the base moved harmonically (2 Hz, 20 mm: up to
/// 0.25 m/s, past the knee): the damper force against the stroke velocity (central difference
/// of the sampled deflection, error O(Δt²)) lies on the table to 1e-6 of the largest force, and
/// both branches past the knee are visited.
#[test]
fn blow_off_damper_loop_follows_the_table() {
    let curve = blow_off();
    let c0 = curve.slope_at_zero();
    assert_eq!(c0, 40_000.0);
    let (a, w) = (0.02, 2.0 * PI * 2.0);
    let dt = 1e-4;
    let lin = Kelvin {
        stiffness_n_m: 0.0,
        damping_n_s_m: c0,
        loss_factor: 0.0,
    };
    let sys = base_mass(1.0e7, &[&lin]);
    let law = Nonlinear::DamperCurve {
        curve: curve.clone(),
        c0,
        series: None,
    };
    let mut s = Sdof::with_input(&sys, vec![law], dt, &[0.0, 0.0], &[0.0, a * w]);
    let mut trace = Vec::new();
    for i in 1..=10_000 {
        let t = i as f64 * dt;
        trace.push(s.step(a * (w * t).sin(), a * w * (w * t).cos()));
    }
    let fmax = trace.iter().fold(0.0_f64, |m, r| m.max(r[0].abs()));
    let mut worst: f64 = 0.0;
    let (mut past_up, mut past_down) = (false, false);
    for i in 1..trace.len() - 1 {
        let v = (trace[i + 1][1] - trace[i - 1][1]) / (2.0 * dt);
        worst = worst.max((trace[i][0] - curve.force(v).0).abs() / fmax);
        past_up |= v > 0.15;
        past_down |= v < -0.15;
    }
    println!("rigid: largest force {fmax:.1} N, off the table by {worst:.2e}");
    assert!(past_up && past_down);
    assert!(worst < 1e-6, "off the table by {worst:e}");
}

/// The same with the damper on bushes (Maxwell, k_d = 2 MN/m): the curve is the dashpot's law,
/// so the bush force k_d·(δ − s) equals F(ṡ), ṡ the central difference of the stroke state
/// (its error Δt²/6·s⃛ with the stroke's time constant c/k_d = 5 ms past the knee is ≈ 1e-4 of
/// the largest force at Δt = 0.1 ms; samples whose stencil straddles the knee are left out).
#[test]
fn blow_off_damper_on_bushes_follows_the_table() {
    let curve = blow_off();
    let c0 = curve.slope_at_zero();
    let kd = 2.0e6;
    let (a, w) = (0.02, 2.0 * PI * 2.0);
    let dt = 1e-4;
    let lin = Maxwell {
        series_stiffness_n_m: kd,
        damping_n_s_m: c0,
    };
    let sys = base_mass(1.0e7, &[&lin]);
    let law = Nonlinear::DamperCurve {
        curve: curve.clone(),
        c0,
        series: Some((0, kd)),
    };
    let mut s = Sdof::with_input(&sys, vec![law], dt, &[0.0, 0.0, 0.0], &[0.0, a * w]);
    let mut rows = Vec::new();
    for i in 1..=10_000 {
        let t = i as f64 * dt;
        let eta = a * (w * t).sin();
        let [f, d, knee] = s.step(eta, a * w * (w * t).cos());
        let x = s.state();
        rows.push((f, d, x[2], knee));
    }
    let fmax = rows.iter().fold(0.0_f64, |m, r| m.max(r.0.abs()));
    let mut worst: f64 = 0.0;
    let mut worst_bush: f64 = 0.0;
    for i in 1..rows.len() - 1 {
        let sdot = (rows[i + 1].2 - rows[i - 1].2) / (2.0 * dt);
        // The stroke's acceleration jumps at the knee (the slope changes 4×): a central
        // difference straddling it is off by O(Δt·jump); those few samples are left out.
        if rows[i - 1].3 != rows[i + 1].3 {
            continue;
        }
        let bush = kd * (rows[i].1 - rows[i].2);
        worst = worst.max((bush - curve.force(sdot).0).abs() / fmax);
        worst_bush = worst_bush.max((bush - rows[i].0).abs() / fmax);
    }
    println!(
        "bushes: largest force {fmax:.1} N, off the table by {worst:.2e}, bush vs dashpot {worst_bush:.2e}"
    );
    assert!(fmax > 5000.0, "past the knee");
    assert!(worst < 1e-4, "off the table by {worst:e}");
    assert!(
        worst_bush < 1e-9,
        "bush force differs from the dashpot's: {worst_bush:e}"
    );
}

/// Order of convergence in Δt: the state at t = 0.4 s for Δt … Δt/8 against Δt/128 (least-
/// squares slope of log error on log Δt), for a mass on a spring with the base moved
/// harmonically through: a one-slope curve (the linear part alone), the blow-off curve, a mild
/// knee, a smooth cubic spring (a stop with zero clearances both ways) and a progressive stop
/// with clearances. Expected 2: the force input is trapezoidal over an exact linear step, and
/// the knees and contacts are crossed a finite number of times, each costing O(Δt²) at most
/// (the local error at a kink depends on where in the step it falls, so the slope is fitted
/// over four levels); accepted 1.8–2.6.
#[test]
fn second_order_in_dt() {
    let cases: Vec<(&str, Vec<Nonlinear>, f64)> = vec![
        (
            "linear",
            vec![Nonlinear::DamperCurve {
                curve: DamperCurve::from_table(&[0.0, 1.0], &[0.0, 40_000.0]).unwrap(),
                c0: 40_000.0,
                series: None,
            }],
            40_000.0,
        ),
        (
            "curve",
            vec![Nonlinear::DamperCurve {
                curve: blow_off(),
                c0: 40_000.0,
                series: None,
            }],
            40_000.0,
        ),
        (
            "farknee",
            vec![Nonlinear::DamperCurve {
                curve: DamperCurve::from_table(&[0.0, 10.0, 50.0], &[0.0, 400000.0, 800000.0])
                    .unwrap(),
                c0: 40_000.0,
                series: None,
            }],
            40_000.0,
        ),
        (
            "mildknee",
            vec![Nonlinear::DamperCurve {
                curve: DamperCurve::from_table(&[0.0, 0.1, 0.5], &[0.0, 4000.0, 19000.0]).unwrap(),
                c0: 40_000.0,
                series: None,
            }],
            40_000.0,
        ),
        (
            "cubic",
            vec![Nonlinear::BumpStop(BumpStop {
                clearance_m: 0.0,
                stiffness_n_m: 2.0e5,
                progressive_n_m3: 5.0e9,
                damping_n_s_m: 0.0,
                rebound_clearance_m: Some(0.0),
            })],
            2_000.0,
        ),
        (
            "stop",
            vec![Nonlinear::BumpStop(BumpStop {
                clearance_m: 0.005,
                stiffness_n_m: 2.0e6,
                progressive_n_m3: 5.0e9,
                damping_n_s_m: 0.0,
                rebound_clearance_m: Some(0.008),
            })],
            2_000.0,
        ),
    ];
    let mut orders = Vec::new();
    for (name, laws, c_lin) in cases {
        let lin = Kelvin {
            stiffness_n_m: 4.0e5,
            damping_n_s_m: c_lin,
            loss_factor: 0.0,
        };
        let sys = base_mass(1000.0, &[&lin]);
        let run = |dt: f64| -> Vec<f64> {
            let (a, w) = (0.05, 2.0 * PI * 3.0);
            let mut s = Sdof::with_input(&sys, laws.clone(), dt, &[0.0, 0.0], &[0.0, a * w]);
            let n = (0.4 / dt).round() as usize;
            for i in 1..=n {
                let t = i as f64 * dt;
                s.step(a * (w * t).sin(), a * w * (w * t).cos());
            }
            s.state()
        };
        let dt = 1e-3;
        let reference = run(dt / 128.0);
        let err = |x: Vec<f64>| {
            ((x[0] - reference[0]) / reference[0].abs().max(1e-3)).abs()
                + ((x[1] - reference[1]) / reference[1].abs().max(1e-2)).abs()
        };
        let hs = [1.0, 2.0, 4.0, 8.0];
        let e: Vec<f64> = hs.iter().map(|h| err(run(dt / h))).collect();
        // Least-squares slope of log e against log h (h the refinement).
        let xs: Vec<f64> = hs.iter().map(|h: &f64| h.ln()).collect();
        let ys: Vec<f64> = e.iter().map(|v| v.ln()).collect();
        let (mx, my) = (xs.iter().sum::<f64>() / 4.0, ys.iter().sum::<f64>() / 4.0);
        let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
        let sxx: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
        let p = -sxy / sxx;
        println!("{name}: errors {e:?}, fitted order {p:.2}");
        orders.push((name, p));
    }
    for (name, p) in orders {
        assert!((1.8..2.6).contains(&p), "{name}: order {p}");
    }
}

/// No chatter and no energy created at the clearance edge: a mass on a spring whose free
/// oscillation just grazes an undamped stop (amplitude 1 µm past the clearance) for 200
/// periods. The energy ½mv² + ½kx² + the stop's stays within 1e-6 of the start (it cannot
/// grow), each touch is one contact (no open/closed alternation within a touch), and Newton
/// needs at most a few iterations.
#[test]
fn grazing_contact_does_not_chatter() {
    let (m, k) = (1000.0, 1.0e6);
    let c = 0.01;
    let amplitude = c + 1e-6;
    let spring = Kelvin {
        stiffness_n_m: k,
        damping_n_s_m: 0.0,
        loss_factor: 0.0,
    };
    let stop = BumpStop {
        clearance_m: c,
        stiffness_n_m: 5.0e6,
        progressive_n_m3: 0.0,
        damping_n_s_m: 0.0,
        rebound_clearance_m: None,
    };
    let w = (k / m).sqrt();
    let period = 2.0 * PI / w;
    let dt = period / 400.0;
    let sys = base_mass(m, &[&spring]);
    // Start at the top of the oscillation: it reaches −amplitude half a period later.
    let mut s = Sdof::new(&sys, vec![Nonlinear::BumpStop(stop)], dt, &[amplitude, 0.0]);
    let e0 = 0.5 * k * amplitude * amplitude;
    let mut worst: f64 = 0.0;
    let periods = 200;
    for _ in 0..periods * 400 {
        let [_, d, _] = s.step(0.0, 0.0);
        let x = s.state();
        let e = 0.5 * m * x[1] * x[1] + 0.5 * k * x[0] * x[0] + stop.energy(d);
        worst = worst.max((e - e0) / e0);
    }
    let st = s.ws.stats();
    println!(
        "grazing: {} contacts in {periods} periods, energy change {worst:.2e}, iterations ≤ {}",
        st.elements[0].contacts, st.max_iterations
    );
    assert!(worst < 1e-6, "energy grew by {worst:e}");
    assert!(
        st.elements[0].contacts <= periods as u64,
        "chatter: {} contacts",
        st.elements[0].contacts
    );
    assert!(
        st.elements[0].contacts >= (periods as u64) / 2,
        "the stop is touched"
    );
    assert!(st.max_iterations <= 4);
    assert_eq!(st.unconverged_steps, 0);
}

/// Order in Δt through a damped contact: a free mass dropped on a damped progressive stop; the
/// rebound velocity after the contact for Δt … Δt/8 against Δt/128 (fitted slope). The force
/// jumps to c_d·ṗ at the closing; the crossing hold carries that jump as a step from the
/// crossing instant, so the order stays near 2; accepted 1.7–2.6.
#[test]
fn damped_contact_order_in_dt() {
    let (m, v0) = (1000.0, 1.0);
    let stop = BumpStop {
        clearance_m: 0.01,
        stiffness_n_m: 1.0e6,
        progressive_n_m3: 1.0e9,
        damping_n_s_m: 1.0e4,
        rebound_clearance_m: None,
    };
    let sys = base_mass(m, &[]);
    let run = |dt: f64| {
        let mut s = Sdof::new(&sys, vec![Nonlinear::BumpStop(stop)], dt, &[0.0, -v0]);
        let n = (0.2 / dt).round() as usize;
        for _ in 0..n {
            s.step(0.0, 0.0);
        }
        s.state()[1]
    };
    let dt = 1.0 / 1024.0;
    let reference = run(dt / 128.0);
    let hs = [1.0, 2.0, 4.0, 8.0];
    let e: Vec<f64> = hs.iter().map(|h| (run(dt / h) - reference).abs()).collect();
    let xs: Vec<f64> = hs.iter().map(|h: &f64| h.ln()).collect();
    let ys: Vec<f64> = e.iter().map(|v| v.ln()).collect();
    let (mx, my) = (xs.iter().sum::<f64>() / 4.0, ys.iter().sum::<f64>() / 4.0);
    let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
    let p = -sxy / sxx;
    println!("damped contact: rebound {reference:.6} m/s, errors {e:?}, fitted order {p:.2}");
    assert!((1.7..2.6).contains(&p), "order {p}");
}

/// The step limit of a stiff stop (`MAX_CONTACT_OMEGA_DT`, derived in
/// `integrate/nonlinear/form.rs`): just inside it (`ω_c·Δt` at 0.95 of the limit) a free mass
/// dropped on an undamped stop stays in contact π·sqrt(m/k) within 1 % (the scheme's
/// contact-frequency error is `Ω²/24`, 0.90 % there; checked against that prediction to 20 %
/// of itself, the crossing instants' interpolation adding O(Ω²) at the ends), and leaves at
/// the impact speed within 1 %; just outside (1.05) the form is refused, naming the element,
/// its stiffness, the sample rate and the limits to change to.
#[test]
fn stiff_stop_step_limit() {
    use railride::integrate::nonlinear::MAX_CONTACT_OMEGA_DT;
    let (m, dt, c, v0) = (3200.0, 1.0e-3, 1.0e-3, 0.1);
    let stop = |k: f64| BumpStop {
        clearance_m: c,
        stiffness_n_m: k,
        progressive_n_m3: 0.0,
        damping_n_s_m: 0.0,
        rebound_clearance_m: None,
    };
    let k_at = |ratio: f64| (ratio * MAX_CONTACT_OMEGA_DT / dt).powi(2) * m;
    let sys = base_mass(m, &[]);
    let k = k_at(0.95);
    let omega_dt = (k / m).sqrt() * dt;
    let t_contact = PI * (m / k).sqrt();
    let mut s = Sdof::new(&sys, vec![Nonlinear::BumpStop(stop(k))], dt, &[0.0, -v0]);
    let mut prev_d = 0.0;
    let mut crossings = Vec::new();
    let n = ((c / v0 + t_contact) / dt) as usize + 40;
    for i in 1..=n {
        let [_, d, _] = s.step(0.0, 0.0);
        if (prev_d + c) * (d + c) < 0.0 {
            let frac = (prev_d + c) / (prev_d - d);
            crossings.push((i as f64 - 1.0 + frac) * dt);
        }
        prev_d = d;
    }
    assert_eq!(crossings.len(), 2, "one contact: {crossings:?}");
    let error = (crossings[1] - crossings[0]) / t_contact - 1.0;
    let predicted = omega_dt * omega_dt / 24.0;
    let rebound = s.state()[1];
    println!(
        "ω_c·Δt = {omega_dt:.4}: contact time error {error:.4e} (predicted Ω²/24 = {predicted:.4e}), rebound {rebound:.6} m/s for {v0}"
    );
    assert!(error.abs() < 0.01, "contact time error {error}");
    assert!((error - predicted).abs() < 0.2 * predicted);
    assert!((rebound - v0).abs() < 0.01 * v0, "rebound {rebound}");

    let ss = StateSpace::new(&sys, &[]).unwrap();
    let k = k_at(1.05);
    let placed = vec![NonlinearPlaced {
        name: "secondary-front-bump-stop".into(),
        ..placed(Nonlinear::BumpStop(stop(k)))
    }];
    let err = NonlinearForm::new(&sys, &ss, &[], &placed, dt)
        .unwrap_err()
        .to_string();
    println!("{err}");
    for part in [
        "sample_rate_hz",
        "1000 Hz",
        "secondary-front-bump-stop",
        "stiffness_n_m",
        "raise the sample rate to at least 1050 Hz",
        &format!("at most {:.3e} N/m", k_at(1.0)),
    ] {
        assert!(err.contains(part), "{part:?} not in {err}");
    }
}
