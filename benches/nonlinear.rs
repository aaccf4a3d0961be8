//! Cost of the non-linear elements: a 300-s run (run only) of the coach at 300 km/h on ORE high
//! with the 30 mm dip, linear (`base`: the modal block stepper) against `stops-and-curves`
//! (dense exact step + Newton on four element forces).

use criterion::{Criterion, criterion_group, criterion_main};
use railride::integrate::IntegratorKind;
use railride::model::VehicleModel;
use railride::sim::run::{RunOptions, Simulator};
use railride::sim::sweep::NullSink;
use railride::track::TrackModel;

fn data(path: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(path)
}

fn bench(c: &mut Criterion) {
    let track = TrackModel::load(&data("tracks/ore-b176-high-dip30.toml")).unwrap();
    let options = RunOptions {
        speed_kmh: 300.0,
        duration_s: 300.0,
        ..RunOptions::default()
    };
    let mut group = c.benchmark_group("nonlinear");
    group.sample_size(10);
    for name in ["base", "stops-and-curves"] {
        let v = VehicleModel::load(&data("vehicles/coach.toml"), Some(name)).unwrap();
        let sim = Simulator::new(&v, 1000.0, IntegratorKind::Exact).unwrap();
        group.bench_function(format!("{name}: 300 s at 1 kHz, 300 km/h"), |b| {
            b.iter(|| sim.run(&track, &options, &mut NullSink).unwrap())
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
