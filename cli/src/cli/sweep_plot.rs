//! `sweep --plot`: comfort against speed per variant (one panel per position), and the centre
//! Wb-weighted PSD per variant at one speed.

use std::path::Path;

use railride::Result;
use railride::io::plot::{FrequencyAxis, Panel, Series, plot_comfort_vs_speed, plot_psd_overlay};
use railride::sim::sweep::{Method, SweepOutput};
use railride::sim::trace::PositionSpectrum;

/// `N_MV^Z` (seed mean) against speed, one panel per position, one line per variant.
pub fn comfort_plot(path: &Path, result: &SweepOutput) -> Result<()> {
    let plan = &result.plan;
    let positions: Vec<String> = result
        .runs
        .first()
        .map(|r| r.positions.iter().map(|p| p.name.clone()).collect())
        .unwrap_or_default();
    let panels: Vec<Panel> = positions
        .iter()
        .map(|pos| Panel {
            title: pos.clone(),
            y_label: "N_MV^Z (EN 12299, vertical)".into(),
            series: plan
                .variants
                .iter()
                .map(|v| Series {
                    label: v.clone(),
                    points: result
                        .comparison
                        .iter()
                        .filter(|c| &c.variant == v && &c.position == pos)
                        .map(|c| (c.speed_kmh, c.n_mvz))
                        .collect(),
                })
                .collect(),
        })
        .collect();
    let method = match plan.method {
        Method::Time => "time domain",
        Method::Spectral => "spectral",
    };
    let title = format!(
        "{} on {}: mean comfort N_MV^Z against speed ({method})",
        plan.vehicle, plan.track
    );
    plot_comfort_vs_speed(path, &title, &panels)
}

/// The centre Wb-weighted acceleration PSD of each variant at `speed_kmh`, on `axis` (by
/// default log–log over the weighting band, 0.4–100 Hz, where the weighted PSD is defined;
/// values below the plotted range end their line at the axis, see [`plot_psd_overlay`]).
pub fn psd_plot(
    path: &Path,
    result: &SweepOutput,
    speed_kmh: f64,
    spectra: &[(String, PositionSpectrum)],
    axis: &FrequencyAxis,
) -> Result<()> {
    let (lo, hi) = railride::comfort::SPECTRAL_BAND_HZ;
    let series: Vec<(String, Vec<f64>, Vec<f64>)> = spectra
        .iter()
        .map(|(v, s)| {
            let (f, psd): (Vec<f64>, Vec<f64>) = s
                .frequency_hz
                .iter()
                .zip(&s.psd_wb)
                .filter(|(f, _)| axis.linear || (lo..=hi).contains(*f))
                .map(|(f, p)| (*f, *p))
                .unzip();
            (v.clone(), f, psd)
        })
        .collect();
    let title = format!(
        "{} on {} at {speed_kmh} km/h: Wb-weighted acceleration PSD at the centre",
        result.plan.vehicle, result.plan.track
    );
    plot_psd_overlay(path, &title, &series, axis)
}
