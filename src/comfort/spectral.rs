//! The spectral method: comfort indices from a one-sided acceleration PSD.

use crate::comfort::stats::{sperling_wz_lines, sperling_wz_rms, weight_psd, weighted_mean_square};
use crate::comfort::{
    PositionComfort, SPECTRAL_BAND_HZ, en12299_scale, iso2631_scale, sperling_comfort_scale,
};
use crate::error::Invalid;
use crate::signal::{Psd, Weighting};

fn invalid(field: &str, value: impl std::fmt::Display, rule: impl Into<String>) -> crate::Error {
    crate::Error::from(Invalid::new("comfort (spectral)", field, value, rule))
}

/// Comfort indices from a one-sided acceleration PSD `psd_m2_s4_per_hz` ((m/s²)²/Hz) on the
/// grid `frequency_hz` (Hz, strictly increasing), integrated over [`SPECTRAL_BAND_HZ`].
///
/// `a_ZP95^Wb` is taken as the Wb-weighted rms (`p95_from_rms = true`): the 95th percentile of
/// 5-s blocks is not defined by a spectrum. Errors on mismatched lengths, fewer than two
/// points, a grid that is not finite, non-negative and strictly increasing, a negative or
/// non-finite density, or a grid that misses the band.
pub fn from_psd(frequency_hz: &[f64], psd_m2_s4_per_hz: &[f64]) -> crate::Result<PositionComfort> {
    let (lo, hi) = SPECTRAL_BAND_HZ;
    from_psd_in_band(frequency_hz, psd_m2_s4_per_hz, lo, hi)
}

/// [`from_psd`] with explicit integration limits `[lo_hz, hi_hz]` (Hz).
pub fn from_psd_in_band(
    frequency_hz: &[f64],
    psd_m2_s4_per_hz: &[f64],
    lo_hz: f64,
    hi_hz: f64,
) -> crate::Result<PositionComfort> {
    let f = frequency_hz;
    let g = psd_m2_s4_per_hz;
    if f.len() != g.len() {
        return Err(invalid(
            "psd_m2_s4_per_hz",
            format!("{} values", g.len()),
            format!("must have as many values as frequency_hz ({})", f.len()),
        ));
    }
    if f.len() < 2 {
        return Err(invalid(
            "frequency_hz",
            format!("{} values", f.len()),
            "needs at least 2 frequencies",
        ));
    }
    if !(lo_hz.is_finite() && hi_hz.is_finite() && 0.0 <= lo_hz && lo_hz < hi_hz) {
        return Err(invalid(
            "band",
            format!("[{lo_hz}, {hi_hz}] Hz"),
            "must satisfy 0 <= lo < hi, finite",
        ));
    }
    for (i, &fi) in f.iter().enumerate() {
        if !(fi.is_finite() && fi >= 0.0) {
            return Err(invalid(
                &format!("frequency_hz[{i}]"),
                fi,
                "must be finite and >= 0",
            ));
        }
        if i > 0 && fi <= f[i - 1] {
            return Err(invalid(
                &format!("frequency_hz[{i}]"),
                fi,
                "frequencies must be strictly increasing",
            ));
        }
    }
    for (i, &gi) in g.iter().enumerate() {
        if !(gi.is_finite() && gi >= 0.0) {
            return Err(invalid(
                &format!("psd_m2_s4_per_hz[{i}]"),
                gi,
                "must be finite and >= 0",
            ));
        }
    }
    if f[f.len() - 1] <= lo_hz || f[0] >= hi_hz {
        return Err(invalid(
            "frequency_hz",
            format!("[{}, {}] Hz", f[0], f[f.len() - 1]),
            format!("grid must overlap the integration band [{lo_hz}, {hi_hz}] Hz"),
        ));
    }
    let rms = weighted_mean_square(None, f, g, lo_hz, hi_hz).sqrt();
    let rms_wb = weighted_mean_square(Some(Weighting::EnWb), f, g, lo_hz, hi_hz).sqrt();
    let a_w = weighted_mean_square(Some(Weighting::IsoWk), f, g, lo_hz, hi_hz).sqrt();
    let rms_bs = weighted_mean_square(Some(Weighting::SperlingBs), f, g, lo_hz, hi_hz).sqrt();
    let n_mvz = 6.0 * rms_wb;
    let wz = sperling_wz_rms(rms_bs);
    let psd = Psd {
        frequency_hz: f.to_vec(),
        density: g.to_vec(),
    };
    let psd_wb = weight_psd(Weighting::EnWb, &psd);
    Ok(PositionComfort {
        method: "spectral",
        rms_m_s2: rms,
        rms_wb_m_s2: rms_wb,
        n_mvz,
        n_mvz_scale: en12299_scale(n_mvz),
        a_zp95_wb_m_s2: rms_wb,
        p95_from_rms: true,
        a_w_iso: a_w,
        a_w_iso_scale: iso2631_scale(a_w),
        wz,
        wz_scale: sperling_comfort_scale(wz),
        wz_lines: sperling_wz_lines(f, g, lo_hz, hi_hz),
        rms_bs_m_s2: rms_bs,
        duration_s: None,
        n_blocks: 0,
        cc_max_m_s2: None,
        block_rms_wb_m_s2: Vec::new(),
        psd: Some(psd),
        psd_wb: Some(psd_wb),
    })
}
