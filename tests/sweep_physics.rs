//! What the bars do to the coach at speed (spectral method, ORE B176 low, 270 km/h).

use railride::linear::spectrum::SpectralGrid;
use railride::model::VehicleModel;
use railride::sim::spectral::{SpectralResult, spectral_run};
use railride::track::TrackModel;

fn run(variant: Option<&str>) -> SpectralResult {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let vehicle = VehicleModel::load(&root.join("vehicles/coach.toml"), variant).unwrap();
    let track = TrackModel::load(&root.join("tracks/ore-b176-low.toml")).unwrap();
    spectral_run(&vehicle, &track, 270.0, &SpectralGrid::default()).unwrap()
}

/// Local maxima of the centre Wb-weighted PSD in `[lo, hi]`, as (frequency, value).
fn local_maxima(r: &SpectralResult, lo: f64, hi: f64) -> Vec<(f64, f64)> {
    let s = &r.spectra[0];
    (1..s.frequency_hz.len() - 1)
        .filter(|&i| s.psd_wb[i] > s.psd_wb[i - 1] && s.psd_wb[i] > s.psd_wb[i + 1])
        .map(|i| (s.frequency_hz[i], s.psd_wb[i]))
        .filter(|(f, _)| (lo..=hi).contains(f))
        .collect()
}

/// The base coach's centre Wb PSD peaks at its first bending frequency (within 3 %: the peak
/// of the forced response sits just below the undamped frequency, and the grid is 0.04 Hz);
/// each bar variant has its bending peak within 5 % of its own first bending frequency (the
/// wheelsets' geometric filtering, with zeros near 9.9 and 13.8 Hz at this speed, shifts the
/// visible maximum); the centre `N_MV^Z` falls as the bars stiffen, and the relative gain above
/// the bogies is smaller than at the centre.
#[test]
fn bars_move_the_bending_peak_and_lower_centre_comfort_index() {
    let base = run(None);
    let fb = base.carbody_first_bending_hz.unwrap();
    let (f_peak, _) = local_maxima(&base, 4.0, 20.0)
        .into_iter()
        .fold((0.0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
    assert!(
        (f_peak / fb - 1.0).abs() < 0.03,
        "base peak {f_peak} Hz vs bending {fb} Hz"
    );
    let mut last_centre = base.positions[0].comfort.n_mvz;
    for v in ["bars-10hz", "bars-12hz", "bars-14hz"] {
        let r = run(Some(v));
        let fb = r.carbody_first_bending_hz.unwrap();
        let near: Vec<_> = local_maxima(&r, 0.95 * fb, 1.05 * fb);
        assert!(
            !near.is_empty(),
            "{v}: no Wb PSD peak within 5 % of {fb} Hz"
        );
        let centre = r.positions[0].comfort.n_mvz;
        assert!(
            centre < last_centre,
            "{v}: centre N_MV^Z {centre} not below {last_centre}"
        );
        last_centre = centre;
        let gain = |i: usize| 1.0 - r.positions[i].comfort.n_mvz / base.positions[i].comfort.n_mvz;
        for bogie in [1, 2] {
            assert!(
                gain(bogie) < gain(0),
                "{v}: gain at {} {} ≥ centre {}",
                r.positions[bogie].name,
                gain(bogie),
                gain(0)
            );
        }
    }
}
