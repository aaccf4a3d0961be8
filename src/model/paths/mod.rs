//! Parameter paths: every numeric parameter of a vehicle variant's expanded model by name, and
//! settings (`PATH=VALUE`) applied to it, validated exactly as the file is.
//!
//! A path names a key of the expanded vehicle file (the variant's overrides applied to the
//! base, [`expanded_spec`]): tables by their key, a list of named tables (`[[equipment]]`,
//! `[[position]]`) by the entry's `name`, other lists by index from 0 — `carbody.mass_kg`,
//! `bars.anchorage.fastener_pitch_m`, `equipment.converter.mount_tuned_hz`,
//! `carbody.modal_damping.2`. A template key sets every element the template makes
//! (`bogies.secondary_stiffness_n_m` both secondaries). Every force element, made by a template
//! or on the `[[element]]` list, has its own: `element.NAME.KEY` for each parameter its type
//! has (defaults included) and `element.NAME.x_m` for a list element's point; setting one
//! writes what a file would (a change by name on the list).
//!
//! Only keys the expanded file holds have paths: a key left at its default has none (write it
//! in the file to vary it). A setting is applied to the expanded file and the result resolved
//! like any file, so a value the file would refuse is refused, naming the path.

use crate::error::{Invalid, Result};
use crate::model::params::{VehicleParams, expanded_spec, resolve};
use crate::model::spec::VehicleSpec;

mod words;

use words::closest;
pub use words::unit_of;

/// `PATH=VALUE`: a parameter path and the value to give it.
#[derive(Debug, Clone, PartialEq)]
pub struct Setting {
    /// The parameter's path, e.g. `carbody.mass_kg`.
    pub path: String,
    /// Its value, in the unit of its key.
    pub value: f64,
}

impl Setting {
    /// A setting named `path` with `value`.
    pub fn new(path: impl Into<String>, value: f64) -> Setting {
        Setting {
            path: path.into(),
            value,
        }
    }

    /// Parses `PATH=VALUE` (`field` names where it came from in errors): a path of
    /// dot-separated keys and a finite number.
    pub fn parse(text: &str, field: &str) -> Result<Setting> {
        let bad = |rule: &str| Invalid::option(field.to_string(), text, rule.to_string());
        let Some((path, value)) = text.split_once('=') else {
            return Err(bad("must be PATH=VALUE, e.g. carbody.mass_kg=34000").into());
        };
        let path = path.trim();
        if path.is_empty() || path.split('.').any(str::is_empty) {
            return Err(bad("the path must be dot-separated keys, e.g. carbody.mass_kg").into());
        }
        match value.trim().parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(Setting::new(path, v)),
            _ => Err(bad("the value must be a finite number").into()),
        }
    }
}

impl std::fmt::Display for Setting {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}={}", self.path, self.value)
    }
}

/// A numeric parameter of a vehicle variant.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    /// Its path.
    pub path: String,
    /// Its value.
    pub value: f64,
    /// Its unit (from the key's suffix; empty: dimensionless).
    pub unit: &'static str,
    /// The key takes whole numbers only (a count).
    pub integer: bool,
}

/// Where a parameter lives in the expanded file.
#[derive(Debug, Clone)]
enum Place {
    /// A key of the file: its keys from the top (a list entry by index).
    Key(Vec<Step>),
    /// A force element's parameter (`key`) by the element's name.
    Element { name: String, key: String },
}

#[derive(Debug, Clone)]
enum Step {
    Key(String),
    Index(usize),
}

/// The numeric parameters of `variant` (`None`/`base`: the base vehicle) of `spec`, in file
/// order, then the force elements'.
pub fn parameters(
    spec: &VehicleSpec,
    variant: Option<&str>,
    source: &str,
) -> Result<Vec<Parameter>> {
    Ok(Expanded::of(spec, variant, source)?
        .listing
        .into_iter()
        .map(|(p, _)| p)
        .collect())
}

/// `spec`'s variant `variant` with `settings` applied: the expanded file and the variant to
/// load it with (a rigid-carbody switch stays a variant). Settings whose path this variant
/// has not are left out and returned (a sweep's `bars.*` settings do not apply to its `base`;
/// [`check_settings`] refuses a path no variant has).
pub fn apply(
    spec: &VehicleSpec,
    variant: Option<&str>,
    settings: &[Setting],
    source: &str,
) -> Result<Applied> {
    let e = Expanded::of(spec, variant, source)?;
    let mut value = match toml::Value::try_from(&e.spec) {
        Ok(toml::Value::Table(t)) => t,
        _ => return Err(unwritable(source)),
    };
    let mut fields = Vec::new();
    let mut skipped = Vec::new();
    for s in settings {
        if !s.value.is_finite() {
            return Err(
                Invalid::new(settings_source(source), &s.path, s.value, "must be finite").into(),
            );
        }
        let Some((param, place)) = e.listing.iter().find(|(p, _)| p.path == s.path) else {
            skipped.push(s.clone());
            continue;
        };
        let number = if param.integer {
            if s.value.fract() != 0.0 || s.value.abs() > 2f64.powi(53) {
                return Err(Invalid::new(
                    settings_source(source),
                    &s.path,
                    s.value,
                    "must be a whole number (the key is a count)",
                )
                .into());
            }
            toml::Value::Integer(s.value as i64)
        } else {
            toml::Value::Float(s.value)
        };
        fields.push((set(&mut value, place, number), s.path.clone()));
    }
    let spec: VehicleSpec =
        serde_path_to_error::deserialize(toml::Value::Table(value)).map_err(|err| {
            Invalid::new(
                settings_source(source),
                err.path().to_string(),
                "the settings",
                format!("do not make a vehicle file: {}", err.inner()),
            )
        })?;
    Ok(Applied {
        spec,
        variant: e.rigid,
        fields,
        skipped,
    })
}

/// Refuses a setting whose path none of `variants` of `spec` has, naming the closest paths.
pub fn check_settings(
    spec: &VehicleSpec,
    variants: &[Option<&str>],
    settings: &[Setting],
    source: &str,
) -> Result<()> {
    if settings.is_empty() {
        return Ok(());
    }
    let mut known: Vec<String> = Vec::new();
    for v in variants {
        for p in parameters(spec, *v, source)? {
            if !known.contains(&p.path) {
                known.push(p.path);
            }
        }
    }
    for (i, s) in settings.iter().enumerate() {
        if let Some(j) = settings[..i].iter().position(|t| t.path == s.path) {
            return Err(Invalid::new(
                settings_source(source),
                &s.path,
                s.value,
                format!("is set twice (settings {} and {})", j + 1, i + 1),
            )
            .into());
        }
        if !known.contains(&s.path) {
            let close = closest(&s.path, &known, 3);
            return Err(Invalid::new(
                settings_source(source),
                &s.path,
                s.value,
                format!(
                    "names no numeric parameter of the vehicle (`railride model VEHICLE --params` lists them); closest: {}",
                    close.join(", ")
                ),
            )
            .into());
        }
    }
    Ok(())
}

/// `resolve` of `variant` with `settings` applied (those the variant has); an error a setting
/// caused names the setting's path.
pub fn resolve_with(
    spec: &VehicleSpec,
    variant: Option<&str>,
    settings: &[Setting],
    source: &str,
) -> Result<VehicleParams> {
    if settings.is_empty() {
        return resolve(spec, variant, source);
    }
    let applied = apply(spec, variant, settings, source)?;
    resolve(&applied.spec, applied.variant.as_deref(), source).map_err(|mut err| {
        if let Some(inv) = err.invalid_mut()
            && let Some((field, path)) = applied.fields.iter().find(|(f, _)| {
                inv.field == *f
                    || inv.field.starts_with(&format!("{f}."))
                    || inv.field.starts_with(&format!("{f}["))
            })
        {
            inv.field = format!("{path}{}", &inv.field[field.len()..]);
            inv.source = settings_source(source);
        }
        err
    })
}

/// A variant's expanded file with settings applied ([`apply`]).
#[derive(Debug, Clone)]
pub struct Applied {
    /// The expanded vehicle file.
    pub spec: VehicleSpec,
    /// The variant to load it with (a rigid-carbody switch), else `None`.
    pub variant: Option<String>,
    /// Each applied setting's field as the file's errors name it, and its path.
    pub fields: Vec<(String, String)>,
    /// The settings whose path the variant has not.
    pub skipped: Vec<Setting>,
}

/// The expanded file of one variant and its parameters with where each lives.
struct Expanded {
    spec: VehicleSpec,
    rigid: Option<String>,
    listing: Vec<(Parameter, Place)>,
}

impl Expanded {
    fn of(spec: &VehicleSpec, variant: Option<&str>, source: &str) -> Result<Expanded> {
        let expanded = expanded_spec(spec, variant, source)?;
        let rigid = expanded.variant.first().map(|v| v.name.clone());
        let params = resolve(&expanded, rigid.as_deref(), source)?;
        let table = match toml::Value::try_from(&expanded) {
            Ok(toml::Value::Table(t)) => t,
            _ => return Err(unwritable(source)),
        };
        let mut listing = Vec::new();
        for (key, v) in &table {
            if !SKIPPED.contains(&key.as_str()) {
                walk(v, key, key, &mut vec![Step::Key(key.clone())], &mut listing);
            }
        }
        element_parameters(&expanded, &params, &mut listing);
        Ok(Expanded {
            spec: expanded,
            rigid,
            listing,
        })
    }
}

/// Top-level keys whose values are no model parameters (text, names, lists of names), or are
/// listed by element ([`element_parameters`]).
const SKIPPED: &[&str] = &[
    "description",
    "element",
    "remove_element",
    "variant",
    "sweep_variants",
];

/// The numeric leaves under `v` (at `path`, reached by `steps`; `key` is the last table key,
/// which gives the unit).
fn walk(
    v: &toml::Value,
    path: &str,
    key: &str,
    steps: &mut Vec<Step>,
    out: &mut Vec<(Parameter, Place)>,
) {
    let leaf = |value: f64, integer: bool| Parameter {
        path: path.to_string(),
        value,
        unit: unit_of(key),
        integer,
    };
    match v {
        toml::Value::Float(x) => out.push((leaf(*x, false), Place::Key(steps.clone()))),
        toml::Value::Integer(n) => out.push((leaf(*n as f64, true), Place::Key(steps.clone()))),
        toml::Value::Table(t) => {
            for (k, child) in t {
                steps.push(Step::Key(k.clone()));
                walk(child, &format!("{path}.{k}"), k, steps, out);
                steps.pop();
            }
        }
        toml::Value::Array(items) => {
            for (i, child) in items.iter().enumerate() {
                let label = match child.get("name").and_then(toml::Value::as_str) {
                    Some(name) => name.to_string(),
                    None => i.to_string(),
                };
                steps.push(Step::Index(i));
                walk(child, &format!("{path}.{label}"), key, steps, out);
                steps.pop();
            }
        }
        _ => {}
    }
}

/// `element.NAME.KEY` for every parameter of every force element (templates' and the list's,
/// defaults included) and `element.NAME.x_m` for a list element's point.
fn element_parameters(spec: &VehicleSpec, p: &VehicleParams, out: &mut Vec<(Parameter, Place)>) {
    let mut add = |name: &str, key: &str, value: f64| {
        out.push((
            Parameter {
                path: format!("element.{name}.{key}"),
                value,
                unit: unit_of(key),
                integer: false,
            },
            Place::Element {
                name: name.to_string(),
                key: key.to_string(),
            },
        ));
    };
    for e in p.template_elements() {
        for (k, v) in e.element.parameters() {
            add(&e.name, k, v);
        }
    }
    for e in &p.elements {
        if let Some(x) = spec
            .element
            .iter()
            .find(|s| s.name == e.name)
            .and_then(|s| s.x_m)
        {
            add(&e.name, "x_m", x);
        }
        for (k, v) in e.element.parameters() {
            add(&e.name, k, v);
        }
    }
}

/// Writes `number` at `place` in the file `table`; returns the field the file's errors would
/// name it by (`equipment[0].mount_tuned_hz`, `element[3].stiffness_n_m`).
fn set(table: &mut toml::Table, place: &Place, number: toml::Value) -> String {
    match place {
        Place::Key(steps) => {
            let mut field = String::new();
            let mut at: Option<&mut toml::Value> = None;
            for (i, step) in steps.iter().enumerate() {
                let next = match (step, at.take()) {
                    (Step::Key(k), None) => table.get_mut(k),
                    (Step::Key(k), Some(v)) => v.get_mut(k.as_str()),
                    (Step::Index(j), Some(v)) => v.get_mut(*j),
                    (Step::Index(_), None) => None,
                };
                match step {
                    Step::Key(k) if i == 0 => field.push_str(k),
                    Step::Key(k) => field.push_str(&format!(".{k}")),
                    Step::Index(j) => field.push_str(&format!("[{j}]")),
                }
                at = next;
            }
            if let Some(v) = at {
                *v = number;
            }
            field
        }
        Place::Element { name, key } => {
            let list = table
                .entry("element")
                .or_insert_with(|| toml::Value::Array(Vec::new()));
            let Some(items) = list.as_array_mut() else {
                return format!("element.{name}.{key}");
            };
            let at = match items
                .iter()
                .position(|e| e.get("name").and_then(toml::Value::as_str) == Some(name))
            {
                Some(i) => i,
                None => {
                    let mut entry = toml::Table::new();
                    entry.insert("name".into(), toml::Value::String(name.clone()));
                    items.push(toml::Value::Table(entry));
                    items.len() - 1
                }
            };
            if let Some(t) = items[at].as_table_mut() {
                t.insert(key.clone(), number);
            }
            format!("element[{at}].{key}")
        }
    }
}

/// Names errors of a settings-made file: the vehicle file and its settings.
fn settings_source(source: &str) -> String {
    format!("{source} (with settings)")
}

fn unwritable(source: &str) -> crate::Error {
    Invalid::new(
        source,
        "vehicle file",
        "expanded model",
        "cannot be written as a table",
    )
    .into()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parse_takes_path_and_finite_value() {
        let s = Setting::parse("carbody.mass_kg = 3.4e4", "set").unwrap();
        assert_eq!(s, Setting::new("carbody.mass_kg", 34000.0));
        for bad in ["carbody.mass_kg", "=1", "a..b=1", "a=x", "a=inf", "a=NaN"] {
            assert!(Setting::parse(bad, "set").is_err(), "{bad}");
        }
    }
}
