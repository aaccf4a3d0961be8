//! Welch PSD: equal to `scipy.signal.welch` on the reference vector, Parseval-type checks on a
//! sine and on white noise, streaming equal to batch, and bad input.

use railride::signal::{WelchAccumulator, welch};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

/// `x[n] = sin(0.3 n) + 0.5 sin(1.7 n + 0.2) + 0.1·((7919 n) mod 101)/101` (reference/welch.md).
fn test_vector() -> Vec<f64> {
    (0..1000u64)
        .map(|n| {
            let nf = n as f64;
            (0.3 * nf).sin()
                + 0.5 * (1.7 * nf + 0.2).sin()
                + 0.1 * ((7919 * n) % 101) as f64 / 101.0
        })
        .collect()
}

/// `scipy.signal.welch(x, fs=50, window='hann', nperseg=64, noverlap=32)` (scipy 1.17.1), all
/// 33 bins, from `/work/shared/reference/reference-values.json`, block `c_welch_test_vector`.
const SCIPY_P: [f64; 33] = [
    0.00021860975478853994,
    4.960871917870819e-05,
    0.08976935163466893,
    0.4251159933806011,
    0.12546438512301256,
    5.214946481359685e-05,
    5.647231443602912e-06,
    2.9402380400942427e-06,
    4.3797612308446055e-06,
    4.02999974414934e-06,
    9.778734759233262e-06,
    2.8517657434046823e-05,
    0.0001088575350536406,
    4.7965293267286214e-05,
    5.3676252068025645e-05,
    8.880739679811527e-05,
    0.008175878918985297,
    0.09369884166421455,
    0.057237262006711816,
    0.0007952456214235564,
    3.123019515313016e-05,
    6.704480495324484e-06,
    7.06434499606294e-06,
    8.759174622534177e-06,
    2.7907799966929327e-05,
    0.00012364475658234027,
    0.0004329901515929338,
    0.00010743543724048083,
    1.2841280916066814e-05,
    4.809420404756559e-06,
    4.713867217743737e-06,
    2.7236132975988696e-06,
    1.7557696502110785e-06,
];

/// Welch equals scipy.signal.welch on the deterministic reference vector, bin by bin.
#[test]
fn matches_scipy_reference_vector() {
    let x = test_vector();
    // The vector itself (reference x_check): guards the formula transcription.
    assert!((x[0] - 0.09933466539753061).abs() < 1e-15);
    assert!((x[1] - 0.8092643099109874).abs() < 1e-15);
    assert!((x[999] - -0.44913611780918555).abs() < 1e-14);
    let p = welch(&x, 50.0, 64, 32).unwrap();
    assert_eq!(p.density.len(), 33);
    let mut worst = 0.0_f64;
    for (i, (got, want)) in p.density.iter().zip(SCIPY_P).enumerate() {
        assert!((p.frequency_hz[i] - i as f64 * 0.78125).abs() < 1e-12);
        let e = (got - want).abs() / want;
        worst = worst.max(e);
        // 1e-10 relative: an FFT in f64 differs from scipy's by ≤ 1e-13 per bin (welch.md);
        // the issue asks for < 1e-9.
        assert!(e < 1e-10, "bin {i}: {got} vs {want} (rel {e:.2e})");
    }
    eprintln!("Welch vs scipy reference vector: max relative error {worst:.2e}");
    // Σ P·Δf from the reference, same tolerance.
    assert!((p.sum_times_df() - 0.626331645844042).abs() / 0.626331645844042 < 1e-10);
}

/// The streaming accumulator has K = (N − noverlap)/hop segments and equals the batch result.
#[test]
fn accumulator_counts_segments_like_scipy() {
    let x = test_vector();
    let mut acc = WelchAccumulator::new(50.0, 64, 32).unwrap();
    for &v in &x {
        acc.push(v);
    }
    assert_eq!(acc.n_segments(), 30); // (1000 − 32) / 32 = 30
    assert_eq!(acc.finish().unwrap(), welch(&x, 50.0, 64, 32).unwrap());
}

/// A sine of amplitude A has Σ P·Δf = A²/2 (power of a line).
#[test]
fn sine_integrates_to_half_amplitude_squared() {
    // reference/welch.md sanity check: A = 2, 10 Hz, fs = 200, nperseg = 1024, 2^16 samples.
    let (a, f, fs) = (2.0, 10.0, 200.0);
    let x: Vec<f64> = (0..1 << 16)
        .map(|i| a * (2.0 * std::f64::consts::PI * f * i as f64 / fs).sin())
        .collect();
    let p = welch(&x, fs, 1024, 512).unwrap();
    let total = p.sum_times_df();
    eprintln!("sine A=2: sum P df = {total:.6} (A^2/2 = 2)");
    // 1e-3: per segment Σ(x·w)² = (A²/2)·Σw² up to an oscillating term of relative size
    // ~1/nperseg that averages out over segments; the mean removal takes a little more.
    assert!(
        (total - a * a / 2.0).abs() / (a * a / 2.0) < 1e-3,
        "{total}"
    );
    // The peak sits at the sine's bin (10 Hz = bin 51.2 at Δf = 0.195 Hz: bins 51 and 52).
    let imax = (0..p.density.len())
        .max_by(|&i, &j| p.density[i].total_cmp(&p.density[j]))
        .unwrap();
    assert!((p.frequency_hz[imax] - f).abs() < p.df_hz());
}

/// Unit white noise has a flat one-sided density 2σ²/fs.
#[test]
fn white_noise_is_flat_at_two_sigma_squared_over_fs() {
    let fs = 200.0;
    let mut rng = ChaCha8Rng::seed_from_u64(12299);
    let x: Vec<f64> = (0..1 << 16)
        .map(|_| StandardNormal.sample(&mut rng))
        .collect();
    let var = x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64
        - (x.iter().sum::<f64>() / x.len() as f64).powi(2);
    let p = welch(&x, fs, 1024, 512).unwrap();
    let interior = &p.density[1..p.density.len() - 1];
    let mean = interior.iter().sum::<f64>() / interior.len() as f64;
    let level = 2.0 * var / fs;
    eprintln!("white noise: mean interior P = {mean:.6e}, 2 sigma^2/fs = {level:.6e}");
    // 2 %: 127 segments × 511 bins, per-bin relative std ≈ 0.07, mean over ~340 independent
    // bins ≈ 0.4 %; 2 % is 5 standard deviations.
    assert!((mean - level).abs() / level < 0.02);
    // Flat: the lower and the upper half of the band agree within 3 % (≈ 5σ of each half-mean).
    let half = interior.len() / 2;
    let lo = interior[..half].iter().sum::<f64>() / half as f64;
    let hi = interior[half..].iter().sum::<f64>() / (interior.len() - half) as f64;
    assert!((lo - hi).abs() / level < 0.03, "{lo} vs {hi}");
}

/// An odd segment length doubles every bin above DC (no Nyquist bin): the density still sums
/// to the variance of white noise.
#[test]
fn odd_segment_length_sums_to_variance() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let x: Vec<f64> = (0..50_000)
        .map(|_| StandardNormal.sample(&mut rng))
        .collect();
    let var = x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64;
    let p = welch(&x, 100.0, 255, 127).unwrap();
    assert_eq!(p.density.len(), 128);
    // 2 %: statistical scatter of the total (≈ 0.5 %) plus the DC bin removed by detrending.
    assert!(
        (p.sum_times_df() - var).abs() / var < 0.02,
        "{} vs {var}",
        p.sum_times_df()
    );
}

/// Bad input is an invalid-input error naming the field: short record, bad overlap, bad rate,
/// non-finite sample.
#[test]
fn bad_input_is_reported() {
    let x = test_vector();
    let e = welch(&x[..63], 50.0, 64, 32).unwrap_err();
    assert!(
        e.is_invalid_input() && e.to_string().contains("nperseg"),
        "{e}"
    );
    assert!(welch(&x, 50.0, 64, 64).unwrap_err().is_invalid_input());
    assert!(welch(&x, 50.0, 1, 0).unwrap_err().is_invalid_input());
    assert!(welch(&x, 0.0, 64, 32).unwrap_err().is_invalid_input());
    assert!(welch(&x, f64::NAN, 64, 32).unwrap_err().is_invalid_input());
    let mut y = x.clone();
    y[500] = f64::NAN;
    let e = welch(&y, 50.0, 64, 32).unwrap_err();
    assert!(
        e.is_invalid_input() && e.to_string().contains("x[500]"),
        "{e}"
    );
}

mod properties {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]
        /// Streaming and batch Welch give bit-identical densities for any segmentation.
        #[test]
        fn streaming_equals_batch(
            x in proptest::collection::vec(-5.0f64..5.0, 64..600),
            nperseg in 2usize..64, frac in 0.0f64..0.99,
        ) {
            let noverlap = ((nperseg as f64) * frac) as usize;
            prop_assume!(x.len() >= nperseg);
            let mut acc = WelchAccumulator::new(10.0, nperseg, noverlap).unwrap();
            for &v in &x { acc.push(v); }
            let batch = welch(&x, 10.0, nperseg, noverlap).unwrap();
            prop_assert_eq!(acc.finish().unwrap(), batch);
            let hop = nperseg - noverlap;
            prop_assert_eq!(acc.n_segments() as usize, (x.len() - noverlap) / hop);
        }

        /// The density scales with the square of the signal and ignores a constant offset
        /// (constant detrend per segment).
        #[test]
        fn scales_quadratically_and_ignores_offset(
            x in proptest::collection::vec(-5.0f64..5.0, 128..400),
            c in 0.1f64..10.0, offset in -100.0f64..100.0,
        ) {
            let p = welch(&x, 20.0, 64, 32).unwrap();
            let y: Vec<f64> = x.iter().map(|v| c * v + offset).collect();
            let q = welch(&y, 20.0, 64, 32).unwrap();
            let peak = p.density.iter().cloned().fold(0.0, f64::max);
            for (a, b) in p.density.iter().zip(&q.density) {
                // Rounding: the offset (≤ 100) is removed by the mean, leaving ~1e-14 absolute
                // error relative to the signal scale.
                prop_assert!((c * c * a - b).abs() <= 1e-9 * c * c * peak + 1e-20);
            }
        }
    }
}

/// Welch written out plainly: each segment copied, mean removed, periodic Hann applied, the
/// full-length complex FFT of the real segment (no packing, no split), one-sided `|X|²`
/// averaged and scaled as scipy does.
fn reference_welch(x: &[f64], fs: f64, nperseg: usize, noverlap: usize) -> Vec<f64> {
    use rustfft::num_complex::Complex64;
    let hop = nperseg - noverlap;
    let w: Vec<f64> = (0..nperseg)
        .map(|m| 0.5 - 0.5 * (2.0 * std::f64::consts::PI * m as f64 / nperseg as f64).cos())
        .collect();
    let scale = 1.0 / (fs * w.iter().map(|v| v * v).sum::<f64>());
    let fft = rustfft::FftPlanner::<f64>::new().plan_fft_forward(nperseg);
    let nbins = nperseg / 2 + 1;
    let mut sum = vec![0.0; nbins];
    let k = (x.len() - noverlap) / hop;
    for s in 0..k {
        let seg = &x[s * hop..s * hop + nperseg];
        let mean = seg.iter().sum::<f64>() / nperseg as f64;
        let mut z: Vec<Complex64> = seg
            .iter()
            .zip(&w)
            .map(|(v, w)| Complex64::new((v - mean) * w, 0.0))
            .collect();
        fft.process(&mut z);
        for (s, c) in sum.iter_mut().zip(&z) {
            *s += c.norm_sqr();
        }
    }
    sum.iter()
        .enumerate()
        .map(|(i, s)| {
            let one_sided = if i == 0 || (nperseg.is_multiple_of(2) && i == nbins - 1) {
                1.0
            } else {
                2.0
            };
            s * scale * one_sided / k as f64
        })
        .collect()
}

/// The streaming estimator (linear segment buffer, windowing into the packed half-length
/// transform, the split sharing each bin pair) against the plain reference above, on white
/// noise with a DC offset, for the comfort segmentation (5000/2500 at 1 kHz), an odd hop and
/// an odd segment length, pushed in uneven slices: equal to 1e-12 of the peak density (two
/// FFT algorithms of ~13 rounding stages each differ by a few 1e-16 of the peak).
#[test]
fn streaming_welch_equals_a_plain_reference_welch() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let x: Vec<f64> = (0..61_003)
        .map(|k| {
            let n: f64 = StandardNormal.sample(&mut rng);
            0.7 + n + (0.013 * k as f64).sin()
        })
        .collect();
    for (nperseg, noverlap) in [(5000, 2500), (1000, 333), (777, 400), (64, 0)] {
        let want = reference_welch(&x, 1000.0, nperseg, noverlap);
        let mut acc = WelchAccumulator::new(1000.0, nperseg, noverlap).unwrap();
        let (mut k, mut step) = (0, 1);
        while k < x.len() {
            let end = (k + step).min(x.len());
            acc.push_slice(&x[k..end]);
            k = end;
            step = (step * 5 + 17) % 3001 + 1;
        }
        let got = acc.finish().unwrap().density;
        let peak = want.iter().copied().fold(0.0, f64::max);
        assert_eq!(got.len(), want.len());
        for (i, (g, w)) in got.iter().zip(&want).enumerate() {
            assert!(
                (g - w).abs() <= 1e-12 * peak,
                "nperseg {nperseg} bin {i}: {g} vs {w}"
            );
        }
        // One sample at a time gives the same bits as the slices.
        let batch = welch(&x, 1000.0, nperseg, noverlap).unwrap().density;
        assert_eq!(batch, got);
    }
}
