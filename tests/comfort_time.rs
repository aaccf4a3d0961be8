//! Comfort indices from time traces: a stationary sine by hand, block and percentile logic,
//! continuous comfort, Gaussian P95/rms, streaming = batch, bad input.

use railride::comfort::{self, ComfortAccumulator, block_rms, evaluate, quantile_linear};
use railride::signal::Weighting;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use std::f64::consts::{PI, SQRT_2};

/// `|W(5 Hz)|` from reference-values.json `a_weighting_spot_values` (independent numbers).
const EN_WB_5HZ: f64 = 0.957032924645;
const ISO_WK_5HZ: f64 = 1.03882565199;
const SPERLING_BS_5HZ: f64 = 0.812836093818;

fn sine(a: f64, f: f64, fs: f64, seconds: f64) -> Vec<f64> {
    let n = (seconds * fs).round() as usize;
    (0..n)
        .map(|i| a * (2.0 * PI * f * i as f64 / fs).sin())
        .collect()
}

/// A stationary 5 Hz sine of amplitude 1 m/s² gives N_MV^Z, a_w and Wz as computed by hand.
#[test]
fn stationary_sine_by_hand() {
    let (a, f, fs) = (1.0, 5.0, 1000.0);
    let c = evaluate(&sine(a, f, fs, 300.0), fs).unwrap();
    let by_hand_wb = a * EN_WB_5HZ / SQRT_2; // 0.676729 m/s²
    let n_mvz = 6.0 * by_hand_wb; // 4.0604
    let a_w = a * ISO_WK_5HZ / SQRT_2; // 0.734559 m/s²
    let wz = (SQRT_2 * 100.0 * a * SPERLING_BS_5HZ / SQRT_2).powf(0.3); // 3.7413
    eprintln!(
        "sine 1 m/s2 at 5 Hz: N_MV^Z {:.5} (hand {n_mvz:.5}), a_w {:.5} (hand {a_w:.5}), Wz {:.5} (hand {wz:.5}), Wz lines {:.5}",
        c.n_mvz,
        c.a_w_iso,
        c.wz,
        c.wz_lines.unwrap()
    );
    let rel = |x: f64, y: f64| (x - y).abs() / y;
    // Plain rms: 1500 whole periods, exact to rounding.
    assert!(rel(c.rms_m_s2, a / SQRT_2) < 1e-9);
    // P95 of 60 steady blocks: only the first block carries the start-up transient, and the
    // linear interpolation (index 56.05) uses sorted blocks 57 and 58; the digital |Wb| at 5 Hz
    // is 1.05e-5 above the analog value (matched discretisation, tests/signal_matched.rs).
    assert!(
        rel(c.a_zp95_wb_m_s2, by_hand_wb) < 1e-4,
        "{}",
        c.a_zp95_wb_m_s2
    );
    assert!(rel(c.n_mvz, n_mvz) < 1e-4);
    // Whole-record values include the start-up transient (≈ 1 s of the 0.4 Hz high-pass out
    // of 300 s): 1e-3.
    assert!(rel(c.rms_wb_m_s2, by_hand_wb) < 1e-3);
    assert!(rel(c.a_w_iso, a_w) < 1e-3);
    // Wz = a^0.3: a 1e-3 error in the B_S rms is 3e-4 in Wz.
    assert!(rel(c.wz, wz) < 1e-3);
    // Sperling's single-frequency formula with F(5 Hz) = 0.325·25, peak 100 cm/s²: B_S is a fit
    // to it (0.3 % apart at 5 Hz in B, 0.1 % in Wz); 0.5 %.
    let wz_sperling = 0.896 * (100.0_f64.powi(3) * 0.325 * f * f / f).powf(0.1);
    assert!(rel(c.wz, wz_sperling) < 5e-3, "{} vs {wz_sperling}", c.wz);
    // Line form: the periodic Hann window spreads a sine on bin 25 (Δf = 0.2 Hz) over bins
    // 24, 25, 26 with power fractions 1/6, 2/3, 1/6 exactly (25 whole periods per segment).
    let lines = [(4.8, 1.0 / 6.0), (5.0, 2.0 / 3.0), (5.2, 1.0 / 6.0)];
    let sum: f64 = lines
        .iter()
        .map(|&(fl, frac)| (100.0 * a * f64::sqrt(frac)).powi(3) * 0.325 * fl * fl / fl)
        .sum();
    let wz_lines = 0.896 * sum.powf(0.1); // 3.6032
    assert!(
        rel(c.wz_lines.unwrap(), wz_lines) < 1e-9,
        "{:?} vs {wz_lines}",
        c.wz_lines
    );
    assert_eq!(c.n_blocks, 60);
    assert_eq!(c.n_mvz_scale, "uncomfortable");
    assert_eq!(c.a_w_iso_scale, "fairly uncomfortable");
    assert_eq!(
        c.wz_scale,
        "extremely irregular, unpleasant, not tolerable for a long time"
    );
    assert!(!c.p95_from_rms);
    // The Welch PSD of the trace integrates to the mean square (A²/2) and the Wb one to the
    // Wb mean square; both at 0.2 Hz resolution.
    let psd = c.psd.as_ref().unwrap();
    assert!((psd.df_hz() - 0.2).abs() < 1e-12);
    assert!(rel(psd.sum_times_df(), 0.5) < 1e-6);
    assert!(
        rel(
            c.psd_wb.as_ref().unwrap().sum_times_df(),
            by_hand_wb * by_hand_wb
        ) < 2e-3
    );
}

/// Block rms and the linear 95th percentile reproduce numpy's numbers.
#[test]
fn block_and_percentile_logic() {
    // numpy.percentile(range(1, 61), 95) = 57.05; ([1,2,3,4], 95) = 3.85; ([3,1,2], 50) = 2.
    let v: Vec<f64> = (1..=60).map(f64::from).collect();
    assert!((quantile_linear(&v, 0.95).unwrap() - 57.05).abs() < 1e-12);
    assert!((quantile_linear(&[4.0, 2.0, 3.0, 1.0], 0.95).unwrap() - 3.85).abs() < 1e-12);
    assert_eq!(quantile_linear(&[3.0, 1.0, 2.0], 0.5), Some(2.0));
    assert_eq!(quantile_linear(&[0.7], 0.95), Some(0.7));
    assert_eq!(quantile_linear(&[], 0.95), None);
    // Blocks of constants: the rms of each is the constant; a trailing partial block is dropped.
    let x: Vec<f64> = (0..23).map(|i| [1.0, -2.0, 3.0, 4.0, 9.0][i / 5]).collect();
    assert_eq!(block_rms(&x, 5), vec![1.0, 2.0, 3.0, 4.0]);
}

/// The accumulator's 5-s blocks, P95 and Cc(t) are those of the Wb-filtered signal, and an
/// amplitude-stepped sine gives the block P95 by hand.
#[test]
fn accumulator_blocks_follow_the_weighted_signal() {
    let fs = 500.0;
    let f = 8.0; // 40 whole periods per 5-s block: amplitude changes at zero crossings.
    let nb = comfort::block_len(fs);
    assert_eq!(nb, 2500);
    // Amplitudes 0.1·(1 + k), k = 0..59, in a scrambled order (k ↦ 37k mod 60).
    let amp: Vec<f64> = (0..60)
        .map(|k| 0.1 * (1.0 + ((37 * k) % 60) as f64))
        .collect();
    let x: Vec<f64> = (0..60 * nb + 1234)
        .map(|i| amp[(i / nb).min(59)] * (2.0 * PI * f * i as f64 / fs).sin())
        .collect();
    let mut acc = ComfortAccumulator::new(fs).unwrap();
    let mut wb = Weighting::EnWb.digital(fs).unwrap();
    let mut y = Vec::with_capacity(x.len());
    for (i, &v) in x.iter().enumerate() {
        let got = acc.push(v);
        let want = wb.process(v);
        assert_eq!(got, want, "push returns the Wb sample");
        y.push(want);
        let n = i + 1;
        match acc.continuous_comfort() {
            None => assert!(n < nb),
            Some(cc) => {
                assert!(n >= nb);
                if n % 997 == 0 || n == nb {
                    let tail = &y[n - nb..n];
                    let direct = (tail.iter().map(|v| v * v).sum::<f64>() / nb as f64).sqrt();
                    // Running sum vs direct sum over the window: rounding only.
                    assert!(
                        (cc - direct).abs() <= 1e-10 * direct,
                        "Cc at n={n}: {cc} vs {direct}"
                    );
                }
            }
        }
    }
    let c = acc.finish().unwrap();
    let blocks = block_rms(&y, nb);
    assert_eq!(c.n_blocks, 60);
    for (a, b) in c.block_rms_wb_m_s2.iter().zip(&blocks) {
        assert!((a - b).abs() <= 1e-12 * b);
    }
    assert_eq!(c.a_zp95_wb_m_s2, quantile_linear(&blocks, 0.95).unwrap());
    // By hand: sorted amplitudes 0.1..6.0, index 0.95·59 = 56.05 → 5.705, times |Wb(8 Hz)|/√2
    // (|Wb(8)| = 1.05592530516, reference spot value). 0.5 %: each amplitude step leaves a
    // short filter transient inside the next block.
    let hand = 5.705 * 1.05592530516 / SQRT_2;
    assert!(
        (c.a_zp95_wb_m_s2 - hand).abs() / hand < 5e-3,
        "{} vs {hand}",
        c.a_zp95_wb_m_s2
    );
    // Cc max is the largest 5-s window, at least the largest block.
    let max_block = blocks.iter().cloned().fold(0.0, f64::max);
    assert!(c.cc_max_m_s2.unwrap() >= max_block * (1.0 - 1e-12));
    // Duration counts every sample, blocks drop the trailing 1234.
    assert!((c.duration_s.unwrap() - (60 * nb + 1234) as f64 / fs).abs() < 1e-12);
}

/// Standard normal CDF via `erfc` (Abramowitz & Stegun 7.1.26, |error| < 1.5e-7).
fn normal_cdf(z: f64) -> f64 {
    let x = z.abs() / SQRT_2;
    let t = 1.0 / (1.0 + 0.3275911 * x);
    let poly = t
        * (0.254829592
            + t * (-0.284496736 + t * (1.421413741 + t * (-1.453152027 + t * 1.061405429))));
    let erfc = poly * (-x * x).exp();
    if z >= 0.0 {
        1.0 - 0.5 * erfc
    } else {
        0.5 * erfc
    }
}

/// Expected linear 95th percentile of `n` block rms values over the rms, for 5-s blocks of
/// Gaussian noise whose block mean square is `χ²_ν/ν` (`ν = 2·B·T`, bandwidth B): the
/// interpolated order statistic at rank `h = 0.95·(n − 1) + 1` sits on average at the
/// quantile `h/(n + 1)` of the parent distribution; Wilson–Hilferty for `χ²`, square root for
/// rms.
fn p95_over_rms_theory(nu: f64, n: usize) -> f64 {
    let q = (0.95 * (n as f64 - 1.0) + 1.0) / (n as f64 + 1.0);
    let (mut lo, mut hi) = (-10.0, 10.0);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if normal_cdf(mid) < q {
            lo = mid
        } else {
            hi = mid
        }
    }
    let z = 0.5 * (lo + hi);
    let c = 2.0 / (9.0 * nu);
    ((1.0 - c + z * c.sqrt()).powi(3)).sqrt()
}

/// Band-limited (1–12 Hz) Gaussian noise: P95 of 5-s block rms over rms ≈ 1.11.
#[test]
fn gaussian_noise_p95_over_rms() {
    // Exactly Gaussian and band-limited: white Gaussian noise with the FFT bins outside
    // 1–12 Hz set to zero (a linear map of Gaussian samples).
    let fs = 100.0;
    let n = 30_000; // 300 s: 60 blocks, the standard's 5-min zone
    let mut planner = realfft::RealFftPlanner::<f64>::new();
    let fwd = planner.plan_fft_forward(n);
    let inv = planner.plan_fft_inverse(n);
    let mut ratios = Vec::new();
    for seed in 0..20u64 {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut x: Vec<f64> = (0..n).map(|_| StandardNormal.sample(&mut rng)).collect();
        let mut spec = fwd.make_output_vec();
        fwd.process(&mut x, &mut spec).unwrap();
        for (k, c) in spec.iter_mut().enumerate() {
            let f = k as f64 * fs / n as f64;
            if !(1.0..=12.0).contains(&f) {
                *c = realfft::num_complex::Complex64::new(0.0, 0.0);
            }
        }
        inv.process(&mut spec, &mut x).unwrap();
        let rms = (x.iter().map(|v| v * v).sum::<f64>() / n as f64).sqrt();
        let blocks = block_rms(&x, comfort::block_len(fs));
        ratios.push(quantile_linear(&blocks, 0.95).unwrap() / rms);
    }
    let mean = ratios.iter().sum::<f64>() / ratios.len() as f64;
    let theory = p95_over_rms_theory(2.0 * 11.0 * 5.0, 60); // ≈ 1.102
    eprintln!(
        "1-12 Hz Gaussian noise, 300 s: mean P95/rms over 20 seeds {mean:.4} (theory {theory:.4}; comfort.md example 1.105)"
    );
    // 0.01: scatter of the mean of 20 seeds (single-seed std ≈ 0.018, mean ≈ 0.004) and the
    // approximations of the theory (Wilson–Hilferty, rank-to-quantile).
    assert!((mean - theory).abs() < 0.01);
    // comfort.md §2 example (one realisation, 1.105): ±0.02, a single seed's scatter.
    assert!((mean - 1.105).abs() < 0.02);
}

/// Through the whole accumulator, white Gaussian noise gives P95/rms of the Wb signal as
/// predicted by the equivalent bandwidth of |Wb|² (broader than 1–12 Hz, so nearer 1).
#[test]
fn white_noise_through_wb_p95_over_rms() {
    let fs = 250.0;
    // Equivalent noise bandwidth B = (∫|W|²)² / ∫|W|⁴ over 0–fs/2 of the digital filter.
    let d = Weighting::EnWb.digital(fs).unwrap();
    let (mut s2, mut s4) = (0.0, 0.0);
    let df = 0.01;
    let mut f = df / 2.0;
    while f < fs / 2.0 {
        let m2 = d.response(f).norm_sqr();
        s2 += m2 * df;
        s4 += m2 * m2 * df;
        f += df;
    }
    let b = s2 * s2 / s4;
    let theory = p95_over_rms_theory(2.0 * b * 5.0, 60);
    let mut ratios = Vec::new();
    for seed in 100..106u64 {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let x: Vec<f64> = (0..(300.0 * fs) as usize)
            .map(|_| StandardNormal.sample(&mut rng))
            .collect();
        let c = evaluate(&x, fs).unwrap();
        ratios.push(c.a_zp95_wb_m_s2 / c.rms_wb_m_s2);
    }
    let mean = ratios.iter().sum::<f64>() / ratios.len() as f64;
    eprintln!(
        "white noise through Wb: B_eq {b:.2} Hz, mean P95/rms {mean:.4} (theory {theory:.4})"
    );
    // 0.012: scatter of the mean of 6 seeds (single-seed std ≈ 0.012, mean ≈ 0.005), Wb's
    // non-flat spectrum (χ² only approximate) and the theory's approximations.
    assert!((mean - theory).abs() < 0.012);
}

/// The batch evaluation is the accumulator over the slice (identical numbers).
#[test]
fn batch_equals_streaming() {
    let fs = 400.0;
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let x: Vec<f64> = (0..(12.0 * fs) as usize)
        .map(|_| StandardNormal.sample(&mut rng))
        .collect();
    let mut acc = ComfortAccumulator::new(fs).unwrap();
    for &v in &x {
        acc.push(v);
    }
    assert_eq!(acc.finish().unwrap(), evaluate(&x, fs).unwrap());
}

/// Bad input: a record shorter than one 5-s block, a non-finite sample, a sample rate too
/// low for the weightings — each an invalid-input error naming the field.
#[test]
fn bad_input_is_reported() {
    let fs = 1000.0;
    let short = sine(1.0, 5.0, fs, 4.999);
    let e = evaluate(&short, fs).unwrap_err();
    assert!(e.is_invalid_input());
    assert!(e.to_string().contains("5-s"), "{e}");
    let mut x = sine(1.0, 5.0, fs, 10.0);
    x[1234] = f64::INFINITY;
    let e = evaluate(&x, fs).unwrap_err();
    assert!(
        e.is_invalid_input() && e.to_string().contains("a_m_s2[1234]"),
        "{e}"
    );
    let mut acc = ComfortAccumulator::new(fs)
        .unwrap()
        .with_source("comfort at centre");
    assert!(acc.push(f64::NAN).is_nan());
    let e = acc.finish().unwrap_err();
    assert!(e.to_string().starts_with("comfort at centre"), "{e}");
    for bad_fs in [200.0, 100.0, 0.0, -5.0, f64::NAN] {
        let e = ComfortAccumulator::new(bad_fs).unwrap_err();
        assert!(e.is_invalid_input(), "fs {bad_fs}: {e}");
        assert!(e.to_string().contains("fs_hz"), "{e}");
    }
}

/// The JSON record carries the indices and their words, not the PSDs.
#[test]
fn serialises_indices() {
    let c = evaluate(&sine(0.3, 8.0, 500.0, 20.0), 500.0).unwrap();
    let v = serde_json::to_value(&c).unwrap();
    for key in [
        "rms_m_s2",
        "rms_wb_m_s2",
        "n_mvz",
        "n_mvz_scale",
        "wz",
        "wz_scale",
        "a_w_iso",
        "a_w_iso_scale",
        "p95_from_rms",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert!(v.get("psd").is_none() && v.get("psd_wb").is_none());
}

mod properties {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(16))]
        /// The indices are homogeneous: scaling the acceleration by c scales every rms,
        /// a_ZP95 and N_MV^Z by c, and Wz by c^0.3.
        #[test]
        fn indices_scale_with_amplitude(seed in 0u64..1000, c in 0.05f64..20.0) {
            let fs = 250.0;
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let x: Vec<f64> = (0..(11.0 * fs) as usize).map(|_| StandardNormal.sample(&mut rng)).collect();
            let y: Vec<f64> = x.iter().map(|v| c * v).collect();
            let (p, q) = (evaluate(&x, fs).unwrap(), evaluate(&y, fs).unwrap());
            // Rounding only: the filters are linear and the statistics homogeneous.
            let close = |a: f64, b: f64| (a - b).abs() <= 1e-10 * b.abs();
            prop_assert!(close(c * p.rms_m_s2, q.rms_m_s2));
            prop_assert!(close(c * p.rms_wb_m_s2, q.rms_wb_m_s2));
            prop_assert!(close(c * p.a_zp95_wb_m_s2, q.a_zp95_wb_m_s2));
            prop_assert!(close(c * p.n_mvz, q.n_mvz));
            prop_assert!(close(c * p.a_w_iso, q.a_w_iso));
            prop_assert!(close(c.powf(0.3) * p.wz, q.wz));
            prop_assert!(close(c * p.cc_max_m_s2.unwrap(), q.cc_max_m_s2.unwrap()));
        }
    }
}
