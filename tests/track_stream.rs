//! The streamed track profile: identical to the one-shot synthesis for a run that fits in one
//! block; across many cross-faded blocks the variance, the spectrum and the slope stay right;
//! deterministic; bounded buffers; defects in place.

use std::f64::consts::PI;
use std::path::Path;

use railride::signal::welch;
use railride::track::{ProfileStream, TrackModel};

const ORE_LOW: &str = "[psd]\ntype = \"ore-b176\"\nlevel = \"low\"\n[band]\nlambda_min_m = 1.0\nlambda_max_m = 150.0\n";

fn track(text: &str) -> TrackModel {
    TrackModel::parse(text, Path::new("test.toml")).expect("valid track")
}

/// Small blocks (2¹⁵ points = 3276.8 m at 0.1 m) so a test crosses many joins: with the
/// 1500-m cross-fade (10·λ_max) most of each block is cross-fade, the hardest case.
const SMALL_BLOCK: usize = 1 << 15;
const DX: f64 = 0.1;

fn small_stream(t: &TrackModel, seed: u64) -> ProfileStream {
    // The length hint is far beyond one block: the stream is made of streamed blocks only.
    t.stream_with_block(0.0, 1e7, seed, Some(DX), 25.0, SMALL_BLOCK)
        .unwrap()
}

/// Elevations read at `s = i·DX` over `[from, from + length)`.
fn read(st: &mut ProfileStream, from: f64, length: f64) -> Vec<f64> {
    let i0 = (from / DX).round() as usize;
    let n = (length / DX).round() as usize;
    (i0..i0 + n)
        .map(|i| st.elevation_and_slope(i as f64 * DX).0)
        .collect()
}

/// A run that fits in one block reads exactly (bit for bit) the one-shot synthesis, as the
/// simulator reads it: leading point advancing by v·Δt, trailing points up to 21.6 m behind.
#[test]
fn one_block_run_equals_synthesise_bit_for_bit() {
    // The same numbers as before streaming: the simulator's pinned results depend on it.
    let shipped = Path::new(env!("CARGO_MANIFEST_DIR")).join("tracks/ore-b176-low-dip.toml");
    let t = TrackModel::load(&shipped).unwrap();
    let (start, length, seed) = (-22.6, 20_000.0, 7);
    let p = t.synthesise(start, length, seed, None).unwrap();
    let mut st = t.stream(start, length, seed, None, 21.6).unwrap();
    let offsets = [0.0, 2.5, 19.1, 21.6];
    let ds = 200.0 / 3.6 / 1000.0;
    let steps = ((length - 23.0) / ds) as usize;
    let mut checked = 0;
    for k in 0..steps {
        let s = k as f64 * ds;
        for d in offsets {
            let (e, sl) = st.elevation_and_slope(s - d);
            assert_eq!(e.to_bits(), p.elevation(s - d).to_bits(), "η at {}", s - d);
            assert_eq!(sl.to_bits(), p.slope(s - d).to_bits(), "η' at {}", s - d);
            checked += 1;
        }
    }
    eprintln!("{checked} reads bit-identical to synthesise");
}

/// Longer than one block: the first block is still the one-shot synthesis of one block length
/// (seed stream 0) up to the first cross-fade.
#[test]
fn first_streamed_block_is_the_synthesis_of_one_block() {
    // Same Hermite, same FFT, same phases: bit-identical up to the first join.
    let t = track(ORE_LOW);
    let p = t
        .synthesise(0.0, SMALL_BLOCK as f64 * DX, 3, Some(DX))
        .unwrap();
    let mut st = small_stream(&t, 3);
    let join = st.joins_m(1)[0];
    let mut s = 0.0;
    while s < join {
        let (e, sl) = st.elevation_and_slope(s);
        assert_eq!(e.to_bits(), p.elevation(s).to_bits(), "at {s}");
        assert_eq!(sl.to_bits(), p.slope(s).to_bits(), "at {s}");
        s += 0.37;
    }
}

/// Variance over 100 λ_max and more of a many-block stream equals the band integral of the PSD
/// within 5 %.
#[test]
fn variance_across_blocks_matches_band_integral() {
    // The cross-fade is power-complementary, so the expected variance is exactly the blocks'
    // Σ a²/2 ≈ ∫ S dΩ; what remains is the sampling scatter of a finite record, whose relative
    // standard deviation for 180 km of ORE low (most power near 150 m: ~1200 independent
    // long-wave cycles) is ≈ 1.5–2 %: 5 % is 2.5 standard deviations and still fails for a
    // window that is not power-complementary (a linear fade loses 1/3 of the variance in the
    // fades, ≈ 28 % here).
    let t = track(ORE_LOW);
    let target = t.band_variance_m2().unwrap();
    for seed in [1, 2, 3] {
        let mut st = small_stream(&t, seed);
        let x = read(&mut st, 0.0, 180_000.0);
        let mean = x.iter().sum::<f64>() / x.len() as f64;
        let var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / x.len() as f64;
        let ratio = var / target;
        eprintln!("seed {seed}: variance ratio {ratio:.4} over 180 km (≈ 100 blocks)");
        assert!((ratio - 1.0).abs() < 0.05, "seed {seed}: {ratio}");
    }
}

/// Welch PSD of a many-block stream against the target in every one-third-octave band holding
/// ≥ 10 bins, away from the band edges: within [0.8, 1.25].
#[test]
fn welch_band_ratios_across_blocks() {
    // track.md §5 tolerance (as for the one-shot synthesis). 90 km, segments of 2¹⁴ samples:
    // ≈ 110 segments, so a band of ≥ 10 bins has a relative standard error ≤ 3 %; a window
    // that smeared the lines by more than a band (≈ 23 %) or lost power in the fades would fail.
    let t = track(ORE_LOW);
    let mut st = small_stream(&t, 11);
    let x = read(&mut st, 0.0, 90_000.0);
    let fs = 1.0 / DX;
    let nperseg = 1 << 14;
    let psd = welch(&x, fs, nperseg, nperseg / 2).unwrap();
    let (lmin, lmax) = t.band_m();
    let (mut lo, mut hi, mut judged) = (f64::INFINITY, 0.0f64, 0);
    for j in 0..=30 {
        let centre = 10f64.powf(j as f64 / 10.0);
        let (l_lo, l_hi) = (centre / 10f64.powf(0.05), centre * 10f64.powf(0.05));
        if l_lo < 1.3 * lmin || l_hi > lmax / 1.3 {
            continue;
        }
        let (mut w, mut s, mut bins) = (0.0, 0.0, 0);
        for (f, p) in psd.frequency_hz.iter().zip(&psd.density) {
            // f in cycles/m; the Welch density is per cycle/m: S_Ω = P/2π.
            if *f >= 1.0 / l_hi && *f < 1.0 / l_lo {
                w += p / (2.0 * PI);
                s += t.psd_spatial(2.0 * PI * f).unwrap();
                bins += 1;
            }
        }
        if bins < 10 {
            continue;
        }
        let ratio = w / s;
        lo = lo.min(ratio);
        hi = hi.max(ratio);
        judged += 1;
        assert!(
            (0.8..=1.25).contains(&ratio),
            "band {centre:.2} m: ratio {ratio}"
        );
    }
    eprintln!("{judged} judged bands, ratios {lo:.4}..{hi:.4}");
    assert!(judged >= 12, "only {judged} bands judged");
}

/// Slope equals the central-difference derivative of the elevation everywhere, inside the
/// cross-fades (where the window's derivative contributes) and across block joins.
#[test]
fn slope_is_derivative_of_elevation_across_fades() {
    // Central difference with h = 10⁻⁴ m of a piecewise cubic: truncation h²/6·|η'''| ≤ 10⁻⁹
    // (|η'''| ≲ Σ a·Ω³ < 0.5 m/m³ for ORE low, 1–150 m), rounding ≈ 10⁻¹⁶·|η|/h ≈ 10⁻¹⁴. The
    // tolerance 10⁻⁸ m/m is 500 times smaller than the window-derivative term θ′·(cos θ·z_k −
    // sin θ·z_{k−1}) (≈ 5·10⁻⁶ m/m for z ≈ 3 mm, O = 1500 m) the test is there to check.
    let t = track(ORE_LOW);
    let mut st = small_stream(&t, 5);
    let joins = st.joins_m(6);
    let o = st.overlap_m().unwrap();
    let h = 1e-4;
    let mut worst: f64 = 0.0;
    let mut s = 10.0;
    let mut in_fade = 0;
    while s < joins[5] + o + 100.0 {
        let (_, m) = st.elevation_and_slope(s);
        let (zm, _) = st.elevation_and_slope(s - h);
        let (zp, _) = st.elevation_and_slope(s + h);
        let fd = (zp - zm) / (2.0 * h);
        worst = worst.max((m - fd).abs());
        assert!(
            (m - fd).abs() < 1e-8,
            "at {s} m: slope {m}, difference {fd}"
        );
        if joins.iter().any(|a| s >= *a && s <= a + o) {
            in_fade += 1;
        }
        s += 1.713;
    }
    // Exactly at the joins and the fades' ends (C¹: the window's derivative vanishes there).
    let mut fresh = small_stream(&t, 5);
    for a in &joins {
        for x in [*a, a + o] {
            let (zm, _) = fresh.elevation_and_slope(x - h);
            let (zp, _) = fresh.elevation_and_slope(x + h);
            let (_, m) = fresh.elevation_and_slope(x);
            let fd = (zp - zm) / (2.0 * h);
            assert!((m - fd).abs() < 1e-8, "at join {x} m: {m} vs {fd}");
        }
    }
    eprintln!("max |slope − central difference| = {worst:.3e} m/m, {in_fade} points in fades");
    assert!(in_fade > 1000);
}

/// A run's stream read past the run's length goes on (cross-faded into streamed blocks) with
/// the band's variance, continuous, instead of repeating the one-shot period.
#[test]
fn short_run_stream_continues_past_its_period() {
    // Same 5 % as the variance test; 90 km (after the 3-km one-shot period) is ≈ 50 blocks.
    let t = track(ORE_LOW);
    let target = t.band_variance_m2().unwrap();
    let mut st = t
        .stream_with_block(0.0, 3000.0, 9, Some(DX), 25.0, SMALL_BLOCK)
        .unwrap();
    let x = read(&mut st, 0.0, 93_000.0);
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    let var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / x.len() as f64;
    eprintln!(
        "variance ratio past a short run's period: {:.4}",
        var / target
    );
    assert!((var / target - 1.0).abs() < 0.05);
    // No jump anywhere: neighbours 0.1 m apart differ by ≤ 0.1 m × max slope (< 0.05 m/m).
    let jump = x
        .windows(2)
        .map(|w| (w[1] - w[0]).abs())
        .fold(0.0, f64::max);
    assert!(jump < 5e-3 * DX, "largest step {jump}");
}

/// Determinism: a seed gives the same stream bit for bit (also when read from far ahead, so
/// blocks do not depend on the path); another seed gives another stream.
#[test]
fn same_seed_same_stream() {
    let t = track(ORE_LOW);
    let mut a = small_stream(&t, 42);
    let mut b = small_stream(&t, 42);
    let mut c = small_stream(&t, 43);
    let xa = read(&mut a, 0.0, 20_000.0);
    let xb = read(&mut b, 0.0, 20_000.0);
    let xc = read(&mut c, 0.0, 20_000.0);
    assert!(xa.iter().zip(&xb).all(|(p, q)| p.to_bits() == q.to_bits()));
    let differ = xa.iter().zip(&xc).filter(|(p, q)| p != q).count();
    assert!(differ > xa.len() * 99 / 100, "only {differ} samples differ");
    // Jumping straight to 15 km gives the walked values.
    let mut d = small_stream(&t, 42);
    let from = 15_000.0;
    let i0 = (from / DX).round() as usize;
    let xd = read(&mut d, from, 5_000.0);
    assert!(
        xd.iter()
            .zip(&xa[i0..])
            .all(|(p, q)| p.to_bits() == q.to_bits())
    );
}

/// Bounded memory: the stream's buffers are the same after 5 km and after 1000 km, and hold at
/// most two blocks plus the FFT scratch.
#[test]
fn buffers_do_not_grow_with_distance() {
    let t = track(ORE_LOW);
    let mut st = small_stream(&t, 1);
    let mut s = 0.0;
    let mut walk = |st: &mut ProfileStream, to: f64| {
        while s < to {
            for d in [0.0, 21.6] {
                st.elevation_and_slope(s - d);
            }
            s += 5.0;
        }
    };
    walk(&mut st, 5_000.0);
    let after_5km = st.capacity_samples();
    walk(&mut st, 1_000_000.0);
    let after_1000km = st.capacity_samples();
    eprintln!("capacity: {after_5km} samples after 5 km, {after_1000km} after 1000 km");
    assert_eq!(after_5km, after_1000km);
    assert!(after_1000km <= 3 * SMALL_BLOCK);
}

/// Defects appear at their positions in the stream, in a cross-fade and far beyond the first
/// block: the stream with defects minus the stream without is the defect's raised cosine.
#[test]
fn defects_at_their_positions() {
    // Same random part, defects added analytically: equal to round-off of the sum (10⁻¹⁵ m).
    let with = track(&format!(
        "{ORE_LOW}[[defect]]\nshape = \"dip\"\nposition_m = 2500.0\nlength_m = 10.0\ndepth_m = 0.004\n\
         [[defect]]\nshape = \"bump\"\nposition_m = 250000.0\nlength_m = 6.0\ndepth_m = 0.002\n"
    ));
    let without = track(ORE_LOW);
    let mut a = small_stream(&with, 4);
    let mut b = small_stream(&without, 4);
    let joins = a.joins_m(1);
    let o = a.overlap_m().unwrap();
    assert!(
        2500.0 > joins[0] && 2500.0 < joins[0] + o,
        "dip inside the first fade"
    );
    let mut s = 2490.0;
    while s < 250_010.0 {
        let (za, ma) = a.elevation_and_slope(s);
        let (zb, mb) = b.elevation_and_slope(s);
        let d = with.defects();
        let (dz, dm) = (
            d.iter().map(|x| x.elevation(s)).sum::<f64>(),
            d.iter().map(|x| x.slope(s)).sum::<f64>(),
        );
        assert!((za - zb - dz).abs() < 1e-15, "η at {s}");
        assert!((ma - mb - dm).abs() < 1e-14, "η' at {s}");
        s += if (s - 2500.0).abs() < 10.0 || (s - 250_000.0).abs() < 10.0 {
            0.05
        } else {
            50.0
        };
    }
    assert!(
        (a.elevation_and_slope(250_000.0).0 - b.elevation_and_slope(250_000.0).0 - 0.002).abs()
            < 1e-15
    );
}

/// A measured profile is not streamed: its stream reads the resampled file exactly as
/// `synthesise` gives it (bit for bit), and it still refuses a run beyond the file.
#[test]
fn measured_profile_stream_is_the_profile() {
    let dir = tempfile::tempdir().unwrap();
    let mut csv = String::from("x_m,z_m\n");
    for i in 0..=2000 {
        let x = i as f64 * 0.25;
        csv.push_str(&format!("{x},{}\n", 1e-3 * (0.05 * x).sin()));
    }
    std::fs::write(dir.path().join("m.csv"), csv).unwrap();
    let path = dir.path().join("m.toml");
    let t = TrackModel::parse("[profile]\nfile = \"m.csv\"\n", &path).unwrap();
    let p = t.synthesise(0.0, 400.0, 1, None).unwrap();
    let mut st = t.stream(0.0, 400.0, 1, None, 20.0).unwrap();
    for i in 0..4000 {
        let s = i as f64 * 0.1;
        let (e, sl) = st.elevation_and_slope(s);
        assert_eq!(e.to_bits(), p.elevation(s).to_bits());
        assert_eq!(sl.to_bits(), p.slope(s).to_bits());
    }
    assert!(t.stream(0.0, 600.0, 1, None, 20.0).is_err());
}

/// A stream read behind its lookback gives the profile there (the block asked for is
/// synthesised again), never another block's data: after reading five blocks ahead, points in
/// block 2 equal a fresh stream's, bit for bit.
#[test]
fn reading_behind_the_lookback_never_reads_another_block() {
    let t = track(ORE_LOW);
    let mut fresh = small_stream(&t, 11);
    let mut ahead = small_stream(&t, 11);
    let joins = ahead.joins_m(6);
    let (a2, a3) = (joins[1], joins[2]);
    let probe: Vec<f64> = (0..20)
        .map(|i| a2 + (a3 - a2) * (i as f64 + 0.5) / 20.0)
        .collect();
    let expected: Vec<(f64, f64)> = probe
        .iter()
        .map(|&s| fresh.elevation_and_slope(s))
        .collect();
    ahead.elevation_and_slope(joins[5] + 1.0);
    for (&s, e) in probe.iter().zip(&expected) {
        let got = ahead.elevation_and_slope(s);
        assert_eq!(got, *e, "at {s} m (stream read up to {} m)", joins[5] + 1.0);
    }
}
