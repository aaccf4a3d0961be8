//! Comfort evaluation cost: 300 s at 1 kHz for 3 positions (the benchmark, default
//! matched weightings), plus the pieces (weighting filters by both discretisations, Welch).

use criterion::{Criterion, criterion_group, criterion_main};
use railride::comfort::{ComfortAccumulator, evaluate};
use railride::signal::{Discretisation, Weighting, welch};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use std::hint::black_box;

const FS: f64 = 1000.0;

fn traces() -> Vec<Vec<f64>> {
    let n = (300.0 * FS) as usize;
    (0..3u64)
        .map(|seed| {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            (0..n).map(|_| StandardNormal.sample(&mut rng)).collect()
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let x = traces();
    let mut g = c.benchmark_group("comfort");
    g.sample_size(10);
    g.bench_function("evaluate 300 s @ 1 kHz x 3 positions", |b| {
        b.iter(|| {
            for t in &x {
                black_box(evaluate(black_box(t), FS).unwrap());
            }
        })
    });
    g.bench_function("accumulator push 300 s @ 1 kHz x 1 position", |b| {
        b.iter(|| {
            let mut acc = ComfortAccumulator::new(FS).unwrap();
            for &v in &x[0] {
                black_box(acc.push(v));
            }
            black_box(acc.count())
        })
    });
    for m in Discretisation::ALL {
        g.bench_function(format!("EN Wb filter ({}) 300 s @ 1 kHz", m.name()), |b| {
            let mut f = Weighting::EnWb.digital_with(FS, m).unwrap();
            b.iter(|| {
                let mut s = 0.0;
                for &v in &x[0] {
                    s += f.process(v);
                }
                black_box(s)
            })
        });
    }
    g.bench_function("welch 300 s @ 1 kHz nperseg 5000", |b| {
        b.iter(|| black_box(welch(&x[0], FS, 5000, 2500).unwrap()))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
