//! `railride study` on the coach: the one-at-a-time sets equal `spectrum --set` runs, every
//! paired benefit is the difference of its two runs, `--jobs 1/2` and sharded-and-merged runs
//! give the same bytes, `--set` equals editing the file, and bad input exits 2.

#[path = "../../tests/common/mod.rs"]
mod common;

use common::{refused, run_ok};
use serde_json::Value;

const C2: &str = "bogies.secondary_damping_n_s_m~normal(4e4,4e3)";
const MASS: &str = "carbody.mass_kg~uniform(33000,35000)";

fn json(args: &[&str]) -> Value {
    let out = run_ok(args);
    serde_json::from_slice(&out.stdout).unwrap()
}

fn study(extra: &[&str]) -> Vec<String> {
    let mut a: Vec<String> = [
        "study",
        "--speeds",
        "200",
        "--sample",
        C2,
        "--sample",
        MASS,
        "--samples",
        "8",
        "--quiet",
    ]
    .map(String::from)
    .to_vec();
    a.extend(extra.iter().map(|s| s.to_string()));
    a
}

fn args(v: &[String]) -> Vec<&str> {
    v.iter().map(String::as_str).collect()
}

/// The study's run of `set` and `variant` at the first position.
fn n_mvz(doc: &Value, set: usize, variant: &str) -> f64 {
    doc["runs"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["set"] == set && r["variant"] == variant)
        .map(|r| r["positions"][0]["n_mvz"].as_f64().unwrap())
        .unwrap()
}

/// The one-at-a-time values are `spectrum` with the same settings (the same code path: equal
/// bits), so their difference is the hand finite difference; each paired benefit is
/// `base − variant` of its set, and the answer's mean is their mean (to rounding, 1e-12).
#[test]
fn one_at_a_time_and_paired_benefits_match_their_runs() {
    let doc = json(&args(&study(&["--json"])));
    let sets = doc["plan"]["sets"].as_u64().unwrap() as usize;
    assert_eq!(sets, 8);
    let answer = doc["answers"]
        .as_array()
        .unwrap()
        .iter()
        .find(|a| a["variant"] == "bars-12hz" && a["index"] == "n_mvz" && a["position"] == "centre")
        .unwrap()
        .clone();
    // Paired benefits.
    let benefits: Vec<f64> = (0..sets)
        .map(|s| n_mvz(&doc, s, "base") - n_mvz(&doc, s, "bars-12hz"))
        .collect();
    let mean = benefits.iter().sum::<f64>() / sets as f64;
    let got = answer["benefit"]["mean"].as_f64().unwrap();
    assert!((got - mean).abs() <= 1e-12 * mean.abs(), "{got} vs {mean}");
    let better = benefits.iter().filter(|b| **b > 0.0).count() as f64 / sets as f64;
    assert_eq!(answer["probability_better"].as_f64().unwrap(), better);
    // One at a time: the secondary damping at its P5 and P95, the mass at its median.
    let oat = &answer["oat"][0];
    assert_eq!(oat["path"], "bogies.secondary_damping_n_s_m");
    let mass_median = "carbody.mass_kg=34000";
    for (k, value) in oat["values"].as_array().unwrap().iter().enumerate() {
        let set = format!("bogies.secondary_damping_n_s_m={}", value.as_f64().unwrap());
        let s = json(&[
            "spectrum",
            "--variant",
            "bars-12hz",
            "--speed",
            "200",
            "--set",
            &set,
            "--set",
            mass_median,
            "--json",
        ]);
        let by_hand = s["positions"][0]["n_mvz"].as_f64().unwrap();
        assert_eq!(oat["index"][k].as_f64().unwrap(), by_hand, "OAT {k}");
    }
    let fd = oat["index"][1].as_f64().unwrap() - oat["index"][0].as_f64().unwrap();
    assert!(fd.abs() > 0.0, "a ±1.6σ secondary damping changes N_MV");
}

/// `--jobs 1` and `--jobs 2`, and three shards merged in any order, write the same bytes.
#[test]
fn jobs_and_shards_give_the_same_bytes() {
    let dir = tempfile::tempdir().unwrap();
    let out = |name: &str| dir.path().join(name).display().to_string();
    let one = out("one.json");
    let two = out("two.json");
    run_ok(&args(&study(&["--jobs", "1", "--output", &one])));
    run_ok(&args(&study(&["--jobs", "2", "--output", &two])));
    let a = std::fs::read(&one).unwrap();
    assert_eq!(a, std::fs::read(&two).unwrap(), "--jobs 1 and 2 differ");
    let shards: Vec<String> = (1..=3).map(|k| out(&format!("shard-{k}.json"))).collect();
    for (k, f) in shards.iter().enumerate() {
        run_ok(&args(&study(&[
            "--shard",
            &format!("{}/3", k + 1),
            "--output",
            f,
        ])));
    }
    let merged = out("merged.json");
    run_ok(&[
        "merge", &shards[2], &shards[0], &shards[1], "--output", &merged,
    ]);
    assert_eq!(
        a,
        std::fs::read(&merged).unwrap(),
        "merged shards differ from the whole study"
    );
    // An edited shard is refused.
    let text = std::fs::read_to_string(&shards[1]).unwrap();
    let i = text.find("\"n_mvz\": ").unwrap() + 9;
    let edited = format!("{}9{}", &text[..i], &text[i + 1..]);
    std::fs::write(&shards[1], edited).unwrap();
    refused(
        &["merge", &shards[0], &shards[1], &shards[2]],
        &["results_sha256"],
    );
}

/// `--set` gives what editing the file gives.
#[test]
fn set_equals_editing_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(common::root().join("vehicles/coach.toml")).unwrap();
    let edited = dir.path().join("coach.toml");
    std::fs::write(
        &edited,
        text.replacen(
            "secondary_damping_n_s_m = 40.0e3",
            "secondary_damping_n_s_m = 3.0e4",
            1,
        ),
    )
    .unwrap();
    let mut by_set = json(&[
        "spectrum",
        "--speed",
        "180",
        "--set",
        "bogies.secondary_damping_n_s_m=3e4",
        "--json",
    ]);
    let mut by_file = json(&[
        "spectrum",
        &edited.display().to_string(),
        "--speed",
        "180",
        "--json",
    ]);
    for d in [&mut by_set, &mut by_file] {
        d.as_object_mut().unwrap().remove("vehicle");
    }
    assert_eq!(by_set, by_file);
}

/// Bad input exits 2 naming what to change; draws that make the model invalid are counted
/// and the study goes on.
#[test]
fn bad_input_is_refused_and_failed_draws_are_counted() {
    refused(
        &[
            "study",
            "--sample",
            "carbody.mas_kg~normal(1,1)",
            "--samples",
            "4",
        ],
        &["carbody.mas_kg", "closest: carbody.mass_kg"],
    );
    refused(
        &["study", "--sample", "carbody.mass_kg~normal(1,-1)"],
        &["--sample"],
    );
    refused(
        &["study", "--sample", "carbody.mass_kg~gamma(1,1)"],
        &["--sample"],
    );
    refused(
        &["study", "--sample", C2, "--samples", "100000"],
        &["--samples"],
    );
    refused(
        &["study", "--param", "carbody.mass_kg=1:2"],
        &["--param", "A:B:N"],
    );
    refused(&["study"], &["--param or --sample"]);
    refused(
        &[
            "study",
            "--param",
            "carbody.mass_kg=3e4,3.2e4",
            "--sample",
            C2,
            "--sobol",
        ],
        &["--sobol"],
    );
    // A bending stiffness down to a third: the bars cannot reach 12 Hz in some draws.
    let doc = json(&[
        "study",
        "--speeds",
        "200",
        "--sample",
        "carbody.bending_stiffness_n_m2~uniform(1e9,3e9)",
        "--samples",
        "6",
        "--quiet",
        "--json",
    ]);
    let failed = doc["failed_runs"].as_u64().unwrap();
    assert!(failed > 0, "some draws fail");
    let a = &doc["answers"][0];
    assert!(a["value"]["count"].as_u64().unwrap() > 0);
    let errors: Vec<&str> = doc["runs"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|r| r["error"].as_str())
        .collect();
    assert!(
        errors.iter().all(|e| e.contains("target_bending_hz")),
        "{errors:?}"
    );
}
