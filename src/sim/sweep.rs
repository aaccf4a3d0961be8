//! Sweeps: speeds × variants × seeds, run in parallel, compared against the base vehicle.
//!
//! The run list has a fixed order (variant, then speed, then seed), each run is independent
//! and seeded by its own seed, and results are collected in list order: the numbers are
//! bit-identical for any thread count and any sharding. A shard `K/N` runs the K-th of N
//! contiguous slices of the list; [`merge`](crate::sim::merge::merge) joins shard outputs into exactly the unsharded
//! result.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::error::{Invalid, Result};
use crate::integrate::modal::StepperInfo;
use crate::linear::spectrum::SpectralGrid;
use crate::model::VehicleModel;
use crate::numeric::memory::PagePool;
use crate::sim::run::{MAX_SPEED_KMH, PositionResult, RunOptions, Simulator};
use crate::sim::spectral::spectral_run;
/// The sink of runs whose traces nobody keeps (defined beside [`TraceSink`]).
pub use crate::sim::trace::NullSink;
use crate::sim::trace::{PositionSpectrum, TraceSink};
use crate::track::TrackModel;

/// The name of the vehicle without a variant.
pub const BASE: &str = "base";

/// How each run is computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// Time-domain simulation (5-s block statistics).
    Time,
    /// Spectral response (`a_P95` taken as the rms).
    Spectral,
}

impl Method {
    /// Parses `time` or `spectral`.
    pub fn parse(s: &str) -> Result<Self> {
        match s {
            "time" => Ok(Method::Time),
            "spectral" => Ok(Method::Spectral),
            other => Err(Invalid::option("method", other, "must be one of: time, spectral").into()),
        }
    }
}

/// Parses a speed range `A:B:STEP` (km/h, inclusive of B when it falls on the grid).
pub fn parse_speeds(text: &str) -> Result<Vec<f64>> {
    let bad = |rule: &str| Invalid::option("speeds_kmh", text, rule.to_string());
    let parts: Vec<&str> = text.split(':').collect();
    let nums: Vec<f64> = parts
        .iter()
        .map(|p| p.trim().parse::<f64>())
        .collect::<std::result::Result<_, _>>()
        .map_err(|_| bad("must be A:B:STEP (km/h numbers), or a single speed"))?;
    let (a, b, step) = match nums.as_slice() {
        [a] => (*a, *a, 1.0),
        [a, b, step] => (*a, *b, *step),
        _ => return Err(bad("must be A:B:STEP (km/h numbers), or a single speed").into()),
    };
    if !(a.is_finite() && b.is_finite() && step.is_finite()) {
        return Err(bad("must be finite numbers").into());
    }
    if step <= 0.0 {
        return Err(bad("STEP must be > 0 km/h").into());
    }
    if a < crate::sim::run::MIN_SPEED_KMH {
        return Err(bad(&format!(
            "speeds must be ≥ {} km/h",
            crate::sim::run::MIN_SPEED_KMH
        ))
        .into());
    }
    if b < a {
        return Err(bad("empty range: B must be ≥ A").into());
    }
    if b > MAX_SPEED_KMH {
        return Err(bad(&format!("speeds must not exceed {MAX_SPEED_KMH} km/h")).into());
    }
    let count = ((b - a) / step + 1e-9).floor() + 1.0;
    if count > crate::sim::limits::MAX_SWEEP_SPEEDS as f64 {
        return Err(bad(&format!(
            "gives {count:.3e} speeds, more than the {} a sweep may have: use a larger STEP",
            crate::sim::limits::MAX_SWEEP_SPEEDS
        ))
        .into());
    }
    let n = count as usize;
    Ok((0..n).map(|i| a + i as f64 * step).collect())
}

/// A sweep's definition: everything that determines its results.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepPlan {
    /// Vehicle name.
    pub vehicle: String,
    /// Track name.
    pub track: String,
    /// Speeds, km/h.
    pub speeds_kmh: Vec<f64>,
    /// Variants (`base` for the vehicle without variant).
    pub variants: Vec<String>,
    /// Seeds used for each speed and variant.
    pub seeds: Vec<u64>,
    /// Method.
    pub method: Method,
    /// Recorded duration per run, s (time method).
    pub duration_s: f64,
    /// Sample rate, Hz (time method).
    pub sample_rate_hz: f64,
    /// Parameter settings applied to every variant that has their path (`PATH=VALUE`,
    /// [`crate::model::paths`]); none when empty.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub settings: Vec<String>,
    /// Content hashes of the input files and of the options: shards merge only when all agree.
    pub inputs: SweepInputs,
}

/// SHA-256 (hex) of what a sweep's results depend on, stored in every sweep output so that
/// `merge` can refuse shards of sweeps whose files or options differ even when their names
/// agree.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct SweepInputs {
    /// The vehicle file's text.
    pub vehicle_sha256: String,
    /// The track file's text (and a measured profile's rows).
    pub track_sha256: String,
    /// The options: speeds, variants, seeds, method, duration, sample rate.
    pub options_sha256: String,
}

/// One run of the list.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RunKey {
    /// Index in the full run list.
    pub index: usize,
    /// Index into `variants`.
    pub variant: usize,
    /// Index into `speeds_kmh`.
    pub speed: usize,
    /// Index into `seeds`.
    pub seed: usize,
}

impl SweepPlan {
    /// The full run list, variant-major, then speed, then seed.
    pub fn runs(&self) -> Vec<RunKey> {
        let mut keys = Vec::new();
        for v in 0..self.variants.len() {
            for s in 0..self.speeds_kmh.len() {
                for k in 0..self.seeds.len() {
                    keys.push(RunKey {
                        index: keys.len(),
                        variant: v,
                        speed: s,
                        seed: k,
                    });
                }
            }
        }
        keys
    }
}

/// Which slice of the run list to run: shard `k` (1-based) of `n`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// 1-based shard number.
    pub k: usize,
    /// Number of shards.
    pub n: usize,
}

impl Shard {
    /// Checks `1 ≤ K ≤ N` (a shard read from a file is checked like one typed).
    pub fn validate(&self, source: &str) -> Result<()> {
        if self.k == 0 || self.n == 0 || self.k > self.n {
            return Err(Invalid::new(
                source,
                "shard",
                format!("{}/{}", self.k, self.n),
                "must be K/N with whole numbers 1 ≤ K ≤ N",
            )
            .into());
        }
        Ok(())
    }

    /// Parses `K/N` with `1 ≤ K ≤ N`.
    pub fn parse(text: &str) -> Result<Self> {
        let bad = || Invalid::option("shard", text, "must be K/N with whole numbers 1 ≤ K ≤ N");
        let (k, n) = text.split_once('/').ok_or_else(bad)?;
        let k: usize = k.trim().parse().map_err(|_| bad())?;
        let n: usize = n.trim().parse().map_err(|_| bad())?;
        let shard = Shard { k, n };
        shard.validate(crate::error::OPTIONS)?;
        Ok(shard)
    }

    /// The contiguous slice of `total` runs this shard covers (empty for an invalid shard).
    pub fn range(&self, total: usize) -> std::ops::Range<usize> {
        if self.k == 0 || self.n == 0 || self.k > self.n {
            return 0..0;
        }
        let part = |k: usize| (total as u128 * k as u128 / self.n as u128) as usize;
        part(self.k - 1)..part(self.k)
    }
}

/// One run of a sweep: the fields of `railride simulate`'s JSON (or `spectrum`'s).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepRun {
    /// Index of the run in the full list.
    pub run: usize,
    /// Vehicle name.
    pub vehicle: String,
    /// Variant.
    pub variant: String,
    /// Track name.
    pub track: String,
    /// Seed (`None`, `null` in JSON, for the spectral method, which has no randomness).
    pub seed: Option<u64>,
    /// Speed, km/h.
    pub speed_kmh: f64,
    /// Method.
    pub method: Method,
    /// Recorded duration, s (`None` for the spectral method: no record).
    pub duration_s: Option<f64>,
    /// Sample rate, Hz (`None` for the spectral method: no samples).
    pub sample_rate_hz: Option<f64>,
    /// The variant's first carbody bending frequency, Hz.
    pub carbody_first_bending_hz: Option<f64>,
    /// Indices per comfort position.
    pub positions: Vec<SweepPosition>,
}

/// Comfort indices at one position of one run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepPosition {
    /// Position name.
    pub name: String,
    /// Position along the carbody, m.
    pub x_m: f64,
    /// Unweighted rms vertical acceleration, m/s².
    pub rms_m_s2: f64,
    /// Wb-weighted rms, m/s².
    pub rms_wb_m_s2: f64,
    /// EN 12299 vertical mean comfort `N_MV^Z`.
    pub n_mvz: f64,
    /// Its scale's words.
    pub n_mvz_scale: String,
    /// 95th percentile of the 5-s Wb rms values, m/s² (the rms for the spectral method).
    pub a_zp95_wb_m_s2: f64,
    /// True when `a_zp95_wb_m_s2` is the rms (spectral method), not a percentile.
    pub p95_from_rms: bool,
    /// Sperling ride comfort index `Wz`.
    pub wz: f64,
    /// Its scale's words.
    pub wz_scale: String,
    /// ISO 2631-1 Wk-weighted rms `a_w`, m/s².
    pub a_w_iso: f64,
    /// Its scale's words.
    pub a_w_iso_scale: String,
}

impl SweepPosition {
    fn from_result(p: PositionResult) -> Self {
        let c = p.comfort;
        SweepPosition {
            name: p.name,
            x_m: p.x_m,
            rms_m_s2: c.rms_m_s2,
            rms_wb_m_s2: c.rms_wb_m_s2,
            n_mvz: c.n_mvz,
            n_mvz_scale: c.n_mvz_scale.to_string(),
            a_zp95_wb_m_s2: c.a_zp95_wb_m_s2,
            p95_from_rms: c.p95_from_rms,
            wz: c.wz,
            wz_scale: c.wz_scale.to_string(),
            a_w_iso: c.a_w_iso,
            a_w_iso_scale: c.a_w_iso_scale.to_string(),
        }
    }
}

/// Per position, speed and variant: the seed mean and spread of each index, and its change
/// against the base vehicle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Comparison {
    /// Variant.
    pub variant: String,
    /// Speed, km/h.
    pub speed_kmh: f64,
    /// Position.
    pub position: String,
    /// Number of seeds averaged.
    pub seeds: usize,
    /// Mean `N_MV^Z` over seeds.
    pub n_mvz: f64,
    /// Sample standard deviation of `N_MV^Z` over seeds (0 for one seed).
    pub n_mvz_sd: f64,
    /// Mean Wb-weighted rms, m/s².
    pub rms_wb_m_s2: f64,
    /// Mean Sperling `Wz`.
    pub wz: f64,
    /// Mean ISO `a_w`, m/s².
    pub a_w_iso: f64,
    /// Change of `N_MV^Z` against the base vehicle, % (None without a base in the sweep).
    pub n_mvz_change_pct: Option<f64>,
    /// Change of the Wb-weighted rms against the base, %.
    pub rms_wb_change_pct: Option<f64>,
    /// Change of `Wz` against the base, %.
    pub wz_change_pct: Option<f64>,
    /// Change of `a_w` against the base, %.
    pub a_w_iso_change_pct: Option<f64>,
}

/// The output of a sweep (or of one shard of it).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepOutput {
    /// The sweep's definition.
    pub plan: SweepPlan,
    /// The shard this output covers (None: the whole sweep).
    pub shard: Option<Shard>,
    /// Runs in the full list.
    pub total_runs: usize,
    /// First bending frequency per variant (same order as `plan.variants`), Hz.
    pub bending_hz: Vec<Option<f64>>,
    /// The stepper of each variant's time-domain runs (same order as `plan.variants`; empty
    /// for the spectral method): `modal` or `dense`, the state size, cond(T), and why dense.
    #[serde(default)]
    pub steppers: Vec<Option<StepperInfo>>,
    /// The runs, in run-list order.
    pub runs: Vec<SweepRun>,
    /// Seed-averaged comparison against the base (whole sweeps only; empty for a shard).
    pub comparison: Vec<Comparison>,
    /// SHA-256 of the results (shard, total, bending frequencies, steppers, runs) as written
    /// ([`results_hash`]): `merge` recomputes it to refuse an edited or
    /// truncated shard.
    #[serde(default)]
    pub results_sha256: String,
}

/// Everything a sweep needs, loaded and validated.
pub struct Sweep {
    plan: SweepPlan,
    models: Vec<VehicleModel>,
    track: TrackModel,
}

impl Sweep {
    /// Loads the variants of `vehicle_path` named in `variants` (`default`: the file's
    /// `sweep_variants`, or every variant; `all`; or a comma list with `base` for the vehicle
    /// itself) and the track.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        vehicle_path: &std::path::Path,
        track: TrackModel,
        variants: &str,
        speeds_kmh: Vec<f64>,
        seeds: Vec<u64>,
        method: Method,
        duration_s: f64,
        sample_rate_hz: f64,
    ) -> Result<Self> {
        Sweep::with_settings(
            vehicle_path,
            track,
            variants,
            speeds_kmh,
            seeds,
            method,
            duration_s,
            sample_rate_hz,
            &[],
        )
    }

    /// [`Sweep::new`] with parameter `settings` applied to every variant that has their path
    /// (a path none has is refused).
    #[allow(clippy::too_many_arguments)]
    pub fn with_settings(
        vehicle_path: &std::path::Path,
        track: TrackModel,
        variants: &str,
        speeds_kmh: Vec<f64>,
        seeds: Vec<u64>,
        method: Method,
        duration_s: f64,
        sample_rate_hz: f64,
        settings: &[crate::model::paths::Setting],
    ) -> Result<Self> {
        let names = variant_list(vehicle_path, variants)?;
        if seeds.is_empty() {
            return Err(Invalid::option("seeds", 0, "must be ≥ 1").into());
        }
        crate::sim::limits::check_sweep(speeds_kmh.len(), names.len(), seeds.len())?;
        if method == Method::Time
            && let Some(&speed_kmh) = speeds_kmh.first()
        {
            RunOptions {
                speed_kmh,
                duration_s,
                sample_rate_hz,
                seed: seeds[0],
                integrator: crate::integrate::IntegratorKind::Exact,
                settle_s: None,
            }
            .validate()?;
        }
        let asked: Vec<Option<&str>> = names
            .iter()
            .map(|n| (n != BASE).then_some(n.as_str()))
            .collect();
        let models = VehicleModel::load_variants(vehicle_path, &asked, settings)?;
        let plan = SweepPlan {
            vehicle: models[0].name().to_string(),
            track: track.name().to_string(),
            speeds_kmh,
            variants: names,
            seeds,
            method,
            duration_s,
            sample_rate_hz,
            settings: settings.iter().map(ToString::to_string).collect(),
            inputs: SweepInputs {
                vehicle_sha256: crate::sim::fingerprint::sha256_hex(
                    models[0].source_text().as_bytes(),
                ),
                track_sha256: crate::sim::fingerprint::track_hash(&track),
                options_sha256: String::new(),
            },
        };
        let mut plan = plan;
        plan.inputs.options_sha256 = options_hash(&plan);
        Ok(Sweep {
            plan,
            models,
            track,
        })
    }

    /// The plan.
    pub fn plan(&self) -> &SweepPlan {
        &self.plan
    }

    /// The vehicle model of each variant.
    pub fn models(&self) -> &[VehicleModel] {
        &self.models
    }

    /// The track.
    pub fn track(&self) -> &TrackModel {
        &self.track
    }

    /// Runs the sweep (or one shard) on the current rayon pool, without keeping traces.
    /// `progress` is called once per finished run.
    pub fn run(&self, shard: Option<Shard>, progress: &(dyn Fn() + Sync)) -> Result<SweepOutput> {
        self.run_with_sinks(shard, progress, &|_| Ok(None::<NullSink>), &mut |_| Ok(()))
    }

    /// Runs the sweep (or one shard), sending each time-domain run's trace to the sink that
    /// `sink_for` makes for it (called once per run, on the worker that computes it). The sinks
    /// are handed to `finished` in run-list order (after each batch of runs), so that the caller
    /// can write them out deterministically with bounded temporary storage.
    pub fn run_with_sinks<S: TraceSink + Send>(
        &self,
        shard: Option<Shard>,
        progress: &(dyn Fn() + Sync),
        sink_for: &(dyn Fn(&RunKey) -> Result<Option<S>> + Sync),
        finished: &mut dyn FnMut(Option<S>) -> Result<()>,
    ) -> Result<SweepOutput> {
        let keys = self.plan.runs();
        let total = keys.len();
        let range = shard.map_or(0..total, |s| s.range(total));
        // The sweep's page workspace, shared by its runs on every thread.
        let pool = PagePool::default();
        let simulators = match self.plan.method {
            Method::Time => Some(
                self.models
                    .par_iter()
                    .map(|m| {
                        Simulator::new(
                            m,
                            self.plan.sample_rate_hz,
                            crate::integrate::IntegratorKind::Exact,
                        )
                        .map(|s| s.with_pool(pool.clone()))
                    })
                    .collect::<Result<Vec<_>>>()?,
            ),
            Method::Spectral => None,
        };
        // Batches of a few runs per worker: each batch runs in parallel, then its sinks are
        // handed over in run order, so a caller writing them out (MCAP) keeps only one batch of
        // spooled traces at a time and the result does not depend on the thread count.
        let batch = 2 * rayon::current_num_threads().max(1);
        let mut runs = Vec::with_capacity(range.len());
        for chunk in keys[range].chunks(batch) {
            let done: Vec<(SweepRun, Option<S>)> = chunk
                .par_iter()
                .map(|key| {
                    let mut sink = sink_for(key)?;
                    let run = self.run_one(key, simulators.as_deref(), sink.as_mut())?;
                    progress();
                    Ok((run, sink))
                })
                .collect::<Result<_>>()?;
            for (run, sink) in done {
                runs.push(run);
                finished(sink)?;
            }
        }
        let bending_hz = self
            .models
            .iter()
            .map(|m| m.carbody_first_bending_hz())
            .collect();
        let comparison = if shard.is_none() {
            compare(&self.plan, &runs)
        } else {
            Vec::new()
        };
        let steppers = simulators
            .iter()
            .flatten()
            .map(|s| s.stepper().cloned())
            .collect();
        let output = SweepOutput {
            plan: self.plan.clone(),
            shard,
            total_runs: total,
            bending_hz,
            steppers,
            runs,
            comparison,
            results_sha256: String::new(),
        };
        Ok(sealed(output))
    }

    fn run_one<S: TraceSink>(
        &self,
        key: &RunKey,
        simulators: Option<&[Simulator<'_>]>,
        sink: Option<&mut S>,
    ) -> Result<SweepRun> {
        let model = &self.models[key.variant];
        let speed = self.plan.speeds_kmh[key.speed];
        #[allow(clippy::type_complexity)]
        let (seed, duration_s, sample_rate_hz, positions): (
            Option<u64>,
            Option<f64>,
            Option<f64>,
            Vec<PositionResult>,
        ) = match simulators {
            Some(sims) => {
                let seed = self.plan.seeds[key.seed];
                let options = RunOptions {
                    speed_kmh: speed,
                    duration_s: self.plan.duration_s,
                    sample_rate_hz: self.plan.sample_rate_hz,
                    seed,
                    integrator: crate::integrate::IntegratorKind::Exact,
                    settle_s: None,
                };
                let result = match sink {
                    Some(s) => sims[key.variant].run(&self.track, &options, s)?,
                    None => sims[key.variant].run(&self.track, &options, &mut NullSink)?,
                };
                (
                    Some(seed),
                    Some(result.duration_s),
                    Some(result.sample_rate_hz),
                    result.positions,
                )
            }
            None => (
                None,
                None,
                None,
                spectral_run(model, &self.track, speed, &SpectralGrid::default())?.positions,
            ),
        };
        Ok(SweepRun {
            run: key.index,
            vehicle: self.plan.vehicle.clone(),
            variant: self.plan.variants[key.variant].clone(),
            track: self.plan.track.clone(),
            seed,
            speed_kmh: speed,
            method: self.plan.method,
            duration_s,
            sample_rate_hz,
            carbody_first_bending_hz: model.carbody_first_bending_hz(),
            positions: positions
                .into_iter()
                .map(SweepPosition::from_result)
                .collect(),
        })
    }

    /// The centre (first position) Wb-weighted PSD of each variant at `speed_kmh`, from the
    /// spectral method (the expected PSD, free of the record's randomness).
    pub fn centre_psd_wb(&self, speed_kmh: f64) -> Result<Vec<(String, PositionSpectrum)>> {
        self.models
            .par_iter()
            .zip(&self.plan.variants)
            .map(|(m, name)| {
                let r = spectral_run(m, &self.track, speed_kmh, &SpectralGrid::default())?;
                let centre = r.spectra.into_iter().next().ok_or_else(|| {
                    Invalid::new(
                        m.source_path().display().to_string(),
                        "positions",
                        "none",
                        "needs at least one comfort position",
                    )
                })?;
                Ok((name.clone(), centre))
            })
            .collect()
    }
}

/// Seed means, spreads and changes against the base, per variant, speed and position, in plan
/// order.
pub fn compare(plan: &SweepPlan, runs: &[SweepRun]) -> Vec<Comparison> {
    let mut out = Vec::new();
    let positions: Vec<String> = runs
        .first()
        .map(|r| r.positions.iter().map(|p| p.name.clone()).collect())
        .unwrap_or_default();
    let stats = |variant: &str, speed: f64, position: &str| {
        let sel: Vec<&SweepPosition> = runs
            .iter()
            .filter(|r| r.variant == variant && r.speed_kmh == speed)
            .flat_map(|r| r.positions.iter().filter(|p| p.name == position))
            .collect();
        let n = sel.len() as f64;
        let mean = |f: &dyn Fn(&SweepPosition) -> f64| sel.iter().map(|r| f(r)).sum::<f64>() / n;
        let nm = mean(&|r| r.n_mvz);
        let sd = if sel.len() > 1 {
            (sel.iter().map(|r| (r.n_mvz - nm).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
        } else {
            0.0
        };
        (
            sel.len(),
            nm,
            sd,
            mean(&|r| r.rms_wb_m_s2),
            mean(&|r| r.wz),
            mean(&|r| r.a_w_iso),
        )
    };
    let pct = |x: f64, base: f64| Some(100.0 * (x - base) / base);
    let has_base = plan.variants.iter().any(|v| v == BASE);
    for variant in &plan.variants {
        for &speed in &plan.speeds_kmh {
            for position in &positions {
                let (count, n_mvz, n_mvz_sd, rms_wb, wz, a_w) = stats(variant, speed, position);
                if count == 0 {
                    continue;
                }
                let base = has_base.then(|| stats(BASE, speed, position));
                out.push(Comparison {
                    variant: variant.clone(),
                    speed_kmh: speed,
                    position: position.clone(),
                    seeds: count,
                    n_mvz,
                    n_mvz_sd,
                    rms_wb_m_s2: rms_wb,
                    wz,
                    a_w_iso: a_w,
                    n_mvz_change_pct: base.and_then(|b| pct(n_mvz, b.1)),
                    rms_wb_change_pct: base.and_then(|b| pct(rms_wb, b.3)),
                    wz_change_pct: base.and_then(|b| pct(wz, b.4)),
                    a_w_iso_change_pct: base.and_then(|b| pct(a_w, b.5)),
                });
            }
        }
    }
    out
}

/// The variants a sweep's `variants` option names (`default`, `all` or a comma list), each
/// checked against the file.
pub(crate) fn variant_list(vehicle_path: &std::path::Path, variants: &str) -> Result<Vec<String>> {
    let available = VehicleModel::variant_names(vehicle_path)?;
    let names: Vec<String> = if variants.trim() == "all" {
        std::iter::once(BASE.to_string())
            .chain(available.iter().cloned())
            .collect()
    } else if variants.trim() == "default" {
        VehicleModel::sweep_variants(vehicle_path)?
    } else {
        variants.split(',').map(|s| s.trim().to_string()).collect()
    };
    if names.is_empty() || names.iter().any(|n| n.is_empty()) {
        return Err(Invalid::option(
            "variants",
            variants,
            "must be `default`, `all` or a comma-separated list of names",
        )
        .into());
    }
    for n in &names {
        if n != BASE && !available.contains(n) {
            return Err(Invalid::option(
                "variants",
                n,
                format!("unknown variant; valid: {BASE}, {}", available.join(", ")),
            )
            .into());
        }
    }
    if let Some((i, n)) = names
        .iter()
        .enumerate()
        .find(|(i, n)| names[..*i].contains(n))
    {
        return Err(Invalid::option(
            "variants",
            n,
            format!(
                "is given twice (entries {} and {})",
                names.iter().position(|m| m == n).unwrap_or(0) + 1,
                i + 1
            ),
        )
        .into());
    }
    Ok(names)
}

/// SHA-256 of the options that determine a sweep's runs (speeds, variants, seeds, method,
/// duration, sample rate), written as JSON with exact float text.
pub fn options_hash(plan: &SweepPlan) -> String {
    let mut options = serde_json::json!({
        "speeds_kmh": plan.speeds_kmh,
        "variants": plan.variants,
        "seeds": plan.seeds,
        "method": plan.method,
        "duration_s": plan.duration_s,
        "sample_rate_hz": plan.sample_rate_hz,
    });
    // Without settings the digest is what it was before settings existed.
    if !plan.settings.is_empty() {
        options["settings"] = serde_json::json!(plan.settings);
    }
    crate::sim::fingerprint::sha256_hex(options.to_string().as_bytes())
}

/// SHA-256 of an output's results: its shard, total, bending frequencies, steppers and runs,
/// as compact JSON (exact float text; keys sorted).
pub fn results_hash(out: &SweepOutput) -> String {
    let v = serde_json::json!({
        "shard": out.shard,
        "total_runs": out.total_runs,
        "bending_hz": out.bending_hz,
        "steppers": out.steppers,
        "runs": out.runs,
    });
    crate::sim::fingerprint::sha256_hex(v.to_string().as_bytes())
}

/// `out` with its [`results_hash`] filled in.
pub fn sealed(mut out: SweepOutput) -> SweepOutput {
    out.results_sha256 = results_hash(&out);
    out
}
