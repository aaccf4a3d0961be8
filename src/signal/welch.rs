//! Welch power spectral density, numerically the same as `scipy.signal.welch` with its defaults
//! (periodic Hann window, `detrend='constant'`, `scaling='density'`, `average='mean'`,
//! one-sided, `nfft = nperseg`) for a given `nperseg` and `noverlap`.
//!
//! Algorithm (scipy `_spectral_py.py`): `hop = nperseg − noverlap`; segment `k` is
//! `x[k·hop .. k·hop + nperseg]`, `K = (N − noverlap) / hop` segments, trailing samples that do
//! not fill a segment are dropped. Each segment has its mean removed, is multiplied by
//! `w[m] = 0.5 − 0.5·cos(2πm/nperseg)`, transformed with a real FFT, and `|X|²/(fs·Σw²)` is
//! averaged over segments; bins `1 .. nperseg/2 − 1` are doubled (all bins above DC when
//! `nperseg` is odd). [`WelchAccumulator`] does this while samples arrive, holding only one
//! segment of samples and the running sum; [`welch`] runs the accumulator over a slice, so the
//! two give bit-identical numbers. [`push_slices_together`] feeds several accumulators in step
//! and transforms their segments four at a time, each lane with the operations of one
//! accumulator alone (the same bits): on the coach's three comfort positions one lockstep
//! transform costs about two single ones (`cargo bench --bench comfort -- fft`; the numbers
//! are in docs/performance.md).
//!
//! **Real FFT.** For an even `nperseg = 2h` the segment's transform is a half-length complex FFT
//! of `z_m = x_{2m} + i·x_{2m+1}` ([`crate::signal::fft`] when `h` is 2-, 3-, 5-smooth, as the
//! comfort segments are; rustfft's scalar plan otherwise; no run-time choice that changes a
//! bit) and the
//! split `X_k = E_k + e^{−2πik/n}·O_k`, `E_k = (Z_k + Z̄_{h−k})/2`, `O_k = (Z_k − Z̄_{h−k})/(2i)`
//! (`Z_h = Z_0`) for `k = 0 … h`: half the transform's work and memory. An odd `nperseg` uses
//! the full-length complex transform.

use std::fmt;
use std::sync::Arc;

use rustfft::Fft;
use rustfft::num_complex::Complex64;

use crate::error::Invalid;
use crate::numeric::lanes::{Lane, avx_dispatch};
use crate::signal::fft::{Cx, L4, LaneFft};

/// A one-sided power spectral density.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Psd {
    /// Frequencies, Hz (`i·fs/nperseg` for a Welch estimate).
    pub frequency_hz: Vec<f64>,
    /// One-sided density, (unit of x)²/Hz.
    pub density: Vec<f64>,
}

impl Psd {
    /// Bin spacing, Hz (`frequency_hz[1] − frequency_hz[0]`; 0 with fewer than two bins).
    pub fn df_hz(&self) -> f64 {
        if self.frequency_hz.len() < 2 {
            0.0
        } else {
            self.frequency_hz[1] - self.frequency_hz[0]
        }
    }

    /// `Σ P·Δf` over all bins, (unit of x)² (≈ the variance of x for a Welch estimate).
    pub fn sum_times_df(&self) -> f64 {
        self.density.iter().sum::<f64>() * self.df_hz()
    }
}

/// Hops of room in a [`WelchAccumulator`]'s segment buffer past one segment: the overlap is
/// moved to the front once every this many segments (the comfort segments: 5000 samples, hops
/// of 2500: 15 000 places, 120 KB).
const SLACK_HOPS: usize = 4;

/// Streaming Welch estimator: push samples one by one; bounded memory (one segment buffer, the
/// FFT work space and the running sum of periodograms).
///
/// The segment buffer is linear (oldest sample first), with room for [`SLACK_HOPS`] hops past
/// one segment: a segment is windowed straight from it into the transform's input (one pass,
/// no ring unrolling), the next starts a hop later, and only when the room is used up do the
/// current segment's samples move to the front (once every `SLACK_HOPS` segments rather than
/// after each).
#[derive(Clone)]
pub struct WelchAccumulator {
    fs_hz: f64,
    nperseg: usize,
    hop: usize,
    window: Vec<f64>,
    /// `1/(fs·Σw²)`.
    scale: f64,
    /// The current segment's samples so far, oldest first (`fill` of `nperseg`, from
    /// `start`), in `nperseg + SLACK_HOPS·hop` places.
    buf: Vec<f64>,
    start: usize,
    fill: usize,
    count: u64,
    /// Samples still needed to complete the next segment.
    to_next: usize,
    n_segments: u64,
    sum: Vec<f64>,
    /// The transform: [`LaneFft`] for a 2-, 3-, 5-smooth length (so that several accumulators
    /// can transform together, see [`push_slices_together`]), rustfft's scalar plan otherwise;
    /// both without run-time SIMD selection, so results are bit-identical on every machine.
    fft: Transform,
    output: Vec<Complex64>,
    scratch: Vec<Complex64>,
    /// `e^{−2πik/n}`, k = 0 … n/2, for the real-FFT split (empty when `nperseg` is odd).
    twiddles: Vec<Complex64>,
    first_nonfinite: Option<(u64, f64)>,
}

#[derive(Clone)]
enum Transform {
    Lanes(Arc<LaneFft>),
    Rust(Arc<dyn Fft<f64>>),
}

impl fmt::Debug for WelchAccumulator {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("WelchAccumulator")
            .field("fs_hz", &self.fs_hz)
            .field("nperseg", &self.nperseg)
            .field("hop", &self.hop)
            .field("count", &self.count)
            .field("n_segments", &self.n_segments)
            .finish_non_exhaustive()
    }
}

fn invalid(field: &str, value: impl fmt::Display, rule: impl Into<String>) -> crate::Error {
    crate::Error::from(Invalid::new("welch", field, value, rule))
}

impl WelchAccumulator {
    /// A new estimator for sample rate `fs_hz` (Hz), segment length `nperseg` (samples) and
    /// overlap `noverlap` (samples, `< nperseg`).
    pub fn new(fs_hz: f64, nperseg: usize, noverlap: usize) -> crate::Result<Self> {
        if !(fs_hz.is_finite() && fs_hz > 0.0) {
            return Err(invalid(
                "fs_hz",
                fs_hz,
                "sample rate must be finite and > 0",
            ));
        }
        if nperseg < 2 {
            return Err(invalid(
                "nperseg",
                nperseg,
                "segment length must be >= 2 samples",
            ));
        }
        if noverlap >= nperseg {
            return Err(invalid(
                "noverlap",
                noverlap,
                format!("overlap must be < nperseg = {nperseg}"),
            ));
        }
        let window: Vec<f64> = (0..nperseg)
            .map(|m| 0.5 - 0.5 * (2.0 * std::f64::consts::PI * m as f64 / nperseg as f64).cos())
            .collect();
        let sum_w2: f64 = window.iter().map(|w| w * w).sum();
        let even = nperseg.is_multiple_of(2);
        let len = if even { nperseg / 2 } else { nperseg };
        let fft = match crate::signal::plan::lane_plan(len) {
            Some(plan) => Transform::Lanes(plan),
            None => Transform::Rust(crate::signal::plan::scalar_plan(
                len,
                rustfft::FftDirection::Forward,
            )),
        };
        let twiddles = if even {
            (0..=nperseg / 2)
                .map(|k| {
                    let (s, c) =
                        (-2.0 * std::f64::consts::PI * k as f64 / nperseg as f64).sin_cos();
                    Complex64::new(c, s)
                })
                .collect()
        } else {
            Vec::new()
        };
        let output = vec![Complex64::new(0.0, 0.0); len];
        let scratch_len = match &fft {
            Transform::Lanes(_) => len,
            Transform::Rust(f) => f.get_inplace_scratch_len(),
        };
        let scratch = vec![Complex64::new(0.0, 0.0); scratch_len];
        let nbins = nperseg / 2 + 1;
        Ok(WelchAccumulator {
            fs_hz,
            nperseg,
            hop: nperseg - noverlap,
            window,
            scale: 1.0 / (fs_hz * sum_w2),
            buf: vec![0.0; nperseg + SLACK_HOPS * (nperseg - noverlap)],
            start: 0,
            fill: 0,
            count: 0,
            to_next: nperseg,
            n_segments: 0,
            sum: vec![0.0; nbins],
            fft,
            output,
            scratch,
            twiddles,
            first_nonfinite: None,
        })
    }

    /// Segment length, samples.
    pub fn nperseg(&self) -> usize {
        self.nperseg
    }

    /// Samples pushed so far.
    pub fn count(&self) -> u64 {
        self.count
    }

    /// Complete segments averaged so far.
    pub fn n_segments(&self) -> u64 {
        self.n_segments
    }

    /// Add one sample. A non-finite sample is remembered and makes [`finish`](Self::finish)
    /// fail.
    pub fn push(&mut self, x: f64) {
        if !x.is_finite() && self.first_nonfinite.is_none() {
            self.first_nonfinite = Some((self.count, x));
        }
        self.buf[self.start + self.fill] = x;
        self.fill += 1;
        self.count += 1;
        self.to_next -= 1;
        if self.to_next == 0 {
            self.segment();
        }
    }

    /// Adds the samples of `x` in order, as [`push`](Self::push) on each (the same bits), a
    /// run of samples up to the next segment boundary at a time.
    pub fn push_slice(&mut self, mut x: &[f64]) {
        while !x.is_empty() {
            let take = x.len().min(self.to_next);
            let (now, rest) = x.split_at(take);
            if self.first_nonfinite.is_none()
                && let Some(i) = now.iter().position(|v| !v.is_finite())
            {
                self.first_nonfinite = Some((self.count + i as u64, now[i]));
            }
            self.append(now);
            if self.to_next == 0 {
                self.segment();
            }
            x = rest;
        }
    }

    /// Periodogram of the segment in `buf` (full), added to the running sum; then the last
    /// `noverlap` samples move to the front for the next segment.
    fn segment(&mut self) {
        self.window_segment();
        match &self.fft {
            Transform::Lanes(plan) => {
                plan.process1(as_cx(&mut self.output), as_cx(&mut self.scratch))
            }
            Transform::Rust(f) => f.process_with_scratch(&mut self.output, &mut self.scratch),
        }
        self.add_periodogram();
    }

    /// The segment in `buf`, mean removed and windowed, into `output` (packed in pairs when
    /// `nperseg` is even).
    fn window_segment(&mut self) {
        let x = &self.buf[self.start..self.start + self.nperseg];
        let mean = x.iter().sum::<f64>() / self.nperseg as f64;
        if self.twiddles.is_empty() {
            for ((o, &v), w) in self.output.iter_mut().zip(x).zip(&self.window) {
                *o = Complex64::new((v - mean) * w, 0.0);
            }
        } else {
            for ((o, p), w) in self
                .output
                .iter_mut()
                .zip(x.chunks_exact(2))
                .zip(self.window.chunks_exact(2))
            {
                *o = Complex64::new((p[0] - mean) * w[0], (p[1] - mean) * w[1]);
            }
        }
    }

    /// `|X|²` of the transformed segment in `output` added to the sum; the overlap moves to
    /// the front of `buf`.
    fn add_periodogram(&mut self) {
        let output = &self.output;
        add_transform(|m| output[m], &self.twiddles, &mut self.sum);
        self.next_segment();
    }

    /// The segment is counted; the overlap moves to the front of `buf`.
    fn next_segment(&mut self) {
        let keep = self.nperseg - self.hop;
        self.start += self.hop;
        if self.start + self.nperseg > self.buf.len() {
            self.buf.copy_within(self.start..self.start + keep, 0);
            self.start = 0;
        }
        self.fill = keep;
        self.to_next = self.hop;
        self.n_segments += 1;
    }

    /// The current segment's `nperseg` places in the buffer.
    #[inline(always)]
    fn segment_samples(&self) -> &[f64] {
        &self.buf[self.start..self.start + self.nperseg]
    }

    /// Appends samples `x` (at most `to_next` of them) to the segment buffer.
    fn append(&mut self, x: &[f64]) {
        let take = x.len();
        debug_assert!(take <= self.to_next);
        let at = self.start + self.fill;
        self.buf[at..at + take].copy_from_slice(x);
        self.fill += take;
        self.count += take as u64;
        self.to_next -= take;
    }

    /// Whether `self` and `other` take their next samples in step: the same segmentation and
    /// transform (a [`LaneFft`] is a function of its length), as far into the current
    /// segment, no non-finite sample noted.
    fn in_step(&self, other: &WelchAccumulator) -> bool {
        let lanes = |a: &WelchAccumulator| match &a.fft {
            Transform::Lanes(p) => Some(p.len()),
            Transform::Rust(_) => None,
        };
        lanes(self).is_some()
            && lanes(self) == lanes(other)
            && (self.nperseg, self.hop, self.fill, self.to_next)
                == (other.nperseg, other.hop, other.fill, other.to_next)
            && self.fs_hz == other.fs_hz
            && self.first_nonfinite.is_none()
            && other.first_nonfinite.is_none()
    }

    /// The averaged one-sided density so far, (unit of x)²/Hz.
    ///
    /// Errors when no segment is complete yet or a non-finite sample was pushed.
    pub fn finish(&self) -> crate::Result<Psd> {
        if let Some((i, v)) = self.first_nonfinite {
            return Err(invalid(&format!("x[{i}]"), v, "samples must be finite"));
        }
        if self.n_segments == 0 {
            return Err(invalid(
                "x",
                format!("{} samples", self.count),
                format!(
                    "record must hold at least one segment of nperseg = {} samples",
                    self.nperseg
                ),
            ));
        }
        let nbins = self.sum.len();
        let k = self.n_segments as f64;
        let even = self.nperseg.is_multiple_of(2);
        let density = self
            .sum
            .iter()
            .enumerate()
            .map(|(i, s)| {
                let one_sided = if i == 0 || (even && i == nbins - 1) {
                    1.0
                } else {
                    2.0
                };
                s * self.scale * one_sided / k
            })
            .collect();
        let frequency_hz = (0..nbins)
            .map(|i| i as f64 * self.fs_hz / self.nperseg as f64)
            .collect();
        Ok(Psd {
            frequency_hz,
            density,
        })
    }
}

/// The lockstep buffers of [`push_slices_together`]: four segments' transforms side by side.
#[derive(Debug, Clone)]
pub struct WelchLanes {
    data: Vec<Cx<L4>>,
    work: Vec<Cx<L4>>,
}

impl WelchLanes {
    /// Buffers for accumulators like `like` (empty when it cannot transform in lanes).
    pub fn new(like: &WelchAccumulator) -> WelchLanes {
        let n = match &like.fft {
            Transform::Lanes(p) => p.len(),
            Transform::Rust(_) => 0,
        };
        let zero = Cx {
            re: L4([0.0; 4]),
            im: L4([0.0; 4]),
        };
        WelchLanes {
            data: vec![zero; n],
            work: vec![zero; n],
        }
    }

    avx_dispatch! {
        /// The complete segments of up to four accumulators in step, transformed together, each
        /// lane with the operations of [`WelchAccumulator::segment`] (the same bits).
        fn segments(&mut self, group: &mut [WelchAccumulator]) => segments_avx => segments_any
    }

    /// [`segments`](Self::segments) for whatever instructions the caller is compiled with
    /// (the transform itself chooses for itself).
    #[inline(always)]
    fn segments_any(&mut self, group: &mut [WelchAccumulator]) {
        debug_assert!(!group.is_empty() && group.len() <= 4);
        let Transform::Lanes(plan) = group[0].fft.clone() else {
            unreachable!("accumulators in step transform in lanes")
        };
        // Lane l reads accumulator l's segment (the lanes past the group, the last one's:
        // computed and left unread).
        let n = group[0].nperseg;
        let last = group.len() - 1;
        let bufs: [&[f64]; 4] = std::array::from_fn(|l| group[l.min(last)].segment_samples());
        let x = |i: usize| L4(std::array::from_fn(|l| bufs[l][i]));
        // The segments' means side by side, each lane's sum from −0 in order (as `f64`'s
        // `Sum`, which `window_segment` uses).
        let mut total = L4([-0.0; 4]);
        for i in 0..n {
            total = total + x(i);
        }
        let mean = total / L4::splat(n as f64);
        // Mean removed and windowed straight into the lanes, as `window_segment` (packed in
        // pairs when `nperseg` is even).
        let window = &group[0].window[..n];
        if !group[0].twiddles.is_empty() {
            let pairs = bufs.map(|b| b.as_chunks::<2>().0);
            let (w2, _) = window.as_chunks::<2>();
            for (m, (d, w)) in self.data.iter_mut().zip(w2).enumerate() {
                let p = |j: usize| L4(std::array::from_fn(|l| pairs[l][m][j]));
                d.re = (p(0) - mean) * L4::splat(w[0]);
                d.im = (p(1) - mean) * L4::splat(w[1]);
            }
        } else {
            for (i, (d, &w)) in self.data.iter_mut().zip(window).enumerate() {
                d.re = (x(i) - mean) * L4::splat(w);
                d.im = L4([0.0; 4]);
            }
        }
        // The split in the lanes too, each lane's |X_k|² added to its sum.
        let data = plan.process4(&mut self.data, &mut self.work);
        {
            // The twiddles are the first accumulator's (the same for all in step).
            let (first, rest) = group.split_first_mut().expect("a group");
            let (bins, lanes) = (first.sum.len(), 1 + rest.len());
            let mut sums: [&mut [f64]; 4] = [&mut [], &mut [], &mut [], &mut []];
            sums[0] = &mut first.sum[..];
            for (s, a) in sums[1..].iter_mut().zip(rest.iter_mut()) {
                *s = &mut a.sum[..bins];
            }
            transform_power(
                |m| data[m],
                &first.twiddles,
                bins,
                |k, p: L4| {
                    for (s, &p) in sums.iter_mut().zip(&p.0).take(lanes) {
                        s[k] += p;
                    }
                },
            );
        }
        for a in group.iter_mut() {
            a.next_segment();
        }
    }
}

/// Adds `x(i)` to `accs[i]` for every i, as [`WelchAccumulator::push_slice`] on each (the same
/// bits). When the accumulators are in step (one segmentation and transform, equally far into
/// their segments, every sample finite, all `x(i)` of one length) their segments are
/// transformed four at a time in `lanes` (the comfort positions of a run: one lockstep
/// transform for three positions costs about two single ones).
pub fn push_slices_together<'x>(
    accs: &mut [WelchAccumulator],
    x: impl Fn(usize) -> &'x [f64],
    lanes: &mut WelchLanes,
) {
    let n = accs.len();
    let len = if n == 0 { 0 } else { x(0).len() };
    let together = n > 1
        && lanes.data.len() == accs[0].output.len()
        && accs.iter().all(|a| accs[0].in_step(a))
        && (0..n).all(|i| x(i).len() == len && x(i).iter().all(|v| v.is_finite()));
    if !together {
        for (i, a) in accs.iter_mut().enumerate() {
            a.push_slice(x(i));
        }
        return;
    }
    let mut off = 0;
    while off < len {
        let take = (len - off).min(accs[0].to_next);
        for (i, a) in accs.iter_mut().enumerate() {
            a.append(&x(i)[off..off + take]);
        }
        if accs[0].to_next == 0 {
            for group in accs.chunks_mut(4) {
                if group.len() == 1 {
                    group[0].segment();
                } else {
                    lanes.segments(group);
                }
            }
        }
        off += take;
    }
}

/// `|X|²` of a transformed segment `z(m)` (as [`WelchAccumulator`]'s `output` holds it) added
/// to `sum`: directly, or through the split of a packed real transform (`tw` not empty).
#[inline(always)]
fn add_transform(z: impl Fn(usize) -> Complex64, tw: &[Complex64], sum: &mut [f64]) {
    let z = |m: usize| {
        let c = z(m);
        Cx { re: c.re, im: c.im }
    };
    transform_power(z, tw, sum.len(), |k, p| sum[k] += p);
}

/// `|X_k|²` of a transformed segment `z(m)` for the bins k = 0 … `bins` − 1, each handed to
/// `add(k, |X_k|²)` once: directly (`tw` empty), or through the split of a packed real
/// transform ([`split_into`]). On `f64`, or on four segments' transforms in the lanes of an
/// [`L4`], each lane with the operations of one (those of `num_complex`'s arithmetic on
/// `Complex64`).
#[inline(always)]
fn transform_power<T: Lane>(
    z: impl Fn(usize) -> Cx<T>,
    tw: &[Complex64],
    bins: usize,
    add: impl FnMut(usize, T),
) {
    if tw.is_empty() {
        let mut add = add;
        for k in 0..bins {
            let c = z(k);
            add(k, c.re * c.re + c.im * c.im);
        }
    } else {
        split_into(z, tw, bins - 1, add);
    }
}

/// `z` as [`Cx`] values, in place.
fn as_cx(z: &mut [Complex64]) -> &mut [Cx<f64>] {
    // SAFETY: `Complex<f64>` and `Cx<f64>` are both `#[repr(C)]` structs of two `f64` fields
    // (real, imaginary), so they have one layout; the slice covers exactly `z`, borrowed
    // mutably for the result's lifetime.
    unsafe { std::slice::from_raw_parts_mut(z.as_mut_ptr().cast::<Cx<f64>>(), z.len()) }
}

/// Hands `|X_k|²`, k = 0 … h, of the real segment whose packed half-length transform is `z`
/// (`z(0 … h−1)`, `tw[k] = e^{−2πik/2h}`) to `add(k, ·)`: `X_k = E_k + tw_k·O_k` with
/// `E_k = (Z_k + Z̄_{h−k})/2`, `O_k = (Z_k − Z̄_{h−k})/(2i)`, `Z_h = Z_0`. The complex
/// arithmetic is `num_complex`'s, written out lane by lane (products `re·re − im·im`,
/// `re·im + im·re`; `|X|² = re·re + im·im`).
///
/// Bins k and h − k share their pair: `E_{h−k} = Ē_k`, `O_{h−k} = Ō_k` exactly (the sums are
/// the same two numbers added, conjugation and the halving are exact), so each pair's `E` and
/// `O` are formed once.
#[inline(always)]
fn split_into<T: Lane>(
    z: impl Fn(usize) -> Cx<T>,
    tw: &[Complex64],
    h: usize,
    mut add: impl FnMut(usize, T),
) {
    let tw = &tw[..=h];
    let conj = |c: Cx<T>| Cx {
        re: c.re,
        im: -c.im,
    };
    let half = T::splat(0.5);
    let halves = |zk: Cx<T>, zc: Cx<T>| {
        let e = Cx {
            re: (zk.re + zc.re) * half,
            im: (zk.im + zc.im) * half,
        };
        let (dre, dim) = ((zk.re - zc.re) * half, (zk.im - zc.im) * half);
        // O = d / i = −i·d.
        (e, Cx { re: dim, im: -dre })
    };
    // |e + t·o|², t·o as `Complex64`'s product.
    let power = |e: Cx<T>, t: Complex64, o: Cx<T>| {
        let (tr, ti) = (T::splat(t.re), T::splat(t.im));
        let re = e.re + (tr * o.re - ti * o.im);
        let im = e.im + (tr * o.im + ti * o.re);
        re * re + im * im
    };
    // k = 0 and k = h pair Z_0 with itself.
    let (e, o) = halves(z(0), conj(z(0)));
    add(0, power(e, tw[0], o));
    add(h, power(e, tw[h], o));
    for k in 1..h.div_ceil(2) {
        let (e, o) = halves(z(k), conj(z(h - k)));
        add(k, power(e, tw[k], o));
        add(h - k, power(conj(e), tw[h - k], conj(o)));
    }
    if h.is_multiple_of(2) && h > 0 {
        let m = h / 2;
        let (e, o) = halves(z(m), conj(z(m)));
        add(m, power(e, tw[m], o));
    }
}

/// Welch PSD of `x` sampled at `fs_hz` (Hz), segments of `nperseg` samples overlapping by
/// `noverlap`; otherwise `scipy.signal.welch` defaults. Density in (unit of x)²/Hz.
///
/// Errors on a bad rate or segmentation, a record shorter than `nperseg` (scipy would shrink
/// `nperseg` with a warning; here it is an error) or a non-finite sample.
pub fn welch(x: &[f64], fs_hz: f64, nperseg: usize, noverlap: usize) -> crate::Result<Psd> {
    let mut acc = WelchAccumulator::new(fs_hz, nperseg, noverlap)?;
    for &v in x {
        acc.push(v);
    }
    acc.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn signal(i: usize, k: usize) -> f64 {
        let t = k as f64 / 1000.0;
        (2.0 * std::f64::consts::PI * (1.0 + i as f64) * t).sin()
            + ((k * 7919 + i * 104_729) % 1000) as f64 / 1000.0
    }

    /// Five accumulators fed together (one transform of four lanes and one alone per
    /// segment), in blocks of uneven length, give the bits of each fed alone; so do
    /// accumulators that cannot go in step (another segment length, a non-smooth one).
    #[test]
    fn accumulators_fed_together_give_the_bits_of_each_alone() {
        for (nperseg, noverlap) in [
            (5000usize, 2500usize),
            (1200, 300),
            (1001, 500),
            (2 * 7 * 11, 40),
        ] {
            let fresh = WelchAccumulator::new(1000.0, nperseg, noverlap).unwrap();
            let mut together = vec![fresh.clone(); 5];
            let mut alone = together.clone();
            let mut lanes = WelchLanes::new(&fresh);
            let (total, mut k0) = (23_456, 0);
            while k0 < total {
                let count = (total - k0).min(97 + (k0 / 13) % 211);
                let block: Vec<Vec<f64>> = (0..5)
                    .map(|i| (k0..k0 + count).map(|k| signal(i, k)).collect())
                    .collect();
                push_slices_together(&mut together, |i| &block[i], &mut lanes);
                for (a, x) in alone.iter_mut().zip(&block) {
                    a.push_slice(x);
                }
                k0 += count;
            }
            for (t, a) in together.iter().zip(&alone) {
                assert!(t.n_segments() > 0);
                assert_eq!(
                    t.finish().unwrap(),
                    a.finish().unwrap(),
                    "nperseg {nperseg}"
                );
            }
        }
        // Out of step (one accumulator a sample ahead): each on its own, still its bits.
        let fresh = WelchAccumulator::new(1000.0, 500, 250).unwrap();
        let mut together = vec![fresh.clone(); 3];
        together[1].push(0.5);
        let mut alone = together.clone();
        let mut lanes = WelchLanes::new(&fresh);
        let block: Vec<Vec<f64>> = (0..3)
            .map(|i| (0..3000).map(|k| signal(i, k)).collect())
            .collect();
        push_slices_together(&mut together, |i| &block[i], &mut lanes);
        for (a, x) in alone.iter_mut().zip(&block) {
            a.push_slice(x);
        }
        for (t, a) in together.iter().zip(&alone) {
            assert_eq!(t.finish().unwrap(), a.finish().unwrap());
        }
    }
}
