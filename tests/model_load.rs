//! Loading a vehicle file: every variant is validated at load, only the variants asked for are
//! sized and built, and the first-bending evaluations of the sizing are memoised per file. The
//! memo and the shared load must give the same models, bit for bit, as a variant loaded alone
//! with every evaluation made afresh (the reference path): a memo hit returns the value the
//! same build computed, so any difference is a bug, and the comparisons are exact.

use std::path::{Path, PathBuf};

use railride::model::assembly::CarbodyRep;
use railride::model::design::{self, Evaluations, carbody_mass_kg, first_bending_at};
use railride::model::{VehicleModel, build};

fn vehicles() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("vehicles");
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    v.sort();
    v
}

fn coach() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("vehicles/coach.toml")
}

fn assert_same_model(a: &VehicleModel, b: &VehicleModel) {
    let what = format!("{} {}", a.name(), a.variant());
    assert_eq!(a.variant(), b.variant());
    assert_eq!(a.params(), b.params(), "{what}: parameters (bars as sized)");
    let (s, t) = (a.system(), b.system());
    assert_eq!(s.mass, t.mass, "{what}: mass");
    assert_eq!(s.stiffness, t.stiffness, "{what}: stiffness");
    assert_eq!(s.damping, t.damping, "{what}: damping");
    assert_eq!(s.hysteretic, t.hysteretic, "{what}: hysteretic");
    let f = |m: &VehicleModel| -> Vec<u64> {
        m.modes().iter().map(|x| x.frequency_hz.to_bits()).collect()
    };
    assert_eq!(f(a), f(b), "{what}: system modes");
    assert_eq!(
        a.carbody_first_bending_hz().map(f64::to_bits),
        b.carbody_first_bending_hz().map(f64::to_bits),
        "{what}: first bending"
    );
}

/// Every variant of every shipped vehicle, loaded together by `load_variants` (one parse, one
/// validation, evaluations shared, built in parallel), equals the same variant loaded alone.
#[test]
fn load_variants_equals_load_one_by_one_on_every_shipped_vehicle() {
    for path in vehicles() {
        let names = VehicleModel::variant_names(&path).unwrap();
        let mut asked: Vec<Option<&str>> = vec![None];
        asked.extend(names.iter().map(|n| Some(n.as_str())));
        let together = VehicleModel::load_variants(&path, &asked, &[]).unwrap();
        assert_eq!(together.len(), asked.len());
        for (m, v) in together.iter().zip(&asked) {
            let alone = VehicleModel::load(&path, *v).unwrap();
            assert_same_model(m, &alone);
        }
    }
}

/// The bar variants of the coach that differ only in their target share the bracket: checking
/// `bars-10hz` and then `bars-14hz` builds the model twice (bars of zero stiffness, rigid bars),
/// not four times; a model not yet evaluated is built; the values are those of a fresh
/// evaluation; sizing with the shared memo equals sizing afresh.
#[test]
fn evaluations_are_made_once_per_distinct_model() {
    let ev = Evaluations::new();
    let (_, _, p10) = design::design_params(&coach(), Some("bars-10hz"), &[]).unwrap();
    let (_, _, p14) = design::design_params(&coach(), Some("bars-14hz"), &[]).unwrap();
    let (_, _, p12) = design::design_params(&coach(), Some("bars-12hz"), &[]).unwrap();
    design::check_reachable(&ev, &p10, 10.0, "coach", "variant[0]").unwrap();
    assert_eq!(ev.builds(), 2);
    design::check_reachable(&ev, &p14, 14.0, "coach", "variant[2]").unwrap();
    assert_eq!(ev.builds(), 2, "bars-14hz has the bracket of bars-10hz");
    let f0 = ev.first_bending_at(&p14, 0.0).unwrap();
    assert_eq!(ev.builds(), 2);
    assert_eq!(f0.to_bits(), first_bending_at(&p14, 0.0).unwrap().to_bits());
    let f1 = ev.first_bending_at(&p14, 1.0e8).unwrap();
    assert_eq!(ev.builds(), 3, "a new stiffness is a new model");
    assert_eq!(
        f1.to_bits(),
        first_bending_at(&p14, 1.0e8).unwrap().to_bits()
    );
    assert!(
        f1 > f0,
        "stiffer bars raise the bending frequency: {f1} vs {f0}"
    );

    let shared = design::size_bars(&ev, &p12, 12.0, "coach", "bars.target_bending_hz").unwrap();
    let fresh = design::size_bars(
        &Evaluations::new(),
        &p12,
        12.0,
        "coach",
        "bars.target_bending_hz",
    )
    .unwrap();
    assert_eq!(
        shared.effective_stiffness_n_m.to_bits(),
        fresh.effective_stiffness_n_m.to_bits()
    );
    assert_eq!(shared.achieved_hz.to_bits(), fresh.achieved_hz.to_bits());
    assert_eq!(shared.evaluations, fresh.evaluations);
    assert_eq!(shared.bars, fresh.bars);
}

/// The carbody mass of a bar design, taken from the assembled structure without solving for
/// modes, equals the mass of the model built without bars (the reference: the whole build),
/// for a beam, a rigid variant of a beam and an imported FE carbody.
#[test]
fn carbody_mass_without_modes_equals_the_built_model() {
    let cases = [
        ("coach.toml", None),
        ("coach.toml", Some("bars-12hz-steel")),
        ("coach.toml", Some("rigid")),
        ("demonstrator-fe.toml", None),
        ("demonstrator.toml", None),
    ];
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("vehicles");
    for (file, variant) in cases {
        let p = VehicleModel::load(&dir.join(file), variant)
            .unwrap()
            .params()
            .clone();
        let mut q = p.clone();
        q.bars = None;
        let reference = match build(&q).unwrap().carbody {
            CarbodyRep::Modal(m) => m.mass_kg,
            CarbodyRep::Imported(m) => m.mass_kg,
            CarbodyRep::Rigid { mass_kg, .. } => mass_kg,
        };
        let fast = carbody_mass_kg(&p).unwrap();
        assert_eq!(fast.to_bits(), reference.to_bits(), "{file} {variant:?}");
    }
}

/// Validation at load does not depend on how the variants are loaded: an unreachable target in
/// a variant that is not built fails the load naming that variant; in a variant that is built,
/// its sizing refuses it naming `bars.target_bending_hz`.
#[test]
fn an_unreachable_target_fails_the_shared_load() {
    let text = std::fs::read_to_string(coach()).unwrap().replace(
        "name = \"bars-12hz\"\n",
        "name = \"bars-12hz\"\nbars_target_bending_hz = 40.0\n",
    );
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("coach.toml");
    std::fs::write(&path, text).unwrap();
    let others = VehicleModel::load_variants(&path, &[None, Some("rigid")], &[])
        .unwrap_err()
        .to_string();
    assert!(
        others.contains("variant[1].bars_target_bending_hz") && others.contains("40"),
        "{others}"
    );
    let built = VehicleModel::load_variants(&path, &[None, Some("bars-12hz")], &[])
        .unwrap_err()
        .to_string();
    assert!(
        built.contains("bars.target_bending_hz") && built.contains("target is above"),
        "{built}"
    );
    let alone = VehicleModel::load(&path, Some("bars-12hz"))
        .unwrap_err()
        .to_string();
    assert_eq!(built, alone);
}
