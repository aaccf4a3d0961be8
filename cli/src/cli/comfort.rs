//! `railride comfort`: comfort indices of an acceleration record (a measurement, or railride's
//! own trace CSV / MCAP file).

use std::io::Write as _;
use std::path::PathBuf;

use railride::comfort::record::Axis;
use railride::io::atomic::AtomicFile;
use railride::io::record::{
    RecordOptions, RecordReport, STANDARD_GRAVITY_M_S2, TimeSource, prepare,
};
use railride::{Invalid, Result};

use super::{Out, emit, emit_json, output_option};

/// Options of `railride comfort`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The record: a CSV file with a header line, or an MCAP file (railride's traces).
    pub file: PathBuf,
    /// Time column (CSV) or field (MCAP), default `t_s`.
    #[arg(long, conflicts_with = "sample_rate")]
    pub time: Option<String>,
    /// Unit of the time column: s or ms.
    #[arg(long, default_value = "s", conflicts_with = "sample_rate")]
    pub time_unit: String,
    /// Sample rate, Hz, of a record without a time column.
    #[arg(long, allow_negative_numbers = true)]
    pub sample_rate: Option<f64>,
    /// Vertical acceleration column(s) or MCAP field(s) (repeatable; default: every railride
    /// position in the file, `*_az_m_s2` columns or the MCAP topic's fields).
    #[arg(long, visible_alias = "field")]
    pub z: Vec<String>,
    /// Lateral acceleration column.
    #[arg(long)]
    pub y: Option<String>,
    /// Longitudinal acceleration column.
    #[arg(long)]
    pub x: Option<String>,
    /// Unit of the accelerations: m/s2 or g (9.80665 m/s²).
    #[arg(long, default_value = "m/s2")]
    pub unit: String,
    /// Interpolate linearly onto a uniform grid at the median rate when the time steps are
    /// not uniform within 1 %.
    #[arg(long, conflicts_with = "sample_rate")]
    pub resample: bool,
    /// MCAP topic (default /carbody/acceleration).
    #[arg(long)]
    pub topic: Option<String>,
    /// Write the continuous comfort Cc(t) (5-s moving weighted rms) to this CSV file.
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Plot Cc(t) to this SVG file.
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

/// Points per second of Cc(t) kept for `--plot` (Cc is a 5-s moving statistic: smooth).
const PLOT_RATE_HZ: f64 = 10.0;

/// The record options the arguments describe.
pub fn record_options(args: &Args) -> Result<RecordOptions> {
    let seconds_per_unit = match args.time_unit.as_str() {
        "s" => 1.0,
        "ms" => 1e-3,
        other => return Err(Invalid::option("--time-unit", other, "must be s or ms").into()),
    };
    let m_s2_per_unit = match args.unit.as_str() {
        "m/s2" | "m/s^2" | "m/s²" => 1.0,
        "g" => STANDARD_GRAVITY_M_S2,
        other => return Err(Invalid::option("--unit", other, "must be m/s2 or g").into()),
    };
    let time = match args.sample_rate {
        Some(fs) => {
            if !(fs.is_finite() && fs > 0.0) {
                return Err(
                    Invalid::option("--sample-rate", fs, "must be a finite rate > 0 Hz").into(),
                );
            }
            TimeSource::SampleRate(fs)
        }
        None => TimeSource::Column {
            name: args.time.clone().unwrap_or_else(|| "t_s".into()),
            seconds_per_unit,
        },
    };
    let mut seen: Vec<&str> = Vec::new();
    for (option, c) in args
        .z
        .iter()
        .map(|c| ("--z", c))
        .chain(args.y.iter().map(|c| ("--y", c)))
        .chain(args.x.iter().map(|c| ("--x", c)))
    {
        if seen.contains(&c.as_str()) {
            return Err(Invalid::option(option, c, "column given twice").into());
        }
        seen.push(c);
    }
    Ok(RecordOptions {
        time,
        z: args.z.clone(),
        y: args.y.clone(),
        x: args.x.clone(),
        m_s2_per_unit,
        resample: args.resample,
        topic: args.topic.clone(),
    })
}

/// Runs the command.
pub fn run(args: &Args, json: bool, out: Out<'_>) -> Result<()> {
    let options = record_options(args)?;
    super::check_paths(
        &[
            ("--csv", args.csv.as_deref()),
            ("--plot", args.plot.as_deref()),
        ],
        &[&args.file],
    )?;
    let mut csv = output_option(
        args.csv.as_deref().map(AtomicFile::create).transpose(),
        "--csv",
    )?;
    if let Some(p) = &args.plot {
        drop(output_option(AtomicFile::create(p), "--plot")?);
    }
    let record = prepare(&args.file, &options)?;
    let names = cc_names(&record.channels());
    let csv_path = args.csv.clone().unwrap_or_default();
    let write_err = |e| -> railride::Error { railride::Error::write(&csv_path, e) };
    if let Some(file) = csv.as_mut() {
        let header = std::iter::once("t_s".to_string())
            .chain(names.iter().cloned())
            .collect::<Vec<_>>()
            .join(",");
        writeln!(file, "{header}").map_err(write_err)?;
    }
    let mut line = String::new();
    let mut plot_series: Vec<Vec<(f64, f64)>> = vec![Vec::new(); names.len()];
    let mut next_plot_t = f64::NEG_INFINITY;
    let mut on_sample = |t: f64, cc: &[f64]| -> Result<()> {
        if let Some(file) = csv.as_mut() {
            line.clear();
            push_f64(&mut line, t);
            for &v in cc {
                line.push(',');
                if v.is_finite() {
                    push_f64(&mut line, v);
                }
            }
            line.push('\n');
            file.write_all(line.as_bytes()).map_err(write_err)?;
        }
        if args.plot.is_some() && t >= next_plot_t {
            next_plot_t = t + 1.0 / PLOT_RATE_HZ;
            for (s, &v) in plot_series.iter_mut().zip(cc) {
                if v.is_finite() {
                    s.push((t, v));
                }
            }
        }
        Ok(())
    };
    let report = record.evaluate(&mut on_sample)?;
    if let Some(file) = csv {
        file.commit()?;
    }
    if let Some(path) = &args.plot {
        let series: Vec<(String, Vec<(f64, f64)>)> = names.into_iter().zip(plot_series).collect();
        railride::io::plot::plot_time_series(
            path,
            &format!("Continuous comfort Cc(t): {}", report.file),
            "Cc (m/s², 5-s rms: Wb for z, Wd for x, y)",
            &series,
        )?;
    }
    if json {
        return emit_json(
            out,
            &serde_json::to_value(&report).expect("report serialises"),
        );
    }
    emit(out, &text_report(&report))
}

/// Writes `v` so that it reads back to the same `f64` (Rust's shortest round-trip form).
fn push_f64(s: &mut String, v: f64) {
    use std::fmt::Write as _;
    let _ = write!(s, "{v}");
}

/// Column names of the Cc(t) CSV: `<name>_cc_m_s2` for vertical channels (as in `simulate`'s
/// trace), `<name>_cc_<axis>_m_s2` for horizontal ones.
fn cc_names(channels: &[(String, Axis)]) -> Vec<String> {
    channels
        .iter()
        .map(|(name, axis)| match axis {
            Axis::Z => format!("{name}_cc_m_s2"),
            Axis::Y => format!("{name}_cc_y_m_s2"),
            Axis::X => format!("{name}_cc_x_m_s2"),
        })
        .collect()
}

fn text_report(r: &RecordReport) -> String {
    let mut s = format!(
        "{} ({:?}{}): {} samples at {:.6} Hz, {:.3} s{}\n\n",
        r.file,
        r.format,
        r.topic
            .as_ref()
            .map(|t| format!(", topic {t}"))
            .unwrap_or_default(),
        r.samples,
        r.sample_rate_hz,
        r.duration_s,
        r.resampled
            .as_ref()
            .map(|x| format!(
                ", resampled linearly from {} rows (median step {:.6e} s, largest {:.6e} s)",
                x.input_rows, x.median_step_s, x.max_step_s
            ))
            .unwrap_or_default()
    );
    if !r.comfort.positions.is_empty() {
        let rows: Vec<_> = r
            .comfort
            .positions
            .iter()
            .map(|p| (p.name.as_str(), p.x_m, &p.comfort))
            .collect();
        s.push_str(&super::table::comfort_rows(&rows));
    }
    if !r.comfort.horizontal.is_empty() {
        s.push_str(&format!(
            "\n{:<14} {:>4} {:>10} {:>10} {:>12} {:>10}\n",
            "channel", "axis", "rms", "rms Wd", "a_P95 Wd", "Cc max"
        ));
        s.push_str(&format!(
            "{:<14} {:>4} {:>10} {:>10} {:>12} {:>10}\n",
            "", "", "[m/s²]", "[m/s²]", "[m/s²]", "[m/s²]"
        ));
        for h in &r.comfort.horizontal {
            let axis = serde_json::to_value(h.axis).expect("axis serialises");
            s.push_str(&format!(
                "{:<14} {:>4} {:>10.4} {:>10.4} {:>12.4} {:>10.4}\n",
                h.name,
                axis.as_str().unwrap_or(""),
                h.comfort.rms_m_s2,
                h.comfort.rms_wd_m_s2,
                h.comfort.a_p95_wd_m_s2,
                h.comfort.cc_max_m_s2
            ));
        }
    }
    if let Some(m) = &r.comfort.mean_comfort {
        s.push_str(&format!(
            "\nEN 12299 mean comfort, standard method: N_MV = 6·sqrt(a_XP95² + a_YP95² + a_ZP95²) = 6·sqrt({:.4}² + {:.4}² + {:.4}²) = {:.3} ({})\n",
            m.a_xp95_wd_m_s2, m.a_yp95_wd_m_s2, m.a_zp95_wb_m_s2, m.n_mv, m.n_mv_scale
        ));
    }
    s
}
