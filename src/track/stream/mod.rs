//! A track profile read as a bounded-memory stream, for runs of any length.
//!
//! [`TrackModel::synthesise`] builds a run's whole profile at once: one random-phase period at
//! least as long as the run, ≈ 40 bytes per grid point at its peak (16 once made, see
//! [`synth`]), so its memory grows with the run's duration. [`ProfileStream`] gives the same
//! profile for a run that fits in one block and, past it, a profile made of independent
//! blocks, holding at most two of them.
//!
//! **First block.** A PSD track's first block is exactly `synthesise(start, length, seed,
//! spacing)` whenever its grid (`synth::grid_points(max(length, 10·λ_max), Δx)`) has at most
//! [`ONE_SHOT_POINTS`] = 2¹⁹ points (52.4 km at the default 0.1 m spacing, more than any standard
//! run: 300 s at 500 km/h is 41.7 km; the default 300 s at 200 km/h is 17 km): a run of that
//! length reads bit for bit the numbers the one-shot synthesis gives. It owns `[start, start +
//! P₀)`, P₀ its period. A longer run's first block is a streamed block like the others (seed
//! stream 0, so it equals `synthesise(start, N_B·Δx)` until the first cross-fade), owning
//! `[start, start + N_B·Δx − O)`.
//!
//! **Block length.** A streamed block has N_B = [`block_points`] grid points: the smallest power
//! of two ≥ max(2¹⁷, 100·λ_max/Δx) — 2¹⁸ (26.2 km) for the default 1–150 m band at 0.1 m. At
//! 100 λ_max the block resolves the band's long end as well as a 100-λ_max one-shot record
//! (line spacing ≤ λ_max/100 in wavelength at λ_max) and its two cross-fades take ≤ 20 % of it;
//! a power of two keeps the FFT fast; it is small enough that two blocks and the FFT's working
//! memory take less than the one-shot synthesis of the longest run it replaces.
//!
//! **Blocks.** Block k ≥ 1 is one period of the same random-phase series ([`synth`]) on N_B
//! points, its phases drawn from ChaCha20 keyed by the seed (as [`synth::phase_rng`]) on stream
//! (nonce) k — a specified, portable generator, so a seed gives the same stream on every machine
//! and blocks are independent of each other and of the order they are asked for. Its nodes start
//! at `a_k` = start + (owned length of block 0) + (k − 1)·(N_B·Δx − O); it owns `[a_k, a_{k+1})`.
//! Within a block the profile is the block's cubic Hermite interpolant, as in [`Profile`].
//!
//! **Cross-fade.** Over `[a_k, a_k + O]` the random part is
//! `η = cos θ(τ)·z_{k−1} + sin θ(τ)·z_k`, τ = (s − a_k)/O, θ = (π/2)(3τ² − 2τ³): the weights are
//! power-complementary (`cos² + sin² = 1`), so for two independent zero-mean blocks of variance σ²
//! the variance is σ² at every point — exactly, not only on average. θ′ vanishes at both ends,
//! so elevation and slope are continuous (C¹) across the joins. The slope is the exact
//! derivative, `η′ = cos θ·z′_{k−1} + sin θ·z′_k + θ′·(cos θ·z_k − sin θ·z_{k−1})`. The PSD is kept:
//! multiplying a line of wavenumber Ω by the window spreads it over a width ≈ 2π/O around Ω;
//! with O = [`OVERLAP_IN_LAMBDA_MAX`]·λ_max = 10·λ_max that width is a tenth of the band's lowest
//! wavenumber 2π/λ_max, so every line stays where it was (within a tenth of the lowest
//! line's wavenumber), while the power of the two blocks adds to σ² at every point. Block k−1 is
//! read past its owned range up to `a_k + O`; a block of N_B points covers that without
//! wrapping (a_{k+1} + O = a_k + N_B·Δx); the one-shot first block of a short run is read
//! through its periodic continuation (the run itself never gets there).
//!
//! **Defects** are added analytically at their positions, after the blend, as in [`Profile`].
//!
//! **Memory.** Two blocks of N_B nodes (elevation and slope, 16 bytes a node): 2·16·N_B bytes
//! (8.4 MB at N_B = 2¹⁸) whatever the distance. Making a block ([`synth::random_phase_nodes`],
//! the one-shot synthesis' own routine) takes working memory that is freed once the block is
//! made: its k_hi ≈ N_B/10 lines (32 bytes each) and, per parallel task, two buffers of N_B/D
//! complex values (D = 4 for the default band: 16·N_B bytes on two threads, at most 32·N_B), and
//! a plan of N_B/D points from the thread's plan cache, made when the first streamed block is,
//! so a one-shot run costs what it did before streaming. Nothing is allocated per read; a
//! block's node buffers are reused for the next block. The
//! stream is valid for `s ≥ (furthest s asked so far) − lookback`: a new block is synthesised
//! when the leading point enters it, and the block before it is kept while trailing points may
//! still read it (the lookback must be ≤ N_B·Δx − 2·O).
//!
//! A measured profile has the file's length and needs no streaming: its stream wraps the
//! [`Profile`] `synthesise` gives.

mod blocks;

use blocks::{Blocks, Slot};

use super::defect::Defect;
use super::model::{Excitation, MIN_PERIOD_IN_LAMBDA_MAX, TrackModel, check_spacing_for_band};
use super::profile::{Profile, overlay_defects};
use super::synth;
use crate::error::{Invalid, Result};
use crate::numeric::memory::PagePool;

/// A run whose one-shot grid has at most this many points (2¹⁹: 52.4 km at the default 0.1 m
/// spacing) reads the one-shot synthesis.
pub const ONE_SHOT_POINTS: usize = 1 << 19;
/// Fewest grid points of a streamed block (2¹⁷).
pub const MIN_BLOCK_POINTS: usize = 1 << 17;
/// A streamed block spans at least this many longest wavelengths.
pub const BLOCK_IN_LAMBDA_MAX: f64 = 100.0;
/// The cross-fade between two blocks spans this many longest wavelengths.
pub const OVERLAP_IN_LAMBDA_MAX: f64 = 10.0;

/// A track profile read at increasing distances with bounded memory (see the module docs).
pub struct ProfileStream {
    kind: Kind,
    defects: Vec<Defect>,
}

enum Kind {
    /// A measured profile: the resampled file.
    Fixed(Profile),
    /// A PSD track.
    Blocks(Box<Blocks>),
}

impl TrackModel {
    /// A stream of this track's profile from `start_m` (m) on, for a run of `length_m` (m): for
    /// a run that fits in one block (see the [module docs](super::stream)) it reads exactly
    /// [`synthesise`](Self::synthesise)`(start_m, length_m, seed, spacing_m)`; it can be read
    /// further than `length_m` (a PSD track goes on in cross-faded blocks; a measured one holds
    /// its last elevation). `lookback_m` (m, ≥ 0) is how far behind the furthest point read it
    /// must stay valid (the wheelsets' spread).
    pub fn stream(
        &self,
        start_m: f64,
        length_m: f64,
        seed: u64,
        spacing_m: Option<f64>,
        lookback_m: f64,
    ) -> Result<ProfileStream> {
        self.stream_in(
            &PagePool::default(),
            start_m,
            length_m,
            seed,
            spacing_m,
            lookback_m,
        )
    }

    /// [`stream`](Self::stream) with the synthesis' large buffers from `pool` (a run's or a
    /// sweep's workspace, which keeps their pages for the next run).
    pub fn stream_in(
        &self,
        pool: &PagePool,
        start_m: f64,
        length_m: f64,
        seed: u64,
        spacing_m: Option<f64>,
        lookback_m: f64,
    ) -> Result<ProfileStream> {
        let block_points = match self.excitation() {
            Excitation::Random { lambda_max_m, .. } => {
                let dx = spacing_m.unwrap_or_else(|| self.default_spacing_m());
                block_points(*lambda_max_m, dx)
            }
            Excitation::Measured { .. } => MIN_BLOCK_POINTS,
        };
        self.stream_impl(
            pool,
            start_m,
            length_m,
            seed,
            spacing_m,
            lookback_m,
            ONE_SHOT_POINTS,
            block_points,
        )
    }

    /// [`stream`](Self::stream) with blocks of `block_points` grid points (even, ≥ 16), also
    /// the largest one-shot grid, instead of [`ONE_SHOT_POINTS`] and [`block_points`]: small
    /// blocks let tests cross many joins quickly.
    pub fn stream_with_block(
        &self,
        start_m: f64,
        length_m: f64,
        seed: u64,
        spacing_m: Option<f64>,
        lookback_m: f64,
        block_points: usize,
    ) -> Result<ProfileStream> {
        self.stream_impl(
            &PagePool::default(),
            start_m,
            length_m,
            seed,
            spacing_m,
            lookback_m,
            block_points,
            block_points,
        )
    }

    #[allow(clippy::too_many_arguments)]
    fn stream_impl(
        &self,
        pool: &PagePool,
        start_m: f64,
        length_m: f64,
        seed: u64,
        spacing_m: Option<f64>,
        lookback_m: f64,
        one_shot_points: usize,
        block_points: usize,
    ) -> Result<ProfileStream> {
        if !(lookback_m.is_finite() && lookback_m >= 0.0) {
            return Err(Invalid::option("lookback_m", lookback_m, "must be finite and ≥ 0").into());
        }
        if block_points < 16 || !block_points.is_multiple_of(2) || block_points > synth::MAX_POINTS
        {
            return Err(Invalid::option(
                "block_points",
                block_points,
                format!("must be even, ≥ 16 and ≤ {}", synth::MAX_POINTS),
            )
            .into());
        }
        let spacing = spacing_m.unwrap_or_else(|| self.default_spacing_m());
        let kind = match self.excitation() {
            Excitation::Measured { .. } => {
                Kind::Fixed(self.synthesise_in(pool, start_m, length_m, seed, spacing_m)?)
            }
            Excitation::Random {
                psd,
                lambda_min_m,
                lambda_max_m,
            } => {
                if !(spacing.is_finite() && spacing > 0.0) {
                    return Err(
                        Invalid::option("spacing_m", spacing, "must be finite and > 0").into(),
                    );
                }
                let n_first = if length_m.is_finite() && length_m > 0.0 {
                    synth::grid_points(
                        length_m.max(MIN_PERIOD_IN_LAMBDA_MAX * lambda_max_m),
                        spacing,
                    )
                } else {
                    0 // let `synthesise` report the bad length
                };
                let overlap_m = (OVERLAP_IN_LAMBDA_MAX * lambda_max_m / spacing).ceil() * spacing;
                let step_m = block_points as f64 * spacing - overlap_m;
                if step_m - overlap_m < lookback_m {
                    return Err(Invalid::option(
                        "block_points",
                        block_points,
                        format!(
                            "a block of {} m must hold two cross-fades of {overlap_m} m and the lookback {lookback_m} m",
                            block_points as f64 * spacing
                        ),
                    )
                    .into());
                }
                let (first, first_len_m) = if n_first <= one_shot_points {
                    let p = self.synthesise_in(pool, start_m, length_m, seed, spacing_m)?;
                    let len = p.end_m() - p.start_m();
                    (Some(p), len)
                } else {
                    if !start_m.is_finite() {
                        return Err(Invalid::option("start_m", start_m, "must be finite").into());
                    }
                    check_spacing_for_band(spacing, *lambda_min_m)?;
                    (None, step_m)
                };
                let mut blocks = Blocks {
                    psd: psd.clone(),
                    band: self.band_rad_per_m(),
                    spacing_m: spacing,
                    seed,
                    start_m,
                    n: block_points,
                    overlap_m,
                    first_len_m,
                    step_m,
                    first_is_profile: first.is_some(),
                    first,
                    slots: [Slot::empty(), Slot::empty()],
                    pool: pool.clone(),
                };
                if !blocks.first_is_profile {
                    blocks.hold(0);
                    let s = &blocks.slots[0];
                    if s.z.iter().chain(&s.slope).any(|v| !v.is_finite()) {
                        return Err(Invalid::new(
                            self.source_path().display().to_string(),
                            "psd",
                            self.label(),
                            "gives a non-finite profile",
                        )
                        .into());
                    }
                }
                Kind::Blocks(Box::new(blocks))
            }
        };
        Ok(ProfileStream {
            kind,
            defects: self.defects().to_vec(),
        })
    }
}

/// Grid points of a streamed block for longest wavelength `lambda_max_m` (m) and spacing
/// `spacing_m` (m): the smallest power of two ≥ max([`MIN_BLOCK_POINTS`],
/// [`BLOCK_IN_LAMBDA_MAX`]·λ_max/Δx), at most [`synth::MAX_POINTS`] (2¹⁸ = 26.2 km for the
/// default 1–150 m band at 0.1 m: the two 1.5-km cross-fades take 11 % of a block).
pub fn block_points(lambda_max_m: f64, spacing_m: f64) -> usize {
    let wanted = (BLOCK_IN_LAMBDA_MAX * lambda_max_m / spacing_m).ceil();
    if !(wanted.is_finite() && wanted < synth::MAX_POINTS as f64) {
        return synth::MAX_POINTS;
    }
    (wanted as usize).max(MIN_BLOCK_POINTS).next_power_of_two()
}

impl ProfileStream {
    /// Elevation η (m) and slope dη/ds (m/m) at `s_m`, valid for
    /// `s_m ≥ (furthest distance asked so far) − lookback`. Reading further than ever before
    /// may synthesise the next block; nothing is allocated once both blocks exist. Reading
    /// behind the lookback re-synthesises the block asked for (slow, never wrong); only the
    /// one-shot first block, once dropped, cannot be read again and gives NaN.
    pub fn elevation_and_slope(&mut self, s_m: f64) -> (f64, f64) {
        let Kind::Blocks(b) = &mut self.kind else {
            let Kind::Fixed(p) = &self.kind else {
                unreachable!()
            };
            return p.elevation_and_slope(s_m);
        };
        let k = b.block_of(s_m);
        if b.first_is_profile
            && k == 0
            && let Some(p) = &b.first
        {
            // The one-shot profile, read exactly as before streaming.
            return p.elevation_and_slope(s_m);
        }
        b.hold(k);
        let (z, m) = b.eval(s_m);
        let dz: f64 = self.defects.iter().map(|d| d.elevation(s_m)).sum();
        let dm: f64 = self.defects.iter().map(|d| d.slope(s_m)).sum();
        (z + dz, m + dm)
    }

    /// [`elevation_and_slope`](Self::elevation_and_slope) at each of the distances `s_m`
    /// (monotone, as a run's wheelset moves: a block of steps), into `z` and `slope`: the same
    /// interpolant, to rounding ([`Profile::elevation_and_slope_block`]), for a slice that lies
    /// in a fixed profile, in the one-shot first block, or in one streamed block past its
    /// cross-fade; a slice reaching into a cross-fade is read sample by sample.
    pub fn elevation_and_slope_block(&mut self, s_m: &[f64], z: &mut [f64], slope: &mut [f64]) {
        let (z, slope) = (&mut z[..s_m.len()], &mut slope[..s_m.len()]);
        let (Some(&first), Some(&last)) = (s_m.first(), s_m.last()) else {
            return;
        };
        // A monotone slice lies between its ends.
        let (lo, hi) = if first <= last {
            (first, last)
        } else {
            (last, first)
        };
        if lo.is_nan() || hi.is_nan() {
            return self.each(s_m, z, slope);
        }
        let b = match &mut self.kind {
            Kind::Fixed(p) => return p.elevation_and_slope_block(s_m, z, slope),
            Kind::Blocks(b) => b,
        };
        let k = b.block_of(lo);
        if k != b.block_of(hi) {
            return self.each(s_m, z, slope);
        }
        if k == 0
            && b.first_is_profile
            && let Some(p) = &b.first
        {
            // The one-shot profile, with its own defects.
            return p.elevation_and_slope_block(s_m, z, slope);
        }
        if k == 0 || lo - b.block_start(k) >= b.overlap_m {
            b.hold(k);
            if b.base_block(k, s_m, z, slope) {
                return overlay_defects(&self.defects, s_m, z, slope);
            }
        }
        self.each(s_m, z, slope)
    }

    /// [`elevation_and_slope`](Self::elevation_and_slope) sample by sample.
    fn each(&mut self, s_m: &[f64], z: &mut [f64], slope: &mut [f64]) {
        for ((&s, z), m) in s_m.iter().zip(z.iter_mut()).zip(slope.iter_mut()) {
            (*z, *m) = self.elevation_and_slope(s);
        }
    }

    /// Node samples (elevation, slope pairs) the stream's buffers hold, the one-shot first
    /// block included: constant once the stream has passed its second block, whatever the
    /// distance. (A block's synthesis also takes transient working memory, freed when the
    /// block is made: see the [module docs](self).)
    pub fn capacity_samples(&self) -> usize {
        match &self.kind {
            Kind::Fixed(p) => p.samples().len(),
            Kind::Blocks(b) => {
                b.slots
                    .iter()
                    .map(|s| s.z.capacity().max(s.slope.capacity()))
                    .sum::<usize>()
                    + b.first.as_ref().map_or(0, |p| p.samples().len())
            }
        }
    }

    /// The cross-fade length O, m (`None` for a measured profile).
    pub fn overlap_m(&self) -> Option<f64> {
        match &self.kind {
            Kind::Fixed(_) => None,
            Kind::Blocks(b) => Some(b.overlap_m),
        }
    }

    /// Distances (m) where the cross-fades into blocks 1 … `count` begin (`a_k`; each lasts
    /// [`overlap_m`](Self::overlap_m)); empty for a measured profile.
    pub fn joins_m(&self, count: u64) -> Vec<f64> {
        match &self.kind {
            Kind::Fixed(_) => Vec::new(),
            Kind::Blocks(b) => (1..=count).map(|k| b.block_start(k)).collect(),
        }
    }
}
