//! Matched discretisation (the default, `Weighting::digital`): magnitude against the analog
//! weighting at 400/500/1000/2000 Hz, exactness at the match frequencies, matched-z poles,
//! minimum phase, steady sines, phase against the analog weighting, and the error table of both
//! methods (printed for docs/comfort.md).

use railride::signal::{AnalogSos, Discretisation, SosFilter, Weighting};
use realfft::num_complex::Complex64;
use std::f64::consts::PI;

fn matched(w: Weighting, fs: f64) -> SosFilter {
    w.digital_with(fs, Discretisation::Matched).unwrap()
}

/// Worst relative magnitude error `|H|/|W| − 1` (signed) and where, on a log grid (ratio
/// 1.002, i.e. 0.2 % spacing, finer than any feature of the error curve) from `f_min` to
/// `f_max`, `f_max` included.
fn worst_error(d: &SosFilter, w: Weighting, f_min: f64, f_max: f64) -> (f64, f64) {
    let mut worst = (0.0_f64, f_min);
    let mut f = f_min;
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

/// The requirement: at fs = 1000 Hz every matched weighting is within 1 % of the analog
/// |W| from 0.5 to 80 Hz.
#[test]
fn matched_within_one_percent_to_80_hz_at_1000_hz() {
    for w in Weighting::ALL {
        let (e, f) = worst_error(&matched(w, 1000.0), w, 0.5, 80.0);
        eprintln!(
            "{:14} matched fs=1000: worst 0.5–80 Hz {:+.3} % at {f:.1} Hz",
            w.name(),
            100.0 * e
        );
        // 1 %: the tolerance (measured: ≤ 0.24 %).
        assert!(e.abs() < 0.01, "{}: {e} at {f} Hz", w.name());
    }
}

/// At 400, 500 and 2000 Hz the matched filters also stay within 1 % up to 80 Hz (and within
/// 0.5 % up to 31.5 Hz at 400 Hz and above).
#[test]
fn matched_errors_at_other_rates() {
    for fs in [400.0, 500.0, 2000.0] {
        for w in Weighting::ALL {
            let d = matched(w, fs);
            let (e80, f80) = worst_error(&d, w, 0.5, 80.0);
            let (e31, f31) = worst_error(&d, w, 0.5, 31.5);
            eprintln!(
                "{:14} matched fs={fs}: worst to 31.5 Hz {:+.3} % at {f31:.1} Hz, to 80 Hz {:+.3} % at {f80:.1} Hz",
                w.name(),
                100.0 * e31,
                100.0 * e80
            );
            // 1 % to 80 Hz: the tolerance, met at these rates too (measured ≤ 0.57 %
            // at 400 Hz).
            assert!(e80.abs() < 0.01, "{} fs {fs}: {e80} at {f80} Hz", w.name());
            // 0.5 % to 31.5 Hz: the band of carbody bending and of most weighted energy
            // (measured ≤ 0.2 % at 400 Hz).
            assert!(e31.abs() < 0.005, "{} fs {fs}: {e31} at {f31} Hz", w.name());
        }
    }
}

/// The matched error converges at second order: doubling fs from 1000 to 2000 Hz divides
/// the error at 80 Hz by about 4.
#[test]
fn matched_converges_second_order() {
    // [3.2, 4.4]: the leading interpolation error of |E|² in φ1 = sin²(ω/2) between the match
    // points scales as (ωT)², i.e. 4 per doubling; higher-order terms are 10–20 % at ωT = 0.5.
    for w in Weighting::ALL {
        let e = |fs: f64| (matched(w, fs).response(80.0).norm() / w.magnitude(80.0) - 1.0).abs();
        let ratio = e(1000.0) / e(2000.0);
        eprintln!(
            "{:14} matched error ratio 1000/2000 Hz at 80 Hz: {ratio:.3}",
            w.name()
        );
        assert!((3.2..=4.4).contains(&ratio), "{}: {ratio}", w.name());
    }
}

/// Each matched section reproduces the analog magnitude exactly at its match frequencies:
/// DC (unless the section has a zero at s = 0), fs/4 and fs/2, as many as its relative degree
/// plus one; and nowhere is the product off by more than the cascade's error.
#[test]
fn sections_exact_at_match_frequencies() {
    for fs in [250.0, 1000.0, 5000.0] {
        for w in Weighting::ALL {
            for sec in w.sections().sections {
                let one = AnalogSos {
                    gain: 1.0,
                    sections: vec![sec],
                };
                let d = one.matched(fs, "test").unwrap();
                let deg = |c: [f64; 3]| c.iter().rposition(|&x| x != 0.0).unwrap();
                let dc_zero = sec.b[0] == 0.0;
                let rel_deg = deg(sec.a) - deg(sec.b);
                let all = [0.0, fs / 4.0, fs / 2.0];
                let skip = usize::from(dc_zero);
                for &f in &all[skip..skip + rel_deg + 1] {
                    let (hd, ha) = (d.response(f).norm(), one.response(f).norm());
                    // 1e-10 relative: rounding in the exponentials, the solve and the square
                    // roots of the spectral factorisation.
                    assert!(
                        (hd / ha - 1.0).abs() < 1e-10,
                        "{} fs {fs} section {sec:?} at {f} Hz: {hd} vs {ha}",
                        w.name()
                    );
                }
            }
        }
    }
}

/// The digital poles are the analog poles mapped by z = e^{sT} (exact resonance frequency and
/// damping), the filter is stable and its numerators are minimum phase.
#[test]
fn poles_matched_and_minimum_phase() {
    let fs = 1000.0;
    let t = 1.0 / fs;
    for w in Weighting::ALL {
        let sos = w.sections();
        let d = matched(w, fs);
        for (sec, bq) in sos.sections.iter().zip(d.sections()) {
            let [a0, a1, a2] = sec.a;
            let (p1, p2) = if a2 == 0.0 {
                (Complex64::new(-a0 / a1, 0.0), None)
            } else {
                let disc = Complex64::new(a1 * a1 - 4.0 * a2 * a0, 0.0).sqrt();
                ((-a1 + disc) / (2.0 * a2), Some((-a1 - disc) / (2.0 * a2)))
            };
            let (z1, z2) = ((p1 * t).exp(), p2.map(|p| (p * t).exp()));
            // Denominator 1 + a1 z⁻¹ + a2 z⁻² = (1 − z1 z⁻¹)(1 − z2 z⁻¹).
            let (want_a1, want_a2) = match z2 {
                Some(z2) => (-(z1 + z2).re, (z1 * z2).re),
                None => (-z1.re, 0.0),
            };
            // 1e-12: rounding of exp/cos against the complex exponentials.
            assert!((bq.a[0] - want_a1).abs() < 1e-12, "{}: a1", w.name());
            assert!((bq.a[1] - want_a2).abs() < 1e-12, "{}: a2", w.name());
            // Jury: stable poles (|a2| < 1, |a1| < 1 + a2).
            assert!(bq.a[1].abs() < 1.0 && bq.a[0].abs() < 1.0 + bq.a[1]);
            // Minimum-phase numerator (zeros on or inside the unit circle): Jury's conditions
            // with ≤ for the zeros at z = 1 that the analog zeros at s = 0 map to.
            let [b0, b1, b2] = bq.b;
            let tol = 1e-12 * b0.abs();
            assert!(b0 > 0.0, "{}: b0 {b0}", w.name());
            assert!(b2.abs() <= b0 + tol, "{}: b {:?}", w.name(), bq.b);
            assert!(
                b0 + b1 + b2 >= -tol && b0 - b1 + b2 >= -tol,
                "{}: {:?}",
                w.name(),
                bq.b
            );
        }
    }
}

/// Every weighting has a matched filter at every rate above its minimum, up to 50 kHz: stable
/// poles, a finite response, and accurate magnitude in the comfort band at high rates.
#[test]
fn matched_exists_at_all_rates() {
    for w in Weighting::ALL {
        let mut fs = w.min_sample_rate_hz() * 1.001;
        while fs < 5e4 {
            let d = w.digital(fs);
            assert!(d.is_ok(), "{} at fs {fs}: {:?}", w.name(), d.err());
            let d = d.unwrap();
            for bq in d.sections() {
                assert!(bq.a[1].abs() < 1.0 && bq.a[0].abs() < 1.0 + bq.a[1]);
            }
            for f in [0.5, 10.0, fs / 4.0] {
                assert!(d.response(f).norm().is_finite());
            }
            // Accurate at high rates too (no loss to poles crowding z = 1): 0.1 % at 1 and
            // 10 Hz once fs ≥ 1000 Hz (the error there falls as (f/fs)², measured ≤ 4.2e-5 at
            // 1000 Hz; rounding stays far below at 50 kHz).
            if fs >= 1000.0 {
                for f in [1.0, 10.0] {
                    let e = d.response(f).norm() / w.magnitude(f) - 1.0;
                    assert!(e.abs() < 1e-3, "{} at fs {fs}, {f} Hz: {e}", w.name());
                }
            }
            fs *= 1.07;
        }
    }
}

/// A steady sine through the matched filter comes out scaled by |W(f)| within 1 % (up to
/// 80 Hz at fs = 1000 Hz).
#[test]
fn steady_sine_is_scaled_by_analog_magnitude() {
    let fs = 1000.0;
    for w in Weighting::ALL {
        for f in [1.0, 5.0, 16.0, 40.0, 80.0] {
            let mut d = w.digital(fs).unwrap();
            // 30 s: the slowest pole (0.4 Hz, ζ = 0.71) has decayed by e^-53 before the last
            // 10 s, which are measured (whole periods for these f).
            let n = (30.0 * fs) as usize;
            let m0 = (20.0 * fs) as usize;
            let mut sum_sq = 0.0;
            for i in 0..n {
                let x = (2.0 * PI * f * i as f64 / fs).sin();
                let y = d.process(x);
                if i >= m0 {
                    sum_sq += y * y;
                }
            }
            let amp = (2.0 * sum_sq / (n - m0) as f64).sqrt();
            let h = d.response(f).norm();
            // 1e-9: steady state of a stable linear filter over whole periods.
            assert!(
                (amp / h - 1.0).abs() < 1e-9,
                "{} at {f}: {amp} vs {h}",
                w.name()
            );
            // 1 %: the tolerance on |W|.
            let e = amp / w.magnitude(f) - 1.0;
            assert!(e.abs() < 0.01, "{} at {f} Hz: {e}", w.name());
        }
    }
}

/// Phase against the analog weighting, 0.5–20 Hz (and to 80 Hz): the matched sections alone
/// lead the analog weighting by a nearly constant 0.31–0.39 sample per analog zero at infinity
/// (a minimum-phase numerator replaces the analog roll-off lag); the final all-pass restores
/// the analog group delay at DC, and the phase then agrees to hundredths of a degree — closer
/// than the pre-warped bilinear filter.
#[test]
fn phase_close_to_analog() {
    for fs in [400.0, 1000.0, 2000.0] {
        for w in Weighting::ALL {
            let sos = w.sections();
            let deg = |c: [f64; 3]| c.iter().rposition(|&x| x != 0.0).unwrap();
            // Zeros at infinity of the whole weighting.
            let n_inf: usize = sos.sections.iter().map(|s| deg(s.a) - deg(s.b)).sum();
            let dm = matched(w, fs);
            let db = w
                .digital_with(fs, Discretisation::PrewarpedBilinear)
                .unwrap();
            // The matched sections without the all-pass (the last biquad).
            let n = sos.sections.len();
            assert_eq!(
                dm.sections().len(),
                n + 1,
                "{}: all-pass appended",
                w.name()
            );
            let bare = SosFilter::new(dm.gain(), dm.sections()[..n].to_vec(), fs);
            let ap = dm.sections()[n];
            // All-pass form (α + z⁻¹)/(1 + α z⁻¹), |α| < 1.
            assert!(ap.b == [ap.a[0], 1.0, 0.0] && ap.a[1] == 0.0 && ap.a[0].abs() < 1.0);
            let (mut worst_m, mut worst_b, mut lead_max) = ((0.0_f64, 0.0), 0.0_f64, 0.0_f64);
            let mut worst_80 = 0.0_f64;
            let mut f = 0.5_f64;
            while f <= 80.0 + 1e-9 {
                let a = w.response(f);
                let pm = (dm.response(f) / a).arg().to_degrees();
                if f <= 20.0 + 1e-9 {
                    let pb = (db.response(f) / a).arg().to_degrees();
                    let p_bare = (bare.response(f) / a).arg().to_degrees();
                    if pm.abs() > worst_m.0.abs() {
                        worst_m = (pm, f);
                    }
                    worst_b = worst_b.max(pb.abs());
                    // Lead of the bare sections as a time, in samples.
                    lead_max = lead_max.max(p_bare / 360.0 / f * fs);
                }
                worst_80 = worst_80.max(pm.abs());
                f *= 1.01;
            }
            eprintln!(
                "{:14} fs={fs}: phase(matched) − phase(analog) worst 0.5–20 Hz {:+.4}° at {:.1} Hz, \
                 to 80 Hz {worst_80:.3}°; without the all-pass lead ≤ {lead_max:.2} samples \
                 ({n_inf} zeros at infinity); bilinear ≤ {worst_b:.2}° to 20 Hz",
                w.name(),
                worst_m.0,
                worst_m.1,
            );
            // Bare sections: a lead of at most 0.4 sample per zero at infinity (measured
            // 0.31–0.39) — what the all-pass corrects.
            assert!(
                lead_max > 0.0 && lead_max <= 0.4 * n_inf as f64,
                "{}: {lead_max}",
                w.name()
            );
            // With the all-pass: 0.05° to 20 Hz (measured ≤ 0.03° at 400 Hz, 0.002° at
            // 1000 Hz) and 0.5° to 80 Hz at fs ≥ 1000 Hz (measured ≤ 0.15°).
            assert!(worst_m.0.abs() < 0.05, "{}: {:?}", w.name(), worst_m);
            if fs >= 1000.0 {
                assert!(worst_80 < 0.5, "{}: {worst_80}", w.name());
                // Bilinear, for comparison: within 1° at fs ≥ 1000 Hz (measured ≤ 0.53° at
                // 1000 Hz, 3.3° at 400 Hz).
                assert!(worst_b < 1.0, "{}: {worst_b}", w.name());
            }
        }
    }
}

/// The all-pass has the group delay it is built for: D = (1 − α)/(1 + α) samples at DC equals
/// the analog minus the bare sections' group delay at DC (numerical derivative of the phase at
/// 0.01 Hz).
#[test]
fn all_pass_restores_group_delay_at_dc() {
    let fs = 1000.0;
    for w in Weighting::ALL {
        let dm = matched(w, fs);
        let n = w.sections().sections.len();
        let bare = SosFilter::new(dm.gain(), dm.sections()[..n].to_vec(), fs);
        let alpha = dm.sections()[n].a[0];
        let d = (1.0 - alpha) / (1.0 + alpha);
        // Phase of bare/analog at a low frequency over ω: the lead in samples.
        let f = 0.01;
        let lead = (bare.response(f) / w.response(f)).arg() / (2.0 * PI * f / fs);
        eprintln!(
            "{:14} all-pass D = {d:.5} samples, measured lead {lead:.5}",
            w.name()
        );
        // 1e-3 sample: the lead's own variation between DC and 0.01 Hz (quadratic in f) and
        // rounding of the phase near the 0.4 Hz high-pass zeros.
        assert!((d - lead).abs() < 1e-3, "{}: {d} vs {lead}", w.name());
    }
}

/// Both methods' error table for docs/comfort.md (worst relative magnitude error to 31.5, 50
/// and 80 Hz at 400/500/1000/2000 Hz); asserts only that the matched one is the smaller at
/// 80 Hz for fs ≥ 500 Hz, the reason it is the default.
#[test]
fn error_table_both_methods() {
    for w in Weighting::ALL {
        for fs in [400.0, 500.0, 1000.0, 2000.0] {
            let mut line = format!("| {} | {fs} |", w.name());
            let mut e80 = [0.0; 2];
            for (k, m) in Discretisation::ALL.iter().enumerate() {
                let d = w.digital_with(fs, *m).unwrap();
                for fmax in [31.5, 50.0, 80.0] {
                    let (e, _) = worst_error(&d, w, 0.5, fmax);
                    line += &format!(" {:+.2} % |", 100.0 * e);
                    if fmax == 80.0 {
                        e80[k] = e.abs();
                    }
                }
            }
            eprintln!("{line}");
            if fs >= 500.0 {
                assert!(e80[0] < e80[1], "{} fs {fs}: {e80:?}", w.name());
            }
        }
    }
}
