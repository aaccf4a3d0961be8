//! SVG plots: written atomically, self-contained (text as SVG `<text>`, no font files), one
//! drawn line per series, titles and axis labels present. Set `RAILRIDE_KEEP_PLOTS=DIR` to keep
//! copies for viewing.

use std::path::Path;

use railride::io::plot::{Panel, Series, plot_comfort_vs_speed, plot_psd_overlay};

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
    plot_psd_overlay(&path, "centre: vertical acceleration PSD", &series).unwrap();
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
    assert!(plot_psd_overlay(&dir.path().join("b.svg"), "t", &zeros).is_err());
    let e = plot_comfort_vs_speed(&dir.path().join("no/dir/c.svg"), "t", &panels()).unwrap_err();
    assert!(e.is_invalid_input(), "{e}");
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}
