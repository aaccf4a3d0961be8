//! One spectral evaluation of a parameter study against one candidate of `design-bars
//! --minimise`, in one run (the ratio is what matters: machines differ 3–4× in speed). Both
//! build a coach model and run the spectral method at 250 km/h: the study from a validated file
//! with parameter settings (`VehicleFile::model` + `spectral_run`, what each of its (set,
//! variant, speed) runs does), the design search from its parameters with a bar diameter
//! (`DesignProblem::evaluate`). Also the model build alone and the spectral run alone, to show
//! where the time goes.
//!
//! `cargo bench --bench study`

use std::hint::black_box;
use std::path::PathBuf;

use criterion::{Criterion, criterion_group, criterion_main};
use railride::linear::spectrum::SpectralGrid;
use railride::model::paths::Setting;
use railride::model::{VehicleFile, VehicleModel};
use railride::sim::design::{DesignProblem, Index, Layout, Objective};
use railride::sim::spectral::spectral_run;
use railride::track::TrackModel;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn bench(c: &mut Criterion) {
    let coach = root().join("vehicles/coach.toml");
    let track = TrackModel::load(&root().join("tracks/ore-b176-low.toml")).unwrap();
    let file = VehicleFile::read(&coach, &[None]).unwrap();
    let set = [
        Setting::new("carbody.mass_kg", 34500.0),
        Setting::new("bogies.secondary_stiffness_n_m", 1.15e6),
    ];
    let (variant, text, params) =
        railride::model::design::design_params(&coach, Some("bars-12hz-steel"), &[]).unwrap();
    let mut bare = params.clone();
    bare.bars = None;
    let base =
        VehicleModel::from_params(bare, "coach".into(), "base", &coach, text.clone()).unwrap();
    let layout = Layout::of(params.bars.as_ref().unwrap());
    let problem = DesignProblem {
        params,
        name: "coach".into(),
        variant,
        path: coach.clone(),
        text,
        base,
        position: 0,
        index: Index::NMvz,
        objective: Objective::Mean,
        speeds_kmh: vec![250.0],
        diameters_m: vec![0.1],
        layouts: vec![layout],
        max_added_mass_kg: None,
        confirm_duration_s: 60.0,
        seed: 1,
    };
    let mut g = c.benchmark_group("spectral evaluation (coach, 250 km/h)");
    g.sample_size(20);
    g.bench_function("design-bars --minimise candidate", |b| {
        b.iter(|| problem.evaluate(black_box(&layout), 0.1, &track).unwrap())
    });
    g.bench_function("study set (base, two settings)", |b| {
        b.iter(|| {
            let m = file.model(None, black_box(&set)).unwrap();
            spectral_run(&m, &track, 250.0, &SpectralGrid::default()).unwrap()
        })
    });
    g.bench_function("model build alone (study set)", |b| {
        b.iter(|| file.model(None, black_box(&set)).unwrap())
    });
    let m = file.model(None, &set).unwrap();
    g.bench_function("spectral run alone", |b| {
        b.iter(|| spectral_run(black_box(&m), &track, 250.0, &SpectralGrid::default()).unwrap())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
