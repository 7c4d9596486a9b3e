"""Type stubs of the cablebench package."""

from os import PathLike
from typing import Any, NamedTuple, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

_Path = Union[str, PathLike]
_Pose = Union[Sequence[float], npt.NDArray[np.float64]]

class CablebenchError(ValueError): ...

STATUSES: Tuple[str, ...]
FAMILIES: Tuple[str, ...]

class Solution(NamedTuple):
    tensions: npt.NDArray[np.float64]
    status: str
    iterations: int
    time_ns: int
    admissible: bool

class Solutions(NamedTuple):
    tensions: npt.NDArray[np.float64]
    status: npt.NDArray[np.object_]
    iterations: npt.NDArray[np.uint32]
    time_ns: npt.NDArray[np.uint64]
    admissible: npt.NDArray[np.bool_]

class Robot:
    @classmethod
    def from_yaml(cls, path: _Path) -> "Robot": ...
    @property
    def name(self) -> str: ...
    @property
    def cables(self) -> int: ...
    def tension_limits(self) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]: ...
    def wrench_matrix(self, pose: _Pose) -> npt.NDArray[np.float64]: ...
    def required_wrench(self, pose: _Pose) -> npt.NDArray[np.float64]: ...
    def static_feasible(self, pose: _Pose) -> bool: ...
    def solve(self, pose: _Pose, family: str, **params: Any) -> Solution: ...
    def solve_many(self, poses: npt.ArrayLike, family: str, **params: Any) -> Solutions: ...

class Results(NamedTuple):
    summary: Any
    poses: Optional[Any]
    manifest: dict

def run(experiment: _Path, out: Optional[_Path] = ..., threads: Optional[int] = ...,
        binary: Optional[_Path] = ...) -> Results: ...
def load(results: _Path) -> Results: ...
