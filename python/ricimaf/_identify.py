"""identify(): parameters fitted to logged runs (docs/model.md section 16), the command line's
``ricimaf-sim identify`` as a function returning an IdentifyResult (the report's figures, the
fitted Params). The fit itself is C++ (ricimaf/commands/identify.hpp, ``_core.identify``), run
with the GIL released."""

from __future__ import annotations

import dataclasses
import os
from typing import Dict, List, Tuple, Union

import numpy as np

from . import _core
from ._commands import ParamsLike, as_params
from ._core import Params

__all__ = ["identify", "IdentifyResult", "ExperimentFit"]


@dataclasses.dataclass(frozen=True)
class ExperimentFit:
    """One experiment's normalised residuals: RMS at the start and at the estimate."""

    holdout: bool
    observations: int
    rms_before: float
    rms_after: float


@dataclasses.dataclass(frozen=True)
class IdentifyResult:
    """What identify() found; per-key figures are dicts by parameter-file key, in the order of
    ``keys`` (the experiments file's ``fit``). A key the data cannot determine has std_error inf and
    is listed in ``unresolved``; its row and column of ``correlation`` are nan."""

    fitted: Params  #: the start parameters with the estimates
    keys: List[str]
    estimate: Dict[str, float]
    std_error: Dict[str, float]  #: sqrt(diag (J^T W J)^-1), not scaled by chi2_reduced
    start: Dict[str, float]
    scale: Dict[str, float]  #: z = p / scale, the units of the Jacobian and the singular values
    bounds: Dict[str, Tuple[float, float]]
    correlation: np.ndarray  #: (len(keys), len(keys))
    chi2_reduced: float
    chi2: float
    chi2_start: float
    observations: int  #: residuals of the fitted experiments
    singular_values: List[float]  #: of the weighted Jacobian dr/dz, descending
    singular_directions: np.ndarray  #: column k: the direction of singular value k, in z
    unresolved: List[str]
    at_bound: List[str]
    experiments: Dict[str, ExperimentFit]
    iterations: int
    simulations: int
    seconds: float
    converged: bool
    stop_reason: str
    report_yaml: str  #: the report as the command line's --report writes it
    summary: str  #: the summary the command line writes on standard error


def identify(
    params: ParamsLike,
    experiments: Union[str, "os.PathLike[str]"],
    *,
    rtol: float = 1e-10,
    atol: float = 1e-12,
    integrator: str = "rk",
    max_iterations: int = 50,
    step: float = 1e-3,
) -> IdentifyResult:
    """Fits the keys of the experiments file's ``fit`` to its logged runs, starting from ``params``
    (a Params, a parameter file or a mapping), and predicts its held-out runs (docs/model.md section 16,
    docs/identification.md). ValueError for a bad file or option, with the command line's message."""
    d = _core.identify(
        as_params(params),
        os.fspath(experiments),
        rtol=rtol,
        atol=atol,
        integrator=integrator,
        max_iterations=max_iterations,
        step=step,
    )
    d["experiments"] = {name: ExperimentFit(**f) for name, f in d["experiments"].items()}
    d["bounds"] = {k: tuple(v) for k, v in d["bounds"].items()}
    return IdentifyResult(**d)
