//! `railride track`: synthesise a profile, optionally write it as CSV and check it against its
//! target PSD.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::PathBuf;

use railride::io::atomic::AtomicFile;
use railride::track::check::{self, CheckReport};
use railride::track::{Excitation, Extension, TrackModel};
use railride::{Invalid, Result};
use serde_json::json;

use super::{Out, emit, emit_json, resolve_data_file};

/// Options of `railride track`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Track file.
    pub track: PathBuf,
    /// Profile length, m.
    #[arg(long, allow_negative_numbers = true)]
    pub length: f64,
    /// Seed of the synthesis.
    #[arg(long, default_value_t = 1, allow_negative_numbers = true, value_parser = super::whole_number::<u64>)]
    pub seed: u64,
    /// Grid spacing, m (default: from the shortest wavelength).
    #[arg(long, allow_negative_numbers = true)]
    pub spacing: Option<f64>,
    /// Write `x_m,z_m` to this CSV file.
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Compare the Welch PSD and variance of the profile with the target.
    #[arg(long)]
    pub check: bool,
}

/// Runs the command.
pub fn run(args: &Args, json: bool, out: Out<'_>) -> Result<()> {
    if !(args.length.is_finite() && args.length > 0.0) {
        return Err(Invalid::option("--length", args.length, "must be finite and > 0").into());
    }
    if let Some(s) = args.spacing
        && !(s.is_finite() && s > 0.0)
    {
        return Err(Invalid::option("--spacing", s, "must be finite and > 0").into());
    }
    // A shipped track (`tracks/NAME.toml`) is also found from outside the source tree.
    let path = if args.track.exists() {
        args.track.clone()
    } else {
        resolve_data_file(None, &args.track.to_string_lossy())
    };
    let track = TrackModel::load(&path)?;
    if let Some(s) = args.spacing
        && track.psd().is_some()
    {
        let (lmin, _) = track.band_m();
        let coarsest = lmin / railride::track::MIN_SAMPLES_PER_LAMBDA_MIN;
        if s > coarsest {
            return Err(Invalid::option(
                "--spacing",
                s,
                format!("too coarse for the band: must be ≤ λ_min/4 = {coarsest} m"),
            )
            .into());
        }
    }
    if args.check && track.psd().is_none() {
        return Err(Invalid::option(
            "--check",
            track.name(),
            "needs a track given by a PSD (a measured profile has no target)",
        )
        .into());
    }
    // Check and open the CSV before the work, so a bad path fails fast.
    super::check_paths(
        &[("--csv", args.csv.as_deref())],
        &super::track_files(&track),
    )?;
    let csv_file = super::output_option(
        args.csv.as_deref().map(AtomicFile::create).transpose(),
        "--csv",
    )?;
    // A measured profile is written from its first row; a synthesised one from 0.
    let start = match track.excitation() {
        Excitation::Measured { profile, .. } => profile.start_m(),
        Excitation::Random { .. } => 0.0,
    };
    let profile = track.synthesise(start, args.length, args.seed, args.spacing)?;
    let dx = profile.spacing_m();
    let samples = profile.samples();
    let n = samples.len();
    let periodic = profile.extension() == Extension::Periodic;
    let covered = if periodic { n + 1 } else { n };
    let rows = ((args.length / dx + 1e-9).floor() as usize + 1).min(covered);
    let xs = |i: usize| profile.start_m() + i as f64 * dx;
    // Node values (the periodic profile's node N is node 0).
    let zs: Vec<f64> = (0..rows).map(|i| samples[i % n]).collect();
    let mean = zs.iter().sum::<f64>() / rows as f64;
    let rms = (zs.iter().map(|z| (z - mean) * (z - mean)).sum::<f64>() / rows as f64).sqrt();
    let target_rms = track.band_variance_m2().map(f64::sqrt);

    if let Some(mut file) = csv_file {
        let path = file.path().to_path_buf();
        let mut text = String::with_capacity(rows * 40);
        text.push_str("x_m,z_m\n");
        for (i, z) in zs.iter().enumerate() {
            let _ = writeln!(text, "{},{}", xs(i), z);
        }
        file.write_all(text.as_bytes())
            .map_err(|e| railride::Error::write(&path, e))?;
        file.commit()?;
    }

    let report = if args.check {
        Some(check::check(&track, &profile, args.length).and_then(|r| {
            if r.ratio_min.is_nan() {
                Err(Invalid::option(
                    "--length",
                    args.length,
                    "too short for --check: no third-octave band of the track's band is resolved (use a few hundred metres or more)",
                )
                .into())
            } else {
                Ok(r)
            }
        })?)
    } else {
        None
    };
    let (lmin, lmax) = track.band_m();
    if json {
        let doc = json!({
            "track": track.name(),
            "source": track.source_path().display().to_string(),
            "description": track.description(),
            "psd": track.label(),
            "band_m": [lmin, lmax],
            "length_m": args.length,
            "seed": args.seed,
            "spacing_m": dx,
            "samples": rows,
            "period_m": periodic.then(|| profile.end_m() - profile.start_m()),
            "rms_m": rms,
            "target_rms_m": target_rms,
            "defects": track.defects().len(),
            "csv": args.csv.as_ref().map(|p| p.display().to_string()),
            "check": report.as_ref().map(check_json),
        });
        return emit_json(out, &doc);
    }
    let mut t = String::new();
    let _ = writeln!(
        t,
        "track {} ({})",
        track.name(),
        track.source_path().display()
    );
    let _ = writeln!(t, "  {}", track.label());
    if !track.defects().is_empty() {
        let _ = writeln!(t, "  {} isolated defect(s)", track.defects().len());
    }
    let cover = if periodic {
        format!(
            "seed {}, period {} m",
            args.seed,
            profile.end_m() - profile.start_m()
        )
    } else {
        format!("from {} m", profile.start_m())
    };
    let _ = writeln!(
        t,
        "  length {} m, spacing {} m, {} samples, {cover}",
        args.length, dx, rows
    );
    match target_rms {
        Some(tr) => {
            let _ = writeln!(
                t,
                "  rms {:.4} mm (target over the band {:.4} mm)",
                rms * 1e3,
                tr * 1e3
            );
        }
        None => {
            let _ = writeln!(t, "  rms {:.4} mm", rms * 1e3);
        }
    }
    if let Some(path) = &args.csv {
        let _ = writeln!(t, "  wrote {}", path.display());
    }
    if let Some(r) = &report {
        let _ = writeln!(
            t,
            "\nWelch check: {} samples, nperseg {}, {} segments; variance ratio {:.4} \
             ({:.4e} / {:.4e} m²)",
            r.samples, r.nperseg, r.segments, r.variance_ratio, r.variance_m2, r.target_variance_m2
        );
        let _ = writeln!(
            t,
            "{:>9} {:>9} {:>9} {:>6} {:>12} {:>12} {:>7}  judged",
            "λ_c [m]", "λ_lo [m]", "λ_hi [m]", "bins", "Welch", "target", "ratio"
        );
        for b in &r.bands {
            let _ = writeln!(
                t,
                "{:>9.3} {:>9.3} {:>9.3} {:>6} {:>12.4e} {:>12.4e} {:>7.4}  {}",
                b.lambda_centre_m,
                b.lambda_lo_m,
                b.lambda_hi_m,
                b.bins,
                b.welch_m2_per_rad_per_m,
                b.target_m2_per_rad_per_m,
                b.ratio,
                if b.judged { "yes" } else { "no" }
            );
        }
        let _ = writeln!(
            t,
            "judged band ratios: {:.4} … {:.4} (PSDs in m²/(rad/m))",
            r.ratio_min, r.ratio_max
        );
    }
    emit(out, &t)
}

/// NaN → null (serde_json would refuse the number).
fn num(v: f64) -> serde_json::Value {
    if v.is_finite() {
        json!(v)
    } else {
        serde_json::Value::Null
    }
}

fn check_json(r: &CheckReport) -> serde_json::Value {
    json!({
        "samples": r.samples,
        "nperseg": r.nperseg,
        "segments": r.segments,
        "variance_m2": num(r.variance_m2),
        "target_variance_m2": num(r.target_variance_m2),
        "variance_ratio": num(r.variance_ratio),
        "ratio_min": num(r.ratio_min),
        "ratio_max": num(r.ratio_max),
        "bands": r.bands.iter().map(|b| json!({
            "lambda_centre_m": b.lambda_centre_m,
            "lambda_lo_m": b.lambda_lo_m,
            "lambda_hi_m": b.lambda_hi_m,
            "bins": b.bins,
            "welch_m2_per_rad_per_m": num(b.welch_m2_per_rad_per_m),
            "target_m2_per_rad_per_m": num(b.target_m2_per_rad_per_m),
            "ratio": num(b.ratio),
            "judged": b.judged,
        })).collect::<Vec<_>>(),
    })
}
