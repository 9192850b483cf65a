# SPDX-License-Identifier: BSD-3-Clause
# Type stubs of the dexplan package (docs/python.md), for editors and type checkers.
from os import PathLike
from typing import Any, Callable, Dict, List, Literal, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

__version__: str

StrPath = Union[str, PathLike[str]]
Finger = Union[int, str]
ContactModel = Literal["pcwf", "sfc", "frictionless"]

class InputError(ValueError):
    """Bad input: a file, key or argument dexplan cannot use. `file`, `line` and `key` are
    the parts of the message that name them, or None."""

    file: Optional[str]
    line: Optional[int]
    key: Optional[str]

class Hand:
    @property
    def name(self) -> str: ...
    @property
    def num_fingers(self) -> int: ...
    @property
    def finger_names(self) -> List[str]: ...
    @property
    def palm_pose(self) -> npt.NDArray[np.float64]: ...
    def num_joints(self, finger: Finger) -> int: ...
    def joint_names(self, finger: Finger) -> List[str]: ...
    def lower_limits(self, finger: Finger) -> npt.NDArray[np.float64]: ...
    def upper_limits(self, finger: Finger) -> npt.NDArray[np.float64]: ...
    def forward_kinematics(
        self, finger: Finger, q: npt.ArrayLike
    ) -> Dict[str, npt.NDArray[np.float64]]:
        """{'links': (n, 4, 4) or (B, n, 4, 4), 'fingertip': (3,) or (B, 3)}, world frame."""

class Object:
    @property
    def name(self) -> str: ...
    @property
    def num_triangles(self) -> int: ...
    @property
    def vertices(self) -> npt.NDArray[np.float64]: ...
    @property
    def triangles(self) -> npt.NDArray[np.int32]: ...
    @property
    def volume(self) -> float: ...
    @property
    def surface_area(self) -> float: ...
    @property
    def rho(self) -> float: ...
    @property
    def reference_point(self) -> npt.NDArray[np.float64]: ...
    @property
    def is_star_shaped(self) -> bool: ...
    def closest_point(self, p: npt.ArrayLike) -> Dict[str, Any]: ...

class Problem:
    @property
    def name(self) -> str: ...
    @property
    def source(self) -> str: ...
    @property
    def hand(self) -> Hand: ...
    @property
    def object(self) -> Object: ...
    @property
    def start_pose(self) -> npt.NDArray[np.float64]: ...
    @property
    def goal_pose(self) -> npt.NDArray[np.float64]: ...
    @property
    def start_grasp(self) -> Dict[str, Dict[str, Any]]: ...
    @property
    def goal_grasp(self) -> Optional[Dict[str, Dict[str, Any]]]: ...
    @property
    def goal_region(self) -> Optional[Dict[str, Any]]: ...
    @property
    def start_q(self) -> Dict[str, npt.NDArray[np.float64]]: ...
    @property
    def contact_tolerance(self) -> float: ...

def load_problem(path: StrPath) -> Problem: ...

class Plan:
    @property
    def problem(self) -> Problem: ...
    @property
    def problem_name(self) -> str: ...
    @property
    def planner(self) -> str: ...
    @property
    def seed(self) -> int: ...
    @property
    def num_steps(self) -> int: ...
    @property
    def num_regrasps(self) -> int: ...
    @property
    def num_waypoints(self) -> int: ...
    @property
    def statistics(self) -> Dict[str, Any]: ...
    @property
    def object_poses(self) -> npt.NDArray[np.float64]:
        """(N, 4, 4): the object pose at every waypoint of every step."""
    @property
    def joints(self) -> List[npt.NDArray[np.float64]]:
        """One (N, dof) array per finger."""
    @property
    def step_starts(self) -> npt.NDArray[np.int32]:
        """(num_steps + 1,): step i is rows step_starts[i]:step_starts[i + 1]."""
    @property
    def step_types(self) -> List[Literal["transfer", "regrasp"]]: ...
    @property
    def regrasp_fingers(self) -> npt.NDArray[np.int32]: ...
    def step(self, index: int) -> Dict[str, Any]: ...
    def to_json(self, *, timings: bool = True) -> str: ...
    def save(self, path: StrPath, *, timings: bool = True) -> None: ...
    @staticmethod
    def from_json(text: str, problem: Problem, source: str = "<string>") -> Plan: ...

def load_plan(path: StrPath, problem: Problem) -> Plan: ...

class Result:
    @property
    def status(self) -> str: ...
    @property
    def solved(self) -> bool: ...
    @property
    def message(self) -> str: ...
    @property
    def statistics(self) -> Dict[str, Any]: ...
    @property
    def plan(self) -> Optional[Plan]: ...
    def report(self) -> str: ...
    def __bool__(self) -> bool: ...

class Planner:
    def __init__(
        self,
        problem: Problem,
        planner: str = "dmp",
        seed: int = 1,
        options: Optional[Dict[str, Any]] = None,
        **kwargs: Any,
    ) -> None: ...
    @property
    def name(self) -> str: ...
    @property
    def seed(self) -> int: ...
    @property
    def problem(self) -> Problem: ...
    @property
    def options(self) -> Dict[str, Any]: ...
    def solve(
        self,
        *,
        time_limit: float = 60.0,
        optimise_time: float = 0.0,
        optimise_rounds: Optional[int] = None,
        progress: Optional[Callable[[Dict[str, Any]], None]] = None,
        progress_interval: float = 1.0,
    ) -> Result: ...

def plan(
    problem: Problem,
    *,
    planner: str = "dmp",
    seed: int = 1,
    time_limit: float = 60.0,
    optimise_time: float = 0.0,
    optimise_rounds: Optional[int] = None,
    options: Optional[Dict[str, Any]] = None,
    **kwargs: Any,
) -> Result: ...
def planner_names() -> List[str]: ...
def default_options(options: Optional[Dict[str, Any]] = None, **kwargs: Any) -> Dict[str, Any]: ...

class ValidationFailure:
    step: int
    waypoint: int
    segment: int
    s: float
    check: str
    message: str
    occurrences: int

class ValidationReport:
    passed: bool
    failures: List[ValidationFailure]
    steps: int
    transfers: int
    regrasps: int
    waypoints: int
    samples: int
    min_eps_l1: float
    def __bool__(self) -> bool: ...

def validate_plan(problem: Problem, plan: Plan) -> ValidationReport: ...
def plan_to_html(
    problem: Problem,
    plan: Plan,
    path: Optional[StrPath] = None,
    *,
    max_frames: int = 2000,
    frame_rate: float = 30.0,
) -> str: ...
def quality(
    points: npt.ArrayLike,
    normals: npt.ArrayLike,
    *,
    mu: float = 0.8,
    edges: int = 8,
    model: ContactModel = "pcwf",
    gamma: float = 0.0,
    rho: Optional[float] = None,
    center: Optional[Sequence[float]] = None,
    hull: bool = True,
    eps_linf: bool = False,
) -> Dict[str, Any]: ...
def quality_batch(
    points: npt.ArrayLike,
    normals: npt.ArrayLike,
    *,
    mu: float = 0.8,
    edges: int = 8,
    model: ContactModel = "pcwf",
    gamma: float = 0.0,
    rho: Optional[float] = None,
    center: Optional[Sequence[float]] = None,
    hull: bool = True,
    eps_linf: bool = False,
    threads: int = 1,
) -> Dict[str, Any]: ...
def primitive_wrenches(
    points: npt.ArrayLike,
    normals: npt.ArrayLike,
    *,
    mu: float = 0.8,
    edges: int = 8,
    model: ContactModel = "pcwf",
    gamma: float = 0.0,
    rho: Optional[float] = None,
    center: Optional[Sequence[float]] = None,
) -> npt.NDArray[np.float64]: ...
