//! The human table of comfort results per position, shared by `simulate`, `spectrum` and
//! `sweep`.

use railride::Invalid;
use railride::comfort::PositionComfort;
use railride::io::plot::FrequencyAxis;
use railride::sim::run::PositionResult;

/// Formats the per-position comfort table.
pub fn comfort_table(positions: &[PositionResult]) -> String {
    let rows: Vec<_> = positions
        .iter()
        .map(|p| (p.name.as_str(), Some(p.x_m), &p.comfort))
        .collect();
    comfort_rows(&rows)
}

/// The width every human table fits: a terminal's 100 columns.
pub const WIDTH: usize = 100;

/// Formats the comfort table of `(name, x along the carbody if known, indices)` rows: the
/// numbers in one block, the words of each index's scale in a second, so that both fit
/// [`WIDTH`] columns.
pub fn comfort_rows(rows: &[(&str, Option<f64>, &PositionComfort)]) -> String {
    let name_w = rows
        .iter()
        .map(|r| r.0.chars().count())
        .max()
        .unwrap_or(0)
        .max("position".len());
    let mut s = format!(
        "{:<name_w$} {:>8} {:>10} {:>10} {:>8} {:>8} {:>10}\n",
        "position", "x [m]", "rms", "rms Wb", "N_MV^Z", "Wz", "a_w"
    );
    s.push_str(&format!(
        "{:<name_w$} {:>8} {:>10} {:>10} {:>8} {:>8} {:>10}\n",
        "", "", "[m/s²]", "[m/s²]", "EN 12299", "Sperling", "ISO 2631"
    ));
    for &(name, x_m, c) in rows {
        let x = x_m.map_or("-".to_string(), |x| format!("{x:.2}"));
        s.push_str(&format!(
            "{:<name_w$} {:>8} {:>10.4} {:>10.4} {:>8.3} {:>8.3} {:>10.4}\n",
            name, x, c.rms_m_s2, c.rms_wb_m_s2, c.n_mvz, c.wz, c.a_w_iso
        ));
    }
    s.push_str(&format!(
        "\n{:<name_w$} {:<20} {:<36} {}\n",
        "scale", "N_MV^Z", "Wz", "a_w"
    ));
    for &(name, _, c) in rows {
        s.push_str(&format!(
            "{:<name_w$} {:<20} {:<36} {}\n",
            name, c.n_mvz_scale, c.wz_scale, c.a_w_iso_scale
        ));
    }
    s
}

/// A signed percentage with one decimal, `+0.0 %` rather than `-0.0 %` for a change that
/// rounds to zero.
pub fn signed_percent(p: f64) -> String {
    let s = format!("{p:+.1}");
    if s == "-0.0" {
        "+0.0 %".into()
    } else {
        format!("{s} %")
    }
}

/// `parts` joined by `sep` into lines of at most [`WIDTH`] characters, the continuation lines
/// indented by two spaces (a part longer than a line stands alone on its line).
pub fn wrap_parts(parts: &[String], sep: &str) -> String {
    let mut s = String::new();
    let mut line = String::new();
    for p in parts {
        let candidate = if line.is_empty() {
            p.clone()
        } else {
            format!("{line}{sep}{p}")
        };
        // Room for the separator's mark left at the end of a broken line.
        if candidate.chars().count() + sep.trim_end().chars().count() <= WIDTH || line.is_empty() {
            line = candidate;
        } else {
            s.push_str(&line);
            s.push_str(sep.trim_end());
            s.push('\n');
            line = format!("  {p}");
        }
    }
    s.push_str(&line);
    s.push('\n');
    s
}

/// Splits columns of widths `widths` (each printed after one space) beside a first column of
/// width `first` into blocks that fit [`WIDTH`]; `keep` is a column repeated in every block
/// (the reference a comparison is read against). Returns each block's column indices.
pub fn column_blocks(first: usize, widths: &[usize], keep: Option<usize>) -> Vec<Vec<usize>> {
    let kept = keep.map_or(0, |k| widths[k] + 1);
    let mut blocks: Vec<Vec<usize>> = Vec::new();
    let mut current: Vec<usize> = keep.into_iter().collect();
    let mut used = first + kept;
    for (i, &w) in widths.iter().enumerate() {
        if Some(i) == keep {
            continue;
        }
        let fresh = current.len() == usize::from(keep.is_some());
        if used + w + 1 > WIDTH && !fresh {
            blocks.push(std::mem::take(&mut current));
            current.extend(keep);
            used = first + kept;
        }
        current.push(i);
        used += w + 1;
    }
    if current.len() > usize::from(keep.is_some()) || blocks.is_empty() {
        blocks.push(current);
    }
    blocks
}

/// The line naming the first bending frequency (or the rigid carbody) under a run's header.
pub fn bending_line(first_bending_hz: Option<f64>) -> String {
    format!(
        "carbody first bending: {}\n\n",
        first_bending_hz
            .map(|f| format!("{f:.2} Hz"))
            .unwrap_or_else(|| "none (rigid carbody)".into())
    )
}

/// Prints a run's result: its JSON document, or `head`, the bending line and the comfort table.
pub fn report<T: serde::Serialize>(
    out: super::Out<'_>,
    json: bool,
    result: &T,
    head: impl FnOnce() -> String,
    first_bending_hz: Option<f64>,
    positions: &[PositionResult],
) -> railride::Result<()> {
    if json {
        super::emit_json(
            out,
            &serde_json::to_value(result).expect("result serialises"),
        )
    } else {
        let text = head() + &bending_line(first_bending_hz) + &comfort_table(positions);
        super::emit(out, &text)
    }
}

/// `--plot` of `simulate` and `spectrum`: raw and Wb-weighted PSD, one panel per position.
pub fn psd_plot(
    path: &std::path::Path,
    title: &str,
    spectra: &[railride::sim::trace::PositionSpectrum],
    axis: &FrequencyAxis,
) -> railride::Result<()> {
    let panels: Vec<_> = spectra
        .iter()
        .map(|s| {
            (
                s.position.clone(),
                s.frequency_hz.clone(),
                s.psd.clone(),
                s.psd_wb.clone(),
            )
        })
        .collect();
    railride::io::plot::plot_psd_panels(path, title, &panels, axis)
}

/// The frequency axis of a PSD plot: `--fmin`, `--fmax`, `--linear`.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct PlotAxisArgs {
    /// Lowest frequency of the PSD plot, Hz (default: the data's lowest; 0 with --linear).
    #[arg(long, allow_negative_numbers = true)]
    pub fmin: Option<f64>,
    /// Highest frequency of the PSD plot, Hz (default: the data's highest; 20 with --linear).
    #[arg(long, allow_negative_numbers = true)]
    pub fmax: Option<f64>,
    /// PSD plot on linear axes, 0–20 Hz unless --fmin/--fmax say otherwise (the layout of the
    /// seed paper's Fig. 2); default log–log.
    #[arg(long)]
    pub linear: bool,
}

impl PlotAxisArgs {
    /// The axis, checked: finite, `0 ≤ fmin < fmax` (`fmin > 0` on log axes), and only with
    /// the plot they shape (`plot_flag`, given or not).
    pub fn axis(&self, plot_flag: (&str, bool)) -> railride::Result<FrequencyAxis> {
        let given = [
            ("--fmin", self.fmin.is_some()),
            ("--fmax", self.fmax.is_some()),
            ("--linear", self.linear),
        ];
        if let Some((flag, _)) = given.iter().find(|g| g.1)
            && !plot_flag.1
        {
            return Err(Invalid::option(*flag, "given", format!("needs {}", plot_flag.0)).into());
        }
        let lowest = if self.linear { 0.0 } else { f64::MIN_POSITIVE };
        for (flag, v) in [("--fmin", self.fmin), ("--fmax", self.fmax)] {
            if let Some(v) = v
                && !(v.is_finite() && v >= lowest)
            {
                let rule = if self.linear {
                    "must be a finite frequency ≥ 0 Hz"
                } else {
                    "must be a finite frequency > 0 Hz (log axis; --linear allows 0)"
                };
                return Err(Invalid::option(flag, v, rule).into());
            }
        }
        if let (Some(lo), Some(hi)) = (self.fmin, self.fmax)
            && lo >= hi
        {
            return Err(Invalid::option("--fmax", hi, format!("must be > --fmin ({lo})")).into());
        }
        Ok(FrequencyAxis {
            fmin_hz: self.fmin,
            fmax_hz: self.fmax,
            linear: self.linear,
        })
    }
}

/// The bars' summary of a time-domain run.
pub fn bars_text(b: &railride::sim::bars::BarResult) -> String {
    let mut s = format!(
        "\nbars ({} identical, each): axial force rms {:.4e} N, peak {:.4e} N (tension {:.4e}, compression {:.4e})\n",
        b.count, b.force_rms_n, b.force_peak_n, b.tension_peak_n, b.compression_peak_n
    );
    if let (Some(peak), Some(rms)) = (b.stress_peak_pa, b.stress_rms_pa) {
        s.push_str(&format!(
            "  stress rms {:.3} MPa, peak {:.3} MPa{}\n",
            rms / 1e6,
            peak / 1e6,
            b.yield_margin
                .map(|m| format!(" (yield / peak {m:.1})"))
                .unwrap_or_default()
        ));
    }
    if let (Some(pe), Some(m)) = (b.euler_load_n, b.buckling_margin) {
        s.push_str(&format!(
            "  Euler load between the anchors {:.4e} N (K = {}): margin over the compressive peak {:.1}\n",
            pe, b.buckling_length_factor, m
        ));
    }
    if !b.stress_ranges.is_empty() {
        s.push_str(&format!(
            "  rainflow (ASTM E1049): {:.1} cycles\n  EN 1993-1-9 detail {} MPa: damage {:.3e} in the record, {:.3e} per hour\n",
            b.cycles, b.detail_category_mpa, b.damage, b.damage_per_hour
        ));
        s.push_str("  stress range [MPa]      cycles\n");
        for r in b.stress_ranges.iter().filter(|r| r.cycles > 0.0) {
            s.push_str(&format!(
                "  {:>8.3} – {:<8.3} {:>9.1}\n",
                r.from_pa / 1e6,
                r.to_pa / 1e6,
                r.cycles
            ));
        }
    }
    s
}
