//! The coach with non-linear elements: the limits where the elements stay linear equal the
//! linear runs to 1e-9 (stops that never close; a one-slope damper curve, rigid and on bushes),
//! and on ORE high with a 30 mm dip at 300 km/h the contacts reported match the secondary
//! deflection trace.

use std::path::{Path, PathBuf};

use railride::integrate::IntegratorKind;
use railride::model::VehicleModel;
use railride::sim::run::{RunOptions, Simulator};
use railride::sim::trace::MemorySink;
use railride::track::TrackModel;

fn data(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(path)
}

/// The coach file with `tail` added to `[bogies]` (and the linear damping keys removed when
/// curves replace them).
fn coach_with(tail: &str, drop: &[&str]) -> String {
    let mut text = std::fs::read_to_string(data("vehicles/coach.toml")).unwrap();
    for key in drop {
        let at = text.find(&format!("{key} = ")).unwrap();
        let end = at + text[at..].find('\n').unwrap() + 1;
        text.replace_range(at..end, "");
    }
    let at = text.find("[[variant]]").unwrap();
    format!("{}{tail}\n{}", &text[..at], &text[at..])
}

fn run(vehicle: &VehicleModel, track: &TrackModel, speed: f64, duration: f64) -> MemorySink {
    let sim = Simulator::new(vehicle, 1000.0, IntegratorKind::Exact).unwrap();
    let mut sink = MemorySink::default();
    sim.run(
        track,
        &RunOptions {
            speed_kmh: speed,
            duration_s: duration,
            seed: 3,
            ..RunOptions::default()
        },
        &mut sink,
    )
    .unwrap();
    sink
}

/// Largest difference over every channel of `linear`, relative to that channel's rms.
fn worst_difference(linear: &MemorySink, other: &MemorySink) -> f64 {
    let layout = linear.layout.as_ref().unwrap();
    let mut worst: f64 = 0.0;
    for (c, ch) in layout.channels.iter().enumerate() {
        let a = &linear.values[c];
        let b = other.channel(&ch.name).unwrap();
        let finite: Vec<(f64, f64)> = a
            .iter()
            .zip(b)
            .filter(|(x, _)| x.is_finite())
            .map(|(x, y)| (*x, *y))
            .collect();
        let rms = (finite.iter().map(|(x, _)| x * x).sum::<f64>() / finite.len() as f64).sqrt();
        if rms == 0.0 {
            continue;
        }
        for (x, y) in finite {
            worst = worst.max((x - y).abs() / rms);
        }
    }
    worst
}

/// Stops with a 1 m clearance (the largest deflection is a few cm) and one-slope curves equal
/// to the linear dampers: every channel equals the linear run's to 1e-9 of its rms (the
/// non-linear path steps the dense exact form, the linear path the modal form: the two agree
/// to rounding, ~1e-12). Also on bushes (the `damper-bushes` variant: the curve as the
/// dashpot's law).
#[test]
fn limits_equal_the_linear_run() {
    let track = TrackModel::load(&data("tracks/ore-b176-high.toml")).unwrap();
    let stops = "[bogies.secondary_bump_stop]\nclearance_m = 1.0\nstiffness_n_m = 3.0e6\nprogressive_n_m3 = 5.0e9\ndamping_n_s_m = 2.0e3\nrebound_clearance_m = 1.0\n\
                 [bogies.primary_bump_stop]\nclearance_m = 1.0\nstiffness_n_m = 5.0e6\n";
    let curves = "[bogies.secondary_damper_curve]\nvelocity_m_s = [0.0, 1.0]\nforce_n = [0.0, 40.0e3]\n\
                  [bogies.primary_damper_curve]\nvelocity_m_s = [-2.0, 0.0, 2.0]\nforce_n = [-52.0e3, 0.0, 52.0e3]\n";
    let cases = [
        ("stops", coach_with(stops, &[])),
        (
            "curves",
            coach_with(
                curves,
                &["secondary_damping_n_s_m", "primary_damping_n_s_m"],
            ),
        ),
    ];
    for variant in [None, Some("damper-bushes")] {
        let base = VehicleModel::load(&data("vehicles/coach.toml"), variant).unwrap();
        let linear = run(&base, &track, 250.0, 10.0);
        for (name, text) in &cases {
            let v = VehicleModel::from_text(text.clone(), &data("vehicles/coach.toml"), variant)
                .unwrap();
            assert!(!v.nonlinear().is_empty());
            let other = run(&v, &track, 250.0, 10.0);
            let worst = worst_difference(&linear, &other);
            println!("{name} {variant:?}: worst difference {worst:.2e} of the channel rms");
            assert!(worst < 1e-9, "{name} {variant:?}: {worst:e}");
        }
    }
}

/// Coach `stops-and-curves` on ORE high with the 30 mm dip at 300 km/h: the stops close (on the
/// dip and on the roughness); the contacts and the share of time closed reported equal those
/// counted from the secondary deflection trace (closed while the compression exceeds the 25 mm
/// clearance, the elastomer's damping able to unload it only at the very edge), and the force
/// channel is zero while open.
#[test]
fn contacts_match_the_deflection_trace() {
    let track = TrackModel::load(&data("tracks/ore-b176-high-dip30.toml")).unwrap();
    let v = VehicleModel::load(&data("vehicles/coach.toml"), Some("stops-and-curves")).unwrap();
    let sim = Simulator::new(&v, 1000.0, IntegratorKind::Exact).unwrap();
    let mut sink = MemorySink::default();
    let result = sim
        .run(
            &track,
            &RunOptions {
                speed_kmh: 300.0,
                duration_s: 20.0,
                seed: 1,
                ..RunOptions::default()
            },
            &mut sink,
        )
        .unwrap();
    let stats = result.nonlinear.expect("non-linear statistics");
    assert_eq!(stats.unconverged_steps, 0);
    let clearance = 0.025;
    let mut total = 0;
    for side in ["front", "rear"] {
        let d = sink
            .channel(&format!("secondary-{side}_deflection_m"))
            .unwrap();
        let f = sink
            .channel(&format!("secondary-{side}-bump-stop_force_n"))
            .unwrap();
        let flag = sink
            .channel(&format!("secondary-{side}-bump-stop_closed"))
            .unwrap();
        let closed: Vec<bool> = d.iter().map(|x| -x > clearance).collect();
        let mut contacts = 0;
        for i in 1..closed.len() {
            contacts += usize::from(closed[i] && !closed[i - 1]);
        }
        let share = closed.iter().filter(|c| **c).count() as f64 / closed.len() as f64;
        let e = stats
            .elements
            .iter()
            .find(|e| e.name == format!("secondary-{side} bump stop"))
            .unwrap();
        println!(
            "{side}: contacts {} (trace {contacts}), closed {:.4} (trace {share:.4}), largest force {:.0} N",
            e.contacts, e.active_share, e.max_force_n
        );
        assert_eq!(e.contacts as usize, contacts, "{side}");
        assert!((e.active_share - share).abs() <= 2.0 / closed.len() as f64 * contacts as f64);
        for i in 0..d.len() {
            if !closed[i] {
                assert_eq!(f[i], 0.0, "{side}: force while open at sample {i}");
                assert_eq!(flag[i], 0.0);
            }
        }
        total += contacts;
    }
    assert!(total >= 2, "the stops act on this track: {total}");
}

/// Coach `stops-and-curves` on ORE high with the 30 mm dip at 300 km/h, 60 s: the time-domain
/// rms away from the dip (the samples from 0.5 s before the leading wheelset reaches the dip to
/// 3 s after the last one leaves it are left out, the bounce mode's decay) against
/// `spectrum --linearise` (statistical linearisation at the response rms), within 10 % for the
/// raw and the Wb-weighted carbody acceleration at every position and for the secondary
/// deflections; the linearisation converges and its probability of being past the knee matches
/// the time domain's share to 0.05.
#[test]
fn time_domain_against_statistical_linearisation() {
    use railride::linear::spectrum::SpectralGrid;
    use railride::sim::spectral::spectral_run_with;
    let track = TrackModel::load(&data("tracks/ore-b176-high-dip30.toml")).unwrap();
    let v = VehicleModel::load(&data("vehicles/coach.toml"), Some("stops-and-curves")).unwrap();
    let sim = Simulator::new(&v, 1000.0, IntegratorKind::Exact).unwrap();
    let mut sink = MemorySink::default();
    let speed = 300.0;
    let result = sim
        .run(
            &track,
            &RunOptions {
                speed_kmh: speed,
                duration_s: 60.0,
                seed: 1,
                ..RunOptions::default()
            },
            &mut sink,
        )
        .unwrap();
    let vms = speed / 3.6;
    let t_dip = (1500.0 - 10.0) / vms - result.settle_s;
    let t_end = (1500.0 + 10.0 + 21.56) / vms - result.settle_s + 3.0;
    let keep: Vec<bool> = sink
        .time_s
        .iter()
        .map(|&t| t < t_dip - 0.5 || t > t_end)
        .collect();
    assert!(keep.iter().any(|k| !k), "the dip is in the record");
    let rms = |name: &str| {
        let x = sink.channel(name).unwrap();
        let (s, n) = x
            .iter()
            .zip(&keep)
            .filter(|(v, k)| **k && v.is_finite())
            .fold((0.0, 0usize), |(s, n), (v, _)| (s + v * v, n + 1));
        (s / n as f64).sqrt()
    };
    let spec = spectral_run_with(&v, &track, speed, &SpectralGrid::default(), true).unwrap();
    let lin = spec.linearisation.as_ref().unwrap();
    assert!(lin.converged, "{lin:?}");
    let mut worst: f64 = 0.0;
    for p in &spec.positions {
        for (channel, spectral) in [
            (format!("{}_az_m_s2", p.name), p.comfort.rms_m_s2),
            (format!("{}_az_wb_m_s2", p.name), p.comfort.rms_wb_m_s2),
        ] {
            let time = rms(&channel);
            let ratio = time / spectral;
            println!("{channel}: time {time:.4}, linearised {spectral:.4}, ratio {ratio:.3}");
            worst = worst.max((ratio - 1.0).abs());
        }
    }
    for side in ["front", "rear"] {
        let time = rms(&format!("secondary-{side}_deflection_m"));
        let e = lin
            .elements
            .iter()
            .find(|e| e.name == format!("secondary-{side} damper curve"))
            .unwrap();
        let ratio = time / e.deflection_rms_m;
        println!(
            "secondary-{side} deflection: time {time:.5} m, linearised {:.5} m, ratio {ratio:.3}",
            e.deflection_rms_m
        );
        worst = worst.max((ratio - 1.0).abs());
        let share = result
            .nonlinear
            .as_ref()
            .unwrap()
            .elements
            .iter()
            .find(|s| s.name == e.name)
            .unwrap()
            .active_share;
        println!(
            "  past the knee: time {share:.3}, linearised {:.3}",
            e.probability
        );
        assert!((share - e.probability).abs() < 0.05);
    }
    assert!(worst < 0.10, "worst {worst}");
}

/// Coach `stops-and-curves` with its secondary stops stiff and at zero clearance (they close on
/// every compression), at 200 km/h on ORE low: with the stiffness at 0.9 of the step limit for
/// 1 kHz (`MAX_CONTACT_OMEGA_DT`, the stop's contact frequency within 1 %: 0.81 % here), the
/// carbody and bogie acceleration rms at 1 kHz and 2 kHz converge to the 8 kHz run's: within
/// 2 % at 1 kHz, and the 2 kHz error at most half the 1 kHz one (the scheme is second order;
/// half leaves room for the track input's own sampling). At 1.1 of the limit the simulator is
/// refused before the run, naming the stop.
#[test]
fn stiff_stops_converge_inside_the_step_limit() {
    use railride::integrate::nonlinear::MAX_CONTACT_OMEGA_DT;
    let text = std::fs::read_to_string(data("vehicles/coach.toml")).unwrap();
    let with_k = |k: f64| {
        let old = "clearance_m = 0.025\nstiffness_n_m = 3.0e6\nprogressive_n_m3 = 5.0e9\n";
        assert!(text.contains(old));
        text.replace(
            old,
            &format!("clearance_m = 0.0\nstiffness_n_m = {k:e}\nprogressive_n_m3 = 0.0\n"),
        )
    };
    let load = |k: f64| {
        VehicleModel::from_text(
            with_k(k),
            &data("vehicles/coach.toml"),
            Some("stops-and-curves"),
        )
        .unwrap()
    };
    // The largest aᵀM⁻¹a over the stops: 1/(the lightest effective mass a stop acts on).
    let probe = load(3.0e6);
    let mass = probe.system().mass.clone();
    let inv_mass = probe
        .nonlinear()
        .iter()
        .filter(|e| e.law.contact_stiffness().is_some())
        .map(|e| {
            let a = &e.joint.a;
            a.dot(&mass.clone().cholesky().unwrap().solve(a))
        })
        .fold(0.0, f64::max);
    let k_limit = (MAX_CONTACT_OMEGA_DT * 1000.0).powi(2) / inv_mass;
    println!(
        "effective mass {:.1} kg, k limit at 1 kHz {k_limit:.4e} N/m",
        1.0 / inv_mass
    );
    let track = TrackModel::load(&data("tracks/ore-b176-low.toml")).unwrap();
    let v = load(0.9 * k_limit);
    let rms_at = |fs: f64| {
        let sim = Simulator::new(&v, fs, IntegratorKind::Exact).unwrap();
        let mut sink = MemorySink::default();
        let result = sim
            .run(
                &track,
                &RunOptions {
                    speed_kmh: 200.0,
                    duration_s: 10.0,
                    sample_rate_hz: fs,
                    seed: 1,
                    ..RunOptions::default()
                },
                &mut sink,
            )
            .unwrap();
        let stats = result.nonlinear.expect("non-linear statistics");
        assert_eq!(stats.unconverged_steps, 0);
        ["centre", "front-bogie", "rear-bogie"].map(|p| {
            let x = sink.channel(&format!("{p}_az_m_s2")).unwrap();
            (x.iter().map(|a| a * a).sum::<f64>() / x.len() as f64).sqrt()
        })
    };
    let fine = rms_at(8000.0);
    let e = |rms: [f64; 3]| {
        rms.iter()
            .zip(&fine)
            .map(|(a, b)| (a / b - 1.0).abs())
            .fold(0.0, f64::max)
    };
    let (r1, r2) = (rms_at(1000.0), rms_at(2000.0));
    println!("rms 8 kHz {fine:?}, 1 kHz {r1:?}, 2 kHz {r2:?}");
    let (e1, e2) = (e(r1), e(r2));
    println!("largest relative rms difference to 8 kHz: 1 kHz {e1:.3e}, 2 kHz {e2:.3e}");
    assert!(fine.iter().all(|r| r.is_finite() && *r < 50.0), "{fine:?}");
    assert!(e1 < 0.02, "1 kHz: {e1}");
    assert!(e2 <= 0.5 * e1, "2 kHz: {e2} against {e1}");

    let refused = Simulator::new(&load(1.1 * k_limit), 1000.0, IntegratorKind::Exact)
        .err()
        .expect("refused")
        .to_string();
    println!("{refused}");
    assert!(refused.contains("bump stop") && refused.contains("stiffness_n_m"));
}

/// A `bump_stop` of the element list is the template's stop: the coach with
/// `[bogies.secondary_bump_stop]` and the coach with two `[[element]] type = "bump_stop"` from
/// the carbody at each pivot to the bogie frame (the same deflection) give the same carbody and
/// bogie accelerations, to rounding (1e-12 of the channel rms: the same laws on the same
/// joints, in the same order), on ORE high with the 30 mm dip at 300 km/h, where they close.
#[test]
fn list_bump_stops_equal_the_template_stops() {
    let track = TrackModel::load(&data("tracks/ore-b176-high-dip30.toml")).unwrap();
    let stop = "clearance_m = 0.025\nstiffness_n_m = 3.0e6\nprogressive_n_m3 = 5.0e9\ndamping_n_s_m = 2.0e3\n";
    let template = coach_with(&format!("[bogies.secondary_bump_stop]\n{stop}"), &[]);
    let text = std::fs::read_to_string(data("vehicles/coach.toml")).unwrap();
    let at = text.find("[[variant]]").unwrap();
    let list = format!(
        "{}[[element]]\nname = \"stop-front\"\ntype = \"bump_stop\"\nfrom = \"carbody\"\nto = \"bogie-front\"\nx_m = 3.5\n{stop}\n\
         [[element]]\nname = \"stop-rear\"\ntype = \"bump_stop\"\nfrom = \"carbody\"\nto = \"bogie-rear\"\nx_m = 22.5\n{stop}\n{}",
        &text[..at],
        &text[at..]
    );
    let load = |t: String| VehicleModel::from_text(t, &data("vehicles/coach.toml"), None).unwrap();
    let (a, b) = (load(template), load(list));
    assert_eq!(a.nonlinear().len(), 2);
    assert_eq!(b.nonlinear().len(), 2);
    for (x, y) in a.nonlinear().iter().zip(b.nonlinear()) {
        assert_eq!(x.law, y.law);
        // The same deflection: the template writes the (zero) track coefficients out.
        assert_eq!(x.joint.a, y.joint.a);
        assert!(x.joint.a0.iter().chain(&y.joint.a0).all(|c| *c == 0.0));
    }
    let (ra, rb) = (run(&a, &track, 300.0, 20.0), run(&b, &track, 300.0, 20.0));
    let mut closed = 0.0;
    for p in ["centre", "front-bogie", "rear-bogie"] {
        let name = format!("{p}_az_m_s2");
        let (x, y) = (ra.channel(&name).unwrap(), rb.channel(&name).unwrap());
        let rms = (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt();
        let worst = x
            .iter()
            .zip(y)
            .map(|(u, v)| (u - v).abs())
            .fold(0.0, f64::max);
        println!("{name}: worst difference {:.2e} of the rms", worst / rms);
        assert!(worst <= 1e-12 * rms, "{name}: {worst:e}");
    }
    for (x, y) in [
        ("secondary-front-bump-stop_force_n", "stop-front_force_n"),
        ("secondary-rear-bump-stop_force_n", "stop-rear_force_n"),
    ] {
        let (u, v) = (ra.channel(x).unwrap(), rb.channel(y).unwrap());
        assert_eq!(u, v, "{x} against {y}");
        closed += u.iter().filter(|f| **f != 0.0).count() as f64;
    }
    assert!(closed > 0.0, "the stops close");
}
