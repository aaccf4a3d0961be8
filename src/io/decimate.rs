//! Anti-aliased decimation of a streamed multichannel trace (`--mcap-rate`): a linear-phase
//! windowed-sinc FIR low-pass, then every `k`-th sample kept.
//!
//! The filter is evaluated *centred* on each kept sample, so the output has no delay: a kept
//! sample carries the time of the input sample it is centred on, and its value is the filtered
//! signal at that time. The streaming cost is a delay of `M` input samples (half the filter
//! length) before each output appears, and `M·channels` values of memory. At both ends of the
//! record the input is extended by holding its first and last values (so a constant or slowly
//! varying signal has no edge transient); the first and last `M` input samples' outputs are
//! therefore only approximately low-passed.
//!
//! Design (Kaiser window, Oppenheim & Schafer, *Discrete-Time Signal Processing*, §7.6):
//! with output rate `r = f_s/k`, the −6 dB cut-off is `0.4·r`, the transition band `0.3·r …
//! 0.5·r`, and the stopband attenuation 60 dB, so that everything at or above the output Nyquist
//! frequency `0.5·r` is attenuated by at least 60 dB (nominal) and the passband `0 … 0.3·r` is
//! flat to 0.1 %. Length `2M + 1` with `M = ⌈(A − 8)/(2·2.285·Δω)⌉`, `Δω = 2π·0.2/k`, Kaiser
//! `β = 0.1102·(A − 8.7)`. The taps are normalised to unit DC gain.
//!
//! Channels may be marked as *not filtered*: they are subsampled only (used for the continuous
//! comfort `C_c`, already a 5-s moving statistic, which may be undefined — NaN — at the start).

use crate::error::Invalid;

/// Nominal stopband attenuation of the anti-aliasing filter, dB.
pub const STOPBAND_ATTENUATION_DB: f64 = 60.0;
/// −6 dB cut-off as a fraction of the output rate.
pub const CUTOFF_FRACTION: f64 = 0.4;
/// Half the transition band width as a fraction of the output rate (transition `0.3 … 0.5`).
pub const HALF_TRANSITION_FRACTION: f64 = 0.1;

/// Largest decimation factor accepted (the low-pass has ≈ 3.2 taps per unit of factor).
pub const MAX_FACTOR: usize = 10_000;

/// The integer decimation factor `k = f_s / rate`. Invalid unless `rate` is finite, `> 0`,
/// `≤ f_s`, and `f_s / rate` is an integer (to a relative 1e-9).
pub fn decimation_factor(sample_rate_hz: f64, rate_hz: f64) -> Result<usize, Invalid> {
    if !(rate_hz.is_finite() && rate_hz > 0.0) {
        return Err(Invalid::option(
            "mcap_rate_hz",
            rate_hz,
            "must be a finite number > 0 Hz",
        ));
    }
    if rate_hz > sample_rate_hz {
        return Err(Invalid::option(
            "mcap_rate_hz",
            rate_hz,
            format!("must be ≤ the sample rate ({sample_rate_hz} Hz)"),
        ));
    }
    let ratio = sample_rate_hz / rate_hz;
    if ratio > MAX_FACTOR as f64 {
        return Err(Invalid::option(
            "mcap_rate_hz",
            rate_hz,
            format!(
                "must be ≥ the sample rate / {MAX_FACTOR} ({} Hz): a larger decimation needs an unbounded filter",
                sample_rate_hz / MAX_FACTOR as f64
            ),
        ));
    }
    let k = ratio.round();
    if (ratio - k).abs() > 1e-9 * k || k < 1.0 {
        return Err(Invalid::option(
            "mcap_rate_hz",
            rate_hz,
            format!("the sample rate ({sample_rate_hz} Hz) divided by it must be an integer"),
        ));
    }
    Ok(k as usize)
}

/// Taps of the anti-aliasing low-pass for decimation by `factor` (length `2M + 1`, symmetric,
/// sum 1). `factor = 1` gives the single tap `[1]`.
pub fn lowpass_taps(factor: usize) -> Vec<f64> {
    if factor <= 1 {
        return vec![1.0];
    }
    let k = factor as f64;
    let a = STOPBAND_ATTENUATION_DB;
    let delta_omega = 2.0 * std::f64::consts::PI * 2.0 * HALF_TRANSITION_FRACTION / k;
    let half = ((a - 8.0) / (2.0 * 2.285 * delta_omega)).ceil() as usize;
    let beta = 0.1102 * (a - 8.7);
    let fc = CUTOFF_FRACTION / k; // cycles per input sample
    let i0_beta = bessel_i0(beta);
    let m = half as f64;
    let mut taps: Vec<f64> = (0..=2 * half)
        .map(|i| {
            let n = i as f64 - m;
            let x = 2.0 * fc * n;
            let sinc = if n == 0.0 {
                1.0
            } else {
                (std::f64::consts::PI * x).sin() / (std::f64::consts::PI * x)
            };
            let r = n / m;
            let window = bessel_i0(beta * (1.0 - r * r).max(0.0).sqrt()) / i0_beta;
            2.0 * fc * sinc * window
        })
        .collect();
    let sum: f64 = taps.iter().sum();
    taps.iter_mut().for_each(|h| *h /= sum);
    taps
}

/// Modified Bessel function of the first kind, order 0 (power series; converges for all `x`).
fn bessel_i0(x: f64) -> f64 {
    let q = x * x / 4.0;
    let mut term = 1.0;
    let mut sum = 1.0;
    for j in 1..200 {
        term *= q / (j as f64 * j as f64);
        sum += term;
        if term < 1e-17 * sum {
            break;
        }
    }
    sum
}

/// Streaming decimator for a multichannel trace at a uniform sample rate.
///
/// Feed samples with [`Decimator::push`]; when it returns `Some(t)`, the decimated sample at
/// time `t` is in [`Decimator::output`]. After the last input, call [`Decimator::drain`] until
/// it returns `None`. Kept input indices are `0, k, 2k, …`, so `n` inputs give `⌈n/k⌉` outputs.
#[derive(Debug, Clone)]
pub struct Decimator {
    factor: usize,
    half: usize,
    taps: Vec<f64>,
    filtered: Vec<bool>,
    /// Ring of the last `2M + 1` (virtual) inputs, one row of `channels` values per slot.
    ring: Vec<f64>,
    /// Time of each ring slot, s (NaN for the padding).
    ring_t: Vec<f64>,
    /// Number of virtual inputs pushed (padding included).
    pushed: usize,
    /// Number of real inputs.
    real: usize,
    /// Last real input (held for the end padding).
    last: Vec<f64>,
    out: Vec<f64>,
}

impl Decimator {
    /// A decimator by `factor` (≥ 1) for channels of which `filtered[i]` says whether channel
    /// `i` is low-passed (true) or only subsampled (false).
    pub fn new(factor: usize, filtered: Vec<bool>) -> Decimator {
        let taps = lowpass_taps(factor.max(1));
        let half = taps.len() / 2;
        let n = filtered.len();
        Decimator {
            factor: factor.max(1),
            half,
            ring: vec![0.0; taps.len() * n],
            ring_t: vec![f64::NAN; taps.len()],
            taps,
            pushed: 0,
            real: 0,
            last: vec![0.0; n],
            out: vec![0.0; n],
            filtered,
        }
    }

    /// The decimation factor `k`.
    pub fn factor(&self) -> usize {
        self.factor
    }

    /// The filter taps (length `2M + 1`).
    pub fn taps(&self) -> &[f64] {
        &self.taps
    }

    /// Number of channels.
    pub fn channels(&self) -> usize {
        self.filtered.len()
    }

    /// The most recent decimated sample, in channel order.
    pub fn output(&self) -> &[f64] {
        &self.out
    }

    /// Feeds one input sample (`values.len()` must equal [`Decimator::channels`]). Returns the
    /// time of a decimated sample when one is complete.
    pub fn push(&mut self, t_s: f64, values: &[f64]) -> Option<f64> {
        assert_eq!(values.len(), self.channels(), "sample width");
        if self.real == 0 {
            for _ in 0..self.half {
                self.push_virtual(f64::NAN, values);
            }
        }
        self.last.copy_from_slice(values);
        self.real += 1;
        self.push_virtual(t_s, values);
        self.try_output()
    }

    /// After the last input: returns the time of the next remaining decimated sample (value in
    /// [`Decimator::output`]), or `None` when all are out.
    pub fn drain(&mut self) -> Option<f64> {
        while self.real > 0 && self.centre_index() < self.real as isize - 1 {
            let last = std::mem::take(&mut self.last);
            self.push_virtual(f64::NAN, &last);
            self.last = last;
            if let Some(t) = self.try_output() {
                return Some(t);
            }
        }
        None
    }

    /// Real index of the sample at the centre of the ring (may be negative during start-up).
    fn centre_index(&self) -> isize {
        self.pushed as isize - 1 - 2 * self.half as isize
    }

    fn push_virtual(&mut self, t_s: f64, values: &[f64]) {
        let n = self.channels();
        let slot = self.pushed % self.taps.len();
        self.ring[slot * n..(slot + 1) * n].copy_from_slice(values);
        self.ring_t[slot] = t_s;
        self.pushed += 1;
    }

    fn try_output(&mut self) -> Option<f64> {
        let j = self.centre_index();
        if j < 0 || j as usize >= self.real || !(j as usize).is_multiple_of(self.factor) {
            return None;
        }
        let n = self.channels();
        let len = self.taps.len();
        let newest = self.pushed - 1;
        let centre_slot = (newest - self.half) % len;
        for c in 0..n {
            self.out[c] = if self.filtered[c] {
                // Symmetric taps: orientation does not matter.
                (0..len)
                    .map(|i| self.taps[i] * self.ring[((newest - i) % len) * n + c])
                    .sum()
            } else {
                self.ring[centre_slot * n + c]
            };
        }
        Some(self.ring_t[centre_slot])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// Amplitude response `|H(f)|` of the taps at `f/f_s` (zero-phase: real sum).
    fn response(taps: &[f64], f_norm: f64) -> f64 {
        let m = (taps.len() / 2) as f64;
        taps.iter()
            .enumerate()
            .map(|(i, h)| h * (2.0 * PI * f_norm * (i as f64 - m)).cos())
            .sum::<f64>()
            .abs()
    }

    /// Decimates `x(t)` sampled at `fs` by `k`; returns (times, values) of channel 0.
    fn run(fs: f64, k: usize, n: usize, x: impl Fn(f64) -> f64) -> (Vec<f64>, Vec<f64>) {
        let mut d = Decimator::new(k, vec![true]);
        let (mut ts, mut ys) = (Vec::new(), Vec::new());
        for i in 0..n {
            let t = i as f64 / fs;
            if let Some(to) = d.push(t, &[x(t)]) {
                ts.push(to);
                ys.push(d.output()[0]);
            }
        }
        while let Some(to) = d.drain() {
            ts.push(to);
            ys.push(d.output()[0]);
        }
        (ts, ys)
    }

    /// Filter frequency response: passband `≤ 0.3·r` flat to 0.5 %, stopband `≥ 0.5·r` down by
    /// ≥ 40 dB (the requirements; the design nominally gives 0.1 % and 60 dB, and the
    /// Kaiser length formula is approximate, hence the margin), for several factors.
    #[test]
    fn taps_frequency_response() {
        for k in [2usize, 5, 10, 50] {
            let taps = lowpass_taps(k);
            let r = 1.0 / k as f64; // output rate in cycles per input sample
            let (mut ripple, mut stop) = (0.0_f64, 0.0_f64);
            for i in 0..=300 {
                let f = 0.3 * r * i as f64 / 300.0;
                let g = response(&taps, f);
                ripple = ripple.max((g - 1.0).abs());
                assert!((g - 1.0).abs() < 0.005, "k={k} f={f} gain {g}");
            }
            for i in 0..=2000 {
                let f = 0.5 * r + (0.5 - 0.5 * r) * i as f64 / 2000.0;
                let g = response(&taps, f);
                stop = stop.max(g);
                assert!(g < 0.01, "k={k} f={f} gain {g} ({} dB)", 20.0 * g.log10());
            }
            eprintln!(
                "k = {k}: {} taps, passband deviation {:.2e}, stopband {:.1} dB",
                taps.len(),
                ripple,
                20.0 * stop.log10()
            );
        }
    }

    /// A sine below the cut-off passes within 0.5 % of its amplitude and with no time shift:
    /// the decimated values equal the analytic sine at the kept samples' times.
    #[test]
    fn sine_in_passband_passes_without_delay() {
        let (fs, k, f0) = (1000.0, 5, 55.0); // output 200 Hz, cut-off 80 Hz, f0 = 0.275·r
        let n = 5000;
        let (ts, ys) = run(fs, k, n, |t| (2.0 * PI * f0 * t).sin());
        assert_eq!(ts.len(), n.div_ceil(k));
        let half = lowpass_taps(k).len() / 2;
        let mut worst = 0.0_f64;
        for (i, (&t, &y)) in ts.iter().zip(&ys).enumerate() {
            assert_eq!(t, (i * k) as f64 / fs, "kept sample time");
            // Away from the held ends (first and last M inputs), the filter is exact.
            if i * k >= half && i * k + half < n {
                let exact = (2.0 * PI * f0 * t).sin();
                worst = worst.max((y - exact).abs());
                assert!((y - exact).abs() < 0.005, "t={t}: {y} vs {exact}");
            }
        }
        eprintln!("sine {f0} Hz through 1000 -> 200 Hz: max error {worst:.2e} of amplitude");
    }

    /// Sines above the output Nyquist frequency are attenuated by ≥ 40 dB (rms of the decimated
    /// signal over rms of the input, away from the ends).
    #[test]
    fn sine_above_output_nyquist_is_attenuated() {
        let (fs, k) = (1000.0, 5); // output Nyquist 100 Hz
        for f0 in [101.0, 130.0, 210.0, 333.0, 480.0] {
            let n = 6000;
            let (_, ys) = run(fs, k, n, |t| (2.0 * PI * f0 * t).sin());
            let inner = &ys[100..ys.len() - 100];
            let rms = (inner.iter().map(|y| y * y).sum::<f64>() / inner.len() as f64).sqrt();
            let db = 20.0 * (rms / (0.5f64).sqrt()).log10();
            eprintln!("sine {f0} Hz through 1000 -> 200 Hz: {db:.1} dB");
            assert!(db <= -40.0, "f0 = {f0} Hz: {db} dB");
        }
    }

    /// A constant passes exactly, ends included (edge hold), and factor 1 is the identity.
    #[test]
    fn constant_and_identity() {
        let (_, ys) = run(1000.0, 10, 1234, |_| 2.5);
        assert_eq!(ys.len(), 124);
        assert!(ys.iter().all(|y| (y - 2.5).abs() < 1e-12));
        let (ts, ys) = run(100.0, 1, 7, |t| t * t);
        assert_eq!(ts.len(), 7);
        for (t, y) in ts.iter().zip(&ys) {
            assert_eq!(*y, t * t);
        }
    }

    /// Unfiltered channels are subsampled exactly (NaN passes through).
    #[test]
    fn unfiltered_channel_is_subsampled() {
        let mut d = Decimator::new(4, vec![true, false]);
        let mut got = Vec::new();
        for i in 0..40 {
            let v = if i < 10 { f64::NAN } else { i as f64 };
            if let Some(t) = d.push(i as f64, &[1.0, v]) {
                got.push((t, d.output()[1]));
            }
        }
        while let Some(t) = d.drain() {
            got.push((t, d.output()[1]));
        }
        assert_eq!(got.len(), 10);
        for (t, v) in got {
            if t < 10.0 {
                assert!(v.is_nan());
            } else {
                assert_eq!(v, t);
            }
        }
    }

    /// Rate validation: integer ratio, `0 < rate ≤ f_s`.
    #[test]
    fn factor_validation() {
        assert_eq!(decimation_factor(1000.0, 200.0).unwrap(), 5);
        assert_eq!(decimation_factor(1000.0, 1000.0).unwrap(), 1);
        assert!(decimation_factor(1000.0, 300.0).is_err());
        assert!(decimation_factor(1000.0, 2000.0).is_err());
        assert!(decimation_factor(1000.0, 0.0).is_err());
        assert!(decimation_factor(1000.0, -5.0).is_err());
        assert!(decimation_factor(1000.0, f64::NAN).is_err());
    }
}
