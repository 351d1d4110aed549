"""Every public reference case through Python by the README's rule, and the Python result equal,
number for number, to the CSV ricimaf-sim writes for the same run."""

import numpy as np
import pytest

import ricimaf
from conftest import DATA_PARAMS, REFERENCE, SCENARIOS, SOURCE, read_csv, run_cli

TRACKING = SOURCE / "examples" / "tracking"
from reference_rule import compare

TIGHT = dict(rtol=1e-10, atol=1e-12)  # the tolerances the reference rule is meant for
SIMULATE_CASES = ["straight_then_turn", "reverse_flip"]
INVERSE_CASES = ["trapezoid_turn", "hard_stop"]

# docs/files.md, "Trajectory CSV" and "Load columns", typed from the document
COLUMNS = ("t,x,y,psi,theta_r,theta_l,sigma,theta_c,dtheta_r,dtheta_l,dsigma,dtheta_c,v,omega,tau_r,tau_l,"
           "lambda_lat,lambda_r,lambda_l,lambda_caster_roll,lambda_caster_lat,kinetic_energy,constraint_residual,"
           "normal_r,normal_l,normal_caster,grip_r,grip_l,grip_caster").split(",")


def same_numbers(a, b):
    """Equal as doubles, entry by entry (nan equal to nan, inf to inf of its sign)."""
    a, b = np.asarray(a), np.asarray(b)
    return a.shape == b.shape and bool(np.all((a == b) | (np.isnan(a) & np.isnan(b))))


@pytest.mark.parametrize("integrator", ["ida", "rk"])
@pytest.mark.parametrize("case", SIMULATE_CASES)
def test_simulate_reference(case, integrator):
    header, expected = read_csv(REFERENCE / f"{case}.csv")
    r = ricimaf.simulate(REFERENCE / "params_default.yaml", REFERENCE / f"{case}.scenario.yaml",
                         integrator=integrator, **TIGHT)
    assert r.columns == COLUMNS
    ok, worst, where = compare(header, expected, r)
    assert ok, f"{case} ({integrator}): worst ratio {worst:.3g}: {where}"


@pytest.mark.parametrize("case", INVERSE_CASES)
def test_inverse_reference(case):
    header, expected = read_csv(REFERENCE / f"{case}.csv")
    r = ricimaf.inverse(REFERENCE / "params_default.yaml", REFERENCE / f"{case}.motion.yaml", **TIGHT)
    assert r.columns == COLUMNS
    ok, worst, where = compare(header, expected, r)
    assert ok, f"{case}: worst ratio {worst:.3g}: {where}"


DRIVE_CASES = ["stepper_gentle", "stepper_stall"]


@pytest.mark.parametrize("integrator", ["ida", "rk"])
@pytest.mark.parametrize("case", DRIVE_CASES)
def test_drive_reference(case, integrator):
    header, expected = read_csv(REFERENCE / f"{case}.csv")
    params = ricimaf.Params.from_file(REFERENCE / f"{case}.params.yaml")
    r = ricimaf.drive(params, REFERENCE / f"{case}.motion.yaml", integrator=integrator, **TIGHT)
    assert r.columns == header
    n = params["stepper.rotor_teeth"] * params["motor.gear_ratio"]
    ok, worst, where = compare(header, expected, r, electrical_per_wheel=n)
    assert ok, f"{case} ({integrator}): worst ratio {worst:.3g}: {where}"
    # the summary's report matches the expected table's last row
    last = tuple(int(v) for v in expected[-1, [header.index("lost_steps_r"), header.index("lost_steps_l")]])
    assert r.summary.lost_steps == last
    assert [m.pole_slip for m in r.summary.stepper] == [s != 0 for s in last]


def test_drive_needs_a_stepper_section():
    with pytest.raises(ValueError, match="stepper"):
        ricimaf.drive(REFERENCE / "params_default.yaml", REFERENCE / "stepper_gentle.motion.yaml")


def test_the_rule_fails_a_wrong_run():
    # the rule is not vacuous: a run with another caster trail misses the reference
    header, expected = read_csv(REFERENCE / "straight_then_turn.csv")
    p = ricimaf.Params.from_file(REFERENCE / "params_default.yaml")
    p["geometry.caster_trail"] = 0.02 * (1 + 1e-3)
    r = ricimaf.simulate(p, REFERENCE / "straight_then_turn.scenario.yaml", integrator="rk", **TIGHT)
    ok, worst, _ = compare(header, expected, r)
    assert not ok and worst > 1


CLI_RUNS = [
    ("simulate", "--scenario", REFERENCE / "reverse_flip.scenario.yaml", REFERENCE / "params_default.yaml", {}),
    ("simulate", "--scenario", REFERENCE / "reverse_flip.scenario.yaml", REFERENCE / "params_default.yaml",
     {"integrator": "rk"}),
    ("simulate", "--scenario", SCENARIOS / "bench10.yaml", DATA_PARAMS, {"integrator": "rk", "rtol": 1e-5, "atol": 1e-7}),
    ("simulate", "--scenario", SCENARIOS / "turn.yaml", DATA_PARAMS, {"interpolate": True}),
    ("simulate", "--scenario", SCENARIOS / "turn.yaml", DATA_PARAMS, {"project": False, "alpha": 5.0}),
    ("inverse", "--motion", REFERENCE / "hard_stop.motion.yaml", REFERENCE / "params_default.yaml", {}),
    ("inverse", "--motion", REFERENCE / "stepper_stall.motion.yaml", REFERENCE / "stepper_stall.params.yaml", {}),
    ("drive", "--motion", REFERENCE / "stepper_stall.motion.yaml", REFERENCE / "stepper_stall.params.yaml", {}),
    ("drive", "--motion", REFERENCE / "stepper_gentle.motion.yaml", REFERENCE / "stepper_gentle.params.yaml",
     {"integrator": "rk"}),
    ("track", "--tracking", TRACKING / "circle_kanayama_torque.yaml", DATA_PARAMS, {}),
    ("track", "--tracking", TRACKING / "lemniscate_kanayama_stepper.yaml", DATA_PARAMS, {"integrator": "rk"}),
    ("track", "--tracking", TRACKING / "wrong_model.yaml", DATA_PARAMS, {"integrator": "rk"}),
    ("inverse", "--motion", SOURCE / "examples" / "motions" / "trapezoid_turn.yaml",
     DATA_PARAMS, {"rtol": 1e-6}),
]


def cli_args(command, flag, inp, params, options):
    args = [command, "--params", str(params), flag, str(inp)]
    for key, value in options.items():
        if key == "interpolate":
            args.append("--interpolate")
        elif key == "project":
            args.append("--no-projection")
        else:
            args += [f"--{key.replace('_', '-')}", str(value)]
    return args


@pytest.mark.parametrize("command,flag,inp,params,options", CLI_RUNS,
                         ids=[f"{c}-{i.stem}-{'-'.join(map(str, o.values())) or 'default'}" for c, _, i, _, o in CLI_RUNS])
def test_same_numbers_as_the_cli(sim, tmp_path, command, flag, inp, params, options):
    out = tmp_path / "cli.csv"
    proc = run_cli(sim, cli_args(command, flag, inp, params, options), out)
    header, cli = read_csv(out)
    run = getattr(ricimaf, command)
    r = run(params, inp, **options)
    assert r.columns == header
    assert same_numbers(r.values, cli)
    # and the summary on standard error is the Result's (its last line; track's last two)
    lines = r.summary.text.count("\n") + 1
    assert r.summary.text == "\n".join(proc.stderr.strip().splitlines()[-lines:])


def test_solver_failure_keeps_the_rows_the_cli_writes(sim, tmp_path):
    out = tmp_path / "cli.csv"
    scenario = SCENARIOS / "bench10.yaml"
    proc = run_cli(sim, ["simulate", "--params", str(DATA_PARAMS), "--scenario", str(scenario), "--max-steps", "300"],
                   out, check=False)
    assert proc.returncode == 1
    header, cli = read_csv(out)
    assert 0 < cli.shape[0] < 1001
    with pytest.raises(ricimaf.SolverError) as info:
        ricimaf.simulate(DATA_PARAMS, scenario, max_steps=300)
    partial = info.value.result
    assert isinstance(info.value, RuntimeError)
    assert str(info.value) in proc.stderr
    assert partial.columns == header and same_numbers(partial.values, cli)
    assert partial.summary.rows == cli.shape[0] and partial.error is info.value
