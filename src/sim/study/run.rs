//! Running a study: each parameter set's model built once per variant, its speeds (and seeds)
//! run on it, in parallel over (set, variant); results kept by run index, so the output does
//! not depend on the thread count or the shard split.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::answer::{Answer, StudyPosition, StudyRun, answers};
use super::plan::{ParamKind, StudyOptions, StudyParam, StudyPlan, sets};
use super::{MAX_RUNS, MAX_SETS};
use crate::error::{Invalid, Result};
use crate::linear::spectrum::SpectralGrid;
use crate::model::VehicleFile;
use crate::model::paths::Setting;
use crate::sim::run::{RunOptions, Simulator};
use crate::sim::spectral::spectral_run;
use crate::sim::sweep::{BASE, Method, Shard, SweepInputs, variant_list};
use crate::track::TrackModel;

/// A study's output (or one shard's).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StudyOutput {
    /// Always `study` (tells a study's output from a sweep's).
    pub kind: String,
    /// The definition.
    pub plan: StudyPlan,
    /// The shard this output covers (None: the whole study).
    pub shard: Option<Shard>,
    /// Runs in the full list.
    pub total_runs: usize,
    /// Every set's parameter values, in the plan's parameter order.
    pub sets: Vec<Vec<f64>>,
    /// The runs, in run order.
    pub runs: Vec<StudyRun>,
    /// Runs that failed.
    pub failed_runs: usize,
    /// The answers (whole studies only; empty for a shard).
    pub answers: Vec<Answer>,
    /// SHA-256 of the results (`merge` recomputes it).
    #[serde(default)]
    pub results_sha256: String,
}

/// Everything a study needs, loaded and validated.
pub struct Study {
    plan: StudyPlan,
    sets: Vec<Vec<f64>>,
    paths: Vec<String>,
    settings: Vec<Setting>,
    file: VehicleFile,
    track: TrackModel,
}

impl Study {
    /// Loads the vehicle's variants and checks the options: every parameter's path must be a
    /// parameter of at least one variant, the numbers of sets and runs within their limits.
    pub fn new(
        vehicle_path: &std::path::Path,
        track: TrackModel,
        o: StudyOptions,
    ) -> Result<Study> {
        let variants = variant_list(vehicle_path, &o.variants)?;
        let asked: Vec<Option<&str>> = variants
            .iter()
            .map(|n| (n != BASE).then_some(n.as_str()))
            .collect();
        let paths = check_options(&o)?;
        let file = VehicleFile::read(vehicle_path, &asked)?;
        file.check_settings(&asked, &o.settings)?;
        let probes: Vec<Setting> = paths.iter().map(|p| Setting::new(p, 0.0)).collect();
        file.check_settings(&asked, &probes)?;
        let method_time = o.method == Method::Time;
        let (set_count, oat_sets) = set_counts(&o)?;
        let parameters = study_parameters(&o);
        let mut plan = StudyPlan {
            vehicle: vehicle_path
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default(),
            track: track.name().to_string(),
            speeds_kmh: o.speeds_kmh,
            variants,
            method: o.method,
            seeds: if method_time { o.seeds } else { Vec::new() },
            duration_s: method_time.then_some(o.duration_s),
            sample_rate_hz: method_time.then_some(o.sample_rate_hz),
            parameters,
            samples: if o.sampled.is_empty() { 0 } else { o.samples },
            design: o.design.name().to_string(),
            sobol: o.sobol,
            seed: o.seed,
            settings: o.settings.iter().map(ToString::to_string).collect(),
            sets: set_count,
            oat_sets,
            inputs: SweepInputs {
                vehicle_sha256: crate::sim::fingerprint::sha256_hex(file.text().as_bytes()),
                track_sha256: crate::sim::fingerprint::track_hash(&track),
                options_sha256: String::new(),
            },
        };
        if plan.total_runs() > MAX_RUNS {
            return Err(Invalid::option(
                "samples",
                plan.samples,
                format!(
                    "the study would make {} runs, more than {MAX_RUNS}",
                    plan.total_runs()
                ),
            )
            .into());
        }
        plan.inputs.options_sha256 = options_hash(&plan);
        let sets = sets(&plan)?;
        Ok(Study {
            plan,
            sets,
            paths,
            settings: o.settings,
            file,
            track,
        })
    }

    /// The plan.
    pub fn plan(&self) -> &StudyPlan {
        &self.plan
    }

    /// Every set's parameter values.
    pub fn sets(&self) -> &[Vec<f64>] {
        &self.sets
    }

    /// Runs `shard` of the study (all of it for `None`), calling `progress` after each run.
    pub fn run(&self, shard: Option<Shard>, progress: &(dyn Fn() + Sync)) -> Result<StudyOutput> {
        let total = self.plan.total_runs();
        let range = shard.map_or(0..total, |s| s.range(total));
        let per_variant = self.plan.speeds_kmh.len() * self.plan.seeds.len().max(1);
        // Jobs: one (set, variant) model each, with the run indices of the range it covers.
        let first_job = range.start / per_variant;
        let end_job = range.end.div_ceil(per_variant);
        let jobs: Vec<Vec<StudyRun>> = (first_job..end_job)
            .into_par_iter()
            .map(|job| {
                let runs: Vec<usize> = (job * per_variant..(job + 1) * per_variant)
                    .filter(|i| range.contains(i))
                    .collect();
                self.job(&runs, progress)
            })
            .collect();
        let runs: Vec<StudyRun> = jobs.into_iter().flatten().collect();
        let failed_runs = runs.iter().filter(|r| r.error.is_some()).count();
        let answers = if shard.is_none() {
            answers(&self.plan, &self.sets, &runs)?
        } else {
            Vec::new()
        };
        Ok(sealed(StudyOutput {
            kind: "study".into(),
            plan: self.plan.clone(),
            shard,
            total_runs: total,
            sets: self.sets.clone(),
            runs,
            failed_runs,
            answers,
            results_sha256: String::new(),
        }))
    }

    /// The runs `indices` (one set and variant): the model built once, then each speed and
    /// seed. A model the set makes invalid, or a numerical failure, fails these runs only.
    fn job(&self, indices: &[usize], progress: &(dyn Fn() + Sync)) -> Vec<StudyRun> {
        let Some(&first) = indices.first() else {
            return Vec::new();
        };
        let (set, variant, _, _) = self.plan.key(first);
        let name = &self.plan.variants[variant];
        let mut settings = self.settings.clone();
        settings.extend(
            self.paths
                .iter()
                .zip(&self.sets[set])
                .map(|(p, v)| Setting::new(p, *v)),
        );
        let model = self
            .file
            .model((name != BASE).then_some(name.as_str()), &settings);
        let simulator = match (&model, self.plan.method) {
            (Ok(m), Method::Time) => Some(Simulator::new(
                m,
                self.plan.sample_rate_hz.unwrap_or_default(),
                crate::integrate::IntegratorKind::Exact,
            )),
            _ => None,
        };
        let mut out = Vec::with_capacity(indices.len());
        for &i in indices {
            let (_, _, speed, seed) = self.plan.key(i);
            let speed_kmh = self.plan.speeds_kmh[speed];
            let seed = self.plan.seeds.get(seed).copied();
            // Every failure belongs to the draw (the file itself was validated): the study
            // goes on and counts it.
            let result = match (&model, &simulator) {
                (Err(e), _) | (Ok(_), Some(Err(e))) => Err(e.to_string()),
                (Ok(m), Some(Ok(sim))) => self
                    .time_run(sim, speed_kmh, seed.unwrap_or(0))
                    .map(|p| (m, p))
                    .map_err(|e| e.to_string()),
                (Ok(m), None) => spectral_run(m, &self.track, speed_kmh, &SpectralGrid::default())
                    .map(|r| (m, r.positions))
                    .map_err(|e| e.to_string()),
            };
            let run = match result {
                Ok((m, positions)) => StudyRun {
                    run: i,
                    set,
                    variant: name.clone(),
                    speed_kmh,
                    seed,
                    carbody_first_bending_hz: m.carbody_first_bending_hz(),
                    positions: positions
                        .into_iter()
                        .map(|p| StudyPosition {
                            name: p.name,
                            n_mvz: p.comfort.n_mvz,
                            rms_wb_m_s2: p.comfort.rms_wb_m_s2,
                            wz: p.comfort.wz,
                            a_w_iso: p.comfort.a_w_iso,
                        })
                        .collect(),
                    error: None,
                },
                Err(why) => StudyRun {
                    run: i,
                    set,
                    variant: name.clone(),
                    speed_kmh,
                    seed,
                    carbody_first_bending_hz: None,
                    positions: Vec::new(),
                    error: Some(why),
                },
            };
            out.push(run);
            progress();
        }
        out
    }

    fn time_run(
        &self,
        sim: &Simulator<'_>,
        speed_kmh: f64,
        seed: u64,
    ) -> Result<Vec<crate::sim::run::PositionResult>> {
        let options = RunOptions {
            speed_kmh,
            duration_s: self.plan.duration_s.unwrap_or_default(),
            sample_rate_hz: self.plan.sample_rate_hz.unwrap_or_default(),
            seed,
            integrator: crate::integrate::IntegratorKind::Exact,
            settle_s: None,
        };
        sim.run(&self.track, &options, &mut crate::sim::trace::NullSink)
            .map(|r| r.positions)
    }
}

/// The options' own rules (before any file is read); returns the parameters' paths.
fn check_options(o: &StudyOptions) -> Result<Vec<String>> {
    if o.speeds_kmh.is_empty() {
        return Err(Invalid::option("speeds_kmh", "", "must give at least one speed").into());
    }
    if o.grid.is_empty() && o.sampled.is_empty() {
        return Err(
            Invalid::option("param", "none", "give at least one --param or --sample").into(),
        );
    }
    if o.sobol && (o.sampled.is_empty() || !o.grid.is_empty()) {
        return Err(Invalid::option(
            "sobol",
            true,
            "Sobol' indices need sampled parameters and no grid",
        )
        .into());
    }
    if !o.sampled.is_empty() && !(1..=MAX_SETS).contains(&o.samples) {
        return Err(
            Invalid::option("samples", o.samples, format!("must be 1 to {MAX_SETS}")).into(),
        );
    }
    let mut paths: Vec<String> = o.grid.iter().map(|g| g.path.clone()).collect();
    paths.extend(o.sampled.iter().map(|s| s.path.clone()));
    if let Some((i, p)) = paths
        .iter()
        .enumerate()
        .find(|(i, p)| paths[..*i].contains(p))
    {
        return Err(
            Invalid::option("param", p, format!("is given twice (parameter {})", i + 1)).into(),
        );
    }
    if let Some(s) = o.settings.iter().find(|s| paths.contains(&s.path)) {
        return Err(Invalid::option("set", s, "is also a study parameter").into());
    }
    if o.method == Method::Time {
        RunOptions {
            speed_kmh: o.speeds_kmh[0],
            duration_s: o.duration_s,
            sample_rate_hz: o.sample_rate_hz,
            seed: o.seeds.first().copied().unwrap_or(0),
            integrator: crate::integrate::IntegratorKind::Exact,
            settle_s: None,
        }
        .validate()?;
        if o.seeds.is_empty() {
            return Err(Invalid::option("seeds", 0, "must be ≥ 1").into());
        }
    }
    Ok(paths)
}

/// The numbers of parameter sets and of one-at-a-time sets.
fn set_counts(o: &StudyOptions) -> Result<(usize, usize)> {
    let sampled_n = if o.sampled.is_empty() {
        1
    } else if o.sobol {
        crate::study::saltelli::rows(o.samples, o.sampled.len())
    } else {
        o.samples
    };
    let grid_n = o
        .grid
        .iter()
        .try_fold(1usize, |n, g| n.checked_mul(g.values.len()));
    let set_count = grid_n
        .and_then(|g| g.checked_mul(sampled_n))
        .filter(|n| *n <= MAX_SETS);
    let Some(set_count) = set_count else {
        return Err(Invalid::option(
            "samples",
            o.samples,
            format!("the grid × draws exceed {MAX_SETS} parameter sets"),
        )
        .into());
    };
    let oat_sets = if o.grid.is_empty() {
        1 + 2 * o.sampled.len()
    } else {
        0
    };
    Ok((set_count, oat_sets))
}

/// The plan's record of the parameters: grid ones, then sampled ones.
fn study_parameters(o: &StudyOptions) -> Vec<StudyParam> {
    let mut parameters: Vec<StudyParam> = o
        .grid
        .iter()
        .map(|g| StudyParam {
            path: g.path.clone(),
            kind: ParamKind::Grid,
            values: g.values.clone(),
            distribution: None,
        })
        .collect();
    parameters.extend(o.sampled.iter().map(|s| StudyParam {
        path: s.path.clone(),
        kind: ParamKind::Sampled,
        values: Vec::new(),
        distribution: Some(s.text.clone()),
    }));
    parameters
}

/// SHA-256 of the options that determine a study's runs.
pub fn options_hash(plan: &StudyPlan) -> String {
    let mut p = plan.clone();
    p.inputs.options_sha256 = String::new();
    let text = serde_json::to_string(&p).unwrap_or_default();
    crate::sim::fingerprint::sha256_hex(text.as_bytes())
}

/// SHA-256 of an output's results (shard, total, sets, runs).
pub fn results_hash(out: &StudyOutput) -> String {
    let v = serde_json::json!({
        "shard": out.shard,
        "total_runs": out.total_runs,
        "sets": out.sets,
        "runs": out.runs,
    });
    crate::sim::fingerprint::sha256_hex(v.to_string().as_bytes())
}

/// `out` with its [`results_hash`] filled in.
pub fn sealed(mut out: StudyOutput) -> StudyOutput {
    out.results_sha256 = results_hash(&out);
    out
}
