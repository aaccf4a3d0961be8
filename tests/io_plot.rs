//! SVG plots: written atomically, self-contained (text as SVG `<text>`, no font files), one
//! drawn line per series, titles and axis labels present. Set `RAILRIDE_KEEP_PLOTS=DIR` to keep
//! copies for viewing.

use std::path::Path;

use railride::io::plot::{
    FrequencyAxis, Panel, Series, plot_comfort_vs_speed, plot_psd_overlay, plot_psd_panels,
};

fn keep(path: &Path) {
    if let Some(dir) = std::env::var_os("RAILRIDE_KEEP_PLOTS") {
        std::fs::copy(path, Path::new(&dir).join(path.file_name().unwrap())).unwrap();
    }
}

/// Number of `<polyline` elements (plotters draws each line series as one).
fn polylines(svg: &str) -> usize {
    svg.matches("<polyline").count()
}

fn panels() -> Vec<Panel> {
    let speeds: Vec<f64> = (0..=10).map(|i| 100.0 + 20.0 * i as f64).collect();
    ["centre", "front-bogie", "rear-bogie"]
        .iter()
        .enumerate()
        .map(|(p, name)| Panel {
            title: name.to_string(),
            y_label: "N_MV (-)".into(),
            series: [("base", 1.0), ("bars-8hz", 0.8), ("bars-12hz", 0.6)]
                .iter()
                .map(|(label, g)| Series {
                    label: label.to_string(),
                    points: speeds
                        .iter()
                        .map(|&v| {
                            (
                                v,
                                g * (0.5 + 1.5 * (v / 300.0).powi(2)) * (1.0 - 0.2 * p as f64),
                            )
                        })
                        .collect(),
                })
                .collect(),
        })
        .collect()
}

/// Comfort against speed: three panels of three variants → nine lines; titles, position names,
/// variant labels and the speed axis label appear as text; no temporary file remains.
#[test]
fn comfort_vs_speed_svg() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("comfort.svg");
    plot_comfort_vs_speed(&path, "coach on ORE B176 low: N_MV vs speed", &panels()).unwrap();
    let svg = std::fs::read_to_string(&path).unwrap();
    assert!(svg.starts_with("<svg"), "{}", &svg[..80]);
    assert!(svg.trim_end().ends_with("</svg>"));
    assert_eq!(
        polylines(&svg) - legend_lines(&svg),
        9,
        "one line per variant and panel"
    );
    for text in [
        "N_MV vs speed",
        "centre",
        "front-bogie",
        "rear-bogie",
        "bars-12hz",
        "speed (km/h)",
        "N_MV (-)",
    ] {
        assert!(svg.contains(text), "missing text {text}");
    }
    assert!(svg.contains("<text"));
    assert!(!svg.contains("<image"), "no embedded raster");
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    keep(&path);
}

/// Legend sample lines are two-point polylines; data lines have more points.
fn legend_lines(svg: &str) -> usize {
    svg.split("<polyline")
        .skip(1)
        .filter(|s| {
            let pts = s
                .split("points=\"")
                .nth(1)
                .unwrap_or("")
                .split('"')
                .next()
                .unwrap_or("");
            pts.split_whitespace().count() <= 2
        })
        .count()
}

/// PSD overlay on log–log axes: one line per series, DC bin and zeros left out (they have no
/// logarithm), labels present.
#[test]
fn psd_overlay_svg() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("psd.svg");
    let f: Vec<f64> = (0..=800).map(|i| i as f64 * 0.1).collect();
    let series: Vec<(String, Vec<f64>, Vec<f64>)> = [("base", 9.0), ("bars-12hz", 12.5)]
        .iter()
        .map(|(label, fb)| {
            let psd = f
                .iter()
                .map(|&x| {
                    1e-3 / (1.0 + (x - 1.1).powi(2) / 0.04)
                        + 4e-4 / (1.0 + (x - fb).powi(2) / 0.25)
                        + 1e-7
                })
                .collect();
            (format!("centre, {label}"), f.clone(), psd)
        })
        .collect();
    plot_psd_overlay(
        &path,
        "centre: vertical acceleration PSD",
        &series,
        &FrequencyAxis::default(),
    )
    .unwrap();
    let svg = std::fs::read_to_string(&path).unwrap();
    assert_eq!(polylines(&svg) - legend_lines(&svg), 2);
    for text in ["centre, base", "centre, bars-12hz", "frequency (Hz)", "PSD"] {
        assert!(svg.contains(text), "missing text {text}");
    }
    keep(&path);
}

/// Nothing to draw, or an unwritable path, is an error, and no file is left.
#[test]
fn plot_errors() {
    let dir = tempfile::tempdir().unwrap();
    assert!(plot_comfort_vs_speed(&dir.path().join("a.svg"), "t", &[]).is_err());
    let zeros = vec![("z".to_string(), vec![0.0, 1.0], vec![0.0, 0.0])];
    assert!(
        plot_psd_overlay(
            &dir.path().join("b.svg"),
            "t",
            &zeros,
            &FrequencyAxis::default()
        )
        .is_err()
    );
    let e = plot_comfort_vs_speed(&dir.path().join("no/dir/c.svg"), "t", &panels()).unwrap_err();
    assert!(e.is_invalid_input(), "{e}");
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

/// The points of every data polyline (more than two points), in pixels.
fn data_lines(svg: &str) -> Vec<Vec<(f64, f64)>> {
    svg.split("<polyline")
        .skip(1)
        .filter_map(|s| {
            let pts = s.split("points=\"").nth(1)?.split('"').next()?;
            let v: Vec<(f64, f64)> = pts
                .split_whitespace()
                .filter_map(|p| {
                    let (x, y) = p.split_once(',')?;
                    Some((x.parse().ok()?, y.parse().ok()?))
                })
                .collect();
            (v.len() > 2).then_some(v)
        })
        .collect()
}

/// A PSD with a zero deeper than the plotted range (the wheelsets' geometric filter) is not
/// clamped: its line is cut into segments that end on the bottom axis, no two consecutive
/// points lie on that axis (no flat "noise floor"), and the frequency axis spans the data
/// (0.4–60 Hz here), not the decades around it.
#[test]
fn psd_below_the_range_stops_at_the_axis() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("dip.svg");
    let f: Vec<f64> = (4..=600).map(|i| i as f64 * 0.1).collect();
    // 1e-3 with a notch that falls to 1e-14 (far below the 7 plotted decades) twice.
    let psd: Vec<f64> = f
        .iter()
        .map(|&x: &f64| 1e-3 * ((x * std::f64::consts::PI / 20.0).sin().powi(2) + 1e-11))
        .collect();
    plot_psd_overlay(
        &path,
        "dip",
        &[("a".into(), f, psd)],
        &FrequencyAxis::default(),
    )
    .unwrap();
    let svg = std::fs::read_to_string(&path).unwrap();
    let lines = data_lines(&svg);
    assert!(lines.len() >= 3, "cut into segments: {}", lines.len());
    let bottom = lines
        .iter()
        .flatten()
        .map(|p| p.1)
        .fold(f64::NEG_INFINITY, f64::max);
    for l in &lines {
        for w in l.windows(2) {
            assert!(
                !(w[0].1 == bottom && w[1].1 == bottom),
                "a flat run along the bottom axis at {w:?}"
            );
        }
    }
    // The x tick labels: 1 and 10 inside; no 0.1 decade below the data nor 100 above it.
    assert!(svg.contains(">\n1\n<") || svg.contains(">1<"), "tick 1");
    assert!(
        !svg.contains("\n0.1\n") && !svg.contains("\n100\n"),
        "range beyond the data"
    );
    keep(&path);
}

/// `--linear`: the seed's Fig. 2 layout, 0–20 Hz on linear axes, each panel its own scale.
#[test]
fn psd_panels_linear_layout() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("linear.svg");
    let f: Vec<f64> = (0..=1000).map(|i| i as f64 * 0.1).collect();
    let raw: Vec<f64> = f
        .iter()
        .map(|&x| 1e-2 / (1.0 + (x - 8.0).powi(2)))
        .collect();
    let panels = vec![
        (
            "centre".to_string(),
            f.clone(),
            raw.clone(),
            raw.iter().map(|v| 0.5 * v).collect(),
        ),
        (
            "front-bogie".to_string(),
            f.clone(),
            raw.iter().map(|v| 10.0 * v).collect(),
            raw.clone(),
        ),
    ];
    let axis = FrequencyAxis {
        linear: true,
        ..Default::default()
    };
    plot_psd_panels(&path, "linear", &panels, &axis).unwrap();
    let svg = std::fs::read_to_string(&path).unwrap();
    assert!(
        svg.contains("\n20.0\n") || svg.contains("\n20\n"),
        "x axis to 20 Hz"
    );
    assert!(
        !svg.contains("\n30.0\n") && !svg.contains("\n30\n"),
        "no tick beyond 20 Hz"
    );
    assert_eq!(data_lines(&svg).len(), 4, "two lines per panel, none cut");
    keep(&path);
}

/// The comfort panels share one y-scale and show the EN 12299 bands; `N_MV^Z` is typeset
/// with a subscript and a superscript.
#[test]
fn comfort_panels_share_a_scale_with_the_bands() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bands.svg");
    let mut p = panels();
    for panel in &mut p {
        panel.y_label = "N_MV^Z (EN 12299, vertical)".into();
    }
    plot_comfort_vs_speed(&path, "mean comfort N_MV^Z against speed", &p).unwrap();
    let svg = std::fs::read_to_string(&path).unwrap();
    // The data reach 2.0 (base, centre, 300 km/h): the bands up to "medium" are marked.
    for word in ["very comfortable", "comfortable", "medium"] {
        assert!(svg.contains(&format!("{word} ")), "band {word}");
    }
    assert!(!svg.contains("uncomfortable"));
    // The same y tick labels in every panel: each tick value appears three times.
    let ticks = |v: &str| svg.matches(&format!("\n{v}\n")).count();
    assert_eq!(ticks("1.0"), 3, "shared y-scale");
    assert_eq!(ticks("2.0"), 3, "shared y-scale");
    assert!(svg.contains("N<tspan dy=\"0.267em\" font-size=\"75%\">MV</tspan>"));
    assert!(!svg.contains("N_MV^Z"), "every N_MV^Z typeset");
    keep(&path);
}
