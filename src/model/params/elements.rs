//! The `[[element]]` list: each element's name, ends, point and parameters, validated through
//! its type's module in the registry ([`crate::model::elements::TYPES`]); and a variant's
//! changes to the list (by name: parameters replaced, elements added or removed).

use super::check::Check;
use super::{EquipmentParams, NamedElement, Supports};
use crate::error::Result;
use crate::model::elements::{Element, Parameters, element_type};
use crate::model::spec::ElementSpec;

/// One end of an element: a body, or the ground.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum End {
    /// The carbody, at the element's `x_m`.
    Carbody,
    /// A bogie frame (0 front, 1 rear), at `x_m` (default its pivot).
    Bogie(usize),
    /// A wheelset (0 leading): its bounce with elastic contact, else the track under it.
    Wheelset(usize),
    /// A suspended equipment item, at `x_m` (default its centre of mass).
    Equipment(String),
    /// The laboratory ground (fixed).
    Ground,
}

impl End {
    /// The end as a vehicle file writes it.
    pub fn label(&self) -> String {
        match self {
            End::Carbody => "carbody".into(),
            End::Bogie(0) => "bogie-front".into(),
            End::Bogie(_) => "bogie-rear".into(),
            End::Wheelset(j) => format!("wheelset-{}", j + 1),
            End::Equipment(name) => format!("equipment-{name}"),
            End::Ground => "ground".into(),
        }
    }
}

/// A validated `[[element]]`.
#[derive(Debug, Clone)]
pub struct ElementParams {
    /// Name (unique among the elements).
    pub name: String,
    /// The element (its type and parameters).
    pub element: Element,
    /// First end (the deflection is `w_from − w_to`).
    pub from: End,
    /// Second end.
    pub to: End,
    /// Point along the carbody, m.
    pub x_m: Option<f64>,
    /// The field that names it in errors (`element[2]`, `variant[1].element[0]`).
    pub field: String,
}

impl PartialEq for ElementParams {
    fn eq(&self, other: &Self) -> bool {
        self.name == other.name
            && self.from == other.from
            && self.to == other.to
            && self.x_m.map(f64::to_bits) == other.x_m.map(f64::to_bits)
            && same_element(&self.element, &other.element)
    }
}

/// Same type and bit-identical parameters.
pub(crate) fn same_element(a: &Element, b: &Element) -> bool {
    let bits = |e: &Element| -> Vec<(&'static str, u64)> {
        e.parameters()
            .iter()
            .map(|(k, v)| (*k, v.to_bits()))
            .collect()
    };
    a.type_name() == b.type_name() && bits(a) == bits(b)
}

/// The file's elements with a variant's changes applied, each with the field that names it.
/// Names in `removed` that are not on the list are kept in `template_removals` (with their
/// field), for the elements the templates make.
pub(super) fn apply_variant(
    list: &mut Vec<(ElementSpec, String)>,
    template_removals: &mut Vec<(String, String)>,
    changes: &[ElementSpec],
    removed: &[String],
    prefix: &str,
) -> Result<()> {
    for (j, name) in removed.iter().enumerate() {
        let before = list.len();
        list.retain(|(e, _)| &e.name != name);
        if list.len() == before {
            template_removals.push((name.clone(), format!("{prefix}.remove_element[{j}]")));
        }
    }
    for (j, change) in changes.iter().enumerate() {
        let field = format!("{prefix}.element[{j}]");
        match list.iter_mut().find(|(e, _)| e.name == change.name) {
            Some((base, at)) => {
                let retyped = change.kind.is_some() && change.kind != base.kind;
                if retyped {
                    base.kind.clone_from(&change.kind);
                    base.parameters.clear();
                }
                for (dst, src) in [(&mut base.from, &change.from), (&mut base.to, &change.to)] {
                    if src.is_some() {
                        dst.clone_from(src);
                    }
                }
                if change.x_m.is_some() {
                    base.x_m = change.x_m;
                }
                for (k, v) in &change.parameters {
                    base.parameters.insert(k.clone(), v.clone());
                }
                *at = field;
            }
            // A change of an element the templates made (checked once they are expanded), or
            // of nothing: refused then, naming this entry.
            None => list.push((change.clone(), field)),
        }
    }
    Ok(())
}

/// A template-made element, with what limits a change of it.
struct Slot<'a> {
    element: &'a mut NamedElement,
    /// Its deflection includes a rigid wheelset's track elevation.
    on_track: bool,
    /// Its linear damping is a damper curve's slope (the curve's suspension's last element).
    curve: bool,
}

/// Every element the templates made.
fn slots<'a>(supports: &'a mut Supports, equipment: &'a mut [EquipmentParams]) -> Vec<Slot<'a>> {
    let mut out = Vec::new();
    match supports {
        Supports::Bogies(b) => {
            let rigid = b.wheelset_mass_kg.is_none();
            for (susp, on_track) in b
                .secondary
                .iter_mut()
                .map(|s| (s, false))
                .chain(b.primary.iter_mut().map(|s| (s, rigid)))
            {
                let n = susp.parts.len();
                let curved = susp.curve.is_some();
                for (i, element) in susp.parts.iter_mut().enumerate() {
                    out.push(Slot {
                        element,
                        on_track,
                        curve: curved && i + 1 == n,
                    });
                }
            }
            for element in &mut b.contact {
                out.push(Slot {
                    element,
                    on_track: true,
                    curve: false,
                });
            }
        }
        Supports::Ground(springs) => {
            for g in springs {
                out.push(Slot {
                    element: &mut g.spring,
                    on_track: false,
                    curve: false,
                });
            }
        }
    }
    for e in equipment {
        for element in &mut e.mounts {
            out.push(Slot {
                element,
                on_track: false,
                curve: false,
            });
        }
    }
    out
}

/// Applies the entries of the element list that name an element the templates made
/// (`secondary-front`, `primary-2-damper`, `equipment-converter-mount-1`, …): the parameters
/// given replace the element's, a `type` given replaces the element. Returns the other
/// entries, the list's own elements.
pub(super) fn change_templates(
    list: Vec<(ElementSpec, String)>,
    removals: &[(String, String)],
    supports: &mut Supports,
    equipment: &mut [EquipmentParams],
    check: &Check<'_>,
) -> Result<Vec<(ElementSpec, String)>> {
    for (name, field) in removals {
        remove_template(name, field, supports, equipment, check)?;
    }
    let mut own = Vec::new();
    let mut slots = slots(supports, equipment);
    for (e, prefix) in list {
        let f = |n: &str| format!("{prefix}.{n}");
        let Some(slot) = slots.iter_mut().find(|s| s.element.name == e.name) else {
            if e.kind.is_none() || e.from.is_none() || e.to.is_none() {
                let names: Vec<&str> = slots.iter().map(|s| s.element.name.as_str()).collect();
                return Err(check
                    .err(
                        &f("name"),
                        &e.name,
                        &format!(
                            "names no element of the vehicle (the templates made: {}); to add one, give its type, from and to",
                            names.join(", ")
                        ),
                    )
                    .into());
            }
            own.push((e, prefix));
            continue;
        };
        for (key, given) in [
            ("from", e.from.is_some()),
            ("to", e.to.is_some()),
            ("x_m", e.x_m.is_some()),
        ] {
            if given {
                return Err(check
                    .err(
                        &f(key),
                        &e.name,
                        "an element the templates made keeps its ends and point (change the template's keys instead)",
                    )
                    .into());
            }
        }
        let old = &slot.element.element;
        let kind = e
            .kind
            .clone()
            .unwrap_or_else(|| old.type_name().to_string());
        let mut table = toml::Table::new();
        if kind == old.type_name() {
            for (k, v) in old.parameters() {
                table.insert(k.to_string(), toml::Value::Float(v));
            }
        }
        for (k, v) in &e.parameters {
            table.insert(k.clone(), v.clone());
        }
        let Some(ty) = element_type(&kind) else {
            return Err(unknown_type(check, &f("type"), &kind));
        };
        let element = (ty.parse)(&mut Parameters::new(&table, &prefix, check))?;
        // The curve's element keeps its damping (the curve's slope); its other parameters
        // may change.
        let damping = |e: &Element| {
            e.parameters()
                .into_iter()
                .find(|(k, _)| *k == "damping_n_s_m")
                .map(|(_, v)| v.to_bits())
        };
        if slot.curve
            && (element.type_name() != old.type_name() || damping(&element) != damping(old))
        {
            return Err(check
                .err(
                    &f("name"),
                    &e.name,
                    "its linear damping is the damper curve's slope: change the template's damper curve instead",
                )
                .into());
        }
        if element
            .law(crate::model::elements::Indices::default())
            .is_some()
        {
            return Err(check
                .err(
                    &f("type"),
                    &kind,
                    "an element the templates made takes no non-linear type: add it as an [[element]] beside it (or use the template's own key)",
                )
                .into());
        }
        if element.node_coordinates() > 0 {
            return Err(check
                .err(
                    &f("type"),
                    &kind,
                    "an element the templates made takes no type with a node of its own: add it as an [[element]] beside it",
                )
                .into());
        }
        if let Some(why) = element.track_refusal()
            && slot.on_track
        {
            return Err(check.err(&f("type"), &kind, why).into());
        }
        slot.element.element = element;
    }
    Ok(own)
}

/// Removes the element `name` the template made: one of a suspension's parallel elements
/// (others remaining, and not the one a damper curve acts on).
fn remove_template(
    name: &str,
    field: &str,
    supports: &mut Supports,
    equipment: &mut [EquipmentParams],
    check: &Check<'_>,
) -> Result<()> {
    if let Supports::Bogies(b) = supports {
        for susp in b.secondary.iter_mut().chain(b.primary.iter_mut()) {
            if let Some(i) = susp.parts.iter().position(|p| p.name == name) {
                if susp.parts.len() == 1 {
                    return Err(check
                        .err(field, name, &format!("is the only element of suspension {}: change its parameters instead", susp.name))
                        .into());
                }
                if susp.curve.is_some() && i + 1 == susp.parts.len() {
                    return Err(check
                        .err(
                            field,
                            name,
                            "carries the damper curve: remove the template's damper curve instead",
                        )
                        .into());
                }
                susp.parts.remove(i);
                return Ok(());
            }
        }
    }
    let known = slots(supports, equipment)
        .iter()
        .any(|s| s.element.name == name);
    Err(check
        .err(
            field,
            name,
            if known {
                "only one of a suspension's parallel elements can be removed (a contact spring, ground spring or mount holds a body: change the template instead)"
            } else {
                "names no element of the vehicle"
            },
        )
        .into())
}

fn unknown_type(check: &Check<'_>, field: &str, kind: &str) -> crate::Error {
    let names: Vec<&str> = crate::model::elements::TYPES
        .iter()
        .map(|t| t.name)
        .collect();
    check
        .err(
            field,
            format!("{kind:?}"),
            &format!("must be one of: {}", names.join(", ")),
        )
        .into()
}

/// Validates the elements against the bodies the vehicle has.
pub(super) fn elements(
    list: &[(ElementSpec, String)],
    supports: &Supports,
    equipment: &[EquipmentParams],
    length: f64,
    check: &Check<'_>,
) -> Result<Vec<ElementParams>> {
    check.count("element", list.len(), 0, super::check::MAX_LIST)?;
    let mut out: Vec<ElementParams> = Vec::new();
    for (e, prefix) in list {
        let f = |n: &str| format!("{prefix}.{n}");
        let name_ok = !e.name.is_empty()
            && e.name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_');
        if !name_ok {
            return Err(check
                .err(
                    &f("name"),
                    format!("{:?}", e.name),
                    "must be non-empty, letters, digits, `-` or `_`",
                )
                .into());
        }
        if out.iter().any(|o| o.name == e.name) {
            return Err(check
                .err(&f("name"), &e.name, "must be unique among the elements")
                .into());
        }
        let Some(kind) = &e.kind else {
            return Err(check
                .err(&f("type"), "missing", "every [[element]] needs its type")
                .into());
        };
        let Some(ty) = element_type(kind) else {
            return Err(unknown_type(check, &f("type"), kind));
        };
        let end = |key: &str, v: &Option<String>| -> Result<End> {
            let Some(v) = v else {
                return Err(check
                    .err(
                        &f(key),
                        "missing",
                        "every [[element]] joins two ends: from and to",
                    )
                    .into());
            };
            parse_end(v, supports, equipment)
                .map_err(|rule| check.err(&f(key), format!("{v:?}"), &rule).into())
        };
        let (from, to) = (end("from", &e.from)?, end("to", &e.to)?);
        if from == to {
            return Err(check
                .err(
                    &f("to"),
                    format!("{:?}", to.label()),
                    "must differ from `from`",
                )
                .into());
        }
        let x_m = match e.x_m {
            Some(x) => Some(check.on_body(&f("x_m"), x, length)?),
            None if from == End::Carbody || to == End::Carbody => {
                return Err(check
                    .err(
                        &f("x_m"),
                        "missing",
                        "needed where an end is the carbody: the point it acts at, 0 <= x <= L",
                    )
                    .into());
            }
            None => None,
        };
        let mut p = Parameters::new(&e.parameters, prefix, check);
        let element = (ty.parse)(&mut p)?;
        let rigid_track = |end: &End| matches!((end, supports), (End::Wheelset(_), Supports::Bogies(b)) if b.wheelset_mass_kg.is_none());
        if let Some(why) = element.track_refusal()
            && (rigid_track(&from) || rigid_track(&to))
        {
            return Err(check
                .err(
                    &f(if rigid_track(&from) { "from" } else { "to" }),
                    "a wheelset rigid on the track",
                    why,
                )
                .into());
        }
        out.push(ElementParams {
            name: e.name.clone(),
            element,
            from,
            to,
            x_m,
            field: prefix.clone(),
        });
    }
    Ok(out)
}

fn parse_end(
    v: &str,
    supports: &Supports,
    equipment: &[EquipmentParams],
) -> std::result::Result<End, String> {
    let bogies = matches!(supports, Supports::Bogies(_));
    let need_bogies = |end: End| {
        if bogies {
            Ok(end)
        } else {
            Err("this vehicle has no [bogies] (its carbody stands on ground springs)".to_string())
        }
    };
    match v {
        "carbody" => Ok(End::Carbody),
        "ground" if bogies => Err(
            "a running vehicle has no ground (laboratory structures on [[ground_spring]] do)"
                .into(),
        ),
        "ground" => Ok(End::Ground),
        "bogie-front" => need_bogies(End::Bogie(0)),
        "bogie-rear" => need_bogies(End::Bogie(1)),
        _ => {
            if let Some(n) = v.strip_prefix("wheelset-") {
                match n.parse::<usize>() {
                    Ok(j @ 1..=4) => need_bogies(End::Wheelset(j - 1)),
                    _ => Err("a wheelset is wheelset-1 to wheelset-4 (1 leads)".into()),
                }
            } else if let Some(name) = v.strip_prefix("equipment-") {
                if equipment.iter().any(|e| e.name == name) {
                    Ok(End::Equipment(name.to_string()))
                } else {
                    let names: Vec<&str> = equipment.iter().map(|e| e.name.as_str()).collect();
                    Err(format!(
                        "names no equipment of this vehicle (it has: {})",
                        if names.is_empty() {
                            "none".to_string()
                        } else {
                            names.join(", ")
                        }
                    ))
                }
            } else {
                Err("must be carbody, bogie-front, bogie-rear, wheelset-N, equipment-NAME or ground".into())
            }
        }
    }
}
