//! Track synthesis: variance and band rms against the target spectra, Welch band ratios,
//! determinism, and the profile's interpolation against the exact Fourier series.

use std::f64::consts::PI;
use std::path::Path;

use railride::track::check;
use railride::track::synth;
use railride::track::{Profile, TrackModel};

/// A track with PSD table `psd` (TOML body) and band `lmin`–`lmax` m.
fn track(psd: &str, lmin: f64, lmax: f64) -> TrackModel {
    let text = format!("[psd]\n{psd}\n[band]\nlambda_min_m = {lmin}\nlambda_max_m = {lmax}\n");
    TrackModel::parse(&text, Path::new("test.toml")).expect("valid track")
}

const ORE_LOW: &str = "type = \"ore-b176\"\nlevel = \"low\"";
const ORE_HIGH: &str = "type = \"ore-b176\"\nlevel = \"high\"";

/// Variance (mean removed) of the nodes covering `[0, length]`.
fn record_variance(p: &Profile, length: f64) -> f64 {
    let n = ((length / p.spacing_m()).floor() as usize + 1).min(p.samples().len());
    let x = &p.irregularity_samples()[..n];
    let mean = x.iter().sum::<f64>() / n as f64;
    x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n as f64
}

/// Variance of a 100·λmax record equals the band integral of the PSD (ORE low/high, FRA 4,
/// TB/T 3352) within 5 %, for several seeds.
#[test]
fn variance_matches_band_integral() {
    // track.md §5: |variance/target − 1| < 5 % for records ≥ 100 longest wavelengths. The grid
    // period is the record (within a few %), so only the cells' midpoint rule and the short
    // tail past the record's end separate the two: the margin is large, the test still fails
    // for a one-/two-sided factor 2 or a per-cycle/per-rad factor 2π.
    for (psd, lmin, lmax) in [
        (ORE_LOW, 1.0, 150.0),
        (ORE_HIGH, 1.0, 150.0),
        ("type = \"fra\"\nclass = 4", 1.524, 150.0),
        ("type = \"tbt3352\"", 2.0, 120.0),
    ] {
        let t = track(psd, lmin, lmax);
        let target = t.band_variance_m2().unwrap();
        let length = 100.0 * lmax;
        for seed in [1, 2, 3] {
            let p = t.synthesise(0.0, length, seed, None).unwrap();
            let ratio = record_variance(&p, length) / target;
            eprintln!("variance ratio {psd:?} seed {seed}: {ratio:.5}");
            assert!(
                (ratio - 1.0).abs() < 0.05,
                "{psd} seed {seed}: ratio {ratio}"
            );
        }
    }
}

/// Band rms of synthesised ORE profiles equal track.md (low 0.984 / 1.651 mm, high 1.611 /
/// 2.702 mm over 3–25 / 25–70 m) within 5 %, records of 100 longest wavelengths.
#[test]
fn band_rms_matches_reference() {
    // track.md §1 band rms table (mm), one-sided integral.
    for (psd, l1, l2, want_mm) in [
        (ORE_LOW, 3.0, 25.0, 0.984),
        (ORE_LOW, 25.0, 70.0, 1.651),
        (ORE_HIGH, 3.0, 25.0, 1.611),
        (ORE_HIGH, 25.0, 70.0, 2.702),
    ] {
        let t = track(psd, l1, l2);
        let length = 100.0 * l2;
        for seed in [7, 8] {
            let p = t.synthesise(0.0, length, seed, None).unwrap();
            let rms_mm = record_variance(&p, length).sqrt() * 1e3;
            eprintln!("band rms {psd:?} {l1}-{l2} m seed {seed}: {rms_mm:.4} mm (ref {want_mm})");
            assert!(
                (rms_mm / want_mm - 1.0).abs() < 0.05,
                "{psd} {l1}–{l2} m seed {seed}: {rms_mm} vs {want_mm} mm"
            );
        }
    }
}

/// Welch PSD of a long ORE profile (26 km, Δx = 0.1 m) lies within [0.8, 1.25] of the target in
/// every judged one-third-octave band, and the check's variance ratio within 5 %.
#[test]
fn welch_band_ratios_within_tolerance() {
    // track.md §5: band ratio within [0.8, 1.25] where a band holds ≥ 10 Welch bins; the
    // relative standard error of a band is ≈ 1/sqrt(segments × bins) ≤ 6 % here.
    for (psd, lmin, lmax, seed) in [
        (ORE_LOW, 1.0, 150.0, 1),
        ("type = \"fra\"\nclass = 6", 1.524, 150.0, 2),
        ("type = \"tbt3352\"", 2.0, 120.0, 3),
    ] {
        let t = track(psd, lmin, lmax);
        let length = 26214.4;
        let p = t.synthesise(0.0, length, seed, Some(0.1)).unwrap();
        let r = check::check(&t, &p, length).unwrap();
        let judged: Vec<_> = r.bands.iter().filter(|b| b.judged).collect();
        eprintln!(
            "welch {psd:?}: {} judged bands, ratios {:.4}..{:.4}, variance ratio {:.5}",
            judged.len(),
            r.ratio_min,
            r.ratio_max,
            r.variance_ratio
        );
        assert!(
            judged.len() >= 12,
            "{psd}: only {} judged bands",
            judged.len()
        );
        for b in &judged {
            assert!(
                (0.8..=1.25).contains(&b.ratio),
                "{psd}: band {} m ratio {}",
                b.lambda_centre_m,
                b.ratio
            );
        }
        assert!(
            (r.variance_ratio - 1.0).abs() < 0.05,
            "{psd}: {}",
            r.variance_ratio
        );
    }
}

/// Determinism: a seed gives a bit-identical profile (first samples pinned), on any thread;
/// different seeds give different profiles.
#[test]
fn same_seed_same_bits() {
    let t = track(ORE_LOW, 1.0, 150.0);
    let a = t.synthesise(0.0, 1000.0, 42, None).unwrap();
    // Pinned: ChaCha20 phases (seed 42), 15000-point grid, scalar FFT decimated by D = 4 (four
    // 3750-point sub-transforms). A change here changes every published profile: only on
    // purpose (the decimated transform of issue #13 moved these by 1–2 units in the last place).
    let got: Vec<u64> = a.samples()[..4].iter().map(|v| v.to_bits()).collect();
    let pinned: Vec<u64> = PINNED_SEED_42.iter().map(|v| v.to_bits()).collect();
    assert_eq!(got, pinned, "first samples {:?}", &a.samples()[..4]);
    let b = std::thread::spawn(move || {
        track(ORE_LOW, 1.0, 150.0)
            .synthesise(0.0, 1000.0, 42, None)
            .unwrap()
    })
    .join()
    .unwrap();
    assert!(
        a.samples()
            .iter()
            .zip(b.samples())
            .all(|(x, y)| x.to_bits() == y.to_bits())
    );
    let c = t.synthesise(0.0, 1000.0, 43, None).unwrap();
    let differ = a
        .samples()
        .iter()
        .zip(c.samples())
        .filter(|(x, y)| x != y)
        .count();
    assert!(
        differ > a.samples().len() * 9 / 10,
        "seeds 42 and 43 share {differ} samples"
    );
}

/// First four node elevations (m) of ORE low, 1–150 m, 1000 m, seed 42, default spacing 0.1 m
/// (shortest round-trip decimal: the literal's bits are the sample's bits).
const PINNED_SEED_42: [f64; 4] = [
    -0.002633009006894006,
    -0.002665098950501776,
    -0.0027006444043552566,
    -0.0027349375347734736,
];

/// The FFT equals the direct sum Σ a_k cos(Ω_k x + φ_k) of the random-phase series (a second
/// method) at the nodes, and the Hermite interpolant and its slope follow the series between
/// nodes to the cubic's error (Ω·Δx)⁴/384.
#[test]
fn fft_matches_direct_sum_and_interpolation() {
    let t = track(ORE_LOW, 1.0, 150.0);
    let length = 1500.0;
    let dx = 0.1;
    let p = t.synthesise(0.0, length, 5, Some(dx)).unwrap();
    let n = p.samples().len();
    let (lo, hi) = t.band_rad_per_m();
    let d_omega = 2.0 * PI / (n as f64 * dx);
    // Rebuild the lines from the documented recipe: phases from the ChaCha20 stream in line
    // order, a_k = sqrt(2 S(Ω_k) w_k), w_k the band part of the line's cell.
    let mut rng = synth::phase_rng(5);
    let psd = t.psd().unwrap();
    let lines: Vec<(f64, f64, f64)> = (1..n / 2)
        .map(|k| {
            let phi = 2.0 * PI * synth::unit_uniform(&mut rng);
            let o = k as f64 * d_omega;
            let w = ((o + 0.5 * d_omega).min(hi) - (o - 0.5 * d_omega).max(lo)).max(0.0);
            ((2.0 * psd.spatial(o) * w).sqrt(), o, phi)
        })
        .filter(|l| l.0 > 0.0)
        .collect();
    let direct = |x: f64| {
        lines
            .iter()
            .map(|(a, o, f)| a * (o * x + f).cos())
            .sum::<f64>()
    };
    let direct_slope = |x: f64| {
        lines
            .iter()
            .map(|(a, o, f)| -a * o * (o * x + f).sin())
            .sum::<f64>()
    };
    let rms = (lines.iter().map(|l| l.0 * l.0 / 2.0).sum::<f64>()).sqrt();
    let slope_rms = (lines.iter().map(|l| (l.0 * l.1).powi(2) / 2.0).sum::<f64>()).sqrt();
    for i in (0..n).step_by(997) {
        let x = i as f64 * dx;
        // FFT vs direct sum: rounding only (~1e-16·√lines relative to the rms).
        assert!((p.samples()[i] - direct(x)).abs() < 1e-11 * rms, "node {i}");
        assert!((p.irregularity_slopes()[i] - direct_slope(x)).abs() < 1e-11 * slope_rms);
        // Between nodes: the Hermite cubic. Its error is ≈ (ΩΔx)⁴/384·a at the shortest lines
        // (≈ 4e-4 of their amplitude); relative to the rms: < 1e-3.
        let xm = x + 0.37 * dx;
        assert!(
            (p.elevation(xm) - direct(xm)).abs() < 1e-3 * rms,
            "x = {xm}"
        );
        // The slope's error is one order lower in Δx: (ΩΔx)³/24 ≈ 1 % of the shortest lines.
        assert!(
            (p.slope(xm) - direct_slope(xm)).abs() < 2e-2 * slope_rms,
            "x = {xm}"
        );
    }
}

/// Convergence: the interpolation error between nodes falls as Δx⁴ (cubic Hermite with exact
/// node slopes) on one and the same series.
#[test]
fn interpolation_converges_as_h4() {
    // With N·Δx fixed (2048 m here), halving Δx keeps ΔΩ and every in-band line and phase: the
    // grids sample one series, so the errors compare one interpolant with another.
    let t = track(ORE_LOW, 1.0, 150.0);
    let mut errors = Vec::new();
    let fine_dx = 0.125 / 64.0;
    for dx in [0.125, 0.0625, 0.03125] {
        let p = t.synthesise(0.0, 2048.0, 3, Some(dx)).unwrap();
        assert!((p.end_m() - 2048.0).abs() < 1e-9, "period {}", p.end_m());
        let fine = t.synthesise(0.0, 2048.0, 3, Some(fine_dx)).unwrap();
        // Reference: nodes of a finer grid (on the series to rounding).
        let ratio = (dx / fine_dx).round() as usize;
        // Midpoints of every interval over the first 500 m (fine node j·ratio + ratio/2).
        let mut e: f64 = 0.0;
        for j in 0..(500.0 / dx) as usize {
            let i = j * ratio + ratio / 2;
            let x = i as f64 * fine_dx;
            e = e.max((p.elevation(x) - fine.samples()[i]).abs());
        }
        errors.push(e);
    }
    eprintln!("Hermite max errors at dx 0.125/0.0625/0.03125 m: {errors:?}");
    for w in errors.windows(2) {
        let order = (w[0] / w[1]).log2();
        // Asymptotic order 4 (Δx ≤ λ_min/8 here); 3.7 leaves room for the sample of points.
        assert!(order > 3.7, "errors {errors:?}");
    }
}

/// Slope is the derivative of elevation: central differences of elevation() equal slope().
#[test]
fn slope_is_derivative_of_elevation() {
    let t = track(ORE_HIGH, 1.0, 150.0);
    let p = t.synthesise(-20.0, 500.0, 11, None).unwrap();
    let scale = p
        .irregularity_slopes()
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()));
    let h = 1e-5;
    for k in 0..400 {
        let s = -20.0 + k as f64 * 1.2345;
        let fd = (p.elevation(s + h) - p.elevation(s - h)) / (2.0 * h);
        // Central difference error ~h²·η''' plus rounding ε·η/h ≈ 1e-9·scale.
        assert!(
            (fd - p.slope(s)).abs() < 1e-6 * scale,
            "s = {s}: {fd} vs {}",
            p.slope(s)
        );
    }
}

/// Coverage: the profile covers [start, start + length] and wraps with its period.
#[test]
fn coverage_and_periodicity() {
    let t = track(ORE_LOW, 1.0, 150.0);
    let p = t.synthesise(-18.0, 3000.0, 1, None).unwrap();
    assert_eq!(p.start_m(), -18.0);
    assert!(p.end_m() >= -18.0 + 3000.0);
    let period = p.end_m() - p.start_m();
    for s in [-18.0, 0.0, 123.456, 2981.9] {
        assert!((p.elevation(s) - p.elevation(s + period)).abs() < 1e-12);
    }
    assert_eq!(p.elevation(p.start_m()), p.samples()[0]);
}
