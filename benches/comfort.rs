//! Comfort evaluation cost: 300 s at 1 kHz for 3 positions (the benchmark, default
//! matched weightings), plus the pieces (weighting filters by both discretisations, Welch).
//!
//! Group `comfort-run`: what a run does, side by side with the reference path it must equal
//! bit for bit: the accumulators fed sample by sample (each filter alone, both PSDs) against
//! the [`ComfortGroup`] fed blocks of the run's length (filter bank, run-wise bookkeeping),
//! with and without the Wb-weighted PSD. Group `filter-bank`: the nine comfort filters of
//! three positions one by one against the bank.

use criterion::{Criterion, criterion_group, criterion_main};
use railride::comfort::{ComfortAccumulator, ComfortGroup, evaluate};
use railride::integrate::block::BLOCK_STEPS;
use railride::signal::{Discretisation, FilterBank, SosFilter, Weighting, welch};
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

/// The three positions' accumulators through a group, blocks of `BLOCK_STEPS` samples.
fn grouped(x: &[Vec<f64>], wb_psd: bool) -> f64 {
    grouped_with(x, wb_psd, true)
}

/// The group's run; `lockstep` false: the accumulators fed one by one (the reference).
fn grouped_with(x: &[Vec<f64>], wb_psd: bool, lockstep: bool) -> f64 {
    let mut accs: Vec<ComfortAccumulator> = (0..x.len())
        .map(|_| ComfortAccumulator::new(FS).unwrap().with_wb_psd(wb_psd))
        .collect();
    let l = BLOCK_STEPS;
    let mut group = ComfortGroup::new(&mut accs, l);
    if !lockstep {
        group = group.one_by_one();
    }
    let mut wb = vec![0.0; x.len() * l];
    let n = x[0].len();
    let mut k = 0;
    while k < n {
        let end = (k + l).min(n);
        group.push_block(&mut accs, |i| &x[i][k..end], &mut wb, None, l);
        k = end;
    }
    group.finish(&mut accs);
    accs.iter().map(|a| a.finish().unwrap().n_mvz).sum()
}

fn run_path(c: &mut Criterion) {
    let x = traces();
    let mut g = c.benchmark_group("comfort-run");
    g.sample_size(10);
    g.bench_function(
        "reference: push sample by sample, 3 positions x 300 s",
        |b| {
            b.iter(|| {
                let mut s = 0.0;
                for t in &x {
                    let mut acc = ComfortAccumulator::new(FS).unwrap();
                    for &v in t {
                        acc.push(v);
                    }
                    s += acc.finish().unwrap().n_mvz;
                }
                black_box(s)
            })
        },
    );
    g.bench_function("group blocks, with Wb PSD", |b| {
        b.iter(|| black_box(grouped(&x, true)))
    });
    g.bench_function(
        "group blocks, without Wb PSD (a run without spectra)",
        |b| b.iter(|| black_box(grouped(&x, false))),
    );
    g.bench_function(
        "group blocks, without Wb PSD, accumulators one by one (no lockstep)",
        |b| b.iter(|| black_box(grouped_with(&x, false, false))),
    );
    g.finish();

    let filters: Vec<SosFilter> = (0..3)
        .flat_map(|_| [Weighting::EnWb, Weighting::IsoWk, Weighting::SperlingBs])
        .map(|w| w.digital(FS).unwrap())
        .collect();
    let mut g = c.benchmark_group("filter-bank");
    g.sample_size(10);
    g.bench_function("reference: 9 comfort filters one by one, 300 s", |b| {
        b.iter(|| {
            let mut fs = filters.clone();
            let mut s = 0.0;
            for (l, f) in fs.iter_mut().enumerate() {
                for &v in &x[l / 3] {
                    s += f.process(v);
                }
            }
            black_box(s)
        })
    });
    g.bench_function("bank of the 9, blocks of BLOCK_STEPS, 300 s", |b| {
        let l = BLOCK_STEPS;
        let mut y = vec![0.0; l];
        b.iter(|| {
            let mut bank = FilterBank::new(&filters.iter().collect::<Vec<_>>(), l);
            let mut s = 0.0;
            let n = x[0].len();
            let mut k = 0;
            while k < n {
                let end = (k + l).min(n);
                for lane in 0..filters.len() {
                    bank.set_input(lane, &x[lane / 3][k..end]);
                }
                bank.process_block(end - k);
                for lane in 0..filters.len() {
                    bank.output(lane, &mut y[..end - k]);
                    s += y[0];
                }
                k = end;
            }
            black_box(s)
        })
    });
    g.finish();
}

/// The Welch transform (2500 complex points, the half-length transform of a 5-s segment at
/// 1 kHz): rustfft's scalar plan against `signal::fft` on one sequence and on four in lockstep.
fn fft(c: &mut Criterion) {
    use railride::signal::fft::{Cx, L4, LaneFft};
    use rustfft::num_complex::Complex64;
    let n = 2500;
    let mut g = c.benchmark_group("fft");
    let x: Vec<(f64, f64)> = (0..n)
        .map(|i| ((i as f64 * 0.37).sin(), (i as f64 * 0.11).cos()))
        .collect();
    let plan = railride::signal::plan::scalar_plan(n, rustfft::FftDirection::Forward);
    let mut buf: Vec<Complex64> = x.iter().map(|&(a, b)| Complex64::new(a, b)).collect();
    let mut scratch = vec![Complex64::new(0.0, 0.0); plan.get_inplace_scratch_len()];
    g.bench_function("rustfft scalar, 2500 points, one sequence", |b| {
        b.iter(|| plan.process_with_scratch(black_box(&mut buf), &mut scratch))
    });
    let lane = LaneFft::new(n).unwrap();
    let mut one: Vec<Cx<f64>> = x.iter().map(|&(re, im)| Cx { re, im }).collect();
    let mut work1 = one.clone();
    g.bench_function("signal::fft, 2500 points, one sequence", |b| {
        b.iter(|| lane.process1(black_box(&mut one), &mut work1))
    });
    let mut four: Vec<Cx<L4>> = x
        .iter()
        .map(|&(re, im)| Cx {
            re: L4([re; 4]),
            im: L4([im; 4]),
        })
        .collect();
    let mut work4 = four.clone();
    g.bench_function(
        "signal::fft, 2500 points, four sequences in lockstep",
        |b| b.iter(|| black_box(lane.process4(black_box(&mut four), &mut work4)[0])),
    );
    g.finish();
}

criterion_group!(benches, bench, run_path, fft);
criterion_main!(benches);
