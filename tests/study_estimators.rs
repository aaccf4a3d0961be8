//! Sobol' indices, SRC and summaries (`railride::study`) on closed-form models, through the
//! code path a study runs — design → quantile of each parameter's distribution → model →
//! `saltelli::analyze` / `regression::src` / `Summary::of`:
//!
//! - the Ishigami function (a = 7, b = 0.1), whose indices follow from its closed-form variance
//!   decomposition (Ishigami & Homma 1990; Saltelli et al., *Global Sensitivity Analysis: The
//!   Primer*, 2008, §4.9);
//! - a linear model `Y = Σ c_i X_i` of independent parameters, whose first-order and total
//!   indices are both `c_i² σ_i² / Σ_j c_j² σ_j²` and whose SRCs are `c_i σ_i / σ_Y`.

use railride::study::design::unit_points;
use railride::study::saltelli::{self, DEFAULT_RESAMPLES};
use railride::study::{Design, Distribution, SobolIndices, Summary, src};
use std::f64::consts::PI;

/// Ishigami's constants.
const A: f64 = 7.0;
const B: f64 = 0.1;

/// `sin x1 + a sin² x2 + b x3⁴ sin x1`.
fn ishigami(x: &[f64]) -> f64 {
    x[0].sin() + A * x[1].sin().powi(2) + B * x[2].powi(4) * x[0].sin()
}

/// The Ishigami indices from the closed form, `x_i ~ U(−π, π)`: `V_1 = ½(1 + bπ⁴/5)²`,
/// `V_2 = a²/8`, `V_3 = 0`, `V_13 = 8b²π⁸/225`, `V = V_1 + V_2 + V_13` (= a²/8 + bπ⁴/5 +
/// b²π⁸/18 + ½); `S = (V_1, V_2, 0)/V`, `ST = (V_1 + V_13, V_2, V_13)/V`.
fn ishigami_truth() -> ([f64; 3], [f64; 3]) {
    let v1 = 0.5 * (1.0 + B * PI.powi(4) / 5.0).powi(2);
    let v2 = A * A / 8.0;
    let v13 = 8.0 * B * B * PI.powi(8) / 225.0;
    let v = v1 + v2 + v13;
    let v_closed = A * A / 8.0 + B * PI.powi(4) / 5.0 + B * B * PI.powi(8) / 18.0 + 0.5;
    assert!(
        (v - v_closed).abs() < 1e-12 * v,
        "the decomposition sums to the variance"
    );
    ([v1 / v, v2 / v, 0.0], [(v1 + v13) / v, v2 / v, v13 / v])
}

/// The parameters of the Ishigami function.
fn ishigami_inputs() -> Vec<Distribution> {
    vec![Distribution::Uniform { a: -PI, b: PI }; 3]
}

/// The linear model's coefficients and parameters (one of each distribution).
fn linear_model() -> (Vec<f64>, Vec<Distribution>) {
    let c = vec![1.0, -2.0, 0.5, 3.0];
    let x = vec![
        Distribution::Normal {
            mu: 1.0,
            sigma: 0.5,
        },
        Distribution::Uniform { a: 0.0, b: 1.0 },
        Distribution::Triangular {
            a: -1.0,
            c: 0.0,
            b: 2.0,
        },
        Distribution::Lognormal {
            mu: 0.0,
            sigma: 0.25,
        },
    ];
    (c, x)
}

/// The linear model's indices: `S_i = ST_i = c_i² σ_i² / Σ c_j² σ_j²`.
fn linear_truth(c: &[f64], x: &[Distribution]) -> Vec<f64> {
    let parts: Vec<f64> = c
        .iter()
        .zip(x)
        .map(|(c, d)| (c * d.std()).powi(2))
        .collect();
    let total: f64 = parts.iter().sum();
    parts.iter().map(|p| p / total).collect()
}

/// A study's run: the Saltelli sample on `design`, each coordinate through its distribution's
/// quantile, the model on every row, and the analysis.
fn sobol_study(
    design: Design,
    n: usize,
    inputs: &[Distribution],
    model: impl Fn(&[f64]) -> f64,
    seed: u64,
) -> SobolIndices {
    let d = inputs.len();
    let unit = saltelli::sample(design, n, d, seed).unwrap();
    let y: Vec<f64> = unit
        .iter()
        .map(|u| {
            let x: Vec<f64> = u.iter().zip(inputs).map(|(u, p)| p.quantile(*u)).collect();
            model(&x)
        })
        .collect();
    saltelli::analyze(&y, d, DEFAULT_RESAMPLES, seed).unwrap()
}

/// How many of the `2d` intervals of `s` cover the truth.
fn covered(s: &SobolIndices, s1: &[f64], st: &[f64]) -> usize {
    let first = (0..s1.len()).filter(|&i| (s.s1[i] - s1[i]).abs() <= s.s1_conf[i]);
    let total = (0..st.len()).filter(|&i| (s.st[i] - st[i]).abs() <= s.st_conf[i]);
    first.count() + total.count()
}

/// The linear model's output.
fn linear(c: &[f64]) -> impl Fn(&[f64]) -> f64 + '_ {
    move |x: &[f64]| x.iter().zip(c).map(|(x, c)| x * c).sum()
}

/// Ishigami and the linear model at N = 4096 on the default (scrambled Sobol') base: every
/// first-order and total index within its 95 % bootstrap interval of the closed-form value, and
/// the intervals narrow enough to mean something — half-width below 0.05, where the bootstrap's
/// `1.96·sd/√N` with the per-row terms' sd ≲ 1.5 (standardised output) gives about 0.045 at
/// most.
#[test]
fn indices_within_their_intervals_at_4096() {
    let (s1, st) = ishigami_truth();
    assert!((s1[0] - 0.3139).abs() < 5e-5 && (s1[1] - 0.4424).abs() < 5e-5);
    assert!((st[0] - 0.5576).abs() < 5e-5 && (st[2] - 0.2437).abs() < 5e-5);
    let s = sobol_study(Design::Sobol, 4096, &ishigami_inputs(), ishigami, 2026);
    assert_eq!(covered(&s, &s1, &st), 6, "{s:?}");
    let (c, x) = linear_model();
    let truth = linear_truth(&c, &x);
    let l = sobol_study(Design::Sobol, 4096, &x, linear(&c), 2026);
    eprintln!("Ishigami: {s:?}\ntruth S1 {s1:?} ST {st:?}\nlinear: {l:?}\ntruth {truth:?}");
    assert_eq!(covered(&l, &truth, &truth), 8, "{l:?}");
    for conf in [&s.s1_conf, &s.st_conf, &l.s1_conf, &l.st_conf] {
        assert!(conf.iter().all(|&h| h > 0.0 && h < 0.05), "{conf:?}");
    }
    assert_eq!((s.base_rows, s.dropped_rows), (4096, 0));
}

/// Coverage over repeated seeds. On an independent random base the bootstrap's assumption
/// (independent base rows) holds, so the 95 % intervals should cover the truth about 95 % of
/// the time: 100 seeds × (6 Ishigami + 8 linear) = 1400 intervals at N = 1024, accepted in
/// [0.92, 0.98] — the pooled rate's sd is 0.6 % for independent intervals and up to 1.6 % with
/// the intervals of one seed fully correlated, and the normal-approximation bootstrap of the
/// skewed Ishigami total-index estimator may undercover by a further 1–2 %; and every single
/// index at least 0.88 of its 100 (3 binomial sd below 0.95). On the Sobol' base (the default)
/// the rows are more even than independent draws, the error smaller than the bootstrap assumes,
/// and the intervals conservative: at least 0.95.
#[test]
fn intervals_cover_the_truth_at_their_rate() {
    let (s1, st) = ishigami_truth();
    let (c, x) = linear_model();
    let lin = linear_truth(&c, &x);
    for design in [Design::Random, Design::Sobol] {
        let mut per_index = [0usize; 14];
        for seed in 0..100 {
            let s = sobol_study(design, 1024, &ishigami_inputs(), ishigami, seed);
            let l = sobol_study(design, 1024, &x, linear(&c), seed);
            let hits = (0..3)
                .map(|i| (s.s1[i] - s1[i]).abs() <= s.s1_conf[i])
                .chain((0..3).map(|i| (s.st[i] - st[i]).abs() <= s.st_conf[i]))
                .chain((0..4).map(|i| (l.s1[i] - lin[i]).abs() <= l.s1_conf[i]))
                .chain((0..4).map(|i| (l.st[i] - lin[i]).abs() <= l.st_conf[i]));
            for (k, hit) in hits.enumerate() {
                per_index[k] += usize::from(hit);
            }
        }
        let rate = per_index.iter().sum::<usize>() as f64 / 1400.0;
        eprintln!("{design}: pooled coverage {rate:.3}, per index {per_index:?}");
        match design {
            Design::Random => {
                assert!((0.92..=0.98).contains(&rate), "{design}: {rate}");
                assert!(per_index.iter().all(|&k| k >= 88), "{per_index:?}");
            }
            _ => assert!(rate >= 0.95, "{design}: {rate}"),
        }
    }
}

/// The same inputs give the same bits (the bootstrap is seeded); another bootstrap seed moves
/// the intervals, not the estimates.
#[test]
fn analysis_is_deterministic() {
    let inputs = ishigami_inputs();
    let a = sobol_study(Design::Lhs, 256, &inputs, ishigami, 5);
    assert_eq!(a, sobol_study(Design::Lhs, 256, &inputs, ishigami, 5));
    let unit = saltelli::sample(Design::Lhs, 256, 3, 5).unwrap();
    let y: Vec<f64> = unit
        .iter()
        .map(|u| ishigami(&u.iter().map(|u| inputs[0].quantile(*u)).collect::<Vec<_>>()))
        .collect();
    let b = saltelli::analyze(&y, 3, DEFAULT_RESAMPLES, 6).unwrap();
    assert_eq!((&a.s1, &a.st), (&b.s1, &b.st));
    assert_ne!(a.s1_conf, b.s1_conf);
}

/// Failed runs (non-finite outputs) drop their base rows and the analysis goes on: with every
/// 10th base row's B run failed, 10 % fewer rows, and the Ishigami indices still within their
/// intervals of the truth (the failures do not depend on the parameters here).
#[test]
fn failed_runs_drop_their_base_rows() {
    let (s1, st) = ishigami_truth();
    let inputs = ishigami_inputs();
    let unit = saltelli::sample(Design::Sobol, 2048, 3, 11).unwrap();
    let mut y: Vec<f64> = unit
        .iter()
        .map(|u| ishigami(&u.iter().map(|u| inputs[0].quantile(*u)).collect::<Vec<_>>()))
        .collect();
    for row in (0..2048).step_by(10) {
        y[row * 5 + 4] = f64::NAN;
    }
    let s = saltelli::analyze(&y, 3, DEFAULT_RESAMPLES, 11).unwrap();
    assert_eq!((s.base_rows, s.dropped_rows), (2048 - 205, 205));
    assert_eq!(covered(&s, &s1, &st), 6, "{s:?}");
}

/// SRC of the linear model: the least-squares fit is exact (R² = 1 to rounding), so the SRCs
/// equal `c_i s_i / s_Y` with the sample's own standard deviations to 1e-10; and they are
/// `c_i σ_i / σ_Y` of the distributions within 0.01 (an LHS of 2000 rows gives each parameter's
/// sample std within ~0.1 % and the output's within ~1 %). With independent noise of variance
/// equal to the signal's, R² ≈ ½ (within 0.05: its sampling sd at N = 2000 is ~0.01) and the
/// coefficients shrink by √2, each within 4 of its standard errors `√((1 − R²)/(N − k − 1))`
/// ≈ 0.016 (the noise's chance correlation with a parameter column, ~1/√N, moves it).
#[test]
fn src_of_a_linear_model() {
    let (c, dists) = linear_model();
    let n = 2000;
    let unit = unit_points(Design::Lhs, n, 5, 3).unwrap();
    let x: Vec<Vec<f64>> = unit
        .iter()
        .map(|u| dists.iter().zip(u).map(|(d, u)| d.quantile(*u)).collect())
        .collect();
    let y: Vec<f64> = x.iter().map(|r| linear(&c)(r)).collect();
    let fit = src(&x, &y).unwrap();
    assert!((fit.r2 - 1.0).abs() < 1e-12, "{}", fit.r2);
    let sd = |v: &[f64]| Summary::of(v).unwrap().std;
    let sy = sd(&y);
    let sigma_y = c
        .iter()
        .zip(&dists)
        .map(|(c, d)| (c * d.std()).powi(2))
        .sum::<f64>()
        .sqrt();
    for j in 0..4 {
        let col: Vec<f64> = x.iter().map(|r| r[j]).collect();
        assert!(
            (fit.coefficients[j] - c[j] * sd(&col) / sy).abs() < 1e-10,
            "{j}"
        );
        let truth = c[j] * dists[j].std() / sigma_y;
        assert!(
            (fit.coefficients[j] - truth).abs() < 0.01,
            "{j}: {fit:?} vs {truth}"
        );
    }
    // Noise from the fifth design column, N(0, σ_Y).
    let noise = Distribution::Normal {
        mu: 0.0,
        sigma: sigma_y,
    };
    let noisy: Vec<f64> = y
        .iter()
        .zip(unit.iter())
        .map(|(y, u)| y + noise.quantile(u[4]))
        .collect();
    let fit = src(&x, &noisy).unwrap();
    assert!((fit.r2 - 0.5).abs() < 0.05, "{}", fit.r2);
    let se = ((1.0 - fit.r2) / (n - 4 - 1) as f64).sqrt();
    for j in 0..4 {
        let truth = c[j] * dists[j].std() / sigma_y / 2f64.sqrt();
        assert!(
            (fit.coefficients[j] - truth).abs() < 4.0 * se,
            "{j}: {fit:?} vs {truth}"
        );
    }
}

/// SRC refusals: collinear parameters, a constant output, too few runs.
#[test]
fn src_refuses_degenerate_fits() {
    let x: Vec<Vec<f64>> = (0..10).map(|i| vec![i as f64, 2.0 * i as f64]).collect();
    let y: Vec<f64> = (0..10).map(|i| (i * i) as f64).collect();
    let e = src(&x, &y).unwrap_err().to_string();
    assert!(e.contains("collinear"), "{e}");
    let x1: Vec<Vec<f64>> = (0..10).map(|i| vec![i as f64]).collect();
    assert!(
        src(&x1, &[1.0; 10])
            .unwrap_err()
            .to_string()
            .contains("constant")
    );
    assert!(src(&x1[..2], &y[..2]).is_err());
}

/// A summary of draws from a normal distribution recovers its moments and percentiles: an LHS
/// of 10 000 draws of N(0.5, 1) has mean and std within 1e-3 (LHS stratifies the margin, its
/// error is far below the 1 % of plain Monte Carlo), P5/P50/P95 within 0.005 of
/// 0.5 ∓ 1.645 and 0.5, and a fraction above zero within 0.001 of Φ(0.5) = 0.691462.
#[test]
fn summary_of_normal_draws() {
    let d = Distribution::Normal {
        mu: 0.5,
        sigma: 1.0,
    };
    let v: Vec<f64> = unit_points(Design::Lhs, 10_000, 1, 8)
        .unwrap()
        .iter()
        .map(|u| d.quantile(u[0]))
        .collect();
    let s = Summary::of(&v).unwrap();
    assert!(
        (s.mean - 0.5).abs() < 1e-3 && (s.std - 1.0).abs() < 1e-3,
        "{s:?}"
    );
    assert!((s.p5 - (0.5 - 1.644_853_6)).abs() < 5e-3, "{s:?}");
    assert!((s.p95 - (0.5 + 1.644_853_6)).abs() < 5e-3 && (s.p50 - 0.5).abs() < 5e-3);
    assert!((s.fraction_positive - 0.691_462).abs() < 1e-3, "{s:?}");
    assert!((s.fraction_positive + s.fraction_negative - 1.0).abs() < 1e-12);
}

/// SALib itself on the same outputs: the Ishigami outputs of this crate's Saltelli sample
/// (scrambled Sobol' base, N = 256, seed 7), written out and given to SALib 1.6.0's
/// `sobol.analyze(calc_second_order=False)` (numpy 2.4.6) once, by hand; its point estimates
/// are copied here. Ours agree to 1e-12 (the same sums in another order over 1280 O(1) terms,
/// ~1e-14, and `sin` may differ by an ulp between machines). The intervals come from different
/// random resamples, so they are compared in distribution: the mean of our half-widths over
/// 200 bootstrap seeds is within 4 standard errors of the mean of SALib's over its seeds 1–200
/// (each mean's sd is its seeds' sd/√200, ≈ 0.0006, so the tolerance is 4·√2·sd/√200).
#[test]
fn point_estimates_and_intervals_match_salib() {
    let salib_s1 = [0.3140774724713695, 0.4262697951545456, 0.025068435705545247];
    let salib_st = [0.5092894254346543, 0.44576997947606156, 0.24322300290166624];
    let salib_conf_mean = [0.1173, 0.11401, 0.11169, 0.14347, 0.07571, 0.05698];
    let salib_conf_sd = [0.00826, 0.00799, 0.00807, 0.01078, 0.00538, 0.00423];
    let inputs = ishigami_inputs();
    let unit = saltelli::sample(Design::Sobol, 256, 3, 7).unwrap();
    let y: Vec<f64> = unit
        .iter()
        .map(|u| ishigami(&u.iter().map(|u| inputs[0].quantile(*u)).collect::<Vec<_>>()))
        .collect();
    let mut conf_sum = [0.0; 6];
    for seed in 0..200 {
        let s = saltelli::analyze(&y, 3, DEFAULT_RESAMPLES, seed).unwrap();
        for i in 0..3 {
            assert!((s.s1[i] - salib_s1[i]).abs() < 1e-12, "S1 {i}: {}", s.s1[i]);
            assert!((s.st[i] - salib_st[i]).abs() < 1e-12, "ST {i}: {}", s.st[i]);
            conf_sum[i] += s.s1_conf[i];
            conf_sum[i + 3] += s.st_conf[i];
        }
    }
    for k in 0..6 {
        let ours = conf_sum[k] / 200.0;
        eprintln!(
            "half-width {k}: ours {ours:.5}, SALib {:.5}",
            salib_conf_mean[k]
        );
        let tol = 4.0 * 2f64.sqrt() * salib_conf_sd[k] / 200f64.sqrt();
        assert!(
            (ours - salib_conf_mean[k]).abs() < tol,
            "conf {k}: {ours} vs SALib {}",
            salib_conf_mean[k]
        );
    }
}
