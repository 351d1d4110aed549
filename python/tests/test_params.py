"""ricimaf.Params: the parameter file's keys, its checks and its sentences."""

import copy
import math
import pickle
import re

import numpy as np
import pytest

import ricimaf
from conftest import DATA_PARAMS, REFERENCE

yaml = pytest.importorskip("yaml")  # PyYAML (python3-yaml, with python3-dask): an independent reader


def file_values(path):
    """The file's values as {"section.key": value}, read by PyYAML."""
    doc = yaml.safe_load(open(path))
    return {f"{s}.{k}": v for s, body in doc.items() for k, v in body.items()}


def without_position(message, source):
    return re.sub(r"^" + re.escape(source) + r"(:\d+:\d+)?: ", "", message)


def test_file_values_by_name():
    p = ricimaf.Params.from_file(DATA_PARAMS)
    expected = file_values(DATA_PARAMS)
    # data/params.yaml leaves out docs/model.md section 15's keys, which take their defaults
    section15 = {"stepper.driver": "ideal", "stepper.current_bandwidth": 3000.0,
                 "stepper.voltage_gradient": expected["stepper.holding_torque"] / (2**0.5 * expected["stepper.rated_current"]),
                 "stepper.microsteps": 0}
    assert sorted(p.keys()) == sorted(list(expected) + list(section15))
    for key, value in section15.items():
        assert p[key] == pytest.approx(value, rel=1e-15) and type(p[key]) is type(value), key
    for key, value in expected.items():
        assert p[key] == value and type(p[key]) is type(value), key
    assert p.has_stepper and isinstance(p["stepper.rotor_teeth"], int)


def test_defaults_are_the_data_file():
    assert ricimaf.Params() == ricimaf.Params.from_file(DATA_PARAMS)


def test_dict_and_yaml_text_and_file_agree():
    doc = yaml.safe_load(open(DATA_PARAMS))
    flat = file_values(DATA_PARAMS)
    from_file = ricimaf.Params.from_file(DATA_PARAMS)
    assert ricimaf.Params(doc) == from_file
    assert ricimaf.Params.from_dict(flat) == from_file
    assert ricimaf.Params.from_yaml(open(DATA_PARAMS).read()) == from_file
    assert ricimaf.Params.from_yaml(from_file.to_yaml()) == from_file
    assert ricimaf.Params(from_file.to_dict()) == from_file


def test_reference_params_have_no_stepper_and_neutral_defaults():
    p = ricimaf.Params.from_file(REFERENCE / "params_default.yaml")
    assert not p.has_stepper and "stepper.rotor_teeth" not in p
    with pytest.raises(KeyError, match="no stepper"):
        p["stepper.rotor_teeth"]
    with pytest.raises(KeyError, match="no stepper"):
        p["stepper.damping"] = 0.01
    # a motor or friction key left out takes its neutral value (docs/files.md, docs/model.md section 3)
    doc = yaml.safe_load(open(REFERENCE / "params_default.yaml"))
    del doc["motor"], doc["friction"]
    q = ricimaf.Params(doc)
    assert (q["motor.rotor_inertia"], q["motor.gear_ratio"], q["friction.axle_viscous"],
            q["friction.swivel_viscous"], q["friction.ground_mu"]) == (0.0, 1.0, 0.0, 0.0, 0.8)


def test_run_current_defaults_to_rated_current():
    doc = yaml.safe_load(open(DATA_PARAMS))
    del doc["stepper"]["run_current"]
    p = ricimaf.Params(doc)
    assert p["stepper.run_current"] == doc["stepper"]["rated_current"]


# Mutations of data/params.yaml: (key, value as written). PyYAML reads each text to a Python value
# whose repr is the same text, so the dict and the file say the value the same way.
BAD_VALUES = [
    ("geometry.caster_trail", "0"),
    ("geometry.wheel_radius", "-0.04"),
    ("geometry.com_height", "-1.5"),
    ("inertia.chassis_mass", ".nan"),
    ("inertia.wheel_mass", "-.inf"),
    ("motor.gear_ratio", ".inf"),
    ("friction.ground_mu", "-0.1"),
    ("stepper.rotor_teeth", "0"),
    ("stepper.rotor_teeth", "50.5"),
    ("stepper.rotor_teeth", "3000000000"),
    ("stepper.phase_inductance", "0.0"),
]


def mutated_text(key, text):
    section, name = key.split(".")
    lines, inside = [], None
    for line in open(DATA_PARAMS).read().splitlines():
        if re.match(r"^\w", line):
            inside = line.rstrip(":")
        if inside == section and re.match(rf"^  {name}:", line):
            line = f"  {name}: {text}"
        lines.append(line)
    return "\n".join(lines) + "\n"


@pytest.mark.parametrize("key,text", BAD_VALUES)
def test_bad_values_give_the_loaders_sentence(key, text):
    doc = mutated_text(key, text)
    with pytest.raises(ValueError) as from_file:
        ricimaf.Params.from_yaml(doc, "params.yaml")
    message = without_position(str(from_file.value), "params.yaml")
    assert key in message
    # a dict with the same value says the same, without the position
    with pytest.raises(ValueError) as from_dict:
        ricimaf.Params(yaml.safe_load(doc))
    assert str(from_dict.value) == message
    # and so does a change of that one key
    p = ricimaf.Params()
    before = p.to_dict()
    with pytest.raises(ValueError) as from_set:
        p[key] = yaml.safe_load(f"v: {text}")["v"]
    assert str(from_set.value) == message
    assert p.to_dict() == before  # unchanged


@pytest.mark.parametrize("edit,source_message", [
    (lambda d: d["geometry"].update(wheel_diameter=0.08), "unknown key geometry.wheel_diameter"),
    (lambda d: d.update(gearbox={"ratio": 2}), "unknown section 'gearbox'"),
    (lambda d: d["inertia"].pop("chassis_mass"), "missing required key(s): inertia.chassis_mass"),
    (lambda d: d["stepper"].pop("holding_torque"), "missing required key(s): stepper.holding_torque"),
])
def test_structure_errors_give_the_loaders_sentence(edit, source_message):
    doc = yaml.safe_load(open(DATA_PARAMS))
    edit(doc)
    with pytest.raises(ValueError) as from_file:
        ricimaf.Params.from_yaml(yaml.safe_dump(doc), "p.yaml")
    message = without_position(str(from_file.value), "p.yaml")
    assert source_message in message
    with pytest.raises(ValueError) as from_dict:
        ricimaf.Params(doc)
    assert str(from_dict.value) == message


@pytest.mark.parametrize("value", ["0.04", None, True, [0.04], {"v": 1}, 1j])
def test_wrong_kinds_are_type_errors_naming_the_key(value):
    p = ricimaf.Params()
    with pytest.raises(TypeError, match=r"geometry\.wheel_radius"):
        p["geometry.wheel_radius"] = value
    doc = yaml.safe_load(open(DATA_PARAMS))
    doc["geometry"]["wheel_radius"] = value
    with pytest.raises(TypeError, match=r"geometry\.wheel_radius"):
        ricimaf.Params(doc)


def test_numpy_numbers_and_flat_keys():
    p = ricimaf.Params()
    p["inertia.chassis_mass"] = np.float32(1.75)
    p["stepper.rotor_teeth"] = np.int64(100)
    assert p["inertia.chassis_mass"] == 1.75 and p["stepper.rotor_teeth"] == 100
    with pytest.raises(ValueError, match="given twice"):
        ricimaf.Params({**ricimaf.Params().to_dict(), "geometry.wheel_radius": 0.05})


def test_unknown_item_is_a_key_error():
    p = ricimaf.Params()
    with pytest.raises(KeyError, match="unknown key geometry.radius"):
        p["geometry.radius"]
    with pytest.raises(KeyError):
        p["wheel_radius"] = 1.0
    assert p.get("geometry.radius", 3) == 3 and "geometry.radius" not in p


def test_update_is_all_or_nothing_and_replace_copies():
    p = ricimaf.Params()
    with pytest.raises(ValueError, match="inertia.wheel_mass"):
        p.update({"geometry.caster_trail": 0.03, "inertia.wheel_mass": -1})
    assert p["geometry.caster_trail"] == 0.02
    q = p.replace({"geometry": {"caster_trail": 0.03}})
    assert q["geometry.caster_trail"] == 0.03 and p["geometry.caster_trail"] == 0.02
    p.update({"friction.ground_mu": 0.5})
    assert p["friction.ground_mu"] == 0.5


def test_has_stepper_switch():
    p = ricimaf.Params()
    p.has_stepper = False
    assert "stepper.damping" not in p and len(p) == 22
    with pytest.raises(ValueError, match="no stepper"):
        p.update({"stepper.damping": 0.01})
    p.has_stepper = True
    assert len(p) == 35 and p["stepper.damping"] == 5.0e-3  # 9 keys of docs/model.md 13, 4 of section 15


def test_pickle_copy_and_total_mass():
    p = ricimaf.Params()
    p["inertia.chassis_mass"] = 1.6
    for q in (pickle.loads(pickle.dumps(p)), copy.copy(p), copy.deepcopy(p), p.copy()):
        assert q == p and q is not p
    # m = m_c + 2 m_w + m_f + m_cw (docs/model.md section 10)
    assert math.isclose(p.total_mass, 1.6 + 2 * 0.06 + 0.01 + 0.015, rel_tol=1e-15)


def test_file_errors():
    with pytest.raises(ValueError, match="cannot open parameter file"):
        ricimaf.Params.from_file("/nonexistent/params.yaml")
    with pytest.raises(ValueError, match="malformed YAML"):
        ricimaf.Params.from_yaml("geometry: [1, 2", "bad.yaml")
    with pytest.raises(TypeError):
        ricimaf.Params([1, 2, 3])


def test_electrical_keys():
    """docs/model.md section 15's keys: the driver a word, microsteps an int 0..256, the loader's sentences."""
    p = ricimaf.Params()
    p["stepper.driver"] = "voltage"
    p["stepper.microsteps"] = 16
    assert p["stepper.driver"] == "voltage" and p["stepper.microsteps"] == 16
    assert "driver: voltage" in p.to_yaml() and ricimaf.Params.from_yaml(p.to_yaml()) == p
    with pytest.raises(ValueError, match="stepper.driver = chopper is not allowed; allowed: one of ideal, current, voltage"):
        p["stepper.driver"] = "chopper"
    with pytest.raises(TypeError, match="stepper.driver"):
        p["stepper.driver"] = 1
    with pytest.raises(ValueError, match="stepper.microsteps = 257 is out of range; allowed: an integer from 0 to 256"):
        p["stepper.microsteps"] = 257
    with pytest.raises(ValueError, match="stepper.current_bandwidth = 0 is out of range"):
        p["stepper.current_bandwidth"] = 0
    d = p.to_dict()
    del d["stepper"]["voltage_gradient"]
    q = ricimaf.Params.from_dict(d)  # a dict without the gradient gets K_m, as a file does
    assert q["stepper.voltage_gradient"] == pytest.approx(0.4 / (2**0.5 * 1.7), rel=1e-15)
    curve = ricimaf.dynamometer_curve(p.replace({"stepper.microsteps": 0}))
    assert list(curve) == ["full_steps_per_s", "motor_rev_per_s", "wheel_rate", "robot_speed", "torque_motor",
                           "torque_wheel", "torque_motor_ideal", "unstable"]
    assert curve["unstable"][-1] == 1.0 and curve["full_steps_per_s"][0] == 0.0
    with pytest.raises(ValueError, match="acceleration = 0: must be"):
        ricimaf.dynamometer_curve(p, acceleration=0.0)
    with pytest.raises(ValueError, match="needs stepper.driver current or voltage"):
        ricimaf.dynamometer_curve(ricimaf.Params())
