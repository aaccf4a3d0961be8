//! Lines against time (continuous comfort `Cc(t)`).

use std::path::Path;

use plotters::prelude::*;

use super::{colour, legend_box, line_with_legend, linear_range, nothing, plot_err};
use crate::error::Result;
use crate::io::atomic::write_atomic;

/// Most points drawn per line of [`plot_time_series`]: longer series are thinned to the
/// minimum and maximum of each bin, which keeps their envelope.
pub const MAX_LINE_POINTS: usize = 4000;

/// Thins `points` to at most [`MAX_LINE_POINTS`]: each bin keeps its minimum and maximum (in
/// time order).
pub fn thin_envelope(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    if points.len() <= MAX_LINE_POINTS {
        return points.to_vec();
    }
    let bin = points.len().div_ceil(MAX_LINE_POINTS / 2);
    let mut out = Vec::with_capacity(MAX_LINE_POINTS);
    for chunk in points.chunks(bin) {
        let lo = chunk.iter().min_by(|a, b| a.1.total_cmp(&b.1));
        let hi = chunk.iter().max_by(|a, b| a.1.total_cmp(&b.1));
        if let (Some(&lo), Some(&hi)) = (lo, hi) {
            if lo.0 <= hi.0 {
                out.extend([lo, hi]);
            } else {
                out.extend([hi, lo]);
            }
        }
    }
    out
}

/// Lines against time on linear axes: `(label, [(t s, value)])` per series. `path` is
/// written atomically.
pub fn plot_time_series(
    path: &Path,
    title: &str,
    y_label: &str,
    series: &[(String, Vec<(f64, f64)>)],
) -> Result<()> {
    let data: Vec<Vec<(f64, f64)>> = series
        .iter()
        .map(|(_, p)| {
            thin_envelope(
                &p.iter()
                    .copied()
                    .filter(|q| q.0.is_finite() && q.1.is_finite())
                    .collect::<Vec<_>>(),
            )
        })
        .collect();
    let (Some(x), Some(y)) = (
        linear_range(data.iter().flatten().map(|p| p.0), false),
        linear_range(data.iter().flatten().map(|p| p.1), true),
    ) else {
        return Err(nothing(path, "no finite values"));
    };
    let mut svg = String::new();
    {
        let err = plot_err(path);
        let root = SVGBackend::with_string(&mut svg, (1000, 500)).into_drawing_area();
        root.fill(&WHITE).map_err(&err)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 20))
            .margin(16)
            .x_label_area_size(45)
            .y_label_area_size(70)
            .build_cartesian_2d(x, y)
            .map_err(&err)?;
        chart
            .configure_mesh()
            .x_desc("time (s)")
            .y_desc(y_label)
            .label_style(("sans-serif", 13))
            .axis_desc_style(("sans-serif", 15))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(&err)?;
        for (i, ((label, _), pts)) in series.iter().zip(data).enumerate() {
            line_with_legend(&mut chart, label, pts, colour(i)).map_err(&err)?;
        }
        legend_box(&mut chart, SeriesLabelPosition::UpperRight, None).map_err(&err)?;
        root.present().map_err(&err)?;
    }
    write_atomic(path, svg.as_bytes())
}
