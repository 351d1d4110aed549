"""plan(): the fastest motion along a path that the motors and the floor allow (docs/model.md section
17, docs/planning.md), the command line's ``ricimaf-sim plan`` as a function returning a
PlanResult: the time, the binding constraint of each stretch, the profile on the planner's grid,
and the motion (a ricimaf.Motion that drive() and inverse() run as it is). The planner is C++
(ricimaf/plan/planner.hpp, ``_core.plan``), run with the GIL released."""

from __future__ import annotations

import dataclasses
import os
from typing import Dict, List, Union

import numpy as np

from . import _core
from ._commands import ParamsLike, as_params
from ._core import Motion

__all__ = ["plan", "PlanResult", "Stretch", "PlanInfeasible"]

PlanInfeasible = _core.PlanInfeasible


@dataclasses.dataclass(frozen=True)
class Stretch:
    """A stretch of the path over which one constraint binds: ``bound`` is one of "wheel rate",
    "wheel acceleration", "torque", "grip", "lift", "ringing"."""

    bound: str
    s0: float  #: [m]
    s1: float  #: [m]
    t0: float  #: [s]
    t1: float  #: [s]


@dataclasses.dataclass(frozen=True)
class PlanResult:
    """What plan() made. ``points`` holds one array per quantity on the planner's grid (s [m],
    t [s], x, y [m], psi, sigma [rad], sdot [m/s], sddot [m/s^2], dtheta_r, dtheta_l [rad/s],
    ddtheta_r, ddtheta_l [rad/s^2], tau_r, tau_l [N m], load_r, load_l (the motor load over T_0
    [1]), max_grip [1], the speed limits limit_wheel_rate, limit_wheel_accel, limit_torque,
    limit_grip, limit_all [m/s] (inf: none), and ``bound``, a list of names)."""

    duration: float  #: [s]
    length: float  #: [m]
    reverse: bool
    torque_constrained: bool  #: the parameters have a stepper section and the torque was a constraint
    grip_constrained: bool
    ringing_rate_min: float  #: the smallest load-rate limit on the path [1/s] (0: none)
    limits: Dict[str, float]  #: the path file's limits (max_wheel_rate, max_wheel_accel, the two reserves)
    grip_bound: float  #: (1 - grip_reserve) mu [1]
    ringing_relaxed_at: List[float]  #: arc lengths where a steady bound forced a load jump [m]
    stretches: List[Stretch]
    points: Dict[str, np.ndarray]
    motion_yaml: str  #: the motion file as the command line's --output writes it
    summary: str  #: the summary the command line writes on standard error

    @property
    def motion(self) -> Motion:
        """The plan as a ricimaf.Motion (drive() and inverse() take it)."""
        return Motion.from_yaml(self.motion_yaml, "plan")

    def write(self, path: Union[str, "os.PathLike[str]"]) -> None:
        """Writes the motion file to ``path``."""
        with open(os.fspath(path), "w", encoding="utf-8") as f:
            f.write(self.motion_yaml)

    def to_pandas(self):
        """The grid's points as a pandas DataFrame (one row per grid point)."""
        import pandas as pd

        return pd.DataFrame(self.points)


def plan(
    params: ParamsLike,
    path: Union[str, "os.PathLike[str]"],
    *,
    intervals: int = 0,
    constraints: str = "all",
    output_step: float = 0.01,
) -> PlanResult:
    """The fastest motion from rest to rest along the path of a path file (``reference``,
    ``limits``, ``laps``: docs/files.md "Planning: plan") for the robot of ``params`` (a Params, a
    parameter file or a mapping; with a stepper section the motors' torque is a constraint).
    ``intervals``: the grid (0: one per 5 mm); ``constraints``: "all" or "kinematic" (the wheel-rate
    and acceleration limits alone). ValueError for a bad file or option; PlanInfeasible when the
    robot cannot start or move on within the limits."""
    d = _core.plan(
        as_params(params), os.fspath(path), intervals=intervals, constraints=constraints, output_step=output_step
    )
    d["stretches"] = [Stretch(**s) for s in d["stretches"]]
    d["points"] = {k: (v if k == "bound" else np.asarray(v)) for k, v in d["points"].items()}
    return PlanResult(**d)
