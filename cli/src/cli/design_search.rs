//! `railride design-bars --minimise INDEX --speeds A:B:STEP`: the bar diameter that minimises a
//! comfort index over a speed range (`railride::sim::design`).

use railride::io::plot::{Panel, Series, plot_panels};
use railride::model::VehicleModel;
use railride::model::design::design_params;
use railride::sim::design::{
    DesignProblem, DesignResult, Index, Layout, Objective, layouts, parse_diameters,
};
use railride::sim::sweep::parse_speeds;
use railride::track::TrackModel;
use railride::{Invalid, Result};

use super::design_bars::Args;
use super::{DEFAULT_TRACK, Out, emit, emit_json, resolve_data_file};

/// Runs the design over the speed range.
pub fn run(args: &Args, json: bool, out: Out<'_>) -> Result<()> {
    if let Some(f) = args.target_frequency {
        return Err(Invalid::option(
            "--target-frequency",
            f,
            "give --target-frequency or --minimise, not both",
        )
        .into());
    }
    let index = Index::parse(args.minimise.as_deref().unwrap_or("n_mvz"))?;
    let objective = Objective::parse(&args.objective)?;
    let speeds_kmh = parse_speeds(&args.speeds)?;
    let (variant, text, mut params) = design_params(
        &args.vehicle,
        args.variant.as_deref(),
        &args.settings.settings()?,
    )?;
    let name = args
        .vehicle
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let Some(bars) = params.bars.as_mut() else {
        return Err(Invalid::option("variant", &variant, "has no bars to design").into());
    };
    bars.target_bending_hz = None;
    if let Some(t) = args.wall_thickness {
        if !(t.is_finite() && t > 0.0) {
            return Err(Invalid::option("wall_thickness_m", t, "must be > 0 m").into());
        }
        bars.section.wall_thickness_m = Some(t);
    }
    let min_d = bars.section.min_diameter_m();
    let file_bars = bars.clone();
    let diameters_m = match &args.diameters {
        Some(d) => parse_diameters(d)?,
        None => parse_diameters(&format!("{}:0.3:0.005", min_d.max(0.0) + 0.005))?,
    };
    if let Some(t) = bars.section.wall_thickness_m
        && diameters_m[0] <= 2.0 * t
    {
        return Err(Invalid::option(
            "wall_thickness_m",
            t,
            format!(
                "the wall is thicker than the radius of the smallest diameter {} m of --diameters (must be < {} m)",
                diameters_m[0],
                diameters_m[0] / 2.0
            ),
        )
        .into());
    }
    if let Some(m) = args.max_added_mass_kg
        && !(m.is_finite() && m > 0.0)
    {
        return Err(Invalid::option("max_added_mass_kg", m, "must be > 0 kg").into());
    }
    if !(args.confirm_duration.is_finite() && args.confirm_duration >= 10.0) {
        return Err(Invalid::option(
            "--confirm-duration",
            args.confirm_duration,
            "must be ≥ 10 s (two EN 12299 5-s windows)",
        )
        .into());
    }
    let position = params
        .positions
        .iter()
        .position(|p| p.name == args.position)
        .ok_or_else(|| {
            let names: Vec<_> = params.positions.iter().map(|p| p.name.as_str()).collect();
            Invalid::option(
                "position",
                &args.position,
                format!(
                    "is not a comfort position of the vehicle ({})",
                    names.join(", ")
                ),
            )
        })?;
    let track_path = resolve_data_file(args.track.as_deref(), DEFAULT_TRACK);
    let track = TrackModel::load(&track_path)?;
    if let Some(dir) = &args.plot
        && !dir.is_dir()
    {
        return Err(Invalid::option(
            "--plot",
            dir.display(),
            "must be an existing folder (the plots are written into it)",
        )
        .into());
    }
    // The plots' files in the folder: new paths or regular files, not an input.
    let plot_files = args.plot.as_ref().map(|d| PLOT_FILES.map(|f| d.join(f)));
    let [objective_plot, pareto_plot] = match &plot_files {
        Some([a, b]) => [Some(a.as_path()), Some(b.as_path())],
        None => [None, None],
    };
    super::check_paths(
        &[("--plot", objective_plot), ("--plot", pareto_plot)],
        &[
            super::vehicle_files(&args.vehicle),
            vec![track_path.clone()],
        ]
        .concat(),
    )?;
    let layouts = layouts(
        &params,
        &file_bars,
        args.anchors.as_deref(),
        args.offset.as_deref(),
    )?;
    let mut bare = params.clone();
    bare.bars = None;
    let base = VehicleModel::from_params(bare, name.clone(), "base", &args.vehicle, text.clone())?;
    let problem = DesignProblem {
        params,
        name: name.clone(),
        variant: variant.clone(),
        path: args.vehicle.clone(),
        text,
        base,
        position,
        index,
        objective,
        speeds_kmh,
        diameters_m,
        layouts,
        max_added_mass_kg: args.max_added_mass_kg,
        confirm_duration_s: args.confirm_duration,
        seed: args.seed,
    };
    let jobs = super::sweep::check_jobs(args.jobs)?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .map_err(|e| Invalid::option("--jobs", jobs, format!("cannot start the threads: {e}")))?;
    let r = pool.install(|| problem.solve(&track))?;
    if let Some(dir) = &args.plot {
        plots(dir, &problem, &r)?;
    }
    if json {
        return emit_json(
            out,
            &serde_json::json!({
                "vehicle": name,
                "variant": variant,
                "track": track.name(),
                "position": args.position,
                "index": index,
                "objective": objective,
                "speeds_kmh": problem.speeds_kmh,
                "max_added_mass_kg": args.max_added_mass_kg,
                "result": r,
            }),
        );
    }
    emit(out, &text_report(&name, &variant, &track, &problem, &r))
}

fn layout_text(l: &Option<Layout>) -> String {
    l.map(|l| {
        format!(
            "anchors {:.3}–{:.3} m (bar length {:.3} m), offset {:.3} m",
            l.x1_m,
            l.x2_m,
            l.x2_m - l.x1_m,
            l.offset_m
        )
    })
    .unwrap_or_default()
}

fn label(i: Index) -> &'static str {
    match i {
        Index::NMvz => "N_MV^Z",
        Index::Wz => "Wz",
        Index::AwIso => "a_w ISO",
    }
}

fn text_report(
    name: &str,
    variant: &str,
    track: &TrackModel,
    p: &DesignProblem,
    r: &DesignResult,
) -> String {
    let l = label(p.index);
    let b = &r.best;
    let carbody_kg = railride::model::design::carbody_mass_kg(&p.params).unwrap_or(f64::NAN);
    let mut s = format!(
        "{name}, bars of variant {variant} on {}: {l} at {} minimised ({:?} over {} speeds), {} spectral evaluations\n",
        track.name(),
        p.params.positions[p.position].name,
        p.objective,
        p.speeds_kmh.len(),
        r.evaluations
    );
    s.push_str(&format!(
        "  design: diameter {:.2} mm{}, bars' mass {:.1} kg ({:.2} % of the vehicle's carbody), first bending {}\n",
        b.diameter_m * 1e3,
        p.params
            .bars
            .as_ref()
            .and_then(|x| x.section.wall_thickness_m)
            .map(|t| format!(" (tube, wall {:.1} mm)", t * 1e3))
            .unwrap_or_default(),
        b.added_mass_kg,
        100.0 * b.added_mass_kg / carbody_kg,
        b.first_bending_hz
            .map(|f| format!("{f:.3} Hz"))
            .unwrap_or_else(|| "-".into())
    ));
    s.push_str(&format!(
        "  layout: {}{}\n",
        layout_text(&b.layout),
        if p.layouts.len() > 1 {
            format!(" (best of {} layouts)", p.layouts.len())
        } else {
            String::new()
        }
    ));
    s.push_str(&format!(
        "  objective {:.4} (spectral), {:.4} (time domain, a_P95 as rms), base coach {:.4}\n",
        b.objective, r.confirmed_objective, r.base.objective
    ));
    s.push_str(&format!(
        "  {:>7} {:>9} {:>9} {:>9} {:>9} {:>11} {:>10} {:>10}\n",
        "km/h", "base", "design", "design TD", "EN TD", "F rms [N]", "σ pk[MPa]", "Euler mgn"
    ));
    for c in &r.confirmation {
        s.push_str(&format!(
            "  {:>7.1} {:>9.4} {:>9.4} {:>9.4} {:>9.4} {:>11} {:>10} {:>10}\n",
            c.speed_kmh,
            c.base_spectral,
            c.spectral,
            c.time_domain_rms_based,
            c.time_domain,
            c.bar_force_rms_n
                .map(|f| format!("{f:.4e}"))
                .unwrap_or_else(|| "-".into()),
            c.stress_peak_pa
                .map(|v| format!("{:.3}", v / 1e6))
                .unwrap_or_else(|| "-".into()),
            c.buckling_margin
                .map(|v| format!("{v:.1}"))
                .unwrap_or_else(|| "-".into()),
        ));
    }
    s.push_str("  (base, design: spectral; design TD: time domain with the spectral definition; EN TD: time domain per the standard)\n");
    s
}

/// The files `--plot DIR` writes into the folder.
const PLOT_FILES: [&str; 2] = ["objective-vs-diameter.svg", "pareto.svg"];

fn plots(dir: &std::path::Path, p: &DesignProblem, r: &DesignResult) -> Result<()> {
    let l = label(p.index);
    // The objective against the diameter at the chosen layout.
    let at_best: Vec<_> = r
        .grid
        .iter()
        .filter(|c| c.layout == r.best.layout)
        .collect();
    let series = |label: &str, pts: Vec<(f64, f64)>| Series {
        label: label.to_string(),
        points: pts,
    };
    plot_panels(
        &dir.join(PLOT_FILES[0]),
        &format!(
            "{} ({}): {l} objective against bar diameter",
            p.name, p.variant
        ),
        "bar diameter (mm)",
        &[Panel {
            title: format!(
                "{} ({}), {:?} over {} speeds, {}",
                p.name,
                p.variant,
                p.objective,
                p.speeds_kmh.len(),
                layout_text(&r.best.layout)
            ),
            y_label: l.to_string(),
            series: vec![
                series(
                    "bars",
                    at_best
                        .iter()
                        .map(|c| (c.diameter_m * 1e3, c.objective))
                        .collect(),
                ),
                series(
                    "base (no bars)",
                    at_best
                        .iter()
                        .map(|c| (c.diameter_m * 1e3, r.base.objective))
                        .collect(),
                ),
            ],
        }],
    )?;
    plot_panels(
        &dir.join(PLOT_FILES[1]),
        &format!(
            "{} ({}): Pareto front, {l} against added mass",
            p.name, p.variant
        ),
        "bars' mass (kg)",
        &[Panel {
            title: format!("{} ({}): no design lighter and better", p.name, p.variant),
            y_label: l.to_string(),
            series: vec![
                series(
                    "all grid designs",
                    r.grid
                        .iter()
                        .map(|c| (c.added_mass_kg, c.objective))
                        .collect(),
                ),
                series(
                    "Pareto front",
                    r.pareto
                        .iter()
                        .map(|c| (c.added_mass_kg, c.objective))
                        .collect(),
                ),
            ],
        }],
    )
}
