//! Time-domain runs of the shipped coach against the spectral method (two methods, one
//! answer), and against their own trace.

use railride::integrate::IntegratorKind;
use railride::linear::spectrum::SpectralGrid;
use railride::model::VehicleModel;
use railride::sim::run::{RunOptions, Simulator};
use railride::sim::spectral::spectral_run;
use railride::sim::trace::MemorySink;
use railride::track::TrackModel;

fn data(path: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(path)
}

/// Time-domain rms against the spectral rms, at the centre and above both bogies, for the coach
/// at 100, 200 and 300 km/h on ORE B176 low. Tolerance 8 %: the relative standard error of the
/// mean square of a 300-s record of a narrow-band (≈ 1 Hz wide) response is ≈ 1/sqrt(B·T) ≈ 6 %
/// in the mean square, 3 % in the rms; 8 % is about 2.5 standard errors in the rms, the test's
/// false-alarm rate is below 1 %; the weighted rms shares the same record.
#[test]
fn time_domain_rms_matches_spectral_rms() {
    let vehicle = VehicleModel::load(&data("vehicles/coach.toml"), None).unwrap();
    let track = TrackModel::load(&data("tracks/ore-b176-low.toml")).unwrap();
    let sim = Simulator::new(&vehicle, 1000.0, IntegratorKind::Exact).unwrap();
    for speed in [100.0, 200.0, 300.0] {
        let options = RunOptions {
            speed_kmh: speed,
            duration_s: 300.0,
            seed: 7,
            ..RunOptions::default()
        };
        let time = sim
            .run(&track, &options, &mut railride::sim::sweep::NullSink)
            .unwrap();
        let spec = spectral_run(&vehicle, &track, speed, &SpectralGrid::default()).unwrap();
        for (t, s) in time.positions.iter().zip(&spec.positions) {
            assert_eq!(t.name, s.name);
            let ratio = t.comfort.rms_m_s2 / s.comfort.rms_m_s2;
            let ratio_wb = t.comfort.rms_wb_m_s2 / s.comfort.rms_wb_m_s2;
            eprintln!(
                "{speed} km/h {}: rms time {:.4} spectral {:.4} (ratio {ratio:.3}); Wb ratio {ratio_wb:.3}",
                t.name, t.comfort.rms_m_s2, s.comfort.rms_m_s2
            );
            assert!(
                (ratio - 1.0).abs() < 0.08,
                "{speed} km/h {}: rms ratio {ratio}",
                t.name
            );
            assert!(
                (ratio_wb - 1.0).abs() < 0.08,
                "{speed} km/h {}: Wb rms ratio {ratio_wb}",
                t.name
            );
        }
    }
}

/// The exact and Newmark integrators give the same comfort on the coach at 1 kHz: the
/// Newmark (trapezoidal) phase error at the 8 Hz bending mode is (ωΔt)²/12 ≈ 1.7·10⁻⁴, so the
/// rms agree within 1 %.
#[test]
fn exact_and_newmark_agree_on_the_coach() {
    let vehicle = VehicleModel::load(&data("vehicles/coach.toml"), None).unwrap();
    let track = TrackModel::load(&data("tracks/ore-b176-low.toml")).unwrap();
    let mut rms = Vec::new();
    for kind in [
        IntegratorKind::Exact,
        IntegratorKind::Newmark { alpha: 0.0 },
    ] {
        let sim = Simulator::new(&vehicle, 1000.0, kind).unwrap();
        let options = RunOptions {
            speed_kmh: 200.0,
            duration_s: 30.0,
            integrator: kind,
            ..RunOptions::default()
        };
        let r = sim
            .run(&track, &options, &mut railride::sim::sweep::NullSink)
            .unwrap();
        rms.push(r.positions[0].comfort.rms_m_s2);
    }
    assert!((rms[0] / rms[1] - 1.0).abs() < 0.01, "{rms:?}");
}

/// The indices a run reports equal those computed independently from its own recorded trace
/// (the batch comfort evaluation of the centre acceleration column).
#[test]
fn run_indices_equal_indices_from_its_trace() {
    let vehicle = VehicleModel::load(&data("vehicles/coach.toml"), Some("bars-12hz")).unwrap();
    let track = TrackModel::load(&data("tracks/ore-b176-low.toml")).unwrap();
    let sim = Simulator::new(&vehicle, 1000.0, IntegratorKind::Exact).unwrap();
    let options = RunOptions {
        speed_kmh: 250.0,
        duration_s: 60.0,
        ..RunOptions::default()
    };
    let mut trace = MemorySink::default();
    let r = sim.run(&track, &options, &mut trace).unwrap();
    for p in &r.positions {
        let a = trace.channel(&format!("{}_az_m_s2", p.name)).unwrap();
        assert_eq!(a.len(), 60_000);
        let c = railride::comfort::evaluate(a, 1000.0).unwrap();
        assert_eq!(c.rms_m_s2, p.comfort.rms_m_s2);
        assert_eq!(c.n_mvz, p.comfort.n_mvz);
        assert_eq!(c.wz, p.comfort.wz);
        assert_eq!(c.a_w_iso, p.comfort.a_w_iso);
    }
}

/// Stability at the limit: 300 km/h with elastic wheelsets (the stiffest retained mode) stays
/// finite.
#[test]
fn runs_at_300_kmh_stay_finite() {
    let vehicle = VehicleModel::load(&data("vehicles/coach.toml"), Some("bars-14hz")).unwrap();
    let track = TrackModel::load(&data("tracks/ore-b176-high.toml")).unwrap();
    let sim = Simulator::new(&vehicle, 1000.0, IntegratorKind::Exact).unwrap();
    let options = RunOptions {
        speed_kmh: 300.0,
        duration_s: 20.0,
        ..RunOptions::default()
    };
    let r = sim
        .run(&track, &options, &mut railride::sim::sweep::NullSink)
        .unwrap();
    assert!(
        r.positions
            .iter()
            .all(|p| p.comfort.rms_m_s2.is_finite() && p.comfort.rms_m_s2 > 0.0)
    );
}
