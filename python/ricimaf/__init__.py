"""ricimaf: dynamics of the RICIMAF differential-drive robot with a caster, from Python.

The C++ library's parameters, inputs and commands (simulate, inverse, drive, track) with NumPy
results, the core functions vectorised over a batch axis, and sweep() for many runs on this machine's cores
or on a Dask cluster. SI units throughout (docs/model.md); the columns of a result are those of the
command line's CSV (docs/files.md).

    import ricimaf
    p = ricimaf.Params.from_file("data/params.yaml")
    r = ricimaf.simulate(p, "examples/scenarios/turn.yaml", integrator="rk")
    r["x"][-1], r.summary.max_constraint_residual, r.to_pandas()
"""

# The compiled module may sit in another directory than these sources (the build tree, with
# PYTHONPATH naming both): let the package span every ricimaf/ directory on sys.path.
from pkgutil import extend_path

__path__ = extend_path(__path__, __name__)

from . import _core  # noqa: E402
from ._commands import COMMANDS, drive, inverse, simulate, track  # noqa: E402
from ._core import (  # noqa: E402
    Motion,
    Params,
    Scenario,
    Tracking,
    bias_forces,
    constraint_matrix,
    constraint_matrix_dot,
    contact_loads,
    coordinate_rates,
    forward_dynamics,
    holonomic_invariant,
    inverse_dynamics,
    kinetic_energy,
    mass_matrix,
    null_space_basis,
    null_space_basis_dot,
    outer_loops,
    dynamometer_curve,
    pullout_curve,
    reduced_dynamics,
    stepper_amplitude,
    stepper_constants,
    stepper_load_angle,
    stepper_lost_steps,
    stepper_motor_torque,
    stepper_pullout_torque,
    stepper_steady_torque_margin,
    stepper_torque_margin,
    stepper_wheel_torque,
    stepper_wheel_torque_limit,
    twist_from_wheel_rates,
    wheel_rates_from_twist,
)
from ._core import CONTACTS, COORDINATES, GRIPS, MULTIPLIERS, NORMAL_LOADS, RATES, TORQUES, UNITS, WHEELS  # noqa: E402
from ._results import (  # noqa: E402
    ContactSummary,
    Interrupted,
    MotorElectrical,
    MotorReport,
    MotorTorqueNeed,
    Result,
    RunError,
    SolverError,
    Summary,
    TrackingSummary,
)
from ._identify import ExperimentFit, IdentifyResult, identify  # noqa: E402
from ._plan import PlanInfeasible, PlanResult, Stretch, plan  # noqa: E402
from ._sweep import sweep  # noqa: E402
from ._export import export  # noqa: E402

__version__ = _core.__version__

__all__ = [
    "Params",
    "Scenario",
    "Motion",
    "Tracking",
    "simulate",
    "inverse",
    "drive",
    "track",
    "sweep",
    "identify",
    "export",
    "IdentifyResult",
    "ExperimentFit",
    "plan",
    "PlanResult",
    "Stretch",
    "PlanInfeasible",
    "Result",
    "Summary",
    "ContactSummary",
    "MotorElectrical",
    "MotorReport",
    "MotorTorqueNeed",
    "TrackingSummary",
    "RunError",
    "SolverError",
    "Interrupted",
    "COMMANDS",
    "COORDINATES",
    "RATES",
    "TORQUES",
    "MULTIPLIERS",
    "NORMAL_LOADS",
    "GRIPS",
    "WHEELS",
    "CONTACTS",
    "UNITS",
    "twist_from_wheel_rates",
    "wheel_rates_from_twist",
    "holonomic_invariant",
    "constraint_matrix",
    "constraint_matrix_dot",
    "null_space_basis",
    "null_space_basis_dot",
    "outer_loops",
    "coordinate_rates",
    "mass_matrix",
    "bias_forces",
    "kinetic_energy",
    "reduced_dynamics",
    "forward_dynamics",
    "inverse_dynamics",
    "contact_loads",
    "stepper_wheel_torque",
    "stepper_motor_torque",
    "stepper_amplitude",
    "stepper_pullout_torque",
    "stepper_wheel_torque_limit",
    "stepper_load_angle",
    "stepper_steady_torque_margin",
    "stepper_lost_steps",
    "stepper_torque_margin",
    "stepper_constants",
    "dynamometer_curve",
    "pullout_curve",
]
