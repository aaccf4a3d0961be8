//! Snapshot equivalence: every shipped vehicle and variant gives the same bits as the code at
//! commit bbf4f64 (before the element list, the element registry and the templates' expansion
//! into named elements, issue #24). `modes --json`, `spectrum --json`, `simulate --json`
//! (20 s) and `sweep --output` (a time-domain subset and a spectral sweep of every coach
//! variant, on that commit's `coach.toml`, kept beside them) were run with that commit's binary
//! into `tests/data/frozen-bbf4f64/`; this test
//! reruns them and compares the text byte for byte: no tolerance, the refactoring must not move
//! a single bit. (Vehicles on ground springs have no track input: only their modes.)

#[path = "../../tests/common/mod.rs"]
mod common;

use common::{railride, run_ok};

const TRACK: &str = "tracks/ore-b176-low.toml";

/// The vehicles and the variants that were shipped at bbf4f64, and whether they run on a track.
const VEHICLES: &[(&str, &[&str], bool)] = &[
    (
        "coach",
        &[
            "base",
            "bars-10hz",
            "bars-12hz",
            "bars-14hz",
            "rigid",
            "air-springs",
            "damper-bushes",
            "equipment-absorber",
            "bars-11hz-steel",
            "bars-12hz-steel",
            "bars-13hz-steel",
            "stops-and-curves",
        ],
        true,
    ),
    ("demonstrator", &["base", "bars"], false),
    ("demonstrator-fe", &["base", "bars"], false),
    ("manchester", &["base"], true),
    ("rail-coupon", &["base"], false),
];

fn frozen(name: &str) -> String {
    let path = common::root().join("tests/data/frozen-bbf4f64").join(name);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn shipped_vehicles_give_the_bits_frozen_from_bbf4f64() {
    let mut differ = Vec::new();
    let mut checked = 0;
    for (vehicle, variants, runs) in VEHICLES {
        // The demonstrators' damping is measured on the supported structure, and they now say so
        // (`[system_damping]`, #30): their shipped files changed on purpose, so the frozen
        // outputs are checked on the files as shipped at bbf4f64, kept beside them (the FE
        // file's paths to its modal files point back into vehicles/fe/).
        let file = if vehicle.starts_with("demonstrator") {
            format!("tests/data/frozen-bbf4f64/{vehicle}.toml")
        } else {
            format!("vehicles/{vehicle}.toml")
        };
        for v in *variants {
            let mut commands: Vec<(&str, Vec<&str>)> =
                vec![("modes", vec!["modes", &file, "--json"])];
            if *runs {
                commands.push((
                    "spectrum",
                    vec!["spectrum", &file, TRACK, "--speed", "200", "--json"],
                ));
                commands.push((
                    "simulate",
                    vec![
                        "simulate",
                        &file,
                        TRACK,
                        "--speed",
                        "200",
                        "--duration",
                        "20",
                        "--json",
                    ],
                ));
            }
            for (what, mut args) in commands {
                if *v != "base" {
                    args.extend(["--variant", v]);
                }
                let out = run_ok(&args);
                let mut got = String::from_utf8(out.stdout).unwrap();
                // #28 names the bodies a mode moves (`bogie bounce (in phase)`, `bogie pitch
                // (front)`, `… [1 of 2]`): a change on purpose, so the labels are compared by
                // their class, every other byte as it was.
                if what == "modes" {
                    got = common::class_labels_in_json_text(&got);
                }
                if got != frozen(&format!("{vehicle}-{v}-{what}.json")) {
                    differ.push(format!("{vehicle} {v} {what}"));
                }
                checked += 1;
            }
        }
    }
    let dir = tempfile::tempdir().unwrap();
    for (name, extra) in [
        (
            "coach-sweep-time.json",
            vec![
                "--speeds",
                "100:200:100",
                "--variants",
                "base,bars-12hz,air-springs,damper-bushes,equipment-absorber,stops-and-curves",
                "--duration",
                "20",
            ],
        ),
        (
            "coach-sweep-spectral.json",
            vec![
                "--speeds",
                "100:300:100",
                "--variants",
                "all",
                "--method",
                "spectral",
            ],
        ),
    ] {
        let out = dir.path().join(name);
        let out_s = out.display().to_string();
        // The coach file as shipped at bbf4f64 (the sweep records the vehicle file's hash, and
        // variants added since would join `--variants all`).
        let mut args = vec!["sweep", "tests/data/frozen-bbf4f64/coach.toml", TRACK];
        args.extend(extra);
        args.extend(["--jobs", "2", "--quiet", "--output", &out_s, "--json"]);
        let status = railride().args(&args).output().unwrap();
        assert!(status.status.success(), "{args:?}");
        // The one addition since bbf4f64: #29's digest of the results (`results_sha256`), a
        // line of its own in the pretty JSON; every other byte is compared.
        let text = std::fs::read_to_string(&out).unwrap();
        let digests = text
            .lines()
            .filter(|l| l.trim_start().starts_with("\"results_sha256\": "))
            .count();
        assert_eq!(digests, 1, "{name}: one results digest expected");
        // Without that line (and the comma it added to the key before it, when it is last).
        let mut lines: Vec<String> = text.split_inclusive('\n').map(String::from).collect();
        if let Some(i) = lines
            .iter()
            .position(|l| l.trim_start().starts_with("\"results_sha256\": "))
        {
            let was_last = !lines[i].trim_end().ends_with(',');
            lines.remove(i);
            if was_last && i > 0 {
                let prev = lines[i - 1].trim_end().trim_end_matches(',').to_string();
                lines[i - 1] = prev + "\n";
            }
        }
        let mut without: String = lines.concat();
        // #28: a spectral run's seed, duration and sample rate are `null` (not applicable),
        // where bbf4f64 wrote 0: a change on purpose, compared as the old text.
        if name.contains("spectral") {
            for (now, then) in [
                ("      \"seed\": null,", "      \"seed\": 0,"),
                ("      \"duration_s\": null,", "      \"duration_s\": 0.0,"),
                (
                    "      \"sample_rate_hz\": null,",
                    "      \"sample_rate_hz\": 0.0,",
                ),
            ] {
                without = without.replace(now, then);
            }
        }
        if without != frozen(name) {
            differ.push(name.to_string());
        }
        checked += 1;
    }
    eprintln!("{checked} outputs compared with bbf4f64");
    assert!(differ.is_empty(), "outputs differ from bbf4f64: {differ:?}");
    assert_eq!(checked, 46);
}
