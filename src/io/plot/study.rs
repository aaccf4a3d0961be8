//! A parameter study's plots: the tornado chart (each parameter one at a time from its P5 to
//! its P95), scatter panels of an index against each parameter, a histogram of a benefit.

use std::path::Path;

use plotters::prelude::*;

use super::{colour, linear_range, nothing, plot_err, write_svg};
use crate::error::Result;

/// One bar of a tornado chart: the index with the parameter at its P5 (`low`) and its P95
/// (`high`), the others at their medians.
#[derive(Debug, Clone, PartialEq)]
pub struct Bar {
    /// The parameter's path.
    pub label: String,
    /// The index at the parameter's P5.
    pub low: f64,
    /// The index at its P95.
    pub high: f64,
    /// The parameter's P5 and P95.
    pub values: [f64; 2],
}

/// A tornado chart: one horizontal bar per parameter from `low` to `high` around the index
/// at the medians (a vertical line), widest on top; blue the P5 side, orange the P95 side.
pub fn plot_tornado(
    path: &Path,
    title: &str,
    x_label: &str,
    median: f64,
    bars: &[Bar],
) -> Result<()> {
    let mut bars: Vec<&Bar> = bars
        .iter()
        .filter(|b| b.low.is_finite() && b.high.is_finite())
        .collect();
    bars.sort_by(|a, b| (b.high - b.low).abs().total_cmp(&(a.high - a.low).abs()));
    let Some(x) = linear_range(
        bars.iter().flat_map(|b| [b.low, b.high]).chain([median]),
        false,
    ) else {
        return Err(nothing(path, "no finite one-at-a-time values"));
    };
    let n = bars.len().max(1);
    let mut svg = String::new();
    {
        let err = plot_err(path);
        let root =
            SVGBackend::with_string(&mut svg, (1000, 140 + 44 * n as u32)).into_drawing_area();
        root.fill(&WHITE).map_err(&err)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 18))
            .margin(16)
            .x_label_area_size(45)
            .y_label_area_size(10)
            .build_cartesian_2d(x.clone(), 0.0..n as f64)
            .map_err(&err)?;
        chart
            .configure_mesh()
            .x_desc(x_label)
            .disable_y_axis()
            .disable_y_mesh()
            .label_style(("sans-serif", 13))
            .axis_desc_style(("sans-serif", 15))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(&err)?;
        let centre = if median.is_finite() {
            median
        } else {
            (x.start + x.end) / 2.0
        };
        for (i, b) in bars.iter().enumerate() {
            let y = (n - 1 - i) as f64;
            for (end, c) in [(b.low, colour(0)), (b.high, colour(1))] {
                chart
                    .draw_series([Rectangle::new(
                        [(centre, y + 0.2), (end, y + 0.8)],
                        c.mix(0.8).filled(),
                    )])
                    .map_err(&err)?;
            }
            let text = format!("{}  ({:.4e} → {:.4e})", b.label, b.values[0], b.values[1]);
            chart
                .draw_series([Text::new(text, (x.start, y + 0.93), ("sans-serif", 13))])
                .map_err(&err)?;
        }
        chart
            .draw_series(LineSeries::new(
                [(centre, 0.0), (centre, n as f64)],
                BLACK.stroke_width(1),
            ))
            .map_err(&err)?;
        root.present().map_err(&err)?;
    }
    write_svg(path, &svg)
}

/// Scatter panels, one per parameter: `(parameter value, index)` points.
pub fn plot_scatter(
    path: &Path,
    title: &str,
    y_label: &str,
    panels: &[(String, Vec<(f64, f64)>)],
) -> Result<()> {
    if panels.is_empty() {
        return Err(nothing(path, "no parameters"));
    }
    let cols = panels.len().min(3);
    let rows = panels.len().div_ceil(cols);
    let mut svg = String::new();
    {
        let err = plot_err(path);
        let root = SVGBackend::with_string(&mut svg, (420 * cols as u32, 60 + 340 * rows as u32))
            .into_drawing_area();
        root.fill(&WHITE).map_err(&err)?;
        let root = root.titled(title, ("sans-serif", 18)).map_err(&err)?;
        for (i, (area, (label, pts))) in root
            .split_evenly((rows, cols))
            .iter()
            .zip(panels)
            .enumerate()
        {
            let (Some(x), Some(y)) = (
                linear_range(pts.iter().map(|p| p.0), false),
                linear_range(pts.iter().map(|p| p.1), false),
            ) else {
                continue;
            };
            let mut chart = ChartBuilder::on(area)
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(55)
                .build_cartesian_2d(x, y)
                .map_err(&err)?;
            chart
                .configure_mesh()
                .x_desc(label.as_str())
                .y_desc(y_label)
                .x_labels(5)
                .label_style(("sans-serif", 11))
                .axis_desc_style(("sans-serif", 13))
                .light_line_style(RGBColor(235, 235, 235))
                .draw()
                .map_err(&err)?;
            let c = colour(i);
            chart
                .draw_series(
                    pts.iter()
                        .filter(|p| p.0.is_finite() && p.1.is_finite())
                        .map(|&p| Circle::new(p, 2, c.mix(0.6).filled())),
                )
                .map_err(&err)?;
        }
        root.present().map_err(&err)?;
    }
    write_svg(path, &svg)
}

/// A histogram of `values` (bins by the Freedman–Diaconis rule, 5 to 60 of them), with a
/// vertical line at zero when it is in range.
pub fn plot_histogram(path: &Path, title: &str, x_label: &str, values: &[f64]) -> Result<()> {
    let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
    v.sort_by(f64::total_cmp);
    let Some(x) = linear_range(v.iter().copied(), false) else {
        return Err(nothing(path, "no finite values"));
    };
    let q = |p: f64| v[((v.len() - 1) as f64 * p).round() as usize];
    let iqr = q(0.75) - q(0.25);
    let width = x.end - x.start;
    let fd = if iqr > 0.0 {
        2.0 * iqr / (v.len() as f64).cbrt()
    } else {
        width / 10.0
    };
    let bins = ((width / fd).ceil() as usize).clamp(5, 60);
    let step = width / bins as f64;
    let mut counts = vec![0usize; bins];
    for &x0 in &v {
        let k = (((x0 - x.start) / step) as usize).min(bins - 1);
        counts[k] += 1;
    }
    let top = counts.iter().copied().max().unwrap_or(1) as f64 * 1.1;
    let mut svg = String::new();
    {
        let err = plot_err(path);
        let root = SVGBackend::with_string(&mut svg, (900, 500)).into_drawing_area();
        root.fill(&WHITE).map_err(&err)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 17))
            .margin(16)
            .x_label_area_size(45)
            .y_label_area_size(60)
            .build_cartesian_2d(x.clone(), 0.0..top)
            .map_err(&err)?;
        chart
            .configure_mesh()
            .x_desc(x_label)
            .y_desc("sets")
            .label_style(("sans-serif", 13))
            .axis_desc_style(("sans-serif", 15))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(&err)?;
        chart
            .draw_series(counts.iter().enumerate().map(|(k, &c)| {
                let x0 = x.start + k as f64 * step;
                Rectangle::new(
                    [(x0, 0.0), (x0 + step, c as f64)],
                    colour(0).mix(0.75).filled(),
                )
            }))
            .map_err(&err)?;
        if x.start < 0.0 && x.end > 0.0 {
            chart
                .draw_series(LineSeries::new(
                    [(0.0, 0.0), (0.0, top)],
                    BLACK.stroke_width(1),
                ))
                .map_err(&err)?;
        }
        root.present().map_err(&err)?;
    }
    write_svg(path, &svg)
}
