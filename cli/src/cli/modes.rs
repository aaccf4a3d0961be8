//! `railride modes`.

use std::path::PathBuf;

use railride::api::Vehicle;
use railride::io::atomic::AtomicFile;
use railride::io::plot::{ModeShape, plot_mode_shapes};
use railride::model::VehicleModel;
use railride::model::assembly::CarbodyRep;
use railride::model::damping::{DampingSources, SystemDampingReport};
use railride::{Invalid, Result};
use serde_json::json;

use super::{Out, emit, emit_json, output_option};

/// Options of `railride modes`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Vehicle file.
    pub vehicle: PathBuf,
    /// Variant name (default: the base vehicle).
    #[arg(long)]
    pub variant: Option<String>,
    #[command(flatten)]
    pub settings: super::settings::SetArgs,
    /// Plot the shapes of the carbody modes along the carbody (anchors and supports marked)
    /// to this SVG file.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Most modes plotted (the lowest carbody modes: bounce, pitch, bending).
    #[arg(long, default_value_t = 6)]
    pub plot_modes: usize,
}

/// Points along the carbody of a plotted mode shape.
const SHAPE_POINTS: usize = 121;

/// `--plot`: the lowest carbody modes' shapes along the carbody.
fn plot(path: &std::path::Path, args: &Args, vehicle: &Vehicle) -> Result<()> {
    if args.plot_modes == 0 {
        return Err(Invalid::option("--plot-modes", 0, "must be ≥ 1").into());
    }
    let l = vehicle.model().length_m();
    let xs: Vec<f64> = (0..SHAPE_POINTS)
        .map(|i| l * i as f64 / (SHAPE_POINTS - 1) as f64)
        .collect();
    let mut shapes = Vec::new();
    for (i, m) in vehicle.modes().iter().enumerate() {
        if !m.label.starts_with("carbody") || shapes.len() == args.plot_modes {
            continue;
        }
        let w = vehicle.mode_shape(i, &xs)?;
        shapes.push(ModeShape {
            title: format!(
                "{:.2} Hz  {}  (ζ {:.1} %)",
                m.frequency_hz,
                m.label,
                100.0 * m.damping_ratio
            ),
            points: xs.iter().copied().zip(w).collect(),
        });
    }
    let title = format!(
        "{} ({}): carbody mode shapes (▲ bar anchors, ■ supports)",
        vehicle.model().name(),
        vehicle.model().variant()
    );
    plot_mode_shapes(
        path,
        &title,
        &shapes,
        &vehicle.bar_anchors_m(),
        &vehicle.supports_m(),
    )
}

/// The bars' stiffness chain and anchorage terms (`null` without bars).
pub fn bars_json(model: &VehicleModel) -> serde_json::Value {
    match model.bars() {
        None => serde_json::Value::Null,
        Some(b) => json!({
            "count": b.count,
            "effective_stiffness_n_m": b.effective_stiffness_n_m,
            "anchor_stiffness_n_m": if b.anchor_stiffness_n_m.is_finite() { Some(b.anchor_stiffness_n_m) } else { None },
            "anchorage": b.anchorage,
        }),
    }
}

/// What the FE import kept (`null` unless the carbody is imported).
fn fe_json(model: &VehicleModel) -> serde_json::Value {
    match model.carbody() {
        CarbodyRep::Imported(c) => json!({
            "mass_from_rigid_modes_kg": c.file_mass_kg,
            "elastic_modes_kept": c.elastic_kept,
            "elastic_modes_residual": c.elastic_residual,
            "modes_not_moving_the_line": c.uncoupled,
            "residual_flexibility_rad_n_m": c.residual_flexibility_rad_n_m,
        }),
        _ => serde_json::Value::Null,
    }
}

fn sources_json(s: &DampingSources) -> serde_json::Value {
    json!({
        "carbody_structural": s.carbody_structural,
        "carbody_loss_factors": s.carbody_loss_factors,
        "dampers": s.dampers,
        "loss_factors": s.loss_factors,
    })
}

/// System-mode damping per undamped mode: the ratio each source contributes in the model as
/// run (`sources`, with `system` the modal damping added), the elements' shares as modelled
/// before the policy (`elements_modelled`), and the measured ratio of a named mode.
fn system_damping_json(r: &SystemDampingReport) -> serde_json::Value {
    let modes: Vec<_> = r
        .modes
        .iter()
        .map(|m| {
            let mut sources = sources_json(&m.counted);
            sources["system"] = m.system.into();
            json!({
                "index": m.index,
                "frequency_hz": m.frequency_hz,
                "label": m.label,
                "order": m.order,
                "carbody_motion": if m.symmetric { "symmetric" } else { "antisymmetric" },
                "measured_ratio": m.measured_ratio,
                "sources": sources,
                "total": m.total(),
                "elements_modelled": sources_json(&m.modelled),
            })
        })
        .collect();
    json!({
        "elements": r.elements.map(|e| e.name()),
        "default": r.default,
        "modes": modes,
    })
}

/// The per-source table of the human output.
fn system_damping_text(r: &SystemDampingReport) -> String {
    // Percent, with the rounding residue of a removed share shown as 0.
    let pc = |v: f64| if v.abs() < 1e-12 { 0.0 } else { 100.0 * v };
    let mut text = format!(
        "system-mode damping (elements: {}, default {:.3} %), per undamped mode, %:\n",
        r.elements.map_or("none to reconcile", |e| e.name()),
        100.0 * r.default
    );
    text.push_str(&format!(
        "{:>4}  {:>12}  {:>9}  {:>9}  {:>9}  {:>9}  {:>9}  {:>9}  {:>9}  {:>4}  {}\n",
        "#",
        "frequency_Hz",
        "measured",
        "carbody",
        "bars_eta",
        "dampers",
        "loss_fac",
        "system",
        "total",
        "sym",
        "label"
    ));
    for m in &r.modes {
        let measured = m
            .measured_ratio
            .map_or("-".to_string(), |z| format!("{:.4}", 100.0 * z));
        text.push_str(&format!(
            "{:>4}  {:>12.4}  {:>9}  {:>9.4}  {:>9.4}  {:>9.4}  {:>9.4}  {:>9.4}  {:>9.4}  {:>4}  {}{}\n",
            m.index,
            m.frequency_hz,
            measured,
            pc(m.counted.carbody_structural),
            pc(m.counted.carbody_loss_factors),
            pc(m.counted.dampers),
            pc(m.counted.loss_factors),
            pc(m.system),
            pc(m.total()),
            if m.symmetric { "S" } else { "A" },
            m.label,
            if m.order > 1 {
                format!(" [{}]", m.order)
            } else {
                String::new()
            }
        ));
    }
    text
}

/// Runs the command.
pub fn run(args: &Args, json: bool, out: Out<'_>) -> Result<()> {
    super::check_paths(
        &[("--plot", args.plot.as_deref())],
        &super::vehicle_files(&args.vehicle),
    )?;
    if let Some(p) = &args.plot {
        drop(output_option(AtomicFile::create(p), "--plot")?);
    }
    let vehicle = Vehicle::load_set(
        &args.vehicle,
        args.variant.as_deref(),
        &args.settings.settings()?,
    )?;
    if let Some(p) = &args.plot {
        plot(p, args, &vehicle)?;
    }
    let model = vehicle.model();
    let first = model.carbody_first_bending_hz();
    if json {
        let modes: Vec<_> = model
            .modes()
            .iter()
            .map(|m| json!({"frequency_hz": m.frequency_hz, "damping_ratio": m.damping_ratio, "label": m.label}))
            .collect();
        let mut doc = json!({
            "vehicle": model.name(),
            "variant": model.variant(),
            "modes": modes,
            "carbody_first_bending_hz": first,
            "bars": bars_json(model),
            "fe_import": fe_json(model),
        });
        if let Some(note) = railride::sim::spectral::linear_part_note(model) {
            doc["nonlinear_note"] = note.into();
        }
        if let Some(report) = model.system_damping() {
            doc["system_damping"] = system_damping_json(report);
        }
        return emit_json(out, &doc);
    }
    let mut text = format!(
        "vehicle {} (variant {}): {} system modes\n",
        model.name(),
        model.variant(),
        model.modes().len()
    );
    text.push_str(&format!(
        "{:>4}  {:>12}  {:>10}  {:>6}  {}\n",
        "#", "frequency_Hz", "damping_%", "share", "label"
    ));
    for (i, m) in model.modes().iter().enumerate() {
        text.push_str(&format!(
            "{:>4}  {:>12.4}  {:>10.3}  {:>6.2}  {}\n",
            i + 1,
            m.frequency_hz,
            100.0 * m.damping_ratio,
            m.share,
            m.label
        ));
    }
    match first {
        Some(f) => text.push_str(&format!("carbody first bending (symmetric): {f:.4} Hz\n")),
        None => text.push_str("carbody first bending (symmetric): none (rigid carbody)\n"),
    }
    if let Some(note) = railride::sim::spectral::linear_part_note(model) {
        text.push_str(&format!("non-linear elements: {note}\n"));
    }
    if let Some(report) = model.system_damping() {
        text.push_str(&system_damping_text(report));
    }
    emit(out, &text)
}
