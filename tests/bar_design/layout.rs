//! The layout search of `design-bars --minimise` (#16): the anchor pair (`--anchors`, the
//! half-spacing about the carbody centre) and the offset (`--offset`) searched with the
//! diameter.

use super::{EXTRA, run, vehicle_file};

/// The search on the file's `steel` variant at `speeds`, with `extra` options: exit code,
/// stdout, stderr.
fn search(file: &std::path::Path, speeds: &str, extra: &[&str]) -> (i32, String, String) {
    let mut args = vec![
        "--json",
        "design-bars",
        file.to_str().unwrap(),
        "--variant",
        "steel",
        "--minimise",
        "n_mvz",
        "--speeds",
        speeds,
        "--confirm-duration",
        "10",
    ];
    args.extend_from_slice(extra);
    run(&args)
}

fn json(r: (i32, String, String)) -> serde_json::Value {
    assert_eq!(r.0, 0, "{}", r.2);
    serde_json::from_str(&r.1).unwrap()
}

fn f(v: &serde_json::Value) -> f64 {
    v.as_f64().unwrap()
}

/// A one-point anchors/offset range at the file's layout (the `steel` variant: anchors 8.5 and
/// 17.5 m on the 26-m carbody, half-spacing 4.5 m; offset 1.5 m) gives the diameter-only
/// search's output byte for byte. And the bar length follows the anchors: at half-spacing 3.5 m
/// each grid design's mass is `count·ρ·(π·d²/4)·7 m` (to rounding).
#[test]
fn one_point_layout_equals_diameter_only_search() {
    let dir = tempfile::tempdir().unwrap();
    let file = vehicle_file(dir.path(), EXTRA);
    let d = ["--diameters", "0.04:0.12:0.04"];
    let plain = search(&file, "250", &d);
    assert_eq!(plain.0, 0, "{}", plain.2);
    for layout in [
        &["--anchors", "4.5", "--offset", "1.5"][..],
        &["--anchors", "4.5:4.5:1", "--offset", "1.5:1.5:0.1"][..],
    ] {
        let r = search(&file, "250", &[&d[..], layout].concat());
        assert_eq!(r.0, 0, "{}", r.2);
        assert_eq!(r.1, plain.1, "{layout:?}");
    }
    let v = json(plain);
    let l = &v["result"]["best"]["layout"];
    assert_eq!((f(&l["x1_m"]), f(&l["x2_m"])), (8.5, 17.5));
    assert_eq!(f(&l["offset_m"]), 1.5);
    let short = json(search(
        &file,
        "250",
        &[&d[..], &["--anchors", "3.5"]].concat(),
    ));
    for c in short["result"]["grid"].as_array().unwrap() {
        let d = f(&c["diameter_m"]);
        let want = 2.0 * 7850.0 * std::f64::consts::PI * d * d / 4.0 * 7.0;
        let got = f(&c["added_mass_kg"]);
        assert!((got - want).abs() <= 1e-12 * want, "{d}: {got} vs {want}");
        assert_eq!(
            (f(&c["layout"]["x1_m"]), f(&c["layout"]["x2_m"])),
            (9.5, 16.5)
        );
    }
}

/// The optimiser against a brute force over anchors × diameter. Under a 1000-kg cap the
/// coach's comfort improves with the bars' size at every anchor spacing, so each spacing's
/// best is the heaviest bar the cap allows, and the spacings trade length against section
/// (measured: the best of half-spacings 3.5–8.5 m is 4.5 m, N_MV^Z ≈ 0.581; 5.5 m is 0.1 %
/// worse, 3.5 m 5 %). The brute force (1-mm diameter grid at every spacing)
/// and the optimiser (20-mm grid, then each spacing's golden refinement) agree on the
/// spacing, on the diameter within the fine grid's step, and the optimiser's objective is no
/// worse than the brute force's best grid point.
#[test]
fn layout_search_against_brute_force() {
    let dir = tempfile::tempdir().unwrap();
    let file = vehicle_file(dir.path(), EXTRA);
    let common = ["--anchors", "3.5:8.5:1", "--max-added-mass-kg", "1000"];
    let opt = json(search(
        &file,
        "200:300:100",
        &[
            &common[..],
            &["--diameters", "0.02:0.20:0.02", "--jobs", "2"],
        ]
        .concat(),
    ));
    let brute = json(search(
        &file,
        "200:300:100",
        &[&common[..], &["--diameters", "0.06:0.11:0.001"]].concat(),
    ));
    let best = brute["result"]["grid"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|c| f(&c["added_mass_kg"]) <= 1000.0)
        .min_by(|a, b| f(&a["objective"]).total_cmp(&f(&b["objective"])))
        .unwrap()
        .clone();
    let o = &opt["result"]["best"];
    assert_eq!(o["layout"], best["layout"]);
    let (d_opt, d_brute) = (f(&o["diameter_m"]), f(&best["diameter_m"]));
    assert!((d_opt - d_brute).abs() <= 1e-3, "{d_opt} vs {d_brute}");
    assert!(f(&o["objective"]) <= f(&best["objective"]) + 1e-12);
    assert!(f(&o["added_mass_kg"]) <= 1000.0);
    // The Pareto front is over every layout's candidates.
    let layouts: std::collections::BTreeSet<String> = opt["result"]["pareto"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["layout"].to_string())
        .collect();
    assert!(layouts.len() > 1, "{layouts:?}");
}

/// `--jobs 1` and `--jobs 2` print the same bytes over anchors × offset × diameter.
#[test]
fn layout_search_jobs_identical() {
    let dir = tempfile::tempdir().unwrap();
    let file = vehicle_file(dir.path(), EXTRA);
    let args = [
        "--diameters",
        "0.04:0.12:0.04",
        "--anchors",
        "5.5:8.5:1.5",
        "--offset",
        "1.0:1.5:0.5",
    ];
    let one = search(&file, "250", &[&args[..], &["--jobs", "1"]].concat());
    let two = search(&file, "250", &[&args[..], &["--jobs", "2"]].concat());
    assert_eq!(one.0, 0, "{}", one.2);
    assert_eq!(one.1, two.1);
    let v = json(one);
    assert_eq!(v["result"]["grid"].as_array().unwrap().len(), 3 * 2 * 3);
}

/// Bad ranges → exit 2 naming the option, the value and the rule: anchors beyond the bogie
/// pivots (half-spacing ≤ a_c = 9.5 m), non-positive, empty, zero step, not numbers; offsets
/// not positive or beyond 10 m.
#[test]
fn layout_bad_ranges_named() {
    let dir = tempfile::tempdir().unwrap();
    let file = vehicle_file(dir.path(), EXTRA);
    for (extra, want) in [
        (
            ["--anchors", "3:12:1"],
            vec!["--anchors", "3:12:1", "pivots", "9.5"],
        ),
        (["--anchors", "-1:3:1"], vec!["--anchors", "-1:3:1", "> 0"]),
        (["--anchors", "0"], vec!["--anchors", "> 0"]),
        (["--anchors", "5:3:1"], vec!["--anchors", "empty range"]),
        (["--anchors", "4:5:0"], vec!["--anchors", "STEP"]),
        (["--anchors", "4:x:1"], vec!["--anchors", "A:B:STEP"]),
        (["--offset", "0:1:0.5"], vec!["--offset", "0:1:0.5", "> 0"]),
        (["--offset", "1:20:1"], vec!["--offset", "≤ 10"]),
        (["--offset", "NaN"], vec!["--offset", "finite"]),
    ] {
        let (code, _, err) = search(&file, "250", &extra);
        assert_eq!(code, 2, "{extra:?}: {err}");
        for w in want {
            assert!(err.contains(w), "{extra:?}: {err}");
        }
        assert!(!err.contains("panicked"), "{err}");
    }
}
