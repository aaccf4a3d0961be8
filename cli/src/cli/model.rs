//! `railride model`: the expanded model of a vehicle — bodies and their coordinates, every force
//! element with its type and parameters — as text, JSON, or (`--toml`) a vehicle file that
//! loads back to the same model.

use std::path::PathBuf;

use railride::Result;
use railride::model::VehicleModel;
use serde_json::json;

use super::{Out, emit, emit_json};

/// Options of `railride model`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Vehicle file.
    pub vehicle: PathBuf,
    /// Variant name (default: the base vehicle).
    #[arg(long)]
    pub variant: Option<String>,
    #[command(flatten)]
    pub settings: super::settings::SetArgs,
    /// Print the expanded model as a vehicle file (TOML) instead.
    #[arg(long)]
    pub toml: bool,
    /// List every numeric parameter's path (for --set, study and identify) with its value and
    /// unit instead.
    #[arg(long, conflicts_with = "toml")]
    pub params: bool,
}

/// Runs the command.
pub fn run(args: &Args, json: bool, out: Out<'_>) -> Result<()> {
    let settings = args.settings.settings()?;
    let model = VehicleModel::load_set(&args.vehicle, args.variant.as_deref(), &settings)?;
    if args.toml {
        let text =
            railride::model::expanded_toml(&args.vehicle, args.variant.as_deref(), &settings)?;
        return emit(out, &text);
    }
    if args.params {
        return parameters(args, &settings, json, out);
    }
    let sys = model.system();
    let labels = model.coordinate_labels();
    let coordinates: Vec<_> = sys
        .coordinates
        .iter()
        .zip(labels)
        .enumerate()
        .map(|(i, (c, l))| json!({"index": i, "coordinate": format!("{c:?}"), "class": l}))
        .collect();
    let ends = model.params().element_ends();
    let elements: Vec<_> = model
        .placed_elements()
        .iter()
        .map(|p| {
            let parameters: serde_json::Map<String, serde_json::Value> = p
                .element
                .parameters()
                .into_iter()
                .map(|(k, v)| (k.to_string(), json!(v)))
                .collect();
            let mut e = json!({
                "name": p.name,
                "type": p.element.type_name(),
                "parameters": parameters,
                "internal_states": p.element.internal_states(),
                "node_coordinates": p.element.node_coordinates(),
            });
            if let Some(l) = ends.iter().find(|l| l.name == p.name) {
                e["from"] = l.from.clone().into();
                e["to"] = l.to.clone().into();
                e["x_m"] = json!(l.x_m);
            }
            e
        })
        .collect();
    let nonlinear: Vec<_> = model.nonlinear().iter().map(|n| n.name.clone()).collect();
    if json {
        return emit_json(
            out,
            &json!({
                "vehicle": model.name(),
                "variant": model.variant(),
                "length_m": model.length_m(),
                "coordinates": coordinates,
                "internal_states": sys.internal_states(),
                "track_inputs": sys.wheelsets(),
                "elements": elements,
                "nonlinear": nonlinear,
            }),
        );
    }
    let mut text = format!(
        "vehicle {} (variant {}): carbody L = {} m, {} coordinates, {} internal states, {} track inputs\n",
        model.name(),
        model.variant(),
        model.length_m(),
        sys.dof(),
        sys.internal_states(),
        sys.wheelsets()
    );
    text.push_str("coordinates:\n");
    for (i, (c, l)) in sys.coordinates.iter().zip(labels).enumerate() {
        text.push_str(&format!("{i:>4}  {l:<34} {c:?}\n"));
    }
    text.push_str("force elements:\n");
    for e in &elements {
        let params: Vec<String> = e["parameters"]
            .as_object()
            .into_iter()
            .flatten()
            .map(|(k, v)| format!("{k} = {v}"))
            .collect();
        let ends = match (e.get("from"), e.get("to")) {
            (Some(f), Some(t)) => format!(
                "  {} → {}{}",
                f.as_str().unwrap_or(""),
                t.as_str().unwrap_or(""),
                e["x_m"]
                    .as_f64()
                    .map(|x| format!(" at x = {x} m"))
                    .unwrap_or_default()
            ),
            _ => String::new(),
        };
        text.push_str(&format!(
            "  {:<34} {:<15} {}{}\n",
            e["name"].as_str().unwrap_or(""),
            e["type"].as_str().unwrap_or(""),
            params.join(", "),
            ends
        ));
    }
    if !nonlinear.is_empty() {
        text.push_str(&format!("non-linear elements: {}\n", nonlinear.join(", ")));
    }
    emit(out, &text)
}

/// `--params`: every numeric parameter of the variant (with the settings applied).
fn parameters(
    args: &Args,
    settings: &[railride::model::paths::Setting],
    json: bool,
    out: Out<'_>,
) -> Result<()> {
    let (_, spec) = railride::model::read_spec(&args.vehicle)?;
    let source = args.vehicle.display().to_string();
    let variant = args.variant.as_deref();
    let list = if settings.is_empty() {
        railride::model::paths::parameters(&spec, variant, &source)?
    } else {
        let applied = railride::model::paths::apply(&spec, variant, settings, &source)?;
        railride::model::paths::parameters(&applied.spec, applied.variant.as_deref(), &source)?
    };
    if json {
        let rows: Vec<_> = list
            .iter()
            .map(|p| json!({"path": p.path, "value": p.value, "unit": p.unit}))
            .collect();
        return emit_json(
            out,
            &json!({"variant": variant.unwrap_or("base"), "parameters": rows}),
        );
    }
    let width = list.iter().map(|p| p.path.len()).max().unwrap_or(4);
    let mut text = String::new();
    for p in &list {
        text.push_str(&format!(
            "{:<width$}  {:>14}  {}\n",
            p.path, p.value, p.unit
        ));
    }
    emit(out, &text)
}
