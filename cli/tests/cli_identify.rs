//! `railride identify`: the shipped demonstrator test campaign (two frequencies, two free
//! parameters: an exact fit), its JSON report and the updated vehicle file; and exit status 2
//! naming the file, the row or the field for each class of bad input (an unknown variant or
//! mode, a path that is not a numeric parameter, bounds that exclude the start, an FRF curve
//! with non-increasing frequencies).

#[path = "../../tests/common/mod.rs"]
mod common;

use assert_cmd::Command;

fn run(args: &[&str]) -> (i32, String, String) {
    let out = Command::cargo_bin("railride")
        .unwrap()
        .current_dir(common::root())
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

const VEHICLE: &str = "vehicles/demonstrator.toml";
const EXAMPLE: &str = "examples/demonstrator-test.toml";

/// The shipped example: both measured frequencies met (two parameters, two targets), the
/// plate's EI up and the support's modulus down, standard errors from the ±0.5 %, and an
/// updated file that `railride modes` loads and that has the measured frequencies.
#[test]
fn shipped_example_fits_and_writes_the_updated_vehicle() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("updated.toml");
    let (code, stdout, err) = run(&[
        "--json",
        "identify",
        VEHICLE,
        EXAMPLE,
        "--output",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let r: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let params = r["parameters"].as_array().unwrap();
    assert_eq!(params.len(), 2);
    assert_eq!(params[0]["path"], "carbody.bending_stiffness_n_m2");
    assert!(params[0]["change_percent"].as_f64().unwrap() > 0.0);
    assert!(params[1]["change_percent"].as_f64().unwrap() < 0.0);
    for p in params {
        assert!(p["standard_error"].as_f64().unwrap() > 0.0);
    }
    for t in r["targets"].as_array().unwrap() {
        assert!(t["residual"].as_f64().unwrap().abs() < 1e-3, "{t}");
    }
    assert!(r["evaluations"].as_u64().unwrap() > 0);
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(
        text.starts_with("# Updated by `railride identify` from examples/demonstrator-test.toml")
    );
    assert!(text.contains("first bending, no bars"));
    for (variant, f) in [("base", 9.012), ("bars", 13.44)] {
        let (code, stdout, err) = run(&[
            "--json",
            "modes",
            out.to_str().unwrap(),
            "--variant",
            variant,
        ]);
        assert_eq!(code, 0, "{err}");
        let m: serde_json::Value = serde_json::from_str(&stdout).unwrap();
        let first = m["modes"][0]["frequency_hz"].as_f64().unwrap();
        assert!((first / f - 1.0).abs() < 1e-5, "{variant}: {first}");
    }
    // The human report names what moved and the warnings section.
    let (code, stdout, err) = run(&["identify", VEHICLE, EXAMPLE]);
    assert_eq!(code, 0, "{err}");
    assert!(
        stdout.contains("carbody.bending_stiffness_n_m2"),
        "{stdout}"
    );
    assert!(stdout.contains("first bending, bars"), "{stdout}");
}

/// `--validate`: targets not fitted are evaluated on the updated model and reported.
#[test]
fn validate_reports_targets_not_fitted() {
    let dir = tempfile::tempdir().unwrap();
    let other = dir.path().join("other.toml");
    std::fs::write(
        &other,
        "[[target]]\nname = \"second symmetric, bars\"\nvariant = \"bars\"\nkind = \"frequency\"\nmode = \"carbody symmetric\"\norder = 2\nvalue = 50.0\nrelative_sigma = 0.01\n",
    )
    .unwrap();
    let (code, stdout, err) = run(&[
        "--json",
        "identify",
        VEHICLE,
        EXAMPLE,
        "--validate",
        other.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let r: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let v = &r["validation"]["targets"][0];
    assert_eq!(v["name"], "second symmetric, bars");
    assert!(v["model"].as_f64().unwrap() != v["model_start"].as_f64().unwrap());
}

/// Writes `targets` (and the files in `extra`) to a temporary directory, runs identify on the
/// demonstrator with `args`: exit 2, no panic, and the message has every fragment of `expect`.
fn bad(targets: &str, extra: &[(&str, &str)], args: &[&str], expect: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("t.toml");
    std::fs::write(&path, targets).unwrap();
    for (name, text) in extra {
        std::fs::write(dir.path().join(name), text).unwrap();
    }
    let mut all = vec!["identify", VEHICLE, path.to_str().unwrap()];
    all.extend_from_slice(args);
    let (code, _, err) = run(&all);
    assert_eq!(code, 2, "{targets}: {err}");
    assert!(!err.contains("panicked"), "{err}");
    for e in expect {
        assert!(err.contains(e), "message lacks {e:?}: {err}");
    }
}

const ONE: &str = "[[free]]\npath = \"carbody.bending_stiffness_n_m2\"\n\n[[target]]\nkind = \"frequency\"\nmode = \"carbody symmetric\"\nvalue = 9.0\nrelative_sigma = 0.005\n";

#[test]
fn unknown_variant_is_refused() {
    bad(
        &ONE.replace("kind =", "variant = \"barz\"\nkind ="),
        &[],
        &[],
        &["t.toml", "target[0].variant", "barz", "base, bars"],
    );
}

#[test]
fn unknown_mode_is_refused() {
    bad(
        &ONE.replace("carbody symmetric", "carbody twist"),
        &[],
        &[],
        &[
            "t.toml",
            "target[0].mode",
            "carbody twist",
            "carbody bending 1 (symmetric)",
        ],
    );
    bad(
        &ONE.replace("value = 9.0", "order = 99\nvalue = 9.0"),
        &[],
        &[],
        &["t.toml", "target[0].order", "99"],
    );
}

#[test]
fn path_that_is_not_numeric_is_refused() {
    bad(
        &ONE.replace("carbody.bending_stiffness_n_m2", "system_damping.elements"),
        &[],
        &[],
        &[
            "t.toml",
            "free[0].path",
            "system_damping.elements",
            "not a numeric parameter",
        ],
    );
    bad(
        ONE,
        &[],
        &["--free", "description"],
        &["command line", "--free", "description"],
    );
}

#[test]
fn bounds_excluding_the_start_are_refused() {
    bad(
        ONE,
        &[],
        &["--free", "carbody.bending_stiffness_n_m2=7000:9000"],
        &["--free", "must contain the start value 6402.7"],
    );
    bad(
        &ONE.replace("\n\n[[target]]", "\nlo = 7000.0\nhi = 9000.0\n\n[[target]]"),
        &[],
        &[],
        &["t.toml", "free[0].path", "must contain the start value"],
    );
    bad(
        ONE,
        &[],
        &["--free", "carbody.mass_kg=9:1"],
        &["--free", "lo < hi"],
    );
}

#[test]
fn frf_curve_with_non_increasing_frequencies_is_refused() {
    let targets = "[[free]]\npath = \"carbody.bending_stiffness_n_m2\"\n\n[[target]]\nkind = \"frf_curve\"\nfile = \"c.csv\"\nforce_at_m = 1.3\nresponse_at_m = 1.3\nmagnitude_relative_sigma = 0.02\n";
    bad(
        targets,
        &[(
            "c.csv",
            "frequency_hz,magnitude\n8.0,0.1\n9.0,0.2\n8.5,0.1\n",
        )],
        &[],
        &[
            "c.csv",
            "row 3 (line 4).frequency_hz",
            "8.5",
            "increase strictly",
        ],
    );
}

#[test]
fn unknown_keys_and_missing_uncertainty_are_refused() {
    bad(
        &ONE.replace("kind =", "colour = 1\nkind ="),
        &[],
        &[],
        &["t.toml", "colour"],
    );
    bad(
        &ONE.replace("relative_sigma = 0.005\n", ""),
        &[],
        &[],
        &["t.toml", "target[0].sigma", "uncertainty"],
    );
}
