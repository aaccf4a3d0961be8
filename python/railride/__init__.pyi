"""Type stubs of the railride package (see railride/__init__.py for the documentation)."""

from typing import Any, Iterator, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

from ._railride import __version__ as __version__

Array = npt.NDArray[np.float64]
ArrayLike = Union[Array, Sequence[float]]

class PositionComfort:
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
    def _repr_html_(self) -> str: ...

class AxisComfort:
    name: str
    axis: str
    rms_m_s2: float
    rms_wd_m_s2: float
    a_p95_wd_m_s2: float
    n_blocks: int
    cc_max_m_s2: float
    duration_s: float
    def _repr_html_(self) -> str: ...

class MeanComfort:
    n_mv: float
    n_mv_scale: str
    a_xp95_wd_m_s2: float
    a_yp95_wd_m_s2: float
    a_zp95_wb_m_s2: float
    def _repr_html_(self) -> str: ...

class RecordComfort:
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
    def to_pandas(self) -> Any: ...
    def _repr_html_(self) -> str: ...

class Mode:
    frequency_hz: float
    damping_ratio: float
    label: str
    share: float

class Modes:
    vehicle: str
    variant: str
    frequency_hz: Array
    damping_ratio: Array
    share: Array
    labels: Tuple[str, ...]
    carbody_first_bending_hz: Optional[float]
    def __len__(self) -> int: ...
    def __getitem__(self, i: int) -> Mode: ...
    def __iter__(self) -> Iterator[Mode]: ...
    def to_pandas(self) -> Any: ...
    def _repr_html_(self) -> str: ...

class FrequencyResponse:
    vehicle: str
    variant: str
    input: str
    force_at_m: float
    speed_kmh: float
    response_at_m: float
    unit: str
    frequency_hz: Array
    magnitude: Array
    phase_deg: Array
    peak_frequency_hz: Array
    peak_magnitude: Array
    carbody_first_bending_hz: Optional[float]
    nonlinear_note: Optional[str]
    @property
    def response(self) -> npt.NDArray[np.complex128]: ...
    def to_pandas(self) -> Any: ...
    def _repr_html_(self) -> str: ...

class SystemMatrices:
    M: Array
    C: Array
    K: Array
    K_h: Array
    C_h: Array
    E_d: Array
    E_v: Array
    C_z: Array
    K_zz: Array
    K_qz: Array
    E_zd: Array
    coordinates: Tuple[str, ...]
    internal_states: Tuple[str, ...]
    wheelset_offsets_m: Array
    def _repr_html_(self) -> str: ...

class StateSpace:
    A: Array
    B: Array
    C: Array
    D: Array
    states: Tuple[str, ...]
    inputs: Tuple[str, ...]
    outputs: Tuple[str, ...]
    output_units: Tuple[str, ...]
    speed_kmh: float
    delays_s: Array
    def __iter__(self) -> Iterator[Array]: ...
    def rest_state(self, eta_m: ArrayLike, etad_m_s: Optional[ArrayLike] = None) -> Array: ...
    def to_scipy(self) -> Any: ...
    def _repr_html_(self) -> str: ...

class Parameter:
    path: str
    value: float
    unit: str
    def __init__(self, path: str, value: float, unit: str) -> None: ...

class Vehicle:
    def __init__(self, path: Any, variant: Optional[str] = None, params: Optional[Mapping[str, float]] = None) -> None: ...
    @classmethod
    def from_toml(cls, text: str, name: str = "vehicle.toml", variant: Optional[str] = None, params: Optional[Mapping[str, float]] = None) -> "Vehicle": ...
    def parameters(self) -> Tuple[Parameter, ...]: ...
    def with_variant(self, variant: Optional[str] = None) -> "Vehicle": ...
    @property
    def name(self) -> str: ...
    @property
    def variant(self) -> str: ...
    @property
    def variants(self) -> Tuple[str, ...]: ...
    @property
    def sweep_variants(self) -> Tuple[str, ...]: ...
    @property
    def first_bending_hz(self) -> Optional[float]: ...
    @property
    def length_m(self) -> float: ...
    @property
    def positions(self) -> Mapping[str, float]: ...
    @property
    def bar_anchors_m(self) -> Tuple[float, ...]: ...
    @property
    def supports_m(self) -> Tuple[float, ...]: ...
    def modes(self) -> Modes: ...
    def mode_shape(self, index: int, x_m: ArrayLike) -> Array: ...
    def frf(
        self,
        response_at_m: float,
        force_at_m: Optional[float] = None,
        speed_kmh: Optional[float] = None,
        fmin_hz: float = 0.5,
        fmax_hz: float = 80.0,
        points: int = 2000,
    ) -> FrequencyResponse: ...
    def matrices(self) -> SystemMatrices: ...
    def state_space(self, speed_kmh: float, outputs: Optional[Sequence[str]] = None) -> StateSpace: ...

class Track:
    def __init__(self, path: Any) -> None: ...
    @classmethod
    def from_toml(cls, text: str, name: str = "track.toml") -> "Track": ...
    @property
    def name(self) -> str: ...
    def profile(self, length_m: float, seed: int = 1, spacing_m: Optional[float] = None) -> Tuple[Array, Array]: ...

class Simulation:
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
    t: Array
    channels: Mapping[str, Array]
    bars: Optional[Mapping[str, Any]]
    def __getitem__(self, channel: str) -> Array: ...
    def to_pandas(self, what: str = "trace") -> Any: ...
    def _repr_html_(self) -> str: ...

class Spectrum:
    vehicle: str
    variant: str
    track: str
    speed_kmh: float
    method: str
    frequency_hz: Array
    psd: Mapping[str, Array]
    psd_wb: Mapping[str, Array]
    positions: Mapping[str, PositionComfort]
    carbody_first_bending_hz: Optional[float]
    bar_force_rms_n: float
    linearisation: Optional[Mapping[str, Any]]
    nonlinear_note: Optional[str]
    def to_pandas(self, what: str = "psd") -> Any: ...
    def _repr_html_(self) -> str: ...

class SweepRun:
    run: int
    variant: str
    speed_kmh: float
    seed: Optional[int]
    duration_s: float
    carbody_first_bending_hz: Optional[float]
    positions: Mapping[str, Mapping[str, Any]]

class SweepResult:
    vehicle: str
    track: str
    method: str
    variants: Tuple[str, ...]
    speeds_kmh: Array
    seeds: Tuple[int, ...]
    position_names: Tuple[str, ...]
    bending_hz: Array
    n_mvz: Array
    n_mvz_sd: Array
    rms_wb_m_s2: Array
    wz: Array
    a_w_iso: Array
    n_mvz_change_pct: Array
    rms_wb_change_pct: Array
    wz_change_pct: Array
    a_w_iso_change_pct: Array
    runs: Tuple[SweepRun, ...]
    results_sha256: str
    def to_pandas(self, what: str = "runs") -> Any: ...
    def _repr_html_(self) -> str: ...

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
) -> Simulation: ...
def spectrum(vehicle: Vehicle, track: Track, speed_kmh: float, linearise: bool = False) -> Spectrum: ...
def sweep(
    vehicle: Vehicle,
    track: Track,
    speeds: Union[str, ArrayLike] = "20:300:10",
    variants: Union[None, str, Sequence[str]] = None,
    seeds: int = 1,
    seed: int = 1,
    method: str = "time",
    duration_s: float = 300.0,
    sample_rate_hz: float = 1000.0,
    jobs: Optional[int] = None,
) -> SweepResult: ...
def comfort(signal: ArrayLike, fs: float, axis: str = "z") -> Union[PositionComfort, AxisComfort]: ...
def comfort_xyz(x: ArrayLike, y: ArrayLike, z: ArrayLike, fs: float) -> RecordComfort: ...
def comfort_file(
    path: Any,
    z: Union[None, str, Sequence[str]] = None,
    y: Optional[str] = None,
    x: Optional[str] = None,
    time: Optional[str] = None,
    time_unit: str = "s",
    fs: Optional[float] = None,
    unit: str = "m/s2",
    resample: bool = False,
    topic: Optional[str] = None,
) -> RecordComfort: ...

class StudyResult:
    vehicle: str
    track: str
    method: str
    variants: Tuple[str, ...]
    speeds_kmh: npt.NDArray[np.float64]
    parameters: Tuple[str, ...]
    sets: npt.NDArray[np.float64]
    n_sets: int
    failed_runs: int
    plan: Mapping[str, Any]
    results_sha256: str
    def answers(self) -> Tuple[Mapping[str, Any], ...]: ...
    def to_pandas(self, what: str = "runs") -> Any: ...

def study(
    vehicle: Vehicle,
    track: Track,
    speeds: Union[str, Sequence[float], npt.ArrayLike] = "250",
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
) -> StudyResult: ...

class IdentifyResult:
    vehicle: str
    targets_file: str
    parameters: Tuple[Mapping[str, Any], ...]
    targets: Tuple[Mapping[str, Any], ...]
    correlation: npt.NDArray[np.float64]
    warnings: Tuple[str, ...]
    evaluations: int
    report: Mapping[str, Any]
    def to_pandas(self, what: str = "parameters") -> Any: ...

def identify(vehicle: Any, targets: Any, free: Sequence[str] = (), validate: Any = None, output: Any = None) -> IdentifyResult: ...
