"""ricimaf.export (docs/export.md): the same text as ricimaf-sim export, the file written, the errors."""

import os
import subprocess
from pathlib import Path

import pytest

import ricimaf

ROOT = Path(__file__).resolve().parents[2]
PARAMS = ROOT / "data" / "params.yaml"


@pytest.mark.parametrize("fmt, first", [("urdf", "<?xml"), ("mjcf", "<mujoco")])
def test_export_is_the_command_lines_text(tmp_path, fmt, first):
    text = ricimaf.export(str(PARAMS), fmt, output=tmp_path / "robot.xml")
    assert text.startswith(first)
    assert (tmp_path / "robot.xml").read_text() == text
    for joint in ricimaf.COORDINATES:
        assert f'name="{joint}"' in text
    sim = os.environ.get("RICIMAF_SIM")
    if sim:
        out = subprocess.run([sim, "export", "--params", str(PARAMS), "--format", fmt],
                             capture_output=True, text=True, check=True).stdout
        assert out == text


def test_export_of_a_params_object_follows_its_values():
    p = ricimaf.Params.from_file(str(PARAMS))
    # N = 1: the armature is J_m = 5.4e-6 (data/params.yaml); N = 3: 9 x 5.4e-6
    assert 'armature="5.4e-06"' in ricimaf.export(p, "mjcf")
    assert 'armature="4.86e-05"' in ricimaf.export(p.replace({"motor": {"gear_ratio": 3.0}}), "mjcf")


def test_export_errors():
    with pytest.raises(ValueError, match="the formats are urdf, mjcf"):
        ricimaf.export(str(PARAMS), "sdf")
    with pytest.raises(TypeError, match="ricimaf.Params or a parameter file"):
        ricimaf.export(42, "urdf")
