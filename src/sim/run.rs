//! One time-domain run: a vehicle over a synthetic track at a constant speed.
//!
//! The leading wheelset starts at distance 0 at `t = −T_settle`; wheelset `j` reads the same
//! profile `d_j` behind it. The state starts at the static equilibrium on the initial track
//! elevations; the first `T_settle` seconds (by default seven time constants of the slowest
//! mode, at least 3 s) are simulated and discarded, then `duration_s` are recorded.
//! Every recorded sample goes to the comfort accumulators and to the sink; memory does not
//! grow with the duration beyond the comfort statistics (a 5-s block rms list and Welch sums).

use nalgebra::DVector;
use serde::Serialize;

use crate::comfort::{ComfortAccumulator, PositionComfort};
use crate::error::{Invalid, Result};
use crate::integrate::IntegratorKind;
use crate::integrate::block::{FormChoice, block_form};
use crate::integrate::exact::Discretisation;
use crate::integrate::modal::StepperInfo;
use crate::integrate::newmark::NewmarkIntegrator;
use crate::integrate::nonlinear::{NonlinearForm, NonlinearStats};
use crate::integrate::scheme::{Scheme, Stepper};
use crate::integrate::state_space::StateSpace;
use crate::model::VehicleModel;
use crate::model::system::Quantity;
use crate::model::system::{ChannelGroup, OutputDef};
use crate::numeric::memory::PagePool;
use crate::sim::bars::BarMonitor;
use crate::sim::stepping::Loop;
use crate::sim::trace::{Channel, PositionSpectrum, RunInfo, RunSummary, TraceLayout, TraceSink};
use crate::track::TrackModel;

/// Highest speed accepted, km/h.
pub const MAX_SPEED_KMH: f64 = 500.0;
/// Lowest speed accepted, km/h: below walking pace the track's wavelength band maps to
/// frequencies under the comfort band and the indices are meaningless zeros.
pub const MIN_SPEED_KMH: f64 = 1.0;
/// Lowest sample rate accepted, Hz: the comfort weightings' pre-warped discretisation stays
/// within 1.2 % up to 31.5 Hz from 400 Hz on (`docs/comfort.md`).
pub const MIN_SAMPLE_RATE_HZ: f64 = 400.0;
/// Memory the comfort statistics (5-s block rms list) of one run may take, bytes.
pub const MAX_COMFORT_BYTES: f64 = 1024.0 * 1024.0 * 1024.0;

/// Options of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct RunOptions {
    /// Speed, km/h, in [1, 500].
    pub speed_kmh: f64,
    /// Recorded duration after settling, s (default 300, the EN 12299 5-minute zone).
    pub duration_s: f64,
    /// Sample rate (= integration rate), Hz (default 1000).
    pub sample_rate_hz: f64,
    /// Seed of the track synthesis.
    pub seed: u64,
    /// Integrator.
    pub integrator: IntegratorKind,
    /// Settling time simulated and discarded before the record, s (default: automatic).
    pub settle_s: Option<f64>,
}

impl Default for RunOptions {
    fn default() -> Self {
        RunOptions {
            speed_kmh: 200.0,
            duration_s: 300.0,
            sample_rate_hz: 1000.0,
            seed: 1,
            integrator: IntegratorKind::Exact,
            settle_s: None,
        }
    }
}

impl RunOptions {
    /// Speed, m/s.
    pub fn speed_m_s(&self) -> f64 {
        self.speed_kmh / 3.6
    }

    /// Checks the options that do not depend on the model.
    pub fn validate(&self) -> Result<()> {
        check_speed(self.speed_kmh)?;
        if !(self.duration_s.is_finite() && self.duration_s > 0.0) {
            return Err(Invalid::option("duration_s", self.duration_s, "must be > 0 s").into());
        }
        if self.duration_s < 5.0 {
            return Err(Invalid::option(
                "duration_s",
                self.duration_s,
                "must be at least one 5-s comfort block (EN 12299); 300 s is the standard zone",
            )
            .into());
        }
        if !(self.sample_rate_hz.is_finite() && self.sample_rate_hz > 0.0) {
            return Err(
                Invalid::option("sample_rate_hz", self.sample_rate_hz, "must be > 0 Hz").into(),
            );
        }
        if let Some(s) = self.settle_s
            && !(s.is_finite() && s >= 0.0)
        {
            return Err(Invalid::option("settle_s", s, "must be ≥ 0 s").into());
        }
        crate::sim::limits::check_run(
            self.sample_rate_hz,
            self.duration_s,
            self.settle_s,
            self.integrator,
        )
    }
}

/// A run over a track needs a vehicle on wheelsets: a structure on ground springs has no track
/// input (its comfort would be all zero).
pub fn check_track_input(vehicle: &VehicleModel) -> Result<()> {
    if vehicle.has_track_input() {
        return Ok(());
    }
    Err(Invalid::new(
        vehicle.source_path().display().to_string(),
        "supports",
        "ground",
        "a run over a track needs a vehicle on wheelsets (this structure stands on ground springs)",
    )
    .into())
}

/// Checks a speed given in km/h.
pub fn check_speed(speed_kmh: f64) -> Result<()> {
    if (MIN_SPEED_KMH..=MAX_SPEED_KMH).contains(&speed_kmh) {
        Ok(())
    } else {
        Err(Invalid::option(
            "speed_kmh",
            speed_kmh,
            format!("must be in [{MIN_SPEED_KMH}, {MAX_SPEED_KMH}] km/h"),
        )
        .into())
    }
}

/// Comfort results at one position.
#[derive(Debug, Clone, Serialize)]
pub struct PositionResult {
    /// Position name (`centre`, `front-bogie`, …).
    pub name: String,
    /// Position along the carbody from its front end, m.
    pub x_m: f64,
    /// The indices.
    #[serde(flatten)]
    pub comfort: PositionComfort,
}

/// The result of one run (the JSON of `railride simulate`).
#[derive(Debug, Clone, Serialize)]
pub struct RunResult {
    /// Vehicle name.
    pub vehicle: String,
    /// Variant name.
    pub variant: String,
    /// Track name.
    pub track: String,
    /// Seed.
    pub seed: u64,
    /// Speed, km/h.
    pub speed_kmh: f64,
    /// Recorded duration, s.
    pub duration_s: f64,
    /// Sample rate, Hz.
    pub sample_rate_hz: f64,
    /// Integrator name.
    pub integrator: String,
    /// Simulated and discarded settling time, s.
    pub settle_s: f64,
    /// First symmetric bending frequency of the carbody in the coupled vehicle, Hz.
    pub carbody_first_bending_hz: Option<f64>,
    /// The exact integrator's stepping form (modal or dense, and why); absent for HHT-α.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stepper: Option<StepperInfo>,
    /// Results per comfort position.
    pub positions: Vec<PositionResult>,
    /// The bars' forces, stresses, buckling margin and fatigue (vehicles with elastic bars).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bars: Option<crate::sim::bars::BarResult>,
    /// What the non-linear elements did (absent for a linear vehicle).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub nonlinear: Option<NonlinearStats>,
}

/// A vehicle prepared for runs at one sample rate: the state-space model and its exact
/// discretisation, computed once and shared read-only by every run (speeds, seeds, threads).
pub struct Simulator<'a> {
    vehicle: &'a VehicleModel,
    outputs: Vec<OutputDef>,
    ss: StateSpace,
    /// How runs step: chosen once, from the integrator and whether the vehicle has
    /// non-linear elements (bump stops, damper curves).
    scheme: Scheme,
    sample_rate_hz: f64,
    slowest_decay_s: f64,
    /// Whether a run without a trace evaluates comfort on a second thread.
    pipeline: bool,
    /// The runs' page workspace: the track synthesis' large buffers, kept from run to run.
    pool: PagePool,
}

/// A run's track profile, made ahead of the run by [`Simulator::track_profile`] and read by
/// [`Simulator::run_on`].
pub struct RunTrack {
    profile: crate::track::ProfileStream,
    /// Track name, seed and span it was made for.
    made_for: (String, u64, Span),
}

/// The steps of a run and the stretch of track under its wheelsets.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Span {
    n_settle: usize,
    n_record: usize,
    /// Profile start and length, m.
    start_m: f64,
    length_m: f64,
    /// Largest wheelset offset behind the leading one, m (the stream's lookback).
    max_offset_m: f64,
}

impl<'a> Simulator<'a> {
    /// Prepares `vehicle` for runs at `sample_rate_hz` with `integrator` (the exact one in
    /// modal form where it is well conditioned).
    pub fn new(
        vehicle: &'a VehicleModel,
        sample_rate_hz: f64,
        integrator: IntegratorKind,
    ) -> Result<Self> {
        Self::with_form(vehicle, sample_rate_hz, integrator, FormChoice::Auto)
    }

    /// As [`new`](Self::new), choosing the exact integrator's stepping form (`Dense` is the
    /// reference the modal form is checked against).
    pub fn with_form(
        vehicle: &'a VehicleModel,
        sample_rate_hz: f64,
        integrator: IntegratorKind,
        choice: FormChoice,
    ) -> Result<Self> {
        check_track_input(vehicle)?;
        let needed = required_sample_rate(vehicle);
        if sample_rate_hz.is_nan() || sample_rate_hz < needed {
            return Err(Invalid::option(
                "sample_rate_hz",
                sample_rate_hz,
                format!(
                    "must be at least {needed:.0} Hz (twice the highest retained mode, {:.1} Hz, and at least {MIN_SAMPLE_RATE_HZ} Hz for the comfort weightings)",
                    vehicle.max_frequency_hz()
                ),
            )
            .into());
        }
        let outputs = vehicle.outputs();
        let ss = StateSpace::new(vehicle.system(), &outputs)?;
        let dt = 1.0 / sample_rate_hz;
        let scheme = if !vehicle.nonlinear().is_empty() {
            if integrator != IntegratorKind::Exact {
                return Err(Invalid::option(
                    "integrator",
                    integrator.name(),
                    "a vehicle with non-linear elements (bump stops, damper curves) runs with the exact integrator",
                )
                .into());
            }
            let form =
                NonlinearForm::new(vehicle.system(), &ss, &outputs, vehicle.nonlinear(), dt)?;
            let info = StepperInfo {
                form: "nonlinear".into(),
                states: ss.state_size(),
                condition: None,
                reason: Some(format!(
                    "{} non-linear elements: dense exact step of the linear part, Newton on the element forces",
                    form.elements()
                )),
            };
            Scheme::Nonlinear { form, info }
        } else {
            match integrator {
                IntegratorKind::Exact => Scheme::Exact(block_form(
                    &ss,
                    &Discretisation::first_order_hold(&ss.a, &ss.b, dt),
                    choice,
                )),
                IntegratorKind::Newmark { alpha } => Scheme::Newmark(NewmarkIntegrator::new(
                    vehicle.system(),
                    &outputs,
                    dt,
                    alpha,
                )?),
            }
        };
        let slowest_decay_s = slowest_time_constant(&ss);
        Ok(Simulator {
            vehicle,
            outputs,
            ss,
            scheme,
            sample_rate_hz,
            slowest_decay_s,
            pipeline: false,
            pool: PagePool::default(),
        })
    }

    /// Lets a run without a recording sink evaluate comfort (weighting filters, 5-s blocks,
    /// Welch, the bars' monitor) on a second thread while this one steps: for a standalone run
    /// on a machine with a core to spare. The results are the same bits either way; a sweep,
    /// whose runs already fill the cores, leaves it off.
    pub fn with_pipeline(mut self, on: bool) -> Self {
        self.pipeline = on;
        self
    }

    /// Takes the track synthesis' large buffers from `pool` (a sweep's, shared by its
    /// simulators) instead of a pool of its own.
    pub fn with_pool(mut self, pool: PagePool) -> Self {
        self.pool = pool;
        self
    }

    /// True when the vehicle has non-linear elements: its runs step one at a time through the
    /// non-linear form and must not be batched with others or use linear shortcuts.
    pub fn has_nonlinear(&self) -> bool {
        matches!(self.scheme, Scheme::Nonlinear { .. })
    }

    /// The exact integrator's stepping form (`None` for HHT-α).
    pub fn stepper(&self) -> Option<&StepperInfo> {
        self.scheme.info()
    }

    /// The vehicle.
    pub fn vehicle(&self) -> &VehicleModel {
        self.vehicle
    }

    /// The default settling time: seven time constants of the slowest mode (the transient
    /// falls below 0.1 %), at least 3 s, at most 60 s.
    pub fn default_settle_s(&self) -> f64 {
        (7.0 * self.slowest_decay_s).clamp(3.0, 60.0)
    }

    /// The layout of the traces this simulator records.
    pub fn layout(&self) -> TraceLayout {
        let mut channels: Vec<Channel> = self
            .outputs
            .iter()
            .map(|o| Channel {
                name: o.name.clone(),
                group: o.group,
                field: o.field.clone(),
                unit: o.unit,
            })
            .collect();
        if let Scheme::Nonlinear { form, .. } = &self.scheme {
            // Right after the linear outputs: the stepper computes them as its further rows.
            for name in form.names() {
                let slug = name.replace(' ', "-");
                for (field, unit) in [("force_n", "N"), ("deflection_m", "m"), ("closed", "1")] {
                    let field = if field == "closed" && slug.ends_with("curve") {
                        "beyond_knee"
                    } else {
                        field
                    };
                    channels.push(Channel {
                        name: format!("{slug}_{field}"),
                        group: ChannelGroup::SuspensionNonlinear,
                        field: format!("{slug}_{field}"),
                        unit,
                    });
                }
            }
        }
        for j in 0..self.ss.wheelsets() {
            channels.push(Channel {
                name: format!("ws{}_eta_m", j + 1),
                group: ChannelGroup::TrackInput,
                field: format!("ws{}_eta_m", j + 1),
                unit: "m",
            });
        }
        for j in 0..self.ss.wheelsets() {
            channels.push(Channel {
                name: format!("ws{}_slope", j + 1),
                group: ChannelGroup::TrackInput,
                field: format!("ws{}_slope", j + 1),
                unit: "1",
            });
        }
        let positions = self.vehicle.positions();
        for p in positions {
            channels.push(Channel {
                name: format!("{}_az_wb_m_s2", p.name),
                group: ChannelGroup::CarbodyAcceleration,
                field: format!("{}_wb", p.name),
                unit: "m/s^2",
            });
        }
        for p in positions {
            channels.push(Channel {
                name: format!("{}_cc_m_s2", p.name),
                group: ChannelGroup::ComfortContinuous,
                field: p.name.clone(),
                unit: "m/s^2",
            });
        }
        TraceLayout {
            channels,
            positions: positions.iter().map(|p| (p.name.clone(), p.x_m)).collect(),
            sample_rate_hz: self.sample_rate_hz,
        }
    }

    /// Runs over `track` with `options`, sending every recorded sample to `sink`: the track
    /// profile ([`track_profile`](Self::track_profile)), then the run on it
    /// ([`run_on`](Self::run_on)).
    pub fn run(
        &self,
        track: &TrackModel,
        options: &RunOptions,
        sink: &mut dyn TraceSink,
    ) -> Result<RunResult> {
        let profile = self.track_profile(track, options)?;
        self.run_on(track, options, profile, sink)
    }

    /// The track profile a run over `track` with `options` reads (synthesised, for a random
    /// track): made ahead of [`run_on`](Self::run_on), so that a caller can do other work (on
    /// this thread, or on another while the synthesis uses the pool) before the run starts.
    pub fn track_profile(&self, track: &TrackModel, options: &RunOptions) -> Result<RunTrack> {
        let span = self.span(options)?;
        check_run_memory(options.duration_s, self.vehicle.positions().len())?;
        let profile = track.stream_in(
            &self.pool,
            span.start_m,
            span.length_m,
            options.seed,
            None,
            span.max_offset_m,
        )?;
        Ok(RunTrack {
            profile,
            made_for: (track.name().to_string(), options.seed, span),
        })
    }

    /// The steps and the stretch of track of a run with `options` (checked).
    fn span(&self, options: &RunOptions) -> Result<Span> {
        options.validate()?;
        if options.sample_rate_hz != self.sample_rate_hz || options.integrator != self.scheme.kind()
        {
            return Err(Invalid::option(
                "sample_rate_hz",
                options.sample_rate_hz,
                "the simulator was prepared for another sample rate or integrator",
            )
            .into());
        }
        let fs = self.sample_rate_hz;
        let dt = 1.0 / fs;
        let v = options.speed_m_s();
        let settle_s = options.settle_s.unwrap_or_else(|| self.default_settle_s());
        let n_settle = (settle_s * fs).ceil() as usize;
        let n_record = (options.duration_s * fs).round() as usize;
        let offsets = &self.vehicle.system().wheelset_offsets_m;
        let max_offset = offsets.iter().copied().fold(0.0, f64::max);
        let travel = v * (n_settle + n_record) as f64 * dt;
        Ok(Span {
            n_settle,
            n_record,
            start_m: -max_offset - 1.0,
            length_m: travel + max_offset + 2.0,
            max_offset_m: max_offset,
        })
    }

    /// Runs over `track` with `options` on `track_profile`, made by
    /// [`track_profile`](Self::track_profile) for the same track and options (refused
    /// otherwise), sending every recorded sample to `sink`.
    pub fn run_on(
        &self,
        track: &TrackModel,
        options: &RunOptions,
        track_profile: RunTrack,
        sink: &mut dyn TraceSink,
    ) -> Result<RunResult> {
        let span = self.span(options)?;
        let RunTrack {
            mut profile,
            made_for,
        } = track_profile;
        if made_for != (track.name().to_string(), options.seed, span) {
            return Err(Invalid::option(
                "track_profile",
                format!("{} seed {}", made_for.0, made_for.1),
                "was made for another track, seed, speed, duration or settling time",
            )
            .into());
        }
        let Span {
            n_settle, n_record, ..
        } = span;
        let fs = self.sample_rate_hz;
        let dt = 1.0 / fs;
        let v = options.speed_m_s();
        let offsets = &self.vehicle.system().wheelset_offsets_m;
        let nw = offsets.len();
        let lp = Loop {
            dt,
            v,
            offsets,
            n_settle,
            n_record,
            pipeline: self.pipeline,
        };
        let mut eta0 = vec![0.0; nw];
        let mut etad0 = vec![0.0; nw];
        lp.input_at(&mut profile, 0, &mut eta0, &mut etad0);
        let q0 = self.static_equilibrium(&eta0);
        let n_out = self.scheme.rows(self.outputs.len());
        let mut stepper = self.scheme.start(
            &self.ss,
            n_out,
            (q0.as_slice(), &vec![0.0; q0.len()]),
            (&eta0, &etad0),
        );

        let layout = self.layout();
        let info = RunInfo {
            vehicle: self.vehicle.name().to_string(),
            variant: self.vehicle.variant().to_string(),
            track: track.name().to_string(),
            seed: options.seed,
            speed_kmh: options.speed_kmh,
            integrator: self.scheme.kind().name().to_string(),
            duration_s: n_record as f64 * dt,
            sample_rate_hz: fs,
            vehicle_file: Some((
                self.vehicle.source_path().display().to_string(),
                self.vehicle.source_text().to_string(),
            )),
            track_file: Some((
                track.source_path().display().to_string(),
                track.source_text().to_string(),
            )),
        };
        // The bars' summary: the force (and stress) outputs fed to a monitor by the loop.
        let bar_rows: Vec<usize> = [Quantity::BarForce, Quantity::BarStress]
            .iter()
            .filter_map(|q| self.outputs.iter().position(|o| &o.quantity == q))
            .collect();
        let mut monitor = self
            .vehicle
            .bars()
            .filter(|_| {
                bar_rows
                    .first()
                    .is_some_and(|&i| self.outputs[i].quantity == Quantity::BarForce)
            })
            .map(|b| BarMonitor::new(b, n_record, n_record as f64 * dt, bar_rows.len() > 1));
        sink.begin(&info, &layout)?;

        let positions = self.vehicle.positions();
        let np = positions.len();
        // The Wb-weighted PSDs only for a sink that takes the spectra.
        let spectra = sink.spectra();
        // Every position's accumulator starts the same: one designed (weighting filters,
        // Welch windows and twiddles), the others its copies.
        let mut comfort = vec![ComfortAccumulator::new(fs)?.with_wb_psd(spectra); np];
        let accelerations: Vec<usize> = (0..np)
            .map(|i| {
                layout
                    .acceleration_channel(i)
                    .filter(|&c| c < n_out)
                    .ok_or_else(|| {
                        crate::Error::from(Invalid::new(
                            "model",
                            "outputs",
                            &positions[i].name,
                            "every comfort position needs an acceleration output",
                        ))
                    })
            })
            .collect::<Result<_>>()?;
        lp.run(
            &mut profile,
            &mut stepper,
            &mut comfort,
            (n_out, &accelerations),
            &layout,
            sink,
            monitor.as_mut().map(|m| (m, &bar_rows[..])),
        )?;

        let mut results = Vec::with_capacity(np);
        let mut spectra = Vec::with_capacity(np);
        for (p, acc) in positions.iter().zip(&comfort) {
            let c = acc.finish()?;
            if let (Some(psd), Some(psd_wb)) = (&c.psd, &c.psd_wb) {
                spectra.push(PositionSpectrum {
                    position: p.name.clone(),
                    frequency_hz: psd.frequency_hz.clone(),
                    psd: psd.density.clone(),
                    psd_wb: psd_wb.density.clone(),
                });
            }
            results.push(PositionResult {
                name: p.name.clone(),
                x_m: p.x_m,
                comfort: c,
            });
        }
        let nonlinear = match &stepper {
            Stepper::Nonlinear { ws, .. } => Some(ws.stats()),
            _ => None,
        };
        sink.finish(&RunSummary { spectra })?;
        let bars = monitor.and_then(|m| m.result());
        Ok(RunResult {
            vehicle: info.vehicle,
            variant: info.variant,
            track: info.track,
            seed: options.seed,
            speed_kmh: options.speed_kmh,
            duration_s: info.duration_s,
            sample_rate_hz: fs,
            integrator: info.integrator,
            settle_s: n_settle as f64 * dt,
            carbody_first_bending_hz: self.vehicle.carbody_first_bending_hz(),
            stepper: self.stepper().cloned(),
            positions: results,
            bars,
            nonlinear,
        })
    }

    /// Static equilibrium on the initial elevations, internal states relaxed (zero if the
    /// static stiffness is singular).
    fn static_equilibrium(&self, eta: &[f64]) -> DVector<f64> {
        let sys = self.vehicle.system();
        sys.static_equilibrium(eta)
            .map(|(q, _)| q)
            .unwrap_or_else(|| DVector::zeros(sys.dof()))
    }
}

/// The sample rate a vehicle needs: twice its highest retained natural frequency, and at least
/// [`MIN_SAMPLE_RATE_HZ`].
pub fn required_sample_rate(vehicle: &VehicleModel) -> f64 {
    (2.0 * vehicle.max_frequency_hz()).max(MIN_SAMPLE_RATE_HZ)
}

/// The slowest decay time constant `1/min|Re λ|` of the state matrix, s.
fn slowest_time_constant(ss: &StateSpace) -> f64 {
    let eig = ss.a.clone().complex_eigenvalues();
    let slowest = eig
        .iter()
        .map(|l| -l.re)
        .filter(|r| *r > 1e-9)
        .fold(f64::INFINITY, f64::min);
    if slowest.is_finite() {
        1.0 / slowest
    } else {
        1.0
    }
}

/// Refuses, before running, a run whose comfort statistics would not fit in memory. The track
/// is streamed in blocks (`track::stream`) and takes the same memory whatever the duration; what
/// still grows is the list of 5-s block rms values per comfort position (8 bytes each).
fn check_run_memory(duration_s: f64, positions: usize) -> Result<()> {
    let bytes = (duration_s / 5.0).ceil() * positions.max(1) as f64 * 8.0;
    if bytes > MAX_COMFORT_BYTES {
        return Err(Invalid::option(
            "duration_s",
            duration_s,
            format!(
                "needs about {:.1} GiB for the 5-s comfort blocks, more than the {:.0} GiB allowed: shorten the run",
                bytes / 1024f64.powi(3),
                MAX_COMFORT_BYTES / 1024f64.powi(3)
            ),
        )
        .into());
    }
    Ok(())
}
