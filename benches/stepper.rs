//! The block stepper's modal and dense forms side by side in one group, per step and per 300-s
//! run at 1 kHz, for state sizes 20 / 28 / 44 (the coach with mode cut-offs of 100, 300 and
//! 1000 Hz).
//!
//! - `block modal, comfort outputs`: what a run without a trace does now (the comfort
//!   positions' accelerations only);
//! - `block modal, all outputs` and `block dense, comfort outputs`: the two halves of the gain.
//!
//! `stepper batched`: B = 1, 2, 4, 8 runs of the 28-state modal form stepped together
//! (`BlockForm::advance_batch`, comfort outputs), per run: what batching the runs of a sweep
//! that share `Φ` would gain.
//!
//! Per 300-s run: 300 000 steps on a swept-sine input (the track sampling is not included).
//! Short settings suffice: `cargo bench --bench stepper -- --warm-up-time 1 --measurement-time 3`.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use railride::integrate::block::{BLOCK_STEPS as L, BlockForm, Run};
use railride::integrate::block::{FormChoice, block_form};
use railride::integrate::exact::Discretisation;
use railride::integrate::state_space::StateSpace;
use railride::model::VehicleModel;
use railride::model::system::ChannelGroup;
#[path = "../tests/common/fixed_bars.rs"]
mod fixed_bars;
use fixed_bars::fixed_bars;

fn data(path: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(path)
}

const STEPS: usize = 300_000;

/// One period (1024 steps) of a multi-tone input per wheelset, tabulated so that the input
/// costs a table read in every variant.
struct Table(Vec<(f64, f64)>);

impl Table {
    fn new() -> Self {
        Table(
            (0..4 * 1024)
                .map(|i| {
                    let (j, k) = (i / 1024, i % 1024);
                    let t = k as f64 * 1e-3 - 0.05 * j as f64;
                    let w = 2.0 * std::f64::consts::PI * 5.0;
                    (1e-3 * (w * t).sin(), 1e-3 * w * (w * t).cos())
                })
                .collect(),
        )
    }
}

fn input(table: &Table, k: usize, j: usize) -> (f64, f64) {
    table.0[(j % 4) * 1024 + k % 1024]
}

/// The rows of `v`'s outputs that are the comfort positions' accelerations.
fn comfort_rows(v: &VehicleModel) -> Vec<usize> {
    v.outputs()
        .iter()
        .enumerate()
        .filter(|(_, o)| o.group == ChannelGroup::CarbodyAcceleration)
        .map(|(i, _)| i)
        .take(v.positions().len())
        .collect()
}

/// The steps through `advance` (the instructions chosen at run time: AVX where present), or
/// with `baseline` through the baseline compilation of the same code.
fn run_block_with(
    table: &Table,
    form: &BlockForm,
    nw: usize,
    rows: &[usize],
    steps: usize,
    baseline: bool,
) -> f64 {
    let mut ws = form.workspace();
    let mut eta = vec![0.0; nw * L];
    let mut etad = vec![0.0; nw * L];
    let mut acc = 0.0;
    let mut k = 0;
    while k < steps {
        let count = (steps - k).min(L);
        for j in 0..nw {
            for b in 0..count {
                let (e, d) = input(table, k + 1 + b, j);
                eta[j * L + b] = e;
                etad[j * L + b] = d;
            }
        }
        if baseline {
            let run = Run {
                ws: &mut ws,
                eta: &eta,
                etad: &etad,
            };
            form.advance_batch_baseline(&mut [run], count, rows);
        } else {
            form.advance(&mut ws, &eta, &etad, count, rows);
        }
        acc += ws.output(0)[0];
        k += count;
    }
    acc
}

fn run_block(table: &Table, form: &BlockForm, nw: usize, rows: &[usize], steps: usize) -> f64 {
    run_block_with(table, form, nw, rows, steps, false)
}

/// `batch` runs at once, run `r` on the input shifted by 37·r steps; returns a checksum.
fn run_batched(table: &Table, form: &BlockForm, nw: usize, rows: &[usize], batch: usize) -> f64 {
    let mut ws: Vec<_> = (0..batch).map(|_| form.workspace()).collect();
    let mut eta = vec![vec![0.0; nw * L]; batch];
    let mut etad = vec![vec![0.0; nw * L]; batch];
    let mut acc = 0.0;
    let mut k = 0;
    while k < STEPS {
        let count = (STEPS - k).min(L);
        for r in 0..batch {
            for j in 0..nw {
                for b in 0..count {
                    let (e, d) = input(table, k + 1 + b + 37 * r, j);
                    eta[r][j * L + b] = e;
                    etad[r][j * L + b] = d;
                }
            }
        }
        let mut runs: Vec<Run<'_>> = ws
            .iter_mut()
            .zip(eta.iter().zip(&etad))
            .map(|(ws, (eta, etad))| Run { ws, eta, etad })
            .collect();
        form.advance_batch(&mut runs, count, rows);
        acc += runs.iter().map(|r| r.ws.output(0)[0]).sum::<f64>();
        k += count;
    }
    acc
}

fn bench(c: &mut Criterion) {
    let path = data("vehicles/coach.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let table = Table::new();
    for (label, steps) in [("per step", L), ("per 300-s run", STEPS)] {
        let mut group = c.benchmark_group(format!("stepper {label}"));
        group.sample_size(10);
        group.throughput(Throughput::Elements(steps as u64));
        for cutoff in [100.0, 300.0, 1000.0] {
            let t = text.replace(
                "mode_cutoff_hz = 300.0",
                &format!("mode_cutoff_hz = {cutoff:.1}"),
            );
            let t = fixed_bars(&t, &path, cutoff);
            let v = VehicleModel::from_text(t, &path, Some("bars-12hz")).unwrap();
            let outputs = v.outputs();
            let all: Vec<usize> = (0..outputs.len()).collect();
            let comfort = comfort_rows(&v);
            let nw = v.system().wheelsets();
            let ss = StateSpace::new(v.system(), &outputs).unwrap();
            let ns = ss.a.nrows();
            let disc = Discretisation::first_order_hold(&ss.a, &ss.b, 1e-3);
            let modal = block_form(&ss, &disc, FormChoice::Auto);
            assert_eq!(
                modal.info().form,
                "modal",
                "cutoff {cutoff}: {:?}",
                modal.info()
            );
            let dense = block_form(&ss, &disc, FormChoice::Dense);
            group.bench_with_input(
                BenchmarkId::new("block dense, comfort outputs", ns),
                &ns,
                |b, _| b.iter(|| run_block(&table, &dense, nw, &comfort, steps)),
            );
            group.bench_with_input(
                BenchmarkId::new("block modal, all outputs", ns),
                &ns,
                |b, _| b.iter(|| run_block(&table, &modal, nw, &all, steps)),
            );
            group.bench_with_input(
                BenchmarkId::new("block modal, comfort outputs", ns),
                &ns,
                |b, _| b.iter(|| run_block(&table, &modal, nw, &comfort, steps)),
            );
            group.bench_with_input(
                BenchmarkId::new("block modal, comfort outputs, baseline instructions", ns),
                &ns,
                |b, _| b.iter(|| run_block_with(&table, &modal, nw, &comfort, steps, true)),
            );
        }
        group.finish();
    }
    let v = VehicleModel::from_text(text.clone(), &path, Some("bars-12hz")).unwrap();
    let outputs = v.outputs();
    let comfort = comfort_rows(&v);
    let ss = StateSpace::new(v.system(), &outputs).unwrap();
    let disc = Discretisation::first_order_hold(&ss.a, &ss.b, 1e-3);
    let modal = block_form(&ss, &disc, FormChoice::Auto);
    let nw = v.system().wheelsets();
    let mut group = c.benchmark_group("stepper batched");
    group.sample_size(10);
    for batch in [1, 2, 4, 8] {
        // Per run: criterion's time divided by the batch (elements = runs × steps).
        group.throughput(Throughput::Elements((batch * STEPS) as u64));
        group.bench_with_input(
            BenchmarkId::new("block modal, comfort outputs, runs per batch", batch),
            &batch,
            |b, &batch| b.iter(|| run_batched(&table, &modal, nw, &comfort, batch)),
        );
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
