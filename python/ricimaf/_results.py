"""What a run gives back: the rows as NumPy columns, the end-of-run summary, the error."""

from __future__ import annotations

import dataclasses
import warnings
from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np

def _deprecated(old: str, new: str) -> None:
    warnings.warn(f"{old} is deprecated: use {new} (floor slip and a stepper's pole slip are named apart)",
                  DeprecationWarning, stacklevel=3)


__all__ = ["ContactSummary", "MotorReport", "MotorElectrical", "MotorTorqueNeed", "TrackingSummary", "Summary", "Result", "SolverError", "RunError",
           "Interrupted"]


@dataclasses.dataclass(frozen=True)
class ContactSummary:
    """Slip and lift of one contact over a run (docs/model.md section 10).

    Slip is a row with N > 0 and grip > mu; lift a row with N <= 0 (grip = inf).
    """

    name: str  #: "right wheel", "left wheel" or "caster"
    floor_slip: bool  #: whether any row needed more grip than mu (the floor; not a lost step)
    first_floor_slip: float  #: time of the first slipping row [s] (0 when none)
    max_grip: float  #: the largest grip of the slipping rows [1] (0 when none)
    max_grip_time: float  #: its time [s]
    lifted_rows: int  #: rows with N <= 0
    lift_spans: int  #: separate stretches of lifted rows
    first_lift: float  #: first row of the first lifted stretch [s]
    first_lift_last: float  #: last row of the first lifted stretch [s]

    @property
    def slipped(self) -> bool:
        """Deprecated: floor_slip."""
        _deprecated("ContactSummary.slipped", "floor_slip")
        return self.floor_slip

    @property
    def first_slip(self) -> float:
        """Deprecated: first_floor_slip."""
        _deprecated("ContactSummary.first_slip", "first_floor_slip")
        return self.first_floor_slip


@dataclasses.dataclass(frozen=True)
class MotorReport:
    """One stepper over a ``drive`` run (docs/model.md section 13; docs/stepper.md)."""

    name: str  #: "right" or "left"
    pole_slip: bool  #: whether the load angle passed pi (a pole slip: the motor lost steps; not floor slip)
    first_pole_slip: Optional[float]  #: when |delta| first passed pi [s] (None when never)
    lost_steps: int  #: full steps lost at the last row (signed like delta)
    max_abs_load_angle: float  #: largest |delta| over the integrator's steps [electrical rad]
    max_abs_load_angle_time: float  #: [s]
    min_torque_margin: float  #: smallest 1 - |sin delta| before the first slip, over the steps [1]
    min_torque_margin_time: float  #: [s]

    @property
    def slipped(self) -> bool:
        """Deprecated: pole_slip."""
        _deprecated("MotorReport.slipped", "pole_slip")
        return self.pole_slip

    @property
    def first_slip(self) -> Optional[float]:
        """Deprecated: first_pole_slip."""
        _deprecated("MotorReport.first_slip", "first_pole_slip")
        return self.first_pole_slip


@dataclasses.dataclass(frozen=True)
class MotorElectrical:
    """One stepper's electrical figures over a ``drive`` or ``track`` run with the phase currents
    as states (``stepper.driver`` current or voltage; docs/model.md section 15, docs/stepper.md)."""

    name: str  #: "right" or "left"
    max_current: float  #: largest current amplitude sqrt(i_A^2 + i_B^2) over the rows [A]
    max_current_time: float  #: [s]
    supply_energy: float  #: integral of v.i [J]
    copper_loss: float  #: integral of R |i|^2 [J]
    work: float  #: integral of T_em omega_m, the electromagnetic work on the rotor [J]
    magnetic_change: float  #: L (|i(T)|^2 - |i(0)|^2) / 2 [J]
    balance_error: float  #: supply - copper - magnetic change - work [J] (0 for exact integration)


@dataclasses.dataclass(frozen=True)
class MotorTorqueNeed:
    """Where a commanded motion needs more torque than one stepper gives (``inverse`` with a
    stepper section; ricimaf/run/stepper_report.hpp, TorqueNeedReport)."""

    name: str  #: "right" or "left"
    rows_over: int  #: rows whose torque no load angle holds (steady margin < 0)
    first_over: float  #: the first of them [s]
    rows_sudden: int  #: rows whose torque step fails the equal-area criterion
    first_sudden: float  #: the first of them [s]
    rows_low: int  #: rows with a steady margin in [0, 0.3)
    first_low: float  #: the first of them [s]
    min_margin: float  #: smallest steady torque margin over the run [1]
    min_margin_time: float  #: [s]


@dataclasses.dataclass(frozen=True)
class TrackingSummary:
    """The tracking figures of a ``track`` run (docs/model.md section 14, "Reported per run"): the
    robot's true pose against the reference over the output rows, and over the late window from
    ``window_from`` (``track(..., window_from=T)``, ``--from T``; default half the duration), where
    the start transient no longer dominates."""

    rows: int  #: rows compared
    rms_position_error: float  #: RMS of |p_d - p| [m]
    max_position_error: float  #: largest |p_d - p| [m]
    max_position_time: float  #: its row [s]
    rms_heading_error: float  #: RMS of |e_psi| [rad]
    max_heading_error: float  #: largest |e_psi| [rad]
    max_heading_time: float  #: [s]
    final_position_error: float  #: on the last row [m]
    final_heading_error: float  #: on the last row [rad]
    periods: int  #: control periods of the run (commands issued)
    limited_periods: int  #: periods whose command had a limit active
    rate_limited: int  #: periods with the wheel-rate limit active
    accel_limited: int  #: periods with the acceleration limit active
    torque_sq: float  #: integral of tau^T tau over the run [N^2 m^2 s]
    window_from: float  #: start of the late window [s]
    window_rows: int  #: rows in it
    window_rms_position_error: float  #: RMS of |p_d - p| over it [m] (nan when it has no rows)
    window_max_position_error: float  #: largest |p_d - p| in it [m]
    window_rms_heading_error: float  #: RMS of |e_psi| over it [rad]
    window_max_heading_error: float  #: largest |e_psi| in it [rad]


@dataclasses.dataclass(frozen=True)
class Summary:
    """The end-of-run report of a command (the summary line of ``ricimaf-sim``)."""

    command: str  #: "simulate", "inverse", ...
    rows: int  #: rows delivered
    t_end: float  #: time of the last row [s]
    steps: int  #: integrator steps
    max_constraint_residual: float  #: largest |A(q) qdot| over the rows [m/s]
    max_holonomic_drift: float  #: largest change of psi - (r/l)(theta_r - theta_l) [rad]
    max_power_error: Optional[float]  #: largest |dT/dt - (P_in - P_diss)| [W] (simulate; None otherwise)
    max_power: Optional[float]  #: largest |P_in| [W], its scale (simulate; None otherwise)
    mu: float  #: friction.ground_mu, the slip threshold [1]
    contacts: Tuple[ContactSummary, ContactSummary, ContactSummary]  #: right wheel, left wheel, caster
    indeterminate_rows: int  #: rows whose contacts were collinear (loads NaN)
    first_indeterminate: float  #: [s]
    text: str  #: the summary ricimaf-sim prints on standard error (one line; two for ``track``)
    #: the two motors (right, left) over a ``drive`` run; None for the other commands
    stepper: Optional[Tuple[MotorReport, MotorReport]] = None
    #: the two motors' torque need over an ``inverse`` run with a stepper section; None otherwise
    torque_need: Optional[Tuple[MotorTorqueNeed, MotorTorqueNeed]] = None
    #: the tracking figures of a ``track`` run; None otherwise
    tracking: Optional[TrackingSummary] = None
    #: the two motors' electrical figures with a current or voltage driver; None otherwise
    electrical: Optional[Tuple[MotorElectrical, MotorElectrical]] = None

    @property
    def lost_steps(self) -> Optional[Tuple[int, int]]:
        """The full steps lost (right, left) at the end of a ``drive`` run; None otherwise."""
        if self.stepper is None:
            return None
        return (self.stepper[0].lost_steps, self.stepper[1].lost_steps)

    @property
    def right_wheel(self) -> ContactSummary:
        """The right wheel's contact (contacts[0])."""
        return self.contacts[0]

    @property
    def left_wheel(self) -> ContactSummary:
        """The left wheel's contact (contacts[1])."""
        return self.contacts[1]

    @property
    def caster(self) -> ContactSummary:
        """The caster's contact (contacts[2])."""
        return self.contacts[2]

    @property
    def floor_slip(self) -> bool:
        """Whether any contact slipped on the floor (needed grip > mu on some row)."""
        return any(c.floor_slip for c in self.contacts)

    @property
    def pole_slip(self) -> Optional[bool]:
        """Whether either stepper had a pole slip (lost steps) in a ``drive`` or ``track`` run with
        steppers; None otherwise."""
        if self.stepper is None:
            return None
        return any(m.pole_slip for m in self.stepper)

    @property
    def slipped(self) -> bool:
        """Deprecated: floor_slip."""
        _deprecated("Summary.slipped", "floor_slip")
        return self.floor_slip

    @property
    def lifted(self) -> bool:
        """Whether any contact lifted (N <= 0 on some row)."""
        return any(c.lifted_rows > 0 for c in self.contacts)

    @property
    def first_floor_slip(self) -> Optional[float]:
        """The time of the first row any contact slipped on the floor [s], or None."""
        times = [c.first_floor_slip for c in self.contacts if c.floor_slip]
        return min(times) if times else None

    @property
    def first_slip(self) -> Optional[float]:
        """Deprecated: first_floor_slip."""
        _deprecated("Summary.first_slip", "first_floor_slip")
        return self.first_floor_slip

    @classmethod
    def _from_dict(cls, d: Dict[str, Any]) -> "Summary":
        fields = dict(d)
        fields.pop("interrupted", None)
        fields["contacts"] = tuple(ContactSummary(**c) for c in d["contacts"])
        if d.get("stepper") is not None:
            fields["stepper"] = tuple(MotorReport(**m) for m in d["stepper"]["motors"])
        if d.get("tracking") is not None:
            fields["tracking"] = TrackingSummary(**d["tracking"])
        if d.get("torque_need") is not None:
            fields["torque_need"] = tuple(MotorTorqueNeed(**m) for m in d["torque_need"]["motors"])
        if d.get("electrical") is not None:
            fields["electrical"] = tuple(MotorElectrical(**m) for m in d["electrical"]["motors"])
        return cls(**fields)


_INDEXES: Dict[Tuple[str, ...], Dict[str, int]] = {}


def _index_of(columns: Sequence[str]) -> Dict[str, int]:
    """{name: position}, shared by the results with the same columns (read-only by convention)."""
    key = tuple(columns)
    index = _INDEXES.get(key)
    if index is None:
        index = {name: j for j, name in enumerate(key)}
        if len(_INDEXES) < 64:
            _INDEXES[key] = index
    return index


class Result:
    """The rows and the summary of one run.

    ``result["x"]`` (or ``result.x``) is a column of the CSV of the same run (docs/files.md: the 23
    fixed columns, the 6 load columns, then the command's own), a float64 array that views the
    binding's buffer without a copy; ``result.values`` is the (rows, columns) table. ``summary``
    is the end-of-run report, ``error`` the exception that stopped the run (None when it
    completed; a failed solver keeps the rows before the failure).
    """

    def __init__(
        self,
        command: str,
        columns: Sequence[str],
        units: Sequence[str],
        values: np.ndarray,
        summary: Optional[Summary],
        error: Optional[BaseException] = None,
    ) -> None:
        self.command = command
        self.columns: List[str] = list(columns)
        self.units: Dict[str, str] = dict(zip(self.columns, units))
        self.values = values
        self.summary = summary
        self.error = error
        self._index = _index_of(columns)

    @property
    def ok(self) -> bool:
        """True when the run completed (no error)."""
        return self.error is None

    def raise_error(self) -> "Result":
        """Raises the run's error, if any; returns the result otherwise."""
        if self.error is not None:
            raise self.error
        return self

    def __len__(self) -> int:
        return int(self.values.shape[0])

    def __contains__(self, name: object) -> bool:
        return name in self._index

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            j = self._index[name]
        except KeyError:
            raise KeyError(f"no column {name!r}; the columns are {', '.join(self.columns)}") from None
        return self.values[:, j]

    def __getattr__(self, name: str) -> np.ndarray:
        index = self.__dict__.get("_index")
        if index is not None and name in index:
            return self.values[:, index[name]]
        raise AttributeError(f"{type(self).__name__!s} has no attribute or column {name!r}")

    def __getstate__(self) -> Dict[str, Any]:
        return dict(self.__dict__)

    def __setstate__(self, state: Dict[str, Any]) -> None:
        self.__dict__.update(state)

    def to_dict(self) -> Dict[str, np.ndarray]:
        """The columns by name (views, no copies)."""
        return {name: self.values[:, j] for j, name in enumerate(self.columns)}

    def to_pandas(self):
        """The rows as a pandas DataFrame with the CSV's columns (needs pandas)."""
        try:
            import pandas as pd
        except ImportError as e:  # pragma: no cover - pandas is installed in the tests
            raise ImportError("Result.to_pandas() needs pandas (Debian: python3-pandas)") from e
        return pd.DataFrame(self.values, columns=self.columns, copy=False)

    def to_mcap(self, path) -> None:
        """Writes the run to the MCAP file ``path`` for Foxglove or PlotJuggler (docs/export.md): the
        pose as foxglove.PoseInFrame on /pose and foxglove.FrameTransform on /tf, the wheel signals on
        /wheels, the motor columns on /motors, every column on /columns (JSON, SI units, NaN and
        infinities as null), the summary as metadata. Needs the mcap package (pip install mcap)."""
        from ._mcap import write_mcap

        write_mcap(self, path)

    def __repr__(self) -> str:
        state = "ok" if self.ok else f"error: {self.error}"
        return f"<ricimaf.Result {self.command}: {len(self)} rows x {len(self.columns)} columns, {state}>"


class RunError(Exception):
    """Base of the errors a run reports after it started."""


class SolverError(RunError, RuntimeError):
    """The integrator failed during a run (the command line's exit status 1).

    ``result`` holds the rows computed before the failure and the summary of those rows.
    """

    def __init__(self, message: str, result: Optional[Result] = None) -> None:
        super().__init__(message)
        self.result = result

    def __reduce__(self):
        return (type(self), (self.args[0],), {"result": self.result})


class Interrupted(KeyboardInterrupt):
    """Ctrl-C (SIGINT) stopped a run or a sweep between two rows; a KeyboardInterrupt.

    ``result`` is the interrupted run's Result with the rows so far (simulate, inverse, drive,
    track), ``results`` the sweep's results in input order: the runs that completed, the ones
    stopped with their rows so far (their ``error`` is this exception), None for those not started.
    """

    def __init__(self, message: str, result: Optional["Result"] = None, results: Optional[list] = None) -> None:
        super().__init__(message)
        self.result = result
        self.results = results


_ERRORS = {"ValueError": ValueError, "MemoryError": MemoryError, "RuntimeError": RuntimeError}


def finish(outcome: tuple, raise_errors: bool = True) -> Result:
    """Turns an outcome of ricimaf._core.execute into a Result; raises the run's error unless
    ``raise_errors`` is False (then the error is in ``result.error``)."""
    command, names, units, values, summary, ok, error, error_kind, error_message = outcome
    if error_kind is not None:
        err: BaseException = _ERRORS.get(error_kind, RuntimeError)(error_message)
        if raise_errors:
            raise err
        return Result(command, [], [], np.empty((0, 0)), None, err)
    result = Result(command, names, units, values, Summary._from_dict(summary))
    if summary.get("interrupted"):
        stop = Interrupted(f"interrupted by SIGINT: {command} stopped after {len(result)} rows"
                           + (f" (to t = {result.summary.t_end:.6g} s)" if len(result) else ""), result)
        result.error = stop
        if raise_errors:
            raise stop
        return result
    if not ok:
        exc = SolverError(error, result)
        result.error = exc
        if raise_errors:
            raise exc
    return result
