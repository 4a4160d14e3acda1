"""Type stubs of the native module ``rotpend._rotpend`` (the Rust engine)."""

from os import PathLike
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str
COLUMNS: List[str]

class ScenarioError(ValueError):
    """A scenario, key or argument that rotpend refuses (the CLI's one-line message, naming the
    scenario where the CLI names its ``--set`` flag)."""

class IntegrationError(RuntimeError):
    """An integration that could not proceed (says where: t, and h where a step failed)."""

_Value = Union[int, float, str, Sequence[Sequence[float]]]

class Scenario:
    """A resolved, immutable scenario (model, start, sampling and integrator)."""

    def __init__(self, **values: Union[_Value, Dict[str, Any]]) -> None: ...
    @staticmethod
    def preset(which: Union[int, str]) -> Scenario: ...
    @staticmethod
    def from_toml(path_or_text: str) -> Scenario: ...
    def with_(self, values: Dict[str, Any]) -> Scenario: ...
    def get(self, key: str) -> Any: ...
    @staticmethod
    def keys() -> List[str]: ...
    def to_dict(self) -> Dict[str, Any]: ...
    def to_toml(self) -> str: ...
    @property
    def name(self) -> str: ...

class SweepPart:
    """Part k of n of a sweep: the values of the grid points it ran."""

    metric: str
    keys: List[str]
    shape: List[int]
    shard: Optional[Tuple[int, int]]
    @property
    def indices(self) -> npt.NDArray[np.uint64]: ...
    @property
    def values(self) -> Union[npt.NDArray[np.float64], List[str]]: ...

def simulate(
    scenario: Scenario,
    t_end: Optional[Union[float, str]] = None,
    dt_out: Optional[Union[float, str]] = None,
    integrator: Optional[str] = None,
    rtol: Optional[Union[float, str]] = None,
    atol: Optional[Union[float, str]] = None,
) -> Tuple[Dict[str, npt.NDArray[np.float64]], str, Scenario]: ...
def save(
    scenario: Scenario,
    dir: Union[str, PathLike[str]],
    video: str = "gif",
    view: str = "world",
    size: Tuple[int, int] = (640, 640),
    fps: float = 30.0,
    speed: float = 1.0,
    trail: float = 2.0,
) -> str: ...
def animate(
    scenario: Scenario,
    path: Union[str, PathLike[str]],
    view: str = "world",
    size: Tuple[int, int] = (640, 640),
    fps: float = 30.0,
    speed: float = 1.0,
    trail: float = 2.0,
) -> str: ...
def time_simulate_in_rust(scenario: Scenario, repeats: int) -> float: ...
def equilibria(scenario: Scenario) -> List[Dict[str, Any]]: ...
def bifurcation(scenario: Scenario, pole_rate: Tuple[float, float] = (0.0, 12.0), steps: int = 400) -> Dict[str, Any]: ...
def lyapunov(scenario: Scenario, t_end: float = 1000.0, every: float = 0.5) -> Dict[str, Any]: ...
def sweep(
    scenario: Scenario,
    grid: Dict[str, List[float]],
    metric: str,
    t_end: Optional[float] = None,
    threads: Optional[int] = None,
    shard: Optional[Tuple[int, int]] = None,
) -> SweepPart: ...
def merge(parts: Sequence[SweepPart]) -> Union[npt.NDArray[np.float64], List[str]]: ...
def _part_from_state(state: Dict[str, Any]) -> SweepPart: ...
