//! Pictures: `frf --plot` (with `--variants` overlaid), `modes --plot`, `simulate --plot`,
//! `spectrum --plot` write SVG files whose text is SVG `<text>`; the mode shapes they draw are
//! the physical ones (symmetric bending symmetric about the centre, pitch antisymmetric).

#[path = "../../tests/common/mod.rs"]
mod common;

use common::{railride, run_ok};
use railride::api::Vehicle;

fn svg(path: &std::path::Path) -> String {
    let s = std::fs::read_to_string(path).unwrap();
    assert!(
        s.starts_with("<svg") && s.contains("<text"),
        "{}",
        &s[..200.min(s.len())]
    );
    s
}

/// FRF plots annotate the peaks of each overlaid variant; modes plots mark anchors and
/// supports; simulate and spectrum plots have one panel per position with raw and Wb lines.
#[test]
fn plots_are_written() {
    let dir = tempfile::tempdir().unwrap();
    let p = |n: &str| dir.path().join(n);
    let frf = p("frf.svg");
    run_ok(&[
        "frf",
        "vehicles/coach.toml",
        "--response-at",
        "13",
        "--force-at",
        "13",
        "--fmax",
        "40",
        "--plot",
        frf.to_str().unwrap(),
        "--variants",
        "base,bars-12hz",
    ]);
    let s = svg(&frf);
    assert!(s.contains("bars-12hz (bending 12.00 Hz)") && s.contains("base (bending 7.98 Hz)"));
    // The bending peaks are annotated (the base coach's near 7.98 Hz, the bars' near 12 Hz).
    assert!(
        s.contains("7.9") && s.contains("12.0"),
        "peak labels missing"
    );
    let modes = p("modes.svg");
    run_ok(&[
        "modes",
        "vehicles/coach.toml",
        "--variant",
        "bars-12hz",
        "--plot",
        modes.to_str().unwrap(),
    ]);
    let s = svg(&modes);
    assert!(s.contains("bar anchor") && s.contains("support") && s.contains("carbody bending 1"));
    let sim = p("sim.svg");
    run_ok(&[
        "simulate",
        "--speed",
        "200",
        "--duration",
        "10",
        "--plot",
        sim.to_str().unwrap(),
    ]);
    let s = svg(&sim);
    assert!(s.contains("centre") && s.contains("rear-bogie") && s.contains("Wb-weighted"));
    let spec = p("spec.svg");
    run_ok(&[
        "spectrum",
        "--speed",
        "200",
        "--plot",
        spec.to_str().unwrap(),
    ]);
    assert!(svg(&spec).contains("front-bogie"));
    // --variants is an overlay: without --plot it is refused.
    let out = railride()
        .args([
            "frf",
            "vehicles/coach.toml",
            "--response-at",
            "13",
            "--force-at",
            "13",
            "--variants",
            "base",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("needs --plot"));
}

/// The plotted carbody shapes: the first symmetric bending mode is symmetric about L/2
/// (w(x) = w(L − x) to 1e-6 of its peak, the model is symmetric) with its antinode at the
/// centre and nodes between centre and ends; carbody pitch is antisymmetric.
#[test]
fn mode_shapes_have_their_symmetry() {
    let v = Vehicle::load(&common::root().join("vehicles/coach.toml"), None).unwrap();
    let l = v.model().length_m();
    let xs: Vec<f64> = (0..=100).map(|i| l * i as f64 / 100.0).collect();
    let find = |label: &str| {
        v.modes()
            .iter()
            .position(|m| m.label.starts_with(label))
            .unwrap()
    };
    let bend = v.mode_shape(find("carbody bending 1"), &xs).unwrap();
    let pitch = v.mode_shape(find("carbody pitch"), &xs).unwrap();
    for i in 0..=100 {
        assert!((bend[i] - bend[100 - i]).abs() < 1e-6, "bending at {i}");
        assert!((pitch[i] + pitch[100 - i]).abs() < 1e-6, "pitch at {i}");
    }
    let sign_changes = bend
        .windows(2)
        .filter(|w| w[0].signum() != w[1].signum())
        .count();
    assert_eq!(sign_changes, 2, "two nodes: {bend:?}");
    // Free–free bending: the centre moves against the ends; the shape is normalised to a
    // largest magnitude of 1.
    assert!(
        bend[50] * bend[0] < 0.0,
        "centre {} end {}",
        bend[50],
        bend[0]
    );
    let largest = bend.iter().fold(0.0f64, |m, w| m.max(w.abs()));
    assert!((largest - 1.0).abs() < 1e-12, "{largest}");
    assert_eq!(v.supports_m().len(), 2);
}

/// Every file a command writes is named on stderr, the sweep's PSD plot included; stdout stays
/// the result alone.
#[test]
fn written_files_are_named_on_stderr() {
    let dir = tempfile::tempdir().unwrap();
    let plot = dir.path().join("sw.svg");
    let out = run_ok(&[
        "sweep",
        "--method",
        "spectral",
        "--speeds",
        "100:200:100",
        "--quiet",
        "--plot",
        plot.to_str().unwrap(),
        "--psd-speed",
        "200",
        "--fmin",
        "0.5",
        "--fmax",
        "40",
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    let psd = dir.path().join("sw-psd.svg");
    for (path, flag) in [(&plot, "--plot"), (&psd, "--psd-speed plot")] {
        assert!(
            err.contains(&format!("railride: wrote {} ({flag})", path.display())),
            "{err}"
        );
        assert!(path.is_file());
    }
    assert!(!String::from_utf8_lossy(&out.stdout).contains("wrote"));
    // The sweep panels are typeset and marked with the EN 12299 bands.
    let s = svg(&plot);
    assert!(s.contains(">MV</tspan>") && s.contains("very comfortable"));
}

/// `--channels` keeps the named columns and topics of a trace, in the trace's order; a pattern
/// that matches nothing, or a selection without a trace file, is refused naming the option.
#[test]
fn trace_channels_are_selected() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("t.csv");
    run_ok(&[
        "simulate",
        "--speed",
        "200",
        "--duration",
        "6",
        "--csv",
        csv.to_str().unwrap(),
        "--channels",
        "bogie-front_*,/carbody/acceleration",
    ]);
    let text = std::fs::read_to_string(&csv).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    assert_eq!(header[0], "t_s");
    assert!(header.contains(&"centre_az_m_s2") && header.contains(&"bogie-front_bounce_m"));
    assert!(
        !header.iter().any(|h| h.starts_with("bogie-rear")),
        "{header:?}"
    );
    assert!(text.lines().nth(1).unwrap().split(',').count() == header.len());
    common::refused(
        &[
            "simulate",
            "--speed",
            "200",
            "--duration",
            "6",
            "--csv",
            csv.to_str().unwrap(),
            "--channels",
            "nothing*",
        ],
        &[
            "--channels",
            "nothing*",
            "matches no channel",
            "/carbody/acceleration",
        ],
    );
    common::refused(
        &["simulate", "--speed", "200", "--channels", "centre_az_m_s2"],
        &["--channels", "needs --csv FILE or --mcap FILE"],
    );
}

/// The PSD plot's frequency options are checked before the run.
#[test]
fn plot_axis_options_are_checked() {
    let dir = tempfile::tempdir().unwrap();
    let plot = dir.path().join("p.svg");
    let p = plot.to_str().unwrap();
    common::refused(
        &["spectrum", "--speed", "200", "--plot", p, "--fmin", "0"],
        &["--fmin", "> 0 Hz", "--linear allows 0"],
    );
    common::refused(
        &[
            "spectrum", "--speed", "200", "--plot", p, "--fmin", "10", "--fmax", "5",
        ],
        &["--fmax", "must be > --fmin (10)"],
    );
    common::refused(
        &["spectrum", "--speed", "200", "--linear"],
        &["--linear", "needs --plot FILE"],
    );
    run_ok(&[
        "spectrum", "--speed", "200", "--plot", p, "--linear", "--fmin", "0",
    ]);
    assert!(svg(&plot).contains("20.0"));
}
