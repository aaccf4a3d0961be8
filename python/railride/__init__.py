"""railride from Python: vertical ride comfort of railway coaches with a flexible carbody and
anti-bending bars, and comfort indices of measured accelerations.

A thin layer over the railride Rust library (the same code as the ``railride`` command line):
no physics is done in Python. Functions take numbers and numpy arrays and return result
objects (frozen dataclasses of numpy arrays and numbers, with ``to_pandas()`` where the result
is a table), in the manner of ``scipy.signal``. Sample rates of signals are ``fs`` (Hz).

Errors: a wrong type (a string for a number) raises ``TypeError``, a wrong shape or an invalid
value ``ValueError``; every message names the Python argument (``speed_kmh``, ``fs``) and, for
a file, the file, the field, the value and the rule. Runs release the GIL.

Examples
--------
>>> import railride
>>> coach = railride.Vehicle("vehicles/coach.toml", variant="bars-12hz")
>>> track = railride.Track("tracks/ore-b176-low.toml")
>>> run = railride.simulate(coach, track, speed_kmh=200, duration_s=60)
>>> run.positions["centre"].n_mvz  # doctest: +SKIP
"""

from __future__ import annotations

import html
import numbers
import os
from dataclasses import dataclass, field, fields
from types import MappingProxyType
from typing import Any, Dict, Iterator, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _railride
from ._railride import __version__

__all__ = [
    "Parameter",
    "Vehicle",
    "Track",
    "Mode",
    "Modes",
    "FrequencyResponse",
    "SystemMatrices",
    "StateSpace",
    "PositionComfort",
    "AxisComfort",
    "MeanComfort",
    "RecordComfort",
    "Simulation",
    "Spectrum",
    "SweepRun",
    "SweepResult",
    "simulate",
    "spectrum",
    "sweep",
    "study",
    "identify",
    "IdentifyResult",
    "StudyResult",
    "comfort",
    "comfort_xyz",
    "comfort_file",
    "__version__",
]

# ---------------------------------------------------------------------------------------------
# Argument checks: the type and shape rules, naming the argument.


def _real(name: str, value: Any) -> float:
    """``value`` as a float; ``TypeError`` naming ``name`` unless it is a real number."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name} must be a real number, not {type(value).__name__} {value!r}")
    return float(value)


def _opt_real(name: str, value: Any) -> Optional[float]:
    return None if value is None else _real(name, value)


def _int(name: str, value: Any, minimum: Optional[int] = None) -> int:
    """``value`` as an int; ``TypeError`` unless it is an integer, ``ValueError`` below
    ``minimum``."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral):
        raise TypeError(f"{name} must be an integer, not {type(value).__name__} {value!r}")
    v = int(value)
    if minimum is not None and v < minimum:
        raise ValueError(f"options: field `{name}` = {v}: must be ≥ {minimum}")
    return v


def _str(name: str, value: Any) -> str:
    if not isinstance(value, str):
        raise TypeError(f"{name} must be a string, not {type(value).__name__} {value!r}")
    return value


def _opt_str(name: str, value: Any) -> Optional[str]:
    return None if value is None else _str(name, value)


def _bool(name: str, value: Any) -> bool:
    if not isinstance(value, (bool, np.bool_)):
        raise TypeError(f"{name} must be True or False, not {type(value).__name__} {value!r}")
    return bool(value)


def _params(name: str, value: Any) -> Optional[List[Tuple[str, float]]]:
    """Parameter settings: a mapping of path strings to finite real numbers."""
    if value is None:
        return None
    if not isinstance(value, Mapping):
        raise TypeError(f"{name} must be a mapping of parameter paths to numbers, not {type(value).__name__}")
    return [(_str(f"{name} key", k), _real(f"{name}[{k!r}]", v)) for k, v in value.items()]


@dataclass(frozen=True)
class Parameter:
    """A numeric parameter of a vehicle: its path, value and unit (empty: dimensionless)."""

    path: str
    value: float
    unit: str


def _path(name: str, value: Any) -> str:
    if not isinstance(value, (str, os.PathLike)):
        raise TypeError(f"{name} must be a path (str or os.PathLike), not {type(value).__name__}")
    return os.fspath(value)


def _strings(name: str, value: Any) -> List[str]:
    """A sequence of strings (not one string)."""
    if isinstance(value, str) or not isinstance(value, Sequence):
        raise TypeError(f"{name} must be a sequence of strings, not {type(value).__name__} {value!r}")
    for v in value:
        if not isinstance(v, str):
            raise TypeError(f"{name} must hold strings, not {type(v).__name__} {v!r}")
    return list(value)


def _vector(name: str, value: Any) -> np.ndarray:
    """A 1-D float64 array: ``TypeError`` for text or non-numeric data, ``ValueError`` for
    another number of dimensions."""
    if isinstance(value, (str, bytes)):
        raise TypeError(f"{name} must be a 1-D array of numbers, not {type(value).__name__}")
    a = np.asarray(value)
    if a.dtype.kind not in "biuf":
        raise TypeError(f"{name} must be a 1-D array of real numbers, not dtype {a.dtype}")
    if a.ndim != 1:
        raise ValueError(f"{name} must be a 1-D array, got {a.ndim} dimensions (shape {a.shape})")
    return np.ascontiguousarray(a, dtype=np.float64)


def _core(name: str, value: Any, cls: type) -> Any:
    if not isinstance(value, cls):
        raise TypeError(f"{name} must be a railride.{cls.__name__}, not {type(value).__name__}")
    return value._core


def _pandas():
    try:
        import pandas
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError('to_pandas() needs pandas: pip install "./python[pandas]"') from e
    return pandas


def _array(values: Sequence[Optional[float]]) -> np.ndarray:
    """Floats, with ``None`` (not applicable) as NaN."""
    a = np.array([np.nan if v is None else v for v in values], dtype=np.float64)
    a.setflags(write=False)
    return a


def _frozen(a: np.ndarray) -> np.ndarray:
    a = np.asarray(a)
    a.setflags(write=False)
    return a


# ---------------------------------------------------------------------------------------------
# Display: one readable repr and an HTML table per result.


def _fmt(v: Any) -> str:
    if isinstance(v, float):
        return f"{v:.6g}"
    if isinstance(v, np.ndarray):
        if v.ndim == 1 and v.size <= 6:
            return "[" + ", ".join(f"{x:.4g}" for x in v) + "]"
        return f"array{v.shape}"
    if isinstance(v, (tuple, list)) and len(v) > 6:
        return f"({', '.join(map(str, v[:5]))}, … {len(v)} items)"
    if isinstance(v, Mapping):
        return "{" + ", ".join(map(str, v)) + "}"
    return str(v)


class _Display:
    """``__repr__`` and ``_repr_html_`` from ``_title()`` and ``_rows()`` (name, value) and an
    optional ``_table()`` (header, rows)."""

    def _title(self) -> str:
        return type(self).__name__

    def _rows(self) -> List[Tuple[str, Any]]:
        return [(f.name, getattr(self, f.name)) for f in fields(self) if not f.name.startswith("_")]

    def _table(self) -> Optional[Tuple[List[str], List[List[Any]]]]:
        return None

    def __repr__(self) -> str:
        lines = [self._title()]
        for k, v in self._rows():
            lines.append(f"  {k}: {_fmt(v)}")
        t = self._table()
        if t is not None:
            head, rows = t
            cells = [head] + [[_fmt(c) for c in r] for r in rows]
            widths = [max(len(r[i]) for r in cells) for i in range(len(head))]
            for r in cells:
                lines.append("  " + "  ".join(c.rjust(w) for c, w in zip(r, widths)))
        return "\n".join(lines)

    def _repr_html_(self) -> str:
        e = html.escape
        out = [f"<b>{e(self._title())}</b><table>"]
        for k, v in self._rows():
            out.append(f"<tr><th style='text-align:left'>{e(k)}</th><td>{e(_fmt(v))}</td></tr>")
        out.append("</table>")
        t = self._table()
        if t is not None:
            head, rows = t
            out.append("<table><tr>" + "".join(f"<th>{e(h)}</th>" for h in head) + "</tr>")
            for r in rows:
                out.append("<tr>" + "".join(f"<td>{e(_fmt(c))}</td>" for c in r) + "</tr>")
            out.append("</table>")
        return "".join(out)


# ---------------------------------------------------------------------------------------------
# Comfort indices.

_VERTICAL = (
    "method", "rms_m_s2", "rms_wb_m_s2", "n_mvz", "n_mvz_scale", "a_zp95_wb_m_s2", "p95_from_rms",
    "a_w_iso", "a_w_iso_scale", "wz", "wz_scale", "wz_lines", "rms_bs_m_s2", "duration_s",
    "n_blocks", "cc_max_m_s2",
)


@dataclass(frozen=True, repr=False)
class PositionComfort(_Display):
    """Vertical comfort indices at one position (or of one vertical signal).

    Attributes
    ----------
    name : str
        Position (``centre``, ``front-bogie``, ``rear-bogie``, a sensor) or signal name.
    x_m : float
        Position along the carbody, m (NaN for a signal without a position).
    method : str
        ``"time"`` (from a trace) or ``"spectral"`` (from a PSD).
    rms_m_s2, rms_wb_m_s2, rms_bs_m_s2 : float
        Unweighted, EN 12299 Wb- and Sperling B_S-weighted rms acceleration, m/s².
    n_mvz : float
        EN 12299 mean comfort, vertical: ``N_MV^Z = 6·a_ZP95^Wb``; ``n_mvz_scale`` is the
        scale's word for it (a label beside the number).
    a_zp95_wb_m_s2 : float
        95th percentile of the 5-s Wb rms values, m/s² (the rms when ``p95_from_rms``).
    p95_from_rms : bool
        True for the spectral method, where the rms stands in for the 95th percentile.
    a_w_iso : float
        ISO 2631-1 Wk-weighted rms, m/s²; ``a_w_iso_scale`` its Annex C word.
    wz : float
        Sperling ride index (rms form); ``wz_scale`` its word; ``wz_lines`` the spectral-line
        form (NaN when not computed).
    duration_s : float
        Record length, s (NaN for the spectral method).
    n_blocks : int
        Complete 5-s blocks (0 for the spectral method).
    cc_max_m_s2 : float
        Largest continuous comfort ``C_c(t)``, m/s² (NaN for the spectral method).

    Examples
    --------
    >>> c = railride.comfort(a, fs=500)  # doctest: +SKIP
    >>> c.n_mvz, c.n_mvz_scale  # doctest: +SKIP
    """

    name: str
    x_m: float
    method: str
    rms_m_s2: float
    rms_wb_m_s2: float
    n_mvz: float
    n_mvz_scale: str
    a_zp95_wb_m_s2: float
    p95_from_rms: bool
    a_w_iso: float
    a_w_iso_scale: str
    wz: float
    wz_scale: str
    wz_lines: float
    rms_bs_m_s2: float
    duration_s: float
    n_blocks: int
    cc_max_m_s2: float

    @classmethod
    def _from(cls, d: Mapping[str, Any], name: Optional[str] = None) -> "PositionComfort":
        nan = lambda k: np.nan if d.get(k) is None else float(d[k])  # noqa: E731
        return cls(
            name=d.get("name", name) or "signal",
            x_m=nan("x_m"),
            method=d["method"],
            rms_m_s2=d["rms_m_s2"],
            rms_wb_m_s2=d["rms_wb_m_s2"],
            n_mvz=d["n_mvz"],
            n_mvz_scale=d["n_mvz_scale"],
            a_zp95_wb_m_s2=d["a_zp95_wb_m_s2"],
            p95_from_rms=d["p95_from_rms"],
            a_w_iso=d["a_w_iso"],
            a_w_iso_scale=d["a_w_iso_scale"],
            wz=d["wz"],
            wz_scale=d["wz_scale"],
            wz_lines=nan("wz_lines"),
            rms_bs_m_s2=d["rms_bs_m_s2"],
            duration_s=nan("duration_s"),
            n_blocks=d["n_blocks"],
            cc_max_m_s2=nan("cc_max_m_s2"),
        )

    def _title(self) -> str:
        return f"PositionComfort({self.name!r}, {self.method} method)"


@dataclass(frozen=True, repr=False)
class AxisComfort(_Display):
    """EN 12299 comfort statistics of one horizontal (x or y) signal, Wd-weighted.

    Attributes
    ----------
    name : str
        Signal name.
    axis : str
        ``"x"`` (longitudinal) or ``"y"`` (lateral).
    rms_m_s2, rms_wd_m_s2 : float
        Unweighted and Wd-weighted rms, m/s².
    a_p95_wd_m_s2 : float
        95th percentile of the 5-s Wd rms values, m/s².
    n_blocks : int
        Complete 5-s blocks.
    cc_max_m_s2 : float
        Largest continuous comfort, m/s².
    duration_s : float
        Record length, s.

    Examples
    --------
    >>> railride.comfort(ay, fs=500, axis="y").a_p95_wd_m_s2  # doctest: +SKIP
    """

    name: str
    axis: str
    rms_m_s2: float
    rms_wd_m_s2: float
    a_p95_wd_m_s2: float
    n_blocks: int
    cc_max_m_s2: float
    duration_s: float

    @classmethod
    def _from(cls, d: Mapping[str, Any]) -> "AxisComfort":
        return cls(**{f.name: d[f.name] for f in fields(cls)})


@dataclass(frozen=True, repr=False)
class MeanComfort(_Display):
    """EN 12299 mean comfort, standard method, from three axes:
    ``N_MV = 6·sqrt(a_XP95^Wd² + a_YP95^Wd² + a_ZP95^Wb²)``.

    Attributes
    ----------
    n_mv : float
        Mean comfort index; ``n_mv_scale`` its EN 12299 word.
    a_xp95_wd_m_s2, a_yp95_wd_m_s2, a_zp95_wb_m_s2 : float
        The three 95th percentiles, m/s².

    Examples
    --------
    >>> railride.comfort_xyz(ax, ay, az, fs=500).mean_comfort.n_mv  # doctest: +SKIP
    """

    n_mv: float
    n_mv_scale: str
    a_xp95_wd_m_s2: float
    a_yp95_wd_m_s2: float
    a_zp95_wb_m_s2: float

    @classmethod
    def _from(cls, d: Mapping[str, Any]) -> "MeanComfort":
        return cls(**{f.name: d[f.name] for f in fields(cls)})


@dataclass(frozen=True, repr=False)
class RecordComfort(_Display):
    """The comfort of a record (several signals): what ``railride comfort FILE`` reports.

    Attributes
    ----------
    vertical : tuple of PositionComfort
        One per vertical signal.
    horizontal : tuple of AxisComfort
        One per horizontal signal.
    mean_comfort : MeanComfort or None
        EN 12299 ``N_MV`` when there is one signal per axis.
    file, format, topic : str or None
        For a record file (``comfort_file``): the file, ``csv`` or ``mcap``, the MCAP topic.
    fs : float
        Sample rate, Hz.
    samples : int or None
        Samples evaluated per signal (a file's).
    t0_s, duration_s : float
        Time of the first sample and the evaluated duration, s (NaN for given signals).
    resampled : Mapping or None
        How an uneven time column was resampled (``input_rows``, ``median_step_s``,
        ``max_step_s``), or None.

    Examples
    --------
    >>> r = railride.comfort_file("examples/ride.csv", z="az_m_s2")  # doctest: +SKIP
    >>> r.to_pandas()  # doctest: +SKIP
    """

    vertical: Tuple[PositionComfort, ...]
    horizontal: Tuple[AxisComfort, ...]
    mean_comfort: Optional[MeanComfort]
    file: Optional[str]
    format: Optional[str]
    topic: Optional[str]
    fs: float
    samples: Optional[int]
    t0_s: float
    duration_s: float
    resampled: Optional[Mapping[str, Any]]

    @classmethod
    def _from(cls, d: Mapping[str, Any], fs: float = np.nan) -> "RecordComfort":
        m = d.get("mean_comfort")
        r = d.get("resampled")
        return cls(
            vertical=tuple(PositionComfort._from(p) for p in d["positions"]),
            horizontal=tuple(AxisComfort._from(h) for h in d["horizontal"]),
            mean_comfort=None if m is None else MeanComfort._from(m),
            file=d.get("file"), format=d.get("format"), topic=d.get("topic"),
            fs=float(d.get("sample_rate_hz", fs)), samples=d.get("samples"),
            t0_s=float(d.get("t0_s", np.nan)), duration_s=float(d.get("duration_s", np.nan)),
            resampled=None if r is None else MappingProxyType(r),
        )

    def _title(self):
        n = len(self.vertical) + len(self.horizontal)
        return f"RecordComfort({n} signals{'' if self.file is None else ' of ' + self.file})"

    def _rows(self):
        r = [("fs", self.fs), ("duration_s", self.duration_s),
             ("vertical", tuple(p.name for p in self.vertical)),
             ("horizontal", tuple(h.name for h in self.horizontal))]
        if self.mean_comfort is not None:
            r.append(("n_mv", f"{self.mean_comfort.n_mv:.4g} ({self.mean_comfort.n_mv_scale})"))
        return r

    def _table(self):
        return (["name", "N_MV^Z", "rms_wb_m_s2", "wz"],
                [[p.name, p.n_mvz, p.rms_wb_m_s2, p.wz] for p in self.vertical]) if self.vertical else None

    def to_pandas(self):
        """One row per signal: the vertical indices and the horizontal statistics (NaN where
        a column does not apply to the signal's axis).

        Returns
        -------
        pandas.DataFrame
        """
        pd = _pandas()
        rows = [{"axis": "z", **_asdict(p)} for p in self.vertical]
        rows += [_asdict(h) for h in self.horizontal]
        return pd.DataFrame(rows)


def _asdict(obj) -> Dict[str, Any]:
    return {f.name: getattr(obj, f.name) for f in fields(obj)}


def _positions(entries: Sequence[Mapping[str, Any]]) -> Mapping[str, PositionComfort]:
    return MappingProxyType({p["name"]: PositionComfort._from(p) for p in entries})


def _comfort_table(positions: Mapping[str, PositionComfort]):
    return (["position", "x_m", "N_MV^Z", "rms_wb_m_s2", "wz", "a_w_iso"],
            [[p.name, p.x_m, p.n_mvz, p.rms_wb_m_s2, p.wz, p.a_w_iso] for p in positions.values()])


def _comfort_frame(positions: Mapping[str, PositionComfort], **head):
    pd = _pandas()
    return pd.DataFrame([{**head, **_asdict(p)} for p in positions.values()])


# ---------------------------------------------------------------------------------------------
# Modes, frequency responses, matrices.


@dataclass(frozen=True, repr=False)
class Mode(_Display):
    """One system mode.

    Attributes
    ----------
    frequency_hz : float
        Undamped natural frequency ``|λ|/2π`` of the damped system's eigenvalue ``λ``, Hz.
    damping_ratio : float
        ``−Re λ / |λ|``.
    label : str
        Where the mode's kinetic energy sits: ``carbody bounce``, ``carbody bending 1
        (symmetric)``, ``bogie pitch``, ….
    share : float
        The label's share of the kinetic energy, 0–1.

    Examples
    --------
    >>> coach.modes()[0].label  # doctest: +SKIP
    """

    frequency_hz: float
    damping_ratio: float
    label: str
    share: float


@dataclass(frozen=True, repr=False)
class Modes(_Display):
    """The system modes of a vehicle, by frequency (what ``railride modes`` lists).

    Attributes
    ----------
    vehicle, variant : str
        The vehicle file's stem and the variant.
    frequency_hz : ndarray
        Natural frequencies ``|λ|/2π``, Hz, ascending.
    damping_ratio : ndarray
        Damping ratios ``−Re λ/|λ|``.
    share : ndarray
        Kinetic-energy share of each mode's label.
    labels : tuple of str
        Each mode's label.
    carbody_first_bending_hz : float or None
        The lowest mode dominated by symmetric carbody bending, Hz (None: rigid carbody).

    Examples
    --------
    >>> m = railride.Vehicle("vehicles/coach.toml").modes()  # doctest: +SKIP
    >>> m[0], len(m), m.to_pandas()  # doctest: +SKIP
    """

    vehicle: str
    variant: str
    frequency_hz: np.ndarray
    damping_ratio: np.ndarray
    share: np.ndarray
    labels: Tuple[str, ...]
    carbody_first_bending_hz: Optional[float]

    def __len__(self) -> int:
        return len(self.labels)

    def __getitem__(self, i: int) -> Mode:
        return Mode(float(self.frequency_hz[i]), float(self.damping_ratio[i]), self.labels[i],
                    float(self.share[i]))

    def __iter__(self) -> Iterator[Mode]:
        return (self[i] for i in range(len(self)))

    def _title(self):
        return f"Modes({self.vehicle}/{self.variant}: {len(self)} modes)"

    def _rows(self):
        return [("carbody_first_bending_hz", self.carbody_first_bending_hz)]

    def _table(self):
        return (["#", "frequency_hz", "damping_%", "label"],
                [[i, float(self.frequency_hz[i]), 100 * float(self.damping_ratio[i]), self.labels[i]]
                 for i in range(len(self))])

    def to_pandas(self):
        """One row per mode: ``frequency_hz``, ``damping_ratio``, ``label``, ``share``.

        Returns
        -------
        pandas.DataFrame
        """
        return _pandas().DataFrame({
            "frequency_hz": self.frequency_hz, "damping_ratio": self.damping_ratio,
            "label": list(self.labels), "share": self.share,
        })


@dataclass(frozen=True, repr=False)
class FrequencyResponse(_Display):
    """A frequency response of the carbody's vertical acceleration (``railride frf``).

    Attributes
    ----------
    vehicle, variant : str
        Vehicle and variant.
    input : str
        ``"force"`` (unit point force at ``force_at_m``: accelerance, m/(N·s²)) or ``"track"``
        (the track at ``speed_kmh``, every wheelset with its delay: (m/s²) per m of irregularity).
    force_at_m, speed_kmh : float
        The input's position (m) or the speed (km/h); NaN for the other kind.
    response_at_m : float
        Where the acceleration is taken, m along the carbody.
    unit : str
        ``m/(N s^2)`` or ``(m/s^2)/m``.
    frequency_hz, magnitude, phase_deg : ndarray
        The log-spaced grid (Hz), ``|H|`` and ``arg H`` (degrees).
    peak_frequency_hz, peak_magnitude : ndarray
        Resonance peaks, refined between grid points.
    carbody_first_bending_hz : float or None
        First symmetric bending frequency, Hz.
    nonlinear_note : str or None
        For a vehicle with non-linear elements: the response is its linear part's.

    Examples
    --------
    >>> h = coach.frf(13.0, speed_kmh=250)  # doctest: +SKIP
    >>> h.peak_frequency_hz, abs(h.response[0])  # doctest: +SKIP
    """

    vehicle: str
    variant: str
    input: str
    force_at_m: float
    speed_kmh: float
    response_at_m: float
    unit: str
    frequency_hz: np.ndarray
    magnitude: np.ndarray
    phase_deg: np.ndarray
    peak_frequency_hz: np.ndarray
    peak_magnitude: np.ndarray
    carbody_first_bending_hz: Optional[float]
    nonlinear_note: Optional[str]

    @property
    def response(self) -> np.ndarray:
        """The complex response ``H = |H|·exp(i·phase)``."""
        return self.magnitude * np.exp(1j * np.deg2rad(self.phase_deg))

    def _title(self):
        what = (f"force at {self.force_at_m:g} m" if self.input == "force"
                else f"track at {self.speed_kmh:g} km/h")
        return (f"FrequencyResponse({self.vehicle}/{self.variant}: {what} → acceleration at "
                f"{self.response_at_m:g} m, {self.unit}, {self.frequency_hz.size} points)")

    def _rows(self):
        return [("carbody_first_bending_hz", self.carbody_first_bending_hz)]

    def _table(self):
        return (["peak_hz", "magnitude"],
                [[float(f), float(m)] for f, m in zip(self.peak_frequency_hz, self.peak_magnitude)])

    def to_pandas(self):
        """One row per frequency: ``frequency_hz``, ``magnitude``, ``phase_deg``.

        Returns
        -------
        pandas.DataFrame
        """
        return _pandas().DataFrame({"frequency_hz": self.frequency_hz, "magnitude": self.magnitude,
                                    "phase_deg": self.phase_deg})


@dataclass(frozen=True, repr=False)
class SystemMatrices(_Display):
    """The vehicle's second-order system in its retained coordinates ``q``::

        M q̈ + C q̇ + K q (+ K_qz z) = E_d η(t) + E_v η̇(t)
        (C_z ż + K_zz z + K_qzᵀ q = E_zd η(t), for force elements with internal states)

    with ``η = [η_1 … η_nw]`` the vertical track elevation under each wheelset (m; wheelset 1
    leads, wheelset ``j`` sees the profile ``wheelset_offsets_m[j]/v`` later). In the frequency
    domain the stiffness is ``K + i·K_h``; in the time domain ``K_h`` is replaced by ``C_h``.

    Attributes
    ----------
    M : ndarray (n, n)
        Mass: kg on translations, kg·m² on rotations, 1 on the (mass-normalised) carbody
        modal coordinates. Multiplies ``q̈``.
    C : ndarray (n, n)
        Viscous damping (dampers, carbody modal damping), N·s/m in physical coordinates.
        Multiplies ``q̇``.
    K : ndarray (n, n)
        Stiffness, N/m in physical coordinates. Multiplies ``q``.
    K_h : ndarray (n, n)
        Hysteretic stiffness, the imaginary part of the complex stiffness (loss factors;
        zero when no element has one). Multiplies ``q`` in the frequency domain only.
    C_h : ndarray (n, n)
        The viscous equivalent of ``K_h`` the time domain uses (each undamped mode keeps the
        ratio ``η_i/2``): the time-domain damping, and ``state_space()``'s, is ``C + C_h``.
    E_d : ndarray (n, nw)
        Generalised force per metre of ``η_j``.
    E_v : ndarray (n, nw)
        Generalised force per m/s of ``η̇_j``.
    C_z, K_zz, K_qz, E_zd : ndarray
        The internal states' matrices (``0×0``, ``n×0``, … without internal states).
    coordinates : tuple of str
        What each coordinate (row of ``M``) is.
    internal_states : tuple of str
        What each internal state is.
    wheelset_offsets_m : ndarray (nw,)
        Distance of each wheelset behind the leading one, m.

    Examples
    --------
    >>> m = coach.matrices()  # doctest: +SKIP
    >>> import scipy.linalg
    >>> w2 = scipy.linalg.eigh(m.K, m.M, eigvals_only=True)  # doctest: +SKIP
    """

    M: np.ndarray
    C: np.ndarray
    K: np.ndarray
    K_h: np.ndarray
    C_h: np.ndarray
    E_d: np.ndarray
    E_v: np.ndarray
    C_z: np.ndarray
    K_zz: np.ndarray
    K_qz: np.ndarray
    E_zd: np.ndarray
    coordinates: Tuple[str, ...]
    internal_states: Tuple[str, ...]
    wheelset_offsets_m: np.ndarray

    def _title(self):
        return (f"SystemMatrices({len(self.coordinates)} coordinates, "
                f"{self.E_d.shape[1]} wheelsets, {len(self.internal_states)} internal states)")

    def _rows(self):
        return [("coordinates", self.coordinates), ("wheelset_offsets_m", self.wheelset_offsets_m),
                ("hysteretic", bool(np.any(self.K_h != 0)))]


@dataclass(frozen=True, repr=False)
class StateSpace(_Display):
    """The continuous state-space model ``ẋ = A x + B u``, ``y = C x + D u`` that railride's
    exact integrator discretises. Unpacks as ``A, B, C, D`` (``scipy.signal.lsim(tuple(ss), …)``,
    ``control.ss(*ss)``).

    The input is the track under each wheelset, ``u = [η_1 … η_nw, η̇_1 … η̇_nw]`` (m, then
    m/s; wheelset 1 leads). At the speed ``v`` the wheelsets read one profile ``η(s)`` with
    delays: ``η_j(t) = η_1(t − τ_j)``, ``τ_j = d_j / v`` (``delays_s``); the matrices do not
    depend on the speed, only the delays do. The state is ``x = [q; q̇ − M⁻¹E_v η; z]`` (the
    velocity shifted so that no ``η̇`` drives the state: the ``η̇`` columns of ``B`` are zero
    and ``η̇`` reaches ``y`` only through ``D``).

    Attributes
    ----------
    A, B, C, D : ndarray
        ``(nx, nx)``, ``(nx, 2·nw)``, ``(ny, nx)``, ``(ny, 2·nw)``.
    states, inputs, outputs : tuple of str
        Names: ``outputs`` are the trace's column names (``centre_az_m_s2``), ``inputs``
        ``ws1_eta_m … ws1_etad_m_s …``.
    output_units : tuple of str
        Unit of each output (``m/s^2``).
    speed_kmh : float
        The speed the delays are for, km/h.
    delays_s : ndarray (nw,)
        ``τ_j``, s.

    Examples
    --------
    >>> ss = coach.state_space(200.0, outputs=["centre"])  # doctest: +SKIP
    >>> A, B, C, D = ss  # doctest: +SKIP
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    states: Tuple[str, ...]
    inputs: Tuple[str, ...]
    outputs: Tuple[str, ...]
    output_units: Tuple[str, ...]
    speed_kmh: float
    delays_s: np.ndarray
    _vehicle: Any = field(default=None, compare=False)

    def __iter__(self):
        return iter((self.A, self.B, self.C, self.D))

    def rest_state(self, eta_m, etad_m_s=None) -> np.ndarray:
        """The state at rest on constant track elevations (where a railride run starts).

        Parameters
        ----------
        eta_m : array_like (nw,)
            Elevation under each wheelset, m.
        etad_m_s : array_like (nw,), optional
            Their rates, m/s (default zero): they shift the velocity states.

        Returns
        -------
        ndarray (nx,)
            The static equilibrium, velocities zero, internal states relaxed.

        Raises
        ------
        TypeError, ValueError
            For arrays of another type, shape or length (naming ``eta_m``/``etad_m_s``).

        Examples
        --------
        >>> x0 = ss.rest_state(u[0, :4], u[0, 4:])  # doctest: +SKIP
        """
        eta = _vector("eta_m", eta_m)
        etad = np.zeros_like(eta) if etad_m_s is None else _vector("etad_m_s", etad_m_s)
        return self._vehicle.rest_state(eta.tolist(), etad.tolist())

    def to_scipy(self):
        """The model as a ``scipy.signal.StateSpace``.

        Returns
        -------
        scipy.signal.StateSpace
        """
        from scipy import signal

        return signal.StateSpace(self.A, self.B, self.C, self.D)

    def _title(self):
        return (f"StateSpace({len(self.states)} states, {len(self.inputs)} inputs, "
                f"{len(self.outputs)} outputs, at {self.speed_kmh:g} km/h)")

    def _rows(self):
        return [("outputs", self.outputs), ("inputs", self.inputs), ("delays_s", self.delays_s)]


# ---------------------------------------------------------------------------------------------
# Vehicle and track.


class Vehicle:
    """One variant of a vehicle file (``vehicles/*.toml``), built once: its modes and system
    matrices are computed when it is made.

    Parameters
    ----------
    path : str or os.PathLike
        The vehicle file.
    variant : str, optional
        A ``[[variant]]`` of the file (None or ``"base"``: the base vehicle).
    params : mapping of str to float, optional
        Parameter settings, path → value, as ``--set PATH=VALUE`` on the command line (e.g.
        ``{"carbody.mass_kg": 36000.0}``); ``parameters()`` lists the paths.

    Raises
    ------
    TypeError
        ``path``, ``variant`` or ``params`` of another type.
    ValueError
        The file is invalid or missing, or has no such variant (the message names the file,
        the field, the value and the rule).

    Examples
    --------
    >>> coach = railride.Vehicle("vehicles/coach.toml", variant="bars-12hz")
    >>> coach.first_bending_hz  # doctest: +SKIP
    12.0
    """

    __slots__ = ("_core",)

    def __init__(self, path, variant: Optional[str] = None, params: Optional[Mapping[str, float]] = None):
        self._core = _railride.Vehicle(_path("path", path), _opt_str("variant", variant),
                                       _params("params", params))

    @classmethod
    def _wrap(cls, core) -> "Vehicle":
        v = cls.__new__(cls)
        v._core = core
        return v

    @classmethod
    def from_toml(cls, text: str, name: str = "vehicle.toml", variant: Optional[str] = None,
                  params: Optional[Mapping[str, float]] = None) -> "Vehicle":
        """A vehicle from the text of a vehicle file.

        Parameters
        ----------
        text : str
            The file's TOML text.
        name : str, default "vehicle.toml"
            Names it in errors; its stem is the vehicle's name.
        variant : str, optional
            The variant (None: base).
        params : mapping of str to float, optional
            Parameter settings, path → value (see ``Vehicle``).

        Returns
        -------
        Vehicle

        Raises
        ------
        TypeError
            An argument of another type.
        ValueError
            Invalid text, unknown variant, or a setting the file's rules refuse.

        Examples
        --------
        >>> v = railride.Vehicle.from_toml(open("vehicles/coach.toml").read(), "coach.toml")  # doctest: +SKIP
        """
        return cls._wrap(_railride.Vehicle.from_toml(_str("text", text), _str("name", name),
                                                     _opt_str("variant", variant),
                                                     _params("params", params)))

    def parameters(self) -> Tuple["Parameter", ...]:
        """Every numeric parameter of this variant, with its path (for ``params=``, ``--set``
        and studies), value and unit.

        Returns
        -------
        tuple of Parameter

        Examples
        --------
        >>> {p.path: p.value for p in coach.parameters()}["carbody.mass_kg"]  # doctest: +SKIP
        34000.0
        """
        return tuple(Parameter(p, v, u) for p, v, u in self._core.parameters())

    def with_variant(self, variant: Optional[str] = None) -> "Vehicle":
        """The same file with another variant.

        Parameters
        ----------
        variant : str, optional
            The variant (None or ``"base"``: the base vehicle).

        Returns
        -------
        Vehicle

        Raises
        ------
        TypeError
            ``variant`` not a string.
        ValueError
            No such variant.

        Examples
        --------
        >>> rigid = coach.with_variant("rigid")  # doctest: +SKIP
        """
        return self._wrap(self._core.with_variant(_opt_str("variant", variant)))

    @property
    def name(self) -> str:
        """File stem, e.g. ``"coach"``."""
        return self._core.name

    @property
    def variant(self) -> str:
        """Variant name (``"base"`` when none)."""
        return self._core.variant

    @property
    def variants(self) -> Tuple[str, ...]:
        """The variants the file defines (not including ``"base"``)."""
        return tuple(self._core.variants)

    @property
    def sweep_variants(self) -> Tuple[str, ...]:
        """The variants ``sweep()`` compares by default: the file's ``sweep_variants``."""
        return tuple(self._core.sweep_variants)

    @property
    def first_bending_hz(self) -> Optional[float]:
        """First symmetric bending frequency of the carbody in the coupled vehicle, Hz (None
        for a rigid carbody)."""
        return self._core.first_bending_hz

    @property
    def length_m(self) -> float:
        """Carbody length, m."""
        return self._core.length_m

    @property
    def positions(self) -> Mapping[str, float]:
        """The comfort positions: name → x (m along the carbody)."""
        return MappingProxyType(dict(self._core.positions))

    @property
    def bar_anchors_m(self) -> Tuple[float, ...]:
        """Bar anchor sections, m (empty without bars)."""
        return tuple(self._core.bar_anchors_m)

    @property
    def supports_m(self) -> Tuple[float, ...]:
        """Where the carbody is supported (bogie pivots or ground springs), m."""
        return tuple(self._core.supports_m)

    def modes(self) -> Modes:
        """The system modes (``railride modes``).

        Returns
        -------
        Modes

        Raises
        ------
        None; the modes were computed when the vehicle was built.

        Examples
        --------
        >>> modes = coach.modes()  # doctest: +SKIP
        >>> modes.to_pandas().head()  # doctest: +SKIP
        """
        ms = self._core.modes()
        return Modes(
            vehicle=self.name,
            variant=self.variant,
            frequency_hz=_array([m["frequency_hz"] for m in ms]),
            damping_ratio=_array([m["damping_ratio"] for m in ms]),
            share=_array([m["share"] for m in ms]),
            labels=tuple(m["label"] for m in ms),
            carbody_first_bending_hz=self.first_bending_hz,
        )

    def mode_shape(self, index: int, x_m) -> np.ndarray:
        """The carbody's vertical displacement in system mode ``index`` along the carbody.

        Parameters
        ----------
        index : int
            The mode, as ``modes()`` orders them.
        x_m : array_like (k,)
            Positions along the carbody, m (0 ≤ x ≤ ``length_m``).

        Returns
        -------
        ndarray (k,)
            The shape, turned real at its largest value and scaled to a largest magnitude 1.

        Raises
        ------
        TypeError
            ``index`` not an integer, ``x_m`` not numeric.
        ValueError
            ``x_m`` not 1-D or off the carbody, ``index`` beyond the modes.

        Examples
        --------
        >>> x = np.linspace(0, coach.length_m, 50)
        >>> w = coach.mode_shape(4, x)  # doctest: +SKIP
        """
        i = _int("index", index, minimum=0)
        return self._core.mode_shape(i, _vector("x_m", x_m))

    def frf(
        self,
        response_at_m: float,
        force_at_m: Optional[float] = None,
        speed_kmh: Optional[float] = None,
        fmin_hz: float = 0.5,
        fmax_hz: float = 80.0,
        points: int = 2000,
    ) -> FrequencyResponse:
        """The vertical acceleration's frequency response at ``response_at_m`` to a point
        force or to the track (``railride frf``).

        Parameters
        ----------
        response_at_m : float
            Response position along the carbody, m.
        force_at_m : float, optional
            A unit vertical force here (m): the accelerance, m/(N·s²).
        speed_kmh : float, optional
            Or the track input at this speed (km/h): acceleration per metre of irregularity,
            every wheelset with its delay. Give exactly one of the two.
        fmin_hz, fmax_hz : float
            The frequency range, Hz (log-spaced).
        points : int
            Number of frequencies.

        Returns
        -------
        FrequencyResponse

        Raises
        ------
        TypeError
            A number of another type.
        ValueError
            A position off the carbody, a bad range, both or neither input.

        Examples
        --------
        >>> h = coach.frf(13.0, force_at_m=13.0, fmin_hz=1, fmax_hz=40)  # doctest: +SKIP
        """
        r = self._core.frf(
            _real("response_at_m", response_at_m), _opt_real("force_at_m", force_at_m),
            _opt_real("speed_kmh", speed_kmh), _real("fmin_hz", fmin_hz),
            _real("fmax_hz", fmax_hz), _int("points", points, minimum=0),
        )
        nan = lambda v: np.nan if v is None else float(v)  # noqa: E731
        return FrequencyResponse(
            vehicle=r["vehicle"], variant=r["variant"], input=r["input"],
            force_at_m=nan(r["force_at_m"]), speed_kmh=nan(r["speed_kmh"]),
            response_at_m=r["response_at_m"], unit=r["unit"],
            frequency_hz=_frozen(r["frequency_hz"]), magnitude=_frozen(r["magnitude"]),
            phase_deg=_frozen(r["phase_deg"]),
            peak_frequency_hz=_array([p["frequency_hz"] for p in r["peaks"]]),
            peak_magnitude=_array([p["magnitude"] for p in r["peaks"]]),
            carbody_first_bending_hz=r["carbody_first_bending_hz"],
            nonlinear_note=r.get("nonlinear_note"),
        )

    def matrices(self) -> SystemMatrices:
        """The model as arrays: ``M, C, K, K_h, C_h, E_d, E_v`` and the coordinates' names
        (see :class:`SystemMatrices`). For a vehicle with non-linear elements, its linear part.

        Returns
        -------
        SystemMatrices

        Raises
        ------
        None.

        Examples
        --------
        >>> m = coach.matrices()  # doctest: +SKIP
        >>> m.M.shape, m.coordinates[:3]  # doctest: +SKIP
        """
        d = self._core.matrices()
        arrays = {k: _frozen(d[k]) for k in ("M", "C", "K", "K_h", "C_h", "E_d", "E_v", "C_z",
                                              "K_zz", "K_qz", "E_zd")}
        return SystemMatrices(**arrays, coordinates=tuple(d["coordinates"]),
                              internal_states=tuple(d["internal_states"]),
                              wheelset_offsets_m=_frozen(d["wheelset_offsets_m"]))

    def state_space(self, speed_kmh: float, outputs: Optional[Sequence[str]] = None) -> StateSpace:
        """The continuous state-space model ``(A, B, C, D)`` railride integrates, with the
        wheelset delays for ``speed_kmh`` (see :class:`StateSpace`).

        Parameters
        ----------
        speed_kmh : float
            Speed, km/h: fixes the delays ``τ_j = d_j/v`` between the wheelsets' inputs.
        outputs : sequence of str, optional
            Comfort positions (``"centre"``, ``"front-bogie"``, ``"rear-bogie"``, a sensor:
            its vertical acceleration, m/s²) or trace channels of the linear model
            (``"bogie-front_bounce_m"``). Default: every comfort position's acceleration.

        Returns
        -------
        StateSpace

        Raises
        ------
        TypeError
            ``speed_kmh`` not a number, ``outputs`` not a sequence of strings.
        ValueError
            An invalid speed, an unknown output, a vehicle without track input.

        Examples
        --------
        >>> from scipy import signal
        >>> ss = coach.state_space(200.0, outputs=["centre"])  # doctest: +SKIP
        >>> t, y, x = signal.lsim(tuple(ss), u, t, X0=ss.rest_state(u[0, :4]))  # doctest: +SKIP
        """
        v = _real("speed_kmh", speed_kmh)
        if not (np.isfinite(v) and v > 0):
            raise ValueError(f"options: field `speed_kmh` = {v}: must be a finite speed > 0 km/h")
        names = None if outputs is None else _strings("outputs", outputs)
        d = self._core.state_space(names)
        return StateSpace(
            A=_frozen(d["A"]), B=_frozen(d["B"]), C=_frozen(d["C"]), D=_frozen(d["D"]),
            states=tuple(d["states"]), inputs=tuple(d["inputs"]), outputs=tuple(d["outputs"]),
            output_units=tuple(d["output_units"]), speed_kmh=v,
            delays_s=_frozen(np.asarray(d["wheelset_offsets_m"]) / (v / 3.6)),
            _vehicle=self._core,
        )

    def __repr__(self) -> str:
        return f"Vehicle({self.name!r}, variant={self.variant!r})"


class Track:
    """A track file (``tracks/*.toml``): a PSD with its wavelength band (or a measured
    profile) and defects.

    Parameters
    ----------
    path : str or os.PathLike
        The track file.

    Raises
    ------
    TypeError
        ``path`` of another type.
    ValueError
        An invalid or missing file.

    Examples
    --------
    >>> track = railride.Track("tracks/ore-b176-low.toml")
    """

    __slots__ = ("_core",)

    def __init__(self, path):
        self._core = _railride.Track(_path("path", path))

    @classmethod
    def from_toml(cls, text: str, name: str = "track.toml") -> "Track":
        """A track from the text of a track file.

        Parameters
        ----------
        text : str
            The TOML text.
        name : str, default "track.toml"
            Names it in errors (stem = track name).

        Returns
        -------
        Track

        Raises
        ------
        TypeError
            An argument of another type.
        ValueError
            Invalid text.

        Examples
        --------
        >>> t = railride.Track.from_toml(open("tracks/ore-b176-low.toml").read())  # doctest: +SKIP
        """
        t = cls.__new__(cls)
        t._core = _railride.Track.from_toml(_str("text", text), _str("name", name))
        return t

    @property
    def name(self) -> str:
        """File stem, e.g. ``"ore-b176-low"``."""
        return self._core.name

    def profile(self, length_m: float, seed: int = 1,
                spacing_m: Optional[float] = None) -> Tuple[np.ndarray, np.ndarray]:
        """The synthesised profile (the rows of ``railride track --csv``).

        Parameters
        ----------
        length_m : float
            Length, m.
        seed : int, default 1
            Seed of the random phases.
        spacing_m : float, optional
            Grid spacing, m (default: the track's).

        Returns
        -------
        x_m, z_m : ndarray
            Positions and vertical irregularity, m.

        Raises
        ------
        TypeError
            A number of another type.
        ValueError
            A length or spacing ≤ 0.

        Examples
        --------
        >>> x, z = track.profile(500.0, seed=7)
        """
        return self._core.profile(_real("length_m", length_m), _int("seed", seed, minimum=0),
                                  _opt_real("spacing_m", spacing_m))

    def __repr__(self) -> str:
        return f"Track({self.name!r})"


# ---------------------------------------------------------------------------------------------
# Runs.


@dataclass(frozen=True, repr=False)
class Simulation(_Display):
    """One time-domain run (``railride simulate``).

    Attributes
    ----------
    vehicle, variant, track : str
        What ran.
    seed : int
        Track seed.
    speed_kmh : float
        Speed, km/h.
    duration_s : float
        Recorded duration, s.
    fs : float
        Sample rate, Hz.
    integrator : str
        ``exact`` or ``newmark``.
    settle_s : float
        Simulated and discarded before the record, s.
    carbody_first_bending_hz : float or None
        First symmetric bending frequency, Hz.
    positions : Mapping[str, PositionComfort]
        The comfort indices per position.
    t : ndarray
        Sample times from the record's start, s.
    channels : Mapping[str, ndarray]
        The kept trace channels by column name (unit in the name: ``centre_az_m_s2``).
    bars : Mapping or None
        The bars' loads (``force_rms_n``, ``stress_peak_pa``, ``damage_per_hour``, …) or None
        without elastic bars.

    Examples
    --------
    >>> run = railride.simulate(coach, track, 200, duration_s=30)  # doctest: +SKIP
    >>> run.positions["centre"].n_mvz, run["centre_az_m_s2"]  # doctest: +SKIP
    """

    vehicle: str
    variant: str
    track: str
    seed: int
    speed_kmh: float
    duration_s: float
    fs: float
    integrator: str
    settle_s: float
    carbody_first_bending_hz: Optional[float]
    positions: Mapping[str, PositionComfort]
    t: np.ndarray
    channels: Mapping[str, np.ndarray]
    bars: Optional[Mapping[str, Any]]

    def __getitem__(self, channel: str) -> np.ndarray:
        return self.channels[channel]

    def _title(self):
        return (f"Simulation({self.vehicle}/{self.variant} on {self.track}, seed {self.seed}, "
                f"{self.speed_kmh:g} km/h, {self.duration_s:g} s at {self.fs:g} Hz, "
                f"{len(self.channels)} channels)")

    def _rows(self):
        return [("settle_s", self.settle_s), ("carbody_first_bending_hz", self.carbody_first_bending_hz)]

    def _table(self):
        return _comfort_table(self.positions)

    def to_pandas(self, what: str = "trace"):
        """The trace or the comfort indices as a DataFrame.

        Parameters
        ----------
        what : {"trace", "comfort"}
            ``"trace"``: one row per sample, a column per kept channel, indexed by ``t_s``;
            ``"comfort"``: one row per position.

        Returns
        -------
        pandas.DataFrame

        Raises
        ------
        ValueError
            Another ``what``.

        Examples
        --------
        >>> run.to_pandas()["centre_az_m_s2"].std()  # doctest: +SKIP
        """
        pd = _pandas()
        if what == "trace":
            return pd.DataFrame(dict(self.channels), index=pd.Index(self.t, name="t_s"))
        if what == "comfort":
            return _comfort_frame(self.positions)
        raise ValueError(f"what must be 'trace' or 'comfort', not {what!r}")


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
    """One time-domain run of ``vehicle`` over ``track`` (``railride simulate``).

    Parameters
    ----------
    vehicle : Vehicle
    track : Track
    speed_kmh : float
        Speed, km/h.
    duration_s : float, default 300
        Recorded duration, s (at least one 5-s comfort block).
    seed : int, default 1
        Track seed.
    sample_rate_hz : float, default 1000
        Integration and sample rate, Hz.
    channels : sequence of str, optional
        Trace columns to keep (None: all). The track input is ``ws1_eta_m`` … and
        ``ws1_slope`` … (``η̇_j = v·slope_j``).
    integrator : {"exact", "newmark"}
        Exact discretisation (first-order hold on the track input) or HHT-α.
    hht_alpha : float, default 0
        HHT-α's α (``newmark`` only).
    settle_s : float, optional
        Simulated and discarded before the record, s (default: seven time constants of the
        slowest mode, at least 3 s). ``0`` records from the static equilibrium on.

    Returns
    -------
    Simulation

    Raises
    ------
    TypeError
        An argument of another type (``simulate(coach, track, speed_kmh="250")``).
    ValueError
        An invalid value (named by its argument), an unknown channel.

    Examples
    --------
    >>> run = railride.simulate(coach, track, speed_kmh=250, duration_s=60, seed=1)  # doctest: +SKIP
    >>> run.positions["centre"].n_mvz  # doctest: +SKIP
    """
    result, t, chans = _railride._simulate(
        _core("vehicle", vehicle, Vehicle),
        _core("track", track, Track),
        _real("speed_kmh", speed_kmh),
        _real("duration_s", duration_s),
        _int("seed", seed, minimum=0),
        _real("sample_rate_hz", sample_rate_hz),
        None if channels is None else _strings("channels", channels),
        _str("integrator", integrator),
        _real("hht_alpha", hht_alpha),
        _opt_real("settle_s", settle_s),
    )
    for a in chans.values():
        a.setflags(write=False)
    t.setflags(write=False)
    return Simulation(
        vehicle=result["vehicle"], variant=result["variant"], track=result["track"],
        seed=result["seed"], speed_kmh=result["speed_kmh"], duration_s=result["duration_s"],
        fs=result["sample_rate_hz"], integrator=result["integrator"], settle_s=result["settle_s"],
        carbody_first_bending_hz=result["carbody_first_bending_hz"],
        positions=_positions(result["positions"]), t=t, channels=MappingProxyType(chans),
        bars=None if result.get("bars") is None else MappingProxyType(result["bars"]),
    )


@dataclass(frozen=True, repr=False)
class Spectrum(_Display):
    """The spectral (frequency-domain) response and its comfort indices (``railride
    spectrum``): the acceleration PSD ``|Σ_j H_j e^{−iωτ_j}|²·G_η`` at each position.

    Attributes
    ----------
    vehicle, variant, track : str
        What was computed.
    speed_kmh : float
        Speed, km/h.
    method : str
        ``spectral`` or ``spectral-linearised``.
    frequency_hz : ndarray
        The frequency grid, Hz.
    psd, psd_wb : Mapping[str, ndarray]
        One-sided acceleration PSD per position, (m/s²)²/Hz, unweighted and EN 12299
        Wb-weighted.
    positions : Mapping[str, PositionComfort]
        The indices per position.
    carbody_first_bending_hz : float or None
        First symmetric bending frequency, Hz.
    bar_force_rms_n : float
        rms axial force of a bar, N (NaN without elastic bars).
    linearisation : Mapping or None
        For ``linearise=True``: the statistical linearisation's iterations and convergence.
    nonlinear_note : str or None
        For a vehicle with non-linear elements computed linearly.

    Examples
    --------
    >>> s = railride.spectrum(coach, track, 250)  # doctest: +SKIP
    >>> s.positions["centre"].n_mvz, s.psd_wb["centre"].max()  # doctest: +SKIP
    """

    vehicle: str
    variant: str
    track: str
    speed_kmh: float
    method: str
    frequency_hz: np.ndarray
    psd: Mapping[str, np.ndarray]
    psd_wb: Mapping[str, np.ndarray]
    positions: Mapping[str, PositionComfort]
    carbody_first_bending_hz: Optional[float]
    bar_force_rms_n: float
    linearisation: Optional[Mapping[str, Any]]
    nonlinear_note: Optional[str]

    def _title(self):
        return (f"Spectrum({self.vehicle}/{self.variant} on {self.track}, {self.speed_kmh:g} km/h, "
                f"{self.method}, {self.frequency_hz.size} frequencies)")

    def _rows(self):
        return [("carbody_first_bending_hz", self.carbody_first_bending_hz),
                ("bar_force_rms_n", self.bar_force_rms_n)]

    def _table(self):
        return _comfort_table(self.positions)

    def to_pandas(self, what: str = "psd"):
        """The PSDs or the comfort indices as a tidy DataFrame.

        Parameters
        ----------
        what : {"psd", "comfort"}
            ``"psd"``: one row per position and frequency (``position``, ``frequency_hz``,
            ``psd``, ``psd_wb``); ``"comfort"``: one row per position.

        Returns
        -------
        pandas.DataFrame

        Raises
        ------
        ValueError
            Another ``what``.

        Examples
        --------
        >>> s.to_pandas().query("position == 'centre'")  # doctest: +SKIP
        """
        pd = _pandas()
        if what == "psd":
            return pd.concat([
                pd.DataFrame({"position": name, "frequency_hz": self.frequency_hz,
                              "psd": self.psd[name], "psd_wb": self.psd_wb[name]})
                for name in self.psd
            ], ignore_index=True)
        if what == "comfort":
            return _comfort_frame(self.positions)
        raise ValueError(f"what must be 'psd' or 'comfort', not {what!r}")


def spectrum(vehicle: Vehicle, track: Track, speed_kmh: float, linearise: bool = False) -> Spectrum:
    """The comfort indices and acceleration PSDs of the spectral response (``railride
    spectrum``): fast, no randomness, the value the time-domain runs converge to.

    Parameters
    ----------
    vehicle : Vehicle
    track : Track
    speed_kmh : float
        Speed, km/h.
    linearise : bool, default False
        Bump stops and damper curves by statistical linearisation at the response rms
        (``--linearise``); else their linear part.

    Returns
    -------
    Spectrum

    Raises
    ------
    TypeError
        An argument of another type.
    ValueError
        An invalid speed, a vehicle without track input.

    Examples
    --------
    >>> s = railride.spectrum(coach, track, speed_kmh=250)  # doctest: +SKIP
    """
    r, spectra = _railride._spectrum(_core("vehicle", vehicle, Vehicle), _core("track", track, Track),
                                     _real("speed_kmh", speed_kmh), _bool("linearise", linearise))
    names = list(spectra)
    grid = spectra[names[0]]["frequency_hz"] if names else np.zeros(0)
    for n in names:
        # One grid for every position (the library evaluates them on one).
        assert np.array_equal(spectra[n]["frequency_hz"], grid)
        for k in ("psd", "psd_wb"):
            spectra[n][k].setflags(write=False)
    lin = r.get("linearisation")
    return Spectrum(
        vehicle=r["vehicle"], variant=r["variant"], track=r["track"], speed_kmh=r["speed_kmh"],
        method=r["method"], frequency_hz=_frozen(grid),
        psd=MappingProxyType({n: spectra[n]["psd"] for n in names}),
        psd_wb=MappingProxyType({n: spectra[n]["psd_wb"] for n in names}),
        positions=_positions(r["positions"]),
        carbody_first_bending_hz=r["carbody_first_bending_hz"],
        bar_force_rms_n=np.nan if r.get("bar_force_rms_n") is None else float(r["bar_force_rms_n"]),
        linearisation=None if lin is None else MappingProxyType(lin),
        nonlinear_note=r.get("nonlinear_note"),
    )


# ---------------------------------------------------------------------------------------------
# Sweeps.

_SWEEP_METRICS = ("n_mvz", "n_mvz_sd", "rms_wb_m_s2", "wz", "a_w_iso", "n_mvz_change_pct",
                  "rms_wb_change_pct", "wz_change_pct", "a_w_iso_change_pct")


@dataclass(frozen=True, repr=False)
class SweepRun(_Display):
    """One run of a sweep.

    Attributes
    ----------
    run : int
        Index in the plan.
    variant : str
        Variant.
    speed_kmh : float
        Speed, km/h.
    seed : int or None
        Track seed (None for the spectral method, which has no randomness).
    duration_s : float
        Recorded duration, s (NaN for the spectral method).
    carbody_first_bending_hz : float or None
        First symmetric bending frequency, Hz.
    positions : Mapping[str, PositionComfort]
        The indices per position (the sweep's subset of fields; the others NaN or "").

    Examples
    --------
    >>> result.runs[0].positions["centre"].n_mvz  # doctest: +SKIP
    """

    run: int
    variant: str
    speed_kmh: float
    seed: Optional[int]
    duration_s: float
    carbody_first_bending_hz: Optional[float]
    positions: Mapping[str, Mapping[str, Any]]


@dataclass(frozen=True, repr=False)
class SweepResult(_Display):
    """Speeds × variants × seeds (``railride sweep``). The seed-averaged comparison is held as
    arrays indexed ``[variant, speed, position]`` in the order of ``variants``,
    ``speeds_kmh`` and ``position_names``.

    Attributes
    ----------
    vehicle, track, method : str
        What ran, and ``time`` or ``spectral``.
    variants : tuple of str
        The variants compared (``base`` first when it ran).
    speeds_kmh : ndarray
        Speeds, km/h.
    seeds : tuple of int
        Seeds run per speed and variant (time method).
    position_names : tuple of str
        Comfort positions.
    bending_hz : ndarray
        First symmetric bending frequency per variant, Hz (NaN: rigid carbody).
    n_mvz, n_mvz_sd, rms_wb_m_s2, wz, a_w_iso : ndarray (variants, speeds, positions)
        Seed means (and ``N_MV^Z``'s standard deviation over seeds, 0 for one seed).
    n_mvz_change_pct, rms_wb_change_pct, wz_change_pct, a_w_iso_change_pct : ndarray
        Change against ``base`` at the same speed and position, % (NaN where not applicable:
        ``base`` itself, or no ``base`` in the sweep).
    runs : tuple of SweepRun
        Every run.
    results_sha256 : str
        Digest of the results (equal for equal numbers, whatever ``jobs``).

    Examples
    --------
    >>> r = railride.sweep(coach, track, speeds="160:300:20", method="spectral")  # doctest: +SKIP
    >>> r.n_mvz[r.variants.index("bars-12hz"), :, 0]  # centre, every speed  # doctest: +SKIP
    """

    vehicle: str
    track: str
    method: str
    variants: Tuple[str, ...]
    speeds_kmh: np.ndarray
    seeds: Tuple[int, ...]
    position_names: Tuple[str, ...]
    bending_hz: np.ndarray
    n_mvz: np.ndarray
    n_mvz_sd: np.ndarray
    rms_wb_m_s2: np.ndarray
    wz: np.ndarray
    a_w_iso: np.ndarray
    n_mvz_change_pct: np.ndarray
    rms_wb_change_pct: np.ndarray
    wz_change_pct: np.ndarray
    a_w_iso_change_pct: np.ndarray
    runs: Tuple[SweepRun, ...]
    results_sha256: str
    _comparison: Tuple[Mapping[str, Any], ...] = field(default=(), compare=False)

    @classmethod
    def _from(cls, out: Mapping[str, Any]) -> "SweepResult":
        plan = out["plan"]
        variants = tuple(plan["variants"])
        speeds = [float(s) for s in plan["speeds_kmh"]]
        spectral = plan["method"] == "spectral"
        runs = tuple(
            SweepRun(
                run=r["run"], variant=r["variant"], speed_kmh=r["speed_kmh"],
                seed=None if spectral else r["seed"],
                duration_s=np.nan if spectral else r["duration_s"],
                carbody_first_bending_hz=r["carbody_first_bending_hz"],
                positions=MappingProxyType({p["name"]: MappingProxyType(
                    {k: v for k, v in p.items() if k != "name"}) for p in r["positions"]}),
            )
            for r in out["runs"]
        )
        names: List[str] = []
        for c in out["comparison"]:
            if c["position"] not in names:
                names.append(c["position"])
        shape = (len(variants), len(speeds), len(names))
        arrays = {k: np.full(shape, np.nan) for k in _SWEEP_METRICS}
        for c in out["comparison"]:
            i = (variants.index(c["variant"]), speeds.index(float(c["speed_kmh"])),
                 names.index(c["position"]))
            for k in _SWEEP_METRICS:
                if c[k] is not None:
                    arrays[k][i] = c[k]
        for a in arrays.values():
            a.setflags(write=False)
        return cls(
            vehicle=plan["vehicle"], track=plan["track"], method=plan["method"],
            variants=variants, speeds_kmh=_frozen(np.array(speeds)),
            seeds=tuple(plan["seeds"]), position_names=tuple(names),
            bending_hz=_array(out["bending_hz"]), **arrays, runs=runs,
            results_sha256=out.get("results_sha256", ""),
            _comparison=tuple(MappingProxyType(c) for c in out["comparison"]),
        )

    def _title(self):
        seeds = f" × {len(self.seeds)} seeds" if self.method == "time" else ""
        return (f"SweepResult({self.vehicle} on {self.track}, {self.method} method: "
                f"{len(self.variants)} variants × {self.speeds_kmh.size} speeds{seeds} = "
                f"{len(self.runs)} runs)")

    def _rows(self):
        return [("variants", self.variants), ("speeds_kmh", self.speeds_kmh),
                ("position_names", self.position_names)]

    def _table(self):
        # N_MV^Z at the first position (the centre), variants as rows, a few speeds.
        k = list(range(self.speeds_kmh.size))
        if len(k) > 6:
            k = [k[0], k[len(k) // 3], k[2 * len(k) // 3], k[-1]]
        head = [f"N_MV^Z {self.position_names[0] if self.position_names else ''} @ km/h"] + [
            f"{self.speeds_kmh[j]:g}" for j in k]
        rows = [[v] + [float(self.n_mvz[i, j, 0]) for j in k] for i, v in enumerate(self.variants)]
        return (head, rows) if self.position_names else None

    def to_pandas(self, what: str = "runs"):
        """The sweep as a tidy DataFrame.

        Parameters
        ----------
        what : {"runs", "comparison"}
            ``"runs"``: one row per run and position (``run``, ``variant``, ``speed_kmh``,
            ``seed``, ``position``, ``x_m`` and the indices); ``"comparison"``: one row per
            variant, speed and position with the seed means and the changes against base (%,
            NaN where not applicable).

        Returns
        -------
        pandas.DataFrame

        Raises
        ------
        ValueError
            Another ``what``.

        Examples
        --------
        >>> r.to_pandas("comparison").query("position == 'centre'")  # doctest: +SKIP
        """
        pd = _pandas()
        if what == "runs":
            rows = []
            for r in self.runs:
                head = {"run": r.run, "variant": r.variant, "speed_kmh": r.speed_kmh,
                        "seed": r.seed, "duration_s": r.duration_s,
                        "carbody_first_bending_hz": r.carbody_first_bending_hz}
                for name, p in r.positions.items():
                    rows.append({**head, "position": name, **p})
            return pd.DataFrame(rows)
        if what == "comparison":
            head = ["variant", "speed_kmh", "position", "seeds"]
            cols = head + [k for k in (self._comparison[0] if self._comparison else {})
                           if k not in head]
            rows = [{k: (np.nan if c[k] is None else c[k]) for k in cols} for c in self._comparison]
            return pd.DataFrame(rows, columns=cols)
        raise ValueError(f"what must be 'runs' or 'comparison', not {what!r}")


def _speeds(speeds: Any) -> Union[str, List[float]]:
    if isinstance(speeds, str):
        return speeds
    if isinstance(speeds, bytes):
        raise TypeError("speeds must be 'A:B:STEP' or a 1-D array of km/h, not bytes")
    if isinstance(speeds, numbers.Real) and not isinstance(speeds, bool):
        return [float(speeds)]
    return _vector("speeds", speeds).tolist()


def sweep(
    vehicle: Vehicle,
    track: Track,
    speeds: Union[str, Sequence[float], np.ndarray] = "20:300:10",
    variants: Union[None, str, Sequence[str]] = None,
    seeds: int = 1,
    seed: int = 1,
    method: str = "time",
    duration_s: float = 300.0,
    sample_rate_hz: float = 1000.0,
    jobs: Optional[int] = None,
) -> SweepResult:
    """Speeds × variants × seeds in parallel (``railride sweep``).

    Parameters
    ----------
    vehicle : Vehicle
        Any variant of the vehicle file (the file is read again for its variants; it must
        exist on disk).
    track : Track
    speeds : str or array_like, default "20:300:10"
        ``"A:B:STEP"`` (km/h, inclusive) or the speeds, km/h.
    variants : str or sequence of str, optional
        Default: the file's ``sweep_variants`` (``vehicle.sweep_variants``, the CLI's
        ``--variants default``). ``"all"``: base and every variant; or names (``"base"`` =
        the base vehicle), as a list or a comma-separated string.
    seeds : int, default 1
        Seeds per speed and variant (time method): ``seed, seed+1, …``.
    seed : int, default 1
        The first seed.
    method : {"time", "spectral"}
        Time-domain runs or the spectral method (fast, seed-free).
    duration_s : float, default 300
        Recorded duration per time-domain run, s.
    sample_rate_hz : float, default 1000
        Sample rate of time-domain runs, Hz.
    jobs : int, optional
        Worker threads (None: all cores). The results do not depend on it.

    Returns
    -------
    SweepResult

    Raises
    ------
    TypeError
        An argument of another type.
    ValueError
        Invalid speeds (named ``speeds``), unknown variants, bad counts, a 2-D ``speeds``.

    Examples
    --------
    >>> r = railride.sweep(coach, track, speeds="160:300:20", method="spectral")  # doctest: +SKIP
    >>> r.to_pandas("comparison").head()  # doctest: +SKIP
    """
    if variants is None:
        variants = "default"
    elif not isinstance(variants, str):
        variants = ",".join(_strings("variants", variants))
    out = _railride._sweep(
        _core("vehicle", vehicle, Vehicle), _core("track", track, Track), _speeds(speeds),
        variants, _int("seeds", seeds, minimum=1), _int("seed", seed, minimum=0),
        _str("method", method), _real("duration_s", duration_s),
        _real("sample_rate_hz", sample_rate_hz),
        None if jobs is None else _int("jobs", jobs, minimum=1),
    )
    return SweepResult._from(out)


@dataclass(frozen=True)
class StudyResult(_Display):
    """A parameter study (``railride study``): speeds × variants × parameter sets.

    Attributes
    ----------
    vehicle, track, method : str
    variants : tuple of str
    speeds_kmh : ndarray
    parameters : tuple of str
        The parameters' paths, grid ones first: the columns of ``sets``.
    sets : ndarray (sets + one-at-a-time sets, parameters)
        Every set's values; the first ``n_sets`` are the population, the rest the
        one-at-a-time sets (medians, then each sampled parameter at its P5 and P95).
    n_sets : int
    failed_runs : int
        Runs whose set made the model invalid or that failed numerically.
    plan : Mapping
        The plan as ``railride study --output`` writes it.
    results_sha256 : str

    Examples
    --------
    >>> r = railride.study(coach, track, samples={"carbody.mass_kg": "normal(34000,1700)"}, n=64)  # doctest: +SKIP
    >>> r.to_pandas("answers").query("index == 'n_mvz'")  # doctest: +SKIP
    """

    vehicle: str
    track: str
    method: str
    variants: Tuple[str, ...]
    speeds_kmh: np.ndarray
    parameters: Tuple[str, ...]
    sets: np.ndarray
    n_sets: int
    failed_runs: int
    plan: Mapping[str, Any]
    results_sha256: str
    _runs: Tuple[Mapping[str, Any], ...] = field(default=(), compare=False)
    _answers: Tuple[Mapping[str, Any], ...] = field(default=(), compare=False)

    @classmethod
    def _from(cls, out: Mapping[str, Any]) -> "StudyResult":
        plan = out["plan"]
        sets = np.array(out["sets"], dtype=float).reshape(len(out["sets"]), len(plan["parameters"]))
        sets.setflags(write=False)
        speeds = np.array(plan["speeds_kmh"], dtype=float)
        speeds.setflags(write=False)
        return cls(
            vehicle=plan["vehicle"], track=plan["track"], method=plan["method"],
            variants=tuple(plan["variants"]), speeds_kmh=speeds,
            parameters=tuple(p["path"] for p in plan["parameters"]), sets=sets,
            n_sets=plan["sets"], failed_runs=out["failed_runs"],
            plan=MappingProxyType(plan), results_sha256=out["results_sha256"],
            _runs=tuple(out["runs"]), _answers=tuple(out["answers"]),
        )

    def _title(self):
        return (f"StudyResult({self.vehicle}: {len(self.variants)} variants × {len(self.speeds_kmh)} "
                f"speeds × {self.n_sets} sets, {self.failed_runs} failed runs)")

    def _rows(self):
        return [("parameters", ", ".join(self.parameters)), ("method", self.method)]

    def _table(self):
        rows = [[a["variant"], a["speed_kmh"], a["position"],
                 a["value"]["mean"] if a["value"] else float("nan"),
                 a["benefit"]["mean"] if a["benefit"] else float("nan"),
                 a["probability_better"] if a["probability_better"] is not None else float("nan")]
                for a in self._answers if a["index"] == "n_mvz"]
        return (["variant", "speed_kmh", "position", "n_mvz mean", "benefit mean", "P(better)"], rows)

    def answers(self) -> Tuple[Mapping[str, Any], ...]:
        """The answers as ``railride study --output`` writes them (one mapping per variant,
        speed, position and index)."""
        return self._answers

    def to_pandas(self, what: str = "runs"):
        """A tidy frame.

        Parameters
        ----------
        what : {"runs", "answers", "sensitivity"}
            ``runs``: one row per run and position, the set's parameters as columns.
            ``answers``: one row per variant, speed, position and index (mean, std, P5, P50,
            P95 of the index and of the benefit, probability better). ``sensitivity``: one row
            per answer and parameter (SRC, S1, ST and their half-widths, of the index and of
            the benefit).

        Returns
        -------
        pandas.DataFrame
        """
        pd = _pandas()
        if what == "runs":
            rows = []
            for r in self._runs:
                values = dict(zip(self.parameters, self.sets[r["set"]].tolist()))
                base = {"run": r["run"], "set": r["set"], "oat": r["set"] >= self.n_sets,
                        "variant": r["variant"], "speed_kmh": r["speed_kmh"], "seed": r["seed"],
                        **values, "error": r.get("error")}
                if not r["positions"]:
                    rows.append({**base, "position": None})
                for p in r["positions"]:
                    rows.append({**base, "position": p["name"],
                                 **{k: v for k, v in p.items() if k != "name"}})
            return pd.DataFrame(rows)
        if what == "answers":
            rows = []
            for a in self._answers:
                row = {k: a[k] for k in ("variant", "speed_kmh", "position", "index", "failed_sets",
                                         "probability_better")}
                for part in ("value", "benefit", "benefit_pct"):
                    for k, v in (a[part] or {}).items():
                        row[f"{part}_{k}"] = v
                rows.append(row)
            return pd.DataFrame(rows)
        if what == "sensitivity":
            rows = []
            for a in self._answers:
                for of in ("sensitivity", "benefit_sensitivity"):
                    for q in a[of]:
                        rows.append({"variant": a["variant"], "speed_kmh": a["speed_kmh"],
                                     "position": a["position"], "index": a["index"],
                                     "of": "index" if of == "sensitivity" else "benefit", **q})
            return pd.DataFrame(rows)
        raise ValueError(f"what must be 'runs', 'answers' or 'sensitivity', not {what!r}")


def study(
    vehicle: Vehicle,
    track: Track,
    speeds: Union[str, Sequence[float], np.ndarray] = "250",
    variants: Union[None, str, Sequence[str]] = ("base", "bars-12hz"),
    params: Optional[Mapping[str, str]] = None,
    samples: Optional[Mapping[str, str]] = None,
    n: int = 256,
    design: str = "lhs",
    sobol: bool = False,
    seed: int = 1,
    log: bool = False,
    method: str = "spectral",
    seeds: int = 1,
    duration_s: float = 60.0,
    sample_rate_hz: float = 1000.0,
    jobs: Optional[int] = None,
) -> StudyResult:
    """A parameter study (``railride study``): grids and sampled distributions of parameter
    paths (``Vehicle.parameters()``), speeds × variants × sets, in parallel.

    Parameters
    ----------
    vehicle : Vehicle
        Any variant of the vehicle file (read again from disk); its ``params`` apply to every
        set.
    track : Track
    speeds : str or array_like, default "250"
        ``"A:B:STEP"`` or one speed (km/h), or the speeds.
    variants : str or sequence of str, default ("base", "bars-12hz")
        As ``sweep``'s (``"default"``, ``"all"``, or names).
    params : mapping of str to str, optional
        Grid parameters, path → ``"A:B:N"`` or ``"a,b,c"`` (cartesian product).
    samples : mapping of str to str, optional
        Sampled parameters, path → ``"normal(μ,σ)"``, ``"uniform(a,b)"``,
        ``"lognormal(μ,σ)"`` (of ln x) or ``"triangular(a,c,b)"``.
    n : int, default 256
        Draws (with ``sobol``: base rows, ``n·(d + 2)`` sets).
    design : {"lhs", "sobol", "random"}
    sobol : bool
        A Saltelli design: Sobol' indices.
    seed : int, default 1
        The design's seed (and the first time-domain seed).
    log : bool
        Geometric ``A:B:N`` grids.
    method : {"spectral", "time"}
    seeds, duration_s, sample_rate_hz
        Time method: seeds per run, duration, sample rate.
    jobs : int, optional
        Worker threads; the results do not depend on it.

    Returns
    -------
    StudyResult

    Raises
    ------
    TypeError
        An argument of another type.
    ValueError
        An unknown path (the message names the closest), an invalid distribution or grid,
        too many sets.
    """
    if variants is None:
        variants = "default"
    elif not isinstance(variants, str):
        variants = ",".join(_strings("variants", variants))
    for name, value in (("params", params), ("samples", samples)):
        if value is not None and not isinstance(value, Mapping):
            raise TypeError(f"{name} must be a mapping of paths to strings, not {type(value).__name__}")
    grid = [f"{_str('params key', k)}={_str(f'params[{k!r}]', v)}" for k, v in (params or {}).items()]
    sampled = [f"{_str('samples key', k)}~{_str(f'samples[{k!r}]', v)}" for k, v in (samples or {}).items()]
    out = _railride._study(
        _core("vehicle", vehicle, Vehicle), _core("track", track, Track),
        _speeds(speeds), variants, grid, sampled,
        _int("n", n, minimum=1), _str("design", design), _bool("sobol", sobol),
        _int("seed", seed, minimum=0), _bool("log", log), _str("method", method),
        _int("seeds", seeds, minimum=1), _real("duration_s", duration_s),
        _real("sample_rate_hz", sample_rate_hz),
        None if jobs is None else _int("jobs", jobs, minimum=1),
    )
    return StudyResult._from(out)


@dataclass(frozen=True)
class IdentifyResult(_Display):
    """Model updating from a test (``railride identify``): the report.

    Attributes
    ----------
    vehicle, targets_file : str
    parameters : tuple of Mapping
        Each free parameter: ``path``, ``unit``, ``start``, ``value``, ``change_percent``,
        ``standard_error``, bounds, ``at_bound``.
    targets : tuple of Mapping
        Each target: measured, sigma, model value at the start and at the optimum, normalised
        residuals, the matched mode.
    correlation : ndarray (parameters, parameters)
        Correlation matrix of the identified parameters (NaN where undetermined).
    warnings : tuple of str
        Identifiability warnings (none: the targets determine the parameters).
    evaluations : int
        Model evaluations of the fit.
    report : Mapping
        The whole report, as ``railride identify --json`` writes it.
    """

    vehicle: str
    targets_file: str
    parameters: Tuple[Mapping[str, Any], ...]
    targets: Tuple[Mapping[str, Any], ...]
    correlation: np.ndarray
    warnings: Tuple[str, ...]
    evaluations: int
    report: Mapping[str, Any]

    @classmethod
    def _from(cls, out: Mapping[str, Any]) -> "IdentifyResult":
        st = out.get("statistics") or {}
        corr = st.get("correlation") or []
        n = len(out["parameters"])
        c = np.array([[np.nan if v is None else v for v in row] for row in corr], dtype=float).reshape(n, n) \
            if corr else np.full((n, n), np.nan)
        c.setflags(write=False)
        return cls(
            vehicle=out["vehicle"], targets_file=out["targets_file"],
            parameters=tuple(MappingProxyType(p) for p in out["parameters"]),
            targets=tuple(MappingProxyType(t) for t in out["targets"]),
            correlation=c, warnings=tuple(str(w) for w in st.get("warnings", [])),
            evaluations=out["evaluations"], report=MappingProxyType(out),
        )

    def _title(self):
        return f"IdentifyResult({self.vehicle} from {self.targets_file}: {len(self.parameters)} parameters)"

    def _rows(self):
        return [("evaluations", self.evaluations), ("warnings", "; ".join(self.warnings) or "none")]

    def _table(self):
        return (["path", "start", "value", "change_%", "std_error"],
                [[p["path"], p["start"], p["value"], p["change_percent"], p["standard_error"]]
                 for p in self.parameters])

    def to_pandas(self, what: str = "parameters"):
        """``parameters`` (one row per free parameter) or ``targets`` (one row per target).

        Returns
        -------
        pandas.DataFrame
        """
        if what not in ("parameters", "targets"):
            raise ValueError(f"what must be 'parameters' or 'targets', not {what!r}")
        return _pandas().DataFrame([dict(r) for r in getattr(self, what)])


def identify(vehicle, targets, free: Sequence[str] = (), validate=None, output=None) -> IdentifyResult:
    """Identifies parameters of a vehicle file from measured targets (``railride identify``).

    Parameters
    ----------
    vehicle : str or os.PathLike
        The vehicle file.
    targets : str or os.PathLike
        The targets file (measured frequencies, damping ratios, FRF peaks or curves, and the
        free parameters).
    free : sequence of str, optional
        ``PATH[=LO:HI]`` free parameters, added to or replacing the file's ``[[free]]``.
    validate : str or os.PathLike, optional
        Targets not fitted, evaluated on the updated model.
    output : str or os.PathLike, optional
        Write the updated vehicle file here.

    Returns
    -------
    IdentifyResult

    Raises
    ------
    TypeError
        An argument of another type.
    ValueError
        Invalid targets or vehicle file, an unknown path, bounds excluding the start (the
        message names the file, the field and the rule).

    Examples
    --------
    >>> r = railride.identify("vehicles/demonstrator.toml", "examples/demonstrator-test.toml")  # doctest: +SKIP
    >>> r.to_pandas()  # doctest: +SKIP
    """
    out = _railride._identify(
        _path("vehicle", vehicle), _path("targets", targets), _strings("free", list(free)),
        None if validate is None else _path("validate", validate),
        None if output is None else _path("output", output),
    )
    return IdentifyResult._from(out)


# ---------------------------------------------------------------------------------------------
# Comfort of given signals.


def comfort(signal, fs: float, axis: str = "z") -> Union[PositionComfort, AxisComfort]:
    """Comfort indices of one acceleration signal, as ``railride comfort`` evaluates a CSV
    column.

    Parameters
    ----------
    signal : array_like (n,)
        Acceleration, m/s², at least one 5-s block long.
    fs : float
        Sample rate, Hz (above 200 Hz: the weightings' 100 Hz band limit below Nyquist).
    axis : {"z", "y", "x"}
        ``"z"``: the vertical indices (Wb, Wk, Sperling); ``"x"``/``"y"``: the EN 12299 Wd
        statistics.

    Returns
    -------
    PositionComfort or AxisComfort
        For ``"z"`` and for ``"x"``/``"y"``.

    Raises
    ------
    TypeError
        ``signal`` not numeric, ``fs`` not a number, ``axis`` not a string.
    ValueError
        ``signal`` not 1-D or shorter than a 5-s block, ``fs`` too low, another axis.

    Examples
    --------
    >>> fs = 500.0
    >>> t = np.arange(int(30 * fs)) / fs
    >>> railride.comfort(np.sin(2 * np.pi * 5 * t), fs).n_mvz  # doctest: +SKIP
    """
    a = _vector("signal", signal)
    ax = _str("axis", axis)
    r = _railride._comfort([("signal", a, ax)], _real("fs", fs))
    if r["positions"]:
        return PositionComfort._from(r["positions"][0])
    return AxisComfort._from(r["horizontal"][0])


def comfort_xyz(x, y, z, fs: float) -> RecordComfort:
    """Comfort of a three-axis record: the per-axis statistics and the EN 12299 mean comfort
    ``N_MV`` (standard method).

    Parameters
    ----------
    x, y, z : array_like (n,)
        Longitudinal, lateral and vertical acceleration, m/s², of one length.
    fs : float
        Sample rate, Hz.

    Returns
    -------
    RecordComfort
        With ``mean_comfort`` set.

    Raises
    ------
    TypeError
        A non-numeric signal or ``fs``.
    ValueError
        A signal not 1-D, of another length, or too short; ``fs`` too low.

    Examples
    --------
    >>> railride.comfort_xyz(ax, ay, az, fs=500).mean_comfort.n_mv  # doctest: +SKIP
    """
    sx, sy, sz = _vector("x", x), _vector("y", y), _vector("z", z)
    rate = _real("fs", fs)
    r = _railride._comfort([("z", sz, "z"), ("y", sy, "y"), ("x", sx, "x")], rate)
    return RecordComfort._from(r, fs=rate)


def comfort_file(
    path,
    z: Union[None, str, Sequence[str]] = None,
    y: Optional[str] = None,
    x: Optional[str] = None,
    time: Optional[str] = None,
    time_unit: str = "s",
    fs: Optional[float] = None,
    unit: str = "m/s2",
    resample: bool = False,
    topic: Optional[str] = None,
) -> RecordComfort:
    """Comfort of an acceleration record file, CSV or MCAP (``railride comfort FILE``).

    Parameters
    ----------
    path : str or os.PathLike
        The record.
    z : str or sequence of str, optional
        Vertical column(s) (default: the file's ``*_az_m_s2`` columns or ``az``).
    y, x : str, optional
        Lateral and longitudinal columns.
    time : str, optional
        Time column (default ``t_s``); or give ``fs``.
    time_unit : {"s", "ms"}
        Unit of the time column.
    fs : float, optional
        Sample rate, Hz, for a file without a time column.
    unit : {"m/s2", "g"}
        Unit of the accelerations.
    resample : bool, default False
        Resample an uneven time column to its mean rate.
    topic : str, optional
        MCAP topic.

    Returns
    -------
    RecordComfort

    Raises
    ------
    TypeError
        An argument of another type.
    ValueError
        A missing file or column, an invalid record (naming the file, the column and the rule).

    Examples
    --------
    >>> r = railride.comfort_file("rec.csv", z="az", fs=500)  # doctest: +SKIP
    """
    if isinstance(z, str):
        z = [z]
    r = _railride._comfort_file(
        _path("path", path), None if z is None else _strings("z", z), _opt_str("y", y),
        _opt_str("x", x), _opt_str("time", time), _str("time_unit", time_unit),
        _opt_real("fs", fs), _str("unit", unit), _bool("resample", resample),
        _opt_str("topic", topic),
    )
    return RecordComfort._from(r)
