//! Random-phase inverse-FFT synthesis of a band-limited profile (`reference/track.md` §4b).
//!
//! On a grid of N points (N even, 5-smooth: [`grid_points`]), Δx apart, the lines are Ω_k = k·ΔΩ,
//! ΔΩ = 2π/(N·Δx), with amplitudes `a_k = sqrt(2·S(Ω_k)·w_k)` (S one-sided) and phases φ_k
//! uniform on [0, 2π). The weight `w_k` is the part of the line's cell [Ω_k − ΔΩ/2, Ω_k + ΔΩ/2]
//! inside the band — ΔΩ inside, a fraction at the two band edges, 0 outside — so `Σ a_k²/2` is
//! the midpoint rule for `∫_band S dΩ` without the half-line excess of closed band ends:
//! `z(x) = Σ_k a_k·cos(Ω_k·(x − x₀) + φ_k)`, exactly periodic over N·Δx; its variance over one
//! period is `Σ a_k²/2 ≈ ∫_band S dΩ` (to O(ΔΩ²)). The slope `dz/dx = −Σ a_k Ω_k sin(·)` comes from the same
//! transform: both real sequences are packed into one complex inverse FFT
//! (`Y_k = X_k + i·D_k`, `D_k = iΩ_k·X_k`), so `Re y = z`, `Im y = dz/dx`.
//!
//! **Band-limited, decimated transform** ([`random_phase_nodes`]). `Y_k` is non-zero only for
//! wrapped indices 1 ≤ |k| ≤ k_hi, the highest line whose cell reaches into the band:
//! k_hi ≈ N·Δx/λ_min, N/10 at the default spacing λ_min/10. For a divisor D of N with
//! 2·k_hi + 1 ≤ N/D, write node n = D·m + r (0 ≤ r < D, 0 ≤ m < N/D); then
//! `y[D·m + r] = Σ_k (Y_k·e^{2πi·k·r/N})·e^{2πi·k·m/(N/D)}`: residue r is an inverse FFT of
//! N/D points of the lines, each folded into bin k mod N/D (the 2·k_hi + 1 lines land in
//! distinct bins) and multiplied by the twiddle e^{2πi·k·r/N}. D sub-transforms of N/D points
//! cost less than one of N (N·log(N/D) against N·log N, plus D·2·k_hi twiddle products, and
//! plans of N/D twiddles), they run in parallel, and no N-point spectrum is ever built: the
//! lines are kept compactly (k_hi of them, drawn in order so the random stream is the full
//! recipe's) and each result is written straight into the elevation and slope nodes.
//!
//! **Choice of D** ([`decimation`]). The largest divisor of N in 2 ..= [`MAX_DECIMATION`] = 8
//! whose N/D bins hold the 2·k_hi + 1 lines, k_hi found from the band's upper edge and the grid
//! before any line is drawn (not from the PSD's values, nor from a table of sizes); D = 1, the
//! full transform, when none does. Largest, because the transforms shrink and the parallelism
//! grows with D while the folding work (≈ D·2·k_hi ≤ N products) stays below one pass over the
//! nodes; 8 bounds that folding work and the D passes of strided writes. For the default band
//! (k_hi = N/10) on a 5-smooth grid D = 4 (5 needs 2·k_hi + 1 ≤ N/5, one line too many); for a
//! power-of-two streamed block also D = 4. The twiddles are computed from the exact integer
//! angle (k·r) mod N (`Roots` in `decimated.rs`), never by repeated multiplication, so their
//! error is a few units in the last place at every k. With more than one thread, the N/D plan
//! is fetched (in a fresh process, made) by a rayon task while the calling thread draws the
//! lines, which also wakes a worker for the sub-transforms.
//!
//! **Portability.** Phases come from ChaCha20 (`rand_chacha`, a specified, value-stable stream),
//! seeded with the little-endian bytes of the seed, converted to [0, 1) as `(u64 >> 11)·2⁻⁵³`
//! by this code (not by a library whose conversion may change). The FFTs are rustfft's *scalar*
//! planner: realfft (and rustfft's default planner) pick AVX/SSE/NEON code paths at run time,
//! whose rounding differs from machine to machine. Every number is then a fixed sequence of
//! IEEE-754 operations and of `sin_cos` (libm, as in rustfft's own twiddles and in
//! `from_polar`), fixed by N, the band and the seed: D depends on N, Δx and the band only,
//! the arithmetic of sub-transform r on (N, D, r) only. The sub-transforms run as rayon tasks, but
//! each node is written by exactly one of them and no sum crosses two, so the thread count,
//! the scheduling and which task's buffers are used cannot change a bit (tested with 1, 2 and
//! 3 threads). The numbers differ from the full N-point transform's in the last bits (≤ 2e-14
//! of the rms; [`random_phase_series_full`] keeps that transform as the reference).

use std::f64::consts::PI;

use rand_chacha::ChaCha20Rng;
use rand_chacha::rand_core::{Rng, SeedableRng};
use rustfft::num_complex::Complex64;

use crate::numeric::memory::{PageBuffer, PagePool};

mod decimated;

pub use decimated::{MAX_DECIMATION, decimation, random_phase_nodes};

/// Most grid points a synthesis may use (2²⁵ ≈ 33.5 million, ≈ 1 GB of working memory).
pub const MAX_POINTS: usize = 1 << 25;

/// The phase generator for `seed`: ChaCha20 keyed by the seed's little-endian bytes.
pub fn phase_rng(seed: u64) -> ChaCha20Rng {
    let mut key = [0u8; 32];
    key[..8].copy_from_slice(&seed.to_le_bytes());
    ChaCha20Rng::from_seed(key)
}

/// A uniform number in [0, 1) from the top 53 bits of the next `u64`.
pub fn unit_uniform(rng: &mut ChaCha20Rng) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// Grid size: the smallest even 5-smooth integer N = 2^a·3^b·5^c (a ≥ 1, N ≥ 16) with
/// `N·Δx ≥ min_period_m` — within a few per cent of the request, so that a record of the
/// requested length spans (nearly) one whole period and its variance is that of the lines;
/// 5-smooth sizes keep the FFT fast. `usize::MAX` beyond [`MAX_POINTS`].
pub fn grid_points(min_period_m: f64, spacing_m: f64) -> usize {
    let needed = (min_period_m / spacing_m).ceil().max(16.0);
    if needed.is_nan() || needed > MAX_POINTS as f64 {
        return usize::MAX;
    }
    let needed = needed as usize;
    let mut best = usize::MAX;
    let mut p5 = 1usize;
    while p5 < 2 * needed {
        let mut p35 = p5;
        while p35 < 2 * needed {
            let mut n = 2 * p35;
            while n < needed {
                n *= 2;
            }
            best = best.min(n);
            p35 *= 3;
        }
        p5 *= 5;
    }
    best
}

/// Node elevations (m) and slopes (m/m) of one period of the random-phase series on `n` points
/// (even) spaced `spacing_m`, for the one-sided PSD `psd` (m²/(rad/m) at Ω in rad/m) over the
/// band `[omega_lo, omega_hi]` (rad/m), by the band-limited, decimated inverse transform
/// ([`random_phase_nodes`]). Phases are drawn for every line k = 1 … N/2−1 in order, in band or
/// not, so a change of band keeps the phases of the lines it keeps.
pub fn random_phase_series(
    psd: impl Fn(f64) -> f64,
    band: (f64, f64),
    n: usize,
    spacing_m: f64,
    seed: u64,
    pool: &PagePool,
) -> (PageBuffer, PageBuffer) {
    debug_assert!(n >= 4 && n.is_multiple_of(2));
    // Zero pages (huge pages when large, from `pool` when it keeps some, see `memory`),
    // written once by the sub-transforms.
    let (mut z, mut slope) = (PageBuffer::zeroed(n, pool), PageBuffer::zeroed(n, pool));
    random_phase_nodes(
        psd,
        band,
        spacing_m,
        &mut phase_rng(seed),
        &mut z,
        &mut slope,
        pool,
    );
    (z, slope)
}

/// [`random_phase_series`] by one complex inverse FFT of all N points of the packed spectrum
/// ([`random_phase_spectrum`]): the method before the decimated transform, kept as its
/// reference (tests, benchmarks). The same series; the numbers differ in the last bits.
pub fn random_phase_series_full(
    psd: impl Fn(f64) -> f64,
    band: (f64, f64),
    n: usize,
    spacing_m: f64,
    seed: u64,
) -> (Vec<f64>, Vec<f64>) {
    debug_assert!(n >= 4 && n.is_multiple_of(2));
    let mut y = vec![Complex64::new(0.0, 0.0); n];
    random_phase_spectrum(psd, band, spacing_m, &mut phase_rng(seed), &mut y);
    let fft = crate::signal::plan::scalar_plan(n, rustfft::FftDirection::Inverse);
    fft.process(&mut y);
    y.into_iter().map(|c| (c.re, c.im)).unzip()
}

/// The packed spectrum `Y_k = X_k + i·D_k` of [`random_phase_series`] written into `y` (its
/// length is N, even): after an unnormalised inverse FFT, `Re y` holds the node elevations (m)
/// and `Im y` the node slopes (m/m). Phases are drawn from `rng`, one per line k = 1 … N/2−1 in
/// order. Every entry of `y` is overwritten, so a buffer can be reused from block to block.
pub fn random_phase_spectrum(
    psd: impl Fn(f64) -> f64,
    (omega_lo, omega_hi): (f64, f64),
    spacing_m: f64,
    rng: &mut ChaCha20Rng,
    y: &mut [Complex64],
) {
    let n = y.len();
    debug_assert!(n >= 4 && n.is_multiple_of(2));
    y.fill(Complex64::new(0.0, 0.0));
    let d_omega = 2.0 * PI / (n as f64 * spacing_m);
    for k in 1..n / 2 {
        if let Some([p, q]) = packed_line(&psd, (omega_lo, omega_hi), k, d_omega, rng) {
            y[k] = p;
            y[n - k] = q;
        }
    }
}

/// Line k's packed pair `[Y_k, Y_{−k}]` (`None` when it is zero: outside the band or where the
/// PSD is 0), its phase drawn from `rng` whatever it is: `Y_k = X_k·(1 − Ω_k)`,
/// `Y_{−k} = conj(X_k)·(1 + Ω_k)`, `X_k = (a_k/2)·e^{iφ_k}`, `a_k = sqrt(2·S(Ω_k)·w_k)`,
/// Ω_k = k·ΔΩ (`d_omega`), w_k the part of the line's cell inside `[omega_lo, omega_hi]`.
pub(super) fn packed_line(
    psd: &impl Fn(f64) -> f64,
    (omega_lo, omega_hi): (f64, f64),
    k: usize,
    d_omega: f64,
    rng: &mut ChaCha20Rng,
) -> Option<[Complex64; 2]> {
    let phi = 2.0 * PI * unit_uniform(rng);
    let omega = k as f64 * d_omega;
    let w =
        ((omega + 0.5 * d_omega).min(omega_hi) - (omega - 0.5 * d_omega).max(omega_lo)).max(0.0);
    let s = if w > 0.0 { psd(omega) } else { 0.0 };
    (s > 0.0).then(|| {
        let a = (2.0 * s * w).sqrt();
        // Unnormalised inverse: X_k = (a_k/2)·e^{iφ_k} gives z_n = Σ a_k cos(2πkn/N + φ_k).
        let x = Complex64::from_polar(0.5 * a, phi);
        [x * (1.0 - omega), x.conj() * (1.0 + omega)]
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Grid size: the smallest even 5-smooth integer ≥ the request (brute-force check).
    #[test]
    fn grid_points_is_smallest_even_5_smooth() {
        let smooth = |mut n: usize| {
            for p in [2, 3, 5] {
                while n.is_multiple_of(p) {
                    n /= p;
                }
            }
            n == 1
        };
        for needed in [16usize, 17, 1000, 15001, 99_999, 200_000, 262_145] {
            let n = grid_points(needed as f64, 1.0);
            assert!(
                n >= needed && n.is_multiple_of(2) && smooth(n),
                "{needed} → {n}"
            );
            assert!(
                (needed..n).all(|m| !(m.is_multiple_of(2) && smooth(m))),
                "{needed} → {n}"
            );
        }
        assert_eq!(grid_points(1.0, 1.0), 16);
        assert_eq!(grid_points(1e12, 1e-3), usize::MAX);
    }
}
