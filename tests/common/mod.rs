//! Canonical small systems with known solutions, shared by the integration tests.
#![allow(dead_code)]

pub mod calculix;
pub mod fixed_bars;
pub mod steppers;

use nalgebra::{DMatrix, DVector};
use railride::model::system::{
    ChannelGroup, Coordinate, InternalStates, LinearSystem, OutputDef, Quantity,
};

/// A mass on a spring and damper whose base follows the track:
/// `m ẍ + c ẋ + k x = k η + c η̇`.
pub fn base_oscillator(m: f64, c: f64, k: f64) -> LinearSystem {
    system(
        DMatrix::from_element(1, 1, m),
        DMatrix::from_element(1, 1, c),
        DMatrix::from_element(1, 1, k),
        DMatrix::from_element(1, 1, k),
        DMatrix::from_element(1, 1, c),
        vec![0.0],
    )
}

/// A two-mass chain ("quarter car"): body `m1` on `k1, c1` over wheel mass `m2` on `k2, c2`
/// over the track. Coordinates `[z_body, z_wheel]`.
pub fn quarter_car(m1: f64, k1: f64, c1: f64, m2: f64, k2: f64, c2: f64) -> LinearSystem {
    let m = DMatrix::from_row_slice(2, 2, &[m1, 0.0, 0.0, m2]);
    let k = DMatrix::from_row_slice(2, 2, &[k1, -k1, -k1, k1 + k2]);
    let c = DMatrix::from_row_slice(2, 2, &[c1, -c1, -c1, c1 + c2]);
    let ed = DMatrix::from_row_slice(2, 1, &[0.0, k2]);
    let ev = DMatrix::from_row_slice(2, 1, &[0.0, c2]);
    system(m, c, k, ed, ev, vec![0.0])
}

/// A system from its matrices (no hysteretic part).
pub fn system(
    mass: DMatrix<f64>,
    damping: DMatrix<f64>,
    stiffness: DMatrix<f64>,
    ed: DMatrix<f64>,
    ev: DMatrix<f64>,
    offsets: Vec<f64>,
) -> LinearSystem {
    let n = mass.nrows();
    let nw = offsets.len();
    LinearSystem {
        internal: InternalStates::none(n, nw),
        hysteretic: DMatrix::zeros(n, n),
        damping_time: damping.clone(),
        mass,
        damping,
        stiffness,
        track_displacement: ed,
        track_velocity: ev,
        wheelset_offsets_m: offsets,
        coordinates: (0..n)
            .map(|i| Coordinate::CarbodyMode {
                index: i,
                frequency_hz: 0.0,
            })
            .collect(),
    }
}

/// The acceleration of coordinate `i` as an output.
pub fn accel_output(sys: &LinearSystem, i: usize) -> OutputDef {
    let mut o = OutputDef::zeros(
        format!("q{i}_acc"),
        ChannelGroup::CarbodyAcceleration,
        format!("q{i}"),
        "m/s^2",
        Quantity::Other,
        (sys.dof(), sys.internal_states(), sys.wheelsets()),
    );
    o.qdd[i] = 1.0;
    o
}

/// The displacement of coordinate `i` as an output.
pub fn disp_output(sys: &LinearSystem, i: usize) -> OutputDef {
    let mut o = accel_output(sys, i);
    o.q = o.qdd.clone();
    o.qdd = DVector::zeros(sys.dof());
    o.name = format!("q{i}_disp");
    o.unit = "m";
    o
}

/// Runs the independent MCAP reader `tests/read_mcap.py` (Python `mcap` with CRC validation,
/// `jsonschema`) on `args` and returns the JSON report it prints. `None` when python3 or its
/// packages are missing outside CI (skipped with a notice); in CI (`CI` set) their absence fails
/// the test.
pub fn python_read(args: &[String]) -> Option<serde_json::Value> {
    use std::process::Command;
    let probe = Command::new("python3")
        .args(["-c", "import mcap, jsonschema"])
        .output();
    let ok = matches!(&probe, Ok(o) if o.status.success());
    if !ok {
        let why = match probe {
            Ok(o) => String::from_utf8_lossy(&o.stderr).into_owned(),
            Err(e) => e.to_string(),
        };
        if std::env::var_os("CI").is_some() {
            panic!("CI is set but the Python MCAP reader cannot run: {why}");
        }
        eprintln!("NOTICE: skipping the Python MCAP reader check: {why}");
        return None;
    }
    let script = root().join("tests/read_mcap.py");
    let out = Command::new("python3")
        .arg(script)
        .args(args)
        .output()
        .expect("python3 runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "read_mcap.py failed:\n{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    Some(serde_json::from_str(&stdout).expect("read_mcap.py prints JSON"))
}

/// The `railride` binary, run from the source tree (so the shipped defaults resolve).
pub fn railride() -> assert_cmd::Command {
    let mut c = assert_cmd::Command::cargo_bin("railride").unwrap();
    c.current_dir(root());
    c
}

/// Runs `railride args` (from the source tree) and asserts exit 2 (invalid input), no panic,
/// and every one of `needles` in stderr. Returns stderr.
pub fn refused(args: &[&str], needles: &[&str]) -> String {
    let out = railride().args(args).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(
        out.status.code(),
        Some(2),
        "railride {args:?} should exit 2, stderr: {err}"
    );
    assert!(
        !err.contains("panicked"),
        "railride {args:?} panicked: {err}"
    );
    for n in needles {
        assert!(
            err.contains(n),
            "railride {args:?}: stderr lacks {n:?}: {err}"
        );
    }
    err
}

/// Runs `railride` with `args` and returns its output, failing the test (with its stderr) if it
/// did not succeed.
pub fn run_ok(args: &[&str]) -> std::process::Output {
    let out = railride().args(args).output().unwrap();
    assert!(
        out.status.success(),
        "railride {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// Files in `dir` whose names mark a temporary output (`.NAME.tmp-PID`, MCAP spools).
pub fn temporaries(dir: &std::path::Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains(".tmp-"))
        .collect()
}

/// The repository root (vehicles/, tracks/, tests/data): the library's folder, the parent of
/// the CLI crate's (whose tests share these helpers).
pub fn root() -> std::path::PathBuf {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    if dir.join("vehicles").is_dir() {
        dir.to_path_buf()
    } else {
        dir.parent()
            .expect("the CLI crate lies in the repository")
            .to_path_buf()
    }
}

/// A mode label as it was before #28 named the bodies a mode moves: `bogie bounce (in
/// phase)` → `bogie bounce`, `wheelset (3)` → `wheelset`, `… [1 of 2]` → `…` (snapshots
/// frozen before that compare everything else unchanged).
#[allow(dead_code)]
pub fn class_label(label: &str) -> String {
    let mut l = label;
    if let Some(i) = l.rfind(" [")
        && l.ends_with(']')
        && l[i + 2..l.len() - 1].contains(" of ")
    {
        l = &l[..i];
    }
    if (l.starts_with("bogie ") || l.starts_with("wheelset"))
        && let Some(i) = l.rfind(" (")
        && l.ends_with(')')
    {
        l = &l[..i];
    }
    l.to_string()
}

/// Pretty JSON text with every `"label": "…"` line's label put back to [`class_label`].
#[allow(dead_code)]
pub fn class_labels_in_json_text(text: &str) -> String {
    text.split_inclusive('\n')
        .map(|line| {
            let key = "\"label\": \"";
            match line.find(key) {
                Some(i) => {
                    let start = i + key.len();
                    let end = start + line[start..].find('"').unwrap_or(0);
                    format!(
                        "{}{}{}",
                        &line[..start],
                        class_label(&line[start..end]),
                        &line[end..]
                    )
                }
                None => line.to_string(),
            }
        })
        .collect()
}
