"""Type stubs of the railride package."""

from typing import Any, Dict, List, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

from ._railride import Track as Track, Vehicle as Vehicle, __version__ as __version__

Array = npt.NDArray[np.float64]

class Simulation:
    result: Dict[str, Any]
    t: Array
    channels: Dict[str, Array]
    positions: Dict[str, Dict[str, Any]]
    bars: Optional[Dict[str, Any]]
    def __getitem__(self, channel: str) -> Array: ...
    def to_pandas(self) -> Any: ...

class Spectrum:
    result: Dict[str, Any]
    spectra: Dict[str, Dict[str, Array]]
    positions: Dict[str, Dict[str, Any]]
    bar_force_rms_n: Optional[float]
    def to_pandas(self) -> Any: ...

class SweepResult:
    output: Dict[str, Any]
    runs: List[Dict[str, Any]]
    comparison: List[Dict[str, Any]]
    rows: List[Dict[str, Any]]
    def to_pandas(self) -> Any: ...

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
def spectrum(
    vehicle: Vehicle, track: Track, speed_kmh: float, linearise: bool = False
) -> Spectrum: ...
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
) -> SweepResult: ...
def comfort(signal: Union[Array, Sequence[float]], sample_rate_hz: float, axis: str = "z") -> Dict[str, Any]: ...
def comfort_xyz(x: Any, y: Any, z: Any, sample_rate_hz: float) -> Dict[str, Any]: ...
def comfort_file(
    path: Any,
    z: Union[None, str, Sequence[str]] = None,
    y: Optional[str] = None,
    x: Optional[str] = None,
    time: Optional[str] = None,
    time_unit: str = "s",
    sample_rate_hz: Optional[float] = None,
    unit: str = "m/s2",
    resample: bool = False,
    topic: Optional[str] = None,
) -> Dict[str, Any]: ...
