"""railride from Python: vertical ride comfort of railway coaches with a flexible carbody and
anti-bending bars, and comfort indices of measured accelerations.

A thin layer over the railride Rust library (the same code as the ``railride`` command line):
no physics is done in Python. Results are the CLI's JSON documents as dicts, with numpy arrays
for signals and spectra. Invalid input raises ``ValueError`` with the CLI's message (file,
field, value and rule); runs release the GIL.

>>> import railride
>>> coach = railride.Vehicle("vehicles/coach.toml", variant="bars-12hz")
>>> track = railride.Track("tracks/ore-b176-low.toml")
>>> run = railride.simulate(coach, track, speed_kmh=200, duration_s=60)
>>> run.positions["centre"]["n_mvz"]
"""

from __future__ import annotations

from typing import Any, Dict, List, Optional, Sequence, Union

import numpy as np

from ._railride import Track, Vehicle, __version__
from . import _railride

__all__ = [
    "Vehicle",
    "Track",
    "Simulation",
    "Spectrum",
    "SweepResult",
    "simulate",
    "spectrum",
    "sweep",
    "comfort",
    "comfort_xyz",
    "comfort_file",
    "__version__",
]


def _pandas():
    try:
        import pandas
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError("to_pandas() needs pandas: pip install pandas") from e
    return pandas


def _by_name(positions: List[Dict[str, Any]]) -> Dict[str, Dict[str, Any]]:
    return {p["name"]: {k: v for k, v in p.items() if k != "name"} for p in positions}


class Simulation:
    """One time-domain run (``railride simulate``).

    Attributes:
        result: the dict of ``railride simulate --json``.
        t: sample times from the start of the record, s (numpy array).
        channels: dict of numpy arrays by trace column name (``centre_az_m_s2``, ...).
        positions: dict by position name of the JSON index fields (``rms_m_s2``,
            ``rms_wb_m_s2``, ``n_mvz``, ``wz``, ``a_w_iso``, ...).
        bars: the bars' summary (``force_rms_n``, ``stress_peak_pa``, ``buckling_margin``,
            ``stress_ranges``, ``damage_per_hour``, ...), or None without elastic bars.
    """

    def __init__(self, result: Dict[str, Any], t: np.ndarray, channels: Dict[str, np.ndarray]):
        self.result = result
        self.t = t
        self.channels = channels
        self.positions = _by_name(result["positions"])
        self.bars = result.get("bars")

    def __getitem__(self, channel: str) -> np.ndarray:
        return self.channels[channel]

    def to_pandas(self):
        """The kept channels as a pandas DataFrame indexed by ``t_s``."""
        pd = _pandas()
        df = pd.DataFrame(self.channels, index=pd.Index(self.t, name="t_s"))
        return df

    def __repr__(self) -> str:
        r = self.result
        return (
            f"Simulation({r['vehicle']}/{r['variant']} on {r['track']} at {r['speed_kmh']} km/h, "
            f"{r['duration_s']} s, {len(self.channels)} channels)"
        )


class Spectrum:
    """The spectral method's result (``railride spectrum``).

    Attributes:
        result: the dict of ``railride spectrum --json``.
        positions: dict by position name of the index fields.
        spectra: dict by position name of ``{"frequency_hz", "psd", "psd_wb"}`` numpy arrays
            (one-sided acceleration PSDs, (m/s²)²/Hz; ``psd_wb`` EN 12299 Wb-weighted).
        bar_force_rms_n: rms axial force of each bar from its transfer function, N (None
            without elastic bars).
    """

    def __init__(self, result: Dict[str, Any], spectra: Dict[str, Dict[str, np.ndarray]]):
        self.result = result
        self.spectra = spectra
        self.positions = _by_name(result["positions"])
        self.bar_force_rms_n = result.get("bar_force_rms_n")

    def to_pandas(self):
        """The PSDs as a long DataFrame (position, frequency_hz, psd, psd_wb)."""
        pd = _pandas()
        frames = [
            pd.DataFrame({"position": name, **s}) for name, s in self.spectra.items()
        ]
        return pd.concat(frames, ignore_index=True)


class SweepResult:
    """A sweep (``railride sweep``).

    Attributes:
        output: the dict ``railride sweep --output FILE`` writes.
        runs: the runs (``output["runs"]``).
        comparison: seed-averaged comparison against the base (``output["comparison"]``).
        rows: one dict per run and position: the run's fields and the position's indices.
    """

    def __init__(self, output: Dict[str, Any]):
        self.output = output
        self.runs = output["runs"]
        self.comparison = output["comparison"]
        self.rows: List[Dict[str, Any]] = []
        for r in self.runs:
            head = {k: v for k, v in r.items() if k != "positions"}
            for p in r["positions"]:
                row = dict(head)
                row["position"] = p["name"]
                row.update({k: v for k, v in p.items() if k != "name"})
                self.rows.append(row)

    def to_pandas(self):
        """``rows`` as a pandas DataFrame."""
        return _pandas().DataFrame(self.rows)


def simulate(
    vehicle: Vehicle,
    track: Track,
    speed_kmh: float,
    duration_s: float = 300.0,
    seed: int = 1,
    sample_rate_hz: float = 1000.0,
    channels: Optional[Sequence[str]] = None,
    integrator: str = "exact",
    hht_alpha: float = 0.0,
    settle_s: Optional[float] = None,
) -> Simulation:
    """One time-domain run of ``vehicle`` over ``track`` at ``speed_kmh`` (km/h), as
    ``railride simulate``. ``channels`` names the trace columns to keep (None: all)."""
    result, t, chans = _railride._simulate(
        vehicle,
        track,
        float(speed_kmh),
        float(duration_s),
        int(seed),
        float(sample_rate_hz),
        None if channels is None else list(channels),
        integrator,
        float(hht_alpha),
        settle_s,
    )
    return Simulation(result, t, chans)


def spectrum(vehicle: Vehicle, track: Track, speed_kmh: float, linearise: bool = False) -> Spectrum:
    """The comfort indices and PSDs of the spectral (frequency-domain) response, as
    ``railride spectrum``; ``linearise``: bump stops and damper curves by statistical
    linearisation at the response rms (``--linearise``), else their linear part."""
    result, spectra = _railride._spectrum(vehicle, track, float(speed_kmh), bool(linearise))
    return Spectrum(result, spectra)


def sweep(
    vehicle: Vehicle,
    track: Track,
    speeds: Union[str, Sequence[float]] = "20:300:10",
    variants: Union[str, Sequence[str]] = "all",
    seeds: int = 1,
    seed: int = 1,
    method: str = "time",
    duration_s: float = 300.0,
    sample_rate_hz: float = 1000.0,
    jobs: Optional[int] = None,
) -> SweepResult:
    """Speeds × variants × seeds in parallel, as ``railride sweep``. ``speeds`` is
    ``"A:B:STEP"`` (km/h) or a list; ``variants`` is ``"all"`` or names (``"base"`` = no
    variant) of ``vehicle``'s file. The results do not depend on ``jobs``."""
    if not isinstance(variants, str):
        variants = ",".join(variants)
    if not isinstance(speeds, str):
        speeds = [float(s) for s in speeds]
    out = _railride._sweep(
        vehicle, track, speeds, variants, int(seeds), int(seed), method,
        float(duration_s), float(sample_rate_hz), jobs,
    )
    return SweepResult(out)


def comfort(signal, sample_rate_hz: float, axis: str = "z") -> Dict[str, Any]:
    """Comfort indices of one acceleration signal (m/s², numpy array or sequence) sampled at
    ``sample_rate_hz``: for ``axis="z"`` the vertical indices of ``railride simulate``
    (``rms_m_s2``, ``rms_wb_m_s2``, ``n_mvz``, ``a_zp95_wb_m_s2``, ``wz``, ``a_w_iso``, ...);
    for ``"x"``/``"y"`` the EN 12299 Wd statistics (``rms_wd_m_s2``, ``a_p95_wd_m_s2``, ...).
    The same numbers as ``railride comfort`` on a CSV column."""
    r = _railride._comfort([("signal", signal, axis)], float(sample_rate_hz))
    entry = (r["positions"] or r["horizontal"])[0]
    return {k: v for k, v in entry.items() if k not in ("name", "x_m", "axis")}


def comfort_xyz(x, y, z, sample_rate_hz: float) -> Dict[str, Any]:
    """Comfort of a three-axis record (m/s²): the dict of ``railride comfort --json`` with
    ``mean_comfort`` (EN 12299 standard method ``N_MV`` and its three P95 terms)."""
    return _railride._comfort([("z", z, "z"), ("y", y, "y"), ("x", x, "x")], float(sample_rate_hz))


def comfort_file(
    path,
    z: Union[None, str, Sequence[str]] = None,
    y: Optional[str] = None,
    x: Optional[str] = None,
    time: Optional[str] = None,
    time_unit: str = "s",
    sample_rate_hz: Optional[float] = None,
    unit: str = "m/s2",
    resample: bool = False,
    topic: Optional[str] = None,
) -> Dict[str, Any]:
    """Comfort of an acceleration record file (CSV or MCAP), as ``railride comfort FILE
    --json`` with the same options."""
    if isinstance(z, str):
        z = [z]
    return _railride._comfort_file(
        str(path), None if z is None else list(z), y, x, time, time_unit, sample_rate_hz,
        unit, resample, topic,
    )
