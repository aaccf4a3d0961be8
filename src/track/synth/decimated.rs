//! The band-limited, decimated inverse transform of the [parent module's docs](super): the
//! compact lines, the choice of D, the folded sub-spectra with their twiddles, and the
//! sub-transforms running as rayon tasks that write the nodes directly.

use std::f64::consts::PI;

use rand_chacha::ChaCha20Rng;
use rustfft::num_complex::Complex64;

use crate::numeric::memory::{PageBuffer, PagePool};

/// Largest decimation D considered: D sub-transforms of N/D points.
pub const MAX_DECIMATION: usize = 8;

/// The decimation D for a grid of `n` points whose spectrum is non-zero only at wrapped indices
/// |k| ≤ `k_hi`: the largest divisor D of `n` in 2 ..= [`MAX_DECIMATION`] with
/// 2·k_hi + 1 ≤ n/D (the 2·k_hi + 1 lines then fall in distinct bins of an n/D-point
/// transform), 1 (the full transform) when none has.
pub fn decimation(n: usize, k_hi: usize) -> usize {
    (2..=MAX_DECIMATION)
        .rev()
        .find(|&d| n.is_multiple_of(d) && 2 * k_hi < n / d)
        .unwrap_or(1)
}

/// Node elevations (m) into `z` and node slopes (m/m) into `slope` (same length N, even) of
/// one period of the random-phase series (phases from `rng`, one per line k = 1 … N/2−1 in
/// order; `psd`, `band` and `spacing_m` as in [`random_phase_series`](super::random_phase_series)),
/// by the band-limited, decimated inverse transform of the [module docs](super). Every node is
/// overwritten, so buffers can be reused from block to block; the D sub-transforms run as rayon
/// tasks (on the caller's pool) and the result is the same, bit for bit, for any number of
/// threads. The tasks' sub-transform buffers come from `pool`.
pub fn random_phase_nodes(
    psd: impl Fn(f64) -> f64,
    band: (f64, f64),
    spacing_m: f64,
    rng: &mut ChaCha20Rng,
    z: &mut [f64],
    slope: &mut [f64],
    pool: &PagePool,
) {
    let n = z.len();
    assert_eq!(slope.len(), n, "elevation and slope buffers of one length");
    debug_assert!(n >= 4 && n.is_multiple_of(2));
    let d_omega = 2.0 * PI / (n as f64 * spacing_m);
    let k_end = lines_end(n, d_omega, band.1);
    // D from the band: lines k < k_end may be non-zero.
    let d = decimation(n, k_end - 1);
    let m = n / d;
    // Tasks, each with its own buffers for the residues r ≡ task (mod tasks): as many as the
    // pool can run at once, at most D. Which task runs a residue, and in which buffers, changes
    // no bit: each residue's arithmetic depends on (N, D, r) alone.
    let tasks = d.min(rayon::current_num_threads()).max(1);
    // One plan for all sub-transforms, from a thread's plan cache (see `signal::plan`), shared
    // by the tasks; with several threads it is fetched (made, in a fresh process) while this
    // thread draws the lines.
    let setup = || {
        let plan = crate::signal::plan::scalar_plan(m, rustfft::FftDirection::Inverse);
        (plan, (d > 1).then(|| Roots::new(n)))
    };
    let (lines, (plan, roots)) = if tasks == 1 {
        (band_lines(psd, band, n, d_omega, k_end, rng), setup())
    } else {
        let mut made = None;
        let lines = rayon::in_place_scope(|scope| {
            scope.spawn(|_| made = Some(setup()));
            band_lines(psd, band, n, d_omega, k_end, rng)
        });
        (lines, made.expect("the scope ran its task"))
    };
    debug_assert!(lines.len() <= k_end);
    let nodes = Nodes::new(z, slope);
    let task = |t: usize| {
        let zero = Complex64::new(0.0, 0.0);
        // The sub-spectrum (overwritten by the transform) and the sub-transform: out of place,
        // so the result is not copied back into the input (rustfft's in-place transform is
        // this one plus that copy); the scratch is empty for the 5-smooth and power-of-two
        // sizes (mixed-radix and radix-4 plans).
        // One buffer for both, of zero pages from `pool` (2 MB at 300 km/h: a huge page, see
        // `memory`) written first by the fold and the transform.
        let mut buffers = PageBuffer::zeroed(4 * m, pool);
        let (spectrum, out) = buffers.split_at_mut(2 * m);
        let (spectrum, out) = (as_complex(spectrum), as_complex(out));
        let mut scratch = vec![zero; plan.get_outofplace_scratch_len()];
        for r in (t..d).step_by(tasks) {
            fold(&lines, n, r, roots.as_ref(), spectrum);
            plan.process_outofplace_with_scratch(spectrum, out, &mut scratch);
            // SAFETY: residue r is handled by this task alone (r ≡ t mod tasks, each r once),
            // so no other task writes nodes D·j + r.
            unsafe { nodes.write_residue(r, d, out) };
        }
    };
    if tasks == 1 {
        task(0);
    } else {
        use rayon::prelude::*;
        (0..tasks).into_par_iter().for_each(task);
    }
}

/// The end of the band's lines on a grid of `n` points, ΔΩ = `d_omega` apart: the first line
/// k ≥ 1 whose cell [Ω_k − ΔΩ/2, Ω_k + ΔΩ/2] lies wholly above `omega_hi` (its weight, and
/// every later line's, is 0), N/2 when none does: the first k with `Ω_k − ΔΩ/2 ≥ omega_hi`,
/// evaluated as the weight in [`band_lines`] evaluates `Ω_k − ΔΩ/2` (so that weight is exactly
/// 0 from there on), searched from an estimate.
fn lines_end(n: usize, d_omega: f64, omega_hi: f64) -> usize {
    let half = n / 2;
    let above = |k: usize| k as f64 * d_omega - 0.5 * d_omega >= omega_hi;
    // Saturating conversion: a NaN estimate gives 0, an infinite one N/2.
    let mut k = ((omega_hi / d_omega + 0.5) as usize).clamp(1, half);
    while k > 1 && above(k - 1) {
        k -= 1;
    }
    while k < half && !above(k) {
        k += 1;
    }
    k
}

/// The packed lines `[Y_k, Y_{−k}]` for k = 0 … k_hi (entry k; entry 0 and lines outside the
/// band are zero), k_hi < `k_end` ([`lines_end`]) the highest non-zero line:
/// `Y_k = X_k·(1 − Ω_k)`, `Y_{−k} = conj(X_k)·(1 + Ω_k)` with `X_k = (a_k/2)·e^{iφ_k}` (so
/// that `Re y = z` and `Im y = dz/dx`). One phase per line k = 1 … N/2−1 is taken from `rng`
/// in order; the lines from `k_end` on (above the band, where every weight is 0) are skipped
/// by moving the generator past their phases, which leaves it where drawing them would.
fn band_lines(
    psd: impl Fn(f64) -> f64,
    band: (f64, f64),
    n: usize,
    d_omega: f64,
    k_end: usize,
    rng: &mut ChaCha20Rng,
) -> Vec<[Complex64; 2]> {
    let zero = Complex64::new(0.0, 0.0);
    let mut lines = Vec::with_capacity(k_end);
    for k in 1..k_end {
        if let Some(line) = super::packed_line(&psd, band, k, d_omega, rng) {
            lines.resize(k, [zero; 2]);
            lines.push(line);
        }
    }
    // Each phase is one `u64`, two 32-bit words of the ChaCha stream.
    rng.set_word_pos(rng.get_word_pos() + 2 * (n / 2 - k_end) as u128);
    lines
}

/// The complex numbers `x[2i] + i·x[2i+1]` of `x` (even length), in place.
fn as_complex(x: &mut [f64]) -> &mut [Complex64] {
    assert!(x.len().is_multiple_of(2));
    // SAFETY: `Complex<f64>` is `#[repr(C)]` with fields `re`, `im`: two `f64`s, aligned as
    // `f64`, every bit pattern valid; the slice covers exactly `x`, borrowed mutably for the
    // result's lifetime.
    unsafe { std::slice::from_raw_parts_mut(x.as_mut_ptr().cast::<Complex64>(), x.len() / 2) }
}

/// Sub-spectrum r of the decimated transform into `buf` (N/D points): line k at bin k and
/// line −k at bin N/D − k, times the twiddle e^{±2πi·k·r/N} (none for r = 0), every other bin
/// zero.
fn fold(
    lines: &[[Complex64; 2]],
    n: usize,
    r: usize,
    roots: Option<&Roots>,
    buf: &mut [Complex64],
) {
    let m = buf.len();
    let zero = Complex64::new(0.0, 0.0);
    let k_hi = lines.len().saturating_sub(1);
    debug_assert!(2 * k_hi < m);
    buf[0] = zero;
    buf[k_hi + 1..m - k_hi].fill(zero);
    match roots {
        Some(roots) if r > 0 => {
            // j = k·r mod N, exactly, in integers.
            let mut j = 0;
            for (k, [p, q]) in lines.iter().enumerate().skip(1) {
                j += r;
                if j >= n {
                    j -= n;
                }
                let t = roots.get(j);
                buf[k] = p * t;
                buf[m - k] = q * t.conj();
            }
        }
        _ => {
            for (k, [p, q]) in lines.iter().enumerate().skip(1) {
                buf[k] = *p;
                buf[m - k] = *q;
            }
        }
    }
}

/// The N-th roots of unity e^{2πi·j/N}, j ∈ [0, N), as the product of two entries of short
/// tables (j = q·B + s, B = 2^⌈log₂N/2⌉ ≈ √N): each entry is `sin_cos` of its exact angle
/// 2π·j/N (reduced to (−π, π]), so every root carries the error of one complex product of two
/// correctly computed values (a few units in the last place), whatever j — no error builds up
/// as it would by repeated multiplication.
struct Roots {
    shift: u32,
    coarse: Vec<Complex64>,
    fine: Vec<Complex64>,
}

impl Roots {
    fn new(n: usize) -> Roots {
        let shift = (usize::BITS - n.leading_zeros()).div_ceil(2);
        let b = 1usize << shift;
        Roots {
            shift,
            coarse: (0..n.div_ceil(b)).map(|q| root(n, q * b)).collect(),
            fine: (0..b).map(|s| root(n, s)).collect(),
        }
    }

    /// e^{2πi·j/N}, j < N.
    #[inline]
    fn get(&self, j: usize) -> Complex64 {
        self.coarse[j >> self.shift] * self.fine[j & ((1 << self.shift) - 1)]
    }
}

/// e^{2πi·j/N} from its angle, reduced to (−π, π].
fn root(n: usize, j: usize) -> Complex64 {
    let j = j % n;
    let signed = if 2 * j > n {
        j as f64 - n as f64
    } else {
        j as f64
    };
    let (sin, cos) = (2.0 * PI * signed / n as f64).sin_cos();
    Complex64::new(cos, sin)
}

/// The node outputs of [`random_phase_nodes`], shared by its tasks: sub-transform r writes
/// only the nodes D·j + r, so tasks handling different residues never touch one element.
struct Nodes<'a> {
    z: *mut f64,
    slope: *mut f64,
    n: usize,
    _borrow: std::marker::PhantomData<&'a mut [f64]>,
}

// SAFETY: `Nodes` is two pointers into slices borrowed mutably for its lifetime; it is written
// only through `write_residue`, whose callers write disjoint sets of nodes.
unsafe impl Send for Nodes<'_> {}
unsafe impl Sync for Nodes<'_> {}

impl<'a> Nodes<'a> {
    fn new(z: &'a mut [f64], slope: &'a mut [f64]) -> Nodes<'a> {
        assert_eq!(z.len(), slope.len());
        Nodes {
            z: z.as_mut_ptr(),
            slope: slope.as_mut_ptr(),
            n: z.len(),
            _borrow: std::marker::PhantomData,
        }
    }

    /// Writes `Re y[j]` to elevation node D·j + r and `Im y[j]` to slope node D·j + r, for
    /// D = `d`, j < N/D.
    ///
    /// # Safety
    /// No other call with the same residue `r` may run at the same time.
    unsafe fn write_residue(&self, r: usize, d: usize, y: &[Complex64]) {
        assert!(
            r < d && d * y.len() == self.n,
            "residue {r} of {d}, {} values",
            y.len()
        );
        for (j, c) in y.iter().enumerate() {
            let i = d * j + r;
            // SAFETY: i < d·(N/D) = N (asserted above): inside both slices; residue r's nodes
            // are written by this call alone (the caller's contract).
            unsafe {
                *self.z.add(i) = c.re;
                *self.slope.add(i) = c.im;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The end of the band's lines is the first line whose cell lies above the band (brute
    /// force over every line, the loop's own comparison), at and around band edges on and
    /// between lines, for an infinite and a NaN edge too.
    #[test]
    fn lines_end_is_first_line_above_the_band() {
        for n in [16usize, 1000, 15_000, 1 << 15] {
            let d_omega = 2.0 * PI / (n as f64 * 0.1);
            let brute = |hi: f64| {
                (1..n / 2)
                    .find(|&k| k as f64 * d_omega - 0.5 * d_omega >= hi)
                    .unwrap_or(n / 2)
            };
            for x in [0.0, 0.2, 0.5, 0.51, 1.0, 7.5, 10.0, 99.5, 1e3, 1e9] {
                for hi in [
                    x * d_omega,
                    (x * d_omega).next_up(),
                    (x * d_omega).next_down(),
                ] {
                    assert_eq!(lines_end(n, d_omega, hi), brute(hi), "n {n}, hi {hi}");
                }
            }
            assert_eq!(lines_end(n, d_omega, f64::INFINITY), n / 2);
            assert_eq!(lines_end(n, d_omega, f64::NAN), n / 2);
        }
    }

    /// Every root e^{2πi·j/N} from the two tables is within 4 units in the last place of one
    /// `sin_cos` of its exact angle 2π·j/N, reduced to (−π, π] (unreduced, the angle's own
    /// rounding, up to 2π·ε, would take most of that margin).
    #[test]
    fn roots_are_accurate_everywhere() {
        for n in [16usize, 3750, 259_200, 1 << 18] {
            let roots = Roots::new(n);
            let step = (n / 5000).max(1);
            for j in (0..n).step_by(step).chain([n - 1]) {
                let e = (roots.get(j) - root(n, j)).norm();
                assert!(e < 4.0 * f64::EPSILON, "n {n}, j {j}: {e}");
            }
        }
    }
}
