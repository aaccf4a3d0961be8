//! Streaming comfort evaluation of one position's vertical acceleration trace.

use crate::comfort::stats::{quantile_linear, sperling_wz_lines, sperling_wz_rms};
use crate::comfort::windows::FiveSecondWindows;
use crate::comfort::{
    P95, PositionComfort, SPECTRAL_BAND_HZ, block_len, comfort_welch_segment, en12299_scale,
    iso2631_scale, sperling_comfort_scale,
};
use crate::error::Invalid;
use crate::numeric::lanes::L4;
use crate::signal::{Discretisation, SosFilter, Weighting, WelchAccumulator};

/// Streaming comfort evaluation at one position: push acceleration samples (m/s²) as they are
/// produced; memory is bounded (the list of 5-s block rms values, a 5-s ring of squared Wb
/// samples for `Cc(t)`, and two Welch accumulators of one 5-s segment each).
///
/// The Welch PSD of the raw signal is always estimated (it gives `wz_lines`); the one of the
/// Wb-weighted signal only for a consumer of spectra (see [`with_wb_psd`](Self::with_wb_psd)):
/// it is as costly as the rest of the evaluation together.
#[derive(Debug, Clone)]
pub struct ComfortAccumulator {
    fs_hz: f64,
    source: String,
    wb: SosFilter,
    wk: SosFilter,
    bs: SosFilter,
    n: u64,
    sum_sq: f64,
    sum_sq_wb: f64,
    sum_sq_wk: f64,
    sum_sq_bs: f64,
    /// 5-s blocks and the `Cc(t)` window of the Wb-weighted signal.
    windows: FiveSecondWindows,
    /// The raw acceleration's Welch PSD (`None` while another thread feeds it, see
    /// [`take_raw_welch`](Self::take_raw_welch)).
    welch_raw: Option<WelchAccumulator>,
    /// `None` when the Wb-weighted PSD is not asked for.
    welch_wb: Option<WelchAccumulator>,
    first_nonfinite: Option<(u64, f64)>,
}

fn invalid(
    source: &str,
    field: &str,
    value: impl std::fmt::Display,
    rule: impl Into<String>,
) -> crate::Error {
    crate::Error::from(Invalid::new(source, field, value, rule))
}

impl ComfortAccumulator {
    /// A new evaluation at sample rate `fs_hz` (Hz), weightings by the default
    /// [`Discretisation::Matched`].
    ///
    /// Errors when the rate is not finite and positive or too low for a weighting (every
    /// section of Wb, Wk and B_S must lie below Nyquist: `fs > 200 Hz`).
    pub fn new(fs_hz: f64) -> crate::Result<Self> {
        Self::with_discretisation(fs_hz, Discretisation::default())
    }

    /// A new evaluation at sample rate `fs_hz` (Hz) with the weightings discretised by
    /// `method` (e.g. [`Discretisation::PrewarpedBilinear`] to compare with the textbook
    /// filters). Errors as [`new`](Self::new).
    pub fn with_discretisation(fs_hz: f64, method: Discretisation) -> crate::Result<Self> {
        let source = "comfort".to_string();
        if !(fs_hz.is_finite() && fs_hz > 0.0) {
            return Err(invalid(
                &source,
                "fs_hz",
                fs_hz,
                "sample rate must be finite and > 0",
            ));
        }
        let wb = Weighting::EnWb.digital_with(fs_hz, method)?;
        let wk = Weighting::IsoWk.digital_with(fs_hz, method)?;
        let bs = Weighting::SperlingBs.digital_with(fs_hz, method)?;
        let n_block = block_len(fs_hz);
        let (nperseg, noverlap) = comfort_welch_segment(fs_hz);
        // The two PSDs have one segmentation: the Wb one is a copy of the raw one before any
        // sample (window, twiddles and plan made once).
        let welch = WelchAccumulator::new(fs_hz, nperseg, noverlap)?;
        Ok(ComfortAccumulator {
            fs_hz,
            source,
            wb,
            wk,
            bs,
            n: 0,
            sum_sq: 0.0,
            sum_sq_wb: 0.0,
            sum_sq_wk: 0.0,
            sum_sq_bs: 0.0,
            windows: FiveSecondWindows::new(n_block),
            welch_wb: Some(welch.clone()),
            welch_raw: Some(welch),
            first_nonfinite: None,
        })
    }

    /// Name the position (or file) in error messages, e.g. `comfort at centre`.
    pub fn with_source(mut self, source: impl Into<String>) -> Self {
        self.source = source.into();
        self
    }

    /// Whether to estimate the Welch PSD of the Wb-weighted signal (`psd_wb` of
    /// [`finish`](Self::finish); default yes). Without it `psd_wb` is `None` and every other
    /// result has the same bits. To be chosen before the first sample.
    pub fn with_wb_psd(mut self, wanted: bool) -> Self {
        assert_eq!(self.n, 0, "with_wb_psd before the first sample");
        if !wanted {
            self.welch_wb = None;
        } else if self.welch_wb.is_none() {
            let (nperseg, noverlap) = comfort_welch_segment(self.fs_hz);
            self.welch_wb = Some(
                WelchAccumulator::new(self.fs_hz, nperseg, noverlap)
                    .expect("the segmentation was accepted by `new`"),
            );
        }
        self
    }

    /// Sample rate, Hz.
    pub fn fs_hz(&self) -> f64 {
        self.fs_hz
    }

    /// Samples pushed so far.
    pub fn count(&self) -> u64 {
        self.n
    }

    /// Samples in one 5-s block.
    pub fn block_len(&self) -> usize {
        self.windows.len()
    }

    /// Add one vertical acceleration sample (m/s²); returns the current EN 12299 Wb-weighted
    /// sample (m/s²). A non-finite sample is not filtered (NaN is returned) and makes
    /// [`finish`](Self::finish) fail.
    pub fn push(&mut self, a_m_s2: f64) -> f64 {
        if !a_m_s2.is_finite() {
            self.note_nonfinite(a_m_s2);
            return f64::NAN;
        }
        let a = a_m_s2;
        let wb = self.wb.process(a);
        let wk = self.wk.process(a);
        let bs = self.bs.process(a);
        self.accumulate(a, wb, wk, bs);
        wb
    }

    fn note_nonfinite(&mut self, a: f64) {
        if self.first_nonfinite.is_none() {
            self.first_nonfinite = Some((self.n, a));
        }
    }

    /// Takes out the raw acceleration's Welch accumulator, for a caller that feeds it the same
    /// samples in the same order (a [`ComfortGroup`](super::ComfortGroup), which transforms
    /// the positions' segments together); until [`restore_raw_welch`](Self::restore_raw_welch)
    /// the accumulator does not feed it. The same bits as leaving it in.
    pub(crate) fn take_raw_welch(&mut self) -> Option<WelchAccumulator> {
        self.welch_raw.take()
    }

    /// Puts back what [`take_raw_welch`](Self::take_raw_welch) took out.
    pub(crate) fn restore_raw_welch(&mut self, welch: Option<WelchAccumulator>) {
        self.welch_raw = welch;
    }

    /// The filters Wb, Wk, B_S (for a [`ComfortGroup`](super::ComfortGroup) that runs several
    /// positions' filters side by side).
    pub(crate) fn filters(&self) -> [&SosFilter; 3] {
        [&self.wb, &self.wk, &self.bs]
    }

    pub(crate) fn filters_mut(&mut self) -> [&mut SosFilter; 3] {
        [&mut self.wb, &mut self.wk, &mut self.bs]
    }

    /// Adds a block of samples `a` already filtered outside (`w[0]`, `w[1]`, `w[2]`: Wb, Wk,
    /// B_S of each sample, by this accumulator's filters), exactly as [`push`](Self::push) on
    /// each; writes `Cc(t)` into `cc` when given. A non-finite sample is noted and skipped.
    pub(crate) fn push_filtered(&mut self, a: &[f64], w: [&[f64]; 3], mut cc: Option<&mut [f64]>) {
        let mut start = 0;
        while start < a.len() {
            // The finite run from `start`, then the non-finite sample ending it (if any).
            let end = a[start..]
                .iter()
                .position(|x| !x.is_finite())
                .map_or(a.len(), |i| start + i);
            let r = start..end;
            self.accumulate_run(
                &a[r.clone()],
                [&w[0][r.clone()], &w[1][r.clone()], &w[2][r.clone()]],
                cc.as_deref_mut().map(|c| &mut c[r.clone()]),
            );
            if end < a.len() {
                self.note_nonfinite(a[end]);
                if let Some(c) = cc.as_deref_mut() {
                    c[end] = self.continuous_comfort().unwrap_or(f64::NAN);
                }
            }
            start = end + 1;
        }
    }

    /// A run of finite samples and their weighted values into the sums, blocks, `Cc` window
    /// and PSDs: the additions of [`accumulate`](Self::accumulate) on each in turn, a sum at
    /// a time (the same bits).
    fn accumulate_run(&mut self, a: &[f64], w: [&[f64]; 3], cc: Option<&mut [f64]>) {
        let n = a.len();
        let (wb, wk, bs) = (&w[0][..n], &w[1][..n], &w[2][..n]);
        let (mut s, mut s_wb, mut s_wk, mut s_bs) =
            (self.sum_sq, self.sum_sq_wb, self.sum_sq_wk, self.sum_sq_bs);
        for i in 0..n {
            s += a[i] * a[i];
            s_wb += wb[i] * wb[i];
            s_wk += wk[i] * wk[i];
            s_bs += bs[i] * bs[i];
        }
        (self.sum_sq, self.sum_sq_wb, self.sum_sq_wk, self.sum_sq_bs) = (s, s_wb, s_wk, s_bs);
        self.n += n as u64;
        self.windows.push_slice(wb, cc);
        if let Some(welch) = self.welch_raw.as_mut() {
            welch.push_slice(a);
        }
        if let Some(welch) = self.welch_wb.as_mut() {
            welch.push_slice(wb);
        }
    }

    /// [`push_filtered`](Self::push_filtered) without `Cc(t)` on each of `accs` (`N` ≤ 4 of
    /// them, their 5-s windows in step), accumulator k taking `a[k]` and its Wb-weighted
    /// samples `wb[k]`, every sample finite, all of one length; `add_weighted_squares` adds
    /// the squares of each one's Wb, Wk and B_S samples, in order, to the sums it is given
    /// (accumulator k's at `[k]`, from their current values). The accumulators' sums and 5-s
    /// windows in the lanes of an [`L4`], so that their chains of additions overlap. Each lane
    /// performs exactly the operations of its accumulator alone (the same bits).
    pub(crate) fn push_filtered_together<const N: usize>(
        accs: &mut [ComfortAccumulator],
        a: [&[f64]; N],
        wb: [&[f64]; N],
        add_weighted_squares: impl FnOnce(&mut [[f64; 3]; N]),
    ) {
        let accs: &mut [ComfortAccumulator; N] = accs.try_into().expect("N accumulators");
        let n = a[0].len();
        assert!((0..N).all(|k| a[k].len() == n && wb[k].len() == n));
        let mut s = L4::first::<N>(|k| accs[k].sum_sq);
        #[allow(clippy::needless_range_loop)] // one sample index over the N slices
        for i in 0..n {
            let x = L4::first::<N>(|k| a[k][i]);
            s = s + x * x;
        }
        let mut sums = accs
            .each_ref()
            .map(|acc| [acc.sum_sq_wb, acc.sum_sq_wk, acc.sum_sq_bs]);
        add_weighted_squares(&mut sums);
        for (k, acc) in accs.iter_mut().enumerate() {
            acc.sum_sq = s.0[k];
            [acc.sum_sq_wb, acc.sum_sq_wk, acc.sum_sq_bs] = sums[k];
            acc.n += n as u64;
        }
        let mut win = accs.each_mut().map(|acc| &mut acc.windows);
        FiveSecondWindows::push_slices_in_step(&mut win, wb);
        for (k, acc) in accs.iter_mut().enumerate() {
            if let Some(welch) = acc.welch_raw.as_mut() {
                welch.push_slice(a[k]);
            }
            if let Some(welch) = acc.welch_wb.as_mut() {
                welch.push_slice(wb[k]);
            }
        }
    }

    /// Whether this accumulator's 5-s windows are at the same point as `other`'s (see
    /// [`push_filtered_together`](Self::push_filtered_together)).
    pub(crate) fn in_step(&self, other: &ComfortAccumulator) -> bool {
        self.windows.in_step(&other.windows)
    }

    /// One finite sample and its weighted values into the sums, blocks, `Cc` window and PSDs.
    fn accumulate(&mut self, a: f64, wb: f64, wk: f64, bs: f64) {
        self.n += 1;
        self.sum_sq += a * a;
        let wb2 = wb * wb;
        self.sum_sq_wb += wb2;
        self.sum_sq_wk += wk * wk;
        self.sum_sq_bs += bs * bs;
        self.windows.push(wb2);
        if let Some(welch) = self.welch_raw.as_mut() {
            welch.push(a);
        }
        if let Some(welch) = self.welch_wb.as_mut() {
            welch.push(wb);
        }
    }

    /// Adds a block of samples (m/s²), as [`push`](Self::push) on each in turn (the same
    /// bits): writes each sample's Wb-weighted value (m/s²) into `wb` and, when given, its
    /// continuous comfort `Cc(t)` (m/s², NaN before 5 s) into `cc`.
    pub fn push_block(&mut self, a_m_s2: &[f64], wb: &mut [f64], mut cc: Option<&mut [f64]>) {
        for (i, (&a, w)) in a_m_s2.iter().zip(wb.iter_mut()).enumerate() {
            *w = self.push(a);
            if let Some(c) = cc.as_deref_mut() {
                c[i] = self.continuous_comfort().unwrap_or(f64::NAN);
            }
        }
    }

    /// Current continuous comfort `Cc(t)`: rms of the Wb-weighted signal over the last 5 s,
    /// m/s²; `None` before 5 s of samples.
    pub fn continuous_comfort(&self) -> Option<f64> {
        self.windows.continuous()
    }

    /// The indices of the samples pushed so far.
    ///
    /// Errors when a sample was not finite or the record is shorter than one 5-s block.
    pub fn finish(&self) -> crate::Result<PositionComfort> {
        if let Some((i, v)) = self.first_nonfinite {
            return Err(invalid(
                &self.source,
                &format!("a_m_s2[{i}]"),
                v,
                "acceleration samples must be finite",
            ));
        }
        let blocks = self.windows.blocks();
        if blocks.is_empty() {
            return Err(invalid(
                &self.source,
                "a_m_s2",
                format!("{} samples ({:.3} s)", self.n, self.n as f64 / self.fs_hz),
                format!(
                    "record must hold at least one 5-s comfort block ({} samples at {} Hz)",
                    self.windows.len(),
                    self.fs_hz
                ),
            ));
        }
        let n = self.n as f64;
        let rms = (self.sum_sq / n).sqrt();
        let rms_wb = (self.sum_sq_wb / n).sqrt();
        let a_w = (self.sum_sq_wk / n).sqrt();
        let rms_bs = (self.sum_sq_bs / n).sqrt();
        let p95 = quantile_linear(blocks, P95).expect("at least one block");
        let n_mvz = 6.0 * p95;
        let wz = sperling_wz_rms(rms_bs);
        // Finite samples can still overflow the sums of squares (|a| ≳ 1e150): an index that
        // is not finite is an error, never a reported number.
        for (name, v) in [
            ("rms_m_s2", rms),
            ("rms_wb_m_s2", rms_wb),
            ("a_w_iso", a_w),
            ("n_mvz", n_mvz),
            ("wz", wz),
        ] {
            if !v.is_finite() {
                return Err(invalid(
                    &self.source,
                    name,
                    v,
                    "the comfort index is not finite: the accelerations are too large for their sums of squares (|a| must stay far below 1e150 m/s²)",
                ));
            }
        }
        let psd = self
            .welch_raw
            .as_ref()
            .expect("the raw Welch accumulator is back before finish")
            .finish()?;
        let psd_wb = self.welch_wb.as_ref().map(|w| w.finish()).transpose()?;
        let (lo, hi) = SPECTRAL_BAND_HZ;
        let wz_lines = sperling_wz_lines(&psd.frequency_hz, &psd.density, lo, hi);
        Ok(PositionComfort {
            method: "time",
            rms_m_s2: rms,
            rms_wb_m_s2: rms_wb,
            n_mvz,
            n_mvz_scale: en12299_scale(n_mvz),
            a_zp95_wb_m_s2: p95,
            p95_from_rms: false,
            a_w_iso: a_w,
            a_w_iso_scale: iso2631_scale(a_w),
            wz,
            wz_scale: sperling_comfort_scale(wz),
            wz_lines,
            rms_bs_m_s2: rms_bs,
            duration_s: Some(n / self.fs_hz),
            n_blocks: blocks.len(),
            cc_max_m_s2: Some(self.windows.cc_max()),
            block_rms_wb_m_s2: blocks.to_vec(),
            psd: Some(psd),
            psd_wb,
        })
    }
}

/// Comfort indices of a whole vertical acceleration record `a_m_s2` (m/s²) sampled at `fs_hz`
/// (Hz): [`ComfortAccumulator`] run over the slice.
pub fn evaluate(a_m_s2: &[f64], fs_hz: f64) -> crate::Result<PositionComfort> {
    let mut acc = ComfortAccumulator::new(fs_hz)?;
    for &a in a_m_s2 {
        acc.push(a);
    }
    acc.finish()
}
