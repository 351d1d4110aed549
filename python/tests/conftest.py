"""Shared fixtures of the Python suite: paths, the reference cases, the command line."""

import os
import pathlib
import subprocess

import numpy as np
import pytest

import ricimaf

SOURCE = pathlib.Path(__file__).resolve().parents[2]
REFERENCE = SOURCE / "tests" / "reference"
DATA_PARAMS = SOURCE / "data" / "params.yaml"
SCENARIOS = SOURCE / "examples" / "scenarios"


def pytest_report_header(config):
    return f"ricimaf {ricimaf.__version__} from {pathlib.Path(ricimaf.__file__).parent}, _core {ricimaf._core.__file__}"


def read_csv(path_or_text, text=False):
    """A CSV as (header, (rows, columns) float64 array); `inf`, `nan` read as Python's float() does."""
    content = path_or_text if text else pathlib.Path(path_or_text).read_text()
    lines = [line for line in content.splitlines() if line]
    header = lines[0].split(",")
    rows = [[float(x) for x in line.split(",")] for line in lines[1:]]
    values = np.array(rows, dtype=float).reshape(len(rows), len(header))
    return header, values


@pytest.fixture(scope="session")
def sim():
    """The ricimaf-sim executable of this build (RICIMAF_SIM, set by ctest), or skip."""
    path = os.environ.get("RICIMAF_SIM")
    if not path or not os.path.exists(path):
        pytest.skip("RICIMAF_SIM is not set to a ricimaf-sim executable")
    return path


def run_cli(sim, args, output, check=True):
    """Runs ricimaf-sim with `args` and --output `output`; returns the CompletedProcess."""
    proc = subprocess.run([sim, *args, "--output", str(output)], capture_output=True, text=True)
    if check and proc.returncode != 0:
        raise AssertionError(f"ricimaf-sim {args} failed ({proc.returncode}): {proc.stderr}")
    return proc


@pytest.fixture(scope="session")
def params():
    return ricimaf.Params.from_file(DATA_PARAMS)
