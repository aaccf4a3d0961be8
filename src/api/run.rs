//! Runs through the facade: time-domain simulation with the trace kept in memory, the
//! spectral method, sweeps, track profiles and the comfort of a given signal.

use serde::Serialize;

use super::{Track, Vehicle};
use crate::comfort::record::{Axis, RecordComfort, RecordEvaluator};
use crate::error::{Invalid, Result};
use crate::linear::spectrum::SpectralGrid;
use crate::sim::run::{RunOptions, RunResult, Simulator, check_speed};
use crate::sim::spectral::SpectralResult;
use crate::sim::sweep::{Method, Sweep, SweepOutput};
use crate::sim::trace::{RunInfo, RunSummary, TraceLayout, TraceSink};
use crate::track::{Excitation, Extension};

/// A time-domain run with (some of) its trace.
#[derive(Debug, Clone)]
pub struct Simulation {
    /// The indices (the JSON of `railride simulate`).
    pub result: RunResult,
    /// Sample times from the start of the record, s.
    pub t_s: Vec<f64>,
    /// The kept channels: trace CSV column name and values (unit in the name).
    pub channels: Vec<(String, Vec<f64>)>,
    /// Every channel name the run records, in trace order.
    pub available: Vec<String>,
}

/// Keeps the selected channels of a trace.
struct SelectSink {
    wanted: Option<Vec<String>>,
    index: Vec<usize>,
    t_s: Vec<f64>,
    channels: Vec<(String, Vec<f64>)>,
    available: Vec<String>,
}

impl TraceSink for SelectSink {
    fn begin(&mut self, _info: &RunInfo, layout: &TraceLayout) -> Result<()> {
        self.available = layout.channels.iter().map(|c| c.name.clone()).collect();
        let names: Vec<String> = match &self.wanted {
            Some(w) => w.clone(),
            None => self.available.clone(),
        };
        for n in names {
            let Some(i) = self.available.iter().position(|a| *a == n) else {
                return Err(Invalid::option(
                    "channels",
                    n,
                    format!(
                        "no such channel; the run records: {}",
                        self.available.join(", ")
                    ),
                )
                .into());
            };
            self.index.push(i);
            self.channels.push((n, Vec::new()));
        }
        Ok(())
    }

    fn sample(&mut self, t_s: f64, values: &[f64]) -> Result<()> {
        self.t_s.push(t_s);
        for (&i, (_, v)) in self.index.iter().zip(self.channels.iter_mut()) {
            v.push(values[i]);
        }
        Ok(())
    }

    fn finish(&mut self, _summary: &RunSummary) -> Result<()> {
        Ok(())
    }
}

/// One time-domain run of `vehicle` over `track` (as `railride simulate`), keeping the trace
/// channels named in `channels` (trace CSV column names; `None`: all of them).
pub fn simulate(
    vehicle: &Vehicle,
    track: &Track,
    options: &RunOptions,
    channels: Option<&[String]>,
) -> Result<Simulation> {
    check_speed(options.speed_kmh)?;
    options.validate()?;
    let sim = Simulator::new(vehicle.model(), options.sample_rate_hz, options.integrator)?;
    let mut sink = SelectSink {
        wanted: channels.map(<[String]>::to_vec),
        index: Vec::new(),
        t_s: Vec::new(),
        channels: Vec::new(),
        available: Vec::new(),
    };
    let result = sim.run(track.model(), options, &mut sink)?;
    Ok(Simulation {
        result,
        t_s: sink.t_s,
        channels: sink.channels,
        available: sink.available,
    })
}

/// The spectral method for `vehicle` on `track` at `speed_kmh` (as `railride spectrum`).
pub fn spectrum(vehicle: &Vehicle, track: &Track, speed_kmh: f64) -> Result<SpectralResult> {
    spectrum_with(vehicle, track, speed_kmh, false)
}

/// As [`spectrum`]; with `linearise`, non-linear elements by statistical linearisation at the
/// response rms (as `railride spectrum --linearise`).
pub fn spectrum_with(
    vehicle: &Vehicle,
    track: &Track,
    speed_kmh: f64,
    linearise: bool,
) -> Result<SpectralResult> {
    crate::sim::spectral::spectral_run_with(
        vehicle.model(),
        track.model(),
        speed_kmh,
        &SpectralGrid::default(),
        linearise,
    )
}

/// A sweep's options (`railride sweep`'s, with the same defaults).
#[derive(Debug, Clone, PartialEq)]
pub struct SweepOptions {
    /// Speeds, km/h.
    pub speeds_kmh: Vec<f64>,
    /// `all`, or a comma-separated list of variants (`base` = no variant).
    pub variants: String,
    /// Seeds run for each speed and variant.
    pub seeds: Vec<u64>,
    /// Time domain or spectral.
    pub method: Method,
    /// Recorded duration per time-domain run, s.
    pub duration_s: f64,
    /// Sample rate of time-domain runs, Hz.
    pub sample_rate_hz: f64,
    /// Worker threads (`None`: all cores). Results do not depend on it.
    pub jobs: Option<usize>,
}

/// Speeds × variants × seeds of the vehicle's file (as `railride sweep --output`), on a pool
/// of its own. The vehicle's file is read again for its variants, so it must exist on disk.
pub fn sweep(vehicle: &Vehicle, track: &Track, options: &SweepOptions) -> Result<SweepOutput> {
    if options.seeds.is_empty() {
        return Err(Invalid::option("seeds", 0, "must be ≥ 1").into());
    }
    if options.jobs == Some(0) {
        return Err(Invalid::option("jobs", 0, "must be ≥ 1").into());
    }
    for &s in &options.speeds_kmh {
        check_speed(s)?;
    }
    if options.speeds_kmh.is_empty() {
        return Err(Invalid::option("speeds", "none", "give at least one speed").into());
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(options.jobs.unwrap_or(0))
        .build()
        .map_err(|e| {
            Invalid::option(
                "jobs",
                options.jobs.unwrap_or(0),
                format!("cannot start the threads: {e}"),
            )
        })?;
    pool.install(|| {
        let sweep = Sweep::with_settings(
            vehicle.model().source_path(),
            track.model().clone(),
            &options.variants,
            options.speeds_kmh.clone(),
            options.seeds.clone(),
            options.method,
            options.duration_s,
            options.sample_rate_hz,
            vehicle.settings(),
        )?;
        sweep.run(None, &|| {})
    })
}

/// A track profile (the rows of `railride track --csv`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrackProfile {
    /// Positions along the track, m.
    pub x_m: Vec<f64>,
    /// Vertical irregularity, m.
    pub z_m: Vec<f64>,
}

/// The profile of `track` over `length_m` (m) with `seed` and grid `spacing_m` (m; `None`: the
/// track's default): the nodes from 0 (from the first row for a measured profile) to
/// `length_m`, as `railride track --csv` writes them.
pub fn track_profile(
    track: &Track,
    length_m: f64,
    seed: u64,
    spacing_m: Option<f64>,
) -> Result<TrackProfile> {
    if !(length_m.is_finite() && length_m > 0.0) {
        return Err(Invalid::option("length_m", length_m, "must be finite and > 0").into());
    }
    if let Some(s) = spacing_m
        && !(s.is_finite() && s > 0.0)
    {
        return Err(Invalid::option("spacing_m", s, "must be finite and > 0").into());
    }
    let model = track.model();
    let start = match model.excitation() {
        Excitation::Measured { profile, .. } => profile.start_m(),
        Excitation::Random { .. } => 0.0,
    };
    let profile = model.synthesise(start, length_m, seed, spacing_m)?;
    let dx = profile.spacing_m();
    let samples = profile.samples();
    let n = samples.len();
    let covered = if profile.extension() == Extension::Periodic {
        n + 1
    } else {
        n
    };
    let rows = ((length_m / dx + 1e-9).floor() as usize + 1).min(covered);
    Ok(TrackProfile {
        x_m: (0..rows)
            .map(|i| profile.start_m() + i as f64 * dx)
            .collect(),
        // The periodic profile's node N is node 0.
        z_m: (0..rows).map(|i| samples[i % n]).collect(),
    })
}

/// The comfort of one acceleration signal `a_m_s2` (m/s²) sampled at `sample_rate_hz` (Hz) on
/// `axis` (z: the vertical indices of `railride simulate`; x, y: the Wd statistics), exactly
/// as `railride comfort` evaluates a CSV column.
pub fn comfort_signal(a_m_s2: &[f64], sample_rate_hz: f64, axis: Axis) -> Result<RecordComfort> {
    comfort_signals(&[("signal", a_m_s2, axis)], sample_rate_hz)
}

/// The comfort of several signals of one record (same rate and length), with the EN 12299
/// mean comfort `N_MV` when there is one signal per axis.
pub fn comfort_signals(
    signals: &[(&str, &[f64], Axis)],
    sample_rate_hz: f64,
) -> Result<RecordComfort> {
    if !(sample_rate_hz.is_finite() && sample_rate_hz > 0.0) {
        return Err(Invalid::option(
            "sample_rate_hz",
            sample_rate_hz,
            "must be a finite rate > 0 Hz",
        )
        .into());
    }
    let needed = crate::comfort::record::min_sample_rate_hz(signals.iter().map(|s| s.2));
    if sample_rate_hz <= needed {
        return Err(Invalid::option(
            "sample_rate_hz",
            sample_rate_hz,
            format!("the comfort weightings need a sample rate above {needed} Hz (their 100 Hz band limit below Nyquist)"),
        )
        .into());
    }
    let n = signals.first().map_or(0, |s| s.1.len());
    if let Some(s) = signals.iter().find(|s| s.1.len() != n) {
        return Err(Invalid::option(
            s.0,
            s.1.len(),
            format!("every signal must have {n} samples"),
        )
        .into());
    }
    let named: Vec<(String, Axis)> = signals.iter().map(|s| (s.0.to_string(), s.2)).collect();
    let mut eval = RecordEvaluator::new(&named, sample_rate_hz, "signal")?;
    let mut row = vec![0.0; signals.len()];
    let mut cc = vec![0.0; signals.len()];
    for k in 0..n {
        for (r, s) in row.iter_mut().zip(signals) {
            *r = s.1[k];
            if !r.is_finite() {
                return Err(Invalid::option(
                    format!("{}[{k}]", s.0),
                    *r,
                    "acceleration samples must be finite",
                )
                .into());
            }
        }
        eval.push(&row, &mut cc);
    }
    let block = crate::comfort::block_len(sample_rate_hz);
    if n < block {
        return Err(Invalid::option(
            "signal",
            format!("{n} samples"),
            format!(
                "must hold at least one 5-s comfort block ({block} samples at {sample_rate_hz} Hz)"
            ),
        )
        .into());
    }
    eval.finish()
}

/// A parameter study of the vehicle's file (as `railride study --output`), on a pool of its
/// own (`jobs` threads; None: every core). The vehicle's own settings apply to every set
/// (before the study's); its file is read again, so it must exist on disk.
pub fn study(
    vehicle: &Vehicle,
    track: &Track,
    mut options: crate::sim::study::StudyOptions,
    jobs: Option<usize>,
) -> Result<crate::sim::study::StudyOutput> {
    if jobs == Some(0) {
        return Err(Invalid::option("jobs", 0, "must be ≥ 1").into());
    }
    let mut settings = vehicle.settings().to_vec();
    settings.append(&mut options.settings);
    options.settings = settings;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.unwrap_or(0))
        .build()
        .map_err(|e| {
            Invalid::option(
                "jobs",
                jobs.unwrap_or(0),
                format!("cannot start the threads: {e}"),
            )
        })?;
    pool.install(|| {
        let study = crate::sim::study::Study::new(
            vehicle.model().source_path(),
            track.model().clone(),
            options,
        )?;
        study.run(None, &|| {})
    })
}
