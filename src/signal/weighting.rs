//! Frequency weightings for vibration comfort, as analog second-order sections.
//!
//! EN 12299, ISO 2631-1 and ISO 2631-4 (ISO 8041) weightings use the four-block form
//! `W(s) = K·H_h·H_l·H_t·H_s` (`s = j2πf`):
//!
//! - band-limiting high-pass `H_h = s²/(s² + ω1 s/Q1 + ω1²)`, `Q1 = 1/√2`;
//! - band-limiting low-pass `H_l = ω2²/(s² + ω2 s/Q2 + ω2²)`, `Q2 = 1/√2`;
//! - acceleration–velocity transition `H_t = (1 + s/ω3)/(1 + s/(Q4 ω4) + s²/ω4²)`;
//! - upward step `H_s = c·(1 + s/(Q5 ω5) + s²/ω5²)/(1 + s/(Q6 ω6) + s²/ω6²)`, with `c = 1` in
//!   EN 12299:2009 (its Wb then has `K = 0.4`) and `c = (f5/f6)²` in ISO 2631 / ISO 8041 (Wb
//!   `K = 1.024`, Wk `K = 1`).
//!
//! Parameters (Hz): EN 12299:2009 Wb `f1 0.4, f2 100, f3 = f4 = 16, Q4 0.63, f5 2.5, Q5 0.8,
//! f6 4, Q6 0.8, K 0.4`; Wc as Wd but `f3 = f4 = 8`; Wd `f3 = f4 = 2, Q4 0.63`, no step (EN 12299
//! and ISO 2631-1 agree on Wc and Wd). ISO 2631-1:1997 Wk `f3 = f4 = 12.5, Q4 0.63, f5 2.37,
//! Q5 0.91, f6 3.35, Q6 0.91`. ISO 2631-4:2001 / ISO 8041 Wb `f3 = f4 = 16, Q4 0.55, f5 2.5,
//! Q5 0.9, f6 4, Q6 0.95, K 1.024`.
//!
//! Sperling (in `p = s/2π`, i.e. `p = j f`):
//! - ride comfort, vertical, `B_S(p) = 0.588·(√1.911·p + 0.25 p²)/(1 + 1.563 p + 0.277 p² +
//!   0.0368 p³)`, so that `|B_S| = 0.588·sqrt((1.911 f² + (0.25 f²)²)/((1 − 0.277 f²)² +
//!   (1.563 f − 0.0368 f³)²))` exactly (minimum-phase numerator);
//! - ride quality, vertical, `B_W(p) = 1.14·(1 + 0.645 p + 0.056 p²)/(1 + 1.547 p + 0.252 p² +
//!   0.00444 p³)` (low confidence: one public implementation adds a further factor).
//!
//! Each weighting is a cascade of sections. Digital filters: [`Discretisation::Matched`]
//! (default) or [`Discretisation::PrewarpedBilinear`] (each section pre-warped at its own
//! natural frequency: `ω1`, `ω2`, `ω4`, `√(ω5 ω6)`; for Sperling the natural frequency of each
//! pole pair or real pole).

use rustfft::num_complex::Complex64;
use std::f64::consts::PI;

use crate::signal::biquad::AnalogSection;
use crate::signal::sos::{AnalogSos, Discretisation, SosFilter};

/// A frequency weighting.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
pub enum Weighting {
    /// EN 12299:2009 Wb, vertical (z) on the floor or seat.
    EnWb,
    /// EN 12299:2009 Wd, horizontal (x, y) (= ISO 2631-1 Wd).
    EnWd,
    /// EN 12299:2009 Wc, longitudinal at the backrest (= ISO 2631-1 Wc).
    EnWc,
    /// ISO 2631-1:1997 Wk, vertical on the seat.
    IsoWk,
    /// ISO 2631-4:2001 / ISO 8041 Wb, vertical in rail vehicles.
    IsoWb,
    /// Sperling ride-comfort weighting B_S, vertical (no band limiting).
    SperlingBs,
    /// Sperling ride-quality weighting B_W, vertical (no band limiting; low confidence).
    SperlingBw,
}

/// Normalisation of the upward step.
#[derive(Debug, Clone, Copy, PartialEq)]
enum StepNorm {
    /// `H_s(0) = 1` (EN 12299, BS 6841).
    Dc1,
    /// `H_s(∞) = 1`: `c = (f5/f6)²` (ISO 2631, ISO 8041).
    Hf1,
}

/// Four-block parameters, frequencies in Hz.
#[derive(Debug, Clone, Copy)]
struct FourBlock {
    f1: f64,
    f2: f64,
    f3: f64,
    f4: f64,
    q4: f64,
    /// `(f5, Q5, f6, Q6, normalisation)`.
    step: Option<(f64, f64, f64, f64, StepNorm)>,
    k: f64,
}

const Q_BAND: f64 = std::f64::consts::FRAC_1_SQRT_2;

impl FourBlock {
    fn sos(&self) -> AnalogSos {
        let w = |f: f64| 2.0 * PI * f;
        let (w1, w2, w3, w4) = (w(self.f1), w(self.f2), w(self.f3), w(self.f4));
        let mut sections = vec![
            AnalogSection {
                b: [0.0, 0.0, 1.0],
                a: [w1 * w1, w1 / Q_BAND, 1.0],
                prewarp_rad_s: w1,
            },
            AnalogSection {
                b: [w2 * w2, 0.0, 0.0],
                a: [w2 * w2, w2 / Q_BAND, 1.0],
                prewarp_rad_s: w2,
            },
            AnalogSection {
                b: [1.0, 1.0 / w3, 0.0],
                a: [1.0, 1.0 / (self.q4 * w4), 1.0 / (w4 * w4)],
                prewarp_rad_s: w4,
            },
        ];
        let mut gain = self.k;
        if let Some((f5, q5, f6, q6, norm)) = self.step {
            let (w5, w6) = (w(f5), w(f6));
            sections.push(AnalogSection {
                b: [1.0, 1.0 / (q5 * w5), 1.0 / (w5 * w5)],
                a: [1.0, 1.0 / (q6 * w6), 1.0 / (w6 * w6)],
                prewarp_rad_s: (w5 * w6).sqrt(),
            });
            if norm == StepNorm::Hf1 {
                gain *= (f5 / f6) * (f5 / f6);
            }
        }
        AnalogSos { gain, sections }
    }
}

/// Roots of the real cubic `c0 + c1 s + c2 s² + c3 s³` whose coefficients are all positive
/// (so every real root is negative): one real root found by bisection and polished by Newton,
/// the other two from the deflated quadratic `s² + β s + γ`. Returns `(r, β, γ)`.
fn cubic_real_root_and_quadratic(c: [f64; 4]) -> (f64, f64, f64) {
    let p = |s: f64| c[0] + s * (c[1] + s * (c[2] + s * c[3]));
    let dp = |s: f64| c[1] + s * (2.0 * c[2] + s * 3.0 * c[3]);
    // Cauchy bound on root magnitude.
    let bound = 1.0
        + (c[0] / c[3])
            .abs()
            .max((c[1] / c[3]).abs())
            .max((c[2] / c[3]).abs());
    let (mut lo, mut hi) = (-bound, 0.0); // p(lo) < 0 < p(0) = c0
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if p(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let mut r = 0.5 * (lo + hi);
    for _ in 0..3 {
        let d = dp(r);
        if d != 0.0 {
            r -= p(r) / d;
        }
    }
    // Deflate: c3 s³ + c2 s² + c1 s + c0 = c3 (s − r)(s² + β s + γ).
    let beta = c[2] / c[3] + r;
    let gamma = -c[0] / (c[3] * r);
    (r, beta, gamma)
}

/// Sperling B_S as sections: `s/(s − r) · (n1 + n2 s)/(s² + β s + γ) · 0.588/d3`.
fn sperling_bs_sos() -> AnalogSos {
    let tp = 2.0 * PI;
    let d = [1.0, 1.563 / tp, 0.277 / (tp * tp), 0.0368 / (tp * tp * tp)];
    let (r, beta, gamma) = cubic_real_root_and_quadratic(d);
    let n1 = 1.911_f64.sqrt() / tp;
    let n2 = 0.25 / (tp * tp);
    AnalogSos {
        gain: 0.588 / d[3],
        sections: vec![
            AnalogSection {
                b: [0.0, 1.0, 0.0],
                a: [-r, 1.0, 0.0],
                prewarp_rad_s: -r,
            },
            AnalogSection {
                b: [n1, n2, 0.0],
                a: [gamma, beta, 1.0],
                prewarp_rad_s: gamma.sqrt(),
            },
        ],
    }
}

/// Sperling B_W as sections: the numerator over the two lowest poles, then the highest pole.
fn sperling_bw_sos() -> AnalogSos {
    let tp = 2.0 * PI;
    let d = [1.0, 1.547 / tp, 0.252 / (tp * tp), 0.00444 / (tp * tp * tp)];
    let (r, beta, gamma) = cubic_real_root_and_quadratic(d);
    let disc = beta * beta - 4.0 * gamma;
    // All three poles are real here; order them by magnitude.
    let sq = disc.max(0.0).sqrt();
    let mut roots = [r, 0.5 * (-beta - sq), 0.5 * (-beta + sq)];
    roots.sort_by(|a, b| b.partial_cmp(a).expect("finite roots")); // −4.6, −38.7, −313
    let (r1, r2, r3) = (roots[0], roots[1], roots[2]);
    let num = [1.0, 0.645 / tp, 0.056 / (tp * tp)];
    AnalogSos {
        gain: 1.14,
        sections: vec![
            AnalogSection {
                b: num,
                a: [1.0, -(1.0 / r1 + 1.0 / r2), 1.0 / (r1 * r2)],
                prewarp_rad_s: (r1 * r2).sqrt(),
            },
            AnalogSection {
                b: [1.0, 0.0, 0.0],
                a: [1.0, -1.0 / r3, 0.0],
                prewarp_rad_s: -r3,
            },
        ],
    }
}

impl Weighting {
    /// Every weighting.
    pub const ALL: [Weighting; 7] = [
        Weighting::EnWb,
        Weighting::EnWd,
        Weighting::EnWc,
        Weighting::IsoWk,
        Weighting::IsoWb,
        Weighting::SperlingBs,
        Weighting::SperlingBw,
    ];

    /// Name with its standard, e.g. `EN 12299 Wb`.
    pub fn name(&self) -> &'static str {
        match self {
            Weighting::EnWb => "EN 12299 Wb",
            Weighting::EnWd => "EN 12299 Wd",
            Weighting::EnWc => "EN 12299 Wc",
            Weighting::IsoWk => "ISO 2631-1 Wk",
            Weighting::IsoWb => "ISO 2631-4 Wb",
            Weighting::SperlingBs => "Sperling B_S",
            Weighting::SperlingBw => "Sperling B_W",
        }
    }

    fn four_block(&self) -> Option<FourBlock> {
        let band = |f3: f64, q4: f64, step, k| FourBlock {
            f1: 0.4,
            f2: 100.0,
            f3,
            f4: f3,
            q4,
            step,
            k,
        };
        match self {
            Weighting::EnWb => Some(band(
                16.0,
                0.63,
                Some((2.5, 0.8, 4.0, 0.8, StepNorm::Dc1)),
                0.4,
            )),
            Weighting::EnWd => Some(band(2.0, 0.63, None, 1.0)),
            Weighting::EnWc => Some(band(8.0, 0.63, None, 1.0)),
            Weighting::IsoWk => Some(band(
                12.5,
                0.63,
                Some((2.37, 0.91, 3.35, 0.91, StepNorm::Hf1)),
                1.0,
            )),
            Weighting::IsoWb => Some(band(
                16.0,
                0.55,
                Some((2.5, 0.9, 4.0, 0.95, StepNorm::Hf1)),
                1.024,
            )),
            Weighting::SperlingBs | Weighting::SperlingBw => None,
        }
    }

    /// The analog weighting as a gain and a cascade of sections (`s` in rad/s).
    pub fn sections(&self) -> AnalogSos {
        match self {
            Weighting::SperlingBs => sperling_bs_sos(),
            Weighting::SperlingBw => sperling_bw_sos(),
            w => w.four_block().expect("four-block weighting").sos(),
        }
    }

    /// Complex analog response at `f_hz` (Hz).
    pub fn response(&self, f_hz: f64) -> Complex64 {
        self.sections().response(f_hz)
    }

    /// Exact analog magnitude `|W(j2πf)|` at `f_hz` (Hz), dimensionless.
    ///
    /// Four-block weightings: the product of the blocks; Sperling: the published closed form.
    pub fn magnitude(&self, f_hz: f64) -> f64 {
        let f = f_hz;
        let f2 = f * f;
        match self {
            Weighting::SperlingBs => {
                let num = 1.911 * f2 + (0.25 * f2).powi(2);
                let den = (1.0 - 0.277 * f2).powi(2) + (1.563 * f - 0.0368 * f2 * f).powi(2);
                0.588 * (num / den).sqrt()
            }
            Weighting::SperlingBw => {
                let num = (1.0 - 0.056 * f2).powi(2) + (0.645 * f).powi(2);
                let den = (1.0 - 0.252 * f2).powi(2) + (1.547 * f - 0.00444 * f2 * f).powi(2);
                1.14 * (num / den).sqrt()
            }
            _ => self.response(f).norm(),
        }
    }

    /// Lowest sample rate (exclusive) at which [`digital`](Self::digital) works (either
    /// discretisation), Hz: twice the highest section frequency — 200 Hz for the EN/ISO
    /// weightings (their 100 Hz band limit must lie below Nyquist to be resolved).
    pub fn min_sample_rate_hz(&self) -> f64 {
        2.0 * self.sections().max_prewarp_hz()
    }

    /// The causal digital filter at `fs_hz` (Hz) by the default discretisation,
    /// [`Discretisation::Matched`].
    ///
    /// Errors when `fs_hz` is not above [`min_sample_rate_hz`](Self::min_sample_rate_hz).
    pub fn digital(&self, fs_hz: f64) -> crate::Result<SosFilter> {
        self.digital_with(fs_hz, Discretisation::default())
    }

    /// The causal digital filter at `fs_hz` (Hz) by `method`.
    ///
    /// Errors when `fs_hz` is not above [`min_sample_rate_hz`](Self::min_sample_rate_hz).
    pub fn digital_with(&self, fs_hz: f64, method: Discretisation) -> crate::Result<SosFilter> {
        self.sections().discretise(fs_hz, method, self.name())
    }
}
