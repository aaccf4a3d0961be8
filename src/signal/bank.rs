//! Several [`SosFilter`] cascades run side by side ("lanes"): one sample of every lane per step,
//! section by section, the lanes' loop innermost over contiguous coefficient and state rows so
//! that the compiler vectorises it and the lanes' independent recurrences overlap.
//!
//! Each lane computes exactly what its [`SosFilter::process`] computes, in the same order
//! (gain, then each biquad in transposed direct form II), so the bank gives the same bits as the
//! filters one by one. Lanes with fewer sections are padded with identity sections
//! (`b = [1, 0, 0]`, `a = [0, 0]`) after their own: `y = 1·y + 0` leaves a finite `y` exact.

use crate::signal::SosFilter;

/// Lanes per chunk: the chunk's lanes are straight-line code over `[f64; W]` that the compiler
/// turns into vector instructions (two SSE2 or one AVX register).
const W: usize = 4;

/// A bank of digital cascades run side by side (see the module docs). `process` allocates
/// nothing.
#[derive(Debug, Clone)]
pub struct FilterBank {
    lanes: usize,
    chunks: usize,
    sections: usize,
    gain: Vec<[f64; W]>,
    /// Per section and chunk (entry `s·chunks + c`): coefficients and state of its W lanes.
    coef: Vec<Section>,
}

#[derive(Debug, Clone, Copy)]
struct Section {
    b0: [f64; W],
    b1: [f64; W],
    b2: [f64; W],
    a1: [f64; W],
    a2: [f64; W],
    s1: [f64; W],
    s2: [f64; W],
}

const IDENTITY: Section = Section {
    b0: [1.0; W],
    b1: [0.0; W],
    b2: [0.0; W],
    a1: [0.0; W],
    a2: [0.0; W],
    s1: [0.0; W],
    s2: [0.0; W],
};

impl FilterBank {
    /// A bank of copies of `filters` (coefficients and current state), lane l = `filters[l]`.
    pub fn new(filters: &[&SosFilter]) -> FilterBank {
        let lanes = filters.len();
        let chunks = lanes.div_ceil(W);
        let sections = filters.iter().map(|f| f.sections.len()).max().unwrap_or(0);
        let mut gain = vec![[1.0; W]; chunks];
        let mut coef = vec![IDENTITY; sections * chunks];
        for (l, f) in filters.iter().enumerate() {
            let (c, k) = (l / W, l % W);
            gain[c][k] = f.gain();
            for (s, q) in f.sections.iter().enumerate() {
                let e = &mut coef[s * chunks + c];
                e.b0[k] = q.b[0];
                e.b1[k] = q.b[1];
                e.b2[k] = q.b[2];
                e.a1[k] = q.a[0];
                e.a2[k] = q.a[1];
                e.s1[k] = q.s1;
                e.s2[k] = q.s2;
            }
        }
        FilterBank {
            lanes,
            chunks,
            sections,
            gain,
            coef,
        }
    }

    /// Number of lanes.
    pub fn lanes(&self) -> usize {
        self.lanes
    }

    /// Values per sample in [`process_block`](Self::process_block)'s buffer: the lanes padded
    /// to a whole number of chunks (the padding lanes are filtered too and ignored).
    pub fn width(&self) -> usize {
        self.chunks * W
    }

    /// One sample per lane through its cascade, in place: `x[l]` in, lane l's output out.
    pub fn process(&mut self, x: &mut [f64]) {
        let mut v = [0.0; W];
        for c in 0..self.chunks {
            let lanes = (self.lanes - c * W).min(W);
            v[..lanes].copy_from_slice(&x[c * W..c * W + lanes]);
            self.chunk(c, &mut v);
            x[c * W..c * W + lanes].copy_from_slice(&v[..lanes]);
        }
    }

    /// `count` samples of every lane, sample-major with [`width`](Self::width) values per
    /// sample (`x[b·width + l]`), filtered in place sample by sample.
    pub fn process_block(&mut self, x: &mut [f64], count: usize) {
        let width = self.width();
        for row in x[..count * width].chunks_exact_mut(width) {
            for (c, v) in row.chunks_exact_mut(W).enumerate() {
                let v: &mut [f64; W] = v.try_into().expect("chunk of W lanes");
                self.chunk(c, v);
            }
        }
    }

    /// One sample of chunk `c`'s lanes: gain, then each section (transposed direct form II,
    /// the order of [`SosFilter::process`]).
    #[inline(always)]
    #[allow(clippy::needless_range_loop)] // one index over seven arrays
    fn chunk(&mut self, c: usize, v: &mut [f64; W]) {
        for (x, g) in v.iter_mut().zip(&self.gain[c]) {
            *x *= g;
        }
        for s in 0..self.sections {
            let e = &mut self.coef[s * self.chunks + c];
            for k in 0..W {
                let x = v[k];
                let y = e.b0[k] * x + e.s1[k];
                e.s1[k] = e.b1[k] * x - e.a1[k] * y + e.s2[k];
                e.s2[k] = e.b2[k] * x - e.a2[k] * y;
                v[k] = y;
            }
        }
    }

    /// Copies the bank's state back into `filters` (the same filters, in lane order, that
    /// built it), so that they continue where the bank stopped.
    pub fn store_state(&self, filters: &mut [&mut SosFilter]) {
        for (l, f) in filters.iter_mut().enumerate() {
            let (c, k) = (l / W, l % W);
            for (s, q) in f.sections.iter_mut().enumerate() {
                let e = &self.coef[s * self.chunks + c];
                q.s1 = e.s1[k];
                q.s2 = e.s2[k];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::signal::{Discretisation, Weighting};

    #[test]
    fn bank_gives_the_bits_of_each_filter_alone() {
        let fs = 1000.0;
        let ws = [
            Weighting::EnWb,
            Weighting::IsoWk,
            Weighting::SperlingBs,
            Weighting::EnWb,
        ];
        let mut alone: Vec<SosFilter> = ws
            .iter()
            .map(|w| w.digital_with(fs, Discretisation::Matched).unwrap())
            .collect();
        // Different section counts are padded.
        let counts: Vec<usize> = alone.iter().map(|f| f.sections().len()).collect();
        assert!(counts.iter().any(|&c| c != counts[0]), "{counts:?}");
        let mut bank = FilterBank::new(&alone.iter().collect::<Vec<_>>());
        let mut x = vec![0.0; ws.len()];
        for k in 0..5000 {
            let t = k as f64 / fs;
            for (l, v) in x.iter_mut().enumerate() {
                *v = (2.0 * std::f64::consts::PI * (1.0 + l as f64) * t).sin()
                    + 0.3 * (k % 7) as f64;
            }
            let want: Vec<f64> = alone
                .iter_mut()
                .zip(&x)
                .map(|(f, &v)| f.process(v))
                .collect();
            bank.process(&mut x);
            for (a, b) in x.iter().zip(&want) {
                assert_eq!(a.to_bits(), b.to_bits(), "step {k}");
            }
        }
        // The state written back continues with the same bits.
        let mut copies: Vec<SosFilter> = alone.clone();
        for f in &mut copies {
            f.reset();
        }
        bank.store_state(&mut copies.iter_mut().collect::<Vec<_>>());
        for (f, g) in copies.iter_mut().zip(&mut alone) {
            assert_eq!(f.process(0.25).to_bits(), g.process(0.25).to_bits());
        }
    }
}
