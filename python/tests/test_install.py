"""`cmake --install` of the python component gives a package that imports and runs on its own."""

import os
import pathlib
import subprocess
import sys

import pytest

from conftest import DATA_PARAMS, SCENARIOS


def test_cmake_install_python_component(tmp_path):
    build = os.environ.get("RICIMAF_BUILD_DIR")
    if not build:
        pytest.skip("RICIMAF_BUILD_DIR is not set (ctest sets it)")
    prefix = tmp_path / "prefix"
    subprocess.run(["cmake", "--install", build, "--component", "python", "--prefix", str(prefix)], check=True,
                   capture_output=True)
    site = prefix / "lib" / f"python{sys.version_info.major}.{sys.version_info.minor}" / "site-packages"
    installed = sorted(p.name for p in (site / "ricimaf").iterdir())
    assert "__init__.py" in installed and "_core.pyi" in installed and "py.typed" in installed
    assert any(name.startswith("_core.") and name.endswith(".so") for name in installed)
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = str(site)
    code = ("import ricimaf; print(ricimaf.__file__); "
            f"r = ricimaf.simulate({str(DATA_PARAMS)!r}, {str(SCENARIOS / 'turn.yaml')!r}, integrator='rk'); "
            "print(len(r))")
    out = subprocess.run([sys.executable, "-c", code], env=env, cwd=tmp_path, check=True, capture_output=True,
                         text=True).stdout.split()
    assert pathlib.Path(out[0]).is_relative_to(site) and out[1] == "501"
