//! Assembled system against closed forms: rigid beam on springs (bounce and pitch), one- and
//! two-DOF oscillators' frequency responses and peaks, hysteretic damping in both domains,
//! quasi-static track response.

use std::path::Path;

use nalgebra::{Complex, Matrix2, Vector2};
use railride::linear::frf;
use railride::model::VehicleModel;

fn model(text: &str) -> VehicleModel {
    VehicleModel::from_text(text.to_string(), Path::new("test.toml"), None).unwrap()
}

const M: f64 = 1000.0;
const J: f64 = 8000.0;
const K: f64 = 1.0e5;

/// A rigid 10 m body (1000 kg, 8000 kg·m²) on two ground springs at `x1`, `x2` (`extra` is added
/// to each spring's table).
fn rigid_on_springs(x1: f64, k1: f64, x2: f64, k2: f64, extra: &str) -> String {
    format!(
        "[carbody]\nrigid = true\nlength_m = 10.0\nmass_kg = {M}\npitch_inertia_kg_m2 = {J}\n\
         [[ground_spring]]\nx_m = {x1}\nstiffness_n_m = {k1}\n{extra}\n\
         [[ground_spring]]\nx_m = {x2}\nstiffness_n_m = {k2}\n{extra}\n"
    )
}

fn hz(omega2: f64) -> f64 {
    omega2.sqrt() / (2.0 * std::f64::consts::PI)
}

/// Rigid body on two symmetric springs: bounce ω² = 2k/m, pitch ω² = 2k·d²/J (exact: 1e-9).
#[test]
fn rigid_body_on_springs_bounce_and_pitch() {
    let m = model(&rigid_on_springs(2.0, K, 8.0, K, ""));
    let modes = m.modes();
    assert_eq!(modes.len(), 2);
    let bounce = hz(2.0 * K / M);
    let pitch = hz(2.0 * K * 9.0 / J);
    let b = modes.iter().find(|m| m.label == "carbody bounce").unwrap();
    let p = modes.iter().find(|m| m.label == "carbody pitch").unwrap();
    assert!(
        (b.frequency_hz - bounce).abs() / bounce < 1e-9,
        "{} vs {bounce}",
        b.frequency_hz
    );
    assert!(
        (p.frequency_hz - pitch).abs() / pitch < 1e-9,
        "{} vs {pitch}",
        p.frequency_hz
    );
    assert!(b.damping_ratio.abs() < 1e-9);
}

/// A very stiff flexible beam on the same springs has the rigid-body frequencies: the coupling
/// with the first elastic mode (356 Hz vs 2.25 Hz) shifts them by ~(2.25/356)² ≈ 4e-5: 1e-3.
#[test]
fn stiff_beam_on_springs_matches_rigid_body() {
    let text = format!(
        "[carbody]\nlength_m = 10.0\nmass_kg = {M}\nbending_stiffness_n_m2 = 1e10\nelements = 20\n\
         [[ground_spring]]\nx_m = 2.0\nstiffness_n_m = {K}\n[[ground_spring]]\nx_m = 8.0\nstiffness_n_m = {K}\n"
    );
    let m = model(&text);
    let j_beam = M * 100.0 / 12.0;
    let b = m
        .modes()
        .iter()
        .find(|m| m.label == "carbody bounce")
        .unwrap()
        .frequency_hz;
    let p = m
        .modes()
        .iter()
        .find(|m| m.label == "carbody pitch")
        .unwrap()
        .frequency_hz;
    assert!((b - hz(2.0 * K / M)).abs() / b < 1e-3, "bounce {b}");
    assert!(
        (p - hz(2.0 * K * 9.0 / j_beam)).abs() / p < 1e-3,
        "pitch {p}"
    );
}

/// One-DOF oscillator with viscous damping (bounce of the symmetric body under a central force):
/// the accelerance ω²/|K − mω² + iωC| peaks at ω_n/sqrt(1 − 2ζ²); peak found to 1e-6 in
/// frequency (golden-section refinement to 1e-7) and 1e-9 in magnitude (flat at the maximum).
#[test]
fn one_dof_viscous_accelerance_peak() {
    let c = 2000.0;
    let m = model(&rigid_on_springs(
        2.0,
        K,
        8.0,
        K,
        &format!("damping_n_s_m = {c}"),
    ));
    let out = [m.acceleration_output(5.0, "x").unwrap()];
    let force = m.point_force_input(5.0, "x").unwrap();
    let h = |f: f64| frf::force_response(m.system(), &out, &force, f)[0].norm();
    let freqs = frf::log_grid(0.5, 10.0, 400);
    let mags: Vec<f64> = freqs.iter().map(|&f| h(f)).collect();
    let peaks = frf::peaks(&freqs, &mags, h);
    assert_eq!(peaks.len(), 1, "{peaks:?}");
    let (kk, cc) = (2.0 * K, 2.0 * c);
    let wn = (kk / M).sqrt();
    let zeta = cc / (2.0 * (kk * M).sqrt());
    let wp = wn / (1.0 - 2.0 * zeta * zeta).sqrt();
    let exact_mag = wp * wp / Complex::new(kk - M * wp * wp, wp * cc).norm();
    let fp = wp / (2.0 * std::f64::consts::PI);
    eprintln!(
        "1-DOF viscous: peak {:.6} Hz (exact {fp:.6}), {:.6e} (exact {exact_mag:.6e})",
        peaks[0].frequency_hz, peaks[0].magnitude
    );
    assert!((peaks[0].frequency_hz - fp).abs() / fp < 1e-6);
    assert!((peaks[0].magnitude - exact_mag).abs() / exact_mag < 1e-9);
}

/// One-DOF oscillator with a loss factor η (hysteretic, exact in the frequency domain): the
/// accelerance ω²/|K(1 + iη) − mω²| peaks at ω_n·sqrt(1 + η²), magnitude from the closed
/// form; 1e-6 in frequency, 1e-9 in magnitude.
#[test]
fn one_dof_hysteretic_accelerance_peak() {
    let eta = 0.1;
    let m = model(&rigid_on_springs(
        2.0,
        K,
        8.0,
        K,
        &format!("loss_factor = {eta}"),
    ));
    let out = [m.acceleration_output(5.0, "x").unwrap()];
    let force = m.point_force_input(5.0, "x").unwrap();
    let h = |f: f64| frf::force_response(m.system(), &out, &force, f)[0].norm();
    let freqs = frf::log_grid(0.5, 10.0, 400);
    let mags: Vec<f64> = freqs.iter().map(|&f| h(f)).collect();
    let peaks = frf::peaks(&freqs, &mags, h);
    assert_eq!(peaks.len(), 1);
    let kk = 2.0 * K;
    let wp2 = kk * (1.0 + eta * eta) / M;
    let exact_mag = wp2 / Complex::new(kk - M * wp2, eta * kk).norm();
    let fp = wp2.sqrt() / (2.0 * std::f64::consts::PI);
    assert!(
        (peaks[0].frequency_hz - fp).abs() / fp < 1e-6,
        "{} vs {fp}",
        peaks[0].frequency_hz
    );
    assert!((peaks[0].magnitude - exact_mag).abs() / exact_mag < 1e-9);
}

/// The time-domain equivalent of a loss factor gives each mode the viscous ratio η/2 at its own
/// frequency: a body on two springs of equal loss factor has ζ = η/2 in both modes (1e-9: the
/// modal hysteretic matrix is diagonal here, so the equivalence is exact).
#[test]
fn hysteretic_time_domain_equivalent_ratio() {
    let eta = 0.1;
    let m = model(&rigid_on_springs(
        1.0,
        K,
        7.0,
        2.0 * K,
        &format!("loss_factor = {eta}"),
    ));
    for mode in m.modes() {
        assert!((mode.damping_ratio - eta / 2.0).abs() < 1e-9, "{mode:?}");
    }
}

/// Two-DOF oscillator (asymmetric springs couple bounce and pitch): natural frequencies equal the
/// roots of det(K − ω²M) = 0 (1e-9), and the accelerance equals an independent 2×2 complex solve
/// at 60 frequencies (1e-9); the refined peaks match a brute-force search of the independent
/// response (grid step 1e-5 relative: 2e-5 in frequency, 1e-6 in magnitude).
#[test]
fn two_dof_oscillator_frequencies_and_frf() {
    let (x1, k1, x2, k2, c) = (1.0, K, 8.0, 2.0 * K, 100.0);
    let m = model(&rigid_on_springs(
        x1,
        k1,
        x2,
        k2,
        &format!("damping_n_s_m = {c}"),
    ));
    let (a1, a2) = (x1 - 5.0, x2 - 5.0);
    let kmat = Matrix2::new(
        k1 + k2,
        k1 * a1 + k2 * a2,
        k1 * a1 + k2 * a2,
        k1 * a1 * a1 + k2 * a2 * a2,
    );
    let cmat = Matrix2::new(
        2.0 * c,
        c * (a1 + a2),
        c * (a1 + a2),
        c * (a1 * a1 + a2 * a2),
    );
    // det(K − λM) = 0 with M = diag(m, J).
    let (p, q) = (
        kmat[(0, 0)] / M + kmat[(1, 1)] / J,
        (kmat[(0, 0)] * kmat[(1, 1)] - kmat[(0, 1)].powi(2)) / (M * J),
    );
    let disc = (p * p / 4.0 - q).sqrt();
    let exact = [hz(p / 2.0 - disc), hz(p / 2.0 + disc)];
    let undamped = model(&rigid_on_springs(x1, k1, x2, k2, ""));
    for (mode, f) in undamped.modes().iter().zip(exact) {
        assert!(
            (mode.frequency_hz - f).abs() / f < 1e-9,
            "{} vs {f}",
            mode.frequency_hz
        );
    }
    let (xf, xr) = (9.5, 9.5); // co-located at one end: both modes show
    let out = [m.acceleration_output(xr, "x").unwrap()];
    let force = m.point_force_input(xf, "x").unwrap();
    let rf = Vector2::new(1.0, xf - 5.0);
    let rr = Vector2::new(1.0, xr - 5.0);
    let independent = |f: f64| -> Complex<f64> {
        let w = 2.0 * std::f64::consts::PI * f;
        let d = kmat.map(|v| Complex::new(v, 0.0))
            - Matrix2::new(M, 0.0, 0.0, J).map(|v| Complex::new(v * w * w, 0.0))
            + cmat.map(|v| Complex::new(0.0, v * w));
        let x = d.try_inverse().unwrap() * rf.map(|v| Complex::new(v, 0.0));
        -(rr.map(|v| Complex::new(v, 0.0)).dot(&x)) * w * w
    };
    let h = |f: f64| frf::force_response(m.system(), &out, &force, f)[0];
    for f in frf::log_grid(0.2, 20.0, 60) {
        let (a, b) = (h(f), independent(f));
        assert!((a - b).norm() / b.norm() < 1e-9, "{f} Hz: {a} vs {b}");
    }
    let freqs = frf::log_grid(0.5, 10.0, 800);
    let mags: Vec<f64> = freqs.iter().map(|&f| h(f).norm()).collect();
    let peaks = frf::peaks(&freqs, &mags, |f| h(f).norm());
    assert_eq!(peaks.len(), 2, "{peaks:?}");
    for (pk, f) in peaks.iter().zip(exact) {
        // Second method: brute-force maximum of the independent 2×2 response on a 1e-5 Hz grid
        // within ±2 % of the undamped frequency.
        let (mut best_f, mut best) = (0.0, 0.0);
        let n = 8000;
        for i in 0..=n {
            let g = f * (0.98 + 0.04 * i as f64 / n as f64);
            let v = independent(g).norm();
            if v > best {
                (best_f, best) = (g, v);
            }
        }
        eprintln!(
            "2-DOF peak {:.6} Hz |H| {:.6e}; brute force {best_f:.6} Hz {best:.6e}; undamped {f:.6} Hz",
            pk.frequency_hz, pk.magnitude
        );
        assert!(
            (pk.frequency_hz - best_f).abs() / f < 2e-5,
            "{pk:?} vs {best_f}"
        );
        assert!(pk.magnitude >= best * (1.0 - 1e-9));
        assert!((pk.magnitude - best).abs() / best < 1e-6);
    }
}

fn shipped(name: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("vehicles")
        .join(name)
}

/// At a very low frequency the coach follows the track: every wheelset sees the same phase, the
/// carbody and bogies move with the irregularity: |displacement| ≈ 1 m per m, 1e-3 at 0.01 Hz,
/// where the lowest mode is at 1.2 Hz (quasi-static error ~(0.01/1.2)²); the phase is the
/// wheelsets' delay (ω·τ up to 0.024 rad here), so magnitudes are compared.
#[test]
fn coach_quasi_static_track_response() {
    let m = VehicleModel::load(&shipped("coach.toml"), None).unwrap();
    let outs = m.outputs();
    let v = 200.0 / 3.6;
    let f = 0.01;
    let r = frf::track_response(m.system(), &outs, f, v);
    let w = 2.0 * std::f64::consts::PI * f;
    for (o, y) in outs.iter().zip(&r) {
        if o.name.ends_with("_w_m") || o.name.ends_with("_bounce_m") {
            assert!((y.norm() - 1.0).abs() < 1e-3, "{}: {y}", o.name);
        }
        if o.name.ends_with("_az_m_s2") {
            assert!((y.norm() - w * w).abs() / (w * w) < 1e-3, "{}: {y}", o.name);
        }
    }
}

/// Track response with the wheelset delays: a vehicle whose wheelsets were all at one point would
/// respond like the sum of the four single-wheelset responses; check that superposition at a
/// frequency where the delays matter (`track_response` = Σ_j H_j e^{−iωτ_j} computed from the
/// input matrices column by column with `force_response`).
#[test]
fn coach_track_response_is_sum_of_delayed_wheelsets() {
    let m = VehicleModel::load(&shipped("coach.toml"), None).unwrap();
    let sys = m.system();
    let outs = m.outputs();
    let v = 160.0 / 3.6;
    for f in [0.9, 3.3, 7.9, 12.0] {
        let total = frf::track_response(sys, &outs, f, v);
        let w = 2.0 * std::f64::consts::PI * f;
        for (k, o) in outs.iter().enumerate() {
            let mut sum = Complex::new(0.0, 0.0);
            for j in 0..sys.wheelsets() {
                let delay = Complex::from_polar(1.0, -w * sys.wheelset_offsets_m[j] / v);
                // Force input of wheelset j (real and imaginary parts separately).
                let re = sys.track_displacement.column(j).into_owned();
                let im = sys.track_velocity.column(j).into_owned() * w;
                let yr = frf::force_response(sys, std::slice::from_ref(o), &re, f)[0];
                let yi = frf::force_response(sys, std::slice::from_ref(o), &im, f)[0];
                let direct = Complex::new(o.eta[j], 0.0) + Complex::new(0.0, w * o.etad[j]);
                sum += (yr + Complex::new(0.0, 1.0) * yi + direct) * delay;
            }
            assert!(
                (sum - total[k]).norm() <= 1e-9 * total[k].norm().max(1e-12),
                "{} at {f} Hz",
                o.name
            );
        }
    }
}

/// The model is shared read-only across threads.
#[test]
fn vehicle_model_is_send_and_sync() {
    fn check<T: Send + Sync>() {}
    check::<VehicleModel>();
}

/// Outputs come in the contracted order: accelerations per position first, in positions order.
#[test]
fn outputs_start_with_accelerations_per_position() {
    let m = VehicleModel::load(&shipped("coach.toml"), None).unwrap();
    let outs = m.outputs();
    let names: Vec<String> = m
        .positions()
        .iter()
        .map(|p| format!("{}_az_m_s2", p.name))
        .collect();
    assert_eq!(
        names,
        [
            "centre_az_m_s2",
            "front-bogie_az_m_s2",
            "rear-bogie_az_m_s2"
        ]
    );
    for (o, n) in outs.iter().zip(&names) {
        assert_eq!(&o.name, n);
    }
    assert!(outs.iter().any(|o| o.name == "bogie-front_pitch_rad"));
    assert!(outs.iter().any(|o| o.name == "primary-4_force_n"));
}

/// Degenerate modes get independent shapes: the two bogie-pitch modes of the symmetric coach
/// share one frequency (each bogie pitches on its own primary springs), and their shapes must
/// be mass-orthogonal (|x̄ᵀMy| ≤ 1e-6·‖x‖_M‖y‖_M) rather than the same vector twice; between
/// them they cover both bogies.
#[test]
fn degenerate_bogie_pitch_modes_are_mass_orthogonal() {
    let model = railride::model::VehicleModel::load(
        &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("vehicles/coach.toml"),
        None,
    )
    .unwrap();
    let pitch: Vec<_> = model
        .modes()
        .iter()
        .filter(|m| m.class == railride::model::system::ModeClass::BogiePitch)
        .collect();
    assert_eq!(pitch.len(), 2);
    assert!(
        (pitch[0].frequency_hz - pitch[1].frequency_hz).abs() < 1e-9 * pitch[0].frequency_hz,
        "not degenerate: {} {}",
        pitch[0].frequency_hz,
        pitch[1].frequency_hz
    );
    let m = model.system().mass.map(|v| nalgebra::Complex::new(v, 0.0));
    let (x, y) = (&pitch[0].shape, &pitch[1].shape);
    let dot = (&m * y).dotc(x).norm();
    let nx = (&m * x).dotc(x).norm().sqrt();
    let ny = (&m * y).dotc(y).norm().sqrt();
    assert!(dot <= 1e-6 * nx * ny, "x̄ᵀMy = {dot}, norms {nx} {ny}");
    // The basis of the eigenspace is the one with each mode on one bogie (#28): the front
    // mode has no rear pitch and the other way round, and the labels say which.
    let coord = |bogie| {
        model
            .system()
            .coordinates
            .iter()
            .position(|c| *c == railride::model::system::Coordinate::BogiePitch { bogie })
            .unwrap()
    };
    let (front, rear) = (coord(0), coord(1));
    assert!(
        x[rear].norm() <= 1e-9 * x[front].norm(),
        "{} {}",
        x[rear],
        x[front]
    );
    assert!(
        y[front].norm() <= 1e-6 * y[rear].norm(),
        "{} {}",
        y[front],
        y[rear]
    );
    assert_eq!(pitch[0].label, "bogie pitch (front)");
    assert_eq!(pitch[1].label, "bogie pitch (rear)");
    // Both still solve the eigenproblem: (λ²M + λC + K) x ≈ 0 at the pair's eigenvalue.
    let lam = {
        let w = 2.0 * std::f64::consts::PI * pitch[0].frequency_hz;
        let z = pitch[0].damping_ratio;
        nalgebra::Complex::new(-z * w, w * (1.0 - z * z).sqrt())
    };
    let sys = model.system();
    let c = |a: &nalgebra::DMatrix<f64>| a.map(|v| nalgebra::Complex::new(v, 0.0));
    let q = c(&sys.mass) * (lam * lam) + c(&sys.damping_time) * lam + c(&sys.stiffness);
    for s in [x, y] {
        let r = (&q * s).norm() / ((c(&sys.stiffness) * s).norm());
        assert!(r < 1e-6, "residual {r:e}");
    }
}
