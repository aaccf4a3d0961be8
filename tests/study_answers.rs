//! The study's answers (`sim::study::answer`) on closed forms, through the code path a vehicle
//! study takes: the plan draws the sets, "runs" hold the function's values as an index, and
//! `answers` computes the statistics, Sobol' indices and SRCs. Ishigami and a linear model,
//! whose indices are known.

use railride::sim::study::answer::answers;
use railride::sim::study::{ParamKind, StudyParam, StudyPlan, StudyPosition, StudyRun, sets};
use railride::sim::sweep::{Method, SweepInputs};

fn plan(dists: &[&str], samples: usize, sobol: bool, seed: u64) -> StudyPlan {
    let d = dists.len();
    StudyPlan {
        vehicle: "closed-form".into(),
        track: "none".into(),
        speeds_kmh: vec![1.0],
        variants: vec!["base".into()],
        method: Method::Spectral,
        seeds: Vec::new(),
        duration_s: None,
        sample_rate_hz: None,
        parameters: dists
            .iter()
            .enumerate()
            .map(|(i, t)| StudyParam {
                path: format!("x{}", i + 1),
                kind: ParamKind::Sampled,
                values: Vec::new(),
                distribution: Some(t.to_string()),
            })
            .collect(),
        samples,
        design: "sobol".into(),
        sobol,
        seed,
        settings: Vec::new(),
        sets: if sobol { samples * (d + 2) } else { samples },
        oat_sets: 1 + 2 * d,
        inputs: SweepInputs {
            vehicle_sha256: String::new(),
            track_sha256: String::new(),
            options_sha256: String::new(),
        },
    }
}

/// One run per set holding `f(set)` as its index.
fn runs(p: &StudyPlan, f: &dyn Fn(&[f64]) -> f64) -> (Vec<Vec<f64>>, Vec<StudyRun>) {
    let s = sets(p).unwrap();
    let runs = s
        .iter()
        .enumerate()
        .map(|(i, x)| {
            let y = f(x);
            StudyRun {
                run: i,
                set: i,
                variant: "base".into(),
                speed_kmh: 1.0,
                seed: None,
                carbody_first_bending_hz: None,
                positions: vec![StudyPosition {
                    name: "f".into(),
                    n_mvz: y,
                    rms_wb_m_s2: y,
                    wz: y,
                    a_w_iso: y,
                }],
                error: None,
            }
        })
        .collect();
    (s, runs)
}

fn ishigami(x: &[f64]) -> f64 {
    let (a, b) = (7.0, 0.1);
    x[0].sin() + a * x[1].sin().powi(2) + b * x[2].powi(4) * x[0].sin()
}

/// Ishigami (a = 7, b = 0.1) on U(−π, π)³: the analytic indices (Ishigami & Homma 1990; the
/// variance decomposition in Saltelli et al., *Global Sensitivity Analysis: The Primer*, 2008,
/// §4.5) lie within each estimate's 95 % interval widened by 0.01 (the interval is itself an
/// estimate, 100 bootstrap resamples); S3 = 0 and ST3 > 0 (x3 acts only with x1).
#[test]
fn ishigami_indices_through_the_study_answers() {
    let pi = std::f64::consts::PI;
    let (a, b) = (7.0_f64, 0.1_f64);
    let v1 = 0.5 * (1.0 + b * pi.powi(4) / 5.0).powi(2);
    let v2 = a * a / 8.0;
    let v13 = b * b * pi.powi(8) * (1.0 / 18.0 - 1.0 / 50.0);
    let v = v1 + v2 + v13;
    let s1 = [v1 / v, v2 / v, 0.0];
    let st = [(v1 + v13) / v, v2 / v, v13 / v];
    let u = "uniform(-3.141592653589793,3.141592653589793)";
    let p = plan(&[u, u, u], 2048, true, 7);
    let (s, r) = runs(&p, &ishigami);
    let ans = answers(&p, &s, &r).unwrap();
    let n = ans.iter().find(|a| a.index == "n_mvz").unwrap();
    for (i, q) in n.sensitivity.iter().enumerate() {
        let (e1, c1) = (q.s1.unwrap(), q.s1_conf.unwrap());
        let (et, ct) = (q.st.unwrap(), q.st_conf.unwrap());
        assert!(
            (e1 - s1[i]).abs() <= c1 + 0.01,
            "S1[{i}] = {e1} ± {c1}, exact {}",
            s1[i]
        );
        assert!(
            (et - st[i]).abs() <= ct + 0.01,
            "ST[{i}] = {et} ± {ct}, exact {}",
            st[i]
        );
    }
    // The one-at-a-time sets: x1 at its P5 and P95 with x2 = x3 = 0 (the medians).
    let o = &n.oat[0];
    let x1 = -pi + 0.05 * 2.0 * pi;
    assert!((o.values[0] - x1).abs() < 1e-12);
    assert!((o.index[0].unwrap() - ishigami(&[x1, 0.0, 0.0])).abs() < 1e-12);
    assert!(n.oat_median.unwrap().abs() < 1e-12);
}

/// Y = Σ c_i X_i with X_i ~ N(0, σ_i): S1_i = ST_i = c_i²σ_i²/Σ c_j²σ_j² and
/// SRC_i = c_i·s_i/s_Y (sample deviations; near c_iσ_i/σ_Y); the mean is 0 and the standard deviation σ_Y (to the sampling error of
/// 4096 draws: 4 standard errors).
#[test]
fn a_linear_model_has_its_known_indices_and_coefficients() {
    let c = [1.0, -2.0, 0.5];
    let sigma = [1.0, 0.5, 2.0];
    let var: f64 = c.iter().zip(&sigma).map(|(c, s)| (c * s) * (c * s)).sum();
    let f = |x: &[f64]| c.iter().zip(x).map(|(c, x)| c * x).sum::<f64>();
    let dists = ["normal(0,1)", "normal(0,0.5)", "normal(0,2)"];
    let p = plan(&dists, 1024, true, 3);
    let (s, r) = runs(&p, &f);
    let ans = answers(&p, &s, &r).unwrap();
    let n = ans.iter().find(|a| a.index == "n_mvz").unwrap();
    for (i, q) in n.sensitivity.iter().enumerate() {
        let exact = (c[i] * sigma[i]).powi(2) / var;
        assert!(
            (q.s1.unwrap() - exact).abs() <= q.s1_conf.unwrap() + 0.01,
            "S1[{i}]"
        );
        assert!(
            (q.st.unwrap() - exact).abs() <= q.st_conf.unwrap() + 0.01,
            "ST[{i}]"
        );
        // Least squares on the exact linear model recovers c_i, standardised by the sets'
        // sample deviations: β_i = c_i·s_i/s_Y exactly (to rounding).
        let sd = |v: &[f64]| {
            let m = v.iter().sum::<f64>() / v.len() as f64;
            (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (v.len() - 1) as f64).sqrt()
        };
        let xi: Vec<f64> = s[..p.sets].iter().map(|x| x[i]).collect();
        let y: Vec<f64> = s[..p.sets].iter().map(|x| f(x)).collect();
        let src = c[i] * sd(&xi) / sd(&y);
        assert!(
            (q.src.unwrap() - src).abs() < 1e-9,
            "SRC[{i}] = {} vs {src}",
            q.src.unwrap()
        );
        // And near the population value c_i·σ_i/σ_Y (sampling error of N(d + 2) rows).
        assert!((q.src.unwrap() - c[i] * sigma[i] / var.sqrt()).abs() < 0.02);
    }
    let mc = plan(&dists, 4096, false, 5);
    let (s, r) = runs(&mc, &f);
    let v = answers(&mc, &s, &r).unwrap()[0].value.clone().unwrap();
    let se = var.sqrt() / 4096f64.sqrt();
    assert!(v.mean.abs() < 4.0 * se, "mean {}", v.mean);
    assert!((v.std - var.sqrt()).abs() < 4.0 * se, "std {}", v.std);
}
