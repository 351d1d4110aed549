"""The robot's layout from the module (include/ricimaf/layout.hpp): the names of docs/files.md's
columns (written out here from that text), their units, and the columns of a run in that order."""

import ricimaf
from conftest import DATA_PARAMS, SCENARIOS


def test_names_are_the_interface_columns():
    assert ricimaf.COORDINATES == ("x", "y", "psi", "theta_r", "theta_l", "sigma", "theta_c")
    assert ricimaf.RATES == ("dtheta_r", "dtheta_l", "dsigma", "dtheta_c")
    assert ricimaf.TORQUES == ("tau_r", "tau_l")
    assert ricimaf.MULTIPLIERS == ("lambda_lat", "lambda_r", "lambda_l", "lambda_caster_roll",
                                   "lambda_caster_lat")
    assert ricimaf.NORMAL_LOADS == ("normal_r", "normal_l", "normal_caster")
    assert ricimaf.GRIPS == ("grip_r", "grip_l", "grip_caster")
    assert ricimaf.WHEELS == ("r", "l") and ricimaf.CONTACTS == ("r", "l", "caster")


def test_units():
    u = ricimaf.UNITS
    assert [u[n] for n in ricimaf.COORDINATES] == ["m", "m"] + ["rad"] * 5
    assert {u[n] for n in ricimaf.RATES} == {"rad/s"}
    assert {u[n] for n in ricimaf.TORQUES} == {"N m"}
    assert {u[n] for n in ricimaf.MULTIPLIERS + ricimaf.NORMAL_LOADS} == {"N"}
    assert {u[n] for n in ricimaf.GRIPS} == {"1"}


def test_a_run_has_the_layout_columns_with_their_units():
    r = ricimaf.simulate(DATA_PARAMS, SCENARIOS / "turn.yaml", integrator="rk")
    expected = ["t", *ricimaf.COORDINATES, *ricimaf.RATES, "v", "omega", *ricimaf.TORQUES, *ricimaf.MULTIPLIERS,
                "kinetic_energy", "constraint_residual", *ricimaf.NORMAL_LOADS, *ricimaf.GRIPS]
    assert list(r.columns) == expected
    for name in expected:
        if name in ricimaf.UNITS:
            assert r.units[name] == ricimaf.UNITS[name]
