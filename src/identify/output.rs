//! The updated vehicle file (`railride identify --output`): the vehicle file with the
//! identified values, under a header saying what was identified from which targets and by how
//! much each value moved.
//!
//! Each free parameter is written where the file holds it: a path of the base vehicle at its
//! key (tables by key, named lists by `name`, other lists by index), a path only a variant
//! has under that variant's table, so that every variant of the file stays (the test without
//! bars and the one with them). The result is checked: parsed again, every variant of the
//! targets must have each identified value at its path, and must load. When a parameter is not
//! a key of the file as written (a force element's parameter made by a template, a key set by
//! a variant's shortcut), and all targets are of one variant, that variant's **expanded** file
//! ([`crate::model::paths::apply`]) is written instead; with several variants that is refused.
//! The file's comments are not carried over (their derivations are of the old values).

use super::Identified;
use crate::error::{Invalid, Result};
use crate::model::VehicleModel;
use crate::model::paths::{self, Setting};

/// The key path `path` in `v` (tables by key; lists by an entry's `name`, or by index).
fn at_path<'a>(v: &'a mut toml::Value, path: &str) -> Option<&'a mut toml::Value> {
    let mut at = v;
    for step in path.split('.') {
        at = match at {
            toml::Value::Table(t) => t.get_mut(step)?,
            toml::Value::Array(items) => {
                let by_name = items
                    .iter()
                    .position(|e| e.get("name").and_then(toml::Value::as_str) == Some(step));
                let i = match by_name {
                    Some(i) => i,
                    None => step.parse::<usize>().ok()?,
                };
                items.get_mut(i)?
            }
            _ => return None,
        };
    }
    Some(at)
}

fn number(old: &toml::Value, value: f64) -> Option<toml::Value> {
    match old {
        toml::Value::Float(_) => Some(toml::Value::Float(value)),
        toml::Value::Integer(_) if value.fract() == 0.0 && value.abs() < 2f64.powi(53) => {
            Some(toml::Value::Integer(value as i64))
        }
        _ => None,
    }
}

/// Writes each setting into the file's table where it lives; `None` when one is not a key of
/// the file as written.
fn edit_in_place(
    text: &str,
    source: &str,
    free: &[(Setting, Vec<Option<String>>)],
) -> Result<Option<String>> {
    let mut doc: toml::Value = match toml::from_str::<toml::Table>(text) {
        Ok(t) => toml::Value::Table(t),
        Err(e) => {
            return Err(
                Invalid::new(source, "vehicle file", "text", format!("is not TOML: {e}")).into(),
            );
        }
    };
    for (s, variants) in free {
        for v in variants {
            let in_variant = v.as_ref().and_then(|name| {
                let list = doc.get("variant")?.as_array()?;
                let i = list
                    .iter()
                    .position(|e| e.get("name").and_then(toml::Value::as_str) == Some(name))?;
                let mut probe = list[i].clone();
                at_path(&mut probe, &s.path).map(|_| i)
            });
            let slot = match in_variant {
                Some(i) => doc
                    .get_mut("variant")
                    .and_then(|l| l.get_mut(i))
                    .and_then(|e| at_path(e, &s.path)),
                None => at_path(&mut doc, &s.path),
            };
            let Some(slot) = slot else { return Ok(None) };
            let Some(n) = number(slot, s.value) else {
                return Ok(None);
            };
            *slot = n;
        }
    }
    Ok(toml::to_string(&doc).ok())
}

/// Whether `text` gives every setting its value in each of its variants, and loads there.
fn verify(text: &str, id: &Identified, free: &[(Setting, Vec<Option<String>>)]) -> bool {
    let p = &id.problem;
    let source = p.path().display().to_string();
    let Ok(spec) = crate::model::parse_spec(text, &source) else {
        return false;
    };
    for v in &p.variants {
        let Ok(list) = paths::parameters(&spec, v.as_deref(), &source) else {
            return false;
        };
        for (s, variants) in free {
            if variants.contains(v) && !list.iter().any(|q| q.path == s.path && q.value == s.value)
            {
                return false;
            }
        }
        if VehicleModel::from_text(text.to_string(), p.path(), v.as_deref()).is_err() {
            return false;
        }
    }
    true
}

/// The header: what was identified, from which targets, how far each value moved.
fn header(id: &Identified, expanded: Option<&str>) -> String {
    let r = &id.report;
    let mut h = format!(
        "# Updated by `railride identify` from {} on {}.\n",
        r.targets_file, r.vehicle
    );
    if let Some(d) = &r.description {
        h.push_str(&format!("# Test: {}\n", d.replace('\n', " ")));
    }
    if let Some(v) = expanded {
        h.push_str(&format!(
            "# The expanded file of variant {v} (the only variant of the targets).\n"
        ));
    }
    h.push_str("# Targets fitted:\n");
    let mut seen: Vec<&str> = Vec::new();
    for t in &r.targets {
        if seen.contains(&t.field.as_str()) {
            continue;
        }
        seen.push(&t.field);
        let rows: Vec<_> = r.targets.iter().filter(|u| u.field == t.field).collect();
        if rows.len() == 1 {
            h.push_str(&format!(
                "#   {} ({}, variant {}): measured {} ± {}, model {} -> {}\n",
                t.name,
                t.kind,
                t.variant,
                g(t.measured),
                g(t.sigma),
                g(t.model_start),
                g(t.model)
            ));
        } else {
            let rms = |f: fn(&super::TargetReport) -> f64| {
                (rows.iter().map(|u| f(u).powi(2)).sum::<f64>() / rows.len() as f64).sqrt()
            };
            h.push_str(&format!(
                "#   {} ({}, variant {}): {} values, rms normalised residual {:.3} -> {:.3}\n",
                t.name,
                t.kind,
                t.variant,
                rows.len(),
                rms(|u| u.residual_start),
                rms(|u| u.residual)
            ));
        }
    }
    h.push_str("# Identified (file value -> identified, change, standard error):\n");
    for p in &r.parameters {
        let se = match p.standard_error {
            Some(s) => format!("± {} ({:.2} %)", g(s), 100.0 * s / p.value.abs()),
            None => "not identifiable".into(),
        };
        h.push_str(&format!(
            "#   {} = {} -> {} {} ({:+.2} %, {se}), variants {}\n",
            p.path,
            g(p.start),
            g(p.value),
            p.unit,
            p.change_percent,
            p.variants.join(", ")
        ));
    }
    for d in &r.derived {
        h.push_str(&format!(
            "#   (derived) {} = {} -> {} {} ({:+.2} %), variant {}\n",
            d.quantity,
            g(d.start),
            g(d.value),
            d.unit,
            100.0 * (d.value - d.start) / d.start,
            d.variant
        ));
    }
    h.push_str(&format!(
        "# chi2 {:.4} -> {:.4} over {} measured values, {} model evaluations.\n",
        r.chi2_start, r.chi2, r.statistics.residuals, r.evaluations
    ));
    for w in &r.statistics.warnings {
        h.push_str(&format!("# Warning: {}\n", w.replace('\n', " ")));
    }
    h.push_str(&format!(
        "# The comments of {} (derivations of the values before the update) are not carried over.\n\n",
        r.vehicle
    ));
    h
}

/// `v` to 6 significant digits (the header is for reading; the values below are exact).
pub fn g(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let e = v.abs().log10().floor() as i32;
    if (-4..6).contains(&e) {
        let d = (5 - e).max(0) as usize;
        let s = format!("{v:.d$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        let s = format!("{v:.5e}");
        match s.split_once('e') {
            Some((m, e)) if m.contains('.') => {
                format!("{}e{e}", m.trim_end_matches('0').trim_end_matches('.'))
            }
            _ => s,
        }
    }
}

/// The updated vehicle file's text (see the module docs).
pub fn updated_vehicle(id: &Identified) -> Result<String> {
    let p = &id.problem;
    let source = p.path().display().to_string();
    let free: Vec<(Setting, Vec<Option<String>>)> = p
        .free
        .iter()
        .zip(&id.fit.x)
        .map(|(f, &x)| {
            let vs = p
                .variants
                .iter()
                .zip(&f.variants)
                .filter(|(_, on)| **on)
                .map(|(v, _)| v.clone())
                .collect();
            (
                Setting {
                    path: f.parameter.name.clone(),
                    value: x,
                },
                vs,
            )
        })
        .collect();
    if let Some(text) = edit_in_place(p.text(), &source, &free)?
        && verify(&text, id, &free)
    {
        return Ok(header(id, None) + &text);
    }
    if let [variant] = &p.variants[..] {
        let spec = crate::model::parse_spec(p.text(), &source)?;
        let settings: Vec<Setting> = free.iter().map(|(s, _)| s.clone()).collect();
        let applied = paths::apply(&spec, variant.as_deref(), &settings, &source)?;
        let text = toml::to_string(&applied.spec).map_err(|e| {
            crate::Error::from(Invalid::new(
                &source,
                "vehicle file",
                "expanded model",
                format!("cannot be written as TOML: {e}"),
            ))
        })?;
        if verify_expanded(&text, id, applied.variant.as_deref()) {
            return Ok(header(id, Some(variant.as_deref().unwrap_or("base"))) + &text);
        }
    }
    Err(Invalid::new(
        crate::error::OPTIONS,
        "output",
        &source,
        "the identified parameters are not all keys of the vehicle file as written (a template's element, a variant's shortcut), and the targets span several variants: no single file holds them; identify one variant at a time to write its expanded file",
    )
    .into())
}

fn verify_expanded(text: &str, id: &Identified, variant: Option<&str>) -> bool {
    VehicleModel::from_text(text.to_string(), id.problem.path(), variant).is_ok()
}
