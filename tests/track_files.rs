//! Track files: the shipped tracks, measured profiles (round trip, resampling), isolated
//! defects (shape), and bad input (clear invalid-input errors, never a panic).

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use proptest::prelude::*;
use railride::track::measured::MeasuredProfile;
use railride::track::{Defect, DefectShape, Psd, TrackModel};

fn shipped(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tracks")
        .join(name)
}

/// Parses `text` as a track file named `test.toml` in `dir`.
fn parse_in(dir: &Path, text: &str) -> railride::Result<TrackModel> {
    TrackModel::parse(text, &dir.join("test.toml"))
}

fn parse(text: &str) -> railride::Result<TrackModel> {
    parse_in(Path::new("/nonexistent"), text)
}

/// The error message of invalid input, asserting it is invalid input (exit 2).
fn invalid(r: railride::Result<impl std::fmt::Debug>) -> String {
    let e = r.expect_err("must be rejected");
    assert!(e.is_invalid_input(), "not invalid input: {e}");
    assert_eq!(e.exit_code(), 2);
    e.to_string()
}

/// Shipped tracks load with their standard PSDs and bands; names are the file stems; models and
/// profiles can be shared across threads.
#[test]
fn shipped_tracks_load() {
    fn send_sync<T: Send + Sync>() {}
    send_sync::<TrackModel>();
    send_sync::<railride::track::Profile>();
    let cases: [(&str, Psd, (f64, f64)); 6] = [
        ("ore-b176-low", Psd::ore_b176_low(), (1.0, 150.0)),
        ("ore-b176-high", Psd::ore_b176_high(), (1.0, 150.0)),
        ("fra-class-4", Psd::fra_class(4).unwrap(), (1.524, 150.0)),
        ("fra-class-6", Psd::fra_class(6).unwrap(), (1.524, 150.0)),
        ("tbt3352", Psd::Tbt3352, (2.0, 120.0)),
        ("ore-b176-low-dip", Psd::ore_b176_low(), (1.0, 150.0)),
    ];
    for (name, psd, band) in cases {
        let path = shipped(&format!("{name}.toml"));
        let t = TrackModel::load(&path).unwrap();
        assert_eq!(t.name(), name);
        assert_eq!(t.psd(), Some(&psd));
        assert_eq!(t.band_m(), band);
        assert_eq!(t.source_path(), path);
        assert_eq!(t.source_text(), std::fs::read_to_string(&path).unwrap());
        assert!(t.description().is_some());
    }
    let dip = TrackModel::load(&shipped("ore-b176-low-dip.toml")).unwrap();
    assert_eq!(
        dip.defects(),
        &[Defect {
            shape: DefectShape::Dip,
            position_m: 300.0,
            length_m: 10.0,
            depth_m: 0.004
        }]
    );
    // The default band of a file without [band] is 1–150 m.
    let t = parse("[psd]\ntype = \"ore-b176\"\nlevel = \"low\"\n").unwrap();
    assert_eq!(t.band_m(), (1.0, 150.0));
    assert_eq!(t.default_spacing_m(), 0.1);
}

/// Defect shape: raised cosine of the given depth at its centre, zero with zero slope at its
/// ends, half depth at ±L/4, area −h·L/2, slope the derivative of elevation.
#[test]
fn defect_shape() {
    let d = Defect {
        shape: DefectShape::Dip,
        position_m: 100.0,
        length_m: 8.0,
        depth_m: 0.003,
    };
    assert_eq!(d.elevation(100.0), -0.003);
    assert!(d.elevation(96.0).abs() < 1e-18 && d.elevation(104.0).abs() < 1e-18);
    assert_eq!(d.elevation(95.9), 0.0);
    assert_eq!(d.elevation(104.1), 0.0);
    assert!((d.elevation(98.0) + 0.0015).abs() < 1e-15);
    assert!((d.elevation(102.0) + 0.0015).abs() < 1e-15);
    assert!(d.slope(96.0).abs() < 1e-15 && d.slope(104.0).abs() < 1e-15);
    // Area by the trapezoid rule (exact for a full cosine period on a regular grid).
    let m = 800;
    let area: f64 = (0..m)
        .map(|i| d.elevation(96.0 + 8.0 * i as f64 / m as f64))
        .sum::<f64>()
        * 8.0
        / m as f64;
    assert!((area + 0.003 * 8.0 / 2.0).abs() < 1e-15);
    // Steepest slope h·π/L at ±L/4 (a dip falls, then rises).
    assert!((d.slope(98.0) + 0.003 * PI / 8.0).abs() < 1e-15);
    let bump = Defect {
        shape: DefectShape::Bump,
        ..d
    };
    for s in [95.0, 97.3, 100.0, 101.9] {
        assert_eq!(bump.elevation(s), -d.elevation(s));
        let h = 1e-6;
        let fd = (bump.elevation(s + h) - bump.elevation(s - h)) / (2.0 * h);
        assert!((fd - bump.slope(s)).abs() < 1e-9);
    }
}

/// A defect is superposed: the profile with it minus the profile without (same seed) is the
/// defect, in elevation, in slope and in the samples.
#[test]
fn defect_superposed_on_profile() {
    let base = "[psd]\ntype = \"ore-b176\"\nlevel = \"low\"\n";
    let with = format!(
        "{base}[[defect]]\nshape = \"bump\"\nposition_m = 50.0\nlength_m = 6.0\ndepth_m = 0.002\n"
    );
    let a = parse(base)
        .unwrap()
        .synthesise(0.0, 200.0, 9, None)
        .unwrap();
    let b = parse(&with)
        .unwrap()
        .synthesise(0.0, 200.0, 9, None)
        .unwrap();
    let d = b.defects()[0];
    for k in 0..2000 {
        let s = 40.0 + k as f64 * 0.00987;
        assert!((b.elevation(s) - a.elevation(s) - d.elevation(s)).abs() < 1e-15);
        assert!((b.slope(s) - a.slope(s) - d.slope(s)).abs() < 1e-15);
    }
    assert_eq!(a.samples(), b.irregularity_samples());
    let i = (50.0 / b.spacing_m()).round() as usize;
    assert!((b.samples()[i] - a.samples()[i] - 0.002).abs() < 1e-15);
}

/// Measured profile round trip: a synthesised profile written as CSV and read back as a
/// measured track gives the same nodes on the same grid.
#[test]
fn measured_round_trip() {
    let dir = tempfile::tempdir().unwrap();
    let t = parse("[psd]\ntype = \"ore-b176\"\nlevel = \"high\"\n").unwrap();
    let p = t.synthesise(0.0, 400.0, 3, Some(0.1)).unwrap();
    let mut csv = String::from("x_m,z_m\n");
    for i in 0..=4000 {
        csv.push_str(&format!(
            "{},{}\n",
            i as f64 * 0.1,
            p.samples()[i % p.samples().len()]
        ));
    }
    std::fs::write(dir.path().join("m.csv"), csv).unwrap();
    let m = parse_in(dir.path(), "[profile]\nfile = \"m.csv\"\n").unwrap();
    assert!(m.psd().is_none() && m.psd_spatial(1.0).is_none() && m.psd_time(1.0, 50.0).is_none());
    let q = m.synthesise(0.0, 400.0, 999, Some(0.1)).unwrap();
    assert_eq!(q.samples().len(), 4001);
    let rms = (p.samples().iter().map(|v| v * v).sum::<f64>() / p.samples().len() as f64).sqrt();
    for i in 0..=4000 {
        // Shortest round-trip decimals parse back exactly; only the grid position i·0.1 may
        // fall an ulp off the row, moving the interpolation by ~1e-16 of a sample step.
        assert!(
            (q.samples()[i] - p.samples()[i % p.samples().len()]).abs() < 1e-12 * rms,
            "{i}"
        );
    }
    // The default spacing is the rows' mean spacing.
    assert!((m.default_spacing_m() - 0.1).abs() < 1e-12);
}

/// Resampling: a smooth measured profile on irregular rows, resampled to a regular grid, is
/// within the linear-interpolation bound h²/8·max|z''| of the function; outside its rows the
/// first elevation is held before, and a run past the last row is refused.
#[test]
fn measured_resampling() {
    let dir = tempfile::tempdir().unwrap();
    // z = 3 mm · sin(2πx/20), rows every 0.5 m ± 0.2 m jitter, in mm.
    let z = |x: f64| 3.0e-3 * (2.0 * PI * x / 20.0).sin();
    let xs: Vec<f64> = (0..=400)
        .map(|j| 0.5 * j as f64 + 0.2 * (j as f64 * 1.7).sin())
        .collect();
    let mut csv = String::from("# a comment\ndistance,elevation\n");
    for x in &xs {
        csv.push_str(&format!("{x}, {}\n", z(*x) * 1e3));
    }
    std::fs::write(dir.path().join("m.csv"), csv).unwrap();
    let t = parse_in(
        dir.path(),
        "[profile]\nfile = \"m.csv\"\nelevation_unit = \"mm\"\n",
    )
    .unwrap();
    let p = t.synthesise(xs[0], 150.0, 0, Some(0.1)).unwrap();
    let h_max = xs.windows(2).map(|w| w[1] - w[0]).fold(0.0, f64::max);
    let bound = h_max * h_max / 8.0 * 3.0e-3 * (2.0 * PI / 20.0).powi(2);
    for (i, v) in p.samples().iter().enumerate() {
        let x = p.start_m() + i as f64 * 0.1;
        assert!(
            (v - z(x)).abs() <= bound * 1.0001,
            "x = {x}: {v} vs {}",
            z(x)
        );
    }
    assert_eq!(p.start_m(), xs[0]);
    // Hold before the first row.
    assert_eq!(p.elevation(xs[0] - 30.0), p.samples()[0]);
    assert_eq!(p.slope(xs[0] - 30.0), 0.0);
    // Slope: derivative of the (Catmull–Rom) interpolant.
    for k in 0..300 {
        let s = xs[0] + 1.0 + k as f64 * 0.37;
        let fd = (p.elevation(s + 1e-6) - p.elevation(s - 1e-6)) / 2e-6;
        assert!((fd - p.slope(s)).abs() < 1e-7, "s = {s}");
    }
    // Past the last row.
    let msg = invalid(t.synthesise(0.0, 1000.0, 0, Some(0.1)));
    assert!(msg.contains("m.csv") && msg.contains("must reach"), "{msg}");
}

/// Bad track files are invalid input naming the file, the field, the value and the rule.
#[test]
fn bad_track_files() {
    let cases: [(&str, &[&str]); 14] = [
        (
            "[psd]\ntype = \"german\"\n",
            &["psd.type", "german", "ore-b176, fra, tbt3352, tabulated"],
        ),
        (
            "[psd]\ntype = \"ore-b176\"\na_v_m_rad = -4e-7\n",
            &["psd.a_v_m_rad", "-0.0000004", "> 0"],
        ),
        (
            "[psd]\ntype = \"fra\"\na_v_cm2_rad_per_m = -1.0\n",
            &["psd.a_v_cm2_rad_per_m", "> 0"],
        ),
        ("[psd]\ntype = \"fra\"\nclass = 7\n", &["psd.class", "7"]),
        (
            "[psd]\ntype = \"ore-b176\"\nlevel = \"medium\"\n",
            &["psd.level", "medium"],
        ),
        (
            "[psd]\ntype = \"ore-b176\"\nlevel = \"low\"\n[band]\nlambda_min_m = 150.0\nlambda_max_m = 150.0\n",
            &["band.lambda_min_m", "150", "must be < band.lambda_max_m"],
        ),
        (
            "[psd]\ntype = \"ore-b176\"\nlevel = \"low\"\n[band]\nlambda_min_m = -1.0\n",
            &["band.lambda_min_m", "> 0"],
        ),
        (
            "[psd]\ntype = \"ore-b176\"\nlevel = \"low\"\ncolour = \"red\"\n",
            &["[psd]", "colour", "unknown field"],
        ),
        (
            "[psd]\ntype = \"ore-b176\"\nlevel = \"low\"\n[banned]\n",
            &["line 4", "banned"],
        ),
        (
            "description = \"nothing\"\n",
            &["psd", "exactly one of [psd] and [profile]"],
        ),
        (
            "[psd]\ntype = \"ore-b176\"\nlevel = \"low\"\n[[defect]]\nshape = \"dip\"\nposition_m = 1.0\nlength_m = 2.0\ndepth_m = 0.0\n",
            &["defect[0].depth_m", "> 0"],
        ),
        (
            "[psd]\ntype = \"ore-b176\"\nlevel = \"low\"\n[[defect]]\nshape = \"hole\"\nposition_m = 1.0\nlength_m = 2.0\ndepth_m = 0.01\n",
            &["defect[0].shape", "hole", "dip"],
        ),
        (
            "[psd]\ntype = \"tabulated\"\nomega_rad_per_m = [0.01, 0.001, 10.0]\ns_m2_per_rad_per_m = [1e-4, 1e-5, 1e-9]\n",
            &["psd.omega_rad_per_m[1]", "must increase strictly"],
        ),
        (
            "[psd]\ntype = \"tabulated\"\nomega_rad_per_m = [0.1, 1.0]\ns_m2_per_rad_per_m = [1e-4, 1e-9]\n",
            &["band", "must lie inside the table"],
        ),
    ];
    for (text, needles) in cases {
        let msg = invalid(parse(text));
        assert!(msg.contains("test.toml"), "no file in `{msg}`");
        for n in needles {
            assert!(msg.contains(n), "`{msg}` lacks `{n}` (file:\n{text})");
        }
    }
    // Not TOML at all.
    let msg = invalid(parse("[psd\n"));
    assert!(msg.contains("test.toml") && msg.contains("line 1"), "{msg}");
    // Missing file.
    let msg = invalid(TrackModel::load(Path::new("/nonexistent/track.toml")));
    assert!(msg.contains("/nonexistent/track.toml"), "{msg}");
}

/// Bad measured CSVs (unreadable, non-numeric, non-monotonic, one row) are invalid input
/// naming the CSV and the line.
#[test]
fn bad_measured_csv() {
    let dir = tempfile::tempdir().unwrap();
    let track = "[profile]\nfile = \"m.csv\"\n";
    let msg = invalid(parse_in(dir.path(), track));
    assert!(
        msg.contains("m.csv") && msg.contains("cannot read"),
        "{msg}"
    );
    for (csv, needles) in [
        (
            "x,z\n0,0\n1,abc\n",
            &["m.csv", "line 3", "must be numbers"][..],
        ),
        (
            "0,0\n1,0.1\n1,0.2\n",
            &["m.csv", "line 3", "increase strictly"][..],
        ),
        ("0,0\n2,0.1\n1,0.2\n", &["line 3", "increase strictly"][..]),
        ("0,0,0\n1,1,1\n", &["line 1", "two columns"][..]),
        ("x,z\n0,0\n", &["at least 2 data rows"][..]),
        ("0,0\n1,inf\n", &["line 2", "finite"][..]),
    ] {
        std::fs::write(dir.path().join("m.csv"), csv).unwrap();
        let msg = invalid(parse_in(dir.path(), track));
        for n in needles {
            assert!(msg.contains(n), "`{msg}` lacks `{n}` (csv:\n{csv})");
        }
    }
    std::fs::write(dir.path().join("m.csv"), "0,0\n1,1\n").unwrap();
    let msg = invalid(parse_in(
        dir.path(),
        "[profile]\nfile = \"m.csv\"\nelevation_unit = \"ft\"\n",
    ));
    assert!(msg.contains("profile.elevation_unit"), "{msg}");
    let msg = invalid(parse_in(
        dir.path(),
        "[profile]\nfile = \"m.csv\"\n[band]\nlambda_min_m = 1.0\n",
    ));
    assert!(msg.contains("band"), "{msg}");
}

/// Bad synthesis requests (length ≤ 0, spacing too coarse or ≤ 0, too many points) are invalid
/// input with the rule, never a panic.
#[test]
fn bad_synthesis_requests() {
    let t = parse("[psd]\ntype = \"ore-b176\"\nlevel = \"low\"\n").unwrap();
    for len in [0.0, -10.0, f64::NAN, f64::INFINITY] {
        let msg = invalid(t.synthesise(0.0, len, 1, None));
        assert!(msg.contains("length_m") && msg.contains("> 0"), "{msg}");
    }
    let msg = invalid(t.synthesise(0.0, 100.0, 1, Some(0.3)));
    assert!(
        msg.contains("spacing_m") && msg.contains("too coarse") && msg.contains("0.25"),
        "{msg}"
    );
    for s in [0.0, -0.1, f64::NAN] {
        invalid(t.synthesise(0.0, 100.0, 1, Some(s)));
    }
    let msg = invalid(t.synthesise(0.0, 1e9, 1, Some(0.01)));
    assert!(msg.contains("grid points"), "{msg}");
    invalid(t.synthesise(f64::NAN, 100.0, 1, None));
}

proptest! {
    /// Elevation and slope are finite everywhere and slope is the derivative of elevation
    /// (cubic Hermite), for any seed and distance, on a synthesised profile with a defect.
    #[test]
    fn slope_consistent_everywhere(seed in 0u64..1000, s in -50.0f64..500.0) {
        let t = parse("[psd]\ntype = \"ore-b176\"\nlevel = \"high\"\n[band]\nlambda_min_m = 2.0\nlambda_max_m = 40.0\n[[defect]]\nshape = \"dip\"\nposition_m = 20.0\nlength_m = 5.0\ndepth_m = 0.005\n").unwrap();
        let p = t.synthesise(-20.0, 300.0, seed, None).unwrap();
        let (z, m) = (p.elevation(s), p.slope(s));
        prop_assert!(z.is_finite() && m.is_finite());
        let h = 1e-5;
        let fd = (p.elevation(s + h) - p.elevation(s - h)) / (2.0 * h);
        // Central-difference error h²·|η'''|/6 ≪ 1e-6 here; rounding ε·|η|/h ≈ 1e-13.
        prop_assert!((fd - m).abs() < 1e-6, "s {} fd {} slope {}", s, fd, m);
    }

    /// Parsing any text never panics: it gives a track or an invalid-input error.
    #[test]
    fn parse_never_panics(text in "[ -~\n]{0,200}") {
        if let Err(e) = parse(&text) {
            prop_assert!(e.is_invalid_input());
        }
    }

    /// Measured CSV parsing never panics on arbitrary text.
    #[test]
    fn csv_never_panics(text in "[0-9.,eE+\\- \n#a-z]{0,200}") {
        if let Err(e) = MeasuredProfile::parse(&text, 1.0, "p.csv") {
            prop_assert!(e.is_invalid_input());
        }
    }
}
