//! The trace's time axis: row `t` of a run holds the state when the leading wheelset is at
//! `s = v·(t + T_settle)` (the run starts at `s = 0` at `t = −T_settle`).

use railride::integrate::IntegratorKind;
use railride::model::VehicleModel;
use railride::sim::run::{RunOptions, Simulator};
use railride::sim::trace::MemorySink;
use railride::track::TrackModel;

fn data(path: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(path)
}

/// A measured profile that is a straight ramp `η(s) = g·s` is reproduced exactly by the linear
/// resampling and the Catmull–Rom interpolation, so the leading wheelset's recorded elevation at
/// row `t` must be `g·v·(t + T_settle)` to rounding (1e-12 m). One sample late would be off by
/// `g·v·Δt` = 5.6e-6 m at 200 km/h and 1 kHz.
#[test]
fn leading_wheelset_input_at_row_t_is_the_profile_at_v_t_plus_settle() {
    let dir = tempfile::tempdir().unwrap();
    let g = 1e-4;
    let mut csv = String::from("x_m,z_m\n");
    for i in -200..=2000 {
        let x = i as f64;
        csv.push_str(&format!("{x},{}\n", g * x));
    }
    std::fs::write(dir.path().join("ramp.csv"), csv).unwrap();
    let track_path = dir.path().join("ramp.toml");
    std::fs::write(&track_path, "[profile]\nfile = \"ramp.csv\"\n").unwrap();
    let track = TrackModel::load(&track_path).unwrap();
    let vehicle = VehicleModel::load(&data("vehicles/coach.toml"), None).unwrap();
    let fs = 1000.0;
    let sim = Simulator::new(&vehicle, fs, IntegratorKind::Exact).unwrap();
    let settle = 2.0;
    let options = RunOptions {
        speed_kmh: 200.0,
        duration_s: 5.0,
        sample_rate_hz: fs,
        settle_s: Some(settle),
        ..RunOptions::default()
    };
    let mut sink = MemorySink::default();
    let result = sim.run(&track, &options, &mut sink).unwrap();
    assert_eq!(result.settle_s, settle);
    let v = 200.0 / 3.6;
    let eta = sink.channel("ws1_eta_m").unwrap();
    assert_eq!(eta.len(), 5000);
    assert_eq!(sink.time_s[0], 0.0);
    for (row, (&t, &e)) in sink.time_s.iter().zip(eta).enumerate() {
        let expected = g * v * (t + settle);
        assert!(
            (e - expected).abs() < 1e-12,
            "row {row} t = {t} s: leading wheelset η = {e} m, profile at v·(t + settle) = {expected} m"
        );
    }
}
