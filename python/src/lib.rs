//! `railride._railride`: the compiled core of the Python package — a thin layer over
//! `railride::api`. No physics here: every number comes from the library the CLI uses.
//! Results cross into Python as the CLI's JSON documents (converted to dicts) plus numpy
//! arrays for signals, spectra and matrices; the package (`railride/__init__.py`) turns them
//! into result objects. Runs release the GIL. Errors name the Python argument: the library
//! names its fields (`speed_kmh`), and where a Python argument is named otherwise (`fs`,
//! `speeds`) the binding renames the field, as the CLI renames fields to its flags.

use std::path::PathBuf;

use numpy::{AllowTypeChange, PyArray1, PyArrayLike1, PyArrayMethods};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyList, PyString};
use railride::api;
use railride::api::{
    Axis, IntegratorKind, Method, RecordOptions, RunOptions, STANDARD_GRAVITY_M_S2, TimeSource,
    parse_speeds,
};
use serde_json::Value;

/// Invalid input → `ValueError` with the CLI's message (naming the field, which is the keyword
/// argument, where the CLI names its flag); anything else → `RuntimeError`.
/// Parameter settings from `[(path, value)]`.
fn settings(params: Option<Vec<(String, f64)>>) -> Vec<api::Setting> {
    params
        .into_iter()
        .flatten()
        .map(|(p, v)| api::Setting::new(p, v))
        .collect()
}

fn py_err(e: api::Error) -> PyErr {
    if e.is_invalid_input() {
        PyValueError::new_err(e.to_string())
    } else {
        PyRuntimeError::new_err(e.to_string())
    }
}

/// As [`py_err`], the library's field names renamed to the Python arguments (`from`, `to`).
fn py_err_as(mut e: api::Error, renames: &[(&str, &str)]) -> PyErr {
    if let Some(i) = e.invalid_mut()
        && let Some((_, to)) = renames.iter().find(|(from, _)| *from == i.field)
    {
        i.field = (*to).to_string();
    }
    py_err(e)
}

fn invalid(field: &str, value: impl std::fmt::Display, rule: &str) -> PyErr {
    py_err(api::Invalid::option(field, value, rule).into())
}

/// A JSON value as Python objects (dict, list, float, int, str, bool, None).
fn to_py<'py>(py: Python<'py>, v: &Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => PyBool::new(py, *b).to_owned().into_any(),
        Value::Number(n) => {
            if let Some(i) = n.as_i64() {
                i.into_pyobject(py)?.into_any()
            } else if let Some(u) = n.as_u64() {
                u.into_pyobject(py)?.into_any()
            } else {
                PyFloat::new(py, n.as_f64().unwrap_or(f64::NAN)).into_any()
            }
        }
        Value::String(s) => PyString::new(py, s).into_any(),
        Value::Array(a) => {
            let list = PyList::empty(py);
            for x in a {
                list.append(to_py(py, x)?)?;
            }
            list.into_any()
        }
        Value::Object(m) => {
            let d = PyDict::new(py);
            for (k, x) in m {
                d.set_item(k, to_py(py, x)?)?;
            }
            d.into_any()
        }
    })
}

fn json_of<T: serde::Serialize>(py: Python<'_>, value: &T) -> PyResult<Py<PyAny>> {
    let v = serde_json::to_value(value).map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    Ok(to_py(py, &v)?.unbind())
}

fn array(py: Python<'_>, v: Vec<f64>) -> Py<PyAny> {
    PyArray1::from_vec(py, v).into_any().unbind()
}

/// A row-major matrix as a 2-D numpy array.
fn matrix(py: Python<'_>, m: api::Matrix) -> PyResult<Py<PyAny>> {
    let (r, c) = (m.rows, m.cols);
    Ok(PyArray1::from_vec(py, m.data)
        .reshape([r, c])?
        .into_any()
        .unbind())
}

/// A vehicle: one variant of a vehicle file, built once (modes, system matrices).
#[pyclass(module = "railride._railride", frozen)]
struct Vehicle {
    inner: api::Vehicle,
}

#[pymethods]
impl Vehicle {
    /// Vehicle(path, variant=None, params=None): loads a vehicle file (`vehicles/*.toml`) with
    /// a variant (None or "base": the base vehicle) and parameter settings [(path, value)].
    #[new]
    #[pyo3(signature = (path, variant=None, params=None))]
    fn new(
        py: Python<'_>,
        path: PathBuf,
        variant: Option<String>,
        params: Option<Vec<(String, f64)>>,
    ) -> PyResult<Self> {
        let settings = settings(params);
        let inner = py
            .detach(|| api::Vehicle::load_set(&path, variant.as_deref(), &settings))
            .map_err(py_err)?;
        Ok(Vehicle { inner })
    }

    /// Every numeric parameter: [(path, value, unit)].
    fn parameters(&self) -> PyResult<Vec<(String, f64, String)>> {
        let list = self.inner.parameters().map_err(py_err)?;
        Ok(list
            .into_iter()
            .map(|p| (p.path, p.value, p.unit.to_string()))
            .collect())
    }

    /// Vehicle.from_toml(text, name="vehicle.toml", variant=None): a vehicle from file text.
    #[staticmethod]
    #[pyo3(signature = (text, name="vehicle.toml".to_string(), variant=None, params=None))]
    fn from_toml(
        py: Python<'_>,
        text: String,
        name: String,
        variant: Option<String>,
        params: Option<Vec<(String, f64)>>,
    ) -> PyResult<Self> {
        let settings = settings(params);
        let inner = py
            .detach(|| {
                let name = std::path::Path::new(&name);
                api::Vehicle::from_toml_set(text, name, variant.as_deref(), &settings)
            })
            .map_err(py_err)?;
        Ok(Vehicle { inner })
    }

    /// The same file with another variant.
    #[pyo3(signature = (variant=None))]
    fn with_variant(&self, py: Python<'_>, variant: Option<String>) -> PyResult<Self> {
        let inner = py
            .detach(|| self.inner.with_variant(variant.as_deref()))
            .map_err(py_err)?;
        Ok(Vehicle { inner })
    }

    /// File stem, e.g. "coach".
    #[getter]
    fn name(&self) -> String {
        self.inner.model().name().to_string()
    }

    /// Variant name ("base" when none).
    #[getter]
    fn variant(&self) -> String {
        self.inner.model().variant().to_string()
    }

    /// The variants the file defines (not including "base").
    #[getter]
    fn variants(&self) -> Vec<String> {
        self.inner.variants().to_vec()
    }

    /// First symmetric bending frequency of the carbody in the coupled vehicle, Hz (None for a
    /// rigid carbody).
    #[getter]
    fn first_bending_hz(&self) -> Option<f64> {
        self.inner.first_bending_hz()
    }

    /// The variants a plain sweep compares (the file's `sweep_variants`).
    #[getter]
    fn sweep_variants(&self) -> PyResult<Vec<String>> {
        self.inner.sweep_variants().map_err(py_err)
    }

    /// Carbody length, m.
    #[getter]
    fn length_m(&self) -> f64 {
        self.inner.model().length_m()
    }

    /// The comfort positions: (name, x_m).
    #[getter]
    fn positions(&self) -> Vec<(String, f64)> {
        self.inner
            .model()
            .positions()
            .iter()
            .map(|p| (p.name.clone(), p.x_m))
            .collect()
    }

    /// Bar anchor sections, m (empty without bars).
    #[getter]
    fn bar_anchors_m(&self) -> Vec<f64> {
        self.inner.bar_anchors_m()
    }

    /// Carbody support positions (bogie pivots or ground springs), m.
    #[getter]
    fn supports_m(&self) -> Vec<f64> {
        self.inner.supports_m()
    }

    /// The system modes as `railride modes --json` lists them: dicts with `frequency_hz`,
    /// `damping_ratio`, `label` (and `share`, the label's share of kinetic energy).
    fn modes(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let modes: Vec<Value> = self
            .inner
            .modes()
            .iter()
            .map(|m| {
                serde_json::json!({"frequency_hz": m.frequency_hz, "damping_ratio": m.damping_ratio, "label": m.label, "share": m.share})
            })
            .collect();
        Ok(to_py(py, &Value::Array(modes))?.unbind())
    }

    /// mode_shape(index, x_m) -> the carbody's vertical displacement in mode `index` at `x_m`.
    fn mode_shape(
        &self,
        py: Python<'_>,
        index: usize,
        x_m: PyArrayLike1<'_, f64, AllowTypeChange>,
    ) -> PyResult<Py<PyAny>> {
        let xs: Vec<f64> = x_m.as_array().iter().copied().collect();
        let w = self
            .inner
            .mode_shape(index, &xs)
            .map_err(|e| py_err_as(e, &[("mode", "index")]))?;
        Ok(array(py, w))
    }

    /// frf(response_at_m, force_at_m=None, speed_kmh=None, fmin_hz=0.5, fmax_hz=80.0,
    /// points=2000): the dict of `railride frf --json` with numpy arrays.
    #[pyo3(signature = (response_at_m, force_at_m=None, speed_kmh=None, fmin_hz=0.5, fmax_hz=80.0, points=2000))]
    #[allow(clippy::too_many_arguments)]
    fn frf(
        &self,
        py: Python<'_>,
        response_at_m: f64,
        force_at_m: Option<f64>,
        speed_kmh: Option<f64>,
        fmin_hz: f64,
        fmax_hz: f64,
        points: usize,
    ) -> PyResult<Py<PyAny>> {
        let input = match (force_at_m, speed_kmh) {
            (Some(x), None) => api::FrfInput::Force { at_m: x },
            (None, Some(v)) => api::FrfInput::Track { speed_kmh: v },
            _ => {
                return Err(invalid(
                    "force_at_m/speed_kmh",
                    "both or none",
                    "give force_at_m (accelerance) or speed_kmh (track input), not both",
                ));
            }
        };
        let options = api::FrfOptions {
            response_at_m,
            input,
            fmin_hz,
            fmax_hz,
            points,
        };
        let r = py
            .detach(|| api::frf(&self.inner, &options))
            .map_err(py_err)?;
        let d = json_of(py, &r)?;
        let dict = d.bind(py).cast::<PyDict>()?.clone();
        dict.set_item("frequency_hz", array(py, r.frequency_hz))?;
        dict.set_item("magnitude", array(py, r.magnitude))?;
        dict.set_item("phase_deg", array(py, r.phase_deg))?;
        Ok(d)
    }

    /// matrices() -> dict of the system matrices (2-D numpy arrays) and their names.
    fn matrices(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let m = api::matrices(&self.inner);
        let d = PyDict::new(py);
        for (k, v) in [
            ("M", m.mass),
            ("C", m.damping),
            ("K_h", m.hysteretic),
            ("C_h", m.hysteretic_viscous),
            ("K", m.stiffness),
            ("E_d", m.track_displacement),
            ("E_v", m.track_velocity),
            ("C_z", m.internal_damping),
            ("K_zz", m.internal_stiffness),
            ("K_qz", m.internal_coupling),
            ("E_zd", m.internal_track_displacement),
        ] {
            d.set_item(k, matrix(py, v)?)?;
        }
        d.set_item("coordinates", m.coordinates)?;
        d.set_item("internal_states", m.internal_states)?;
        d.set_item("wheelset_offsets_m", array(py, m.wheelset_offsets_m))?;
        Ok(d.into_any().unbind())
    }

    /// state_space(outputs=None) -> dict with A, B, C, D (2-D numpy arrays) and the names of
    /// states, inputs and outputs.
    #[pyo3(signature = (outputs=None))]
    fn state_space(&self, py: Python<'_>, outputs: Option<Vec<String>>) -> PyResult<Py<PyAny>> {
        let m = py
            .detach(|| api::state_space(&self.inner, outputs.as_deref()))
            .map_err(py_err)?;
        let d = PyDict::new(py);
        d.set_item("A", matrix(py, m.a)?)?;
        d.set_item("B", matrix(py, m.b)?)?;
        d.set_item("C", matrix(py, m.c)?)?;
        d.set_item("D", matrix(py, m.d)?)?;
        d.set_item("states", m.states)?;
        d.set_item("inputs", m.inputs)?;
        d.set_item("outputs", m.outputs)?;
        d.set_item("output_units", m.output_units)?;
        d.set_item("wheelset_offsets_m", array(py, m.wheelset_offsets_m))?;
        Ok(d.into_any().unbind())
    }

    /// rest_state(eta_m, etad_m_s) -> the state at rest on constant elevations.
    fn rest_state(
        &self,
        py: Python<'_>,
        eta_m: Vec<f64>,
        etad_m_s: Vec<f64>,
    ) -> PyResult<Py<PyAny>> {
        let x = api::rest_state(&self.inner, &eta_m, &etad_m_s).map_err(py_err)?;
        Ok(array(py, x))
    }

    fn __repr__(&self) -> String {
        format!("Vehicle({:?}, variant={:?})", self.name(), self.variant())
    }
}

/// A track: a PSD with its wavelength band (or a measured profile) and defects.
#[pyclass(module = "railride._railride", frozen)]
struct Track {
    inner: api::Track,
}

#[pymethods]
impl Track {
    /// Track(path): loads a track file (`tracks/*.toml`).
    #[new]
    fn new(path: PathBuf) -> PyResult<Self> {
        Ok(Track {
            inner: api::Track::load(&path).map_err(py_err)?,
        })
    }

    /// Track.from_toml(text, name="track.toml"): a track from file text.
    #[staticmethod]
    #[pyo3(signature = (text, name="track.toml".to_string()))]
    fn from_toml(text: String, name: String) -> PyResult<Self> {
        Ok(Track {
            inner: api::Track::from_toml(&text, std::path::Path::new(&name)).map_err(py_err)?,
        })
    }

    /// File stem, e.g. "ore-b176-low".
    #[getter]
    fn name(&self) -> String {
        self.inner.model().name().to_string()
    }

    /// profile(length_m, seed=1, spacing_m=None) -> (x_m, z_m): the synthesised profile's
    /// nodes from 0 to length_m (the rows of `railride track --csv`), numpy arrays in m.
    #[pyo3(signature = (length_m, seed=1, spacing_m=None))]
    fn profile(
        &self,
        py: Python<'_>,
        length_m: f64,
        seed: u64,
        spacing_m: Option<f64>,
    ) -> PyResult<(Py<PyAny>, Py<PyAny>)> {
        let p = py
            .detach(|| api::track_profile(&self.inner, length_m, seed, spacing_m))
            .map_err(py_err)?;
        Ok((array(py, p.x_m), array(py, p.z_m)))
    }

    fn __repr__(&self) -> String {
        format!("Track({:?})", self.name())
    }
}

fn integrator(name: &str, alpha: f64) -> PyResult<IntegratorKind> {
    match name {
        "exact" => Ok(IntegratorKind::Exact),
        "newmark" => Ok(IntegratorKind::Newmark { alpha }),
        other => Err(invalid(
            "integrator",
            other,
            "must be one of: exact, newmark",
        )),
    }
}

/// _simulate(...) -> (result dict, t array, {channel: array}).
#[pyfunction]
#[pyo3(signature = (vehicle, track, speed_kmh, duration_s=300.0, seed=1, sample_rate_hz=1000.0, channels=None, integrator_name="exact".to_string(), hht_alpha=0.0, settle_s=None))]
#[allow(clippy::too_many_arguments)]
fn _simulate(
    py: Python<'_>,
    vehicle: &Vehicle,
    track: &Track,
    speed_kmh: f64,
    duration_s: f64,
    seed: u64,
    sample_rate_hz: f64,
    channels: Option<Vec<String>>,
    integrator_name: String,
    hht_alpha: f64,
    settle_s: Option<f64>,
) -> PyResult<(Py<PyAny>, Py<PyAny>, Py<PyAny>)> {
    let options = RunOptions {
        speed_kmh,
        duration_s,
        sample_rate_hz,
        seed,
        integrator: integrator(&integrator_name, hht_alpha)?,
        settle_s,
    };
    let sim = py
        .detach(|| api::simulate(&vehicle.inner, &track.inner, &options, channels.as_deref()))
        .map_err(py_err)?;
    let result = json_of(py, &sim.result)?;
    let t = array(py, sim.t_s);
    let d = PyDict::new(py);
    for (name, values) in sim.channels {
        d.set_item(name, array(py, values))?;
    }
    Ok((result, t, d.into_any().unbind()))
}

/// _spectrum(...) -> (result dict, {position: {frequency_hz, psd, psd_wb}}).
#[pyfunction]
#[pyo3(signature = (vehicle, track, speed_kmh, linearise = false))]
fn _spectrum(
    py: Python<'_>,
    vehicle: &Vehicle,
    track: &Track,
    speed_kmh: f64,
    linearise: bool,
) -> PyResult<(Py<PyAny>, Py<PyAny>)> {
    let r = py
        .detach(|| api::spectrum_with(&vehicle.inner, &track.inner, speed_kmh, linearise))
        .map_err(py_err)?;
    let result = json_of(py, &r)?;
    let d = PyDict::new(py);
    for s in r.spectra {
        let e = PyDict::new(py);
        e.set_item("frequency_hz", array(py, s.frequency_hz))?;
        e.set_item("psd", array(py, s.psd))?;
        e.set_item("psd_wb", array(py, s.psd_wb))?;
        d.set_item(s.position, e)?;
    }
    Ok((result, d.into_any().unbind()))
}

/// The sweep's speed fields are its `speeds` argument.
const SPEEDS: &[(&str, &str)] = &[("speeds_kmh", "speeds"), ("speed_kmh", "speeds")];

/// Speeds from `A:B:STEP` text or a sequence of km/h.
fn speeds_of(speeds: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    if let Ok(text) = speeds.extract::<String>() {
        parse_speeds(&text).map_err(|e| py_err_as(e, SPEEDS))
    } else {
        Ok(speeds.extract::<Vec<f64>>()?)
    }
}

/// _sweep(...) -> the dict of `railride sweep --output`.
#[pyfunction]
#[pyo3(signature = (vehicle, track, speeds, variants="default".to_string(), seeds=1, seed=1, method="time".to_string(), duration_s=300.0, sample_rate_hz=1000.0, jobs=None))]
#[allow(clippy::too_many_arguments)]
fn _sweep(
    py: Python<'_>,
    vehicle: &Vehicle,
    track: &Track,
    speeds: &Bound<'_, PyAny>,
    variants: String,
    seeds: u64,
    seed: u64,
    method: String,
    duration_s: f64,
    sample_rate_hz: f64,
    jobs: Option<usize>,
) -> PyResult<Py<PyAny>> {
    let speeds_kmh = speeds_of(speeds)?;
    if seeds == 0 {
        return Err(invalid("seeds", 0, "must be ≥ 1"));
    }
    let options = api::SweepOptions {
        speeds_kmh,
        variants,
        seeds: (0..seeds).map(|i| seed + i).collect(),
        method: Method::parse(&method).map_err(py_err)?,
        duration_s,
        sample_rate_hz,
        jobs,
    };
    let out = py
        .detach(|| api::sweep(&vehicle.inner, &track.inner, &options))
        .map_err(|e| py_err_as(e, SPEEDS))?;
    json_of(py, &out)
}

/// _study(...) -> the dict of `railride study --output`.
#[pyfunction]
#[pyo3(signature = (vehicle, track, speeds, variants, grid, sampled, samples, design, sobol, seed, log, method, seeds, duration_s, sample_rate_hz, jobs))]
#[allow(clippy::too_many_arguments)]
fn _study(
    py: Python<'_>,
    vehicle: &Vehicle,
    track: &Track,
    speeds: &Bound<'_, PyAny>,
    variants: String,
    grid: Vec<String>,
    sampled: Vec<String>,
    samples: usize,
    design: String,
    sobol: bool,
    seed: u64,
    log: bool,
    method: String,
    seeds: u64,
    duration_s: f64,
    sample_rate_hz: f64,
    jobs: Option<usize>,
) -> PyResult<Py<PyAny>> {
    let names = [("param", "params"), ("sample", "samples"), ("samples", "n")];
    let options = api::StudyOptions {
        variants,
        speeds_kmh: speeds_of(speeds)?,
        method: Method::parse(&method).map_err(py_err)?,
        seeds: (0..seeds).map(|i| seed + i).collect(),
        duration_s,
        sample_rate_hz,
        grid: grid
            .iter()
            .map(|g| api::GridParam::parse(g, log, "param"))
            .collect::<Result<_, _>>()
            .map_err(|e| py_err_as(e, &names))?,
        sampled: sampled
            .iter()
            .map(|g| api::SampledParam::parse(g, "sample"))
            .collect::<Result<_, _>>()
            .map_err(|e| py_err_as(e, &names))?,
        samples,
        design: api::Design::parse(&design, "design").map_err(py_err)?,
        sobol,
        seed,
        settings: Vec::new(),
    };
    let out = py
        .detach(|| api::study(&vehicle.inner, &track.inner, options, jobs))
        .map_err(|e| py_err_as(e, &names))?;
    json_of(py, &out)
}

/// _identify(vehicle, targets, free, validate, output) -> the dict of `railride identify --json`.
#[pyfunction]
#[pyo3(signature = (vehicle, targets, free, validate=None, output=None))]
fn _identify(
    py: Python<'_>,
    vehicle: PathBuf,
    targets: PathBuf,
    free: Vec<String>,
    validate: Option<PathBuf>,
    output: Option<PathBuf>,
) -> PyResult<Py<PyAny>> {
    let report = py
        .detach(|| {
            api::identify(
                &vehicle,
                &targets,
                &free,
                validate.as_deref(),
                output.as_deref(),
            )
        })
        .map_err(py_err)?;
    json_of(py, &report)
}

fn axis(name: &str) -> PyResult<Axis> {
    Axis::parse(name, "axis").map_err(py_err)
}

/// _comfort(signals: [(name, array, axis)], fs) -> the record's comfort dict.
#[pyfunction]
fn _comfort(
    py: Python<'_>,
    signals: Vec<(String, PyArrayLike1<'_, f64, AllowTypeChange>, String)>,
    fs: f64,
) -> PyResult<Py<PyAny>> {
    let data: Vec<(String, Vec<f64>, Axis)> = signals
        .iter()
        .map(|(n, a, ax)| Ok((n.clone(), a.as_array().iter().copied().collect(), axis(ax)?)))
        .collect::<PyResult<_>>()?;
    let r = py
        .detach(|| {
            let refs: Vec<(&str, &[f64], Axis)> = data
                .iter()
                .map(|(n, a, ax)| (n.as_str(), a.as_slice(), *ax))
                .collect();
            api::comfort_signals(&refs, fs)
        })
        .map_err(|e| {
            // One argument per signal; the record-length rule names them all.
            let all = data
                .iter()
                .map(|d| d.0.as_str())
                .collect::<Vec<_>>()
                .join(", ");
            py_err_as(e, &[("sample_rate_hz", "fs"), ("signal", &all)])
        })?;
    json_of(py, &r)
}

/// _comfort_file(path, ...) -> the dict of `railride comfort FILE --json`.
#[pyfunction]
#[pyo3(signature = (path, z=None, y=None, x=None, time=None, time_unit="s".to_string(), fs=None, unit="m/s2".to_string(), resample=false, topic=None))]
#[allow(clippy::too_many_arguments)]
fn _comfort_file(
    py: Python<'_>,
    path: PathBuf,
    z: Option<Vec<String>>,
    y: Option<String>,
    x: Option<String>,
    time: Option<String>,
    time_unit: String,
    fs: Option<f64>,
    unit: String,
    resample: bool,
    topic: Option<String>,
) -> PyResult<Py<PyAny>> {
    let seconds_per_unit = match time_unit.as_str() {
        "s" => 1.0,
        "ms" => 1e-3,
        other => return Err(invalid("time_unit", other, "must be s or ms")),
    };
    let m_s2_per_unit = match unit.as_str() {
        "m/s2" | "m/s^2" | "m/s²" => 1.0,
        "g" => STANDARD_GRAVITY_M_S2,
        other => return Err(invalid("unit", other, "must be m/s2 or g")),
    };
    let time = match (fs, time) {
        (Some(_), Some(t)) => {
            return Err(invalid(
                "time",
                t,
                "give a time column or a sample rate, not both",
            ));
        }
        (Some(fs), None) => TimeSource::SampleRate(fs),
        (None, t) => TimeSource::Column {
            name: t.unwrap_or_else(|| "t_s".into()),
            seconds_per_unit,
        },
    };
    let options = RecordOptions {
        time,
        z: z.unwrap_or_default(),
        y,
        x,
        m_s2_per_unit,
        resample,
        topic,
    };
    let r = py
        .detach(|| api::evaluate_file(&path, &options, &mut |_, _| Ok(())))
        .map_err(|e| py_err_as(e, &[("sample_rate_hz", "fs"), ("sample-rate", "fs")]))?;
    json_of(py, &r)
}

/// The compiled core of the `railride` package.
#[pymodule]
fn _railride(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Vehicle>()?;
    m.add_class::<Track>()?;
    m.add_function(wrap_pyfunction!(_simulate, m)?)?;
    m.add_function(wrap_pyfunction!(_spectrum, m)?)?;
    m.add_function(wrap_pyfunction!(_sweep, m)?)?;
    m.add_function(wrap_pyfunction!(_study, m)?)?;
    m.add_function(wrap_pyfunction!(_identify, m)?)?;
    m.add_function(wrap_pyfunction!(_comfort, m)?)?;
    m.add_function(wrap_pyfunction!(_comfort_file, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
