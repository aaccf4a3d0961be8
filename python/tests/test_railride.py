"""The Python package against the CLI: every result type's fields equal the CLI's --json for
the same inputs (exactly: both serialise the same f64 values; a JSON null is None or NaN), and
every JSON key is a field (so that a new CLI field cannot go missing silently, unless listed
here as left out, with the reason); runs release the GIL."""

import csv
import json
import math
import subprocess
import sys
import threading
import time
import tomllib
from pathlib import Path

import numpy as np
import pytest

import railride

from conftest import ROOT


@pytest.fixture(scope="module")
def coach(coach_path):
    return railride.Vehicle(coach_path)


@pytest.fixture(scope="module")
def track(track_path):
    return railride.Track(track_path)


def same(mine, doc):
    """A Python field against its JSON value: arrays by their lists, None/NaN for null."""
    if doc is None:
        return mine is None or (isinstance(mine, float) and math.isnan(mine))
    if isinstance(mine, np.ndarray):
        return mine.tolist() == doc
    if isinstance(mine, tuple):
        return list(mine) == doc
    if hasattr(mine, "keys"):
        return {k: mine[k] for k in mine} == doc
    return mine == doc


def check_fields(obj, doc, rename=None, left_out=()):
    """Every key of the JSON object `doc` is a field of `obj` (named `rename[key]` or `key`)
    with the same value, but the keys in `left_out`."""
    rename = rename or {}
    for key, value in doc.items():
        if key in left_out:
            continue
        name = rename.get(key, key)
        assert hasattr(obj, name), f"{type(obj).__name__} has no field {name} (JSON {key})"
        assert same(getattr(obj, name), value), (type(obj).__name__, key, getattr(obj, name), value)


def test_modes_equal_cli(cli, coach, coach_path):
    """Modes: frequency, damping ratio and label of every mode, and the first bending
    frequency, equal `railride modes --json`; the file's variants and sweep_variants."""
    for variant in (None, "bars-12hz"):
        v = coach if variant is None else railride.Vehicle(coach_path, variant=variant)
        args = ["modes", coach_path] + ([] if variant is None else ["--variant", variant])
        doc = cli.json(*args)
        m = v.modes()
        assert isinstance(m, railride.Modes) and isinstance(m.frequency_hz, np.ndarray)
        assert m.carbody_first_bending_hz == doc["carbody_first_bending_hz"] == v.first_bending_hz
        assert len(m) == len(doc["modes"])
        for mine, theirs in zip(m, doc["modes"]):
            check_fields(mine, theirs)
        df = m.to_pandas()
        assert df["frequency_hz"].tolist() == [x["frequency_hz"] for x in doc["modes"]]
        assert "Modes(" in repr(m) and "<table>" in m._repr_html_()
    with open(coach_path, "rb") as f:
        spec = tomllib.load(f)
    assert coach.variants == tuple(x["name"] for x in spec.get("variant", []))
    assert coach.sweep_variants == tuple(spec["sweep_variants"])
    assert coach.variant == "base" and coach.name == "coach"


def test_vehicle_from_toml_text(coach_path):
    """A vehicle from TOML text (no file) is the vehicle of the file."""
    text = Path(coach_path).read_text()
    v = railride.Vehicle.from_toml(text, name="coach.toml", variant="bars-12hz")
    assert v.first_bending_hz == railride.Vehicle(coach_path, "bars-12hz").first_bending_hz
    assert v.name == "coach" and isinstance(v.with_variant("rigid"), railride.Vehicle)


@pytest.mark.parametrize(
    "kw,args",
    [
        ({"force_at_m": 13.0}, ["--force-at", "13"]),
        ({"speed_kmh": 250.0}, ["--speed", "250"]),
    ],
)
def test_frf_equals_cli(cli, coach_path, kw, args):
    """FrequencyResponse: every point, the peaks and the other fields equal `railride frf
    --json` (peaks as two arrays)."""
    v = railride.Vehicle(coach_path, "bars-12hz")
    r = v.frf(13.0, fmin_hz=1.0, fmax_hz=40.0, points=300, **kw)
    doc = cli.json("frf", coach_path, "--variant", "bars-12hz", "--response-at", "13",
                   "--fmin", "1", "--fmax", "40", "--points", "300", *args)
    check_fields(r, doc, left_out=("peaks",))
    assert r.peak_frequency_hz.tolist() == [p["frequency_hz"] for p in doc["peaks"]]
    assert r.peak_magnitude.tolist() == [p["magnitude"] for p in doc["peaks"]]
    np.testing.assert_allclose(np.abs(r.response), r.magnitude, rtol=1e-12)
    assert len(r.to_pandas()) == 300
    assert "FrequencyResponse(" in repr(r) and "<table>" in r._repr_html_()


def test_track_profile_equals_cli_csv(cli, track, track_path, tmp_path):
    """Track.profile equals the rows of `railride track --csv`."""
    x, z = track.profile(500.0, seed=7, spacing_m=0.1)
    out = tmp_path / "p.csv"
    cli("track", track_path, "--length", "500", "--seed", "7", "--spacing", "0.1", "--csv", out)
    with open(out) as f:
        rows = list(csv.DictReader(f))
    assert x.tolist() == [float(r["x_m"]) for r in rows]
    assert z.tolist() == [float(r["z_m"]) for r in rows]


# Left out of Simulation, and why: `stepper` (which stepping form the integrator chose: a
# diagnostic of the CLI's, not a result) and `nonlinear` (the Newton statistics of a vehicle with
# non-linear elements, likewise).
SIMULATION_LEFT_OUT = ("stepper", "nonlinear", "positions")


def test_simulate_equals_cli(cli, coach, track, coach_path, track_path, tmp_path):
    """Simulation: every field equals `railride simulate --json` (positions: PositionComfort
    per position); the channels equal the trace CSV."""
    out = tmp_path / "trace.csv"
    doc = cli.json("simulate", coach_path, track_path, "--speed", "230", "--duration", "12",
                   "--seed", "3", "--csv", out)
    run = railride.simulate(coach, track, 230, duration_s=12, seed=3,
                            channels=["centre_az_m_s2", "ws1_eta_m"])
    check_fields(run, doc, rename={"sample_rate_hz": "fs"}, left_out=SIMULATION_LEFT_OUT)
    assert list(run.positions) == [p["name"] for p in doc["positions"]]
    for p in doc["positions"]:
        check_fields(run.positions[p["name"]], p)
    with open(out) as f:
        rows = list(csv.DictReader(f))
    assert run.t.tolist() == [float(r["t_s"]) for r in rows]
    for ch in ("centre_az_m_s2", "ws1_eta_m"):
        assert run[ch].tolist() == [float(r[ch]) for r in rows]
    assert set(run.channels) == {"centre_az_m_s2", "ws1_eta_m"}
    assert "Simulation(" in repr(run) and "<table>" in run._repr_html_()
    # The bars' loads (an elastic-bar variant) equal the CLI's summary.
    bars = railride.Vehicle(coach_path, "bars-12hz")
    doc = cli.json("simulate", coach_path, track_path, "--speed", "200", "--duration", "10",
                   "--variant", "bars-12hz")
    run = railride.simulate(bars, track, 200, duration_s=10, channels=["centre_az_m_s2"])
    check_fields(run, doc, rename={"sample_rate_hz": "fs"}, left_out=SIMULATION_LEFT_OUT)


def test_simulate_to_pandas(coach, track):
    pd = pytest.importorskip("pandas")
    run = railride.simulate(coach, track, 120, duration_s=6, channels=["centre_az_m_s2"])
    df = run.to_pandas()
    assert isinstance(df, pd.DataFrame)
    assert df.index.name == "t_s" and len(df) == len(run.t)
    assert df["centre_az_m_s2"].tolist() == run["centre_az_m_s2"].tolist()
    c = run.to_pandas("comfort")
    assert c["name"].tolist() == list(run.positions) and "n_mvz" in c


def test_spectrum_linearise_equals_cli(cli, coach_path):
    """spectrum(linearise=True) on the coach with bump stops and blow-off dampers equals
    `railride spectrum --linearise --json`, which reports a converged linearisation."""
    dip = str(ROOT / "tracks" / "ore-b176-high-dip30.toml")
    v = railride.Vehicle(coach_path, "stops-and-curves")
    s = railride.spectrum(v, railride.Track(dip), 300, linearise=True)
    doc = cli.json("spectrum", coach_path, dip, "--speed", "300", "--variant", "stops-and-curves",
                   "--linearise")
    check_fields(s, doc, left_out=("positions", "frequency_range_hz", "frequency_points"))
    assert doc["method"] == "spectral-linearised" and s.linearisation["converged"]


def test_spectrum_equals_cli(cli, coach_path, track_path, track):
    """Spectrum: every field equals `railride spectrum --json` (the grid's range and size as
    the `frequency_hz` array's); the Wb PSD integrates to the reported Wb rms²."""
    v = railride.Vehicle(coach_path, "bars-10hz")
    s = railride.spectrum(v, track, 270)
    doc = cli.json("spectrum", coach_path, track_path, "--speed", "270", "--variant", "bars-10hz")
    check_fields(s, doc, left_out=("positions", "frequency_range_hz", "frequency_points"))
    for p in doc["positions"]:
        check_fields(s.positions[p["name"]], p)
    assert s.frequency_hz.size == doc["frequency_points"]
    lo, hi = doc["frequency_range_hz"]
    assert s.frequency_hz[0] == lo and s.frequency_hz[-1] == hi
    trapz = getattr(np, "trapezoid", None) or np.trapz
    ms = trapz(s.psd_wb["centre"], s.frequency_hz)
    assert math.isclose(ms, s.positions["centre"].rms_wb_m_s2 ** 2, rel_tol=1e-6)
    df = s.to_pandas()
    assert set(df["position"]) == set(s.psd) and len(df) == len(s.psd) * s.frequency_hz.size
    assert "Spectrum(" in repr(s) and "<table>" in s._repr_html_()


@pytest.mark.parametrize(
    "method,extra",
    [("spectral", []), ("time", ["--duration", "8", "--seeds", "2"])],
)
def test_sweep_equals_cli_output(cli, coach, track, coach_path, track_path, tmp_path, method, extra):
    """SweepResult: the plan, every run's fields and the comparison's arrays equal `railride
    sweep --output FILE` (spectral runs: seed None and duration NaN, not the JSON's 0)."""
    out = tmp_path / "sweep.json"
    cli("sweep", coach_path, track_path, "--speeds", "150:250:50", "--variants", "base,bars-12hz",
        "--method", method, "--output", out, "--quiet", *extra)
    expected = json.loads(out.read_text())
    kw = {"duration_s": 8, "seeds": 2} if method == "time" else {}
    r = railride.sweep(coach, track, speeds="150:250:50", variants=["base", "bars-12hz"],
                       method=method, jobs=2, **kw)
    plan = expected["plan"]
    assert (r.vehicle, r.track, r.method) == (plan["vehicle"], plan["track"], plan["method"])
    assert list(r.variants) == plan["variants"] and r.speeds_kmh.tolist() == plan["speeds_kmh"]
    assert list(r.seeds) == plan["seeds"] and r.results_sha256 == expected["results_sha256"]
    assert same(r.bending_hz, expected["bending_hz"])
    assert len(r.runs) == len(expected["runs"])
    for mine, theirs in zip(r.runs, expected["runs"]):
        left = ("positions", "vehicle", "track", "method", "sample_rate_hz")
        if method == "spectral":
            assert mine.seed is None and math.isnan(mine.duration_s)
            left += ("seed", "duration_s")
        check_fields(mine, theirs, left_out=left)
        for p in theirs["positions"]:
            assert dict(mine.positions[p["name"]]) == {k: v for k, v in p.items() if k != "name"}
    for c in expected["comparison"]:
        i = (r.variants.index(c["variant"]), r.speeds_kmh.tolist().index(c["speed_kmh"]),
             r.position_names.index(c["position"]))
        for key in ("n_mvz", "n_mvz_sd", "rms_wb_m_s2", "wz", "a_w_iso", "n_mvz_change_pct",
                    "rms_wb_change_pct", "wz_change_pct", "a_w_iso_change_pct"):
            assert same(float(getattr(r, key)[i]), c[key]), (key, c)
    # A list (or array) of speeds is the same sweep; the frames are tidy.
    r2 = railride.sweep(coach, track, speeds=np.array([150, 200, 250]), variants="base,bars-12hz",
                        method=method, jobs=1, **kw)
    assert r2.results_sha256 == r.results_sha256
    pytest.importorskip("pandas")
    runs = r.to_pandas()
    assert len(runs) == sum(len(x["positions"]) for x in expected["runs"])
    assert {"variant", "speed_kmh", "position", "n_mvz"} <= set(runs.columns)
    assert len(r.to_pandas("comparison")) == len(expected["comparison"])
    assert "SweepResult(" in repr(r) and "<table>" in r._repr_html_()


def test_sweep_defaults_to_the_files_sweep_variants(coach, track):
    """sweep() without variants runs the file's sweep_variants (the CLI's --variants default)."""
    r = railride.sweep(coach, track, speeds=[200.0], method="spectral")
    assert r.variants == coach.sweep_variants


def _write(path, header, columns):
    with open(path, "w") as f:
        f.write(",".join(header) + "\n")
        for row in zip(*columns):
            f.write(",".join(repr(float(v)) for v in row) + "\n")


def test_comfort_equals_cli(cli, tmp_path):
    """comfort(signal) (PositionComfort, AxisComfort), comfort_xyz and comfort_file
    (RecordComfort, MeanComfort) equal `railride comfort --json` on a CSV of the samples."""
    fs = 500.0
    t = np.arange(int(30 * fs)) / fs
    rng = np.random.default_rng(5)
    z = np.sin(2 * np.pi * 5 * t) + 0.2 * rng.standard_normal(t.size)
    y = 0.4 * np.sin(2 * np.pi * 1.3 * t)
    x = 0.2 * rng.standard_normal(t.size)
    path = tmp_path / "rec.csv"
    _write(path, ["ax", "ay", "az"], [x, y, z])
    doc = cli.json("comfort", path, "--sample-rate", "500", "--x", "ax", "--y", "ay", "--z", "az")
    cz = railride.comfort(z, fs=500)
    assert isinstance(cz, railride.PositionComfort)
    check_fields(cz, doc["positions"][0], left_out=("name",))
    cy = railride.comfort(list(y), 500, axis="y")
    assert isinstance(cy, railride.AxisComfort)
    check_fields(cy, doc["horizontal"][0], left_out=("name",))
    three = railride.comfort_xyz(x, y, z, fs=500)
    check_fields(three.mean_comfort, doc["mean_comfort"])
    m = three.mean_comfort
    assert math.isclose(m.n_mv, 6 * math.sqrt(m.a_xp95_wd_m_s2 ** 2 + m.a_yp95_wd_m_s2 ** 2
                                              + m.a_zp95_wb_m_s2 ** 2), rel_tol=1e-12)
    f = railride.comfort_file(path, z="az", y="ay", x="ax", fs=500)
    check_fields(f, doc, rename={"sample_rate_hz": "fs"},
                 left_out=("positions", "horizontal", "mean_comfort"))
    for mine, theirs in zip(f.vertical, doc["positions"]):
        check_fields(mine, theirs)
    for mine, theirs in zip(f.horizontal, doc["horizontal"]):
        check_fields(mine, theirs)
    check_fields(f.mean_comfort, doc["mean_comfort"])
    pytest.importorskip("pandas")
    assert len(f.to_pandas()) == 3
    assert "RecordComfort(" in repr(f) and "<table>" in f._repr_html_()


def test_gil_released_during_a_sweep(coach, track):
    """A second Python thread runs while a sweep runs: the counting loop advances many times
    while the sweep thread is alive (with the GIL held it could not run at all)."""
    started = threading.Event()
    result = {}

    def work():
        started.set()
        result["r"] = railride.sweep(coach, track, speeds="100:300:20", variants="all",
                                     duration_s=10, jobs=1)

    th = threading.Thread(target=work)
    th.start()
    started.wait()
    time.sleep(0.05)  # let the worker enter the Rust call
    count = 0
    while th.is_alive():
        count += 1
    th.join()
    assert len(result["r"].runs) == 11 * (1 + len(coach.variants))
    assert count > 10_000, count


def test_example_script_writes_its_figure(tmp_path):
    """The example script (README worked example, centre Wb PSD per variant) runs and writes
    its figure (spectral method and a few speeds, to stay quick)."""
    pytest.importorskip("matplotlib")
    out = tmp_path / "psd.png"
    r = subprocess.run(
        [sys.executable, str(ROOT / "python" / "examples" / "worked_example.py"),
         "--method", "spectral", "--speeds", "200:300:50", "--out", str(out)],
        capture_output=True, text=True, cwd=tmp_path,
    )
    assert r.returncode == 0, r.stderr
    assert "N_MV^Z at centre" in r.stdout and "bars-12hz" in r.stdout
    assert out.exists() and out.stat().st_size > 10_000
