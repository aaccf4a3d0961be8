//! Plots of the linear analyses: frequency-response magnitude (hammer-test style, log–log,
//! peaks annotated), mode shapes along the carbody (bar anchors and supports marked), and the
//! raw and Wb-weighted acceleration PSD at each comfort position.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{
    FULL_SIZE, colour, data_range, legend_box, line_with_legend, linear_range, log_log_chart,
    log_range, nothing, plot_err, positive, write_svg,
};

use crate::error::Result;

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

/// Magnitude against frequency on log–log axes over the data's frequency range, one line per
/// series, each peak marked; the largest `max_labels` peaks of each series are labelled with
/// their frequency where the label does not overlap another (largest peaks placed first,
/// beside, above or below their marker). Written atomically.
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
        data_range(data.iter().flatten().map(|p| p.0)),
        log_range(data.iter().flatten().map(|p| p.1)),
    ) else {
        return Err(nothing(path, "no positive frequency and magnitude"));
    };
    let mut svg = String::new();
    {
        let err = plot_err(path);
        let root = SVGBackend::with_string(&mut svg, (1000, 620)).into_drawing_area();
        root.fill(&WHITE).map_err(&err)?;
        let mut chart = log_log_chart(&root, title, FULL_SIZE, (x.clone(), y.clone()), y_label)
            .map_err(&err)?;
        let mut labels: Vec<PeakLabel> = Vec::new();
        for (i, (s, pts)) in series.iter().zip(data).enumerate() {
            let c = colour(i);
            line_with_legend(&mut chart, &s.label, pts, c).map_err(&err)?;
            let mut peaks: Vec<(f64, f64)> = s
                .peaks
                .iter()
                .copied()
                .filter(|p| x.contains(&p.0) && y.contains(&p.1))
                .collect();
            peaks.sort_by(|a, b| b.1.total_cmp(&a.1));
            peaks.truncate(max_labels);
            chart
                .draw_series(peaks.iter().map(|&p| Circle::new(p, 4, c.filled())))
                .map_err(&err)?;
            labels.extend(peaks.into_iter().map(|(f, m)| PeakLabel {
                text: format!("{f:.2} Hz"),
                at: chart.backend_coord(&(f, m)),
                magnitude: m,
                colour: c,
            }));
        }
        let area = chart.plotting_area().get_pixel_range();
        for (label, (px, py)) in
            place_labels(labels, (area.0.start, area.0.end, area.1.start, area.1.end))
        {
            root.draw(&Text::new(
                label.text,
                (px, py),
                ("sans-serif", LABEL_FONT_PX)
                    .into_font()
                    .color(&label.colour),
            ))
            .map_err(&err)?;
        }
        legend_box(&mut chart, SeriesLabelPosition::LowerLeft, None).map_err(&err)?;
        root.present().map_err(&err)?;
    }
    write_svg(path, &svg)
}

/// Font size of the peak labels, px.
const LABEL_FONT_PX: i32 = 12;

/// A peak label to place: its text, the marker's pixel position, the peak's magnitude (larger
/// peaks are placed first) and colour.
struct PeakLabel {
    text: String,
    at: (i32, i32),
    magnitude: f64,
    colour: RGBColor,
}

/// Pixel box `(x0, y0, x1, y1)` of a label's text with its top-left corner at `(x, y)`:
/// the width estimated at 0.6 em per character (sans-serif digits), one em high.
fn label_box(text: &str, (x, y): (i32, i32)) -> (i32, i32, i32, i32) {
    let w = (0.6 * LABEL_FONT_PX as f64 * text.chars().count() as f64).ceil() as i32;
    (x, y, x + w, y + LABEL_FONT_PX)
}

/// Greedy placement of `labels` inside the plotting area `(x0, x1, y0, y1)` (pixels): largest
/// peak first, each at the first of right, above, left or below its marker where its box
/// overlaps no label placed before; a label with no free place is left out (its marker stays).
fn place_labels(
    mut labels: Vec<PeakLabel>,
    (ax0, ax1, ay0, ay1): (i32, i32, i32, i32),
) -> Vec<(PeakLabel, (i32, i32))> {
    labels.sort_by(|a, b| b.magnitude.total_cmp(&a.magnitude));
    let mut placed: Vec<(PeakLabel, (i32, i32))> = Vec::new();
    let mut boxes: Vec<(i32, i32, i32, i32)> = Vec::new();
    let overlaps = |a: &(i32, i32, i32, i32), b: &(i32, i32, i32, i32)| {
        a.0 < b.2 && b.0 < a.2 && a.1 < b.3 && b.1 < a.3
    };
    for label in labels {
        let (x, y) = label.at;
        let w = label_box(&label.text, (0, 0)).2;
        let h = LABEL_FONT_PX;
        let candidates = [
            (x + 6, y - h - 2),
            (x + 6, y + 2),
            (x - w / 2, y - h - 6),
            (x - w - 6, y - h - 2),
            (x - w - 6, y + 2),
            (x - w / 2, y + 6),
        ];
        let free = candidates.into_iter().find(|&p| {
            let b = label_box(&label.text, p);
            b.0 >= ax0
                && b.2 <= ax1
                && b.1 >= ay0
                && b.3 <= ay1
                && !boxes.iter().any(|o| overlaps(o, &b))
        });
        if let Some(p) = free {
            boxes.push(label_box(&label.text, p));
            placed.push((label, p));
        }
    }
    placed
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
    write_svg(path, &svg)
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

#[cfg(test)]
mod tests {
    use super::*;

    fn label(text: &str, at: (i32, i32), magnitude: f64) -> PeakLabel {
        PeakLabel {
            text: text.into(),
            at,
            magnitude,
            colour: BLACK,
        }
    }

    /// Peaks close together get labels that do not overlap; the largest peak keeps the first
    /// place; a label with no room is left out rather than drawn over another.
    #[test]
    fn peak_labels_do_not_overlap() {
        let labels: Vec<PeakLabel> = (0..12)
            .map(|i| {
                label(
                    &format!("{:.2} Hz", 43.0 + i as f64 * 0.5),
                    (500 + 3 * i, 100 + 2 * i),
                    1.0 + i as f64,
                )
            })
            .collect();
        let placed = place_labels(labels, (0, 1000, 0, 600));
        assert!(
            placed.len() >= 4 && placed.len() < 12,
            "{} placed",
            placed.len()
        );
        let boxes: Vec<_> = placed.iter().map(|(l, p)| label_box(&l.text, *p)).collect();
        for (i, a) in boxes.iter().enumerate() {
            for b in &boxes[i + 1..] {
                assert!(
                    !(a.0 < b.2 && b.0 < a.2 && a.1 < b.3 && b.1 < a.3),
                    "{a:?} overlaps {b:?}"
                );
            }
        }
        assert_eq!(placed[0].0.magnitude, 12.0);
        assert_eq!(placed[0].1, (500 + 33 + 6, 122 - LABEL_FONT_PX - 2));
        // Inside the plotting area only.
        let placed = place_labels(vec![label("8.01 Hz", (995, 3), 1.0)], (0, 1000, 0, 600));
        let b = label_box(&placed[0].0.text, placed[0].1);
        assert!(b.2 <= 1000 && b.1 >= 0);
    }
}
