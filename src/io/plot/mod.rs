//! SVG plots: comfort index against speed per variant, PSD overlays and per-position PSD
//! panels, frequency responses, mode shapes along the carbody, and time series (`Cc(t)`).
//!
//! Drawn with plotters' SVG backend without any font library: text is written as SVG `<text>`
//! elements (`font-family="sans-serif"`) that the viewer renders; plotters only estimates text
//! extents for layout. Files are written atomically.

use std::ops::Range;
use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::error::Result;
use crate::io::atomic::write_atomic;

/// Writes a finished SVG document to `path` atomically, with its symbols typeset
/// ([`typeset`]: `N_MV^Z` with sub- and superscripts).
pub(crate) fn write_svg(path: &Path, svg: &str) -> Result<()> {
    write_atomic(path, typeset(svg).as_bytes())
}

mod linear;
mod psd;
mod study;
mod time;
mod typeset;

pub use linear::{FrfSeries, ModeShape, plot_frf, plot_mode_shapes};
pub use psd::{
    FrequencyAxis, LINEAR_FMAX_HZ, PSD_DECADES, PsdPanel, plot_psd_overlay, plot_psd_panels,
    segments_above,
};
pub use study::{Bar, plot_histogram, plot_scatter, plot_tornado};
pub use time::{MAX_LINE_POINTS, plot_time_series, thin_envelope};
pub use typeset::typeset;

/// One line of a panel: a variant's index at each speed.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend label, e.g. the variant name `bars-12hz`.
    pub label: String,
    /// `(speed km/h, index)` points, in increasing speed.
    pub points: Vec<(f64, f64)>,
}

/// One panel of [`plot_comfort_vs_speed`]: a comfort position, one line per variant.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    /// Panel title, e.g. the position `centre`.
    pub title: String,
    /// Y-axis label, e.g. `N_MV (-)` or `a_wb rms (m/s²)`.
    pub y_label: String,
    /// One series per variant.
    pub series: Vec<Series>,
}

/// Line colours (Tableau 10), cycled.
const COLOURS: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

pub(crate) fn colour(i: usize) -> RGBColor {
    COLOURS[i % COLOURS.len()]
}

pub(crate) fn plot_err<E: std::fmt::Debug>(path: &Path) -> impl Fn(E) -> crate::Error + '_ {
    move |e| crate::Error::Plot {
        path: path.to_path_buf(),
        message: format!("{e:?}"),
    }
}

/// Draws `points` as a line of colour `c` with a legend entry `label` (a short line segment).
pub(crate) fn line_with_legend<'a, DB, X, Y>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<X, Y>>,
    label: &str,
    points: Vec<(X::ValueType, Y::ValueType)>,
    c: RGBColor,
) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>>
where
    DB: DrawingBackend + 'a,
    X: Ranged,
    Y: Ranged,
    X::ValueType: Clone + 'static,
    Y::ValueType: Clone + 'static,
{
    chart
        .draw_series(LineSeries::new(points, c.stroke_width(2)))?
        .label(label)
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)));
    Ok(())
}

/// The legend box every plot uses, at `position`; `font` sets a smaller label font.
pub(crate) fn legend_box<'a, DB, CT>(
    chart: &mut ChartContext<'a, DB, CT>,
    position: SeriesLabelPosition,
    font: Option<u32>,
) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>>
where
    DB: DrawingBackend + 'a,
    CT: CoordTranslate,
{
    let mut labels = chart.configure_series_labels();
    labels
        .position(position)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK);
    if let Some(size) = font {
        labels.label_font(("sans-serif", size));
    }
    labels.draw()
}

/// Sizes (px) of a log–log frequency chart: caption font, margin, label areas, tick-label and
/// axis-description fonts.
#[derive(Debug, Clone, Copy)]
pub(crate) struct LogLogStyle {
    pub caption: u32,
    pub margin: u32,
    pub x_area: u32,
    pub y_area: u32,
    pub labels: u32,
    pub desc: u32,
}

/// The style of a full-size frequency plot.
pub(crate) const FULL_SIZE: LogLogStyle = LogLogStyle {
    caption: 20,
    margin: 16,
    x_area: 45,
    y_area: 80,
    labels: 13,
    desc: 15,
};

/// A chart with both axes logarithmic.
pub(crate) type LogLogChart<'a, DB> =
    ChartContext<'a, DB, Cartesian2d<LogCoord<f64>, LogCoord<f64>>>;

/// The log–log chart every frequency plot draws on: frequency `x` (Hz) and `y` on log axes,
/// `y_desc` the y axis, the light grid, plain x ticks and `1e-3`-style y ticks.
pub(crate) fn log_log_chart<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    caption: &str,
    style: LogLogStyle,
    (x, y): (Range<f64>, Range<f64>),
    y_desc: &str,
) -> std::result::Result<LogLogChart<'a, DB>, DrawingAreaErrorKind<DB::ErrorType>> {
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", style.caption))
        .margin(style.margin)
        .x_label_area_size(style.x_area)
        .y_label_area_size(style.y_area)
        .build_cartesian_2d(x.log_scale(), y.log_scale())?;
    chart
        .configure_mesh()
        .x_desc("frequency (Hz)")
        .y_desc(y_desc)
        .x_label_formatter(&|v| format!("{v}"))
        .y_label_formatter(&|v| format!("{v:.0e}"))
        .label_style(("sans-serif", style.labels))
        .axis_desc_style(("sans-serif", style.desc))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    Ok(chart)
}

/// The points `(f, v)` with both finite and positive (drawable on log–log axes).
pub(crate) fn positive(f: &[f64], v: &[f64]) -> Vec<(f64, f64)> {
    f.iter()
        .zip(v)
        .map(|(&a, &b)| (a, b))
        .filter(|&(a, b)| a.is_finite() && b.is_finite() && a > 0.0 && b > 0.0)
        .collect()
}

/// The error of a plot with no drawable data (`what` says which).
pub(crate) fn nothing(path: &Path, what: &str) -> crate::Error {
    crate::Error::Plot {
        path: path.to_path_buf(),
        message: format!("nothing to plot ({what})"),
    }
}

/// Range `[lo, hi]` of finite values, padded by 5 % (or ±0.5 around a single value).
pub(crate) fn linear_range(
    values: impl Iterator<Item = f64>,
    include_zero: bool,
) -> Option<Range<f64>> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if lo > hi {
        return None;
    }
    if include_zero {
        lo = lo.min(0.0);
    }
    let pad = if hi > lo {
        0.05 * (hi - lo)
    } else {
        0.5_f64.max(0.05 * hi.abs())
    };
    Some(if include_zero && lo == 0.0 {
        0.0..hi + pad
    } else {
        lo - pad..hi + pad
    })
}

/// Range `[lo, hi]` of the positive finite values, as they are (a log axis over exactly the
/// data, e.g. the frequencies computed).
pub(crate) fn data_range(values: impl Iterator<Item = f64>) -> Option<Range<f64>> {
    let (mut lo, mut hi) = (f64::INFINITY, 0.0_f64);
    for v in values.filter(|v| v.is_finite() && *v > 0.0) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    match lo.partial_cmp(&hi) {
        Some(std::cmp::Ordering::Less) => Some(lo..hi),
        Some(std::cmp::Ordering::Equal) => Some(lo / 2.0..hi * 2.0),
        _ => None,
    }
}

/// Range of positive finite values, extended to whole decades.
pub(crate) fn log_range(values: impl Iterator<Item = f64>) -> Option<Range<f64>> {
    let (mut lo, mut hi) = (f64::INFINITY, 0.0_f64);
    for v in values.filter(|v| v.is_finite() && *v > 0.0) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if lo > hi {
        return None;
    }
    let lo = 10f64.powf(lo.log10().floor());
    let mut hi = 10f64.powf(hi.log10().ceil());
    if hi <= lo {
        hi = lo * 10.0;
    }
    Some(lo..hi)
}

/// A comfort scale drawn behind the lines of a panel: each band's lower bound and word, in
/// increasing order (the last band is open above), e.g. [`EN12299_BANDS`].
///
/// [`EN12299_BANDS`]: crate::comfort::EN12299_BANDS
pub type Bands = [(f64, &'static str)];

/// Comfort index `N_MV^Z` against speed: one panel per position (in a grid of up to 3
/// columns), one line (with point markers) per variant, every panel on one y-scale (from 0 to
/// the largest value) with the EN 12299 bands marked (boundaries 1, 2, 4, 5 where in range,
/// each band's word at its right). `path` is written atomically.
pub fn plot_comfort_vs_speed(path: &Path, title: &str, panels: &[Panel]) -> Result<()> {
    let all = panels
        .iter()
        .flat_map(|p| p.series.iter().flat_map(|s| s.points.iter().map(|q| q.1)));
    let y = linear_range(all, true).unwrap_or(0.0..1.0);
    draw_panels(
        path,
        title,
        "speed (km/h)",
        panels,
        Some(y),
        &crate::comfort::EN12299_BANDS,
    )
}

/// Line panels (as [`plot_comfort_vs_speed`]) against any abscissa, named `x_label`, each
/// panel on its own y-scale and without bands (different quantities).
pub fn plot_panels(path: &Path, title: &str, x_label: &str, panels: &[Panel]) -> Result<()> {
    draw_panels(path, title, x_label, panels, None, &[])
}

/// The panels in a grid, on the y-range `y` (each its own when `None`), `bands` behind.
fn draw_panels(
    path: &Path,
    title: &str,
    x_label: &str,
    panels: &[Panel],
    y: Option<Range<f64>>,
    bands: &Bands,
) -> Result<()> {
    if panels.is_empty() {
        return Err(nothing(path, "no panels"));
    }
    let cols = panels.len().min(3);
    let rows = panels.len().div_ceil(cols);
    let (w, h) = (480 * cols as u32, 60 + 380 * rows as u32);
    let mut svg = String::new();
    {
        let err = plot_err(path);
        let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(&err)?;
        let root = root
            .titled(title, ("sans-serif", 24).into_font())
            .map_err(&err)?;
        let areas = root.split_evenly((rows, cols));
        for (panel, area) in panels.iter().zip(&areas) {
            draw_comfort_panel(area, panel, x_label, y.clone(), bands).map_err(&err)?;
        }
        root.present().map_err(&err)?;
    }
    write_svg(path, &svg)
}

/// The visible part `(lo, hi, word)` of each band within `y`.
pub(crate) fn visible_bands(bands: &Bands, y: &Range<f64>) -> Vec<(f64, f64, &'static str)> {
    bands
        .iter()
        .enumerate()
        .filter_map(|(k, &(lower, word))| {
            let upper = bands.get(k + 1).map_or(f64::INFINITY, |b| b.0);
            let (lo, hi) = (lower.max(y.start), upper.min(y.end));
            (lo < hi).then_some((lo, hi, word))
        })
        .collect()
}

fn draw_comfort_panel(
    area: &DrawingArea<SVGBackend<'_>, Shift>,
    panel: &Panel,
    x_label: &str,
    y: Option<Range<f64>>,
    bands: &Bands,
) -> std::result::Result<(), DrawingAreaErrorKind<std::io::Error>> {
    let points = || panel.series.iter().flat_map(|s| s.points.iter());
    let x = linear_range(points().map(|p| p.0), false).unwrap_or(0.0..1.0);
    let y = y.unwrap_or_else(|| linear_range(points().map(|p| p.1), true).unwrap_or(0.0..1.0));
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(x.clone(), y.clone())?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(&panel.y_label)
        .x_label_formatter(&|v| format!("{v:.0}"))
        .label_style(("sans-serif", 13))
        .axis_desc_style(("sans-serif", 15))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    let grey = RGBColor(120, 120, 120);
    for (k, (lo, hi, word)) in visible_bands(bands, &y).into_iter().enumerate() {
        if k % 2 == 1 {
            chart.draw_series(std::iter::once(Rectangle::new(
                [(x.start, lo), (x.end, hi)],
                RGBColor(120, 120, 120).mix(0.08).filled(),
            )))?;
        }
        if lo > y.start {
            chart.draw_series(DashedLineSeries::new(
                [(x.start, lo), (x.end, lo)],
                6,
                4,
                grey.stroke_width(1),
            ))?;
        }
        let font = ("sans-serif", 12)
            .into_font()
            .color(&grey)
            .pos(Pos::new(HPos::Right, VPos::Top));
        chart.draw_series(std::iter::once(Text::new(
            format!("{word} "),
            (x.end, hi - 0.01 * (y.end - y.start)),
            font,
        )))?;
    }
    for (i, s) in panel.series.iter().enumerate() {
        let c = colour(i);
        let pts: Vec<(f64, f64)> = s
            .points
            .iter()
            .copied()
            .filter(|p| p.0.is_finite() && p.1.is_finite())
            .collect();
        chart
            .draw_series(LineSeries::new(pts.clone(), c.stroke_width(2)))?
            .label(&s.label)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)));
        chart.draw_series(pts.into_iter().map(|p| Circle::new(p, 3, c.filled())))?;
    }
    if !panel.series.is_empty() {
        legend_box(&mut chart, SeriesLabelPosition::UpperLeft, None)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Axis ranges: padded linear range including zero; whole decades for log axes.
    #[test]
    fn ranges() {
        let r = linear_range([1.0, 3.0].into_iter(), true).unwrap();
        assert_eq!(r.start, 0.0);
        assert!((r.end - 3.15).abs() < 1e-12);
        let r = log_range([0.2, 0.0, 37.0, f64::NAN].into_iter()).unwrap();
        assert!((r.start - 0.1).abs() < 1e-15 && (r.end - 100.0).abs() < 1e-12);
        assert!(log_range([0.0, -1.0].into_iter()).is_none());
        assert_eq!(data_range([0.5, 80.0, 3.0].into_iter()), Some(0.5..80.0));
    }

    /// The EN 12299 bands visible on 0–1.8: very comfortable up to 1, comfortable above.
    #[test]
    fn bands_in_range() {
        let b = visible_bands(&crate::comfort::EN12299_BANDS, &(0.0..1.8));
        assert_eq!(
            b,
            vec![(0.0, 1.0, "very comfortable"), (1.0, 1.8, "comfortable")]
        );
        let b = visible_bands(&crate::comfort::EN12299_BANDS, &(0.0..6.0));
        assert_eq!(b.len(), 5);
        assert_eq!(b[4], (5.0, 6.0, "very uncomfortable"));
    }
}
