//! Parameter paths (`railride::model::paths`): every listed path of every shipped vehicle and
//! variant is settable, a setting equals the same edit of the file (one test per path class),
//! and bad settings are refused naming the path.

mod common;

use std::path::PathBuf;

use railride::model::paths::{self, Setting};
use railride::model::{VehicleModel, parse_spec};

/// Parameters compared by their full `Debug` text: every float in shortest round-trip form, so
/// equal text is equal bits (a NaN, the unsized bars' stiffness, equals itself here).
fn same(
    a: &railride::model::params::VehicleParams,
    b: &railride::model::params::VehicleParams,
) -> bool {
    // The field a list element's errors name (`variant[9].element[0]` in the file,
    // `element[0]` in the expanded file) is no parameter.
    let text = |p: &railride::model::params::VehicleParams| {
        let t = format!("{p:?}");
        let mut out = String::new();
        let mut rest = t.as_str();
        while let Some(at) = rest.find("field: \"") {
            out.push_str(&rest[..at]);
            let after = &rest[at + 8..];
            rest = &after[after.find('"').map_or(after.len(), |e| e + 1)..];
        }
        out.push_str(rest);
        out
    };
    text(a) == text(b)
}

fn vehicle(name: &str) -> (PathBuf, String) {
    let path = common::root().join("vehicles").join(name);
    let text = std::fs::read_to_string(&path).unwrap();
    (path, text)
}

/// Every parameter of every shipped vehicle and variant, set to its own value, resolves to the
/// parameters the file gives (the path finds the key it lists); set 10 % higher (or to 0.1
/// from 0), it resolves to other parameters or is refused as invalid input — never ignored
/// silently, never a panic.
#[test]
fn every_listed_path_of_every_shipped_vehicle_is_settable() {
    let mut checked = 0;
    for file in [
        "coach.toml",
        "demonstrator.toml",
        "manchester.toml",
        "rail-coupon.toml",
    ] {
        let (path, text) = vehicle(file);
        let source = path.display().to_string();
        let spec = parse_spec(&text, &source).unwrap();
        for variant in VehicleModel::base_and_variants(&path).unwrap() {
            let v = variant.as_deref();
            let base = railride::model::params::resolve(&spec, v, &source).unwrap();
            for p in paths::parameters(&spec, v, &source).unwrap() {
                let at_value =
                    paths::resolve_with(&spec, v, &[Setting::new(&p.path, p.value)], &source)
                        .unwrap_or_else(|e| panic!("{file} {v:?} {}: {e}", p.path));
                assert!(
                    same(&at_value, &base),
                    "{file} {v:?}: {} at its value changed the model",
                    p.path
                );
                let other = if p.value == 0.0 {
                    0.1
                } else if p.integer {
                    p.value + 1.0
                } else {
                    p.value * 1.1
                };
                match paths::resolve_with(&spec, v, &[Setting::new(&p.path, other)], &source) {
                    Ok(changed) => assert!(
                        !same(&changed, &base),
                        "{file} {v:?}: {} = {other} left the model unchanged",
                        p.path
                    ),
                    Err(e) => assert!(e.is_invalid_input(), "{file} {v:?} {}: {e}", p.path),
                }
                checked += 1;
            }
        }
    }
    assert!(checked > 300, "only {checked} parameters listed");
}

/// A setting gives the model that the same edit of the file gives: one case per path class.
#[test]
fn a_setting_equals_editing_the_file() {
    let (path, text) = vehicle("coach.toml");
    let edit = |from: &str, to: &str| {
        assert_eq!(text.matches(from).count(), 1, "{from}");
        text.replacen(from, to, 1)
    };
    // A change of a template's element in the base applies to every variant, and the
    // air-spring variant has no `secondary-front`: this edit is made to the file without
    // variants (the base vehicle is the same).
    let base_only = text[..text.find("\n[[variant]]").unwrap()]
        .lines()
        .filter(|l| !l.starts_with("sweep_variants"))
        .collect::<Vec<_>>()
        .join("\n");
    let secondary_front =
        format!("{base_only}\n[[element]]\nname = \"secondary-front\"\nstiffness_n_m = 1.1e6\n");
    let cases: Vec<(Option<&str>, &str, f64, String)> = vec![
        // A carbody key of the base vehicle.
        (
            None,
            "carbody.mass_kg",
            36000.0,
            edit("mass_kg = 34000.0", "mass_kg = 36000.0"),
        ),
        // A template key: both secondaries.
        (
            None,
            "bogies.secondary_stiffness_n_m",
            1.1e6,
            edit(
                "secondary_stiffness_n_m = 1.2e6",
                "secondary_stiffness_n_m = 1.1e6",
            ),
        ),
        // One element a template made, by name.
        (
            None,
            "element.secondary-front.stiffness_n_m",
            1.1e6,
            secondary_front,
        ),
        // A key a variant sets (its bars).
        (
            Some("bars-12hz"),
            "bars.offset_m",
            1.4,
            replace_in_variant(&text, "bars-12hz", "offset_m = 1.5", "offset_m = 1.4"),
        ),
        // A named list entry (equipment) of a variant.
        (
            Some("equipment-absorber"),
            "equipment.converter.mount_tuned_hz",
            7.0,
            replace_in_variant(
                &text,
                "equipment-absorber",
                "mount_tuned_hz = 7.310",
                "mount_tuned_hz = 7.0",
            ),
        ),
        // A list element's parameter and its point.
        (
            Some("inerter-secondary"),
            "element.inerter-front.inertance_kg",
            450.0,
            replace_in_variant(
                &text,
                "inerter-secondary",
                "inertance_kg = 477.7",
                "inertance_kg = 450.0",
            ),
        ),
        (
            Some("inerter-secondary"),
            "element.inerter-front.x_m",
            3.6,
            replace_in_variant(&text, "inerter-secondary", "x_m = 3.5", "x_m = 3.6"),
        ),
        // An entry of a list of numbers.
        (
            Some("stops-and-curves"),
            "bogies.secondary_damper_curve.force_n.2",
            9000.0,
            replace_in_variant(&text, "stops-and-curves", "8000.0]", "9000.0]"),
        ),
        // The base's key seen through a rigid-carbody switch.
        (
            Some("rigid"),
            "carbody.mass_kg",
            36000.0,
            edit("mass_kg = 34000.0", "mass_kg = 36000.0"),
        ),
    ];
    for (variant, p, value, edited) in cases {
        let set =
            VehicleModel::from_text_set(text.clone(), &path, variant, &[Setting::new(p, value)])
                .unwrap_or_else(|e| panic!("{p}: {e}"));
        let file =
            VehicleModel::from_text(edited, &path, variant).unwrap_or_else(|e| panic!("{p}: {e}"));
        assert!(
            set.params() == file.params(),
            "{p}: the setting and the edit differ"
        );
        let original = VehicleModel::from_text(text.clone(), &path, variant).unwrap();
        assert!(
            set.params() != original.params(),
            "{p}: the setting changed nothing"
        );
        let bits = |m: &VehicleModel| {
            m.modes()
                .iter()
                .map(|m| m.frequency_hz.to_bits())
                .collect::<Vec<_>>()
        };
        assert_eq!(bits(&set), bits(&file), "{p}: modes differ");
    }
}

/// The text after the `name = "VARIANT"` line with `from` replaced by `to` once.
fn replace_in_variant(text: &str, variant: &str, from: &str, to: &str) -> String {
    let at = text.find(&format!("name = \"{variant}\"")).unwrap();
    let (head, tail) = text.split_at(at);
    assert!(tail.contains(from), "{variant}: {from}");
    format!("{head}{}", tail.replacen(from, to, 1))
}

#[test]
fn bad_settings_are_refused_naming_the_path() {
    let (path, text) = vehicle("coach.toml");
    let err = |variant: Option<&str>, s: &[Setting]| {
        let e = VehicleModel::from_text_set(text.clone(), &path, variant, s).unwrap_err();
        assert!(e.is_invalid_input(), "{e}");
        e.to_string()
    };
    let unknown = err(None, &[Setting::new("carbody.mas_kg", 1.0)]);
    assert!(
        unknown.contains("field `carbody.mas_kg`") && unknown.contains("closest: carbody.mass_kg"),
        "{unknown}"
    );
    // A path of another variant only (the base has no bars).
    let elsewhere = err(None, &[Setting::new("bars.offset_m", 1.0)]);
    assert!(
        elsewhere.contains("names no numeric parameter"),
        "{elsewhere}"
    );
    let negative = err(
        None,
        &[Setting::new("element.secondary-front.stiffness_n_m", -1.0)],
    );
    assert!(
        negative.contains("(with settings): field `element.secondary-front.stiffness_n_m` = -1"),
        "{negative}"
    );
    let count = err(None, &[Setting::new("carbody.elements", 3.5)]);
    assert!(count.contains("whole number"), "{count}");
    let twice = err(
        None,
        &[
            Setting::new("carbody.mass_kg", 1e4),
            Setting::new("carbody.mass_kg", 2e4),
        ],
    );
    assert!(twice.contains("set twice"), "{twice}");
    let mass = err(None, &[Setting::new("carbody.mass_kg", -5.0)]);
    assert!(mass.contains("field `carbody.mass_kg` = -5"), "{mass}");
}

/// A sweep's settings apply to each variant that has the path: `bars.offset_m` changes the
/// bars variant and leaves the base as it is.
#[test]
fn settings_apply_to_the_variants_that_have_the_path() {
    let (path, _) = vehicle("coach.toml");
    let s = [Setting::new("bars.offset_m", 1.4)];
    let both = VehicleModel::load_variants(&path, &[None, Some("bars-12hz")], &s).unwrap();
    let base = VehicleModel::load(&path, None).unwrap();
    assert!(same(both[0].params(), base.params()));
    let bars = VehicleModel::load(&path, Some("bars-12hz")).unwrap();
    assert!(!same(both[1].params(), bars.params()));
    assert_eq!(both[1].params().bars.as_ref().unwrap().offset_m, 1.4);
}
