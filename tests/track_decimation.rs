//! The band-limited, decimated inverse transform of the track synthesis: D sub-transforms of
//! N/D points give the full N-point transform of the same spectrum (to rounding), for 5-smooth
//! and power-of-two grids and bands where each D from 1 to 8 is taken; the same bits for any
//! thread count; the phase generator left where drawing every phase would leave it.

use std::f64::consts::PI;

use railride::numeric::memory::PagePool;
use railride::track::Psd;
use railride::track::synth;
use rand_chacha::rand_core::Rng;

/// Highest line k < N/2 whose cell [Ω_k − ΔΩ/2, Ω_k + ΔΩ/2] reaches into the band below
/// `omega_hi` (the documented recipe, independent of the code's loop).
fn k_hi(n: usize, dx: f64, omega_hi: f64) -> usize {
    let d_omega = 2.0 * PI / (n as f64 * dx);
    (1..n / 2)
        .rev()
        .find(|&k| (k as f64 - 0.5) * d_omega < omega_hi)
        .unwrap_or(0)
}

fn rms(x: &[f64]) -> f64 {
    (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt()
}

/// `f` on a rayon pool of `threads` threads.
fn on_threads<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("thread pool")
        .install(f)
}

fn bits(x: &[f64]) -> Vec<u64> {
    x.iter().map(|v| v.to_bits()).collect()
}

/// Decimated = full transform within 1e-12 of the rms (elevation and slope), for N 5-smooth and
/// powers of two and bands giving D = 1, 2, 4, 5, 6, 8; bit-identical on 1, 2 and 3 threads;
/// D = 1 (no decimation fits) is the full transform itself, bit for bit.
#[test]
fn decimated_equals_full_transform() {
    // Both sum the same ≤ N/2 lines; the transforms differ only in rounding (measured ≤ 2e-14
    // of the rms, the slope, weighted to the short lines, the most): 1e-12 is 50 times that,
    // and still far below what one line in a wrong bin or with a wrong twiddle would give.
    let ore = Psd::ore_b176_low();
    // (N, Δx m, λ_min m, λ_max m, expected D)
    let cases: [(usize, f64, f64, f64, usize); 9] = [
        (259_200, 0.1, 1.0, 150.0, 4), // simulate --speed 300, 300 s: 2^7·3^4·5^2
        (15_000, 0.1, 1.0, 150.0, 4),  // 2^3·3·5^4
        (1 << 15, 0.1, 1.0, 150.0, 4), // a streamed block (tests' size)
        (1 << 12, 0.1, 2.0, 150.0, 8), // power of two, narrower band
        (18_000, 0.1, 1.4, 150.0, 6),  // 2^4·3^2·5^3: k_hi ≈ N/14
        (22_500, 0.1, 1.1, 150.0, 5),  // 2^2·3^2·5^4: 6 does not fit, 5 does
        (6_250, 0.1, 1.0, 150.0, 2),   // 2·5^5: 5 does not fit (2·k_hi + 1 = 1251 > 1250)
        (3_600, 0.1, 0.3, 150.0, 1),   // λ_min = 3Δx: k_hi ≈ N/3, no D > 1 fits
        (4_096, 0.05, 0.15, 50.0, 1),  // power of two, k_hi ≈ N/3
    ];
    for (n, dx, lmin, lmax, want_d) in cases {
        let band = (2.0 * PI / lmax, 2.0 * PI / lmin);
        let kh = k_hi(n, dx, band.1);
        assert_eq!(synth::decimation(n, kh), want_d, "N = {n}, k_hi = {kh}");
        let psd = |o: f64| ore.spatial(o);
        let (zf, mf) = synth::random_phase_series_full(psd, band, n, dx, 9);
        let (zd, md) = on_threads(1, || {
            synth::random_phase_series(psd, band, n, dx, 9, &PagePool::default())
        });
        let (ez, em) = (rms(&zf), rms(&mf));
        let dz = zd
            .iter()
            .zip(&zf)
            .fold(0.0f64, |e, (a, b)| e.max((a - b).abs()));
        let dm = md
            .iter()
            .zip(&mf)
            .fold(0.0f64, |e, (a, b)| e.max((a - b).abs()));
        eprintln!(
            "N = {n}, D = {want_d}: max |Δz| = {:.2e} rms, max |Δz'| = {:.2e} rms",
            dz / ez,
            dm / em
        );
        assert!(ez > 0.0 && dz <= 1e-12 * ez, "N = {n}: {dz} vs rms {ez}");
        assert!(em > 0.0 && dm <= 1e-12 * em, "N = {n}: {dm} vs rms {em}");
        if want_d == 1 {
            assert_eq!(bits(&zd), bits(&zf), "N = {n}: D = 1 is the full transform");
            assert_eq!(bits(&md), bits(&mf), "N = {n}: D = 1 is the full transform");
        }
        for threads in [2, 3] {
            let (z, m) = on_threads(threads, || {
                synth::random_phase_series(psd, band, n, dx, 9, &PagePool::default())
            });
            assert_eq!(bits(&z), bits(&zd), "N = {n}, {threads} threads");
            assert_eq!(bits(&m), bits(&md), "N = {n}, {threads} threads");
        }
    }
}

/// Buffers are overwritten whole: nodes synthesised into buffers holding another block's
/// values (or garbage) equal those into fresh ones, bit for bit.
#[test]
fn reused_buffers_are_overwritten() {
    let ore = Psd::ore_b176_low();
    let band = (2.0 * PI / 150.0, 2.0 * PI);
    let n = 1 << 14;
    let (fresh_z, fresh_m) =
        synth::random_phase_series(|o| ore.spatial(o), band, n, 0.1, 4, &PagePool::default());
    let (mut z, mut m) = (vec![f64::NAN; n], vec![1e300; n]);
    for seed in [3, 4] {
        synth::random_phase_nodes(
            |o| ore.spatial(o),
            band,
            0.1,
            &mut synth::phase_rng(seed),
            &mut z,
            &mut m,
            &PagePool::default(),
        );
    }
    assert_eq!(bits(&z), bits(&fresh_z));
    assert_eq!(bits(&m), bits(&fresh_m));
}

/// The generator ends where drawing one phase for every line k = 1 … N/2−1 leaves it (the lines
/// above the band are skipped, not left undrawn), and the lines it keeps got the phases of the
/// full recipe (the decimated series equals the full one, above).
#[test]
fn phase_stream_is_unchanged() {
    let ore = Psd::ore_b176_low();
    let n = 10_000;
    for lmin in [1.0, 0.3, 5.0] {
        let band = (2.0 * PI / 150.0, 2.0 * PI / lmin);
        let mut skipped = synth::phase_rng(21);
        let (mut z, mut m) = (vec![0.0; n], vec![0.0; n]);
        synth::random_phase_nodes(
            |o| ore.spatial(o),
            band,
            0.1,
            &mut skipped,
            &mut z,
            &mut m,
            &PagePool::default(),
        );
        let mut drawn = synth::phase_rng(21);
        for _ in 1..n / 2 {
            synth::unit_uniform(&mut drawn);
        }
        assert_eq!(skipped.next_u64(), drawn.next_u64(), "λ_min = {lmin} m");
    }
}
