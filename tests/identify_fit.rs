//! Weighted least squares (Levenberg–Marquardt) and its statistics on closed-form models: a
//! two-mass chain whose frequencies are the roots of a quadratic, an exponential decay, a
//! straight line. What is checked: recovery of known parameters from noisy targets within two
//! standard errors, the 95 % intervals' coverage over 100 noisy repetitions (binomial: for a
//! true 95 %, 200 intervals fall in [90 %, 99 %] with probability > 99.9 %), and the warnings
//! of non-identifiable fits (exactly dependent parameters, too few targets, strong
//! correlation, a bound reached).

use railride::identify::lm::{FreeParameter, LmOptions, Scale, fit};
use railride::identify::stats::statistics;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

/// Natural frequencies (Hz) of masses `m1` (on `k1` to ground) and `m2` (on `k2` to `m1`):
/// the roots `λ = ω²` of `m1 m2 λ² − (m1 k2 + m2 (k1 + k2)) λ + k1 k2 = 0`.
fn chain_hz(m: [f64; 2], k: [f64; 2]) -> [f64; 2] {
    let a = m[0] * m[1];
    let b = m[0] * k[1] + m[1] * (k[0] + k[1]);
    let c = k[0] * k[1];
    let d = (b * b - 4.0 * a * c).sqrt();
    let w = |l: f64| l.sqrt() / (2.0 * std::f64::consts::PI);
    [w((b - d) / (2.0 * a)), w((b + d) / (2.0 * a))]
}

fn free(name: &str, start: f64) -> FreeParameter {
    FreeParameter {
        name: name.into(),
        start,
        lo: 0.0,
        hi: f64::INFINITY,
        scale: Scale::Log,
    }
}

const M: [f64; 2] = [40.0, 10.0];
// Far from the stiffness ratio where the frequency ratio is least (≈ 1.6 at k2 ≈ 1.1e5): there
// noise could ask for a ratio no chain has, and the exact inverse would not exist.
const K0: [f64; 2] = [4.0e5, 1.0e6];

/// One noisy chain experiment: stiffnesses changed by (+20 %, −20 %), both frequencies
/// measured with 0.5 % noise; returns (truth, fit values, 95 % intervals, standard errors).
fn chain_experiment(rng: &mut ChaCha8Rng) -> ([f64; 2], Vec<f64>, Vec<[f64; 2]>, Vec<f64>) {
    let truth = [K0[0] * 1.2, K0[1] * 0.8];
    let exact = chain_hz(M, truth);
    let rel = 0.005;
    let measured: Vec<f64> = exact
        .iter()
        .map(|f| {
            let z: f64 = StandardNormal.sample(rng);
            f * (1.0 + rel * z)
        })
        .collect();
    let sigma: Vec<f64> = exact.iter().map(|f| rel * f).collect();
    let model = |x: &[f64]| {
        let f = chain_hz(M, [x[0], x[1]]);
        Ok((0..2).map(|i| (f[i] - measured[i]) / sigma[i]).collect())
    };
    let params = [free("k1", K0[0]), free("k2", K0[1])];
    let r = fit(&model, &params, &LmOptions::default()).unwrap();
    let s = statistics(&r, &params);
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
    (truth, r.x, s.interval95.unwrap(), s.standard_error.unwrap())
}

/// Known chain stiffnesses are recovered from two noisy frequencies within two standard
/// errors, with as many targets as parameters (an exact fit: χ² ≈ 0).
#[test]
fn chain_recovery_within_two_standard_errors() {
    let mut rng = ChaCha8Rng::seed_from_u64(27);
    let (truth, x, _, se) = chain_experiment(&mut rng);
    for i in 0..2 {
        assert!(
            (x[i] - truth[i]).abs() <= 2.0 * se[i],
            "k{}: {} vs truth {} (se {})",
            i + 1,
            x[i],
            truth[i],
            se[i]
        );
        // The noise is 0.5 %: the fit moved the start by ±20 %, to within a few % of truth.
        assert!((x[i] / truth[i] - 1.0).abs() < 0.05);
    }
}

/// The chain's 95 % intervals cover the true stiffnesses in 90–99 % of 100 noisy repetitions
/// (200 intervals).
#[test]
fn chain_interval_coverage() {
    let mut rng = ChaCha8Rng::seed_from_u64(2026);
    let mut covered = 0;
    let n = 100;
    for _ in 0..n {
        let (truth, _, iv, _) = chain_experiment(&mut rng);
        covered += (0..2)
            .filter(|&i| iv[i][0] <= truth[i] && truth[i] <= iv[i][1])
            .count();
    }
    let share = covered as f64 / (2 * n) as f64;
    eprintln!(
        "chain: 95 % intervals covered the truth in {share} of {} intervals",
        2 * n
    );
    assert!((0.90..=0.99).contains(&share), "coverage {share}");
}

/// An over-determined fit (an exponential decay `A e^{−t/τ}` at 12 times, 2 % noise): 95 %
/// intervals cover the truth 90–99 % of 100 repetitions, and χ²/dof averages ≈ 1 (its mean
/// over 100 fits of 10 degrees of freedom is 1 ± 0.045; 0.85–1.15 is over 3 standard
/// deviations).
#[test]
fn decay_interval_coverage_and_chi2() {
    let mut rng = ChaCha8Rng::seed_from_u64(12299);
    let (a, tau) = (3.0, 0.7);
    let t: Vec<f64> = (0..12).map(|i| 0.1 + 0.2 * i as f64).collect();
    let params = [free("A", 2.0), free("tau", 1.0)];
    let (mut covered, mut chi2) = (0, 0.0);
    for _ in 0..100 {
        let y: Vec<f64> = t
            .iter()
            .map(|&t| {
                let z: f64 = StandardNormal.sample(&mut rng);
                a * (-t / tau).exp() * (1.0 + 0.02 * z)
            })
            .collect();
        let sigma: Vec<f64> = t.iter().map(|&t| 0.02 * a * (-t / tau).exp()).collect();
        let model = |x: &[f64]| {
            Ok((0..t.len())
                .map(|i| (x[0] * (-t[i] / x[1]).exp() - y[i]) / sigma[i])
                .collect())
        };
        let r = fit(&model, &params, &LmOptions::default()).unwrap();
        let s = statistics(&r, &params);
        let iv = s.interval95.unwrap();
        covered += [a, tau]
            .iter()
            .enumerate()
            .filter(|(i, v)| iv[*i][0] <= **v && **v <= iv[*i][1])
            .count();
        chi2 += s.reduced_chi2.unwrap();
    }
    let share = covered as f64 / 200.0;
    assert!((0.90..=0.99).contains(&share), "coverage {share}");
    let mean = chi2 / 100.0;
    eprintln!("decay: coverage {share} of 200 intervals, mean chi2/dof {mean}");
    assert!((0.85..=1.15).contains(&mean), "mean chi2/dof {mean}");
}

/// Mass and stiffness from one frequency (`f = √(k/m)/2π`): more parameters than targets, and
/// from two measurements of the same frequency the normal matrix is singular (the columns
/// `∂f/∂ln k = f/2`, `∂f/∂ln m = −f/2` are dependent): both warned, no standard errors.
#[test]
fn mass_and_stiffness_from_one_frequency_not_identifiable() {
    let f = |x: &[f64]| (x[0] / x[1]).sqrt() / (2.0 * std::f64::consts::PI);
    let params = [free("k", 1e5), free("m", 10.0)];
    let one = |x: &[f64]| Ok(vec![(f(x) - 16.0) / 0.08]);
    let r = fit(&one, &params, &LmOptions::default()).unwrap();
    let s = statistics(&r, &params);
    assert!(
        s.warnings
            .iter()
            .any(|w| w.contains("2 free parameters from 1 measured value")),
        "{:?}",
        s.warnings
    );
    assert!(s.standard_error.is_none());
    let two = |x: &[f64]| Ok(vec![(f(x) - 16.0) / 0.08, (f(x) - 16.1) / 0.08]);
    let r = fit(&two, &params, &LmOptions::default()).unwrap();
    let s = statistics(&r, &params);
    let w = s
        .warnings
        .iter()
        .find(|w| w.contains("near-singular"))
        .expect("singular warning");
    // The undetermined combination is ln k + ln m (k/m is fixed by the frequency).
    assert!(w.contains("ln(k)") && w.contains("ln(m)"), "{w}");
    assert!(s.standard_error.is_none());
    assert!(s.condition_number > 1e8);
    // The frequency itself is fitted: the mean of the two measurements.
    assert!((f(&r.x) - 16.05).abs() < 1e-6, "{}", f(&r.x));
}

/// A line fitted on a short, distant interval (`a + b t`, `t ∈ [10, 11]`): the intercept and
/// slope are strongly (negatively) correlated, about −0.997 (`−t̄/√(t̄² + var t)`), which is
/// warned; the parameters are linear (they may change sign).
#[test]
fn strong_correlation_is_warned() {
    let t: Vec<f64> = (0..11).map(|i| 10.0 + 0.1 * i as f64).collect();
    let y: Vec<f64> = t.iter().map(|t| 1.0 + 2.0 * t).collect();
    let model = |x: &[f64]| {
        Ok((0..t.len())
            .map(|i| (x[0] + x[1] * t[i] - y[i]) / 0.1)
            .collect())
    };
    let lin = |name: &str, start: f64| FreeParameter {
        name: name.into(),
        start,
        lo: f64::NEG_INFINITY,
        hi: f64::INFINITY,
        scale: Scale::Linear,
    };
    let params = [lin("a", -5.0), lin("b", 0.0)];
    let r = fit(&model, &params, &LmOptions::default()).unwrap();
    assert!(
        (r.x[0] - 1.0).abs() < 1e-6 && (r.x[1] - 2.0).abs() < 1e-7,
        "{:?}",
        r.x
    );
    let s = statistics(&r, &params);
    let c = s.correlation.as_ref().unwrap()[0][1];
    let (mean, var): (f64, f64) = (10.5, 0.1);
    let expected = -mean / (mean * mean + var).sqrt();
    assert!((c - expected).abs() < 1e-4, "{c} vs {expected}");
    assert!(
        s.warnings.iter().any(|w| w.contains("correlated")),
        "{:?}",
        s.warnings
    );
    // The standard errors of a linear fit are exact: σ_b = σ/√(n·var t).
    let sb = 0.1 / (11.0 * var).sqrt();
    assert!((s.standard_error.as_ref().unwrap()[1] / sb - 1.0).abs() < 1e-4);
}

/// A bound the optimum lies beyond stops the parameter on it, and that is warned; a start
/// outside its bounds is refused before any evaluation.
#[test]
fn bounds_are_kept_and_checked() {
    let model = |x: &[f64]| Ok(vec![(x[0] - 10.0) / 0.1]);
    let mut p = free("k", 5.0);
    p.hi = 8.0;
    let r = fit(&model, std::slice::from_ref(&p), &LmOptions::default()).unwrap();
    assert_eq!(r.x[0], 8.0);
    let s = statistics(&r, std::slice::from_ref(&p));
    assert!(
        s.warnings.iter().any(|w| w.contains("ended on a bound")),
        "{:?}",
        s.warnings
    );
    p.lo = 6.0;
    let e = p.validate("t.toml", "free[0]").unwrap_err();
    assert!(
        e.to_string().contains("must contain the start value 5"),
        "{e}"
    );
}

/// A result does not depend on the thread count (the Jacobian's columns run in parallel).
#[test]
fn fit_is_deterministic_across_thread_counts() {
    let run = || {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        chain_experiment(&mut rng).1
    };
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap()
        .install(run);
    let four = rayon::ThreadPoolBuilder::new()
        .num_threads(4)
        .build()
        .unwrap()
        .install(run);
    assert_eq!(one, four);
}
