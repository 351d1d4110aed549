"""Result.to_mcap (docs/export.md): the file read back with the MCAP reader, every value compared.

Skipped when the mcap package is absent (it is not in Debian 12; scripts/check-pip-numpy2.sh runs
this file in a virtual environment that has it)."""

import dataclasses
import json
import math

import numpy as np
import pytest

import ricimaf
from conftest import DATA_PARAMS, SCENARIOS, SOURCE

mcap_reader = pytest.importorskip("mcap.reader", reason="the mcap package is not installed (pip install mcap)")

from ricimaf import _mcap  # noqa: E402


def read(path):
    """{topic: [(log_time, message dict)]}, {schema title by topic}, {metadata name: dict}."""
    topics, schemas, metadata = {}, {}, {}
    with open(path, "rb") as f:
        reader = mcap_reader.make_reader(f)
        for schema, channel, message in reader.iter_messages():
            assert channel.message_encoding == "json" and schema.encoding == "jsonschema"
            schemas[channel.topic] = json.loads(schema.data)["title"]
            topics.setdefault(channel.topic, []).append((message.log_time, json.loads(message.data)))
        for record in reader.iter_metadata():
            metadata[record.name] = dict(record.metadata)
    return topics, schemas, metadata


def table(messages, names):
    """The messages' fields `names` as a (rows, names) array, null read as NaN."""
    return np.array([[np.nan if m[c] is None else m[c] for c in names] for _, m in messages], dtype=float)


def same(read_back, values):
    """The file's values against the result's: equal, and NaN (null) exactly where the result is NaN or
    infinite (JSON has neither)."""
    finite = np.isfinite(values)
    return np.array_equal(read_back[finite], values[finite]) and bool(np.isnan(read_back[~finite]).all())


def check_file(result, path):
    result.to_mcap(path)
    topics, schemas, metadata = read(path)
    assert schemas["/pose"] == "foxglove.PoseInFrame" and schemas["/tf"] == "foxglove.FrameTransform"
    n = len(result)
    for topic in ("/pose", "/tf", "/wheels", "/columns"):
        assert len(topics[topic]) == n, topic
    # log time in ns from the row's time: exact to the nanosecond (t < 1e6 s, so t * 1e9 is below 2^53
    # and rounds to the nearest integer ns); the messages' timestamps the same
    ns = np.array([m[0] for m in topics["/columns"]])
    assert np.array_equal(ns, np.round(result["t"] * 1e9).astype(np.int64))
    for topic in ("/pose", "/tf", "/wheels", "/columns"):
        stamps = [(m["timestamp"]["sec"], m["timestamp"]["nsec"]) for _, m in topics[topic]]
        assert stamps == [(int(k) // 10**9, int(k) % 10**9) for k in ns], topic
    assert set(topics["/columns"][0][1]) == {"timestamp", *result.columns}
    assert same(table(topics["/columns"], result.columns), result.values)
    assert set(topics["/wheels"][0][1]) == {"timestamp", *_mcap.WHEEL_COLUMNS}
    assert same(table(topics["/wheels"], _mcap.WHEEL_COLUMNS),
                np.column_stack([result[c] for c in _mcap.WHEEL_COLUMNS]))
    assert all(m["frame_id"] == "odom" for _, m in topics["/pose"])
    assert all(m["parent_frame_id"] == "odom" and m["child_frame_id"] == "base_link" for _, m in topics["/tf"])
    xy0 = np.column_stack([result["x"], result["y"], np.zeros(n)])
    for position in ([m["pose"]["position"] for _, m in topics["/pose"]], [m["translation"] for _, m in topics["/tf"]]):
        assert same(np.array([[p["x"], p["y"], p["z"]] for p in position], dtype=float), xy0)
    for quat in ([m["pose"]["orientation"] for _, m in topics["/pose"]], [m["rotation"] for _, m in topics["/tf"]]):
        q = np.array([[o["x"], o["y"], o["z"], o["w"]] for o in quat])
        assert not q[:, :2].any()
        # the heading back from the quaternion: sin, cos and atan2 are each within an ulp or two, so
        # 2 atan2(z, w) is psi modulo 2 pi to a few eps of max(1, |psi|)
        back = 2.0 * np.arctan2(q[:, 2], q[:, 3])
        err = np.abs(np.remainder(back - result["psi"] + np.pi, 2 * np.pi) - np.pi)
        assert (err <= 1e-14 * np.maximum(1.0, np.abs(result["psi"]))).all(), err.max()
        assert (np.abs(q[:, 2] ** 2 + q[:, 3] ** 2 - 1.0) <= 4e-16).all()
    motors = _mcap.motor_columns(result.columns)
    if motors:
        assert len(topics["/motors"]) == n
        assert same(table(topics["/motors"], motors), np.column_stack([result[c] for c in motors]))
    else:
        assert "/motors" not in topics
    # the summary, every field as text; units by column
    assert metadata["ricimaf.summary"] == _mcap.flatten(result.summary)
    assert float(metadata["ricimaf.summary"]["max_constraint_residual"]) == result.summary.max_constraint_residual
    assert metadata["ricimaf.summary"]["text"] == result.summary.text
    assert metadata["ricimaf.units"] == result.units
    assert metadata["ricimaf.run"] == {"command": result.command, "rows": str(n), "error": "none"}
    return topics


def test_simulate_run_as_mcap(tmp_path):
    r = ricimaf.simulate(str(DATA_PARAMS), str(SCENARIOS / "turn.yaml"), integrator="rk")
    topics = check_file(r, tmp_path / "turn.mcap")
    assert "/motors" not in topics
    # the turn turns: the heading at the end is not the start's (a file of one repeated row would fail)
    assert r["psi"][-1] != r["psi"][0]


def test_drive_run_has_motor_channel(tmp_path):
    r = ricimaf.drive(str(DATA_PARAMS), str(SOURCE / "examples/motions/stepper_gentle.yaml"), integrator="rk")
    topics = check_file(r, tmp_path / "drive.mcap")
    assert {"load_angle_r", "load_angle_l", "theta_cmd_r", "torque_limit_l"} <= set(topics["/motors"][0][1])


def test_non_finite_values_are_null(tmp_path):
    r = ricimaf.simulate(str(DATA_PARAMS), str(SCENARIOS / "turn.yaml"), integrator="rk")
    r.values = r.values[:20].copy()  # 20 rows are enough here
    r.summary = dataclasses.replace(r.summary, rows=20)
    r.values[3, r.columns.index("grip_caster")] = np.inf
    r.values[4, r.columns.index("normal_r")] = np.nan
    topics = check_file(r, tmp_path / "nan.mcap")
    assert topics["/columns"][3][1]["grip_caster"] is None and topics["/columns"][4][1]["normal_r"] is None
