"""ricimaf.identify (docs/model.md section 16) on the public dataset torque_pose: the same figures as
the command line's report, the dataset's rule against its independent fit, and bad input as
ValueError with the loader's message."""

import math

import numpy as np
import pytest
import yaml

import ricimaf
from conftest import REFERENCE

DATASET = REFERENCE / "ident" / "torque_pose"


@pytest.fixture(scope="module")
def fit():
    return ricimaf.identify(DATASET / "start.params.yaml", DATASET / "experiments.yaml")


def test_the_fit_meets_the_dataset_rule(fit):
    expected = yaml.safe_load((DATASET / "EXPECTED.yaml").read_text())
    assert fit.converged
    assert fit.keys == expected["fit"]
    for k in fit.keys:
        # the rule of tests/reference/README.md, "Identification dataset"
        assert abs(fit.estimate[k] - expected["truth"][k]) <= 3 * fit.std_error[k], k
        assert abs(fit.estimate[k] - expected["estimates"][k]) <= expected["std_errors"][k], k
        assert expected["std_errors"][k] / 1.5 <= fit.std_error[k] <= 1.5 * expected["std_errors"][k], k
        assert fit.fitted[k] == fit.estimate[k]  # the fitted Params carry the estimates
    assert abs(fit.chi2_reduced - expected["chi2_reduced"]) <= 0.1 * expected["chi2_reduced"]
    assert np.all(np.abs(fit.correlation - np.array(expected["correlation"])) <= 0.1)
    for name, e in fit.experiments.items():
        assert abs(e.rms_after - expected["rms_after"][name]) <= 0.1 * expected["rms_after"][name] + 0.05
        assert e.holdout == (name in expected["holdout"])
    assert fit.unresolved == [] and fit.at_bound == []


def test_the_report_text_is_the_result(fit):
    report = yaml.safe_load(fit.report_yaml)
    for k in fit.keys:
        assert report["parameters"][k]["estimate"] == fit.estimate[k]
        assert report["parameters"][k]["std_error"] == fit.std_error[k]
    assert report["chi2_reduced"] == fit.chi2_reduced
    assert fit.summary.startswith("ricimaf-sim identify: converged")


def test_bad_input_is_a_value_error(tmp_path):
    bad = tmp_path / "e.yaml"
    bad.write_text("fit: [inertia.mass]\nexperiments: []\n")
    with pytest.raises(ValueError, match=r"e.yaml:1:7: fit\[0\] = inertia.mass is not a real-valued key"):
        ricimaf.identify(DATASET / "start.params.yaml", bad)
    with pytest.raises(ValueError, match="step"):
        ricimaf.identify(DATASET / "start.params.yaml", DATASET / "experiments.yaml", step=0.0)
    assert math.isfinite(ricimaf.Params()["inertia.chassis_mass"])
