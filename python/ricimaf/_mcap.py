"""A run as an MCAP file (Result.to_mcap; docs/export.md "Runs as MCAP"): the pose as Foxglove's
PoseInFrame and FrameTransform, the wheel and motor signals and every column as named channels,
the summary as metadata. JSON encoding with JSON schemas, so that Foxglove and PlotJuggler open
it without a schema of ours compiled in. Needs the ``mcap`` package (PyPI), imported only here."""

from __future__ import annotations

import dataclasses
import json
import math
import os
from typing import Any, Dict, List, Optional, Sequence, Union

#: the frame of the pose (docs/model.md section 2's world frame W on the floor) and of the robot (O)
WORLD_FRAME = "odom"
ROBOT_FRAME = "base_link"
#: the wheel and caster signals of every run (docs/files.md's columns)
WHEEL_COLUMNS = ("theta_r", "theta_l", "dtheta_r", "dtheta_l", "tau_r", "tau_l", "sigma", "dsigma", "theta_c",
                 "dtheta_c")
#: the columns every command has (docs/files.md: 23 fixed and 6 load columns); a command's own
#: columns of one motor end in _r or _l and go to /motors
COMMON_COLUMNS = 29

_TIME = {"type": "object", "title": "time", "properties": {"sec": {"type": "integer", "minimum": 0},
                                                           "nsec": {"type": "integer", "minimum": 0}}}
_VECTOR3 = {"type": "object", "properties": {k: {"type": "number"} for k in ("x", "y", "z")}}
_QUATERNION = {"type": "object", "properties": {k: {"type": "number"} for k in ("x", "y", "z", "w")}}
#: Foxglove's schemas (foxglove/schemas, JSON), the fields used here
POSE_IN_FRAME_SCHEMA = {
    "title": "foxglove.PoseInFrame",
    "description": "A timestamped pose for an object or reference frame in 3D space",
    "type": "object",
    "properties": {
        "timestamp": _TIME,
        "frame_id": {"type": "string"},
        "pose": {"type": "object", "properties": {"position": _VECTOR3, "orientation": _QUATERNION}},
    },
}
FRAME_TRANSFORM_SCHEMA = {
    "title": "foxglove.FrameTransform",
    "description": "A transform between two reference frames in 3D space",
    "type": "object",
    "properties": {
        "timestamp": _TIME,
        "parent_frame_id": {"type": "string"},
        "child_frame_id": {"type": "string"},
        "translation": _VECTOR3,
        "rotation": _QUATERNION,
    },
}


def _mcap_writer():
    try:
        from mcap.writer import Writer
    except ImportError as e:
        raise ImportError("Result.to_mcap() needs the mcap package (pip install mcap; it is not in Debian 12)") from e
    return Writer


def nanoseconds(t: float) -> int:
    """A row's time [s] as MCAP's log time [ns] (runs start at t >= 0)."""
    return int(round(t * 1e9))


def json_value(v: float) -> Optional[float]:
    """A column's value in JSON: the number, or null for NaN and +-inf (JSON has neither)."""
    v = float(v)
    return v if math.isfinite(v) else None


def flatten(value: Any, prefix: str = "") -> Dict[str, str]:
    """The summary as MCAP metadata ({str: str}): nested fields joined by '.', list items by
    their index, floats as repr() (which reads back to the same float), None as "none"."""
    out: Dict[str, str] = {}
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        value = {f.name: getattr(value, f.name) for f in dataclasses.fields(value)}
    if isinstance(value, dict):
        for k, v in value.items():
            out.update(flatten(v, f"{prefix}{k}."))
    elif isinstance(value, (list, tuple)):
        for i, v in enumerate(value):
            out.update(flatten(v, f"{prefix}{i}."))
    else:
        key = prefix[:-1]
        out[key] = "none" if value is None else repr(value) if isinstance(value, float) else str(value)
    return out


def _row_schema(title: str, names: Sequence[str], units: Dict[str, str]) -> Dict[str, Any]:
    props: Dict[str, Any] = {"timestamp": _TIME}
    for n in names:
        props[n] = {"type": ["number", "null"], "description": f"[{units.get(n, '')}] (null: NaN or infinite)"}
    return {"title": title, "type": "object", "properties": props}


def motor_columns(columns: Sequence[str]) -> List[str]:
    """The command's own columns of one motor (drive, track with a stepper drive): load angles,
    commands, currents, voltages, torque limits."""
    return [c for c in columns[COMMON_COLUMNS:] if c.endswith("_r") or c.endswith("_l")]


def write_mcap(result, path: Union[str, os.PathLike]) -> None:
    """Writes `result` (a ricimaf.Result) to the MCAP file `path` (docs/export.md)."""
    Writer = _mcap_writer()
    columns = list(result.columns)
    units = dict(result.units)
    for name in ("t", "x", "y", "psi") + WHEEL_COLUMNS:
        if name not in result:
            raise ValueError(f"Result.to_mcap(): the run has no column {name!r} (a result of simulate, inverse, "
                             "drive or track has it)")
    motors = motor_columns(columns)
    with open(path, "wb") as f:
        w = Writer(f)
        w.start(profile="", library="ricimaf")

        def channel(topic: str, schema: Dict[str, Any]) -> int:
            sid = w.register_schema(name=schema["title"], encoding="jsonschema", data=json.dumps(schema).encode())
            return w.register_channel(topic=topic, message_encoding="json", schema_id=sid)

        pose = channel("/pose", POSE_IN_FRAME_SCHEMA)
        tf = channel("/tf", FRAME_TRANSFORM_SCHEMA)
        wheels = channel("/wheels", _row_schema("ricimaf.Wheels", WHEEL_COLUMNS, units))
        motor = channel("/motors", _row_schema("ricimaf.Motors", motors, units)) if motors else None
        row = channel("/columns", _row_schema("ricimaf.Row", columns, units))
        index = {c: j for j, c in enumerate(columns)}
        values = result.values
        for i in range(values.shape[0]):
            v = values[i]
            t = float(v[index["t"]])
            ns = nanoseconds(t)
            stamp = {"sec": ns // 1_000_000_000, "nsec": ns % 1_000_000_000}
            psi = float(v[index["psi"]])
            position = {"x": json_value(v[index["x"]]), "y": json_value(v[index["y"]]), "z": 0.0}
            rotation = {"x": 0.0, "y": 0.0, "z": math.sin(psi / 2), "w": math.cos(psi / 2)}

            def add(cid: int, message: Dict[str, Any]) -> None:
                w.add_message(channel_id=cid, log_time=ns, publish_time=ns, sequence=i,
                              data=json.dumps(message, allow_nan=False).encode())

            add(pose, {"timestamp": stamp, "frame_id": WORLD_FRAME,
                       "pose": {"position": position, "orientation": rotation}})
            add(tf, {"timestamp": stamp, "parent_frame_id": WORLD_FRAME, "child_frame_id": ROBOT_FRAME,
                     "translation": position, "rotation": rotation})
            add(wheels, {"timestamp": stamp, **{c: json_value(v[index[c]]) for c in WHEEL_COLUMNS}})
            if motor is not None:
                add(motor, {"timestamp": stamp, **{c: json_value(v[index[c]]) for c in motors}})
            add(row, {"timestamp": stamp, **{c: json_value(v[index[c]]) for c in columns}})
        if result.summary is not None:
            w.add_metadata(name="ricimaf.summary", data=flatten(result.summary))
        w.add_metadata(name="ricimaf.units", data={c: units.get(c, "") for c in columns})
        w.add_metadata(name="ricimaf.run", data={"command": result.command, "rows": str(len(result)),
                                                 "error": "none" if result.error is None else str(result.error)})
        w.finish()
