//! The two-lane layout of the stepping state (SSE2, the x86_64 baseline, holds two `f64`).
//!
//! Stepping coordinate `i` (the order of [`ModalBlocks`]: the pairs' first states, their
//! second states, the 1×1 blocks, the clusters) sits in slot `slot[i]`, lane `slot % 2` of row
//! `slot / 2`. A row holds the same kind of state of two blocks, so that one vector operation
//! advances two blocks with the same scalar operations as one would:
//! - pair group `g` (pairs `2g`, `2g+1`): row `2g` their first states, row `2g+1` their second;
//! - then the 1×1 blocks two to a row;
//! - then the clusters' states, consecutive (stepped one scalar at a time).
//!
//! A lone pair or single fills its row's other lane with a pad slot: zero input, zero
//! transition, zero output coefficient, so it stays zero and adds nothing. The dense form
//! keeps the natural order (`slot[i] = i`).

use std::ops::{Add, Mul};

use crate::integrate::block::Transition;
use crate::integrate::modal::{DenseBlock, ModalBlocks};

/// Two lanes. On x86_64 an SSE2 register (the baseline, no run-time selection), so that the
/// compiler keeps the lanes together rather than pairing other values; elsewhere an aligned
/// pair. Both compute each lane with the same IEEE operations, so the bits are the same.
#[derive(Clone, Copy)]
pub(crate) struct V2(imp::Raw);

impl V2 {
    pub(crate) const ZERO: V2 = V2(imp::ZERO);

    #[inline(always)]
    pub(crate) fn new(a: f64, b: f64) -> V2 {
        V2(imp::new(a, b))
    }

    #[inline(always)]
    pub(crate) fn splat(x: f64) -> V2 {
        V2::new(x, x)
    }

    /// The two lanes.
    #[inline(always)]
    pub(crate) fn lanes(self) -> [f64; 2] {
        imp::lanes(self.0)
    }

    /// Lane 0 + lane 1.
    #[inline(always)]
    pub(crate) fn sum(self) -> f64 {
        let [a, b] = self.lanes();
        a + b
    }

    /// True when both lanes are zero.
    #[inline(always)]
    pub(crate) fn is_zero(self) -> bool {
        self.lanes() == [0.0; 2]
    }
}

impl std::fmt::Debug for V2 {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.lanes().fmt(f)
    }
}

impl Add for V2 {
    type Output = V2;
    #[inline(always)]
    fn add(self, o: V2) -> V2 {
        V2(imp::add(self.0, o.0))
    }
}

impl Mul for V2 {
    type Output = V2;
    #[inline(always)]
    fn mul(self, o: V2) -> V2 {
        V2(imp::mul(self.0, o.0))
    }
}

#[cfg(target_arch = "x86_64")]
mod imp {
    use std::arch::x86_64::{
        __m128d, _mm_add_pd, _mm_cvtsd_f64, _mm_mul_pd, _mm_set_pd, _mm_unpackhi_pd,
    };
    // SAFETY (every `unsafe` below): SSE2 is part of the x86_64 baseline, so these
    // intrinsics are always available; they take and return values only (no memory access).
    pub(super) type Raw = __m128d;
    // SAFETY: `__m128d` is two `f64`s; any bit pattern is valid.
    pub(super) const ZERO: Raw = unsafe { std::mem::transmute::<[f64; 2], __m128d>([0.0; 2]) };
    #[inline(always)]
    pub(super) fn new(a: f64, b: f64) -> Raw {
        unsafe { _mm_set_pd(b, a) }
    }
    #[inline(always)]
    pub(super) fn lanes(v: Raw) -> [f64; 2] {
        unsafe { [_mm_cvtsd_f64(v), _mm_cvtsd_f64(_mm_unpackhi_pd(v, v))] }
    }
    #[inline(always)]
    pub(super) fn add(a: Raw, b: Raw) -> Raw {
        unsafe { _mm_add_pd(a, b) }
    }
    #[inline(always)]
    pub(super) fn mul(a: Raw, b: Raw) -> Raw {
        unsafe { _mm_mul_pd(a, b) }
    }
}

#[cfg(not(target_arch = "x86_64"))]
mod imp {
    #[derive(Clone, Copy)]
    #[repr(C, align(16))]
    pub(crate) struct Raw([f64; 2]);
    pub(super) const ZERO: Raw = Raw([0.0; 2]);
    #[inline(always)]
    pub(super) fn new(a: f64, b: f64) -> Raw {
        Raw([a, b])
    }
    #[inline(always)]
    pub(super) fn lanes(v: Raw) -> [f64; 2] {
        v.0
    }
    #[inline(always)]
    pub(super) fn add(a: Raw, b: Raw) -> Raw {
        Raw([a.0[0] + b.0[0], a.0[1] + b.0[1]])
    }
    #[inline(always)]
    pub(super) fn mul(a: Raw, b: Raw) -> Raw {
        Raw([a.0[0] * b.0[0], a.0[1] * b.0[1]])
    }
}

/// Value of slot `s` in a row-major lane buffer with `len` entries per row.
#[inline(always)]
pub(crate) fn get(buf: &[V2], len: usize, s: usize, b: usize) -> f64 {
    buf[(s / 2) * len + b].lanes()[s % 2]
}

/// Sets slot `s` at entry `b` of a lane buffer with `len` entries per row.
#[inline(always)]
pub(crate) fn set(buf: &mut [V2], len: usize, s: usize, b: usize, v: f64) {
    let e = &mut buf[(s / 2) * len + b];
    let mut l = e.lanes();
    l[s % 2] = v;
    *e = V2::new(l[0], l[1]);
}

/// The transition in lanes.
#[derive(Debug, Clone)]
pub(crate) enum LaneTransition {
    Modal {
        /// Pair groups (rows `0 … 2·groups`) and their coefficients, lane by lane.
        groups: usize,
        pa: Vec<V2>,
        pb: Vec<V2>,
        pc: Vec<V2>,
        pd: Vec<V2>,
        /// Rows of 1×1 blocks (from row `2·groups`) and their coefficients.
        singles: Vec<V2>,
        /// First slot of the clusters, and the clusters.
        cluster_slot: usize,
        clusters: Vec<DenseBlock>,
    },
    /// `Φ` column-major in the natural order.
    Dense(Vec<f64>),
}

/// Slots of the stepping coordinates and the transition in lanes.
#[derive(Debug, Clone)]
pub(crate) struct Lanes {
    /// Rows of two lanes.
    pub(crate) rows: usize,
    /// Slot of stepping coordinate `i`.
    pub(crate) slot: Vec<usize>,
    pub(crate) transition: LaneTransition,
}

impl Lanes {
    pub(crate) fn new(t: &Transition, ns: usize) -> Lanes {
        match t {
            Transition::Dense(phi) => Lanes {
                rows: ns.div_ceil(2),
                slot: (0..ns).collect(),
                transition: LaneTransition::Dense(phi.clone()),
            },
            Transition::Modal(m) => Self::modal(m, ns),
        }
    }

    fn modal(m: &ModalBlocks, ns: usize) -> Lanes {
        let np = m.pairs;
        let groups = np.div_ceil(2);
        let n1 = m.singles.len();
        let mut slot = vec![0; ns];
        for p in 0..np {
            let (g, l) = (p / 2, p % 2);
            slot[p] = 4 * g + l;
            slot[np + p] = 4 * g + 2 + l;
        }
        let single_rows = n1.div_ceil(2);
        for q in 0..n1 {
            slot[2 * np + q] = 4 * groups + q;
        }
        let cluster_slot = 2 * (2 * groups + single_rows);
        for (k, s) in slot[2 * np + n1..].iter_mut().enumerate() {
            *s = cluster_slot + k;
        }
        let in_cluster = ns - 2 * np - n1;
        let lanes = |v: &[f64], n: usize| -> Vec<V2> {
            (0..n.div_ceil(2))
                .map(|g| V2::new(v[2 * g], v.get(2 * g + 1).copied().unwrap_or(0.0)))
                .collect()
        };
        Lanes {
            rows: (cluster_slot + in_cluster).div_ceil(2),
            slot,
            transition: LaneTransition::Modal {
                groups,
                pa: lanes(&m.pa, np),
                pb: lanes(&m.pb, np),
                pc: lanes(&m.pc, np),
                pd: lanes(&m.pd, np),
                singles: lanes(&m.singles, n1),
                cluster_slot,
                clusters: m.clusters.clone(),
            },
        }
    }

    /// The rows of `value(i)` over the stepping coordinates (pads zero).
    pub(crate) fn spread(&self, value: impl Fn(usize) -> f64) -> Vec<V2> {
        let mut out = vec![V2::ZERO; self.rows];
        for (i, &s) in self.slot.iter().enumerate() {
            set(&mut out, 1, s, 0, value(i));
        }
        out
    }
}
