//! Plots of the linear analyses: frequency-response magnitude (hammer-test style, log–log,
//! peaks annotated), mode shapes along the carbody (bar anchors and supports marked), and the
//! raw and Wb-weighted acceleration PSD at each comfort position.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{
    FULL_SIZE, LogLogStyle, colour, legend_box, line_with_legend, linear_range, log_log_chart,
    log_range, nothing, plot_err, positive,
};

/// The style of one position's panel of [`plot_psd_panels`].
const PANEL: LogLogStyle = LogLogStyle {
    caption: 16,
    margin: 10,
    x_area: 40,
    y_area: 65,
    labels: 11,
    desc: 13,
};
use crate::error::Result;
use crate::io::atomic::write_atomic;

/// One frequency response of [`plot_frf`].
#[derive(Debug, Clone, PartialEq)]
pub struct FrfSeries {
    /// Legend label, e.g. the variant.
    pub label: String,
    /// Frequencies, Hz.
    pub frequency_hz: Vec<f64>,
    /// Magnitudes (unit in the y label).
    pub magnitude: Vec<f64>,
    /// Peaks to annotate: `(frequency Hz, magnitude)`.
    pub peaks: Vec<(f64, f64)>,
}

/// Magnitude against frequency on log–log axes, one line per series, each peak marked and
/// labelled with its frequency (the largest `max_labels` peaks of each series). Written
/// atomically.
pub fn plot_frf(
    path: &Path,
    title: &str,
    y_label: &str,
    series: &[FrfSeries],
    max_labels: usize,
) -> Result<()> {
    let data: Vec<Vec<(f64, f64)>> = series
        .iter()
        .map(|s| positive(&s.frequency_hz, &s.magnitude))
        .collect();
    let (Some(x), Some(y)) = (
        log_range(data.iter().flatten().map(|p| p.0)),
        log_range(data.iter().flatten().map(|p| p.1)),
    ) else {
        return Err(nothing(path, "no positive frequency and magnitude"));
    };
    let mut svg = String::new();
    {
        let err = plot_err(path);
        let root = SVGBackend::with_string(&mut svg, (1000, 620)).into_drawing_area();
        root.fill(&WHITE).map_err(&err)?;
        let mut chart = log_log_chart(&root, title, FULL_SIZE, (x, y), y_label).map_err(&err)?;
        for (i, (s, pts)) in series.iter().zip(data).enumerate() {
            let c = colour(i);
            chart
                .draw_series(LineSeries::new(pts, c.stroke_width(2)))
                .map_err(&err)?
                .label(&s.label)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2))
                });
            let mut peaks: Vec<(f64, f64)> = s
                .peaks
                .iter()
                .copied()
                .filter(|p| p.0 > 0.0 && p.1 > 0.0)
                .collect();
            peaks.sort_by(|a, b| b.1.total_cmp(&a.1));
            peaks.truncate(max_labels);
            chart
                .draw_series(peaks.iter().map(|&p| Circle::new(p, 4, c.filled())))
                .map_err(&err)?;
            chart
                .draw_series(peaks.iter().map(|&(f, m)| {
                    Text::new(
                        format!("{f:.2} Hz"),
                        (f * 1.03, m * 1.12),
                        ("sans-serif", 12).into_font().color(&c),
                    )
                }))
                .map_err(&err)?;
        }
        legend_box(&mut chart, SeriesLabelPosition::LowerLeft, None).map_err(&err)?;
        root.present().map_err(&err)?;
    }
    write_atomic(path, svg.as_bytes())
}

/// One mode of [`plot_mode_shapes`].
#[derive(Debug, Clone, PartialEq)]
pub struct ModeShape {
    /// Panel title, e.g. `7.98 Hz carbody bending 1 (symmetric)`.
    pub title: String,
    /// Vertical carbody displacement along the carbody `(x m, w)`, normalised to a largest
    /// magnitude of 1.
    pub points: Vec<(f64, f64)>,
}

/// Mode shapes along the carbody, one panel per mode (grid of 2 columns): the deflected line,
/// the undeformed axis, bar anchor sections (triangles) and supports (squares: bogie pivots or
/// ground springs). Written atomically.
pub fn plot_mode_shapes(
    path: &Path,
    title: &str,
    modes: &[ModeShape],
    anchors_m: &[f64],
    supports_m: &[f64],
) -> Result<()> {
    if modes.is_empty() {
        return Err(nothing(path, "no modes"));
    }
    let cols = modes.len().min(2);
    let rows = modes.len().div_ceil(cols);
    let (w, h) = (560 * cols as u32, 70 + 260 * rows as u32);
    let mut svg = String::new();
    {
        let err = plot_err(path);
        let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(&err)?;
        let root = root
            .titled(title, ("sans-serif", 22).into_font())
            .map_err(&err)?;
        let areas = root.split_evenly((rows, cols));
        for (i, (m, area)) in modes.iter().zip(&areas).enumerate() {
            draw_mode(area, m, anchors_m, supports_m, i == 0).map_err(&err)?;
        }
        root.present().map_err(&err)?;
    }
    write_atomic(path, svg.as_bytes())
}

fn draw_mode(
    area: &DrawingArea<SVGBackend<'_>, Shift>,
    m: &ModeShape,
    anchors_m: &[f64],
    supports_m: &[f64],
    legend: bool,
) -> std::result::Result<(), DrawingAreaErrorKind<std::io::Error>> {
    let x = linear_range(m.points.iter().map(|p| p.0), false).unwrap_or(0.0..1.0);
    let mut chart = ChartBuilder::on(area)
        .caption(&m.title, ("sans-serif", 15))
        .margin(10)
        .x_label_area_size(32)
        .y_label_area_size(45)
        .build_cartesian_2d(x.clone(), -1.25..1.25)?;
    chart
        .configure_mesh()
        .x_desc("x along the carbody (m)")
        .y_desc("w (normalised)")
        .label_style(("sans-serif", 11))
        .axis_desc_style(("sans-serif", 12))
        .light_line_style(RGBColor(240, 240, 240))
        .draw()?;
    chart.draw_series(LineSeries::new(
        [(x.start, 0.0), (x.end, 0.0)],
        RGBColor(160, 160, 160).stroke_width(1),
    ))?;
    chart
        .draw_series(LineSeries::new(m.points.clone(), colour(0).stroke_width(2)))?
        .label("mode shape")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour(0).stroke_width(2)));
    let red = RGBColor(214, 39, 40);
    let anchors = chart.draw_series(
        anchors_m
            .iter()
            .map(|&a| TriangleMarker::new((a, -1.1), 7, red.filled())),
    )?;
    if !anchors_m.is_empty() {
        anchors
            .label("bar anchor")
            .legend(move |(x, y)| TriangleMarker::new((x + 10, y), 6, red.filled()));
    }
    let supports = chart.draw_series(
        supports_m
            .iter()
            .map(|&s| Rectangle::new([(s - 0.25, -1.22), (s + 0.25, -1.12)], BLACK.filled())),
    )?;
    if !supports_m.is_empty() {
        supports
            .label("support")
            .legend(|(x, y)| Rectangle::new([(x + 5, y - 4), (x + 15, y + 4)], BLACK.filled()));
    }
    if legend {
        legend_box(&mut chart, SeriesLabelPosition::UpperRight, Some(11))?;
    }
    Ok(())
}

/// One panel of [`plot_psd_panels`]: position, frequencies (Hz), raw and Wb-weighted PSD
/// ((m/s²)²/Hz).
pub type PsdPanel = (String, Vec<f64>, Vec<f64>, Vec<f64>);

/// Decades of PSD shown below the largest value of [`plot_psd_panels`].
pub const PSD_DECADES: f64 = 7.0;

/// Raw and Wb-weighted acceleration PSDs, one log–log panel per position (in a row), over the
/// comfort band (0.4–100 Hz, the weightings' band limits) and [`PSD_DECADES`] decades below
/// the largest value: `(position, frequencies Hz, raw PSD, Wb-weighted PSD)` ((m/s²)²/Hz).
/// Written atomically.
pub fn plot_psd_panels(path: &Path, title: &str, positions: &[PsdPanel]) -> Result<()> {
    let (lo, hi) = crate::comfort::SPECTRAL_BAND_HZ;
    let in_band = |f: &[f64], v: &[f64]| -> Vec<(f64, f64)> {
        positive(f, v)
            .into_iter()
            .filter(|p| (lo..=hi).contains(&p.0))
            .collect()
    };
    let data: Vec<[Vec<(f64, f64)>; 2]> = positions
        .iter()
        .map(|(_, f, raw, wb)| [in_band(f, raw), in_band(f, wb)])
        .collect();
    let all = || data.iter().flat_map(|d| d.iter().flatten());
    let (Some(x), Some(y)) = (log_range(all().map(|p| p.0)), log_range(all().map(|p| p.1))) else {
        return Err(nothing(path, "no positive frequency and PSD values"));
    };
    let y = (y.end / 10f64.powf(PSD_DECADES)).max(y.start)..y.end;
    let floor = y.start;
    let data: Vec<[Vec<(f64, f64)>; 2]> = data
        .into_iter()
        .map(|d| d.map(|s| s.into_iter().map(|(f, v)| (f, v.max(floor))).collect()))
        .collect();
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
        for ((p, d), area) in positions.iter().zip(&data).zip(&areas) {
            let mut chart = log_log_chart(
                area,
                &p.0,
                PANEL,
                (x.clone(), y.clone()),
                "PSD ((m/s²)²/Hz)",
            )
            .map_err(&err)?;
            for (k, (label, pts)) in ["raw", "Wb-weighted"].iter().zip(d).enumerate() {
                line_with_legend(&mut chart, label, pts.clone(), colour(k)).map_err(&err)?;
            }
            legend_box(&mut chart, SeriesLabelPosition::LowerLeft, Some(11)).map_err(&err)?;
        }
        root.present().map_err(&err)?;
    }
    write_atomic(path, svg.as_bytes())
}
