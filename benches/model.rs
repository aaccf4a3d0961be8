//! Model build + modes for the shipped vehicles, and one track-response evaluation.

use std::hint::black_box;
use std::path::{Path, PathBuf};

use criterion::{Criterion, criterion_group, criterion_main};
use railride::linear::frf;
use railride::model::VehicleModel;
use rayon::prelude::*;

fn shipped(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("vehicles")
        .join(name)
}

fn build_and_modes(c: &mut Criterion) {
    let mut g = c.benchmark_group("model build + modes");
    for (file, variant) in [
        ("coach.toml", None),
        ("coach.toml", Some("bars-12hz")),
        ("demonstrator.toml", None),
        ("demonstrator.toml", Some("bars")),
    ] {
        let path = shipped(file);
        let name = format!("{file} {}", variant.unwrap_or("base"));
        g.bench_function(name, |b| {
            b.iter(|| {
                let m = VehicleModel::load(black_box(&path), variant).unwrap();
                black_box(m.carbody_first_bending_hz())
            })
        });
    }
    g.finish();
}

/// The five variants of the default sweep: each loaded alone, in parallel (what a sweep did:
/// every load parses the file and checks every other variant's bar target), against one shared
/// load (`load_variants`: one parse and check, evaluations shared, built in parallel).
fn sweep_variants(c: &mut Criterion) {
    let path = shipped("coach.toml");
    let names = [
        None,
        Some("bars-10hz"),
        Some("bars-12hz"),
        Some("bars-14hz"),
        Some("rigid"),
    ];
    let mut g = c.benchmark_group("sweep variants load");
    g.sample_size(10);
    g.bench_function("each alone (par_iter of load)", |b| {
        b.iter(|| {
            let models: Vec<VehicleModel> = names
                .par_iter()
                .map(|v| VehicleModel::load(black_box(&path), *v).unwrap())
                .collect();
            black_box(models.len())
        })
    });
    g.bench_function("load_variants", |b| {
        b.iter(|| {
            black_box(
                VehicleModel::load_variants(black_box(&path), &names, &[])
                    .unwrap()
                    .len(),
            )
        })
    });
    g.finish();
}

fn track_response(c: &mut Criterion) {
    let m = VehicleModel::load(&shipped("coach.toml"), None).unwrap();
    let outs = m.outputs();
    c.bench_function("coach track_response (all outputs, one frequency)", |b| {
        b.iter(|| {
            black_box(frf::track_response(
                m.system(),
                &outs,
                black_box(7.3),
                200.0 / 3.6,
            ))
        })
    });
}

criterion_group!(benches, build_and_modes, sweep_variants, track_response);
criterion_main!(benches);
