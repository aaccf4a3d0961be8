//! What a built model says about each target: the model's value of every measured quantity,
//! with the measured value and its σ (one row per weighted residual).
//!
//! Modes are the damped system modes of [`VehicleModel::modes`] (frequency `|λ|/2π`, damping
//! ratio `−Re λ/|λ|`). A mode named by class is the `order`-th (by frequency) of the modes whose
//! class label is `mode` (`carbody bending 1 (symmetric)`, `bar`, `bogie bounce`, … without the
//! bodies' suffixes `(front)`, `[1 of 2]`), or of the families `carbody symmetric` /
//! `carbody antisymmetric`: the modes dominated by the carbody whose carbody motion is closer to
//! symmetric (antisymmetric) about mid-length, as `[system_damping]` names them — what a sensor
//! at mid-length sees as the N-th symmetric mode. A mode named by shape is the one with the
//! largest MAC `|φ_mᴴ φ_a|²/((φ_mᴴφ_m)(φ_aᴴφ_a))` between the measured amplitudes and the
//! model's carbody displacement at the sensors.
//!
//! FRFs are accelerances `ä(response)/F(force)`, m/(N·s²), of a unit vertical point force on the
//! carbody ([`crate::linear::frf::force_response`]). A peak is the highest local maximum of
//! `|H|` on a log grid of [`PEAK_GRID_POINTS`] points over the band, refined by golden section.

use nalgebra::{Complex, DVector};

use super::targets::{ModeRef, Quantity, Target};
use crate::error::{Invalid, Result};
use crate::linear::frf::{force_response, log_grid, peaks};
use crate::linear::modes::SystemMode;
use crate::model::VehicleModel;

/// Grid points of a peak search: over a band of a factor 3 the spacing is 0.18 %, below the
/// half-power width `2ζ` of any mode damped more than 0.1 %; golden section then refines it.
pub const PEAK_GRID_POINTS: usize = 600;

/// One measured value and the model's.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Value {
    /// What it is: `frequency_hz`, `damping_ratio`, `peak_frequency_hz`, `peak_magnitude`,
    /// `ln_magnitude` (curve rows), `phase_deg` (curve rows).
    pub quantity: &'static str,
    /// The row's frequency for a curve row, Hz.
    pub at_hz: Option<f64>,
    /// Measured.
    pub measured: f64,
    /// The model's.
    pub model: f64,
    /// Standard deviation of the measurement.
    pub sigma: f64,
    /// `(model − measured)/σ`.
    pub residual: f64,
}

/// The model's side of one target.
#[derive(Debug, Clone, PartialEq)]
pub struct Measured {
    /// One row per residual.
    pub values: Vec<Value>,
    /// The model mode matched, for a modal target: its label and frequency.
    pub mode: Option<(String, f64)>,
    /// The MAC of the mode matched by shape.
    pub mac: Option<f64>,
}

fn value(
    quantity: &'static str,
    at_hz: Option<f64>,
    measured: f64,
    model: f64,
    sigma: f64,
) -> Value {
    Value {
        quantity,
        at_hz,
        measured,
        model,
        sigma,
        residual: (model - measured) / sigma,
    }
}

/// The carbody's vertical displacement of mode `m` at `x`.
fn displacement(model: &VehicleModel, m: &SystemMode, x: f64) -> Result<Complex<f64>> {
    let row = model.point_force_input(x, "x")?;
    Ok(row.iter().zip(m.shape.iter()).map(|(r, s)| s * *r).sum())
}

/// Whether the carbody motion of `m` is closer to symmetric than antisymmetric (21 points).
fn symmetric(model: &VehicleModel, m: &SystemMode) -> Result<bool> {
    let l = model.length_m();
    let (mut plus, mut minus) = (0.0, 0.0);
    for j in 0..=10 {
        let x = l * j as f64 / 20.0;
        let (a, b) = (displacement(model, m, x)?, displacement(model, m, l - x)?);
        plus += (a + b).norm_sqr();
        minus += (a - b).norm_sqr();
    }
    Ok(minus < plus)
}

/// The index of the mode `mode` names in `model`; `source` and `at` name the target.
fn find_mode(
    model: &VehicleModel,
    mode: &ModeRef,
    source: &str,
    at: &str,
) -> Result<(usize, Option<f64>)> {
    match mode {
        ModeRef::Class { label, order } => by_class(model, label, *order, source, at),
        ModeRef::Shape {
            sensors_m,
            shape,
            min_mac,
        } => by_shape(model, sensors_m, shape, *min_mac, source, at),
    }
}

/// The `order`-th mode of class (or family) `label`.
fn by_class(
    model: &VehicleModel,
    label: &str,
    order: usize,
    source: &str,
    at: &str,
) -> Result<(usize, Option<f64>)> {
    let modes = model.modes();
    let mut of_class = Vec::new();
    for (k, m) in modes.iter().enumerate() {
        let hit = match label {
            "carbody symmetric" => m.class.is_carbody() && symmetric(model, m)?,
            "carbody antisymmetric" => m.class.is_carbody() && !symmetric(model, m)?,
            _ => m.class.label() == *label,
        };
        if hit {
            of_class.push(k);
        }
    }
    if of_class.is_empty() {
        let mut labels: Vec<String> = Vec::new();
        for m in modes {
            let l = m.class.label();
            if !labels.contains(&l) {
                labels.push(l);
            }
        }
        return Err(Invalid::new(
            source,
            format!("{at}.mode"),
            format!("{label:?}"),
            format!(
                "names no mode of variant {}; its modes are: {} (or the families `carbody symmetric`, `carbody antisymmetric`)",
                model.variant(),
                labels.join(", ")
            ),
        )
        .into());
    }
    match of_class.get(order - 1) {
        Some(&k) => Ok((k, None)),
        None => Err(Invalid::new(
            source,
            format!("{at}.order"),
            order,
            format!(
                "variant {} has {} mode(s) labelled {label:?}",
                model.variant(),
                of_class.len()
            ),
        )
        .into()),
    }
}

/// The mode of largest MAC with `shape` at `sensors_m` (at least `min_mac`).
fn by_shape(
    model: &VehicleModel,
    sensors_m: &[f64],
    shape: &[f64],
    min_mac: f64,
    source: &str,
    at: &str,
) -> Result<(usize, Option<f64>)> {
    let modes = model.modes();
    for (k, &x) in sensors_m.iter().enumerate() {
        let l = model.length_m();
        if !(0.0..=l).contains(&x) {
            return Err(Invalid::new(
                source,
                format!("{at}.sensors_m[{k}]"),
                x,
                format!("must lie on the carbody, 0 <= x <= L = {l} m"),
            )
            .into());
        }
    }
    let a = DVector::from_iterator(shape.len(), shape.iter().map(|v| Complex::new(*v, 0.0)));
    let mut best = (0, -1.0);
    for (k, m) in modes.iter().enumerate() {
        let w: Vec<Complex<f64>> = sensors_m
            .iter()
            .map(|&x| displacement(model, m, x))
            .collect::<Result<_>>()?;
        let w = DVector::from_vec(w);
        let num = w.dotc(&a).norm_sqr();
        let den = w.dotc(&w).re * a.dotc(&a).re;
        let mac = if den > 0.0 { num / den } else { 0.0 };
        if mac > best.1 {
            best = (k, mac);
        }
    }
    if best.1 < min_mac {
        return Err(Invalid::new(
            source,
            format!("{at}.shape"),
            format!("best MAC {:.3}", best.1.max(0.0)),
            format!(
                "no mode of variant {} matches the shape to min_mac = {min_mac}",
                model.variant()
            ),
        )
        .into());
    }
    Ok((best.0, Some(best.1)))
}

fn accelerance(
    model: &VehicleModel,
    force_at_m: f64,
    response_at_m: f64,
    at: &str,
    source: &str,
) -> Result<impl Fn(f64) -> Complex<f64>> {
    fn on<T>(r: Result<T>, source: &str, field: String) -> Result<T> {
        r.map_err(|e| match e {
            crate::Error::Invalid(i) => {
                crate::Error::from(Invalid::new(source, field, i.value, i.rule))
            }
            o => o,
        })
    }
    let force = on(
        model.point_force_input(force_at_m, "force_at_m"),
        source,
        format!("{at}.force_at_m"),
    )?;
    let output = on(
        model.acceleration_output(response_at_m, "response_at_m"),
        source,
        format!("{at}.response_at_m"),
    )?;
    let sys = model.system().clone();
    Ok(move |f: f64| force_response(&sys, std::slice::from_ref(&output), &force, f)[0])
}

/// The model's side of `target` on `model` (built for the target's variant); `source` is the
/// targets file.
pub fn measure(model: &VehicleModel, target: &Target, source: &str) -> Result<Measured> {
    let at = target.field.as_str();
    match &target.quantity {
        Quantity::Frequency {
            mode,
            value_hz,
            sigma_hz,
        } => {
            let (k, mac) = find_mode(model, mode, source, at)?;
            let m = &model.modes()[k];
            Ok(Measured {
                values: vec![value(
                    "frequency_hz",
                    None,
                    *value_hz,
                    m.frequency_hz,
                    *sigma_hz,
                )],
                mode: Some((m.label.clone(), m.frequency_hz)),
                mac,
            })
        }
        Quantity::Damping {
            mode,
            value: v,
            sigma,
        } => {
            let (k, mac) = find_mode(model, mode, source, at)?;
            let m = &model.modes()[k];
            Ok(Measured {
                values: vec![value("damping_ratio", None, *v, m.damping_ratio, *sigma)],
                mode: Some((m.label.clone(), m.frequency_hz)),
                mac,
            })
        }
        Quantity::FrfPeak { .. } | Quantity::FrfCurve { .. } => frf(model, target, source),
    }
}

/// The model's side of an FRF target (peak or curve).
fn frf(model: &VehicleModel, target: &Target, source: &str) -> Result<Measured> {
    let at = target.field.as_str();
    let mut values = Vec::new();
    match &target.quantity {
        Quantity::FrfPeak {
            force_at_m,
            response_at_m,
            band_hz,
            frequency_hz,
            magnitude,
        } => {
            let h = accelerance(model, *force_at_m, *response_at_m, at, source)?;
            let grid = log_grid(band_hz[0], band_hz[1], PEAK_GRID_POINTS);
            let mags: Vec<f64> = grid.iter().map(|&f| h(f).norm()).collect();
            let found = peaks(&grid, &mags, |f| h(f).norm());
            let Some(p) = found
                .iter()
                .max_by(|a, b| a.magnitude.total_cmp(&b.magnitude))
            else {
                return Err(crate::Error::Numerical {
                    what: format!(
                        "{source}: {at}: the model's accelerance (variant {}) has no peak inside {}..{} Hz",
                        model.variant(),
                        band_hz[0],
                        band_hz[1]
                    ),
                });
            };
            let [f, sf] = *frequency_hz;
            let [m, sm] = *magnitude;
            values.push(value("peak_frequency_hz", None, f, p.frequency_hz, sf));
            values.push(value(
                "peak_magnitude",
                Some(p.frequency_hz),
                m,
                p.magnitude,
                sm,
            ));
        }
        Quantity::FrfCurve {
            force_at_m,
            response_at_m,
            curve,
            magnitude_relative_sigma: rel,
            phase_sigma_deg,
            ..
        } => {
            let h = accelerance(model, *force_at_m, *response_at_m, at, source)?;
            for (i, &f) in curve.frequency_hz.iter().enumerate() {
                let z = h(f);
                let measured = curve.magnitude[i].ln();
                values.push(value(
                    "ln_magnitude",
                    Some(f),
                    measured,
                    z.norm().ln(),
                    *rel,
                ));
                if let (Some(s), Some(p)) = (phase_sigma_deg, &curve.phase_deg) {
                    let model_deg = z.arg().to_degrees();
                    // The model's phase taken within ±180° of the measured one.
                    let d = (model_deg - p[i] + 180.0).rem_euclid(360.0) - 180.0;
                    values.push(value("phase_deg", Some(f), p[i], p[i] + d, *s));
                }
            }
        }
        Quantity::Frequency { .. } | Quantity::Damping { .. } => {}
    }
    Ok(Measured {
        values,
        mode: None,
        mac: None,
    })
}
