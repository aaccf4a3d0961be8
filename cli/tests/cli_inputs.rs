//! Hostile input to the readers added since the last hardening round (FE files, measured
//! records, MCAP, design searches, merges): every case exits 2 naming the file or option, the
//! field, the value and the rule, before any long work, with no panic and no leftover; the
//! silently wrong cases of issue #29 are refused; a merge of shards in any order reproduces the
//! unsharded sweep.

#[path = "../../tests/common/mod.rs"]
mod common;

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use common::{refused, run_ok, temporaries};

fn p(path: &Path) -> String {
    path.display().to_string()
}

/// A 7-s record at 250 Hz: `t_s` (or `t_ms` in ms) and one acceleration column `acc`.
fn record(path: &Path, header: &str, time_scale: f64, value: impl Fn(usize) -> String) {
    let mut s = format!("{header}\n");
    for k in 0..1750 {
        let t = k as f64 / 250.0 * time_scale;
        let _ = writeln!(s, "{t},{}", value(k));
    }
    std::fs::write(path, s).unwrap();
}

fn sine(k: usize) -> String {
    format!("{}", 0.3 * (k as f64 * 0.15).sin())
}

/// `comfort`: the limits of a record (sample rate, line length, resample length, magnitude)
/// and its silently wrong cases (duplicate columns, --sample-rate beside a time column, a
/// millisecond time column) are refused with the rule named.
#[test]
fn comfort_records_are_bounded_and_unambiguous() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let good = d.join("good.csv");
    record(&good, "t_s,acc", 1.0, sine);
    run_ok(&["comfort", &p(&good), "--z", "acc"]);
    // A sample rate beyond the record limit, given or from the time steps.
    let no_time = d.join("no-time.csv");
    let mut s = String::from("acc\n");
    for k in 0..1750 {
        let _ = writeln!(s, "{}", sine(k));
    }
    std::fs::write(&no_time, s).unwrap();
    refused(
        &[
            "comfort",
            &p(&no_time),
            "--z",
            "acc",
            "--sample-rate",
            "1e9",
        ],
        &["--sample-rate", "100000 Hz", "record limit"],
    );
    let fast = d.join("fast.csv");
    record(&fast, "t_s,acc", 1e-6, sine);
    refused(&["comfort", &p(&fast), "--z", "acc"], &["t_s", "100000 Hz"]);
    // --sample-rate beside a time column.
    refused(
        &["comfort", &p(&good), "--z", "acc", "--sample-rate", "250"],
        &["--sample-rate", "time column `t_s`"],
    );
    // A millisecond time column read as seconds: the hint.
    let ms = d.join("ms.csv");
    record(&ms, "t_s,acc", 1e3, sine);
    refused(&["comfort", &p(&ms), "--z", "acc"], &["--time-unit ms"]);
    // Duplicate column names.
    let dup = d.join("dup.csv");
    record(&dup, "t_s,acc,acc", 1.0, |k| {
        format!("{},{}", sine(k), sine(k))
    });
    refused(
        &["comfort", &p(&dup), "--z", "acc"],
        &["dup.csv", "\"acc\"", "columns 2 and 3", "unique"],
    );
    // A line without end, and a device.
    let long = d.join("long.csv");
    std::fs::write(&long, vec![b'7'; 3 << 20]).unwrap();
    refused(&["comfort", &p(&long)], &["long.csv", "1048576 bytes"]);
    refused(
        &["comfort", "/dev/zero"],
        &["/dev/zero", "character device", "regular file"],
    );
    // Finite samples too large for a sum of squares.
    let huge = d.join("huge.csv");
    record(&huge, "t_s,acc", 1.0, |_| "1e200".into());
    refused(
        &["comfort", &p(&huge), "--z", "acc"],
        &["huge.csv", "acc", "1e5 m/s²"],
    );
    // --resample over a 10⁹-s gap.
    let gap = d.join("gap.csv");
    let mut s = String::from("t_s,acc\n");
    for k in 0..1750 {
        let t = k as f64 / 250.0 + if k >= 1000 { 1e9 } else { 0.0 };
        let _ = writeln!(s, "{t},{}", sine(k));
    }
    std::fs::write(&gap, s).unwrap();
    refused(
        &["comfort", &p(&gap), "--z", "acc", "--resample"],
        &["gap.csv", "line 1002", "gaps", "per row"],
    );
    // A non-UTF-8 line.
    let bin = d.join("bin.csv");
    let mut bytes = std::fs::read(&good).unwrap();
    bytes[9] = 0xff;
    std::fs::write(&bin, bytes).unwrap();
    refused(
        &["comfort", &p(&bin), "--z", "acc"],
        &["bin.csv", "line 2", "UTF-8"],
    );
    assert!(temporaries(d).is_empty());
}

/// Outputs: the one check of `io::atomic::check_outputs` for every command — an output equal to
/// an input, two outputs on one path, a FIFO, a symbolic link or a device is refused before the
/// run, and the special file is left as it was.
#[test]
fn outputs_refuse_inputs_duplicates_and_special_files() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let rec = d.join("rec.csv");
    record(&rec, "t_s,acc", 1.0, sine);
    let before = std::fs::read(&rec).unwrap();
    refused(
        &["comfort", &p(&rec), "--z", "acc", "--csv", &p(&rec)],
        &["--csv", "input file"],
    );
    assert_eq!(
        std::fs::read(&rec).unwrap(),
        before,
        "the input was changed"
    );
    let out = d.join("cc.svg");
    refused(
        &[
            "comfort",
            &p(&rec),
            "--z",
            "acc",
            "--csv",
            &p(&out),
            "--plot",
            &p(&out),
        ],
        &["--plot", "also the --csv file"],
    );
    // A FIFO and a symbolic link as outputs.
    let fifo = d.join("fifo");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    if made.is_ok_and(|s| s.success()) {
        refused(
            &["comfort", &p(&rec), "--z", "acc", "--csv", &p(&fifo)],
            &["--csv", "FIFO"],
        );
        refused(
            &["modes", "vehicles/coach.toml", "--plot", &p(&fifo)],
            &["--plot", "FIFO"],
        );
        use std::os::unix::fs::FileTypeExt;
        assert!(
            std::fs::symlink_metadata(&fifo)
                .unwrap()
                .file_type()
                .is_fifo()
        );
    }
    let target = d.join("target.csv");
    std::fs::write(&target, "keep\n").unwrap();
    let link = d.join("link.csv");
    std::os::unix::fs::symlink(&target, &link).unwrap();
    refused(
        &[
            "track",
            "tracks/ore-b176-low.toml",
            "--length",
            "100",
            "--csv",
            &p(&link),
        ],
        &["--csv", "symbolic link"],
    );
    assert!(
        std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    assert_eq!(std::fs::read_to_string(&target).unwrap(), "keep\n");
    refused(
        &[
            "simulate",
            "--speed",
            "100",
            "--duration",
            "10",
            "--plot",
            "/dev/null",
        ],
        &["--plot", "character device"],
    );
    refused(
        &[
            "spectrum",
            "--speed",
            "100",
            "--plot",
            "vehicles/coach.toml",
        ],
        &["--plot", "input file"],
    );
    assert!(temporaries(d).is_empty());
}

/// A copy of the shipped FE demonstrator in `dir` with its modal file's text changed by `edit`.
fn fe_vehicle(dir: &Path, edit: impl Fn(String) -> String) -> PathBuf {
    let root = common::root().join("vehicles");
    std::fs::create_dir_all(dir.join("fe")).unwrap();
    for f in ["demonstrator-plate.frd", "demonstrator-plate-static.frd"] {
        std::fs::copy(root.join("fe").join(f), dir.join("fe").join(f)).unwrap();
    }
    let frd = dir.join("fe/demonstrator-plate.frd");
    let text = std::fs::read_to_string(&frd).unwrap();
    std::fs::write(&frd, edit(text)).unwrap();
    let toml = dir.join("demonstrator-fe.toml");
    std::fs::copy(root.join("demonstrator-fe.toml"), &toml).unwrap();
    toml
}

/// `.frd` files: a non-ASCII byte in a fixed-width field, a NaN or infinite frequency, a
/// device as the modal file, too many modes kept; `elements` beside `fe_modes`.
#[test]
fn fe_files_are_checked() {
    let dir = tempfile::tempdir().unwrap();
    // A non-ASCII byte inside the fixed columns of the node block header and of a record.
    let v = fe_vehicle(dir.path(), |t| {
        let i = t.find("\n    2C").unwrap();
        format!("{}\n   é2C{}", &t[..i], &t[i + 7..])
    });
    refused(
        &["modes", &p(&v)],
        &["demonstrator-plate.frd", "node block"],
    );
    let v = fe_vehicle(dir.path(), |t| {
        let i = t.find("\n -1").unwrap() + 1;
        format!("{}{}é{}", &t[..i], &t[i..i + 5], &t[i + 6..])
    });
    refused(
        &["modes", &p(&v)],
        &["demonstrator-plate.frd", "malformed record"],
    );
    for bad in ["NaN", "inf", "-1"] {
        let v = fe_vehicle(dir.path(), |t| {
            let i = t.find("\n  100CL").unwrap() + 1;
            format!("{}{:>12}{}", &t[..i + 12], bad, &t[i + 24..])
        });
        refused(
            &["modes", &p(&v)],
            &["demonstrator-plate.frd", "frequency", "finite"],
        );
    }
    let v = fe_vehicle(dir.path(), |t| t);
    let text = std::fs::read_to_string(&v).unwrap();
    std::fs::write(
        &v,
        text.replace(
            "file = \"fe/demonstrator-plate.frd\"",
            "file = \"/dev/zero\"",
        ),
    )
    .unwrap();
    refused(&["modes", &p(&v)], &["/dev/zero", "character device"]);
    std::fs::write(
        &v,
        text.replace("mass_kg = 39.312\n", "mass_kg = 39.312\nmodes = 20000\n"),
    )
    .unwrap();
    refused(
        &["modes", &p(&v)],
        &["carbody.fe_modes.modes", "20000", "<= 200"],
    );
    std::fs::write(
        &v,
        text.replace("[carbody.fe_modes]", "elements = 40\n\n[carbody.fe_modes]"),
    )
    .unwrap();
    refused(
        &["modes", &p(&v)],
        &["carbody.elements", "imported carbody"],
    );
}

/// Vehicle-file values accepted before without meaning: duplicate variant equipment names,
/// beam data on a rigid carbody, an anchorage whose fastener pitch leaves no sole span.
#[test]
fn meaningless_vehicle_values_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let coach = std::fs::read_to_string(common::root().join("vehicles/coach.toml")).unwrap();
    let v = dir.path().join("v.toml");
    let item = "\n[[variant.equipment]]\nname = \"tank\"\nx_m = 5.0\nmass_kg = 500.0\nmount_tuned_hz = 8.0\n";
    std::fs::write(
        &v,
        format!("{coach}\n[[variant]]\nname = \"dup\"\n{item}{item}"),
    )
    .unwrap();
    refused(
        &["modes", &p(&v), "--variant", "dup"],
        &["variant[", "equipment[1].name", "tank", "own name"],
    );
    let manchester =
        std::fs::read_to_string(common::root().join("vehicles/manchester.toml")).unwrap();
    std::fs::write(
        &v,
        manchester.replacen("[carbody]\n", "[carbody]\nrotary_inertia_kg_m = 5.0\n", 1),
    )
    .unwrap();
    refused(
        &["modes", &p(&v)],
        &["carbody.rotary_inertia_kg_m", "rigid carbody"],
    );
    let demo = std::fs::read_to_string(common::root().join("vehicles/demonstrator.toml")).unwrap();
    std::fs::write(
        &v,
        demo.replace("fastener_pitch_m = 0.050", "fastener_pitch_m = 0.010"),
    )
    .unwrap();
    refused(
        &["modes", &p(&v), "--variant", "bars"],
        &["anchorage.fastener_pitch_m", "0.01", "leg_thickness_m"],
    );
}

/// `design-bars`: a zero diameter and an oversized search are refused before any evaluation;
/// `--confirm-duration` is named as given.
#[test]
fn design_search_inputs_are_bounded() {
    let base = ["design-bars", "vehicles/coach.toml", "--minimise", "n_mvz"];
    let with =
        |extra: &[&'static str]| -> Vec<&str> { base.iter().chain(extra).copied().collect() };
    refused(
        &with(&["--speeds", "160:200:40", "--diameters", "0"]),
        &["--diameters", "> 0 m"],
    );
    refused(
        &with(&["--diameters", "0.001:9:0.01", "--speeds", "100:300:1"]),
        &["evaluations", "at most"],
    );
    refused(
        &with(&["--speeds", "160:200:40", "--confirm-duration", "1e7"]),
        &["--confirm-duration"],
    );
}

/// Shards of a 3-shard sweep merged in the order 3, 1, 2 reproduce the unsharded sweep byte for
/// byte; a shard with an edited number (a negative `N_MV^Z`, a renamed position) is refused by
/// its digest, and with a recomputed digest by the plausibility checks.
#[test]
fn merge_orders_by_run_and_verifies_results() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let sweep = [
        "sweep",
        "--method",
        "spectral",
        "--speeds",
        "100:300:20",
        "--variants",
        "base,bars-12hz",
        "--quiet",
    ];
    let whole = d.join("whole.json");
    let mut args: Vec<String> = sweep.iter().map(|s| s.to_string()).collect();
    args.extend(["--output".into(), p(&whole)]);
    run_ok(&args.iter().map(String::as_str).collect::<Vec<_>>());
    let shards: Vec<PathBuf> = (1..=3).map(|k| d.join(format!("shard-{k}.json"))).collect();
    for (k, s) in shards.iter().enumerate() {
        let mut args: Vec<String> = sweep.iter().map(|s| s.to_string()).collect();
        args.extend([
            "--shard".into(),
            format!("{}/3", k + 1),
            "--output".into(),
            p(s),
        ]);
        run_ok(&args.iter().map(String::as_str).collect::<Vec<_>>());
    }
    let merged = d.join("merged.json");
    run_ok(&[
        "merge",
        &p(&shards[2]),
        &p(&shards[0]),
        &p(&shards[1]),
        "--output",
        &p(&merged),
    ]);
    assert_eq!(
        std::fs::read(&merged).unwrap(),
        std::fs::read(&whole).unwrap(),
        "merging 3,1,2 differs from the unsharded sweep"
    );
    let edit = |f: &dyn Fn(&mut serde_json::Value), reseal: bool| -> PathBuf {
        let mut v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&shards[1]).unwrap()).unwrap();
        f(&mut v);
        if reseal {
            let out: railride::sim::sweep::SweepOutput = serde_json::from_value(v.clone()).unwrap();
            v["results_sha256"] = railride::sim::sweep::results_hash(&out).into();
        }
        let bad = d.join("edited.json");
        std::fs::write(&bad, serde_json::to_string(&v).unwrap()).unwrap();
        bad
    };
    let negative =
        |v: &mut serde_json::Value| v["runs"][0]["positions"][0]["n_mvz"] = (-1.0).into();
    let renamed = |v: &mut serde_json::Value| v["runs"][1]["positions"][0]["name"] = "seat".into();
    for (f, needles) in [
        (
            &negative as &dyn Fn(&mut serde_json::Value),
            ["n_mvz", "≥ 0"],
        ),
        (&renamed, ["positions", "renamed"]),
    ] {
        let bad = edit(f, false);
        refused(
            &["merge", &p(&shards[0]), &p(&bad), &p(&shards[2])],
            &["edited.json", "results_sha256", "does not match"],
        );
        let bad = edit(f, true);
        refused(
            &["merge", &p(&shards[0]), &p(&bad), &p(&shards[2])],
            &["edited.json", needles[0], needles[1]],
        );
    }
    assert!(temporaries(d).is_empty());
}

/// MCAP: a record length of 10¹² and bytes that make the `mcap` crate's reader fail are
/// reported as an invalid MCAP file (exit 2), with no panic message.
#[test]
fn hostile_mcap_is_an_invalid_file() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let good = d.join("run.mcap");
    run_ok(&[
        "simulate",
        "--speed",
        "160",
        "--duration",
        "6",
        "--mcap",
        &p(&good),
        "--mcap-rate",
        "250",
    ]);
    let bytes = std::fs::read(&good).unwrap();
    // The first record after the magic: opcode (1 byte), then its length (u64).
    let mut long = bytes.clone();
    long[9..17].copy_from_slice(&1_000_000_000_000u64.to_le_bytes());
    let bad = d.join("long.mcap");
    std::fs::write(&bad, long).unwrap();
    refused(&["comfort", &p(&bad)], &["long.mcap", "MCAP"]);
    // The `mcap` crate (0.26) panics parsing an attachment record without its CRC (a slice
    // `body[header_len..len − 4]` that starts past its end); railride does not hand it that
    // record, and reports the file as invalid.
    let crafted = d.join("attachment.mcap");
    std::fs::write(&crafted, attachment_without_crc()).unwrap();
    let err = refused(&["comfort", &p(&crafted)], &["attachment.mcap"]);
    assert!(!err.contains("panicked"), "{err}");
}

/// The upstream reproducer: magic, an empty header record, an attachment record of 32 bytes
/// (times, empty name and media type, data length 0) without the 4-byte CRC its format has.
pub fn attachment_without_crc() -> Vec<u8> {
    let mut f = b"\x89MCAP0\r\n".to_vec();
    f.push(0x01); // Header: profile "", library ""
    f.extend(8u64.to_le_bytes());
    f.extend([0u8; 8]);
    f.push(0x09); // Attachment
    f.extend(32u64.to_le_bytes());
    f.extend([0u8; 32]);
    f
}

/// Four 10-kg items on overdamped mounts (damping 1e7 N·s/m, stiffness 1e5 N/m: `c/(2√(km))`
/// ≈ 5000), all within the documented ranges, used to stop the state matrix's QR iteration
/// from converging; with the balanced fallback the modes come out, and 40 kg on a 34 t carbody
/// moves its first bending frequency by at most `½·Δm/m` ≈ 0.06 % (Rayleigh: the items, rigidly
/// attached at worst, add kinetic energy at most in proportion to their mass).
#[test]
fn overdamped_light_equipment_has_modes() {
    let dir = tempfile::tempdir().unwrap();
    let coach = std::fs::read_to_string(common::root().join("vehicles/coach.toml")).unwrap();
    let mut items = String::new();
    for (i, x) in [3, 8, 15, 22].iter().enumerate() {
        items.push_str(&format!(
            "\n[[equipment]]\nname = \"box{i}\"\nx_m = {x}.0\nmass_kg = 10.0\nmount_stiffness_n_m = 1.0e5\nmount_damping_n_s_m = 1.0e7\n"
        ));
    }
    let at = coach.find("[[variant]]").unwrap();
    let v = dir.path().join("eq.toml");
    std::fs::write(&v, format!("{}{items}\n{}", &coach[..at], &coach[at..])).unwrap();
    let bending = |path: &str| -> f64 {
        let out = run_ok(&["modes", path, "--json"]);
        let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        doc["carbody_first_bending_hz"].as_f64().unwrap()
    };
    let (with, without) = (bending(&p(&v)), bending("vehicles/coach.toml"));
    assert!(
        (with / without - 1.0).abs() < 6e-4,
        "first bending {with} Hz with the items, {without} Hz without"
    );
}

/// A bump-stop clearance of 0.05 mm (a stop nearly in contact at tare) is as valid as 0.
#[test]
fn small_clearances_are_accepted() {
    let dir = tempfile::tempdir().unwrap();
    let coach = std::fs::read_to_string(common::root().join("vehicles/coach.toml")).unwrap();
    let v = dir.path().join("stop.toml");
    std::fs::write(
        &v,
        coach.replacen("clearance_m = 0.025", "clearance_m = 5e-5", 1),
    )
    .unwrap();
    run_ok(&["modes", &p(&v), "--variant", "stops-and-curves"]);
}

/// The FE modal files a vehicle reads (`[carbody.fe_modes] file` and `static_file`) are inputs:
/// an output onto either is refused before any work (exit 2, naming the flag and the file), and
/// the file is left as it was.
#[test]
fn outputs_refuse_the_fe_modal_files() {
    let dir = tempfile::tempdir().unwrap();
    let v = fe_vehicle(dir.path(), |t| t);
    for f in ["demonstrator-plate.frd", "demonstrator-plate-static.frd"] {
        let frd = dir.path().join("fe").join(f);
        let before = std::fs::read(&frd).unwrap();
        refused(
            &["modes", &p(&v), "--plot", &p(&frd)],
            &["--plot", "is the input file", f],
        );
        refused(
            &[
                "frf",
                &p(&v),
                "--force-at",
                "1.3",
                "--response-at",
                "1.3",
                "--csv",
                &p(&frd),
            ],
            &["--csv", "is the input file", f],
        );
        assert_eq!(std::fs::read(&frd).unwrap(), before, "{f} changed");
    }
    assert!(temporaries(dir.path()).is_empty());
}
