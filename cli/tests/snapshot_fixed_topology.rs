//! Snapshot test (railride against its own stored output, not an independent value): the open
//! model (bodies and force elements) reproduces what the fixed-topology model gave for every vehicle and variant shipped before it. `modes`, `frf` and `spectrum` of
//! that model are stored in `tests/data/regression/` (captured with its binary before the
//! refactoring); `simulate` was captured after the trace time-axis fix alone (the fix moves the
//! record one sample earlier, so it legitimately changes `simulate`). Every number must agree to
//! 1e-9 relative (the refactoring only reorders a few sums), strings exactly.

#[path = "../../tests/common/mod.rs"]
mod common;

use serde_json::Value;

/// (stored file stem, arguments).
fn cases() -> Vec<(String, Vec<String>)> {
    let mut out = Vec::new();
    let s = |v: &[&str]| v.iter().map(|x| x.to_string()).collect::<Vec<_>>();
    for v in ["base", "bars-10hz", "bars-12hz", "bars-14hz", "rigid"] {
        let mut variant = Vec::new();
        if v != "base" {
            variant = s(&["--variant", v]);
        }
        let coach = "vehicles/coach.toml";
        let track = "tracks/ore-b176-low.toml";
        let with = |args: &[&str]| [s(args), variant.clone()].concat();
        out.push((format!("coach-{v}-modes"), with(&["modes", coach])));
        out.push((
            format!("coach-{v}-frf"),
            with(&[
                "frf",
                coach,
                "--speed",
                "200",
                "--response-at",
                "13",
                "--points",
                "400",
            ]),
        ));
        out.push((
            format!("coach-{v}-frf-force"),
            with(&[
                "frf",
                coach,
                "--force-at",
                "13",
                "--response-at",
                "5",
                "--points",
                "400",
            ]),
        ));
        out.push((
            format!("coach-{v}-spectrum"),
            with(&["spectrum", coach, track, "--speed", "200"]),
        ));
        out.push((
            format!("coach-{v}-simulate"),
            with(&[
                "simulate",
                coach,
                track,
                "--speed",
                "200",
                "--duration",
                "20",
            ]),
        ));
    }
    for v in ["base", "bars"] {
        let mut variant = Vec::new();
        if v != "base" {
            variant = s(&["--variant", v]);
        }
        // The demonstrator as it was before issue #12 changed its modulus (E, not plane strain)
        // and its anchorage (from the support's geometry): a frozen copy, so that this test keeps
        // checking the refactoring, not the new data.
        let demo = "tests/data/regression/demonstrator.toml";
        let with = |args: &[&str]| [s(args), variant.clone()].concat();
        out.push((format!("demonstrator-{v}-modes"), with(&["modes", demo])));
        out.push((
            format!("demonstrator-{v}-frf-force"),
            with(&[
                "frf",
                demo,
                "--force-at",
                "1.3",
                "--response-at",
                "1.3",
                "--fmin",
                "5",
                "--fmax",
                "200",
                "--points",
                "400",
            ]),
        ));
    }
    let m = "vehicles/manchester.toml";
    let track = "tracks/ore-b176-low.toml";
    out.push(("manchester-base-modes".into(), s(&["modes", m])));
    out.push((
        "manchester-base-frf".into(),
        s(&[
            "frf",
            m,
            "--speed",
            "200",
            "--response-at",
            "12",
            "--points",
            "400",
        ]),
    ));
    out.push((
        "manchester-base-spectrum".into(),
        s(&["spectrum", m, track, "--speed", "200"]),
    ));
    out.push((
        "manchester-base-simulate".into(),
        s(&["simulate", m, track, "--speed", "200", "--duration", "20"]),
    ));
    out
}

/// Compares `got` with `want`; returns the largest relative difference of the numbers, and
/// records structural differences in `errors`.
fn compare(got: &Value, want: &Value, path: &str, errors: &mut Vec<String>) -> f64 {
    match (got, want) {
        (Value::Object(a), Value::Object(b)) => {
            let mut worst: f64 = 0.0;
            for (k, w) in b {
                match a.get(k) {
                    Some(g) => worst = worst.max(compare(g, w, &format!("{path}.{k}"), errors)),
                    None => errors.push(format!("{path}.{k} missing")),
                }
            }
            worst
        }
        (Value::Array(a), Value::Array(b)) => {
            if a.len() != b.len() {
                errors.push(format!("{path}: length {} vs {}", a.len(), b.len()));
                return 0.0;
            }
            a.iter()
                .zip(b)
                .enumerate()
                .map(|(i, (g, w))| compare(g, w, &format!("{path}[{i}]"), errors))
                .fold(0.0, f64::max)
        }
        (Value::Number(g), Value::Number(w)) => {
            let (g, w) = (g.as_f64().unwrap(), w.as_f64().unwrap());
            if g == w {
                return 0.0;
            }
            let d = (g - w).abs() / g.abs().max(w.abs());
            if d > 1e-9 {
                errors.push(format!("{path}: {g} vs {w} (relative {d:e})"));
            }
            d
        }
        // #28 names the bodies a mode moves: labels compare by their class.
        (Value::String(g), Value::String(w)) if path.ends_with(".label") => {
            if common::class_label(g) != *w {
                errors.push(format!("{path}: {g} vs {w}"));
            }
            0.0
        }
        (g, w) => {
            if g != w {
                errors.push(format!("{path}: {g} vs {w}"));
            }
            0.0
        }
    }
}

/// Every stored result is reproduced to 1e-9 relative.
#[test]
fn snapshot_of_the_fixed_topology_model_is_reproduced_for_shipped_vehicles() {
    let dir = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
        .join("tests/data/regression");
    let mut errors = Vec::new();
    let mut worst: f64 = 0.0;
    for (name, args) in cases() {
        let want: Value = serde_json::from_str(
            &std::fs::read_to_string(dir.join(format!("{name}.json"))).unwrap(),
        )
        .unwrap();
        let mut all = args.clone();
        all.push("--json".into());
        let refs: Vec<&str> = all.iter().map(String::as_str).collect();
        let out = common::run_ok(&refs);
        let got: Value = serde_json::from_slice(&out.stdout).unwrap();
        worst = worst.max(compare(&got, &want, &name, &mut errors));
    }
    eprintln!("largest relative difference {worst:e}");
    assert!(errors.is_empty(), "{}", errors.join("\n"));
}
