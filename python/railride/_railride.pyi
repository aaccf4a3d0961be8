"""Type stubs of the compiled core (railride._railride)."""

from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

class Vehicle:
    """One variant of a vehicle file, built once."""

    def __init__(self, path: str, variant: Optional[str] = None) -> None: ...
    @staticmethod
    def from_toml(text: str, name: str = "vehicle.toml", variant: Optional[str] = None) -> "Vehicle": ...
    def with_variant(self, variant: Optional[str] = None) -> "Vehicle": ...
    @property
    def name(self) -> str: ...
    @property
    def variant(self) -> str: ...
    @property
    def variants(self) -> List[str]: ...
    @property
    def first_bending_hz(self) -> Optional[float]: ...
    def modes(self) -> List[Dict[str, Any]]: ...
    def frf(
        self,
        response_at: float,
        force_at: Optional[float] = None,
        speed_kmh: Optional[float] = None,
        fmin: float = 0.5,
        fmax: float = 80.0,
        points: int = 2000,
    ) -> Dict[str, Any]: ...

class Track:
    """A validated track file."""

    def __init__(self, path: str) -> None: ...
    @staticmethod
    def from_toml(text: str, name: str = "track.toml") -> "Track": ...
    @property
    def name(self) -> str: ...
    def profile(
        self, length_m: float, seed: int = 1, spacing_m: Optional[float] = None
    ) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]: ...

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
) -> Tuple[Dict[str, Any], npt.NDArray[np.float64], Dict[str, npt.NDArray[np.float64]]]: ...
def _spectrum(
    vehicle: Vehicle, track: Track, speed_kmh: float
) -> Tuple[Dict[str, Any], Dict[str, Dict[str, npt.NDArray[np.float64]]]]: ...
def _sweep(
    vehicle: Vehicle,
    track: Track,
    speeds: Union[str, List[float]],
    variants: str = "all",
    seeds: int = 1,
    seed: int = 1,
    method: str = "time",
    duration_s: float = 300.0,
    sample_rate_hz: float = 1000.0,
    jobs: Optional[int] = None,
) -> Dict[str, Any]: ...
def _comfort(signals: List[Tuple[str, Any, str]], sample_rate_hz: float) -> Dict[str, Any]: ...
def _comfort_file(
    path: str,
    z: Optional[List[str]] = None,
    y: Optional[str] = None,
    x: Optional[str] = None,
    time: Optional[str] = None,
    time_unit: str = "s",
    sample_rate_hz: Optional[float] = None,
    unit: str = "m/s2",
    resample: bool = False,
    topic: Optional[str] = None,
) -> Dict[str, Any]: ...
