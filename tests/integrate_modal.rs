//! The modal (block-diagonal) stepper against the dense exact stepper: the same discretisation
//! in other coordinates, so the outputs must agree to rounding — on every shipped vehicle and
//! variant over a 300-s run, and on exactly repeated, nearly repeated and defective spectra.

mod common;

use std::path::{Path, PathBuf};

use nalgebra::{DMatrix, DVector};
use railride::integrate::block::{BLOCK_STEPS as L, BlockForm};
use railride::integrate::block::{FormChoice, block_form};
use railride::integrate::exact::Discretisation;
use railride::integrate::state_space::StateSpace;
use railride::model::VehicleModel;
use railride::model::system::{LinearSystem, OutputDef};
use railride::track::TrackModel;

fn data(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

/// The two forms of one system at step `dt`.
fn forms(sys: &LinearSystem, outputs: &[OutputDef], dt: f64) -> (BlockForm, BlockForm) {
    let ss = StateSpace::new(sys, outputs).unwrap();
    let disc = Discretisation::first_order_hold(&ss.a, &ss.b, dt);
    (
        block_form(&ss, &disc, FormChoice::Auto),
        block_form(&ss, &disc, FormChoice::Dense),
    )
}

/// Steps both forms `steps` steps from rest on the inputs `input(k, eta, etad)` and returns,
/// per output, max|y_a − y_b| / max|y_b| (the worst relative disagreement over the record).
fn disagreement(
    a: &BlockForm,
    b: &BlockForm,
    nw: usize,
    steps: usize,
    mut input: impl FnMut(usize, &mut [f64], &mut [f64]),
) -> Vec<f64> {
    let n_out = a.outputs_len();
    let (mut wa, mut wb) = (a.workspace(), b.workspace());
    let x0 = vec![0.0; a.states()];
    let (mut e0, mut d0) = (vec![0.0; nw], vec![0.0; nw]);
    input(0, &mut e0, &mut d0);
    a.set_state(&mut wa, &x0, &e0, &d0);
    b.set_state(&mut wb, &x0, &e0, &d0);
    let mut eta = vec![0.0; nw * L];
    let mut etad = vec![0.0; nw * L];
    let mut diff = vec![0.0f64; n_out];
    let mut peak = vec![0.0f64; n_out];
    let (mut e, mut d) = (vec![0.0; nw], vec![0.0; nw]);
    let rows: Vec<usize> = (0..n_out).collect();
    let mut k = 0;
    while k < steps {
        let count = (steps - k).min(L);
        for s in 0..count {
            input(k + 1 + s, &mut e, &mut d);
            for j in 0..nw {
                eta[j * L + s] = e[j];
                etad[j * L + s] = d[j];
            }
        }
        a.advance(&mut wa, &eta, &etad, count, &rows);
        b.advance(&mut wb, &eta, &etad, count, &rows);
        for o in 0..n_out {
            for (ya, yb) in wa.output(o).iter().zip(wb.output(o)) {
                diff[o] = diff[o].max((ya - yb).abs());
                peak[o] = peak[o].max(yb.abs());
            }
        }
        k += count;
    }
    diff.iter()
        .zip(&peak)
        .map(|(d, p)| if *p > 0.0 { d / p } else { *d })
        .collect()
}

/// Every shipped vehicle on wheelsets and every variant: modal form chosen, outputs (all 20+
/// channels: accelerations, displacements, bogie motions, suspension deflections and forces)
/// within 1e-10 of the dense stepper's over 300 s at 1 kHz and 200 km/h on the ORE B176 low
/// track. 1e-10 is the bound; rounding of the two forms differs by ≈ cond(T)·ε per step.
#[test]
fn modal_equals_dense_on_every_shipped_vehicle_and_variant() {
    let track = TrackModel::load(&data("tracks/ore-b176-low.toml")).unwrap();
    let fs = 1000.0;
    let v = 200.0 / 3.6;
    let steps = 300_000;
    for file in ["vehicles/coach.toml", "vehicles/manchester.toml"] {
        let path = data(file);
        for name in VehicleModel::base_and_variants(&path).unwrap() {
            let model = VehicleModel::load(&path, name.as_deref()).unwrap();
            let sys = model.system();
            let (modal, dense) = forms(sys, &model.outputs(), 1.0 / fs);
            let info = modal.info();
            assert_eq!(info.form, "modal", "{file} {name:?}: {:?}", info.reason);
            let offsets = sys.wheelset_offsets_m.clone();
            let nw = offsets.len();
            let lead = offsets.iter().copied().fold(0.0, f64::max);
            let mut profile = track
                .stream(
                    -lead - 1.0,
                    v * steps as f64 / fs + lead + 2.0,
                    7,
                    None,
                    lead,
                )
                .unwrap();
            let worst = disagreement(&modal, &dense, nw, steps, |k, eta, etad| {
                let s = v * k as f64 / fs;
                for (j, d) in offsets.iter().enumerate() {
                    let (z, m) = profile.elevation_and_slope(s - d);
                    eta[j] = z;
                    etad[j] = v * m;
                }
            });
            let max = worst.iter().copied().fold(0.0, f64::max);
            eprintln!(
                "{file} {name:?}: n_s = {}, cond(T) = {:.3e}, worst relative output difference {max:.2e}",
                info.states,
                info.condition.unwrap()
            );
            assert!(max <= 1e-10, "{file} {name:?}: {worst:?}");
            // Balancing keeps every shipped model a decade or more inside the fallback bound
            // (1e4): unbalanced, `damper-bushes` had cond(T) = 7.4e3; balanced it is ≈ 97.
            assert!(
                info.condition.unwrap() < 1e3,
                "{file} {name:?}: cond {:?}",
                info.condition
            );
        }
    }
}

/// Two identical, uncoupled base-excited oscillators: every eigenvalue exactly repeated (but
/// not defective). The modal form splits the repeated pairs into independent 2×2 blocks and
/// agrees with the dense form to 1e-12 under a swept-sine input.
#[test]
fn exactly_repeated_eigenvalues_are_stepped_in_2x2_blocks() {
    let (m, c, k) = (1000.0, 2000.0, 4.0e5);
    let sys = common::system(
        DMatrix::from_diagonal(&DVector::from_vec(vec![m, m])),
        DMatrix::from_diagonal(&DVector::from_vec(vec![c, c])),
        DMatrix::from_diagonal(&DVector::from_vec(vec![k, k])),
        DMatrix::from_row_slice(2, 2, &[k, 0.0, 0.0, k]),
        DMatrix::from_row_slice(2, 2, &[c, 0.0, 0.0, c]),
        vec![0.0, 3.0],
    );
    let outputs = vec![common::accel_output(&sys, 0), common::accel_output(&sys, 1)];
    let (modal, dense) = forms(&sys, &outputs, 1e-3);
    assert_eq!(modal.info().form, "modal");
    assert_eq!(
        modal.modal_shape(),
        Some((2, 0, 0)),
        "two 2×2 blocks, no cluster"
    );
    let worst = disagreement(&modal, &dense, 2, 20_000, chirp);
    assert!(worst.iter().all(|w| *w <= 1e-12), "{worst:?}");
}

/// Two oscillators whose frequencies differ by 1e-7 (relative), weakly coupled: nearly
/// repeated eigenvalues share one invariant subspace (a dense 4×4 cluster block); the form is
/// still modal and agrees with the dense one to 1e-12.
#[test]
fn nearly_repeated_eigenvalues_share_a_cluster_block() {
    let (m, c, k) = (1000.0, 2000.0, 4.0e5);
    let k2 = k * (1.0 + 2e-7);
    let kc = 1e-3 * k;
    let sys = common::system(
        DMatrix::from_diagonal(&DVector::from_vec(vec![m, m])),
        DMatrix::from_diagonal(&DVector::from_vec(vec![c, c])),
        DMatrix::from_row_slice(2, 2, &[k + kc, -kc, -kc, k2 + kc]),
        DMatrix::from_row_slice(2, 2, &[k, 0.0, 0.0, k2]),
        DMatrix::from_row_slice(2, 2, &[c, 0.0, 0.0, c]),
        vec![0.0, 3.0],
    );
    let outputs = vec![common::accel_output(&sys, 0), common::accel_output(&sys, 1)];
    let (modal, dense) = forms(&sys, &outputs, 1e-3);
    assert_eq!(modal.info().form, "modal", "{:?}", modal.info().reason);
    let worst = disagreement(&modal, &dense, 2, 20_000, chirp);
    assert!(worst.iter().all(|w| *w <= 1e-12), "{worst:?}");

    // Frequencies 1e-3 apart (relative) are separate 2×2 blocks.
    let k3 = k * 1.002;
    let sys = common::system(
        DMatrix::from_diagonal(&DVector::from_vec(vec![m, m])),
        DMatrix::from_diagonal(&DVector::from_vec(vec![c, c])),
        DMatrix::from_row_slice(2, 2, &[k + kc, -kc, -kc, k3 + kc]),
        DMatrix::from_row_slice(2, 2, &[k, 0.0, 0.0, k3]),
        DMatrix::from_row_slice(2, 2, &[c, 0.0, 0.0, c]),
        vec![0.0, 3.0],
    );
    let (modal, dense) = forms(&sys, &outputs, 1e-3);
    assert_eq!(modal.modal_shape(), Some((2, 0, 0)));
    let worst = disagreement(&modal, &dense, 2, 20_000, chirp);
    assert!(worst.iter().all(|w| *w <= 1e-12), "{worst:?}");
}

/// A critically damped oscillator has a defective double eigenvalue (a Jordan block, no
/// eigenvector basis). Its two eigenvalues form one cluster whose invariant subspace (here the
/// whole space) is stepped as one dense 2×2 block: still the modal form, equal to the dense
/// one to 1e-12.
#[test]
fn a_defective_double_eigenvalue_is_one_cluster_block() {
    let (m, k) = (1000.0f64, 4.0e5f64);
    let c = 2.0 * (k * m).sqrt();
    let sys = common::base_oscillator(m, c, k);
    let outputs = vec![common::accel_output(&sys, 0)];
    let (modal, dense) = forms(&sys, &outputs, 1e-3);
    assert_eq!(modal.info().form, "modal", "{:?}", modal.info().reason);
    assert_eq!(modal.modal_shape(), Some((0, 0, 1)));
    let worst = disagreement(&modal, &dense, 1, 5_000, chirp);
    assert!(worst.iter().all(|w| *w <= 1e-12), "{worst:?}");
}

/// The benchmark's state sizes 20 / 28 / 44 (coach `bars-12hz` with modes up to 100 / 300 /
/// 1000 Hz): modal at every size, within 1e-10 of the dense stepper over 300 s at 1 kHz. At 44
/// states (0.5–1000 Hz in one model) the inverse iteration leaves off-block residue of
/// ≈ 2–3e-12 of max|Λ|; the refinement step of the subspaces brings it under the 1e-12 bound.
#[test]
fn modal_equals_dense_at_the_benchmark_state_sizes() {
    let track = TrackModel::load(&data("tracks/ore-b176-low.toml")).unwrap();
    let path = data("vehicles/coach.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let (fs, v, steps) = (1000.0, 200.0 / 3.6, 300_000);
    let mut sizes = Vec::new();
    for cutoff in [100.0, 300.0, 1000.0] {
        let t = text.replace(
            "mode_cutoff_hz = 300.0",
            &format!("mode_cutoff_hz = {cutoff:.1}"),
        );
        let t = common::fixed_bars::fixed_bars(&t, &path, cutoff);
        let model = VehicleModel::from_text(t, &path, Some("bars-12hz")).unwrap();
        let sys = model.system();
        let (modal, dense) = forms(sys, &model.outputs(), 1.0 / fs);
        let info = modal.info();
        assert_eq!(info.form, "modal", "cutoff {cutoff}: {info:?}");
        sizes.push(info.states);
        let offsets = sys.wheelset_offsets_m.clone();
        let lead = offsets.iter().copied().fold(0.0, f64::max);
        let mut profile = track
            .stream(
                -lead - 1.0,
                v * steps as f64 / fs + lead + 2.0,
                7,
                None,
                lead,
            )
            .unwrap();
        let worst = disagreement(&modal, &dense, offsets.len(), steps, |k, eta, etad| {
            let s = v * k as f64 / fs;
            for (j, d) in offsets.iter().enumerate() {
                let (z, m) = profile.elevation_and_slope(s - d);
                eta[j] = z;
                etad[j] = v * m;
            }
        });
        let max = worst.iter().copied().fold(0.0, f64::max);
        eprintln!("cutoff {cutoff}: {info:?}, worst relative output difference {max:.2e}");
        assert!(max <= 1e-10, "cutoff {cutoff}: {worst:?}");
    }
    assert_eq!(sizes, [20, 28, 44]);
}

/// Just below critical damping the pair λ, λ̄ is 1.1e-4 apart (relative), so it is not
/// clustered, but its eigenvectors are nearly parallel: cond(T) ≈ 1/(Im λ/|λ|) ≈ 2e4 exceeds
/// the bound, and the form falls back to the dense stepper, saying why.
#[test]
fn an_ill_conditioned_transform_falls_back_to_the_dense_form() {
    let (m, k) = (1000.0f64, 4.0e5f64);
    let im_rel = 5.5e-5f64; // Im λ / |λ| = sqrt(1 − ζ²)
    let zeta = (1.0 - im_rel * im_rel).sqrt();
    let c = 2.0 * zeta * (k * m).sqrt();
    let sys = common::base_oscillator(m, c, k);
    let outputs = vec![common::accel_output(&sys, 0)];
    let (auto, dense) = forms(&sys, &outputs, 1e-3);
    let info = auto.info();
    assert_eq!(info.form, "dense", "cond {:?}", info.condition);
    let reason = info.reason.clone().unwrap();
    assert!(reason.contains("ill-conditioned"), "{reason}");
    let worst = disagreement(&auto, &dense, 1, 5_000, chirp);
    assert!(
        worst.iter().all(|w| *w == 0.0),
        "the same dense stepper: {worst:?}"
    );
}

/// A swept sine 0.5–40 Hz on every wheelset, delayed by 0.05 s per wheelset.
fn chirp(k: usize, eta: &mut [f64], etad: &mut [f64]) {
    let w = |t: f64| 2.0 * std::f64::consts::PI * (0.5 + 2.0 * t);
    for j in 0..eta.len() {
        let t = k as f64 * 1e-3 - 0.05 * j as f64;
        let phase = 2.0 * std::f64::consts::PI * (0.5 * t + t * t);
        eta[j] = 1e-3 * phase.sin();
        etad[j] = 1e-3 * w(t) * phase.cos();
    }
}
