"""The commands' descriptions (ricimaf/commands/command.hpp, ``_core.commands()``) against what
Python writes out by hand: the public functions' signatures, the stubs of _core.pyi, the
summary's dataclasses (``_core.report_fields()``), and the bounds that the options' checks apply."""

import ast
import dataclasses
import inspect
import math
import re
from pathlib import Path

import pytest

import ricimaf
from ricimaf import _core, _results
from conftest import DATA_PARAMS, SCENARIOS

DESCRIPTIONS = _core.commands()
PYTHON_COMMANDS = [name for name, info in DESCRIPTIONS.items() if info["python"]]
STUBS = Path(ricimaf.__file__).with_name("_core.pyi")
#: the annotation each option kind has in the public functions (the module uses postponed annotations)
ANNOTATION = {"real": "float", "integer": "int", "count": "int", "flag": "bool", "choice": "str"}


def keyword_options(info):
    return [o for o in info["options"] if o["scope"] == "everywhere" and o["kind"] in ANNOTATION]


def test_every_command_is_described_once():
    assert list(DESCRIPTIONS) == ["simulate", "inverse", "drive", "pullout", "track"]
    assert PYTHON_COMMANDS == list(ricimaf.COMMANDS) == ["simulate", "inverse", "drive", "track"]
    for name, info in DESCRIPTIONS.items():
        names = [o["name"] for o in info["options"]]
        assert len(set(names)) == len(names), name
        for o in info["options"]:
            assert o["help"], (name, o["name"])
            if o["kind"] in ("real", "integer", "count") and o["default"] is not None:  # None: the run's own
                assert o["min"] <= o["default"] <= o["max"], (name, o["name"])
            if o["kind"] == "choice":
                assert o["default"] in o["choices"], (name, o["name"])


@pytest.mark.parametrize("name", PYTHON_COMMANDS)
def test_signature_is_the_description(name):
    info = DESCRIPTIONS[name]
    parameters = list(inspect.signature(getattr(ricimaf, name)).parameters.values())
    positional = [p for p in parameters if p.kind is inspect.Parameter.POSITIONAL_OR_KEYWORD]
    keywords = [p for p in parameters if p.kind is inspect.Parameter.KEYWORD_ONLY]
    assert len(positional) + len(keywords) == len(parameters)
    assert [p.name for p in positional] == ["params", info["input"]]
    assert ricimaf.COMMANDS[name].input_key == info["input"]
    # keyword-only: the order is not the description's (that is --help's), the set is
    options = {o["name"]: o for o in keyword_options(info)}
    assert sorted(p.name for p in keywords) == sorted(options)
    for p in keywords:
        o = options[p.name]
        # an option whose default the run computes (max_steps: the default step budget) is None there
        expected = ANNOTATION[o["kind"]] if o["default"] is not None else f"Optional[{ANNOTATION[o['kind']]}]"
        assert p.annotation == expected, (name, p.name)
        assert type(p.default) is type(o["default"]) and p.default == o["default"], (name, p.name, p.default)


def pybind_parameters(function):
    """The parameter names of a pybind11 function, from the signature line of its docstring."""
    first = function.__doc__.splitlines()[0]
    inside = first[first.index("(") + 1 : first.rindex(")")]
    return [part.split(":")[0].strip() for part in re.split(r",\s*(?![^\[]*\])", inside) if part.strip()]


def test_stubs_are_the_module():
    tree = ast.parse(STUBS.read_text())
    stubs = {}
    for node in tree.body:
        if isinstance(node, ast.FunctionDef):
            stubs.setdefault(node.name, []).append([a.arg for a in node.args.args])
    functions = {n: f for n, f in vars(_core).items() if callable(f) and not isinstance(f, type) and not n.startswith("__")}
    assert sorted(stubs) == sorted(functions)
    for name, function in functions.items():
        if len(stubs[name]) == 1:  # overloads: each its own signature
            assert stubs[name][0] == pybind_parameters(function), name


@pytest.mark.parametrize(
    "dataclass, key",
    [
        (_results.ContactSummary, "contact"),
        (_results.MotorReport, "motor"),
        (_results.MotorTorqueNeed, "torque_need_motor"),
        (_results.MotorElectrical, "electrical_motor"),
        (_results.TrackingSummary, "tracking"),
    ],
)
def test_report_dataclasses_are_the_fields(dataclass, key):
    fields = _core.report_fields()[key]
    assert [f.name for f in dataclasses.fields(dataclass)] == [name for name, _, _ in fields]
    for f, (_, _, kind) in zip(dataclasses.fields(dataclass), fields):
        assert f.type == kind, (key, f.name)


def test_summary_is_the_base_fields_then_the_reports():
    fields = [f.name for f in dataclasses.fields(_results.Summary)]
    base = [name for name, _, _ in _core.report_fields()["summary"]]
    assert fields[: len(base)] == base
    reports = []
    for info in DESCRIPTIONS.values():
        reports += [r for r in info["reports"] if r not in reports]
    assert sorted(fields[len(base) :]) == sorted(["text"] + reports)
    assert _core.report_fields()["stepper"][0][0] == "motors" and _core.report_fields()["torque_need"][0][0] == "motors"


def inputs_of(name):
    return {
        "scenario": SCENARIOS / "turn.yaml",
        "motion": SCENARIOS.parent / "motions" / "trapezoid_turn.yaml",
        "tracking": SCENARIOS.parent / "tracking" / "circle_kanayama_torque.yaml",
    }[DESCRIPTIONS[name]["input"]]


@pytest.mark.parametrize("name", PYTHON_COMMANDS)
def test_bounds_of_the_description_hold(name):
    """Each bounded real option of a command: its bounds are accepted, a value beyond each is a
    ValueError naming it (the job is only prepared: nothing runs)."""
    command = ricimaf.COMMANDS[name]
    data = inputs_of(name)
    checked = 0
    for o in keyword_options(DESCRIPTIONS[name]):
        if o["kind"] != "real":
            continue
        for bound, beyond in ((o["min"], o["min"] / 2 if o["min"] > 0 else o["min"] - 1), (o["max"], o["max"] * 2)):
            if not math.isfinite(bound):
                continue
            command.prepare(DATA_PARAMS, data, **{o["name"]: bound})
            with pytest.raises(ValueError, match=rf"^{o['name']} = "):
                command.prepare(DATA_PARAMS, data, **{o["name"]: beyond})
            checked += 1
    assert checked >= 4  # rtol and atol, both ends


def test_unknown_option_is_a_type_error():
    with pytest.raises(TypeError, match=r"drive\(\) got an unexpected keyword argument 'alpha'"):
        ricimaf.COMMANDS["drive"].prepare(DATA_PARAMS, inputs_of("drive"), alpha=1.0)
    with pytest.raises(ValueError, match="the commands are simulate, inverse, drive, track"):
        _core.prepare("pullout", ricimaf.Params.from_file(DATA_PARAMS), None, {})
