//! The block path of the track under the wheelsets (`elevation_and_slope_block`, the cubic
//! Hermite in power form) against the per-sample reference (`elevation_and_slope`, basis form):
//! every shipped track at several speeds as the simulator reads it, streamed blocks with their
//! cross-fades, measured (held) profiles, defects; and independent of how a run is cut into
//! blocks.
//!
//! Tolerance: the two forms are the same cubic, evaluated with different roundings — a few
//! ulps of the node values, ≲ 10⁻¹⁵ of the profile's rms — so 10⁻¹² of the rms (of elevation,
//! and of slope for the slope) leaves a margin of 1000 while any error in the interpolant (a
//! wrong coefficient, node or interval) is of the order of the rms itself.

use std::path::{Path, PathBuf};

use railride::track::{ProfileStream, TrackModel};

const TOL: f64 = 1e-12;

fn shipped_tracks() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tracks");
    let mut out: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    out.sort();
    assert!(out.len() >= 7, "{out:?}");
    out
}

/// The distances the simulator asks for: wheelset j at step k is at `v·k·Δt − d_j`, a block of
/// `block` steps at a time.
fn positions(v: f64, dt: f64, d: f64, k0: usize, count: usize) -> Vec<f64> {
    (k0..k0 + count).map(|k| v * k as f64 * dt - d).collect()
}

/// Reads `steps` steps for each wheelset offset with the block path, `block` steps at a time:
/// (elevations, slopes), wheelset-major.
fn read_blocks(
    st: &mut ProfileStream,
    v: f64,
    offsets: &[f64],
    steps: usize,
    block: usize,
) -> (Vec<f64>, Vec<f64>) {
    let (mut z, mut m) = (Vec::new(), Vec::new());
    let mut per = vec![(Vec::new(), Vec::new()); offsets.len()];
    let (mut bz, mut bm) = (vec![0.0; block], vec![0.0; block]);
    let mut k = 0;
    while k < steps {
        let count = block.min(steps - k);
        for (j, &d) in offsets.iter().enumerate() {
            let s = positions(v, 1e-3, d, k, count);
            st.elevation_and_slope_block(&s, &mut bz, &mut bm);
            per[j].0.extend_from_slice(&bz[..count]);
            per[j].1.extend_from_slice(&bm[..count]);
        }
        k += count;
    }
    for (pz, pm) in per {
        z.extend(pz);
        m.extend(pm);
    }
    (z, m)
}

/// The same with the per-sample reference.
fn read_samples(
    st: &mut ProfileStream,
    v: f64,
    offsets: &[f64],
    steps: usize,
) -> (Vec<f64>, Vec<f64>) {
    let (mut z, mut m) = (Vec::new(), Vec::new());
    for &d in offsets {
        for s in positions(v, 1e-3, d, 0, steps) {
            let (e, sl) = st.elevation_and_slope(s);
            z.push(e);
            m.push(sl);
        }
    }
    (z, m)
}

fn rms(x: &[f64]) -> f64 {
    (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt()
}

/// Largest difference over the rms of the reference, for elevation and slope.
fn compare(label: &str, fast: &(Vec<f64>, Vec<f64>), reference: &(Vec<f64>, Vec<f64>)) {
    assert_eq!(fast.0.len(), reference.0.len());
    for (what, a, b) in [("η", &fast.0, &reference.0), ("η'", &fast.1, &reference.1)] {
        let scale = rms(b);
        assert!(scale > 0.0 && scale.is_finite(), "{label}: rms {scale}");
        let worst = a
            .iter()
            .zip(b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max);
        eprintln!("{label} {what}: {:.2e} of the rms", worst / scale);
        assert!(
            worst <= TOL * scale,
            "{label} {what}: max |block − sample| = {worst:e}, {:e} of the rms",
            worst / scale
        );
    }
}

/// Every shipped track, at 80, 200, 300 and 400 km/h, read as the simulator reads it (four
/// wheelsets from 0 to 21.6 m behind, blocks of 100 steps): the block path equals the
/// per-sample path within 10⁻¹² of the rms, defects included (the dip tracks' defects lie in
/// the read range).
#[test]
fn block_path_equals_sample_path_on_every_shipped_track() {
    let offsets = [0.0, 2.5, 19.1, 21.6];
    for path in shipped_tracks() {
        let track = TrackModel::load(&path).unwrap();
        for speed_kmh in [80.0, 200.0, 300.0, 400.0] {
            let v: f64 = speed_kmh / 3.6;
            // 2 km of track (past the 1500-m dip) from 22.6 m before the start.
            let steps = (2000.0 / (v * 1e-3)) as usize;
            let (start, length) = (-22.6, 2100.0);
            let mut a = track.stream(start, length, 11, None, 21.6).unwrap();
            let mut b = track.stream(start, length, 11, None, 21.6).unwrap();
            let fast = read_blocks(&mut a, v, &offsets, steps, 100);
            let reference = read_samples(&mut b, v, &offsets, steps);
            compare(
                &format!("{} at {speed_kmh} km/h", path.display()),
                &fast,
                &reference,
            );
        }
    }
}

/// Each sample depends only on its own distance: blocks of 1, 37 and 100 steps give the same
/// bits (a run's result cannot depend on its block size).
#[test]
fn block_path_is_independent_of_the_block_size() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tracks/ore-b176-low-dip.toml");
    let track = TrackModel::load(&path).unwrap();
    let offsets = [0.0, 19.1];
    let v = 300.0 / 3.6;
    let steps = 6000;
    let reads: Vec<_> = [1, 37, 100]
        .into_iter()
        .map(|block| {
            let mut st = track.stream(-20.0, 600.0, 5, None, 19.1).unwrap();
            read_blocks(&mut st, v, &offsets, steps, block)
        })
        .collect();
    for r in &reads[1..] {
        assert!(
            r.0.iter()
                .zip(&reads[0].0)
                .all(|(a, b)| a.to_bits() == b.to_bits())
        );
        assert!(
            r.1.iter()
                .zip(&reads[0].1)
                .all(|(a, b)| a.to_bits() == b.to_bits())
        );
    }
}

/// A stream of many small blocks (2¹⁵ points: most of each block is cross-fade), with a dip in
/// a block past its cross-fade and a bump on a join: slices inside a block take the block path,
/// slices in or across a cross-fade the per-sample one; together they equal the per-sample path
/// within 10⁻¹² of the rms over 40 km (twenty-two joins).
#[test]
fn streamed_blocks_and_cross_fades_equal_sample_path() {
    let base = "[psd]\ntype = \"ore-b176\"\nlevel = \"low\"\n[band]\nlambda_min_m = 1.0\nlambda_max_m = 150.0\n";
    let small = |t: &TrackModel| {
        t.stream_with_block(0.0, 1e7, 2, Some(0.1), 25.0, 1 << 15)
            .unwrap()
    };
    let probe = small(&TrackModel::parse(base, Path::new("probe.toml")).unwrap());
    let (joins, overlap) = (probe.joins_m(3), probe.overlap_m().unwrap());
    // Block 3 alone gives the profile on [a₃ + O, a₄): the dip's 8 m lie there.
    let dip = joins[2] + overlap + 100.0;
    let text = format!(
        "{base}[[defect]]\nshape = \"dip\"\nposition_m = {dip}\nlength_m = 8.0\ndepth_m = 0.004\n\
         [[defect]]\nshape = \"bump\"\nposition_m = {}\nlength_m = 6.0\ndepth_m = 0.002\n",
        joins[1]
    );
    let track = TrackModel::parse(&text, Path::new("test.toml")).unwrap();
    let v = 250.0 / 3.6;
    let steps = (40_000.0 / (v * 1e-3)) as usize;
    let offsets = [0.0, 2.5];
    let fast = read_blocks(&mut small(&track), v, &offsets, steps, 100);
    let reference = read_samples(&mut small(&track), v, &offsets, steps);
    compare("streamed ORE low", &fast, &reference);
    // The dip is there on the block path: the profile with it minus the one without is its
    // depth at its centre.
    let mut with = small(&track);
    let mut without = small(&TrackModel::parse(base, Path::new("plain.toml")).unwrap());
    let s: Vec<f64> = (0..100).map(|i| dip - 5.0 + 0.1 * i as f64).collect();
    let (mut za, mut ma, mut zb, mut mb) = (
        vec![0.0; 100],
        vec![0.0; 100],
        vec![0.0; 100],
        vec![0.0; 100],
    );
    with.elevation_and_slope_block(&s, &mut za, &mut ma);
    without.elevation_and_slope_block(&s, &mut zb, &mut mb);
    assert!(
        (za[50] - zb[50] + 0.004).abs() < 1e-15,
        "{} {}",
        za[50],
        zb[50]
    );
    assert_eq!(
        za[0].to_bits(),
        zb[0].to_bits(),
        "the dip ends 4 m from its centre"
    );
}

/// A measured profile (held before and after its rows), with a dip: read from 30 m before its
/// first row to 30 m past its last, the block path equals the per-sample path within 10⁻¹² of
/// the rms, and holds the end values with zero slope outside.
#[test]
fn measured_profile_block_path_equals_sample_path() {
    let dir = tempfile::tempdir().unwrap();
    let mut csv = String::from("x_m,z_mm\n");
    let mut x: f64 = 100.0;
    let mut i = 0u32;
    while x < 1100.0 {
        // Irregular rows (0.2–0.5 m apart) of a few-millimetre profile.
        let z = 2.0 * (0.013 * x).sin() + 0.7 * (0.37 * x + 1.0).cos() + 0.2 * (2.1 * x).sin();
        csv.push_str(&format!("{x},{z}\n"));
        i += 1;
        x += 0.2 + 0.3 * ((i * 7919) % 13) as f64 / 13.0;
    }
    std::fs::write(dir.path().join("m.csv"), csv).unwrap();
    let path = dir.path().join("m.toml");
    std::fs::write(
        &path,
        "[profile]\nfile = \"m.csv\"\nelevation_unit = \"mm\"\n\
         [[defect]]\nshape = \"dip\"\nposition_m = 600.0\nlength_m = 8.0\ndepth_m = 0.003\n",
    )
    .unwrap();
    let track = TrackModel::load(&path).unwrap();
    let v = 160.0 / 3.6;
    let offsets = [-1070.0, -70.0];
    let steps = (1060.0 / (v * 1e-3)) as usize;
    let stream = || track.stream(100.0, 950.0, 1, Some(0.1), 20.0).unwrap();
    let fast = read_blocks(&mut stream(), v, &offsets, steps, 100);
    let reference = read_samples(&mut stream(), v, &offsets, steps);
    compare("measured", &fast, &reference);
    // Before the first row: the first elevation, held, slope 0.
    let mut st = stream();
    let (mut z, mut m) = ([0.0; 2], [0.0; 2]);
    st.elevation_and_slope_block(&[50.0, 60.0], &mut z, &mut m);
    assert_eq!(z[0], z[1]);
    assert_eq!(m, [0.0, 0.0]);
}
