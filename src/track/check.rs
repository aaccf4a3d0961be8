//! `--check`: a synthesised profile against its target PSD (`reference/track.md` §5).
//!
//! Welch PSD of the profile (fs = 1/Δx samples per metre, periodic Hann, nperseg = 2¹⁴ or less
//! for short records, 50 % overlap) → one-sided P in m²/(cycle/m) → `S_Ω = P/2π`. Per
//! one-third-octave wavelength band (centres 10^(j/10) m), the sum of P/2π over the Welch bins in
//! the band against the sum of the target S(2πn) at the same bins. A band is *judged* when it
//! holds ≥ 10 Welch bins and lies inside [1.3·λ_min, λ_max/1.3] (window leakage at the edges).
//! Isolated defects are left out: the check is of the random part.

use std::f64::consts::PI;

use super::model::TrackModel;
use super::profile::Profile;
use crate::error::{Invalid, Result};

/// Segment length of the Welch estimate for long records, samples.
pub const NPERSEG: usize = 1 << 14;
/// Fewest Welch bins for a band to be judged.
pub const MIN_BINS: usize = 10;
/// Bands closer than this factor to the band edges are not judged.
pub const EDGE_FACTOR: f64 = 1.3;

/// One one-third-octave wavelength band.
#[derive(Debug, Clone, serde::Serialize)]
pub struct CheckBand {
    /// Nominal centre wavelength, m.
    pub lambda_centre_m: f64,
    /// Shortest wavelength of the band, m.
    pub lambda_lo_m: f64,
    /// Longest wavelength of the band, m.
    pub lambda_hi_m: f64,
    /// Welch bins in the band.
    pub bins: usize,
    /// Mean Welch PSD over the band's bins, m²/(rad/m).
    pub welch_m2_per_rad_per_m: f64,
    /// Mean target PSD over the same bins, m²/(rad/m).
    pub target_m2_per_rad_per_m: f64,
    /// Welch / target.
    pub ratio: f64,
    /// Whether the band counts (≥ [`MIN_BINS`] bins, away from the band edges).
    pub judged: bool,
}

/// The check of one profile.
#[derive(Debug, Clone, serde::Serialize)]
pub struct CheckReport {
    /// Samples checked (the requested length).
    pub samples: usize,
    /// Welch segment length, samples.
    pub nperseg: usize,
    /// Welch segments averaged.
    pub segments: usize,
    /// Variance of the checked samples (mean removed), m².
    pub variance_m2: f64,
    /// Target variance ∫_band S dΩ, m².
    pub target_variance_m2: f64,
    /// variance / target.
    pub variance_ratio: f64,
    /// The bands, short wavelengths first.
    pub bands: Vec<CheckBand>,
    /// Smallest ratio over the judged bands (NaN when none).
    pub ratio_min: f64,
    /// Largest ratio over the judged bands (NaN when none).
    pub ratio_max: f64,
}

/// Checks the first `length_m` of `profile` (its random part) against the track's target PSD.
pub fn check(track: &TrackModel, profile: &Profile, length_m: f64) -> Result<CheckReport> {
    let target_variance = track.band_variance_m2().ok_or_else(|| {
        Invalid::option(
            "check",
            track.name(),
            "needs a track given by a PSD (a measured profile has no target)",
        )
    })?;
    let dx = profile.spacing_m();
    let all = profile.irregularity_samples();
    let n = ((length_m / dx + 1e-9).floor() as usize + 1).min(all.len());
    let x = &all[..n];
    if n < 64 {
        return Err(Invalid::option(
            "length_m",
            length_m,
            format!("the check needs ≥ 64 samples (has {n})"),
        )
        .into());
    }
    let mean = x.iter().sum::<f64>() / n as f64;
    let variance = x.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / n as f64;

    // ≥ 4 segments for short records.
    let nperseg = NPERSEG.min(prev_power_of_two(n / 4).max(16));
    let fs = 1.0 / dx;
    let psd = crate::signal::welch(x, fs, nperseg, nperseg / 2)?;
    let (freqs, p) = (psd.frequency_hz, psd.density);
    let segments = (n - nperseg / 2) / (nperseg - nperseg / 2);

    let (lmin, lmax) = track.band_m();
    let mut bands = Vec::new();
    let j_lo = (10.0 * lmin.log10()).floor() as i32 - 1;
    let j_hi = (10.0 * lmax.log10()).ceil() as i32 + 1;
    for j in j_lo..=j_hi {
        let centre = 10f64.powf(j as f64 / 10.0);
        let (lo, hi) = (centre * 10f64.powf(-0.05), centre * 10f64.powf(0.05));
        if hi < lmin || lo > lmax {
            continue;
        }
        // Bins with wavelength in [lo, hi): n = 1/λ in (1/hi, 1/lo].
        let (mut sp, mut st, mut bins) = (0.0, 0.0, 0usize);
        for (f, pv) in freqs.iter().zip(&p) {
            if *f > 1.0 / hi && *f <= 1.0 / lo {
                sp += pv / (2.0 * PI);
                st += track.psd_spatial(2.0 * PI * f).unwrap_or(0.0);
                bins += 1;
            }
        }
        if bins == 0 {
            continue;
        }
        let judged = bins >= MIN_BINS && lo >= EDGE_FACTOR * lmin && hi <= lmax / EDGE_FACTOR;
        bands.push(CheckBand {
            lambda_centre_m: centre,
            lambda_lo_m: lo,
            lambda_hi_m: hi,
            bins,
            welch_m2_per_rad_per_m: sp / bins as f64,
            target_m2_per_rad_per_m: st / bins as f64,
            ratio: sp / st,
            judged,
        });
    }
    let judged = bands.iter().filter(|b| b.judged).map(|b| b.ratio);
    let ratio_min = judged.clone().fold(f64::NAN, f64::min);
    let ratio_max = judged.fold(f64::NAN, f64::max);
    Ok(CheckReport {
        samples: n,
        nperseg,
        segments,
        variance_m2: variance,
        target_variance_m2: target_variance,
        variance_ratio: variance / target_variance,
        bands,
        ratio_min,
        ratio_max,
    })
}

fn prev_power_of_two(n: usize) -> usize {
    if n == 0 {
        0
    } else {
        1 << (usize::BITS - 1 - n.leading_zeros())
    }
}
