//! Block statistics, percentiles, spectral integrals and the Sperling index forms.

use crate::signal::{Psd, Weighting};

/// Consecutive, non-overlapping block rms of `x`, blocks of `n_block` samples; a trailing
/// partial block is dropped. Unit of `x`.
pub fn block_rms(x: &[f64], n_block: usize) -> Vec<f64> {
    if n_block == 0 {
        return Vec::new();
    }
    x.chunks_exact(n_block)
        .map(|c| (c.iter().map(|v| v * v).sum::<f64>() / n_block as f64).sqrt())
        .collect()
}

/// The `q`-th quantile (`0 ≤ q ≤ 1`) of `values` with linear interpolation between order
/// statistics — numpy's default (`method='linear'`): sorted `v`, `h = (n − 1)·q`,
/// `v[⌊h⌋] + (h − ⌊h⌋)·(v[⌊h⌋+1] − v[⌊h⌋])`. `None` for an empty slice.
pub fn quantile_linear(values: &[f64], q: f64) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let h = (v.len() - 1) as f64 * q.clamp(0.0, 1.0);
    let lo = h.floor() as usize;
    let t = h - lo as f64;
    if lo + 1 >= v.len() {
        return Some(v[v.len() - 1]);
    }
    Some(v[lo] + t * (v[lo + 1] - v[lo]))
}

/// `∫ y(f) df` over `[lo_hz, hi_hz]` ∩ the grid, with `y` linear between grid points
/// (trapezoid rule; the band edges are interpolated). Grid strictly increasing.
pub fn integrate_band(f: &[f64], y: &[f64], lo_hz: f64, hi_hz: f64) -> f64 {
    let mut total = 0.0;
    for i in 0..f.len().saturating_sub(1) {
        let (fa, fb) = (f[i], f[i + 1]);
        let a = fa.max(lo_hz);
        let b = fb.min(hi_hz);
        if b <= a {
            continue;
        }
        let at = |x: f64| y[i] + (y[i + 1] - y[i]) * (x - fa) / (fb - fa);
        total += 0.5 * (at(a) + at(b)) * (b - a);
    }
    total
}

/// `∫ |W(f)|² G(f) df` over `[lo_hz, hi_hz]` (trapezoid on the grid of `G`).
pub fn weighted_mean_square(
    w: Option<Weighting>,
    f: &[f64],
    g: &[f64],
    lo_hz: f64,
    hi_hz: f64,
) -> f64 {
    match w {
        None => integrate_band(f, g, lo_hz, hi_hz),
        Some(w) => {
            let y: Vec<f64> = f
                .iter()
                .zip(g)
                .map(|(&fi, &gi)| w.magnitude(fi).powi(2) * gi)
                .collect();
            integrate_band(f, &y, lo_hz, hi_hz)
        }
    }
}

/// `|W(f)|²·G(f)` on the grid of `psd`.
pub fn weight_psd(w: Weighting, psd: &Psd) -> Psd {
    Psd {
        frequency_hz: psd.frequency_hz.clone(),
        density: psd
            .frequency_hz
            .iter()
            .zip(&psd.density)
            .map(|(&f, &g)| w.magnitude(f).powi(2) * g)
            .collect(),
    }
}

/// Sperling's vertical frequency correction `F(f)`: `0.325 f²` (0.5–5.9 Hz), `400/f²`
/// (5.9–20 Hz), 1 (above 20 Hz).
pub fn sperling_f_vertical(f_hz: f64) -> f64 {
    if f_hz < 5.9 {
        0.325 * f_hz * f_hz
    } else if f_hz < 20.0 {
        400.0 / (f_hz * f_hz)
    } else {
        1.0
    }
}

/// Sperling `Wz` in its rms form from the rms of the B_S-weighted acceleration (m/s²):
/// `Wz = (√2·100·a)^0.3` (peak = √2·rms, cm/s²).
pub fn sperling_wz_rms(a_bs_rms_m_s2: f64) -> f64 {
    (std::f64::consts::SQRT_2 * 100.0 * a_bs_rms_m_s2).powf(0.3)
}

/// Sperling `Wz` in its spectral-line form from a one-sided acceleration PSD
/// ((m/s²)²/Hz): each grid point `i` in `[max(0.5, lo), hi]` is a line of power `G_i·Δf_i`
/// (`Δf_i` its trapezoid weight), peak amplitude `a_i = 100·√(2 G_i Δf_i)` cm/s²,
/// `Wz_i = 0.896·(a_i³ F(f_i)/f_i)^0.1`, and `Wz = (Σ Wz_i^10)^0.1`. Depends on the resolution
/// (a line spread over several bins counts less): for comparison only. `None` without lines.
pub fn sperling_wz_lines(f: &[f64], g: &[f64], lo_hz: f64, hi_hz: f64) -> Option<f64> {
    let lo = lo_hz.max(0.5);
    let n = f.len();
    let mut sum = 0.0;
    let mut any = false;
    for i in 0..n {
        let fi = f[i];
        if fi < lo || fi > hi_hz {
            continue;
        }
        let left = if i > 0 { f[i - 1].max(lo) } else { fi };
        let right = if i + 1 < n { f[i + 1].min(hi_hz) } else { fi };
        let df = 0.5 * (right - left);
        if df <= 0.0 {
            continue;
        }
        let a_cm = 100.0 * (2.0 * g[i] * df).sqrt();
        sum += a_cm.powi(3) * sperling_f_vertical(fi) / fi;
        any = true;
    }
    any.then(|| 0.896 * sum.powf(0.1))
}
