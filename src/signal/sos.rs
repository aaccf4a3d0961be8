//! Second-order sections: analog prototypes, their two discretisations ([`Discretisation`]:
//! matched, the default, and pre-warped bilinear), and the causal digital cascade that filters
//! time signals sample by sample.
//!
//! The matched method is described in `signal/matched.rs` (matched-z poles and zeros, the
//! zeros at infinity fitted to the analog magnitude at DC, fs/4 and fs/2).
//!
//! Pre-warped bilinear:
//! An analog section is `H(s) = (b0 + b1·s + b2·s²) / (a0 + a1·s + a2·s²)` with `s` in rad/s
//! (a first-order section has `b2 = a2 = 0`). It is discretised by the bilinear transform
//! `s = k·(1 − z⁻¹)/(1 + z⁻¹)` with `k = ω0 / tan(ω0 / (2·fs))`, which makes the digital response
//! exact at the section's own natural frequency `ω0` ("pre-warping"); `ω0 = 0` means plain
//! bilinear (`k = 2·fs`). A first-order section is mapped with `(1 + z⁻¹)`, not `(1 + z⁻¹)²`, so
//! that no pole–zero pair is placed on the unit circle at `z = −1`.

use rustfft::num_complex::Complex64;

use crate::error::Invalid;
use crate::signal::biquad::{AnalogSection, Biquad};
use crate::signal::matched::{group_delay_all_pass, matched_biquad};

/// How each analog section is turned into a digital biquad.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, serde::Serialize)]
pub enum Discretisation {
    /// Matched sections (the default): poles and finite zeros by the matched-z transform
    /// `z = e^{sT}`, the zeros at infinity as a minimum-phase numerator factor whose magnitude
    /// matches the analog `|H|` exactly at DC, fs/4 and fs/2 (after M. Vicanek, *Matched Second
    /// Order Digital Filters*, 2016), then a first-order all-pass restoring the analog group
    /// delay at DC. No frequency compression: within 0.25 % of `|W|` up to 80 Hz at
    /// fs = 1000 Hz for every comfort weighting; phase within 0.01° of the analog below 20 Hz.
    #[default]
    Matched,
    /// Bilinear transform per section, pre-warped at the section's natural frequency (the
    /// standards' textbook method). Compresses frequency: −1.4 % (four-block) to −2.1 %
    /// (Sperling B_S) at 80 Hz for fs = 1000 Hz.
    PrewarpedBilinear,
}

impl Discretisation {
    /// Both methods.
    pub const ALL: [Discretisation; 2] =
        [Discretisation::Matched, Discretisation::PrewarpedBilinear];

    /// Short name, e.g. `matched`.
    pub fn name(&self) -> &'static str {
        match self {
            Discretisation::Matched => "matched",
            Discretisation::PrewarpedBilinear => "pre-warped bilinear",
        }
    }
}

/// An analog weighting as a gain times a cascade of sections.
#[derive(Debug, Clone, PartialEq)]
pub struct AnalogSos {
    /// Overall gain (dimensionless).
    pub gain: f64,
    /// The sections, in cascade order.
    pub sections: Vec<AnalogSection>,
}

impl AnalogSos {
    /// Complex response at frequency `f_hz` (Hz), `s = j·2π·f`.
    pub fn response(&self, f_hz: f64) -> Complex64 {
        let s = Complex64::new(0.0, 2.0 * std::f64::consts::PI * f_hz);
        self.sections
            .iter()
            .fold(Complex64::new(self.gain, 0.0), |h, sec| h * sec.response(s))
    }

    /// Highest pre-warping frequency of the sections, Hz.
    pub fn max_prewarp_hz(&self) -> f64 {
        self.sections
            .iter()
            .map(|s| s.prewarp_rad_s / (2.0 * std::f64::consts::PI))
            .fold(0.0, f64::max)
    }

    /// Checks `fs_hz` for either discretisation: finite, positive, and above twice every
    /// section's natural frequency (a section at or above Nyquist cannot be pre-warped, and
    /// the weighting's band — e.g. the 100 Hz band limit — is not resolved by either method).
    fn check_rate(&self, fs_hz: f64, what: &str) -> Result<(), crate::Error> {
        if !(fs_hz.is_finite() && fs_hz > 0.0) {
            return Err(
                Invalid::new(what, "fs_hz", fs_hz, "sample rate must be finite and > 0").into(),
            );
        }
        let nyquist_rad_s = std::f64::consts::PI * fs_hz;
        for sec in &self.sections {
            let w0 = sec.prewarp_rad_s;
            if w0 >= nyquist_rad_s {
                return Err(Invalid::new(
                    what,
                    "fs_hz",
                    fs_hz,
                    format!(
                        "sample rate must exceed {:.6} Hz (twice the highest section frequency \
                         {:.6} Hz of this weighting)",
                        w0 / std::f64::consts::PI,
                        w0 / (2.0 * std::f64::consts::PI)
                    ),
                )
                .into());
            }
        }
        Ok(())
    }

    /// Pre-warped bilinear discretisation, section by section, at sample rate `fs_hz`.
    ///
    /// Errors when `fs_hz` is not finite and positive, or when a section's pre-warping frequency
    /// is at or above the Nyquist frequency (it cannot be pre-warped there, and the weighting's
    /// band is not resolved).
    pub fn bilinear(&self, fs_hz: f64, what: &str) -> Result<SosFilter, crate::Error> {
        self.check_rate(fs_hz, what)?;
        let biquads = self
            .sections
            .iter()
            .map(|sec| {
                let w0 = sec.prewarp_rad_s;
                let k = if w0 > 0.0 {
                    w0 / (w0 / (2.0 * fs_hz)).tan()
                } else {
                    2.0 * fs_hz
                };
                Biquad::bilinear(sec, k)
            })
            .collect();
        Ok(SosFilter::new(self.gain, biquads, fs_hz))
    }

    /// Matched discretisation, section by section, at sample rate `fs_hz` (see
    /// [`Discretisation::Matched`]): one biquad per analog section, followed by one
    /// first-order all-pass that restores the analog group delay at DC (omitted when the
    /// matched sections do not lead).
    ///
    /// Errors as [`bilinear`](Self::bilinear) for the sample rate (same minimum), and when a
    /// section has no real minimum-phase numerator meeting its magnitude targets (not the case
    /// for any comfort weighting above its minimum rate).
    pub fn matched(&self, fs_hz: f64, what: &str) -> Result<SosFilter, crate::Error> {
        self.check_rate(fs_hz, what)?;
        let mut biquads = Vec::with_capacity(self.sections.len() + 1);
        let mut deficit = 0.0;
        for (i, sec) in self.sections.iter().enumerate() {
            let (bq, lead) = matched_biquad(sec, fs_hz).ok_or_else(|| {
                Invalid::new(
                    what,
                    "fs_hz",
                    fs_hz,
                    format!(
                        "section {i} has no matched discretisation at this sample rate \
                         (magnitude targets not factorable); use the bilinear method"
                    ),
                )
            })?;
            biquads.push(bq);
            deficit += lead;
        }
        // Restore the analog group delay at DC (magnitude 1).
        biquads.extend(group_delay_all_pass(deficit));
        Ok(SosFilter::new(self.gain, biquads, fs_hz))
    }

    /// Discretisation by `method` at sample rate `fs_hz`.
    pub fn discretise(
        &self,
        fs_hz: f64,
        method: Discretisation,
        what: &str,
    ) -> Result<SosFilter, crate::Error> {
        match method {
            Discretisation::Matched => self.matched(fs_hz, what),
            Discretisation::PrewarpedBilinear => self.bilinear(fs_hz, what),
        }
    }
}

/// A causal digital filter: gain times a cascade of biquads, at a fixed sample rate.
///
/// `process` allocates nothing; `Clone` gives an independent filter with the same state.
#[derive(Debug, Clone, PartialEq)]
pub struct SosFilter {
    gain: f64,
    pub(crate) sections: Vec<Biquad>,
    fs_hz: f64,
}

impl SosFilter {
    /// A filter from its gain, biquads and sample rate (Hz).
    pub fn new(gain: f64, sections: Vec<Biquad>, fs_hz: f64) -> Self {
        SosFilter {
            gain,
            sections,
            fs_hz,
        }
    }

    /// Sample rate, Hz.
    pub fn fs_hz(&self) -> f64 {
        self.fs_hz
    }

    /// Overall gain.
    pub fn gain(&self) -> f64 {
        self.gain
    }

    /// The biquads, in cascade order.
    pub fn sections(&self) -> &[Biquad] {
        &self.sections
    }

    /// One sample through the cascade (same unit in and out, scaled by the weighting).
    #[inline]
    pub fn process(&mut self, x: f64) -> f64 {
        let mut y = self.gain * x;
        for s in &mut self.sections {
            y = s.process(y);
        }
        y
    }

    /// Filter a slice causally from the current state (like `scipy.signal.sosfilt`).
    pub fn process_slice(&mut self, x: &[f64]) -> Vec<f64> {
        x.iter().map(|&v| self.process(v)).collect()
    }

    /// Zero the state (filter at rest).
    pub fn reset(&mut self) {
        for s in &mut self.sections {
            s.s1 = 0.0;
            s.s2 = 0.0;
        }
    }

    /// Complex frequency response of the digital filter at `f_hz` (Hz).
    pub fn response(&self, f_hz: f64) -> Complex64 {
        let theta = 2.0 * std::f64::consts::PI * f_hz / self.fs_hz;
        let zinv = Complex64::new(theta.cos(), -theta.sin());
        self.sections
            .iter()
            .fold(Complex64::new(self.gain, 0.0), |h, s| h * s.response(zinv))
    }
}
