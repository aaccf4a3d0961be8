//! Speed of a time-domain run and of the spectral method on the shipped coach.

use criterion::{Criterion, criterion_group, criterion_main};
use railride::integrate::IntegratorKind;
use railride::integrate::block::{BLOCK_STEPS as L, FormChoice, block_form};
use railride::integrate::exact::Discretisation;
use railride::integrate::scheme::Scheme;
use railride::integrate::state_space::StateSpace;
use railride::linear::spectrum::SpectralGrid;
use railride::model::VehicleModel;
use railride::sim::run::{RunOptions, Simulator};
use railride::sim::spectral::spectral_run;
use railride::sim::sweep::NullSink;
use railride::track::TrackModel;
#[path = "../tests/common/fixed_bars.rs"]
mod fixed_bars;
use fixed_bars::fixed_bars;

fn data(path: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(path)
}

fn bench(c: &mut Criterion) {
    let vehicle = VehicleModel::load(&data("vehicles/coach.toml"), Some("bars-12hz")).unwrap();
    let track = TrackModel::load(&data("tracks/ore-b176-low.toml")).unwrap();
    let mut group = c.benchmark_group("coach");
    group.sample_size(10);
    group.bench_function(
        "simulate 300 s at 1 kHz, 300 km/h, exact (prepare + run)",
        |b| {
            b.iter(|| {
                let sim = Simulator::new(&vehicle, 1000.0, IntegratorKind::Exact).unwrap();
                let options = RunOptions {
                    speed_kmh: 300.0,
                    duration_s: 300.0,
                    ..RunOptions::default()
                };
                sim.run(&track, &options, &mut NullSink).unwrap()
            })
        },
    );
    let sim = Simulator::new(&vehicle, 1000.0, IntegratorKind::Exact).unwrap();
    group.bench_function("simulate 300 s at 1 kHz, 300 km/h, exact (run only)", |b| {
        let options = RunOptions {
            speed_kmh: 300.0,
            duration_s: 300.0,
            ..RunOptions::default()
        };
        b.iter(|| sim.run(&track, &options, &mut NullSink).unwrap())
    });
    // A/B in one group: the run on one thread against the comfort side on a second thread
    // (`Simulator::with_pipeline`, what `railride simulate` does with two or more threads).
    let pipelined = Simulator::new(&vehicle, 1000.0, IntegratorKind::Exact)
        .unwrap()
        .with_pipeline(true);
    group.bench_function(
        "simulate 300 s at 1 kHz, 300 km/h, exact (run only, comfort on a second thread)",
        |b| {
            let options = RunOptions {
                speed_kmh: 300.0,
                duration_s: 300.0,
                ..RunOptions::default()
            };
            b.iter(|| pipelined.run(&track, &options, &mut NullSink).unwrap())
        },
    );
    group.bench_function("spectral method, one speed", |b| {
        b.iter(|| spectral_run(&vehicle, &track, 300.0, &SpectralGrid::default()).unwrap())
    });
    group.finish();

    // One 300-s run (run only) of the base coach and of the variants with internal states or
    // equipment, each labelled with its state size 2n + n_z.
    let mut variants = c.benchmark_group("coach variants");
    variants.sample_size(10);
    for name in ["base", "air-springs", "damper-bushes", "equipment-absorber"] {
        let v = VehicleModel::load(&data("vehicles/coach.toml"), Some(name)).unwrap();
        let sim = Simulator::new(&v, 1000.0, IntegratorKind::Exact).unwrap();
        let options = RunOptions {
            speed_kmh: 300.0,
            duration_s: 300.0,
            ..RunOptions::default()
        };
        let label = format!(
            "{name}: simulate 300 s at 1 kHz, 300 km/h (state {})",
            v.system().state_size()
        );
        variants.bench_function(label, |b| {
            b.iter(|| sim.run(&track, &options, &mut NullSink).unwrap())
        });
    }
    variants.finish();

    // One exact step (state update + all outputs) against the state size: the coach with mode
    // cut-offs of 100, 300 (default) and 1000 Hz.
    let mut steps = c.benchmark_group("exact step");
    let path = data("vehicles/coach.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    for cutoff in [100.0, 300.0, 1000.0] {
        let t = text.replace(
            "mode_cutoff_hz = 300.0",
            &format!("mode_cutoff_hz = {cutoff:.1}"),
        );
        let t = fixed_bars(&t, &path, cutoff);
        let v = VehicleModel::from_text(t, &path, Some("bars-12hz")).unwrap();
        let outputs = v.outputs();
        let ss = StateSpace::new(v.system(), &outputs).unwrap();
        let disc = Discretisation::first_order_hold(&ss.a, &ss.b, 1e-3);
        let scheme = Scheme::Exact(block_form(&ss, &disc, FormChoice::Auto));
        let n = v.system().dof();
        let nw = v.system().wheelsets();
        let state = v.system().state_size();
        let rows: Vec<usize> = (0..outputs.len()).collect();
        let zeros = (vec![0.0; n], vec![0.0; nw]);
        let mut stepper = scheme.start(
            &ss,
            outputs.len(),
            (&zeros.0, &zeros.0),
            (&zeros.1, &zeros.1),
        );
        let mut eta = vec![0.0; nw * L];
        let etad = vec![0.0; nw * L];
        let mut k = 0u64;
        steps.bench_function(format!("state {state}, {} outputs", outputs.len()), |b| {
            b.iter(|| {
                k += 1;
                eta[0] = (k as f64 * 1e-3).sin() * 1e-3;
                stepper.advance(&eta, &etad, 1, &rows);
                stepper.output(0)[0]
            })
        });
    }
    steps.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
