//! The streamed blocks of a PSD track: synthesis into reusable buffers, block bookkeeping and
//! the cross-fade (the method is in the [parent module's docs](super)).

use std::f64::consts::PI;

use crate::track::profile::{Profile, hermite, periodic_block, periodic_cell};
use crate::track::psd::Psd;
use crate::track::synth;

pub(super) struct Blocks {
    pub(super) psd: Psd,
    pub(super) band: (f64, f64),
    pub(super) spacing_m: f64,
    pub(super) seed: u64,
    pub(super) start_m: f64,
    /// Points per block (k ≥ 1; also block 0 when `first` is `None`).
    pub(super) n: usize,
    /// Cross-fade length O, m.
    pub(super) overlap_m: f64,
    /// Length owned by block 0, m.
    pub(super) first_len_m: f64,
    /// Owned length of each block k ≥ 1, N·Δx − O, m.
    pub(super) step_m: f64,
    /// Block 0 as `synthesise` gives it (a run that fits in one block); dropped once passed.
    pub(super) first: Option<Profile>,
    /// Whether block 0 is `first` (rather than a streamed block).
    pub(super) first_is_profile: bool,
    pub(super) slots: [Slot; 2],
    /// The run's page pool, for the synthesis' buffers.
    pub(super) pool: crate::numeric::memory::PagePool,
}

pub(super) struct Slot {
    /// Block index held, `None` when empty.
    pub(super) index: Option<u64>,
    /// Node elevations, m.
    pub(super) z: Vec<f64>,
    /// Node slopes, m/m.
    pub(super) slope: Vec<f64>,
}

impl Slot {
    pub(super) fn empty() -> Slot {
        Slot {
            index: None,
            z: Vec::new(),
            slope: Vec::new(),
        }
    }
}

impl Blocks {
    /// Distance of block k's first node, m.
    pub(super) fn block_start(&self, k: u64) -> f64 {
        if k == 0 {
            self.start_m
        } else {
            self.start_m + self.first_len_m + (k - 1) as f64 * self.step_m
        }
    }

    /// The block owning distance `s_m` (block 0 before the start).
    pub(super) fn block_of(&self, s_m: f64) -> u64 {
        let u = s_m - self.start_m - self.first_len_m;
        if u.is_nan() || u < 0.0 {
            0
        } else {
            // Saturating float → integer conversion: absurd distances stay finite indices.
            1 + (u / self.step_m).floor() as u64
        }
    }

    /// Makes block k, and block k − 1 whose cross-fade it begins with, available: a missing
    /// one is synthesised into a slot holding neither (two slots always suffice). Reading
    /// behind the lookback therefore re-synthesises the block asked for; it can never read
    /// another block's data.
    pub(super) fn hold(&mut self, k: u64) {
        let streamed = |j: u64| !(j == 0 && self.first_is_profile);
        let need = [
            k.checked_sub(1).filter(|&j| streamed(j)),
            Some(k).filter(|&j| streamed(j)),
        ];
        for j in need.into_iter().flatten() {
            if self.slots.iter().any(|s| s.index == Some(j)) {
                continue;
            }
            let i = if self.slots[0].index.is_some_and(|x| need.contains(&Some(x))) {
                1
            } else {
                0
            };
            self.synthesise_into(i, j);
        }
    }

    /// Synthesises block k into slot `i`, by the one-shot synthesis' own routine
    /// ([`synth::random_phase_nodes`]).
    fn synthesise_into(&mut self, i: usize, k: u64) {
        let slot = &mut self.slots[i];
        slot.z.resize(self.n, 0.0);
        slot.slope.resize(self.n, 0.0);
        let mut rng = synth::phase_rng(self.seed);
        rng.set_stream(k);
        let psd = &self.psd;
        synth::random_phase_nodes(
            |o| psd.spatial(o),
            self.band,
            self.spacing_m,
            &mut rng,
            &mut slot.z,
            &mut slot.slope,
            &self.pool,
        );
        slot.index = Some(k);
        if k >= 2 {
            // The one-shot first block is no longer needed once block 2 is reached.
            self.first = None;
        }
    }

    /// Random part of block k at `s_m` (block k must be held, see [`Blocks::hold`]): (elevation
    /// m, slope m/m).
    pub(super) fn base(&self, k: u64, s_m: f64) -> (f64, f64) {
        if k == 0
            && let Some(p) = &self.first
        {
            return p.base_elevation_and_slope(s_m);
        }
        // `hold` makes every block read available; a block that cannot be (the one-shot block
        // 0 after it was dropped) reads as NaN, which a run reports as an error.
        let Some(slot) = self.slots.iter().find(|s| s.index == Some(k)) else {
            return (f64::NAN, f64::NAN);
        };
        let (i, j, t) = periodic_cell((s_m - self.block_start(k)) / self.spacing_m, self.n);
        hermite(
            self.spacing_m,
            t,
            slot.z[i],
            slot.slope[i],
            slot.z[j],
            slot.slope[j],
        )
    }

    /// [`base`](Self::base) of block k at each of `s_m` (all in its owned range past the
    /// cross-fade, so the block alone gives the random part there), into `z` and `slope` (same
    /// length), by [`periodic_block`]; `false` (nothing written) when block k is not held.
    pub(super) fn base_block(&self, k: u64, s_m: &[f64], z: &mut [f64], slope: &mut [f64]) -> bool {
        let Some(slot) = self.slots.iter().find(|s| s.index == Some(k)) else {
            return false;
        };
        let (zs, ms) = (&slot.z[..self.n], &slot.slope[..self.n]);
        periodic_block(
            self.block_start(k),
            self.spacing_m,
            self.n,
            |i| (zs[i], ms[i]),
            s_m,
            z,
            slope,
        );
        true
    }

    /// Random part of the stream at `s_m`, cross-fades included.
    pub(super) fn eval(&self, s_m: f64) -> (f64, f64) {
        let k = self.block_of(s_m);
        let (z, m) = self.base(k, s_m);
        if k == 0 {
            return (z, m);
        }
        let x = s_m - self.block_start(k);
        if x >= self.overlap_m {
            return (z, m);
        }
        let tau = (x / self.overlap_m).clamp(0.0, 1.0);
        let (zp, mp) = self.base(k - 1, s_m);
        let theta = 0.5 * PI * tau * tau * (3.0 - 2.0 * tau);
        let dtheta = 0.5 * PI * 6.0 * tau * (1.0 - tau) / self.overlap_m;
        let (sn, c) = theta.sin_cos();
        (
            c * zp + sn * z,
            c * mp + sn * m + dtheta * (c * z - sn * zp),
        )
    }
}
