//! Comfort indices from a PSD (spectral method): a line by hand, the integration band, and
//! agreement with the time-domain evaluation of the same process.

use railride::comfort::{SPECTRAL_BAND_HZ, evaluate, from_psd, from_psd_in_band};
use railride::signal::Weighting;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use std::f64::consts::SQRT_2;

/// `|W(5 Hz)|` from reference-values.json `a_weighting_spot_values`.
const EN_WB_5HZ: f64 = 0.957032924645;
const ISO_WK_5HZ: f64 = 1.03882565199;
const SPERLING_BS_5HZ: f64 = 0.812836093818;

fn grid(df: f64, f_max: f64) -> Vec<f64> {
    (0..=(f_max / df).round() as usize)
        .map(|i| i as f64 * df)
        .collect()
}

/// A spectral line of power A²/2 at 5 Hz gives the sine's indices by hand, with a_P95 = rms.
#[test]
fn spectral_line_by_hand() {
    let a = 0.8; // m/s² amplitude
    let df = 0.01;
    let f = grid(df, 200.0);
    let mut g = vec![0.0; f.len()];
    // One grid point of height P/df: the trapezoid integral of the hat is P·… exactly.
    g[500] = a * a / 2.0 / df;
    assert!((f[500] - 5.0).abs() < 1e-12);
    let c = from_psd(&f, &g).unwrap();
    let rel = |x: f64, y: f64| (x - y).abs() / y;
    // 1e-10: exact up to rounding and the 12-digit reference values.
    assert!(rel(c.rms_m_s2, a / SQRT_2) < 1e-10);
    assert!(rel(c.rms_wb_m_s2, a * EN_WB_5HZ / SQRT_2) < 1e-10);
    assert!(rel(c.n_mvz, 6.0 * a * EN_WB_5HZ / SQRT_2) < 1e-10);
    assert!(rel(c.a_w_iso, a * ISO_WK_5HZ / SQRT_2) < 1e-10);
    assert!(rel(c.wz, (100.0 * a * SPERLING_BS_5HZ).powf(0.3)) < 1e-10);
    // Line form with one line of peak a: Sperling's formula with F(5) = 0.325·25.
    let wz_line = 0.896 * ((100.0 * a).powi(3) * 0.325 * 25.0 / 5.0).powf(0.1);
    assert!(rel(c.wz_lines.unwrap(), wz_line) < 1e-10);
    assert!(c.p95_from_rms);
    assert_eq!(c.a_zp95_wb_m_s2, c.rms_wb_m_s2);
    assert_eq!(c.method, "spectral");
    // psd_wb is |Wb|²·G on the input grid.
    let wb = c.psd_wb.as_ref().unwrap();
    assert!(rel(wb.density[500], EN_WB_5HZ * EN_WB_5HZ * g[500]) < 1e-10);
}

/// The spectral integrals run over 0.4–100 Hz: a flat PSD gives G·99.6 Hz; content outside
/// the band does not count.
#[test]
fn integration_band() {
    assert_eq!(SPECTRAL_BAND_HZ, (0.4, 100.0));
    let f = grid(0.3, 300.0); // band edges fall between grid points
    let g0 = 2e-3;
    let c = from_psd(&f, &vec![g0; f.len()]).unwrap();
    // Trapezoid of a constant with interpolated edges: exact to rounding.
    assert!((c.rms_m_s2.powi(2) - g0 * 99.6).abs() < 1e-12);
    let mut g = vec![0.0; f.len()];
    for (gi, fi) in g.iter_mut().zip(&f) {
        if *fi > 120.0 {
            *gi = 1.0;
        }
    }
    let c = from_psd(&f, &g).unwrap();
    assert_eq!(c.rms_m_s2, 0.0);
    // An explicit band.
    let c = from_psd_in_band(&f, &vec![g0; f.len()], 1.0, 2.0).unwrap();
    assert!((c.rms_m_s2.powi(2) - g0).abs() < 1e-12);
}

/// Time-domain and spectral evaluation agree for white Gaussian noise: the digital filters
/// on the trace vs the exact |W|² on the trace's own Welch PSD, and on the theoretical PSD.
#[test]
fn time_and_spectral_agree_for_white_noise() {
    let fs = 1000.0;
    let sigma = 0.3;
    let mut rng = ChaCha8Rng::seed_from_u64(2631);
    let x: Vec<f64> = (0..(300.0 * fs) as usize)
        .map(|_| {
            let z: f64 = StandardNormal.sample(&mut rng);
            sigma * z
        })
        .collect::<Vec<f64>>();
    let t = evaluate(&x, fs).unwrap();
    // Same realisation: its Welch PSD weighted exactly, over the whole band 0–fs/2.
    let p = t.psd.as_ref().unwrap();
    let s = from_psd_in_band(&p.frequency_hz, &p.density, 0.0, fs / 2.0).unwrap();
    let rel = |a: f64, b: f64| (a - b).abs() / b;
    eprintln!(
        "white noise, own Welch PSD: rms_wb time {:.5} spectral {:.5}; a_w {:.5} / {:.5}; Wz {:.5} / {:.5}",
        t.rms_wb_m_s2, s.rms_wb_m_s2, t.a_w_iso, s.a_w_iso, t.wz, s.wz
    );
    // 0.5 %: the Welch estimate sums to the variance up to the window's leakage at DC and
    // Nyquist, and the digital |W| departs from the analog one above ~100 Hz where |W|² is
    // below 1 % of its plateau.
    assert!(rel(s.rms_m_s2, t.rms_m_s2) < 5e-3);
    assert!(rel(s.rms_wb_m_s2, t.rms_wb_m_s2) < 5e-3);
    assert!(rel(s.a_w_iso, t.a_w_iso) < 5e-3);
    assert!(rel(s.wz, t.wz) < 2e-3);
    // Theoretical flat PSD 2σ²/fs: the realisation scatters around it (ms relative std
    // 1/√(B_eq·T) ≈ 0.3 % for Wb over 300 s); 2 %.
    let f = grid(0.05, fs / 2.0);
    let th = from_psd_in_band(&f, &vec![2.0 * sigma * sigma / fs; f.len()], 0.0, fs / 2.0).unwrap();
    assert!(rel(th.rms_wb_m_s2, t.rms_wb_m_s2) < 0.02);
    assert!(rel(th.a_w_iso, t.a_w_iso) < 0.02);
    // The spectral N_MV^Z uses the rms: below the time-domain P95 (≈ 6 % for this bandwidth).
    assert!(th.n_mvz < t.n_mvz);
}

/// The spectral weighting uses the exact analog magnitude of each weighting.
#[test]
fn spectral_weighting_is_exact_magnitude() {
    let f = grid(0.1, 150.0);
    let g: Vec<f64> = f.iter().map(|&fi| 1e-3 / (1.0 + fi)).collect();
    let c = from_psd(&f, &g).unwrap();
    for (i, &fi) in f.iter().enumerate() {
        let want = Weighting::EnWb.magnitude(fi).powi(2) * g[i];
        assert_eq!(c.psd_wb.as_ref().unwrap().density[i], want);
    }
}

/// Bad spectra are invalid input naming the field.
#[test]
fn bad_input_is_reported() {
    let f = grid(0.5, 50.0);
    let g = vec![1e-3; f.len()];
    let cases: Vec<(Vec<f64>, Vec<f64>, &str)> = vec![
        (f.clone(), g[..10].to_vec(), "psd_m2_s4_per_hz"),
        (vec![1.0], vec![1.0], "frequency_hz"),
        (
            {
                let mut v = f.clone();
                v[5] = v[4];
                v
            },
            g.clone(),
            "frequency_hz[5]",
        ),
        (
            {
                let mut v = f.clone();
                v[3] = f64::NAN;
                v
            },
            g.clone(),
            "frequency_hz[3]",
        ),
        (
            f.clone(),
            {
                let mut v = g.clone();
                v[7] = -1.0;
                v
            },
            "psd_m2_s4_per_hz[7]",
        ),
        (
            f.clone(),
            {
                let mut v = g.clone();
                v[8] = f64::INFINITY;
                v
            },
            "psd_m2_s4_per_hz[8]",
        ),
        (vec![200.0, 300.0], vec![1.0, 1.0], "frequency_hz"),
    ];
    for (f, g, field) in cases {
        let e = from_psd(&f, &g).unwrap_err();
        assert!(e.is_invalid_input(), "{e}");
        assert!(e.to_string().contains(field), "{e} should name {field}");
    }
    assert!(
        from_psd_in_band(&f, &g, 10.0, 5.0)
            .unwrap_err()
            .is_invalid_input()
    );
}
