//! A standalone run may evaluate comfort on a second thread while the first steps
//! (`Simulator::with_pipeline`, `railride simulate` with two or more threads): every result is
//! the same bits as the one-thread run, for every shipped vehicle and variant on wheelsets
//! (linear, with bars and their monitor, with non-linear elements), both integrators, with and
//! without settling. `src/sim/stepping.rs` tests the errors (a non-finite sample) the same way.

use railride::integrate::IntegratorKind;
use railride::model::VehicleModel;
use railride::sim::run::{RunOptions, Simulator};
use railride::sim::sweep::NullSink;
use railride::track::TrackModel;

fn data(path: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(path)
}

/// The JSON of one run, the comfort side on a second thread or not.
fn result(
    vehicle: &VehicleModel,
    track: &TrackModel,
    options: &RunOptions,
    pipeline: bool,
) -> String {
    let sim = Simulator::new(vehicle, options.sample_rate_hz, options.integrator)
        .unwrap()
        .with_pipeline(pipeline);
    let run = sim.run(track, options, &mut NullSink).unwrap();
    serde_json::to_string(&run).unwrap()
}

#[test]
fn pipelined_runs_give_the_one_thread_bits_on_every_shipped_vehicle() {
    let track = TrackModel::load(&data("tracks/ore-b176-low.toml")).unwrap();
    let options = RunOptions {
        speed_kmh: 200.0,
        duration_s: 12.0,
        ..RunOptions::default()
    };
    let mut runs = 0;
    for file in [
        "vehicles/coach.toml",
        "vehicles/manchester.toml",
        "vehicles/demonstrator.toml",
        "vehicles/rail-coupon.toml",
    ] {
        let path = data(file);
        for variant in VehicleModel::base_and_variants(&path).unwrap() {
            let vehicle = VehicleModel::load(&path, variant.as_deref()).unwrap();
            if !vehicle.has_track_input() {
                continue;
            }
            let one = result(&vehicle, &track, &options, false);
            let two = result(&vehicle, &track, &options, true);
            assert_eq!(one, two, "{file} {variant:?}");
            runs += 1;
        }
    }
    // The coach's base and eleven variants, the Manchester coach; the demonstrator and the rail
    // coupon stand on ground springs.
    assert!(runs >= 13, "{runs} runs");
}

/// HHT-α (one sample at a time behind the block interface) and a record that starts with the
/// initial state (no settling).
#[test]
fn pipelined_runs_give_the_one_thread_bits_with_hht_and_without_settling() {
    let track = TrackModel::load(&data("tracks/fra-class-4.toml")).unwrap();
    let coach = data("vehicles/coach.toml");
    for variant in [None, Some("bars-12hz-steel")] {
        let vehicle = VehicleModel::load(&coach, variant).unwrap();
        for (integrator, settle_s) in [
            (IntegratorKind::Exact, Some(0.0)),
            (IntegratorKind::Newmark { alpha: 0.05 }, None),
            (IntegratorKind::Newmark { alpha: 0.0 }, Some(0.0)),
        ] {
            let options = RunOptions {
                speed_kmh: 160.0,
                duration_s: 8.0,
                integrator,
                settle_s,
                ..RunOptions::default()
            };
            let one = result(&vehicle, &track, &options, false);
            let two = result(&vehicle, &track, &options, true);
            assert_eq!(one, two, "{variant:?} {integrator:?} {settle_s:?}");
        }
    }
}

/// A profile made ahead (`Simulator::track_profile`, what `railride simulate` does while the
/// vehicle file's other variants are checked) gives the bits of `run`; one made for another
/// seed, speed or settling time is refused, not read.
#[test]
fn a_profile_made_ahead_gives_the_run_and_must_match_its_options() {
    let track = TrackModel::load(&data("tracks/ore-b176-low.toml")).unwrap();
    let vehicle = VehicleModel::load(&data("vehicles/coach.toml"), None).unwrap();
    let options = RunOptions {
        speed_kmh: 200.0,
        duration_s: 12.0,
        ..RunOptions::default()
    };
    let sim = Simulator::new(&vehicle, options.sample_rate_hz, options.integrator)
        .unwrap()
        .with_pipeline(true);
    let profile = sim.track_profile(&track, &options).unwrap();
    let ahead = sim
        .run_on(&track, &options, profile, &mut NullSink)
        .unwrap();
    assert_eq!(
        serde_json::to_string(&ahead).unwrap(),
        result(&vehicle, &track, &options, false)
    );
    for other in [
        RunOptions {
            seed: options.seed + 1,
            ..options.clone()
        },
        RunOptions {
            speed_kmh: 201.0,
            ..options.clone()
        },
        RunOptions {
            settle_s: Some(4.0),
            ..options.clone()
        },
    ] {
        let profile = sim.track_profile(&track, &other).unwrap();
        let err = sim
            .run_on(&track, &options, profile, &mut NullSink)
            .unwrap_err()
            .to_string();
        assert!(err.contains("track_profile"), "{err}");
    }
}
