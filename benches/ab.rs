//! The A/B pair of issue #25: one 300-s run and a small sweep, through the public API only, so
//! that the same file builds on an older commit (`docs/performance.md` says how it is run).

use criterion::{Criterion, criterion_group, criterion_main};
use railride::integrate::IntegratorKind;
use railride::model::VehicleModel;
use railride::sim::run::{RunOptions, Simulator};
use railride::sim::sweep::{Method, NullSink, Sweep};
use railride::track::TrackModel;

fn data(path: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(path)
}

fn bench(c: &mut Criterion) {
    let track = TrackModel::load(&data("tracks/ore-b176-low.toml")).unwrap();
    let mut group = c.benchmark_group("ab");
    group.sample_size(10);
    let vehicle = VehicleModel::load(&data("vehicles/coach.toml"), Some("base")).unwrap();
    let sim = Simulator::new(&vehicle, 1000.0, IntegratorKind::Exact).unwrap();
    let options = RunOptions {
        speed_kmh: 300.0,
        duration_s: 300.0,
        ..RunOptions::default()
    };
    group.bench_function("base: simulate 300 s at 1 kHz, 300 km/h (run only)", |b| {
        b.iter(|| sim.run(&track, &options, &mut NullSink).unwrap())
    });
    // A sweep as `railride sweep` runs it (rayon's global pool): 2 variants × 3 speeds, 30 s.
    let sweep = Sweep::new(
        &data("vehicles/coach.toml"),
        track.clone(),
        "base,bars-12hz",
        vec![120.0, 200.0, 280.0],
        vec![1],
        Method::Time,
        30.0,
        1000.0,
    )
    .unwrap();
    group.bench_function(
        "sweep: base,bars-12hz × 120,200,280 km/h, 30 s, time",
        |b| b.iter(|| sweep.run(None, &|| {}).unwrap()),
    );
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
