"""ricimaf.export: the robot of a parameter set as a URDF or MJCF model (docs/export.md)."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Optional, Union

from . import _core

__all__ = ["export"]


def export(
    params: Union["_core.Params", str, os.PathLike],
    format: str,
    output: Optional[Union[str, os.PathLike]] = None,
) -> str:
    """The robot as a URDF (``format="urdf"``) or MJCF (``"mjcf"``, MuJoCo) model, as
    ``ricimaf-sim export`` writes it: the bodies of docs/model.md section 6 with their masses [kg], mass
    centres [m] and inertias [kg m^2], the joints named as the coordinates (x, y, psi, theta_r,
    theta_l, sigma, theta_c), the rotor's N^2 J_m on the wheels, D as joint damping
    (docs/export.md). ``params``: a Params or the path of a parameter file. With ``output`` the
    text is also written to that file. Returns the text; raises ValueError for another format or
    inertias no rigid body has."""
    source = ""
    if isinstance(params, (str, os.PathLike)):
        source = os.fspath(params)
        params = _core.Params.from_file(source)
    elif not isinstance(params, _core.Params):
        raise TypeError(f"params must be a ricimaf.Params or a parameter file's path, not {type(params).__name__}")
    text = _core.export_robot(params, format, source)
    if output is not None:
        Path(output).write_text(text)
    return text
