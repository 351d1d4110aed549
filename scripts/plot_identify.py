#!/usr/bin/env python3
"""Plot an identification fit: each experiment's logged x-y path and heading against the model
before the fit (the start parameters) and after it (the fitted parameters), docs/model.md section 16,
docs/identification.md.

    python3 scripts/plot_identify.py EXPERIMENTS START_PARAMS FITTED_PARAMS [OUT.png] [--sim ricimaf-sim]

OUT.png defaults to EXPERIMENTS with .fit.png (beside the experiments file).

The model runs are `ricimaf-sim simulate` (scenario experiments) or `drive` (motion experiments)
at rtol 1e-10 with the rk integrator, as `identify` runs them. Needs matplotlib and PyYAML-free
Python 3 (the experiments file is read with a minimal reader below: it only needs each
experiment's name, command, input, log and holdout, one key a line as docs/files.md writes it).
"""
import argparse
import pathlib
import csv
import io
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def experiments_of(path):
    """The experiments of an experiments file written one key a line (name, command, input, log, holdout)."""
    out, cur = [], None
    for raw in open(path):
        line = raw.split("#", 1)[0].rstrip()
        s = line.strip()
        if s.startswith("- name:"):
            cur = {"name": s.split(":", 1)[1].strip(), "holdout": False}
            out.append(cur)
        elif cur is not None and ":" in s and not s.startswith("-"):
            k, v = (p.strip() for p in s.split(":", 1))
            if k in ("command", "input", "log"):
                cur[k] = v
            elif k == "holdout":
                cur[k] = v.lower() == "true"
    return out


def read_csv(text):
    rows = list(csv.DictReader(io.StringIO(text)))
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def run_model(sim, command, params, input_path):
    flag = "--scenario" if command == "simulate" else "--motion"
    out = subprocess.run(
        [sim, command, "--params", params, flag, input_path, "--rtol", "1e-10", "--atol", "1e-12",
         "--integrator", "rk", "-q"],
        check=True, capture_output=True, text=True)
    return read_csv(out.stdout)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("experiments")
    ap.add_argument("start")
    ap.add_argument("fitted")
    ap.add_argument("out", nargs="?", help="the PNG (default: beside the experiments file, with .fit.png)")
    ap.add_argument("--sim", default="ricimaf-sim")
    a = ap.parse_args()
    a.out = a.out or str(pathlib.Path(a.experiments).with_suffix("")) + ".fit.png"
    base = os.path.dirname(os.path.abspath(a.experiments))
    exps = experiments_of(a.experiments)
    fig, axes = plt.subplots(2, len(exps), figsize=(4.2 * len(exps), 7.5), squeeze=False)
    for j, e in enumerate(exps):
        inp = os.path.join(base, e["input"])
        log = read_csv(open(os.path.join(base, e["log"])).read())
        before = run_model(a.sim, e["command"], a.start, inp)
        after = run_model(a.sim, e["command"], a.fitted, inp)
        top, bottom = axes[0][j], axes[1][j]
        title = e["name"] + (" (held out)" if e["holdout"] else "")
        if "x" in log and "y" in log:
            top.plot(log["x"], log["y"], ".", ms=2, color="0.3", label="log")
        top.plot(before["x"], before["y"], "--", color="tab:red", label="model, start")
        top.plot(after["x"], after["y"], "-", color="tab:blue", label="model, fitted")
        top.set_title(title)
        top.set_xlabel("x [m]")
        top.set_ylabel("y [m]")
        top.set_aspect("equal", adjustable="datalim")
        if "psi" in log:
            bottom.plot(log["t"], log["psi"], ".", ms=2, color="0.3", label="log")
        bottom.plot(before["t"], before["psi"], "--", color="tab:red", label="model, start")
        bottom.plot(after["t"], after["psi"], "-", color="tab:blue", label="model, fitted")
        bottom.set_xlabel("t [s]")
        bottom.set_ylabel("psi [rad]")
        if j == 0:
            top.legend(fontsize=8)
    fig.suptitle("identify: logged runs against the model before and after the fit")
    fig.tight_layout()
    fig.savefig(a.out, dpi=90)
    return 0


if __name__ == "__main__":
    sys.exit(main())
