"""The commands (simulate, inverse, drive, track) as Python functions, and the table sweep() reads them from.

Each command is described once, in C++ (ricimaf/commands/command.hpp, exported as
``_core.commands()``): its options with their kind, default, bounds, unit and help. _prepare()
checks the options' kinds against that description (TypeError naming the option) and makes a
``ricimaf._core.Job`` (the C++ side checks their values: ValueError naming the option); the
public function, whose signature python/tests/test_commands.py checks against the description,
runs the job (``_core.execute``, the GIL released) and returns a Result; its entry in COMMANDS
lets sweep() run it from a dict.

Adding a command: its ``prepare_<command>`` and line in python/src/runs.cpp, here the public
function and its COMMANDS entry, the name in __init__.py's exports (docs/extending.md).
"""

from __future__ import annotations

import dataclasses
import numbers
import os
from collections.abc import Mapping
import inspect
from typing import Any, Callable, Dict, Optional, Union

import numpy as np

from . import _core
from ._core import Motion, Params, Scenario, Tracking
from ._results import Result, finish

__all__ = ["simulate", "inverse", "drive", "track", "as_tracking", "as_params", "as_scenario", "as_motion", "COMMANDS", "Command"]

PathLike = Union[str, "os.PathLike[str]"]
ParamsLike = Union[Params, PathLike, Mapping]
ScenarioLike = Union[Scenario, PathLike, Mapping]
MotionLike = Union[Motion, PathLike, Mapping]
TrackingLike = Union[Tracking, PathLike, Mapping]


def _coerce(kind: Any, name: str, value: Any, file_kind: str) -> Any:
    """`value` as a `kind` (Params, Scenario, Motion, Tracking): itself, read from a file path,
    or built from a mapping; TypeError naming `name` for anything else."""
    if isinstance(value, kind):
        return value
    if isinstance(value, (str, os.PathLike)):
        return kind.from_file(value)
    if isinstance(value, Mapping):
        return kind.from_dict(value)
    raise TypeError(
        f"{name} = {value!r:.60} is a {type(value).__name__}; expected a ricimaf.{kind.__name__}, "
        f"a {file_kind} file path or a mapping"
    )


def as_params(value: ParamsLike) -> Params:
    """A Params from a Params, a parameter file path or a mapping (Params.from_dict)."""
    return _coerce(Params, "params", value, "parameter")


def as_scenario(value: ScenarioLike) -> Scenario:
    """A Scenario from a Scenario, a scenario file path or a mapping (Scenario.from_dict)."""
    return _coerce(Scenario, "scenario", value, "scenario")


def as_motion(value: MotionLike) -> Motion:
    """A Motion from a Motion, a motion file path or a mapping (Motion.from_dict)."""
    return _coerce(Motion, "motion", value, "motion")


def as_tracking(value: TrackingLike) -> Tracking:
    """A Tracking from a Tracking, a tracking file path or a mapping (Tracking.from_dict, relative
    paths from the working directory)."""
    return _coerce(Tracking, "tracking", value, "tracking")


def _real(name: str, value: Any) -> float:
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name} = {value!r:.60} is a {type(value).__name__}; expected a number")
    return float(value)


def _integer(name: str, value: Any) -> int:
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral):
        raise TypeError(f"{name} = {value!r:.60} is a {type(value).__name__}; expected an integer")
    return int(value)


def _flag(name: str, value: Any) -> bool:
    if not isinstance(value, (bool, np.bool_)):
        raise TypeError(f"{name} = {value!r:.60} is a {type(value).__name__}; expected True or False")
    return bool(value)


def _text(name: str, value: Any) -> str:
    if not isinstance(value, str):
        raise TypeError(f"{name} = {value!r:.60} is a {type(value).__name__}; expected a str")
    return value


#: the kind checks of the options by their kind in the descriptions
_KIND_CHECKS: Dict[str, Callable[[str, Any], Any]] = {
    "real": _real,
    "integer": _integer,
    "count": _integer,
    "flag": _flag,
    "choice": _text,
}

#: each command's options as Python has them: {command: {option: kind}} (keyword arguments)
_OPTIONS: Dict[str, Dict[str, str]] = {
    name: {o["name"]: o["kind"] for o in info["options"] if o["scope"] == "everywhere" and o["kind"] in _KIND_CHECKS}
    for name, info in _core.commands().items()
    if info["python"]
}

#: each command's options whose default None is the run's own (max_steps: the default step budget
#: of ricimaf-sim from the run's duration, rows and control periods, commands/bounds.hpp)
_RUN_DEFAULTS: Dict[str, frozenset] = {
    name: frozenset(o["name"] for o in info["options"] if o["scope"] == "everywhere" and o["default"] is None
                    and o["kind"] in _KIND_CHECKS)
    for name, info in _core.commands().items()
    if info["python"]
}


def _prepare(name: str, params: Any, data: Any, options: Mapping[str, Any]) -> _core.Job:
    """The job of command `name` with `options` by name: an option the command does not have is a
    TypeError, as for a call; then the parameters and the input as their classes, the options'
    kinds (TypeError naming the option), and their values on the C++ side (ValueError)."""
    kinds = _OPTIONS[name]
    for key in options:
        if key not in kinds:
            raise TypeError(f"{name}() got an unexpected keyword argument {key!r}")
    p = as_params(params)
    value = COMMANDS[name].coerce_input(data)
    checked = {
        key: _KIND_CHECKS[kinds[key]](key, option)
        for key, option in options.items()
        if not (option is None and key in _RUN_DEFAULTS[name])  # None: not given, the run's own
    }
    return _core.prepare(name, p, value, checked)


def _run(name: str, arguments: Dict[str, Any]) -> Result:
    """Runs command `name` with the arguments of its public function (its locals()) on this thread
    (the GIL released) and turns its outcome into a Result. Ctrl-C (SIGINT) is seen between two
    rows: the run stops there and Interrupted carries the rows so far."""
    options = dict(arguments)
    params = options.pop("params")
    data = options.pop(COMMANDS[name].input_key)
    job = _prepare(name, params, data, options)
    _core._clear_stop()
    return finish(_core.execute(job))


def simulate(
    params: ParamsLike,
    scenario: ScenarioLike,
    *,
    integrator: str = "ida",
    rtol: float = 1e-8,
    atol: float = 1e-10,
    max_steps: Optional[int] = None,
    alpha: float = 0.0,
    interpolate: bool = False,
    project: bool = True,
) -> Result:
    """Forward dynamics, torques in (``ricimaf-sim simulate``): the same rows as its CSV.

    params: a Params, a parameter file path or a mapping; scenario: a Scenario, a scenario file
    path or a mapping. integrator: "ida" (SUNDIALS IDA on the 19-unknown DAE, the reference
    path) or "rk" (Dormand-Prince 5(4) on the reduced 9-state ODE, faster). rtol [1], atol [m, rad,
    m/s, rad/s]: the tolerances; max_steps: a step cap (None, the default: the default step budget
    of ricimaf-sim, 10^6 + 10^6 per simulated second + 10 per row + 10 per control period; 0: no
    cap); ida only: alpha [1/s] (Baumgarte damping), interpolate (rows interpolated between free
    steps), project (velocity projection after every step).

    The integration runs with the GIL released. Raises ValueError for a bad input or option (the
    loader's and the command's messages), TypeError for a value of the wrong kind, SolverError
    when the integrator fails (its ``result`` keeps the rows so far), Interrupted (a
    KeyboardInterrupt) on Ctrl-C, between two rows, its ``result`` with the rows so far.
    """
    return _run("simulate", locals())


def inverse(
    params: ParamsLike, motion: MotionLike, *, rtol: float = 1e-8, atol: float = 1e-10, max_steps: Optional[int] = None
) -> Result:
    """Inverse dynamics, commanded wheel rates in (``ricimaf-sim inverse``): the torques the motion
    needs and the floor forces, the same rows as its CSV (docs/model.md section 11).

    params: a Params, a parameter file path or a mapping; motion: a Motion, a motion file path or
    a mapping. rtol [1], atol [m, rad]: the tolerances of the coordinate integration; max_steps: a
    step cap (None: the default budget; 0: none). Errors as simulate().
    """
    return _run("inverse", locals())


def drive(
    params: ParamsLike, motion: MotionLike, *, integrator: str = "ida", rtol: float = 1e-8, atol: float = 1e-10,
    max_steps: Optional[int] = None
) -> Result:
    """The motion's wheel rates sent to the two steppers as their step-rate command, the robot
    integrated under the motors' torques (``ricimaf-sim drive``; docs/model.md section 13): the same
    rows as its CSV (the standard columns, then theta_cmd, load_angle, lost_steps and
    torque_limit for each wheel). ``summary.stepper`` has each motor's pole slips, lost steps
    and smallest torque margin.

    params needs a stepper section (ValueError otherwise); motion: a Motion, a motion file path
    or a mapping. integrator: "ida" or "rk"; rtol [1], atol [m, rad, m/s, rad/s]; max_steps: a
    step cap (None: the default budget; 0: none). Errors as simulate().
    """
    return _run("drive", locals())


def track(
    params: ParamsLike, tracking: TrackingLike, *, integrator: str = "ida", rtol: float = 1e-8, atol: float = 1e-10,
    max_steps: Optional[int] = None, window_from: Optional[float] = None
) -> Result:
    """Closed-loop tracking (``ricimaf-sim track``; docs/model.md section 14): the robot of ``params``
    driven by the controller of ``tracking`` (a Tracking, a tracking file path or a mapping) at its
    period, every sample an event of the integration. The same rows as the CSV: the standard
    columns, the stepper columns (stepper drive), the tracking columns (x_ref ... dtheta_cmd_l),
    the controller's estimates and limit_active. ``summary.tracking`` has the RMS, largest and
    final errors, the limited periods and the integral of tau^T tau, and the same errors over the
    late window t >= window_from [s] (None, the default: half the duration; ``--from`` on the
    command line), apart from the start transient; ``summary.stepper`` the motors' report
    (stepper drive).

    The controller uses ``tracking``'s own parameters (controller.params) when it names them,
    else the robot's. integrator: "ida" or "rk"; rtol [1], atol; max_steps (None: the default
    budget; 0: none). A stepper drive needs a stepper section in params (ValueError). Errors as simulate().
    """
    return _run("track", locals())


@dataclasses.dataclass(frozen=True)
class Command:
    """A command as sweep() runs it: its input's key in a run and how to prepare a job."""

    name: str
    input_key: str  #: "scenario" for simulate, "motion" for inverse (and drive)
    coerce_input: Callable[[Any], Any]

    def prepare(self, params: Any, data: Any, **options: Any) -> _core.Job:
        """The job of this command: (params, input, **options) -> Job."""
        return _prepare(self.name, params, data, options)


#: how each input key's value becomes its class
_COERCE: Dict[str, Callable[[Any], Any]] = {"scenario": as_scenario, "motion": as_motion, "tracking": as_tracking}

#: the commands Python runs, from their descriptions (the order of ``_core.commands()``)
COMMANDS: Dict[str, Command] = {
    name: Command(name, info["input"], _COERCE[info["input"]]) for name, info in _core.commands().items() if info["python"]
}

#: the command a run without a "command" key gets, by its input's key
_DEFAULT_COMMAND = {"scenario": "simulate", "motion": "inverse", "tracking": "track"}


def job_of(run: Any, defaults: Mapping) -> _core.Job:
    """The job of one run of a sweep: a mapping {"params": ..., "scenario": ... (or "motion": ...),
    option: value, ...} with an optional "command" (default: the one whose input key is there),
    or a (params, scenario) pair for simulate."""
    if isinstance(run, tuple) and len(run) == 2:
        run = {"params": run[0], "scenario": run[1]}
    if not isinstance(run, Mapping):
        raise TypeError(
            f"a run is a mapping {{'params': ..., 'scenario': ..., option: value}} or a (params, scenario) pair, "
            f"not {run!r:.60} ({type(run).__name__})"
        )
    spec = {**defaults, **run}
    name = spec.pop("command", None)
    if name is None:
        found = [command for key, command in _DEFAULT_COMMAND.items() if key in spec]
        if len(found) != 1:
            keys = ", ".join(sorted(_DEFAULT_COMMAND))
            raise ValueError(
                f"a run needs exactly one input ({keys}) or a 'command' (a motion runs inverse unless "
                f"'command': 'drive'); it has {sorted(spec)}"
            )
        name = found[0]
    if name not in COMMANDS:
        raise ValueError(f"command = {name!r}: the commands are {', '.join(COMMANDS)}")
    command = COMMANDS[name]
    if "params" not in spec:
        raise ValueError("a run needs 'params'")
    if command.input_key not in spec:
        raise ValueError(f"a {name} run needs '{command.input_key}'")
    params = spec.pop("params")
    data = spec.pop(command.input_key)
    # options the command does not have are a TypeError (_prepare)
    for other in COMMANDS.values():
        if other.input_key != command.input_key and other.input_key in spec:
            raise ValueError(f"a {name} run takes '{command.input_key}', not '{other.input_key}'")
    unknown = sorted(set(spec) - set(_options_of(command)))
    if unknown:
        raise TypeError(
            f"a {name} run has no option {', '.join(repr(k) for k in unknown)}; its options are "
            f"{', '.join(_options_of(command))}"
        )
    return command.prepare(params, data, **spec)


def _options_of(command: Command) -> list:
    """The options of a command in the order of its public function's keyword-only parameters
    (help(ricimaf.track)); python/tests/test_commands.py checks that they are its description's."""
    return [
        p.name
        for p in inspect.signature(globals()[command.name]).parameters.values()
        if p.kind is inspect.Parameter.KEYWORD_ONLY
    ]
