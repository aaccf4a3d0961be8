//! The `[[element]]` list at the interface: `railride model` prints the expanded model, its
//! `--toml` loads back to the same model for every shipped vehicle and variant, and bad element
//! input is refused with exit 2 naming the element and the field.

#[path = "../../tests/common/mod.rs"]
mod common;

use std::path::Path;

use common::{railride, run_ok};
use railride::model::VehicleModel;

const VEHICLES: [&str; 5] = [
    "vehicles/coach.toml",
    "vehicles/demonstrator.toml",
    "vehicles/demonstrator-fe.toml",
    "vehicles/manchester.toml",
    "vehicles/rail-coupon.toml",
];

fn data(path: &str) -> std::path::PathBuf {
    common::root().join(path)
}

/// The bits of a model that the runs use: the system matrices, input and output coefficients,
/// the modes' frequencies and damping ratios.
fn fingerprint(m: &VehicleModel) -> Vec<u64> {
    let s = m.system();
    let mut out: Vec<u64> = Vec::new();
    for mat in [
        &s.mass,
        &s.damping,
        &s.damping_time,
        &s.stiffness,
        &s.hysteretic,
        &s.track_displacement,
        &s.track_velocity,
        &s.internal.damping,
        &s.internal.stiffness,
        &s.internal.coupling,
        &s.internal.track_displacement,
    ] {
        out.push(mat.nrows() as u64);
        out.push(mat.ncols() as u64);
        out.extend(mat.iter().map(|v| v.to_bits()));
    }
    for o in m.outputs() {
        for v in [&o.q, &o.qd, &o.qdd, &o.eta, &o.etad, &o.z] {
            out.extend(v.iter().map(|x| x.to_bits()));
        }
    }
    for md in m.modes() {
        out.push(md.frequency_hz.to_bits());
        out.push(md.damping_ratio.to_bits());
    }
    out
}

/// `model --toml` round-trips: the printed file, parsed as if it were the vehicle file (so that
/// relative paths resolve alike), builds a model with the same bits, and the same output names,
/// for every shipped vehicle and variant (a variant's `rigid_carbody` switch stays in the file
/// as its one variant).
#[test]
fn model_toml_round_trips_every_shipped_vehicle_and_variant() {
    let mut checked = 0;
    for v in VEHICLES {
        let path = data(v);
        for variant in VehicleModel::base_and_variants(&path).unwrap() {
            let mut args = vec!["model", v, "--toml"];
            if let Some(name) = &variant {
                args.extend(["--variant", name]);
            }
            let out = run_ok(&args);
            let text = String::from_utf8(out.stdout).unwrap();
            let original = VehicleModel::load(&path, variant.as_deref()).unwrap();
            let spec = railride::model::parse_spec(&text, "printed").unwrap();
            assert!(
                spec.variant.len() <= 1,
                "{v} {variant:?}: {} variants",
                spec.variant.len()
            );
            let again_variant = spec.variant.first().map(|x| x.name.clone());
            let again =
                VehicleModel::from_text(text.clone(), &path, again_variant.as_deref()).unwrap();
            // A variant's system damping names itself `variant[i].system_damping` in errors;
            // printed as the one vehicle of its file it is `system_damping`. That field path
            // is where the value came from, not part of the model.
            let named_from_base = |m: &VehicleModel| {
                let mut p = m.params().clone();
                if let Some(d) = &mut p.system_damping {
                    d.field = "system_damping".into();
                }
                p
            };
            assert_eq!(
                named_from_base(&original),
                named_from_base(&again),
                "{v} {variant:?}: parameters differ; printed:\n{text}"
            );
            assert!(
                fingerprint(&original) == fingerprint(&again),
                "{v} {variant:?}: model bits differ"
            );
            let names =
                |m: &VehicleModel| m.outputs().into_iter().map(|o| o.name).collect::<Vec<_>>();
            assert_eq!(names(&original), names(&again));
            checked += 1;
        }
    }
    assert!(checked >= 17, "{checked} vehicle/variant pairs");
}

/// `model --json` lists every coordinate and element: the coach's `inerter-secondary` has the
/// two node coordinates of its series inerter–dampers and both devices with their ends.
#[test]
fn model_json_lists_bodies_and_elements() {
    let out = run_ok(&[
        "model",
        "vehicles/coach.toml",
        "--variant",
        "inerter-secondary",
        "--json",
    ]);
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let coords = doc["coordinates"].as_array().unwrap();
    let nodes = coords
        .iter()
        .filter(|c| c["class"].as_str().unwrap().starts_with("element "))
        .count();
    assert_eq!(nodes, 2, "{coords:?}");
    let elements = doc["elements"].as_array().unwrap();
    let names: Vec<&str> = elements
        .iter()
        .map(|e| e["name"].as_str().unwrap())
        .collect();
    for want in [
        "secondary-front",
        "primary-4",
        "element-inerter-front",
        "element-inerter-rear",
    ] {
        assert!(names.contains(&want), "{want} missing from {names:?}");
    }
    let front = elements
        .iter()
        .find(|e| e["name"] == "element-inerter-front")
        .unwrap();
    assert_eq!(front["type"], "inerter_damper");
    assert_eq!(front["from"], "carbody");
    assert_eq!(front["to"], "bogie-front");
    assert!(front["parameters"]["inertance_kg"].as_f64().unwrap() > 0.0);
}

/// A vehicle file: the coach's text with `extra` appended (in a temporary directory).
fn coach_with(dir: &Path, extra: &str) -> String {
    let text = std::fs::read_to_string(data("vehicles/coach.toml")).unwrap();
    let path = dir.join("coach-edited.toml");
    std::fs::write(&path, format!("{text}\n{extra}\n")).unwrap();
    path.display().to_string()
}

fn refused(args: &[&str], needles: &[&str]) {
    let out = railride().args(args).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert!(!err.contains("panicked"), "{args:?}: {err}");
    for n in needles {
        assert!(err.contains(n), "{args:?}: stderr lacks {n:?}: {err}");
    }
}

const DEVICE: &str = r#"
[[element]]
name = "device"
type = "inerter"
from = "carbody"
to = "bogie-front"
x_m = 3.5
inertance_kg = 100.0
"#;

/// Bad element input, one case each: exit 2, the message names the element's field and the
/// rule.
#[test]
fn bad_element_input_is_refused_naming_the_element_and_field() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // A variant that changes an element the vehicle does not have.
    let f = coach_with(
        d,
        &format!(
            "{DEVICE}\n[[variant]]\nname = \"x\"\n[[variant.element]]\nname = \"nosuch\"\ninertance_kg = 5.0\n"
        ),
    );
    refused(
        &["modes", &f, "--variant", "x"],
        &[
            "variant[12].element[0].name",
            "nosuch",
            "names no element of the vehicle",
        ],
    );
    // A duplicate name.
    let f = coach_with(d, &format!("{DEVICE}{DEVICE}"));
    refused(&["modes", &f], &["element[1].name", "device", "unique"]);
    // A point off the carbody.
    let f = coach_with(d, &DEVICE.replace("x_m = 3.5", "x_m = 30.0"));
    refused(
        &["modes", &f],
        &["element[0].x_m", "30", "must lie on the carbody"],
    );
    // An unknown type.
    let f = coach_with(
        d,
        &DEVICE.replace("type = \"inerter\"", "type = \"flux_capacitor\""),
    );
    refused(
        &["modes", &f],
        &[
            "element[0].type",
            "flux_capacitor",
            "must be one of",
            "inerter",
        ],
    );
    // An unknown parameter.
    let f = coach_with(d, &format!("{DEVICE}damping_n_s_m = 3.0\n"));
    refused(
        &["modes", &f],
        &[
            "element[0].damping_n_s_m",
            "not a parameter of type `inerter`",
            "inertance_kg",
        ],
    );
    // A missing parameter.
    let f = coach_with(d, &DEVICE.replace("inertance_kg = 100.0", ""));
    refused(&["modes", &f], &["element[0].inertance_kg", "missing"]);
    // An unknown end.
    let f = coach_with(d, &DEVICE.replace("bogie-front", "bogie-middle"));
    refused(&["modes", &f], &["element[0].to", "bogie-middle"]);
    // An inerter to a wheelset rigid on the track: its force would need the track's acceleration.
    let f = coach_with(
        d,
        &DEVICE
            .replace("from = \"carbody\"", "from = \"wheelset-1\"")
            .replace("x_m = 3.5\n", ""),
    );
    refused(&["modes", &f], &["element[0].from", "track's acceleration"]);
}

const STOP: &str = r#"
[[element]]
name = "extra-stop"
type = "bump_stop"
from = "carbody"
to = "bogie-front"
x_m = 3.5
clearance_m = 0.03
stiffness_n_m = 4.0e6
progressive_n_m3 = 1.0e9
rebound_clearance_m = 0.05
"#;

/// A `bump_stop` of the element list: `model --toml` loads back to the same model (parameters
/// and bits; the stop is a non-linear law of the model, listed with its ends), a variant changes
/// it by name; bad input exit 2 naming `element[i].field`.
#[test]
fn bump_stop_elements_round_trip_and_are_checked() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let f = coach_with(
        d,
        &format!(
            "{STOP}\n[[variant]]\nname = \"stiffer-stop\"\n[[variant.element]]\nname = \"extra-stop\"\nstiffness_n_m = 8.0e6\n"
        ),
    );
    let path = Path::new(&f);
    for variant in [None, Some("stiffer-stop")] {
        let mut args = vec!["model", f.as_str(), "--toml"];
        args.extend(variant.iter().flat_map(|v| ["--variant", *v]));
        let text = String::from_utf8(run_ok(&args).stdout).unwrap();
        let original = VehicleModel::load(path, variant).unwrap();
        let again = VehicleModel::from_text(text.clone(), path, None).unwrap();
        assert_eq!(original.params(), again.params(), "{variant:?}:\n{text}");
        assert!(fingerprint(&original) == fingerprint(&again));
        let laws = |m: &VehicleModel| {
            m.nonlinear()
                .iter()
                .map(|e| (e.name.clone(), e.law.clone(), e.joint.clone()))
                .collect::<Vec<_>>()
        };
        assert_eq!(laws(&original), laws(&again));
        let stop = original
            .nonlinear()
            .iter()
            .find(|e| e.name == "extra-stop")
            .expect("the list's stop is a law of the model");
        let k = stop.law.contact_stiffness().unwrap();
        assert_eq!(k, if variant.is_some() { 8.0e6 } else { 4.0e6 });
    }
    let json = String::from_utf8(run_ok(&["--json", "model", &f]).stdout).unwrap();
    assert!(json.contains("\"bump_stop\"") && json.contains("extra-stop"));

    let bad = |edit: &dyn Fn(&str) -> String, needles: &[&str]| {
        let f = coach_with(d, &edit(STOP));
        refused(&["modes", &f], needles);
    };
    bad(
        &|s| s.replace("stiffness_n_m = 4.0e6\n", ""),
        &["element[0].stiffness_n_m", "missing"],
    );
    bad(
        &|s| s.replace("clearance_m = 0.03", "clearance_m = -0.01"),
        &["element[0].clearance_m", "-0.01"],
    );
    bad(
        &|s| format!("{s}inertance_kg = 3.0\n"),
        &[
            "element[0].inertance_kg",
            "not a parameter of type `bump_stop`",
            "clearance_m",
        ],
    );
    // A template's element cannot become a stop (its law would not be placed): add one beside.
    let f = coach_with(
        d,
        "[[element]]\nname = \"secondary-front\"\ntype = \"bump_stop\"\nclearance_m = 0.0\nstiffness_n_m = 1.0e6\n",
    );
    refused(
        &["modes", &f],
        &["element[0].type", "bump_stop", "beside it"],
    );
}

/// `railride model` gives the ends and point of the templates' elements too: a secondary from
/// the carbody at its pivot (L/2 − p/2 = 3.5 m) to its bogie, a primary from the bogie at its
/// wheelset (3.5 − 2.56/2 m) to the wheelset, an equipment mount from the carbody at the mount
/// (13 − 2/2 m) to the item; a list element keeps its own.
#[test]
fn model_lists_the_ends_of_template_elements() {
    let json = |variant: &str| -> serde_json::Value {
        let out = run_ok(&[
            "--json",
            "model",
            "vehicles/coach.toml",
            "--variant",
            variant,
        ]);
        serde_json::from_slice(&out.stdout).unwrap()
    };
    let find = |v: &serde_json::Value, name: &str| -> serde_json::Value {
        v["elements"]
            .as_array()
            .unwrap()
            .iter()
            .find(|e| e["name"] == name)
            .unwrap_or_else(|| panic!("{name} not listed"))
            .clone()
    };
    let v = json("equipment-absorber");
    for (name, from, to, x) in [
        ("secondary-front", "carbody", "bogie-front", 3.5),
        ("secondary-rear", "carbody", "bogie-rear", 22.5),
        ("primary-1", "bogie-front", "wheelset-1", 3.5 - 1.28),
        ("primary-4", "bogie-rear", "wheelset-4", 22.5 + 1.28),
        (
            "equipment-converter-mount-1",
            "carbody",
            "equipment-converter",
            12.0,
        ),
    ] {
        let e = find(&v, name);
        assert_eq!(e["from"], from, "{name}");
        assert_eq!(e["to"], to, "{name}");
        assert!(
            (e["x_m"].as_f64().unwrap() - x).abs() < 1e-12,
            "{name}: {e}"
        );
    }
    let v = json("inerter-secondary");
    let e = find(&v, "element-inerter-front");
    assert_eq!(e["to"], "bogie-front");
}
