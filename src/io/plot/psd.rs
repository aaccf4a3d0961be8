//! Acceleration PSD plots: the per-variant overlay of `sweep --psd-speed` and the per-position
//! panels (raw and Wb-weighted) of `simulate --plot` and `spectrum --plot`.
//!
//! Nothing is clamped: a line that falls below the plotted range stops at the bottom axis (at
//! the interpolated crossing) and starts again where it comes back, so that a deep zero of the
//! wheelsets' geometric filter is not drawn as a flat noise floor. The frequency range follows
//! the data (or `fmin`/`fmax`); [`FrequencyAxis::linear`] draws the seed's Fig. 2 layout
//! (linear axes, 0–20 Hz by default).

use std::ops::Range;
use std::path::Path;

use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use super::{
    FULL_SIZE, LogLogStyle, colour, legend_box, log_log_chart, nothing, plot_err, write_svg,
};
use crate::error::Result;

/// Decades of PSD shown below the largest value on logarithmic axes.
pub const PSD_DECADES: f64 = 7.0;

/// Upper frequency of the linear layout when `fmax` is not given, Hz (the seed's Fig. 2).
pub const LINEAR_FMAX_HZ: f64 = 20.0;

/// What the frequency axis of a PSD plot shows.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct FrequencyAxis {
    /// Lowest frequency shown, Hz (default: the lowest frequency of the data; 0 when linear).
    pub fmin_hz: Option<f64>,
    /// Highest frequency shown, Hz (default: the highest of the data; 20 Hz when linear).
    pub fmax_hz: Option<f64>,
    /// Linear frequency and PSD axes instead of log–log.
    pub linear: bool,
}

impl FrequencyAxis {
    /// The frequency range for data spanning `lo..hi` (positive frequencies).
    fn range(&self, lo: f64, hi: f64) -> Range<f64> {
        if self.linear {
            self.fmin_hz.unwrap_or(0.0)..self.fmax_hz.unwrap_or(LINEAR_FMAX_HZ)
        } else {
            self.fmin_hz.unwrap_or(lo)..self.fmax_hz.unwrap_or(hi)
        }
    }
}

/// One line of a PSD plot: legend label, colour index, `(f Hz, PSD)` points.
struct Line {
    label: String,
    colour: usize,
    points: Vec<(f64, f64)>,
}

/// The x and y ranges of `lines` on `axis`, and the lines cut to the x range. `None` when no
/// point is drawable.
fn ranges(axis: &FrequencyAxis, lines: &mut [Line]) -> Option<(Range<f64>, Range<f64>)> {
    for l in lines.iter_mut() {
        l.points.retain(|&(f, v)| {
            f.is_finite() && v.is_finite() && v >= 0.0 && (axis.linear || (f > 0.0 && v > 0.0))
        });
    }
    fn all(lines: &[Line]) -> impl Iterator<Item = &(f64, f64)> {
        lines.iter().flat_map(|l| l.points.iter())
    }
    let lo = all(lines).map(|p| p.0).fold(f64::INFINITY, f64::min);
    let hi = all(lines).map(|p| p.0).fold(f64::NEG_INFINITY, f64::max);
    if lo > hi {
        return None;
    }
    let x = axis.range(lo, hi);
    if x.start.partial_cmp(&x.end) != Some(std::cmp::Ordering::Less) {
        return None;
    }
    for l in lines.iter_mut() {
        l.points.retain(|p| x.contains(&p.0) || p.0 == x.end);
    }
    let top = all(lines).map(|p| p.1).fold(0.0, f64::max);
    if top.is_nan() || top <= 0.0 {
        return None;
    }
    let y = if axis.linear {
        0.0..1.05 * top
    } else {
        let bottom = all(lines)
            .map(|p| p.1)
            .filter(|v| *v > 0.0)
            .fold(f64::INFINITY, f64::min);
        let hi = 10f64.powf(top.log10().ceil());
        let lo = 10f64
            .powf(bottom.log10().floor())
            .max(hi / 10f64.powf(PSD_DECADES));
        lo..hi
    };
    Some((x, y))
}

/// `points` cut where they fall below `floor`: each run of points at or above it is one
/// segment, extended to the crossings with `floor` (interpolated linearly in `log f, log v`
/// on log axes, in `f, v` on linear ones). A line stops at the bottom axis, never flattens.
pub fn segments_above(points: &[(f64, f64)], floor: f64, log: bool) -> Vec<Vec<(f64, f64)>> {
    let tr = |v: f64| {
        if log {
            v.max(f64::MIN_POSITIVE).ln()
        } else {
            v
        }
    };
    let crossing = |a: (f64, f64), b: (f64, f64)| -> (f64, f64) {
        let (ya, yb, yf) = (tr(a.1), tr(b.1), tr(floor));
        let t = if yb != ya { (yf - ya) / (yb - ya) } else { 0.0 };
        let f = if log {
            (a.0.ln() + t * (b.0.ln() - a.0.ln())).exp()
        } else {
            a.0 + t * (b.0 - a.0)
        };
        (f, floor)
    };
    let mut out = Vec::new();
    let mut current: Vec<(f64, f64)> = Vec::new();
    for (i, &p) in points.iter().enumerate() {
        let above = p.1 >= floor;
        let prev = i.checked_sub(1).map(|j| points[j]);
        match (above, prev) {
            (true, Some(q)) if q.1 < floor => current.push(crossing(q, p)),
            (false, Some(q)) if q.1 >= floor => {
                current.push(crossing(q, p));
                out.push(std::mem::take(&mut current));
            }
            _ => {}
        }
        if above {
            current.push(p);
        }
    }
    if !current.is_empty() {
        out.push(current);
    }
    out
}

/// Draws `lines` on `chart` (y floor `floor`), each as its segments, with a legend entry.
fn draw_lines<X, Y>(
    chart: &mut ChartContext<'_, SVGBackend<'_>, Cartesian2d<X, Y>>,
    lines: &[Line],
    floor: f64,
    log: bool,
) -> std::result::Result<(), DrawingAreaErrorKind<std::io::Error>>
where
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    for line in lines {
        let c = colour(line.colour);
        let mut labelled = false;
        for seg in segments_above(&line.points, floor, log) {
            let drawn = chart.draw_series(LineSeries::new(seg, c.stroke_width(2)))?;
            if !labelled {
                drawn.label(&line.label).legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2))
                });
                labelled = true;
            }
        }
    }
    Ok(())
}

/// A chart with both axes linear.
type LinChart<'a, 'b> =
    ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// The linear-axes counterpart of [`log_log_chart`].
fn lin_lin_chart<'a, 'b>(
    area: &'a DrawingArea<SVGBackend<'b>, Shift>,
    caption: &str,
    style: LogLogStyle,
    (x, y): (Range<f64>, Range<f64>),
    y_desc: &str,
) -> std::result::Result<LinChart<'a, 'b>, DrawingAreaErrorKind<std::io::Error>> {
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", style.caption))
        .margin(style.margin)
        .x_label_area_size(style.x_area)
        .y_label_area_size(style.y_area)
        .build_cartesian_2d(x, y)?;
    chart
        .configure_mesh()
        .x_desc("frequency (Hz)")
        .y_desc(y_desc)
        .y_label_formatter(&|v| format!("{v:.1e}"))
        .label_style(("sans-serif", style.labels))
        .axis_desc_style(("sans-serif", style.desc))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    Ok(chart)
}

/// One chart of `lines` on `area`, log–log or linear as `axis` says.
#[allow(clippy::too_many_arguments)]
fn psd_chart(
    area: &DrawingArea<SVGBackend<'_>, Shift>,
    caption: &str,
    style: LogLogStyle,
    (x, y): (Range<f64>, Range<f64>),
    axis: &FrequencyAxis,
    lines: &[Line],
    legend: SeriesLabelPosition,
    legend_font: Option<u32>,
) -> std::result::Result<(), DrawingAreaErrorKind<std::io::Error>> {
    const Y_DESC: &str = "PSD ((m/s²)²/Hz)";
    let floor = y.start;
    if axis.linear {
        let mut chart = lin_lin_chart(area, caption, style, (x, y), Y_DESC)?;
        draw_lines(&mut chart, lines, floor, false)?;
        legend_box(&mut chart, SeriesLabelPosition::UpperRight, legend_font)
    } else {
        let mut chart = log_log_chart(area, caption, style, (x, y), Y_DESC)?;
        draw_lines(&mut chart, lines, floor, true)?;
        legend_box(&mut chart, legend, legend_font)
    }
}

/// PSD overlay: `(label, frequencies Hz, PSD (m/s²)²/Hz)` per series, on the axes `axis`
/// says. `path` is written atomically.
pub fn plot_psd_overlay(
    path: &Path,
    title: &str,
    series: &[(String, Vec<f64>, Vec<f64>)],
    axis: &FrequencyAxis,
) -> Result<()> {
    let mut lines: Vec<Line> = series
        .iter()
        .enumerate()
        .map(|(i, (label, f, v))| Line {
            label: label.clone(),
            colour: i,
            points: f.iter().copied().zip(v.iter().copied()).collect(),
        })
        .collect();
    let Some(xy) = ranges(axis, &mut lines) else {
        return Err(nothing(path, "no drawable frequency and PSD values"));
    };
    let mut svg = String::new();
    {
        let err = plot_err(path);
        let root = SVGBackend::with_string(&mut svg, (900, 600)).into_drawing_area();
        root.fill(&WHITE).map_err(&err)?;
        let style = LogLogStyle {
            caption: 22,
            ..FULL_SIZE
        };
        psd_chart(
            &root,
            title,
            style,
            xy,
            axis,
            &lines,
            SeriesLabelPosition::UpperRight,
            None,
        )
        .map_err(&err)?;
        root.present().map_err(&err)?;
    }
    write_svg(path, &svg)
}

/// The style of one position's panel of [`plot_psd_panels`].
const PANEL: LogLogStyle = LogLogStyle {
    caption: 16,
    margin: 10,
    x_area: 40,
    y_area: 65,
    labels: 11,
    desc: 13,
};

/// One panel of [`plot_psd_panels`]: position, frequencies (Hz), raw and Wb-weighted PSD
/// ((m/s²)²/Hz).
pub type PsdPanel = (String, Vec<f64>, Vec<f64>, Vec<f64>);

/// One frequency and PSD range for all panels of [`plot_psd_panels`] (on log axes the band's
/// data, on linear ones `axis`'s), each panel's lines cut to it.
fn shared_ranges(
    lines: &mut [Vec<Line>],
    axis: &FrequencyAxis,
) -> Option<(Range<f64>, Range<f64>)> {
    let (lo, hi) = crate::comfort::SPECTRAL_BAND_HZ;
    let band = &FrequencyAxis {
        fmin_hz: axis.fmin_hz.or((!axis.linear).then_some(lo)),
        fmax_hz: axis.fmax_hz.or((!axis.linear).then_some(hi)),
        linear: axis.linear,
    };
    // One range for every panel: pool the lines, then cut each panel's to it.
    let mut pooled: Vec<Line> = lines
        .iter()
        .flatten()
        .map(|l| Line {
            label: String::new(),
            colour: 0,
            points: l.points.clone(),
        })
        .collect();
    let (x, y) = ranges(band, &mut pooled)?;
    // The data's own extent within the band (the pooled lines were cut to it).
    let (dlo, dhi) = pooled
        .iter()
        .flat_map(|l| l.points.iter().map(|p| p.0))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), f| {
            (a.min(f), b.max(f))
        });
    let x = if axis.linear || axis.fmin_hz.is_some() {
        x.start
    } else {
        dlo
    }..if axis.linear || axis.fmax_hz.is_some() {
        x.end
    } else {
        dhi
    };
    for panel in lines.iter_mut() {
        for l in panel.iter_mut() {
            l.points.retain(|p| {
                p.0.is_finite()
                    && p.1.is_finite()
                    && (x.contains(&p.0) || p.0 == x.end)
                    && (axis.linear || (p.0 > 0.0 && p.1 > 0.0))
            });
        }
    }
    Some((x, y))
}

/// Raw and Wb-weighted acceleration PSDs, one panel per position (in a row): by default
/// log–log over the comfort band (0.4–100 Hz, the weightings' band limits) cut to the data, at
/// most [`PSD_DECADES`] decades below the largest value, every panel on the same axes; on
/// linear axes each panel has its own PSD scale. Written atomically.
pub fn plot_psd_panels(
    path: &Path,
    title: &str,
    positions: &[PsdPanel],
    axis: &FrequencyAxis,
) -> Result<()> {
    let mut lines: Vec<Vec<Line>> = positions
        .iter()
        .map(|(_, f, raw, wb)| {
            [("raw", raw), ("Wb-weighted", wb)]
                .iter()
                .enumerate()
                .map(|(k, (label, v))| Line {
                    label: label.to_string(),
                    colour: k,
                    points: f.iter().copied().zip(v.iter().copied()).collect(),
                })
                .collect()
        })
        .collect();
    let Some((x, y)) = shared_ranges(&mut lines, axis) else {
        return Err(nothing(path, "no drawable frequency and PSD values"));
    };
    let n = positions.len().max(1);
    let mut svg = String::new();
    {
        let err = plot_err(path);
        let root = SVGBackend::with_string(&mut svg, (420 * n as u32, 460)).into_drawing_area();
        root.fill(&WHITE).map_err(&err)?;
        let root = root
            .titled(title, ("sans-serif", 20).into_font())
            .map_err(&err)?;
        let areas = root.split_evenly((1, n));
        for ((p, panel), area) in positions.iter().zip(&lines).zip(&areas) {
            // Log axes: one scale for all panels (decades compare at a glance); linear axes:
            // each panel its own, or the quieter positions would be flat lines.
            let top = panel
                .iter()
                .flat_map(|l| l.points.iter().map(|p| p.1))
                .fold(0.0, f64::max);
            let y = if axis.linear && top > 0.0 {
                0.0..1.05 * top
            } else {
                y.clone()
            };
            psd_chart(
                area,
                &p.0,
                PANEL,
                (x.clone(), y),
                axis,
                panel,
                SeriesLabelPosition::LowerLeft,
                Some(11),
            )
            .map_err(&err)?;
        }
        root.present().map_err(&err)?;
    }
    write_svg(path, &svg)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A line dipping below the floor is cut into two segments that end and start on the
    /// floor at the interpolated crossings; nothing is drawn at the floor in between.
    #[test]
    fn segments_stop_at_the_floor() {
        let pts = [
            (1.0, 1.0),
            (2.0, 0.01),
            (3.0, 0.0001),
            (4.0, 0.01),
            (5.0, 1.0),
        ];
        let segs = segments_above(&pts, 0.001, true);
        assert_eq!(segs.len(), 2);
        assert_eq!(segs[0].first(), Some(&(1.0, 1.0)));
        let end = segs[0].last().unwrap();
        assert_eq!(end.1, 0.001);
        // Log–log interpolation between (2, 0.01) and (3, 1e-4): halfway in log v.
        assert!((end.0 - (2.0f64.ln() + 0.5 * (1.5f64).ln()).exp()).abs() < 1e-12);
        assert_eq!(segs[1].first().unwrap().1, 0.001);
        assert_eq!(segs[1].last(), Some(&(5.0, 1.0)));
        assert!(segs.iter().flatten().all(|p| p.1 >= 0.001));
        // Linear interpolation on linear axes.
        let segs = segments_above(&[(0.0, 2.0), (1.0, 0.0)], 1.0, false);
        assert_eq!(segs, vec![vec![(0.0, 2.0), (0.5, 1.0)]]);
    }

    /// The frequency range follows the data unless given; the linear layout is 0–20 Hz.
    #[test]
    fn frequency_range_follows_the_data() {
        let mut lines = vec![Line {
            label: String::new(),
            colour: 0,
            points: vec![(0.4, 1e-3), (7.0, 1e-2), (55.0, 1e-9)],
        }];
        let (x, y) = ranges(&FrequencyAxis::default(), &mut lines).unwrap();
        assert_eq!(x, 0.4..55.0);
        assert!((y.end / 1e-2 - 1.0).abs() < 1e-12);
        assert!((y.start / 1e-9 - 1.0).abs() < 1e-12);
        let linear = FrequencyAxis {
            linear: true,
            ..Default::default()
        };
        let (x, y) = ranges(&linear, &mut lines).unwrap();
        assert_eq!(x, 0.0..LINEAR_FMAX_HZ);
        assert_eq!(y.start, 0.0);
        assert_eq!(lines[0].points.len(), 2, "55 Hz is outside 0–20 Hz");
    }
}
