//! TEMPORARY stand-in for `model::paths` until the lead's module is merged (removed then).
#![allow(missing_docs)]
use std::path::Path;

use crate::error::{Invalid, Result};
use crate::model::VehicleModel;
use crate::model::spec::VehicleSpec;

#[derive(Debug, Clone, PartialEq)]
pub struct Setting {
    pub path: String,
    pub value: f64,
}
impl Setting {
    pub fn new(path: impl Into<String>, value: f64) -> Setting {
        Setting {
            path: path.into(),
            value,
        }
    }
}
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    pub path: String,
    pub value: f64,
    pub unit: &'static str,
}
fn table(
    spec: &VehicleSpec,
    variant: Option<&str>,
    source: &str,
) -> Result<(toml::Table, Option<String>)> {
    let e = crate::model::params::expanded_spec(spec, variant, source)?;
    let rigid = e.variant.first().map(|v| v.name.clone());
    match toml::Value::try_from(&e) {
        Ok(toml::Value::Table(t)) => Ok((t, rigid)),
        _ => Err(Invalid::new(source, "x", "x", "unwritable").into()),
    }
}
fn walk(v: &toml::Value, path: &str, out: &mut Vec<Parameter>) {
    match v {
        toml::Value::Float(x) => out.push(Parameter {
            path: path.into(),
            value: *x,
            unit: "",
        }),
        toml::Value::Integer(n) => out.push(Parameter {
            path: path.into(),
            value: *n as f64,
            unit: "",
        }),
        toml::Value::Table(t) => {
            for (k, c) in t {
                walk(c, &format!("{path}.{k}"), out);
            }
        }
        toml::Value::Array(items) => {
            for (i, c) in items.iter().enumerate() {
                let l = c
                    .get("name")
                    .and_then(toml::Value::as_str)
                    .map(str::to_string)
                    .unwrap_or(i.to_string());
                walk(c, &format!("{path}.{l}"), out);
            }
        }
        _ => {}
    }
}
pub fn parameters(
    spec: &VehicleSpec,
    variant: Option<&str>,
    source: &str,
) -> Result<Vec<Parameter>> {
    let (t, _) = table(spec, variant, source)?;
    let mut out = Vec::new();
    for (k, v) in &t {
        if ![
            "description",
            "element",
            "remove_element",
            "variant",
            "sweep_variants",
        ]
        .contains(&k.as_str())
        {
            walk(v, k, &mut out);
        }
    }
    Ok(out)
}
pub fn from_text_set(
    text: String,
    path: &Path,
    variant: Option<&str>,
    sets: &[Setting],
) -> Result<VehicleModel> {
    let source = path.display().to_string();
    let spec = crate::model::parse_spec(&text, &source)?;
    let (t, rigid) = table(&spec, variant, &source)?;
    let mut doc = toml::Value::Table(t);
    for s in sets {
        let mut at = &mut doc;
        for step in s.path.split('.') {
            at = match at {
                toml::Value::Table(t) => t.get_mut(step).unwrap(),
                toml::Value::Array(items) => {
                    let i = items
                        .iter()
                        .position(|e| e.get("name").and_then(toml::Value::as_str) == Some(step))
                        .unwrap_or_else(|| step.parse().unwrap());
                    &mut items[i]
                }
                _ => panic!(),
            };
        }
        *at = toml::Value::Float(s.value);
    }
    let text = toml::to_string(&doc).unwrap();
    VehicleModel::from_text(text, path, rigid.as_deref())
}
pub struct Applied {
    pub spec: VehicleSpec,
    pub variant: Option<String>,
}
pub fn apply(
    spec: &VehicleSpec,
    variant: Option<&str>,
    _s: &[Setting],
    source: &str,
) -> Result<Applied> {
    let e = crate::model::params::expanded_spec(spec, variant, source)?;
    Ok(Applied {
        variant: e.variant.first().map(|v| v.name.clone()),
        spec: e,
    })
}
