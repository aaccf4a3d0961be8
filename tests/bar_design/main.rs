//! Bar design (#16): the mass-consistent section sizing, the bars' forces and stresses, rainflow
//! counting and fatigue, the Euler load, and the design over a speed range.

use std::path::{Path, PathBuf};

use assert_cmd::Command;
use railride::model::VehicleModel;
use railride::model::design::design_bars;
use railride::sim::bars::fatigue::SnCurve;
use railride::sim::bars::rainflow::{Counted, count};
use railride::sim::run::{RunOptions, Simulator};
use railride::sim::trace::MemorySink;
use railride::track::TrackModel;

mod layout;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn coach() -> PathBuf {
    root().join("vehicles/coach.toml")
}

/// The shipped coach with extra variants: `steel` (solid steel bars with their mass, sized for
/// `target_bending_hz`), `steel-rigid-tube` (a tube of 10 mm wall).
const EXTRA: &str = r#"
[[variant]]
name = "steel"
[variant.bars]
count = 2
x1_m = 8.5
x2_m = 17.5
offset_m = 1.5
youngs_modulus_pa = 210.0e9
density_kg_m3 = 7850.0
target_bending_hz = 11.0

[[variant]]
name = "tube"
[variant.bars]
count = 2
x1_m = 8.5
x2_m = 17.5
offset_m = 1.5
youngs_modulus_pa = 210.0e9
density_kg_m3 = 7850.0
wall_thickness_m = 0.01
target_bending_hz = 11.0
"#;

fn vehicle_file(dir: &Path, extra: &str) -> PathBuf {
    let p = dir.join("coach-steel.toml");
    let text = std::fs::read_to_string(coach()).unwrap() + extra;
    std::fs::write(&p, text).unwrap();
    p
}

fn run(args: &[&str]) -> (i32, String, String) {
    let out = Command::cargo_bin("railride")
        .unwrap()
        .current_dir(root())
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Massless bars on rigid anchors (the shipped ideal variants): the sizing is today's exactly.
/// The numbers are those the binary before the change printed for
/// `design-bars vehicles/coach.toml --target-frequency 12 --json` (bit-equal: the same
/// bisection on the effective stiffness, which alone sets the frequency of massless bars).
#[test]
fn massless_rigid_sizing_equals_todays() {
    let (_, _, d) = design_bars(&coach(), None, 12.0, &[]).unwrap();
    assert_eq!(d.effective_stiffness_n_m, 240990731.12572592);
    assert_eq!(d.achieved_hz, 11.999451625885293);
    assert_eq!(d.diameter_m, Some(0.1146744950066267));
    assert_eq!(d.evaluations, 14);
    assert!(!d.mass_consistent);
    assert_eq!(d.bar_mass_total_kg, 0.0);
}

/// Steel bars with their mass: the diameter grows monotonically with the target, the frequency
/// with the bars' mass is below the one without it (lumped masses only lower frequencies, at
/// the same stiffness), the mass follows `count·ρ·π·d²/4·L` and the stiffness `E·A/L` (1e-12:
/// the same formulas), and the tube of 10 mm wall carries the solid bar's area at the same
/// target (±0.2 %: the same area within the bisection's frequency tolerance).
#[test]
fn steel_sizing_monotone_and_mass_lowers_frequency() {
    let dir = tempfile::tempdir().unwrap();
    let file = vehicle_file(dir.path(), EXTRA);
    let mut last = 0.0;
    for target in [9.0, 10.0, 11.0, 12.0, 13.0] {
        let (_, _, d) = design_bars(&file, Some("steel"), target, &[]).unwrap();
        assert!(d.mass_consistent);
        let dm = d.diameter_m.unwrap();
        assert!(dm > last, "{target} Hz: {dm} after {last}");
        last = dm;
        assert!((d.achieved_hz - target).abs() / target < 1e-3);
        assert!(
            d.achieved_hz < d.massless_hz,
            "{target}: {} vs {}",
            d.achieved_hz,
            d.massless_hz
        );
        let area = std::f64::consts::PI * dm * dm / 4.0;
        let mass = 2.0 * 7850.0 * area * 9.0;
        assert!((d.bar_mass_total_kg - mass).abs() / mass < 1e-12);
        let k = 210e9 * area / 9.0;
        assert!((d.axial_stiffness_n_m.unwrap() - k).abs() / k < 1e-12);
        assert!((d.effective_stiffness_n_m - k).abs() / k < 1e-12);
        let (_, _, t) = design_bars(&file, Some("tube"), target, &[]).unwrap();
        let (o, w) = (t.diameter_m.unwrap(), 0.01);
        let tube_area = std::f64::consts::PI * w * (o - w);
        assert!(
            (tube_area - area).abs() / area < 2e-3,
            "{tube_area} vs {area}"
        );
    }
    // The shipped steel variants sit at their frequencies (diameters rounded to 0.1 mm: 0.1 %).
    for (v, f) in [
        ("bars-11hz-steel", 11.0),
        ("bars-12hz-steel", 12.0),
        ("bars-13hz-steel", 13.0),
    ] {
        let m = VehicleModel::load(&coach(), Some(v)).unwrap();
        let got = m.carbody_first_bending_hz().unwrap();
        assert!((got - f).abs() / f < 1e-3, "{v}: {got}");
    }
}

/// A target beyond what steel bars reach is refused (exit 2) naming the highest frequency any
/// diameter gives (13.449 Hz at 290 mm on this geometry) and the massless rigid-bar limit.
#[test]
fn beyond_limit_refused_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let file = vehicle_file(dir.path(), EXTRA);
    let (code, _, err) = run(&[
        "design-bars",
        file.to_str().unwrap(),
        "--variant",
        "steel",
        "--target-frequency",
        "14",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("--target-frequency") && err.contains("13.44") && err.contains("at most"),
        "{err}"
    );
    assert!(err.contains("15.07"), "{err}");
    // A variant whose target is beyond it fails to load, naming its field.
    let bad = EXTRA.replace("target_bending_hz = 11.0", "target_bending_hz = 14.0");
    let file = vehicle_file(dir.path(), &bad);
    let (code, _, err) = run(&["modes", file.to_str().unwrap(), "--variant", "steel"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("bars.target_bending_hz"), "{err}");
}

/// The recorded bar force equals `k_eff·e·(θ(x2) − θ(x1))` from the recorded anchor rotations
/// (1e-9 of the peak force: the same linear combination evaluated two ways), and the stress is
/// `F/A` (1e-12).
#[test]
fn bar_force_from_recorded_rotations() {
    let m = VehicleModel::load(&coach(), Some("bars-12hz-steel")).unwrap();
    let track = TrackModel::load(&root().join("tracks/ore-b176-low.toml")).unwrap();
    let sim = Simulator::new(&m, 1000.0, railride::integrate::IntegratorKind::Exact).unwrap();
    let options = RunOptions {
        speed_kmh: 200.0,
        duration_s: 10.0,
        sample_rate_hz: 1000.0,
        ..RunOptions::default()
    };
    let mut sink = MemorySink::default();
    let r = sim.run(&track, &options, &mut sink).unwrap();
    let b = m.bars().unwrap();
    let (f, s) = (
        sink.channel("bars_force_n").unwrap(),
        sink.channel("bars_stress_pa").unwrap(),
    );
    let (t1, t2) = (
        sink.channel("bars_theta_x1_rad").unwrap(),
        sink.channel("bars_theta_x2_rad").unwrap(),
    );
    let peak = f.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    assert!(peak > 100.0, "{peak}");
    let area = std::f64::consts::PI * 0.1198f64.powi(2) / 4.0;
    for i in 0..f.len() {
        let closed = b.effective_stiffness_n_m * b.offset_m * (t2[i] - t1[i]);
        assert!(
            (f[i] - closed).abs() <= 1e-9 * peak,
            "{i}: {} vs {closed}",
            f[i]
        );
        assert!((s[i] - f[i] / area).abs() <= 1e-12 * peak / area);
    }
    let summary = r.bars.unwrap();
    assert_eq!(summary.force_peak_n, peak);
    let rms = (f.iter().map(|v| v * v).sum::<f64>() / f.len() as f64).sqrt();
    assert!((summary.force_rms_n - rms).abs() / rms < 1e-12);
    // The Euler load of the summary is π²EI/L² (K = 1), and its margin over the peak compression.
    let i = std::f64::consts::PI * 0.1198f64.powi(4) / 64.0;
    let pe = std::f64::consts::PI.powi(2) * 210e9 * i / 81.0;
    assert!((summary.euler_load_n.unwrap() - pe).abs() / pe < 1e-12);
    let comp = -f.iter().copied().fold(f64::INFINITY, f64::min);
    assert!((summary.buckling_margin.unwrap() - pe / comp).abs() / (pe / comp) < 1e-12);
    // The spectral method's rms force from the transfer function agrees with the time domain
    // (10 s of record: 10 %, the estimate's scatter; both are the same linear model).
    let sp = railride::sim::spectral::spectral_run(
        &m,
        &track,
        200.0,
        &railride::linear::spectrum::SpectralGrid::default(),
    )
    .unwrap();
    let fs = sp.bar_force_rms_n.unwrap();
    assert!((fs - rms).abs() / rms < 0.10, "{fs} vs {rms}");
}

/// The Euler load for the stated end condition: `π²EI/(K·L)²` with `K = 1` (pinned–pinned,
/// the default) and `K = 0.5` (fixed–fixed) from `buckling_length_factor`; a tube's `I` is
/// `π(d⁴ − (d − 2t)⁴)/64` (1e-12).
#[test]
fn euler_load_closed_form() {
    let base = std::fs::read_to_string(coach()).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let pi = std::f64::consts::PI;
    for (k_text, k, section, inertia) in [
        ("", 1.0, "diameter_m = 0.1", pi * 0.1f64.powi(4) / 64.0),
        (
            "buckling_length_factor = 0.5\n",
            0.5,
            "outer_diameter_m = 0.2\nwall_thickness_m = 0.01",
            pi * (0.2f64.powi(4) - 0.18f64.powi(4)) / 64.0,
        ),
    ] {
        let text = format!(
            "{base}\n[[variant]]\nname = \"e\"\n[variant.bars]\ncount = 2\nx1_m = 8.5\nx2_m = 17.5\noffset_m = 1.5\nyoungs_modulus_pa = 210.0e9\ndensity_kg_m3 = 7850.0\n{section}\n{k_text}"
        );
        let p = dir.path().join("e.toml");
        std::fs::write(&p, text).unwrap();
        let m = VehicleModel::load(&p, Some("e")).unwrap();
        let want = pi * pi * 210e9 * inertia / (k * 9.0f64).powi(2);
        let got = m.bars().unwrap().euler_load_n().unwrap();
        assert!((got - want).abs() / want < 1e-12, "{got} vs {want}");
    }
}

/// Rainflow counting against the worked example of ASTM E1049-85 (2017), Fig. 6 / §5.4.4:
/// the load sequence A…I = −2, 1, −3, 5, −1, 3, −4, 4, −2 gives the cycle table
/// range 3: 0.5, 4: 1.5, 6: 0.5, 8: 1.0, 9: 0.5 (and 0 at 1, 2, 5, 7, 10).
#[test]
fn rainflow_astm_e1049_example() {
    let seq = [-2.0, 1.0, -3.0, 5.0, -1.0, 3.0, -4.0, 4.0, -2.0];
    let table = |c: &[Counted]| -> Vec<f64> {
        let mut t = vec![0.0; 11];
        for x in c {
            t[x.range.round() as usize] += x.count;
        }
        t
    };
    let want = vec![0.0, 0.0, 0.0, 0.5, 1.5, 0.0, 0.5, 0.0, 1.0, 0.5, 0.0];
    assert_eq!(table(&count(&seq)), want);
    // Sampled finely (linear ramps between the points, plateaus, repeated samples), the same
    // turning points give the same table.
    let mut fine = Vec::new();
    for w in seq.windows(2) {
        for k in 0..10 {
            fine.push(w[0] + (w[1] - w[0]) * k as f64 / 10.0);
        }
        fine.push(w[1]);
    }
    fine.push(-2.0);
    assert_eq!(table(&count(&fine)), want);
}

/// Fatigue damage for the EN 1993-1-9 curve: a constant-amplitude history of `n` cycles of
/// range Δσ gives `n/N(Δσ)` on each branch (m = 3 above Δσ_D, m = 5 between Δσ_D and Δσ_L, none
/// below the cut-off), with Δσ_D = 0.737·Δσ_C and Δσ_L = 0.549·Δσ_D (1e-12).
#[test]
fn en1993_damage_branches() {
    let c = SnCurve::en1993(71.0);
    assert!((c.fatigue_limit_pa / 71e6 - (0.4f64).powf(1.0 / 3.0)).abs() < 1e-12);
    assert!((c.cut_off_pa / c.fatigue_limit_pa - 0.05f64.powf(0.2)).abs() < 1e-12);
    for (range, want_n) in [
        (100e6, 2e6 * (71.0f64 / 100.0).powi(3)),
        (71e6, 2e6),
        (45e6, 5e6 * (c.fatigue_limit_pa / 45e6).powi(5)),
    ] {
        // 1000 full cycles of a sine of that range, sampled at 20 points per cycle.
        let s: Vec<f64> = (0..=20_000)
            .map(|i| 0.5 * range * (std::f64::consts::TAU * i as f64 / 20.0).sin())
            .collect();
        let counted = count(&s);
        let d = c.damage(&counted);
        let want = 1000.0 / want_n;
        // The record's ends count as half cycles (the residue): within one cycle in 1000.
        assert!((d - want).abs() / want < 1.5e-3, "{range}: {d} vs {want}");
    }
    assert_eq!(c.cycles(20e6), f64::INFINITY);
}

fn design_json(file: &Path, extra: &[&str]) -> serde_json::Value {
    let mut args = vec![
        "--json",
        "design-bars",
        file.to_str().unwrap(),
        "--variant",
        "steel",
        "--minimise",
        "n_mvz",
        "--position",
        "centre",
        "--speeds",
        "200:300:100",
    ];
    args.extend_from_slice(extra);
    let (code, out, err) = run(&args);
    assert_eq!(code, 0, "{err}");
    serde_json::from_str(&out).unwrap()
}

/// The optimiser on a problem with a known optimum: comfort improves with the bars' size on
/// this coach, so under a mass cap of 1000 kg the optimum is the heaviest bar the cap allows.
/// A brute-force sweep of a 1-mm grid finds it; the optimiser (a 20-mm grid and its
/// golden-section refinement) finds the same within the fine grid's step, with an objective no
/// worse. The time-domain confirmation (120 s per speed, the spectral definition of N_MV^Z)
/// agrees with the spectral objective within 3 %. `--jobs 1` and `--jobs 2` print the same bytes.
#[test]
fn speed_range_design_against_brute_force() {
    let dir = tempfile::tempdir().unwrap();
    let file = vehicle_file(dir.path(), EXTRA);
    let coarse = [
        "--diameters",
        "0.02:0.30:0.02",
        "--max-added-mass-kg",
        "1000",
    ];
    let opt = design_json(&file, &[&coarse[..], &["--jobs", "2"]].concat());
    let brute = design_json(
        &file,
        &[
            "--diameters",
            "0.06:0.14:0.001",
            "--max-added-mass-kg",
            "1000",
            "--confirm-duration",
            "10",
        ],
    );
    let best_grid = brute["result"]["grid"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|c| c["added_mass_kg"].as_f64().unwrap() <= 1000.0)
        .min_by(|a, b| {
            a["objective"]
                .as_f64()
                .unwrap()
                .total_cmp(&b["objective"].as_f64().unwrap())
        })
        .unwrap()
        .clone();
    let (d_opt, d_brute) = (
        opt["result"]["best"]["diameter_m"].as_f64().unwrap(),
        best_grid["diameter_m"].as_f64().unwrap(),
    );
    assert!((d_opt - d_brute).abs() <= 1e-3, "{d_opt} vs {d_brute}");
    let o = opt["result"]["best"]["objective"].as_f64().unwrap();
    assert!(o <= best_grid["objective"].as_f64().unwrap() + 1e-12);
    assert!(opt["result"]["best"]["added_mass_kg"].as_f64().unwrap() <= 1000.0);
    let td = opt["result"]["confirmed_objective"].as_f64().unwrap();
    assert!(
        (td - o).abs() / o < 0.03,
        "time domain {td} vs spectral {o}"
    );
    // Better than the base coach at each speed.
    for c in opt["result"]["confirmation"].as_array().unwrap() {
        assert!(c["spectral"].as_f64() < c["base_spectral"].as_f64());
    }
    let a = run(&[
        "--json",
        "design-bars",
        file.to_str().unwrap(),
        "--variant",
        "steel",
        "--minimise",
        "n_mvz",
        "--speeds",
        "250",
        "--diameters",
        "0.04:0.12:0.04",
        "--confirm-duration",
        "10",
        "--jobs",
        "1",
    ]);
    let mut args_two = vec![
        "--json",
        "design-bars",
        file.to_str().unwrap(),
        "--variant",
        "steel",
        "--minimise",
        "n_mvz",
        "--speeds",
        "250",
        "--diameters",
        "0.04:0.12:0.04",
        "--confirm-duration",
        "10",
    ];
    args_two.extend(["--jobs", "2"]);
    let b = run(&args_two);
    assert_eq!(a.0, 0, "{}", a.2);
    assert_eq!(a.1, b.1);
}

/// Bad input → exit 2 naming the option: negative wall thickness, a wall thicker than the
/// radius, an empty speed range, an impossible mass cap; and in the file, a negative wall and a
/// wall thicker than the radius name their keys.
#[test]
fn design_bad_input_named() {
    let dir = tempfile::tempdir().unwrap();
    let file = vehicle_file(dir.path(), EXTRA);
    let f = file.to_str().unwrap();
    let base = [
        "design-bars",
        f,
        "--variant",
        "steel",
        "--minimise",
        "n_mvz",
    ];
    for (mut extra, want) in [
        (
            vec!["--wall-thickness", "-0.01"],
            vec!["--wall-thickness", "-0.01", "> 0"],
        ),
        (
            vec!["--wall-thickness", "0.02", "--diameters", "0.03:0.1:0.01"],
            vec!["--wall-thickness", "thicker than the radius"],
        ),
        (
            vec!["--speeds", "300:200:10"],
            vec!["--speeds", "empty range"],
        ),
        (
            vec!["--max-added-mass-kg", "10", "--diameters", "0.05:0.1:0.01"],
            vec!["--max-added-mass-kg", "no design meets it"],
        ),
        (
            vec!["--max-added-mass-kg", "-5"],
            vec!["--max-added-mass-kg", "> 0"],
        ),
        (
            vec!["--diameters", "0.1:0.05:0.01"],
            vec!["--diameters", "empty range"],
        ),
        (
            vec!["--objective", "median"],
            vec!["--objective", "mean or max"],
        ),
        (vec!["--position", "roof"], vec!["--position", "roof"]),
    ] {
        if !extra.contains(&"--speeds") {
            extra.extend(["--speeds", "200"]);
        }
        let (code, _, err) = run(&[&base[..], &extra[..]].concat());
        assert_eq!(code, 2, "{extra:?}: {err}");
        for w in want {
            assert!(err.contains(w), "{extra:?}: {err}");
        }
        assert!(!err.contains("panicked"), "{err}");
    }
    for (bad, want) in [
        (
            "wall_thickness_m = -0.01",
            vec!["variant[", "bars.wall_thickness_m", "-0.01"],
        ),
        (
            "outer_diameter_m = 0.03\nwall_thickness_m = 0.02",
            vec!["bars.wall_thickness_m", "radius"],
        ),
    ] {
        let extra = EXTRA.replace("wall_thickness_m = 0.01", bad);
        let file = vehicle_file(dir.path(), &extra);
        let (code, _, err) = run(&["modes", file.to_str().unwrap(), "--variant", "tube"]);
        assert_eq!(code, 2, "{bad}: {err}");
        for w in want {
            assert!(err.contains(w), "{bad}: {err}");
        }
    }
}
