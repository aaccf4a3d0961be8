"""Type stubs of the compiled core (railride._railride): the raw layer the package wraps.
Results are dicts of numbers and numpy arrays; use the `railride` package's functions."""

from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

Array = npt.NDArray[np.float64]

class Vehicle:
    def __init__(self, path: str, variant: Optional[str] = None, params: Optional[List[Tuple[str, float]]] = None) -> None: ...
    @staticmethod
    def from_toml(text: str, name: str = "vehicle.toml", variant: Optional[str] = None, params: Optional[List[Tuple[str, float]]] = None) -> "Vehicle": ...
    def parameters(self) -> List[Tuple[str, float, str]]: ...
    def with_variant(self, variant: Optional[str] = None) -> "Vehicle": ...
    @property
    def name(self) -> str: ...
    @property
    def variant(self) -> str: ...
    @property
    def variants(self) -> List[str]: ...
    @property
    def sweep_variants(self) -> List[str]: ...
    @property
    def first_bending_hz(self) -> Optional[float]: ...
    @property
    def length_m(self) -> float: ...
    @property
    def positions(self) -> List[Tuple[str, float]]: ...
    @property
    def bar_anchors_m(self) -> List[float]: ...
    @property
    def supports_m(self) -> List[float]: ...
    def modes(self) -> List[Dict[str, Any]]: ...
    def mode_shape(self, index: int, x_m: Array) -> Array: ...
    def frf(
        self,
        response_at_m: float,
        force_at_m: Optional[float] = None,
        speed_kmh: Optional[float] = None,
        fmin_hz: float = 0.5,
        fmax_hz: float = 80.0,
        points: int = 2000,
    ) -> Dict[str, Any]: ...
    def matrices(self) -> Dict[str, Any]: ...
    def state_space(self, outputs: Optional[List[str]] = None) -> Dict[str, Any]: ...
    def rest_state(self, eta_m: List[float], etad_m_s: List[float]) -> Array: ...

class Track:
    def __init__(self, path: str) -> None: ...
    @staticmethod
    def from_toml(text: str, name: str = "track.toml") -> "Track": ...
    @property
    def name(self) -> str: ...
    def profile(self, length_m: float, seed: int = 1, spacing_m: Optional[float] = None) -> Tuple[Array, Array]: ...

def _simulate(
    vehicle: Vehicle,
    track: Track,
    speed_kmh: float,
    duration_s: float = 300.0,
    seed: int = 1,
    sample_rate_hz: float = 1000.0,
    channels: Optional[List[str]] = None,
    integrator_name: str = "exact",
    hht_alpha: float = 0.0,
    settle_s: Optional[float] = None,
) -> Tuple[Dict[str, Any], Array, Dict[str, Array]]: ...
def _spectrum(
    vehicle: Vehicle, track: Track, speed_kmh: float, linearise: bool = False
) -> Tuple[Dict[str, Any], Dict[str, Dict[str, Array]]]: ...
def _sweep(
    vehicle: Vehicle,
    track: Track,
    speeds: Union[str, List[float]],
    variants: str = "default",
    seeds: int = 1,
    seed: int = 1,
    method: str = "time",
    duration_s: float = 300.0,
    sample_rate_hz: float = 1000.0,
    jobs: Optional[int] = None,
) -> Dict[str, Any]: ...
def _comfort(signals: List[Tuple[str, Any, str]], fs: float) -> Dict[str, Any]: ...
def _comfort_file(
    path: str,
    z: Optional[List[str]] = None,
    y: Optional[str] = None,
    x: Optional[str] = None,
    time: Optional[str] = None,
    time_unit: str = "s",
    fs: Optional[float] = None,
    unit: str = "m/s2",
    resample: bool = False,
    topic: Optional[str] = None,
) -> Dict[str, Any]: ...

def _study(vehicle: Vehicle, track: Track, speeds: Any, variants: str, grid: List[str], sampled: List[str], samples: int, design: str, sobol: bool, seed: int, log: bool, method: str, seeds: int, duration_s: float, sample_rate_hz: float, jobs: Optional[int]) -> Dict[str, Any]: ...
def _identify(vehicle: str, targets: str, free: List[str], validate: Optional[str] = None, output: Optional[str] = None) -> Dict[str, Any]: ...
