//! Track synthesis: 10 km of ORE B176 low level at 0.05 m spacing (200 000 points; the grid is
//! the smallest even 5-smooth size ≥ 200 000); the random-phase series of `simulate --speed 300`
//! (259 200 points at 0.1 m) by the full N-point inverse FFT (the reference) and by the
//! decimated one (D = 4), on the default pool and on one thread, and the FFT plans each needs;
//! and the evaluation of elevation and slope as the integrator reads them (1 kHz at 300 km/h
//! over the same 10 km): per sample and, side by side, a block of steps at a time as the time
//! loop reads them.

use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use railride::numeric::memory::PagePool;
use railride::track::{TrackModel, synth};
use rustfft::{FftDirection, FftPlannerScalar};

fn ore_low() -> TrackModel {
    TrackModel::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("tracks/ore-b176-low.toml"))
        .expect("shipped track")
}

fn synthesis(c: &mut Criterion) {
    let track = ore_low();
    c.bench_function("synthesise ORE low 10 km @ 0.05 m", |b| {
        b.iter(|| track.synthesise(0.0, 10_000.0, 1, Some(0.05)).unwrap())
    });
    // The series of one `simulate --speed 300` (300 s at 83.3 m/s from −22.6 m: N = 259 200
    // at 0.1 m), the two transforms side by side. Plans come from the per-thread cache after
    // the first iteration (as on a sweep worker); the plans' cost is the last pair.
    let mut group = c.benchmark_group("random-phase series, N = 259 200 (simulate --speed 300)");
    let n = 259_200;
    let psd = track.psd().expect("a PSD track");
    let band = track.band_rad_per_m();
    group.bench_function("full N-point transform (reference)", |b| {
        b.iter(|| synth::random_phase_series_full(|o| psd.spatial(o), band, n, 0.1, 1))
    });
    group.bench_function("decimated, D = 4", |b| {
        b.iter(|| {
            synth::random_phase_series(|o| psd.spatial(o), band, n, 0.1, 1, &PagePool::default())
        })
    });
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    group.bench_function("decimated, D = 4, one thread", |b| {
        b.iter(|| {
            one.install(|| {
                synth::random_phase_series(
                    |o| psd.spatial(o),
                    band,
                    n,
                    0.1,
                    1,
                    &PagePool::default(),
                )
            })
        })
    });
    group.bench_function("plan N = 259 200", |b| {
        b.iter(|| FftPlannerScalar::<f64>::new().plan_fft(n, FftDirection::Inverse))
    });
    group.bench_function("plan N/4 = 64 800", |b| {
        b.iter(|| FftPlannerScalar::<f64>::new().plan_fft(n / 4, FftDirection::Inverse))
    });
    group.finish();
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
    // The simulator's read, side by side: per sample (the reference) and a block of 100 steps
    // at a time (what the time loop uses), the same 120 000 distances.
    let mut group = c.benchmark_group("track under a wheelset, 10 km at 300 km/h, 1 kHz");
    group.bench_function("per sample (elevation_and_slope)", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for k in 0..steps {
                let (z, m) = profile.elevation_and_slope(k as f64 * ds);
                acc += z + m;
            }
            acc
        })
    });
    group.bench_function("blocks of 100 (elevation_and_slope_block)", |b| {
        let (mut s, mut z, mut m) = (vec![0.0; 100], vec![0.0; 100], vec![0.0; 100]);
        b.iter(|| {
            let mut acc = 0.0;
            for k0 in (0..steps).step_by(100) {
                let count = 100.min(steps - k0);
                for (b, s) in s[..count].iter_mut().enumerate() {
                    *s = (k0 + b) as f64 * ds;
                }
                profile.elevation_and_slope_block(&s[..count], &mut z, &mut m);
                acc += z[..count]
                    .iter()
                    .zip(&m[..count])
                    .map(|(z, m)| z + m)
                    .sum::<f64>();
            }
            acc
        })
    });
    group.finish();
}

criterion_group!(benches, synthesis);
criterion_main!(benches);
