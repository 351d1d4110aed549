"""The example scripts as a user runs them: they write beside the user's files or into the
working directory (never into docs/img/ unless told), gain_sweep.py takes any Kanayama tracking
file, and plot_pullout.py overlays several curves and marks a run's operating points."""

import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

import ricimaf
from conftest import DATA_PARAMS, SOURCE

IMG = SOURCE / "docs" / "img"


def env():
    """The environment of a script: this ricimaf package first on the path."""
    e = dict(os.environ)
    e["PYTHONPATH"] = os.pathsep.join(p for p in sys.path if p)  # the imports of this process
    e["MPLBACKEND"] = "Agg"
    return e


def run_script(script, args, cwd):
    return subprocess.run([sys.executable, str(SOURCE / script), *map(str, args)], cwd=cwd, env=env(),
                          capture_output=True, text=True, timeout=120)


def images():
    """docs/img/'s figures and their modification times (a script must not touch them)."""
    return {p.name: p.stat().st_mtime_ns for p in IMG.iterdir()}


def write_csv(path, columns, values):
    np.savetxt(path, values, delimiter=",", header=",".join(columns), comments="", fmt="%.17g")


def params_with_supply(tmp_path, volts):
    path = tmp_path / f"p{volts:g}.yaml"
    path.write_text(ricimaf.Params.from_file(DATA_PARAMS).replace({"stepper.supply_voltage": volts}).to_yaml())
    return path


def test_plot_pullout_overlays_two_supplies_and_marks_a_run(tmp_path):
    before = images()
    curves = []
    for volts in (12.0, 24.0):
        p = params_with_supply(tmp_path, volts)
        c = ricimaf.pullout_curve(ricimaf.Params.from_file(p))
        names = ["full_steps_per_s", "motor_rev_per_s", "wheel_rate", "robot_speed", "torque_motor", "torque_wheel"]
        write_csv(tmp_path / f"curve{volts:g}.csv", names, np.column_stack([c[n] for n in names]))
        curves.append((tmp_path / f"curve{volts:g}.csv", p))
    motion = {"duration": 0.5, "output_step": 0.05, "wheel_rates": [[0.0, 0.0, 0.0], [0.3, 20.0, 15.0]]}
    run = ricimaf.drive(DATA_PARAMS, motion, integrator="rk")
    write_csv(tmp_path / "run.csv", run.columns, run.values)
    work = tmp_path / "work"
    work.mkdir()
    proc = run_script("examples/plot_pullout.py",
                      [curves[0][0], curves[1][0], "--params", curves[0][1], "--params", curves[1][1],
                       "--run", tmp_path / "run.csv"], cwd=work)
    assert proc.returncode == 0, proc.stderr
    # both curves, each with its own supply, and one operating point per wheel and row
    assert f"curve {curves[0][0]}: 12 V, 1.2 A RMS" in proc.stdout
    assert f"curve {curves[1][0]}: 24 V, 1.2 A RMS" in proc.stdout
    assert f"run {tmp_path / 'run.csv'}: {2 * len(run)} operating points" in proc.stdout
    # the PNG beside the first curve's CSV, none in the working directory or docs/img
    assert (tmp_path / "curve12.png").stat().st_size > 0
    assert list(work.iterdir()) == []
    assert images() == before
    # --output puts it where asked; a parameter file per curve or one for all
    proc = run_script("examples/plot_pullout.py", [curves[0][0], curves[1][0], "--params", curves[0][1],
                                                   "--output", work / "both.png"], cwd=work)
    assert proc.returncode == 0, proc.stderr
    assert (work / "both.png").exists()
    bad = run_script("examples/plot_pullout.py", [curves[0][0], curves[1][0], tmp_path / "run.csv", "--params",
                                                  curves[0][1], "--params", curves[1][1]], cwd=work)
    assert bad.returncode == 2 and "2 parameter files for 3 curves" in bad.stderr


def test_gain_sweep_takes_any_kanayama_tracking_file_and_writes_here(tmp_path):
    before = images()
    tracking = SOURCE / "examples" / "tracking" / "lemniscate_kanayama_torque.yaml"
    proc = run_script("examples/python/gain_sweep.py",
                      [tracking, "--duration", "0.4", "--kx", "2,5", "--ky", "16", "--workers", "1"], cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert "lemniscate_kanayama_torque.yaml (lemniscate, torque drive): RMS position error from t = 0.2 s" in proc.stdout
    # the figure in the working directory, docs/img untouched
    assert (tmp_path / "gain_sweep.png").stat().st_size > 0
    assert images() == before
    # the table's cell is the run's late-window RMS [mm]
    d = ricimaf.Tracking.from_file(tracking).to_dict()
    d["duration"] = 0.4
    d["controller"]["gains"] = {"kx": 2.0, "ky": 16.0, "ktheta": 8.0}
    r = ricimaf.track(DATA_PARAMS, ricimaf.Tracking.from_dict(d, base_dir=str(tracking.parent)), integrator="rk")
    row = next(line for line in proc.stdout.splitlines() if line.split()[:1] == ["16"])
    assert float(row.split()[1].rstrip("*")) == pytest.approx(1e3 * r.summary.tracking.window_rms_position_error,
                                                               abs=5e-4)
    other = run_script("examples/python/gain_sweep.py",
                       [SOURCE / "examples" / "tracking" / "circle_lookahead_torque.yaml"], cwd=tmp_path)
    assert other.returncode == 2 and "controller.outer is lookahead" in other.stderr
