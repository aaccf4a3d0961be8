//! Designs on the unit hypercube (`railride::study::design`): the Sobol' sequence against the
//! points Joe and Kuo's own program prints, the net property kept by scrambling, Latin
//! hypercube stratification, and that every design is the same for a seed and inside (0, 1).

use railride::study::design::{self, Design, MAX_POINTS, unit_points};

/// The published points: index and the 64 coordinates (see the file's header).
fn joe_kuo_64() -> Vec<(usize, Vec<f64>)> {
    let text = include_str!("data/study/sobol_joe_kuo_64.txt");
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .map(|l| {
            let mut words = l.split_whitespace();
            let index = words.next().unwrap().parse().unwrap();
            (index, words.map(|w| w.parse().unwrap()).collect())
        })
        .collect()
}

/// Dimension 1 is the van der Corput sequence in Gray-code order (scipy's test values: 0, 0.5,
/// 0.75, 0.25, 0.375, 0.875, 0.625, 0.125), and dimensions 1–5 of the first 18 points are those
/// Joe and Kuo's `sobol.cc` prints with `new-joe-kuo-6.21201` (Sobol.jl's `exp_results_5`),
/// exactly: they are dyadic rationals, so equality is the right test.
#[test]
fn first_points_match_joe_kuo() {
    let p = design::sobol(18, 5).unwrap();
    let dim1: Vec<f64> = p.iter().take(8).map(|r| r[0]).collect();
    assert_eq!(dim1, [0.0, 0.5, 0.75, 0.25, 0.375, 0.875, 0.625, 0.125]);
    let expected: [[f64; 5]; 18] = [
        [0.0, 0.0, 0.0, 0.0, 0.0],
        [0.5, 0.5, 0.5, 0.5, 0.5],
        [0.75, 0.25, 0.25, 0.25, 0.75],
        [0.25, 0.75, 0.75, 0.75, 0.25],
        [0.375, 0.375, 0.625, 0.875, 0.375],
        [0.875, 0.875, 0.125, 0.375, 0.875],
        [0.625, 0.125, 0.875, 0.625, 0.625],
        [0.125, 0.625, 0.375, 0.125, 0.125],
        [0.1875, 0.3125, 0.9375, 0.4375, 0.5625],
        [0.6875, 0.8125, 0.4375, 0.9375, 0.0625],
        [0.9375, 0.0625, 0.6875, 0.1875, 0.3125],
        [0.4375, 0.5625, 0.1875, 0.6875, 0.8125],
        [0.3125, 0.1875, 0.3125, 0.5625, 0.9375],
        [0.8125, 0.6875, 0.8125, 0.0625, 0.4375],
        [0.5625, 0.4375, 0.0625, 0.8125, 0.1875],
        [0.0625, 0.9375, 0.5625, 0.3125, 0.6875],
        [0.09375, 0.46875, 0.46875, 0.65625, 0.28125],
        [0.59375, 0.96875, 0.96875, 0.15625, 0.78125],
    ];
    for (i, row) in expected.iter().enumerate() {
        assert_eq!(p.row(i), row, "point {i}");
    }
}

/// All 64 embedded dimensions against the published points, exactly: points 0–16 (the Gray-code
/// walk) and points 2^k − 1 for k = 5…10, whose coordinates are the direction numbers `v_k`
/// themselves (so the initial numbers of every dimension, degree up to 9, and the recurrence
/// beyond them, are each checked). Checked once by hand beyond this test: the whole 1024 × 64
/// matrix equals scipy 1.17.1's `qmc.Sobol(d=64, scramble=False).random(1024)` exactly.
#[test]
fn all_64_dimensions_match_joe_kuo() {
    let p = design::sobol(1024, 64).unwrap();
    let published = joe_kuo_64();
    assert_eq!(published.len(), 23);
    for (index, coords) in published {
        assert_eq!(coords.len(), 64);
        for (j, (&got, &want)) in p.row(index).iter().zip(&coords).enumerate() {
            assert_eq!(got, want, "point {index}, dimension {}", j + 1);
        }
    }
}

/// Above 64 dimensions or 2^31 points, a refusal naming the field and the value.
#[test]
fn refuses_beyond_limits() {
    let e = design::sobol(8, 65).unwrap_err();
    assert!(e.is_invalid_input(), "{e}");
    assert!(e.to_string().contains("`dimensions` = 65"), "{e}");
    let e = unit_points(Design::Sobol, MAX_POINTS + 1, 3, 1).unwrap_err();
    assert!(e.to_string().contains("`samples` = 2147483649"), "{e}");
}

/// How many of `points` (columns `j`, `k`) fall in each elementary box of `2^a × 2^b` cells.
fn box_counts(p: &railride::study::Points, j: usize, k: usize, a: u32, b: u32) -> Vec<usize> {
    let mut counts = vec![0; 1 << (a + b)];
    for r in p.iter() {
        let x = (r[j] * f64::from(1u32 << a)) as usize;
        let y = (r[k] * f64::from(1u32 << b)) as usize;
        counts[(x << b) | y] += 1;
    }
    counts
}

/// The net property: the first 2^8 points in dimensions 1 and 2 are a (0, 8, 2)-net (t = 0 for
/// this pair), one point in every elementary box of area 2^-8, of every shape 2^a × 2^(8−a) —
/// unscrambled and, since a linear scramble and digital shift keep every box's count, for any
/// scramble seed. And 1-D stratification (t = 0 in one dimension) in every one of 64 dimensions.
#[test]
fn scrambling_keeps_the_net() {
    let plain = design::sobol(256, 64).unwrap();
    for seed in [1, 2, 99] {
        let scrambled = design::sobol_scrambled(256, 64, seed).unwrap();
        for p in [&plain, &scrambled] {
            for a in 0..=8 {
                assert!(
                    box_counts(p, 0, 1, a, 8 - a).iter().all(|&c| c == 1),
                    "a = {a}"
                );
            }
            for j in 0..64 {
                assert!(box_counts(p, j, j, 8, 0).iter().all(|&c| c == 1), "dim {j}");
            }
        }
        assert_ne!(plain, scrambled);
    }
}

/// Latin hypercube: in every dimension each of the n strata [k/n, (k+1)/n) holds exactly one
/// point, for several n (including n = 1 and a prime).
#[test]
fn lhs_is_stratified() {
    for n in [1, 2, 7, 100, 1000] {
        let p = design::lhs(n, 6, 42).unwrap();
        for j in 0..6 {
            let mut strata: Vec<usize> = p.iter().map(|r| (r[j] * n as f64) as usize).collect();
            strata.sort_unstable();
            assert_eq!(strata, (0..n).collect::<Vec<_>>(), "n = {n}, dimension {j}");
        }
    }
}

/// Every design is strictly inside (0, 1), the same for a seed, and different for another seed.
#[test]
fn designs_are_seeded_and_open() {
    for design in Design::ALL {
        let p = unit_points(design, 512, 8, 7).unwrap();
        assert_eq!((p.len(), p.dims()), (512, 8));
        assert!(p.values().iter().all(|&u| u > 0.0 && u < 1.0), "{design}");
        assert_eq!(p, unit_points(design, 512, 8, 7).unwrap(), "{design}");
        assert_ne!(p, unit_points(design, 512, 8, 8).unwrap(), "{design}");
    }
}

/// The random design is uniform: the mean of 20 000 coordinates is within 4 standard errors
/// (√(1/12/20000) ≈ 0.002) of ½, and the fraction below ¼ within 4 of ¼ (√(3/16/20000) ≈
/// 0.0031). A check that the stream is used right, not a test of ChaCha.
#[test]
fn random_design_is_uniform() {
    let p = design::random(5000, 4, 3).unwrap();
    let v = p.values();
    let mean = v.iter().sum::<f64>() / v.len() as f64;
    assert!((mean - 0.5).abs() < 4.0 * 0.00204, "{mean}");
    let low = v.iter().filter(|&&u| u < 0.25).count() as f64 / v.len() as f64;
    assert!((low - 0.25).abs() < 4.0 * 0.00306, "{low}");
}

/// Random and Sobol' designs are prefix-stable (a study may grow its sample and keep its runs);
/// a Latin hypercube is not, as its strata depend on n.
#[test]
fn random_and_sobol_designs_are_prefix_stable() {
    for design in [Design::Random, Design::Sobol] {
        let small = unit_points(design, 100, 6, 4).unwrap();
        let large = unit_points(design, 1000, 6, 4).unwrap();
        assert_eq!(small.values(), &large.values()[..600], "{design}");
    }
    let small = unit_points(Design::Lhs, 100, 6, 4).unwrap();
    let large = unit_points(Design::Lhs, 1000, 6, 4).unwrap();
    assert_ne!(small.values(), &large.values()[..600]);
}

/// The study layer has no knowledge of vehicles: its files import nothing of the crate but
/// `error` and `numeric` (and each other), as the crate docs' layer table says.
#[test]
fn study_uses_only_error_and_numeric() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src/study");
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        let text = std::fs::read_to_string(&path).unwrap();
        for (k, _) in text.match_indices("crate::") {
            let rest = &text[k + "crate::".len()..];
            let allowed = [
                "{Error", "{Invalid", "Error", "Invalid", "Result", "error", "numeric",
            ];
            assert!(
                allowed.iter().any(|a| rest.starts_with(a)),
                "{}: imports crate::{}",
                path.display(),
                &rest[..rest.len().min(30)]
            );
        }
    }
}
