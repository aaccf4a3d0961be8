//! Vehicle-file features: variants (add, remove, resize bars; rigid carbody), segments, point
//! masses, anchorage in series, elastic wheelsets, determinism across threads.

use std::path::Path;

use railride::model::VehicleModel;

const BASE: &str = r#"
[carbody]
length_m = 20.0
mass_kg = 20000.0
bending_stiffness_n_m2 = 1.5e9
elements = 20

[bogies]
pivot_distance_m = 14.0
wheelbase_m = 2.5
frame_mass_kg = 2500.0
frame_pitch_inertia_kg_m2 = 1500.0
secondary_stiffness_n_m = 1.0e6
secondary_damping_n_s_m = 3.0e4
primary_stiffness_n_m = 2.0e6
primary_damping_n_s_m = 2.0e4
"#;

const BARS: &str = r#"
[bars]
count = 2
x1_m = 6.0
x2_m = 14.0
offset_m = 1.2
youngs_modulus_pa = 210.0e9
diameter_m = 0.05
anchor_stiffness_n_m = 5.0e8
"#;

fn load(text: &str, variant: Option<&str>) -> VehicleModel {
    VehicleModel::from_text(text.to_string(), Path::new("variants.toml"), variant).unwrap()
}

fn first(text: &str, variant: Option<&str>) -> f64 {
    load(text, variant).carbody_first_bending_hz().unwrap()
}

/// The effective stiffness is the bar and both anchorages in series:
/// 1/k_eff = 1/(E·π·d²/4/l) + 2/k_anchor (1e-12).
#[test]
fn anchorage_in_series_with_bar() {
    let m = load(&format!("{BASE}{BARS}"), None);
    let k_bar = 210e9 * std::f64::consts::PI * 0.05f64.powi(2) / 4.0 / 8.0;
    let k_eff = 1.0 / (1.0 / k_bar + 2.0 / 5.0e8);
    let got = m.bars().unwrap().effective_stiffness_n_m;
    assert!((got - k_eff).abs() / k_eff < 1e-12, "{got} vs {k_eff}");
}

/// Variants: `remove_bars` gives the bare vehicle, `bars_axial_stiffness_n_m` equals the same
/// stiffness written in the base, `bars_diameter_m` equals the diameter in the base, and
/// `[variant.bars]` adds bars to a bare base (all 1e-12: the same model built two ways).
#[test]
fn variant_overrides_equal_direct_definitions() {
    let with_bars = format!("{BASE}{BARS}");
    let text = format!(
        "{with_bars}\n[[variant]]\nname = \"none\"\nremove_bars = true\n\
         [[variant]]\nname = \"stiff\"\nbars_axial_stiffness_n_m = 3.0e8\n\
         [[variant]]\nname = \"thin\"\nbars_diameter_m = 0.03\n"
    );
    let same = |a: f64, b: f64| assert!((a - b).abs() / b < 1e-12, "{a} vs {b}");
    same(first(&text, Some("none")), first(BASE, None));
    let direct = with_bars.replace("diameter_m = 0.05", "axial_stiffness_n_m = 3.0e8");
    same(first(&text, Some("stiff")), first(&direct, None));
    same(
        first(&text, Some("thin")),
        first(&with_bars.replace("0.05", "0.03"), None),
    );
    let added = format!(
        "{BASE}\n[[variant]]\nname = \"add\"\n{}",
        BARS.replace("[bars]", "[variant.bars]")
    );
    same(first(&added, Some("add")), first(&with_bars, None));
    // Stiffer bars raise the first bending mode; thinner ones raise it less.
    assert!(first(&text, Some("thin")) < first(&text, None));
    assert!(first(&text, Some("none")) < first(&text, Some("thin")));
}

/// A variant sized by `bars_target_bending_hz` reaches its target (0.01 % bisection; 1e-3).
#[test]
fn variant_sized_by_target() {
    let text = format!("{BASE}{BARS}\n[[variant]]\nname = \"t\"\nbars_target_bending_hz = 13.0\n");
    let f = first(&text, Some("t"));
    assert!((f - 13.0).abs() / 13.0 < 1e-3, "{f}");
}

/// Two segments with the uniform properties equal the uniform beam (1e-10: the mesh nodes are
/// the same when the segment boundary falls on a uniform-mesh node).
#[test]
fn identical_segments_equal_uniform_beam() {
    let seg = BASE.replace("mass_kg = 20000.0\n", "mass_per_length_kg_m = 1000.0\n").replace(
        "elements = 20\n",
        "elements = 20\n[[carbody.segment]]\nfrom_m = 0.0\nto_m = 10.0\n[[carbody.segment]]\nfrom_m = 10.0\nto_m = 20.0\n",
    );
    let (a, b) = (first(&seg, None), first(BASE, None));
    assert!((a - b).abs() / b < 1e-10, "{a} vs {b}");
}

/// A central point mass lowers the first bending mode; the rigid variant's mass includes it
/// (the rigid-body bounce frequency falls by about sqrt(m/(m + Δm)); 2 % for the suspension
/// coupling).
#[test]
fn point_mass_and_rigid_variant() {
    let heavy = BASE.replace(
        "elements = 20\n",
        "elements = 20\n[[carbody.point_mass]]\nx_m = 10.0\nmass_kg = 5000.0\n",
    );
    assert!(first(&heavy, None) < first(BASE, None));
    let rigid = |t: &str| {
        let text = format!("{t}\n[[variant]]\nname = \"r\"\nrigid_carbody = true\n");
        let m = load(&text, Some("r"));
        assert!(m.carbody_first_bending_hz().is_none());
        m.modes()
            .iter()
            .find(|x| x.label == "carbody bounce")
            .unwrap()
            .frequency_hz
    };
    let ratio = rigid(&heavy) / rigid(BASE);
    let expected = (20000.0f64 / 25000.0).sqrt();
    assert!(
        (ratio - expected).abs() / expected < 0.02,
        "{ratio} vs {expected}"
    );
}

/// Elastic wheelsets add four wheelset coordinates and modes near
/// sqrt((k_c + k_p)/m_w)/2π (the contact spring dominates; 2 %).
#[test]
fn elastic_wheelsets() {
    let text = BASE.replace(
        "primary_damping_n_s_m = 2.0e4\n",
        "primary_damping_n_s_m = 2.0e4\nwheelset_mass_kg = 1500.0\ncontact_stiffness_n_m = 2.8e9\n",
    );
    let m = load(&text, None);
    let wheelset: Vec<f64> = m
        .modes()
        .iter()
        .filter(|x| x.class == railride::model::system::ModeClass::Wheelset)
        .map(|x| x.frequency_hz)
        .collect();
    assert_eq!(wheelset.len(), 4);
    // Each named by the wheelsets it moves (one, or several with their relative sign).
    let mut labels: Vec<String> = m
        .modes()
        .iter()
        .filter(|x| x.class == railride::model::system::ModeClass::Wheelset)
        .map(|x| x.label.clone())
        .collect();
    labels.sort();
    labels.dedup();
    assert_eq!(labels.len(), 4, "{labels:?}");
    assert!(
        labels.iter().all(|l| l.starts_with("wheelset (")),
        "{labels:?}"
    );
    let expected = ((2.8e9f64 + 2.0e6) / 1500.0).sqrt() / (2.0 * std::f64::consts::PI);
    for f in wheelset {
        assert!((f - expected).abs() / expected < 0.02, "{f} vs {expected}");
    }
    assert!(m.outputs().iter().any(|o| o.name == "wheelset-4_bounce_m"));
}

/// Models built on several threads at once are identical to one built alone (bit for bit).
#[test]
fn build_is_deterministic_across_threads() {
    let text = format!("{BASE}{BARS}");
    let reference = load(&text, None);
    let handles: Vec<_> = (0..4)
        .map(|_| {
            let t = text.clone();
            std::thread::spawn(move || load(&t, None))
        })
        .collect();
    for h in handles {
        let m = h.join().unwrap();
        assert_eq!(m.system().stiffness, reference.system().stiffness);
        assert_eq!(m.system().damping_time, reference.system().damping_time);
        let f: Vec<f64> = m.modes().iter().map(|x| x.frequency_hz).collect();
        let g: Vec<f64> = reference.modes().iter().map(|x| x.frequency_hz).collect();
        assert_eq!(f, g);
    }
}
