//! Validation of one `[[target]]`: the fields its kind takes, its uncertainty, its mode or
//! FRF positions, and its curve file.

use std::path::Path;

use super::{KindSpec, ModeRef, Quantity, Target, TargetSpec};
use crate::error::{Invalid, Result};
use crate::identify::curve::MeasuredCurve;

fn positive(source: &str, field: String, v: f64) -> Result<f64> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(Invalid::new(source, field, v, "must be finite and > 0").into())
    }
}

/// The standard deviation from `sigma` (absolute) or `relative` (times |value|): exactly one.
fn sigma(
    source: &str,
    at: &str,
    (abs_name, abs): (&str, Option<f64>),
    (rel_name, rel): (&str, Option<f64>),
    value: f64,
) -> Result<f64> {
    match (abs, rel) {
        (Some(s), None) => positive(source, format!("{at}.{abs_name}"), s),
        (None, Some(r)) => {
            let r = positive(source, format!("{at}.{rel_name}"), r)?;
            let s = r * value.abs();
            positive(source, format!("{at}.{rel_name}"), s).map_err(|_| {
                Invalid::new(source, format!("{at}.{rel_name}"), r, "a relative uncertainty needs a non-zero value").into()
            })
        }
        (Some(_), Some(_)) => Err(Invalid::new(source, format!("{at}.{rel_name}"), "given with {abs_name}", format!("give either `{abs_name}` or `{rel_name}`, not both")).into()),
        (None, None) => Err(Invalid::new(source, format!("{at}.{abs_name}"), "missing", format!("every measured value needs its uncertainty: `{abs_name}` (standard deviation) or `{rel_name}` (fraction of the value)")).into()),
    }
}

fn required<T: Copy>(source: &str, at: &str, name: &str, v: Option<T>, what: &str) -> Result<T> {
    v.ok_or_else(|| {
        Invalid::new(
            source,
            format!("{at}.{name}"),
            "missing",
            format!("a {what} target needs `{name}`"),
        )
        .into()
    })
}

fn finite(source: &str, field: String, v: f64) -> Result<f64> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(Invalid::new(source, field, v, "must be finite").into())
    }
}

/// Refuses the fields of `t` that `kind` does not take.
fn only_fields(t: &TargetSpec, kind: KindSpec, source: &str, at: &str) -> Result<()> {
    let modal = matches!(kind, KindSpec::Frequency | KindSpec::Damping);
    let frf = matches!(kind, KindSpec::FrfPeak | KindSpec::FrfCurve);
    let fields: [(&str, bool, bool); 19] = [
        ("mode", t.mode.is_some(), modal),
        ("order", t.order.is_some(), modal),
        ("sensors_m", t.sensors_m.is_some(), modal),
        ("shape", t.shape.is_some(), modal),
        ("min_mac", t.min_mac.is_some(), modal),
        ("value", t.value.is_some(), modal),
        ("sigma", t.sigma.is_some(), modal),
        ("relative_sigma", t.relative_sigma.is_some(), modal),
        ("force_at_m", t.force_at_m.is_some(), frf),
        ("response_at_m", t.response_at_m.is_some(), frf),
        ("fmin_hz", t.fmin_hz.is_some(), frf),
        ("fmax_hz", t.fmax_hz.is_some(), frf),
        (
            "frequency_hz",
            t.frequency_hz.is_some(),
            kind == KindSpec::FrfPeak,
        ),
        (
            "frequency_sigma_hz",
            t.frequency_sigma_hz.is_some(),
            kind == KindSpec::FrfPeak,
        ),
        (
            "frequency_relative_sigma",
            t.frequency_relative_sigma.is_some(),
            kind == KindSpec::FrfPeak,
        ),
        (
            "magnitude",
            t.magnitude.is_some(),
            kind == KindSpec::FrfPeak,
        ),
        (
            "magnitude_sigma",
            t.magnitude_sigma.is_some(),
            kind == KindSpec::FrfPeak,
        ),
        (
            "magnitude_relative_sigma",
            t.magnitude_relative_sigma.is_some(),
            frf,
        ),
        (
            "file",
            t.file.is_some() || t.phase_sigma_deg.is_some(),
            kind == KindSpec::FrfCurve,
        ),
    ];
    for (name, given, allowed) in fields {
        if given && !allowed {
            let name = if name == "file" && t.file.is_none() {
                "phase_sigma_deg"
            } else {
                name
            };
            return Err(Invalid::new(
                source,
                format!("{at}.{name}"),
                "given",
                format!("is not a field of a `{}` target", kind_name(kind)),
            )
            .into());
        }
    }
    Ok(())
}

fn kind_name(k: KindSpec) -> &'static str {
    match k {
        KindSpec::Frequency => "frequency",
        KindSpec::Damping => "damping",
        KindSpec::FrfPeak => "frf_peak",
        KindSpec::FrfCurve => "frf_curve",
    }
}

fn mode_ref(t: &TargetSpec, source: &str, at: &str) -> Result<ModeRef> {
    match (&t.mode, &t.sensors_m, &t.shape) {
        (Some(label), None, None) => {
            if t.min_mac.is_some() {
                return Err(Invalid::new(source, format!("{at}.min_mac"), "given", "belongs to a mode named by its shape (sensors_m, shape)").into());
            }
            let order = t.order.unwrap_or(1);
            if order == 0 {
                return Err(Invalid::new(source, format!("{at}.order"), 0, "is 1-based: 1 is the lowest mode of the class").into());
            }
            Ok(ModeRef::Class {
                label: label.clone(),
                order,
            })
        }
        (None, Some(x), Some(w)) => {
            if t.order.is_some() {
                return Err(Invalid::new(source, format!("{at}.order"), "given", "belongs to a mode named by `mode`; a shape names its mode by the MAC").into());
            }
            if x.len() != w.len() || x.len() < 2 {
                return Err(Invalid::new(source, format!("{at}.shape"), format!("{} values at {} sensors", w.len(), x.len()), "needs one amplitude per sensor, at least 2 sensors").into());
            }
            for (k, v) in x.iter().enumerate() {
                finite(source, format!("{at}.sensors_m[{k}]"), *v)?;
            }
            for (k, v) in w.iter().enumerate() {
                finite(source, format!("{at}.shape[{k}]"), *v)?;
            }
            if w.iter().all(|v| *v == 0.0) {
                return Err(Invalid::new(source, format!("{at}.shape"), "all zero", "a mode shape must move somewhere").into());
            }
            let min_mac = t.min_mac.unwrap_or(0.8);
            if !(min_mac > 0.0 && min_mac <= 1.0) {
                return Err(Invalid::new(source, format!("{at}.min_mac"), min_mac, "must be a MAC, 0 < min_mac <= 1").into());
            }
            Ok(ModeRef::Shape {
                sensors_m: x.clone(),
                shape: w.clone(),
                min_mac,
            })
        }
        _ => Err(Invalid::new(
            source,
            format!("{at}.mode"),
            "missing or mixed",
            "name the mode either by `mode` (a class as `railride modes` labels it, or `carbody symmetric`/`carbody antisymmetric`) and `order`, or by `sensors_m` and `shape` (matched by the MAC)",
        )
        .into()),
    }
}

fn band(t: &TargetSpec, source: &str, at: &str) -> Result<Option<[f64; 2]>> {
    let (lo, hi) = railride_band();
    let check = |name: &str, v: f64| -> Result<f64> {
        if v.is_finite() && (lo..=hi).contains(&v) {
            Ok(v)
        } else {
            Err(Invalid::new(
                source,
                format!("{at}.{name}"),
                v,
                format!("must be a frequency in [{lo}, {hi:e}] Hz"),
            )
            .into())
        }
    };
    match (t.fmin_hz, t.fmax_hz) {
        (None, None) => Ok(None),
        (a, b) => {
            let a = check("fmin_hz", a.unwrap_or(lo))?;
            let b = check("fmax_hz", b.unwrap_or(hi))?;
            if a >= b {
                return Err(Invalid::new(
                    source,
                    format!("{at}.fmax_hz"),
                    b,
                    format!("must be above fmin_hz = {a}"),
                )
                .into());
            }
            Ok(Some([a, b]))
        }
    }
}

/// The frequencies a band may span, Hz (as `api::FREQUENCY_RANGE_HZ`, which sits above this
/// module).
fn railride_band() -> (f64, f64) {
    (1e-3, 1e5)
}

/// The target `t` at `target[i]` of `source`; curve files relative to `dir`.
pub(super) fn target(t: &TargetSpec, i: usize, source: &str, dir: &Path) -> Result<Target> {
    let at = format!("target[{i}]");
    let kind = t.kind.ok_or_else(|| {
        Invalid::new(
            source,
            format!("{at}.kind"),
            "missing",
            "must be frequency, damping, frf_peak or frf_curve",
        )
    })?;
    only_fields(t, kind, source, &at)?;
    if let Some(v) = &t.variant
        && v.trim().is_empty()
    {
        return Err(Invalid::new(
            source,
            format!("{at}.variant"),
            "\"\"",
            "must name a variant (or be left out for the base vehicle)",
        )
        .into());
    }
    let quantity = match kind {
        KindSpec::Frequency | KindSpec::Damping => modal(t, kind, source, &at)?,
        KindSpec::FrfPeak => peak(t, source, &at)?,
        KindSpec::FrfCurve => curve(t, source, &at, dir)?,
    };
    Ok(Target {
        name: t.name.clone().unwrap_or_else(|| at.clone()),
        field: at,
        variant: t.variant.clone().filter(|v| v != "base"),
        quantity,
    })
}

fn modal(t: &TargetSpec, kind: KindSpec, source: &str, at: &str) -> Result<Quantity> {
    let mode = mode_ref(t, source, at)?;
    let value = required(source, at, "value", t.value, kind_name(kind))?;
    let rel = ("relative_sigma", t.relative_sigma);
    if kind == KindSpec::Frequency {
        let value_hz = positive(source, format!("{at}.value"), value)?;
        let sigma_hz = sigma(source, at, ("sigma", t.sigma), rel, value_hz)?;
        return Ok(Quantity::Frequency {
            mode,
            value_hz,
            sigma_hz,
        });
    }
    if !(value.is_finite() && (0.0..1.0).contains(&value)) {
        return Err(Invalid::new(
            source,
            format!("{at}.value"),
            value,
            "must be a damping ratio, 0 <= value < 1 (0.01 is 1 %)",
        )
        .into());
    }
    let sigma = sigma(source, at, ("sigma", t.sigma), rel, value)?;
    Ok(Quantity::Damping { mode, value, sigma })
}

/// The force and response positions of an FRF target.
fn positions(t: &TargetSpec, source: &str, at: &str, what: &str) -> Result<(f64, f64)> {
    let f = required(source, at, "force_at_m", t.force_at_m, what)?;
    let r = required(source, at, "response_at_m", t.response_at_m, what)?;
    Ok((
        finite(source, format!("{at}.force_at_m"), f)?,
        finite(source, format!("{at}.response_at_m"), r)?,
    ))
}

fn peak(t: &TargetSpec, source: &str, at: &str) -> Result<Quantity> {
    let what = "frf_peak";
    let (force_at_m, response_at_m) = positions(t, source, at, what)?;
    let band_hz = band(t, source, at)?.ok_or_else(|| {
        Invalid::new(
            source,
            format!("{at}.fmin_hz"),
            "missing",
            "an frf_peak target needs the band fmin_hz..fmax_hz its peak is searched in",
        )
    })?;
    let f = required(source, at, "frequency_hz", t.frequency_hz, what)?;
    let f = positive(source, format!("{at}.frequency_hz"), f)?;
    if !(band_hz[0] < f && f < band_hz[1]) {
        return Err(Invalid::new(
            source,
            format!("{at}.frequency_hz"),
            f,
            format!(
                "must lie inside the band fmin_hz..fmax_hz = {}..{} Hz",
                band_hz[0], band_hz[1]
            ),
        )
        .into());
    }
    let sf = sigma(
        source,
        at,
        ("frequency_sigma_hz", t.frequency_sigma_hz),
        ("frequency_relative_sigma", t.frequency_relative_sigma),
        f,
    )?;
    let m = required(source, at, "magnitude", t.magnitude, what)?;
    let m = positive(source, format!("{at}.magnitude"), m)?;
    let sm = sigma(
        source,
        at,
        ("magnitude_sigma", t.magnitude_sigma),
        ("magnitude_relative_sigma", t.magnitude_relative_sigma),
        m,
    )?;
    Ok(Quantity::FrfPeak {
        force_at_m,
        response_at_m,
        band_hz,
        frequency_hz: [f, sf],
        magnitude: [m, sm],
    })
}

/// The rows of `curve` inside `[a, b]`.
fn keep_band(curve: &mut MeasuredCurve, [a, b]: [f64; 2]) {
    let keep: Vec<bool> = curve
        .frequency_hz
        .iter()
        .map(|f| (a..=b).contains(f))
        .collect();
    fn pick<T: Copy>(v: &[T], keep: &[bool]) -> Vec<T> {
        v.iter()
            .zip(keep)
            .filter(|(_, k)| **k)
            .map(|(v, _)| *v)
            .collect()
    }
    curve.magnitude = pick(&curve.magnitude, &keep);
    curve.phase_deg = curve.phase_deg.as_deref().map(|p| pick(p, &keep));
    curve.line = pick(&curve.line, &keep);
    curve.frequency_hz = pick(&curve.frequency_hz, &keep);
}

fn curve(t: &TargetSpec, source: &str, at: &str, dir: &Path) -> Result<Quantity> {
    let what = "frf_curve";
    let (force_at_m, response_at_m) = positions(t, source, at, what)?;
    let band = band(t, source, at)?;
    let file = t.file.clone().ok_or_else(|| {
        Invalid::new(
            source,
            format!("{at}.file"),
            "missing",
            "an frf_curve target needs `file`, a CSV frequency_hz,magnitude[,phase_deg]",
        )
    })?;
    let rel = required(
        source,
        at,
        "magnitude_relative_sigma",
        t.magnitude_relative_sigma,
        what,
    )?;
    let rel = positive(source, format!("{at}.magnitude_relative_sigma"), rel)?;
    let mut curve = MeasuredCurve::read(&dir.join(&file))?;
    if let Some(s) = t.phase_sigma_deg {
        positive(source, format!("{at}.phase_sigma_deg"), s)?;
        if curve.phase_deg.is_none() {
            return Err(Invalid::new(
                source,
                format!("{at}.phase_sigma_deg"),
                s,
                format!("the curve {file} has no phase column"),
            )
            .into());
        }
    }
    if let Some([a, b]) = band {
        keep_band(&mut curve, [a, b]);
        if curve.frequency_hz.is_empty() {
            return Err(Invalid::new(
                source,
                format!("{at}.fmin_hz"),
                a,
                format!("no row of {file} lies in fmin_hz..fmax_hz = {a}..{b} Hz"),
            )
            .into());
        }
    }
    Ok(Quantity::FrfCurve {
        force_at_m,
        response_at_m,
        file,
        curve,
        magnitude_relative_sigma: rel,
        phase_sigma_deg: t.phase_sigma_deg,
    })
}
