//! Comfort weightings: exact analog magnitudes against the reference spot values, and the
//! pre-warped bilinear digital filters (the textbook method, `Discretisation::PrewarpedBilinear`)
//! against their analog responses. The default matched filters: `tests/signal_matched.rs`.

use railride::signal::{Discretisation, SosFilter, Weighting};

/// The pre-warped bilinear filter of `w` at `fs`.
fn bilinear(w: Weighting, fs: f64) -> SosFilter {
    w.digital_with(fs, Discretisation::PrewarpedBilinear)
        .unwrap()
}

/// Frequencies of the spot values, Hz (reference-values.json `a_weighting_spot_values`).
const F_HZ: [f64; 13] = [
    0.5, 1.0, 2.0, 4.0, 5.0, 6.3, 8.0, 10.0, 16.0, 20.0, 31.5, 50.0, 80.0,
];

/// `|W(j2πf)|` from `/work/shared/reference/reference-values.json`, block
/// `a_weighting_spot_values` (numpy float64 evaluation of the four-block formula and of the
/// Sperling closed forms, rounded to 12 significant digits).
fn reference(w: Weighting) -> [f64; 13] {
    match w {
        Weighting::EnWb => [
            0.335404894824,
            0.391076817446,
            0.436675395161,
            0.821789138919,
            0.957032924645,
            1.0309301367,
            1.05592530516,
            1.04843239155,
            0.918252382271,
            0.797944677481,
            0.530899865523,
            0.323900909192,
            0.174034747784,
        ],
        Weighting::IsoWb => [
            0.334230996937,
            0.385251539711,
            0.417309078595,
            0.88914418165,
            1.02532758871,
            1.05455076412,
            1.02505209839,
            0.974479956339,
            0.810271245159,
            0.707615453844,
            0.492346192379,
            0.312625276302,
            0.171488238502,
        ],
        Weighting::IsoWk => [
            0.418245750722,
            0.482473354411,
            0.531410583735,
            0.967181049886,
            1.03882565199,
            1.05437716122,
            1.03636621563,
            0.98840562686,
            0.76869909835,
            0.635922953777,
            0.404750930336,
            0.245790313071,
            0.132371814956,
        ],
        Weighting::EnWd => [
            0.852820663966,
            1.01101679148,
            0.890242563618,
            0.511911766021,
            0.409135315853,
            0.323121151167,
            0.253125219892,
            0.201705620307,
            0.125408270085,
            0.100153625724,
            0.063242311575,
            0.0388205511216,
            0.0210599412692,
        ],
        Weighting::EnWc => [
            0.843053420288,
            0.990990528472,
            1.01171564947,
            1.02382353204,
            1.01283929093,
            0.974277259903,
            0.890933513944,
            0.776163996823,
            0.511770246853,
            0.408818017002,
            0.255973611298,
            0.156111583082,
            0.0844239996026,
        ],
        Weighting::SperlingBs => [
            0.336594166792,
            0.489125106281,
            0.610080493892,
            0.772803151245,
            0.812836093818,
            0.775144124839,
            0.639335476394,
            0.49297158717,
            0.27677742771,
            0.213958941351,
            0.130530837263,
            0.0808278800675,
            0.050161318815,
        ],
        // Confidence L (the formula as commonly quoted; `low_confidence_extras`).
        Weighting::SperlingBw => [
            0.973632360994,
            0.760273656721,
            0.56111789662,
            0.443519059733,
            0.415123665617,
            0.387794735364,
            0.361644531898,
            0.339588412838,
            0.301070576895,
            0.285127089279,
            0.250645921346,
            0.20596132819,
            0.153221832882,
        ],
    }
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Weighting magnitudes reproduce the standards' formulas (reference spot values).
#[test]
fn magnitude_matches_reference_spot_values() {
    // 1e-10: the reference is rounded to 12 significant digits (rounding < 5e-12); the issue
    // asks for < 1e-6.
    let mut worst = 0.0_f64;
    for w in Weighting::ALL {
        for (f, r) in F_HZ.iter().zip(reference(w)) {
            let e = rel(w.magnitude(*f), r);
            worst = worst.max(e);
            assert!(
                e < 1e-10,
                "{} at {f} Hz: {} vs {r} (rel {e:.2e})",
                w.name(),
                w.magnitude(*f)
            );
        }
    }
    eprintln!("max relative error of |W| vs reference spot values: {worst:.2e}");
}

/// The analog sections of every weighting multiply out to its exact magnitude (Sperling: the
/// factored cubic against the published closed form).
#[test]
fn sections_reproduce_magnitude() {
    // 1e-12: only rounding in the root finding and the products separates the two.
    for w in Weighting::ALL {
        let sos = w.sections();
        let mut f = 0.05_f64;
        while f < 500.0 {
            let e = rel(sos.response(f).norm(), w.magnitude(f));
            assert!(e < 1e-12, "{} at {f} Hz: rel {e:.2e}", w.name());
            f *= 1.05;
        }
    }
}

/// ISO 8041-1:2017 Annex B table factors (via reference/comfort.md §1.3) for ISO Wb, Wk, Wc, Wd.
#[test]
fn iso8041_table_values() {
    // 5e-4 relative: the table is printed to 4 significant digits.
    let cases = [
        (Weighting::IsoWb, 1.0, 0.3853),
        (Weighting::IsoWk, 15.85, 0.7743),
        (
            Weighting::IsoWb,
            100.0 / (2.0 * std::f64::consts::PI),
            0.8126,
        ),
        (
            Weighting::EnWc,
            100.0 / (2.0 * std::f64::consts::PI),
            0.5145,
        ),
        (
            Weighting::EnWd,
            100.0 / (2.0 * std::f64::consts::PI),
            0.1261,
        ),
    ];
    for (w, f, table) in cases {
        let e = rel(w.magnitude(f), table);
        assert!(
            e < 5e-4,
            "{} at {f} Hz: {} vs table {table}",
            w.name(),
            w.magnitude(f)
        );
    }
}

/// EN Wb and ISO 2631-4 Wb agree at low frequency (both ≈ 0.4 below 2 Hz: the two step
/// normalisations with their own K) and differ by the documented Q factors on the plateau.
#[test]
fn en_and_iso_wb_normalisations_are_consistent() {
    // 2 %: the band-limit filters and different Q still act at 0.8 Hz.
    assert!(
        rel(
            Weighting::EnWb.magnitude(0.8),
            Weighting::IsoWb.magnitude(0.8)
        ) < 0.02
    );
    // comfort.md §1.3: |EN|/|ISO| ranges 0.922 (4.3 Hz) … 1.134 (16.9 Hz); three digits quoted.
    let r43 = Weighting::EnWb.magnitude(4.3) / Weighting::IsoWb.magnitude(4.3);
    let r169 = Weighting::EnWb.magnitude(16.9) / Weighting::IsoWb.magnitude(16.9);
    assert!((r43 - 0.922).abs() < 1e-3, "{r43}");
    assert!((r169 - 1.134).abs() < 1e-3, "{r169}");
}

/// Worst relative magnitude error of the digital filter against the analog weighting on a
/// log grid from 0.1 Hz to `f_max`.
fn worst_error(w: Weighting, fs: f64, f_max: f64) -> (f64, f64) {
    let d = bilinear(w, fs);
    let mut worst = (0.0_f64, 0.0);
    let mut f = 0.1_f64;
    loop {
        let ff = f.min(f_max);
        let e = d.response(ff).norm() / w.magnitude(ff) - 1.0;
        if e.abs() > worst.0.abs() {
            worst = (e, ff);
        }
        if f >= f_max {
            break;
        }
        f *= 1.002;
    }
    worst
}

/// Bilinear frequency compression for a section rolling off as 1/f with `k ≈ 2fs`:
/// the analog frequency reached is `(fs/π)·tan(πf/fs)`, so the magnitude falls by
/// `1 − x/tan x`, `x = πf/fs` (2.13 % at 80 Hz, fs = 1000 Hz).
fn compression(f: f64, fs: f64) -> f64 {
    let x = std::f64::consts::PI * f / fs;
    1.0 - x / x.tan()
}

/// Pre-warped bilinear discretisation at fs = 1000 Hz follows the analog response: within 1 %
/// up to 50 Hz for every weighting, and never worse than the bilinear compression bound up to
/// 80 Hz (per-section pre-warping cannot reach 1 % at 80 Hz for most weightings — the reason
/// the matched method is the default; see docs/comfort.md).
#[test]
fn digital_follows_analog_at_1000_hz() {
    let fs = 1000.0;
    for w in Weighting::ALL {
        let (e50, f50) = worst_error(w, fs, 50.0);
        let (e80, f80) = worst_error(w, fs, 80.0);
        eprintln!(
            "{:14} fs=1000: worst to 50 Hz {:+.3} % at {f50:.1} Hz; worst to 80 Hz {:+.3} % at {f80:.1} Hz",
            w.name(),
            100.0 * e50,
            100.0 * e80
        );
        // 1 % to 50 Hz: the tolerance; the compression there is 0.83 %.
        assert!(e50.abs() < 0.01, "{}: {e50} at {f50} Hz", w.name());
        // Up to 80 Hz: the closed-form compression of a 1/f section bounds the error (+2 % of
        // itself for the rounding of the bound's derivation).
        let mut f = 1.0;
        while f <= 80.0 {
            let d = bilinear(w, fs);
            let e = d.response(f).norm() / w.magnitude(f) - 1.0;
            assert!(
                e.abs() <= 1.02 * compression(f, fs) + 1e-4,
                "{} at {f} Hz: {e}",
                w.name()
            );
            f += 0.5;
        }
    }
    // The one weighting that meets 1 % at 80 Hz with per-section pre-warping (its highest
    // pole at 49.9 Hz is pre-warped there).
    let (e, f) = worst_error(Weighting::SperlingBw, fs, 80.0);
    assert!(e.abs() < 0.01, "B_W {e} at {f}");
}

/// Discretisation error of EN Wb matches reference/comfort.md §1.5 (pre-warped column).
#[test]
fn en_wb_prewarped_errors_match_reference_table() {
    // The table is in percent to one decimal: ±0.06 percentage points.
    let table = [
        (400.0, [(16.0, 0.0), (31.5, -1.2), (63.0, -4.9)]),
        (500.0, [(16.0, 0.0), (31.5, -0.8), (63.0, -3.0)]),
        (1000.0, [(16.0, 0.0), (31.5, -0.2), (63.0, -0.7)]),
    ];
    let w = Weighting::EnWb;
    for (fs, rows) in table {
        let d = bilinear(w, fs);
        for (f, pct) in rows {
            let e = 100.0 * (d.response(f).norm() / w.magnitude(f) - 1.0);
            assert!(
                (e - pct).abs() <= 0.06,
                "fs {fs} f {f}: {e:.3} % vs table {pct} %"
            );
        }
    }
}

/// The bilinear error converges as (f/fs)²: doubling fs quarters the error at 31.5 Hz.
#[test]
fn discretisation_converges_second_order() {
    // Ratio in [3.6, 4.4]: the leading term is (ωT)²/12; higher-order terms shift it slightly.
    for w in Weighting::ALL {
        let e = |fs: f64| {
            let d = bilinear(w, fs);
            (d.response(31.5).norm() / w.magnitude(31.5) - 1.0).abs()
        };
        let (e1, e2) = (e(1000.0), e(2000.0));
        let ratio = e1 / e2;
        assert!(
            (3.6..=4.4).contains(&ratio),
            "{}: {e1:.3e} / {e2:.3e} = {ratio}",
            w.name()
        );
    }
}

/// A steady sine through the pre-warped bilinear filter comes out scaled by the filter's
/// |H(f)|, and so by the analog |W(f)| to within the discretisation error.
#[test]
fn steady_sine_is_scaled_by_magnitude() {
    let fs = 1000.0;
    for w in Weighting::ALL {
        for f in [1.0, 5.0, 16.0, 40.0] {
            let mut d = bilinear(w, fs);
            let h = d.response(f).norm();
            // 30 s: the slowest pole (0.4 Hz, ζ = 0.71) has decayed by e^-53 well before the
            // last 10 s, which are measured (an integer number of periods for these f).
            let n = (30.0 * fs) as usize;
            let m0 = (20.0 * fs) as usize;
            let mut sum_sq = 0.0;
            for i in 0..n {
                let x = (2.0 * std::f64::consts::PI * f * i as f64 / fs).sin();
                let y = d.process(x);
                if i >= m0 {
                    sum_sq += y * y;
                }
            }
            let amp = (2.0 * sum_sq / (n - m0) as f64).sqrt();
            // 1e-9: steady-state response of a stable linear filter, summed over whole periods.
            assert!(
                rel(amp, h) < 1e-9,
                "{} at {f} Hz: amplitude {amp} vs |H| {h}",
                w.name()
            );
            // 1 %: the discretisation error below 50 Hz (test above).
            assert!(
                rel(amp, w.magnitude(f)) < 0.01,
                "{} at {f} Hz: {amp} vs |W| {}",
                w.name(),
                w.magnitude(f)
            );
        }
    }
}

/// A sample rate that puts a weighting section at or above Nyquist is refused as bad input
/// (both discretisations share the rule).
#[test]
fn too_low_sample_rate_is_an_error() {
    for w in [
        Weighting::EnWb,
        Weighting::EnWd,
        Weighting::EnWc,
        Weighting::IsoWk,
        Weighting::IsoWb,
    ] {
        assert!((w.min_sample_rate_hz() - 200.0).abs() < 1e-9);
        for m in Discretisation::ALL {
            let e = w.digital_with(200.0, m).unwrap_err();
            assert!(e.is_invalid_input());
            assert!(e.to_string().contains("fs_hz"), "{e}");
            assert!(w.digital_with(200.5, m).is_ok());
        }
    }
    // B_W: its highest pole at 313.3 rad/s (49.86 Hz).
    assert!((Weighting::SperlingBw.min_sample_rate_hz() - 99.72).abs() < 0.01);
    assert!(Weighting::SperlingBw.digital(99.0).is_err());
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(Weighting::EnWb.digital(bad).unwrap_err().is_invalid_input());
    }
}

/// Reset returns the filter to rest: the same input gives the same output again.
#[test]
fn reset_restores_rest_state() {
    let mut d = Weighting::EnWb.digital(500.0).unwrap();
    let x: Vec<f64> = (0..2000)
        .map(|i| ((i * 7919) % 101) as f64 / 101.0 - 0.5)
        .collect();
    let y1 = d.process_slice(&x);
    d.reset();
    let y2 = d.process_slice(&x);
    assert_eq!(y1, y2);
}

mod properties {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(32))]
        /// The digital weighting is linear: filter(αx + βy) = α·filter(x) + β·filter(y).
        #[test]
        fn digital_filter_is_linear(
            x in proptest::collection::vec(-10.0f64..10.0, 200),
            y in proptest::collection::vec(-10.0f64..10.0, 200),
            alpha in -3.0f64..3.0, beta in -3.0f64..3.0, wi in 0usize..7,
        ) {
            let w = Weighting::ALL[wi];
            let d = w.digital(1000.0).unwrap();
            let fx = d.clone().process_slice(&x);
            let fy = d.clone().process_slice(&y);
            let z: Vec<f64> = x.iter().zip(&y).map(|(a, b)| alpha * a + beta * b).collect();
            let fz = d.clone().process_slice(&z);
            for i in 0..z.len() {
                let expect = alpha * fx[i] + beta * fy[i];
                // Rounding of a few multiply-adds per section on values of order 100.
                prop_assert!((fz[i] - expect).abs() <= 1e-9 * (1.0 + expect.abs()));
            }
        }
    }
}

/// At fs = 2000 Hz (errors quartered, second-order convergence) every weighting's pre-warped
/// bilinear filter is within 1 % of the analog response up to 80 Hz.
#[test]
fn digital_within_one_percent_to_80_hz_at_2000_hz() {
    for w in Weighting::ALL {
        let (e, f) = worst_error(w, 2000.0, 80.0);
        eprintln!(
            "{:14} fs=2000: worst to 80 Hz {:+.3} % at {f:.1} Hz",
            w.name(),
            100.0 * e
        );
        assert!(e.abs() < 0.01, "{}: {e} at {f} Hz", w.name());
    }
}

/// Filters and accumulators can be moved to and shared between threads (parallel sweeps).
#[test]
fn types_are_send_and_sync() {
    fn check<T: Send + Sync + Clone>() {}
    check::<railride::signal::SosFilter>();
    check::<railride::signal::WelchAccumulator>();
    check::<railride::comfort::ComfortAccumulator>();
}
