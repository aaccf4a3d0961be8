//! Track synthesis: 10 km of ORE B176 low level at 0.05 m spacing (200 000 points; the grid is
//! the smallest even 5-smooth size ≥ 200 000), and the evaluation of elevation and slope as the
//! integrator reads them (1 kHz at 300 km/h over the same 10 km).

use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use railride::track::TrackModel;

fn ore_low() -> TrackModel {
    TrackModel::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("tracks/ore-b176-low.toml"))
        .expect("shipped track")
}

fn synthesis(c: &mut Criterion) {
    let track = ore_low();
    c.bench_function("synthesise ORE low 10 km @ 0.05 m", |b| {
        b.iter(|| track.synthesise(0.0, 10_000.0, 1, Some(0.05)).unwrap())
    });
    let profile = track.synthesise(0.0, 10_000.0, 1, Some(0.05)).unwrap();
    let ds = 300.0 / 3.6 * 1e-3;
    let steps = (10_000.0 / ds) as usize;
    c.bench_function(
        "elevation+slope, 10 km at 300 km/h, 1 kHz (120 000 reads)",
        |b| {
            b.iter(|| {
                let mut acc = 0.0;
                for k in 0..steps {
                    let s = k as f64 * ds;
                    acc += profile.elevation(s) + profile.slope(s);
                }
                acc
            })
        },
    );
}

criterion_group!(benches, synthesis);
criterion_main!(benches);
