"""The scenario schema: the published JSON Schema is the one the reader enforces.

``docs/scenario.schema.json`` is generated from :mod:`slungload.schema`; here it is checked
to be up to date, to accept every built-in scenario and to refuse what the reader refuses,
with an independent JSON Schema validator (jsonschema).
"""

from __future__ import annotations

import json
import tomllib
from importlib import resources
from pathlib import Path

import jsonschema
import pytest

from slungload import schema
from slungload.scenario import ScenarioError, builtin_scenarios, load_scenario

DOC = Path(__file__).resolve().parents[1] / "docs" / "scenario.schema.json"


@pytest.fixture(scope="module")
def validator() -> jsonschema.Draft202012Validator:
    doc = json.loads(DOC.read_text(encoding="utf-8"))
    jsonschema.Draft202012Validator.check_schema(doc)
    return jsonschema.Draft202012Validator(doc)


def test_published_schema_is_up_to_date():
    assert DOC.read_text(encoding="utf-8") == schema.json_schema(), (
        "docs/scenario.schema.json is out of date: run python -m slungload.schema")


@pytest.mark.parametrize("name", builtin_scenarios())
def test_builtin_scenarios_follow_the_schema(validator, name):
    text = resources.files("slungload.scenarios").joinpath(f"{name}.toml").read_text("utf-8")
    validator.validate(tomllib.loads(text))


BASE = {"trajectory": {"kind": "hover"}, "controller": {"kind": "mba"}}


@pytest.mark.parametrize(("doc", "needle"), [
    ({**BASE, "params": {"cable_length": True}}, "[params] cable_length = true: must be a number"),
    ({**BASE, "params": {"cable_length": "1.5"}}, '[params] cable_length = "1.5"'),
    ({**BASE, "params": {"cable_length": 0.0}},
     "cable_length = 0.0: must be in [0.0001, 10000] (m)"),
    ({**BASE, "params": {"inertia": [1.0, 2.0]}}, "[params] inertia = [1.0, 2.0]: must be "
                                                  "three numbers"),
    ({**BASE, "scenario": {"control_rate": 10.0}},
     "control_rate = 10.0: must be in [50, 100000] (Hz): slower, the tuned loops go"),
    ({**BASE, "scenario": {"control_rate": 1e9}}, "control_rate = 1000000000.0: must be "),
    ({**BASE, "scenario": {"substeps": 1.5}}, "[scenario] substeps = 1.5: must be an integer"),
    ({**BASE, "initial": {"alpha": 1.6}}, "[initial] alpha = 1.6"),
    ({**BASE, "shaper": {"kind": "zvd", "damping": 1.0}}, "[shaper] damping = 1.0: must be"),
    ({**BASE, "wind": {}}, "unknown section [wind]; allowed are [scenario], [params]"),
    ({**BASE, "params": {"mass": 1.0}}, "[params] unknown key 'mass'; allowed are m, m_load"),
    ({"controller": {"kind": "mba"}}, "missing section [trajectory]"),
    ({**BASE, "controller": {"gains": "tuned"}}, "[controller] missing key 'kind'"),
    ({**BASE, "controller": {"kind": "mba", "gains": 5}}, "gains = 5: must be a string or a "
                                                         "table"),
    ({**BASE, "params": 3}, "[params] must be a table"),
    # the winds' keys, shapes and ranges, so that an editor catches them as they are typed
    ({**BASE, "environment": {"wind": {"kind": "gust", "amplitude": 4.0}}},
     "[environment.wind] amplitude = 4.0: must be three numbers (m/s)"),
    ({**BASE, "environment": {"wind": [{"kind": "gust", "amplitude": [4.0, 0.0]}]}},
     "amplitude = [4.0, 0.0]: must be three numbers (m/s)"),
    ({**BASE, "environment": {"wind": {"kind": "constant", "sped": 3.0}}},
     "[environment.wind] unknown key 'sped'; allowed are kind, velocity"),
    ({**BASE, "environment": {"wind": [{"kind": "dryden", "yaw": 1.0}]}},
     "[environment.wind] unknown key 'yaw'"),
    ({**BASE, "environment": {"wind": {"kind": "dryden", "altitude": 1.0}}},
     "altitude = 1.0: must be in [3.048, 304.8] (m)"),
    ({**BASE, "environment": {"wind": {"kind": "dryden", "seed": -1}}}, "seed = -1: must be >= 0"),
    ({**BASE, "environment": {"wind": {"kind": "dryden", "sigma": [1.0, -1.0, 0.0]}}},
     "sigma[1] = -1.0: must be >= 0 (m/s)"),
    ({**BASE, "environment": {"wind": {"kind": "gust", "amplitude": [1.0, 0.0, 0.0],
                                       "length": 0.0}}}, "length = 0.0: must be > 0 (s)"),
    ({**BASE, "disturbance": [{"at": -1.0, "impulse": [0.1, 0.0, 0.0]}]},
     "at = -1.0: must be >= 0 (s)"),
    ({**BASE, "disturbance": [{"impulse": [0.1, 0.0]}]}, "impulse = [0.1, 0.0]: must be three "
                                                         "numbers"),
])
def test_the_reader_and_the_json_schema_refuse_the_same(validator, doc, needle):
    with pytest.raises(schema.SchemaError) as exc:
        schema.validate(doc, "f.toml")
    msg = str(exc.value)
    assert msg.startswith("f.toml: ") and "\n" not in msg
    assert needle in msg, msg
    assert not validator.is_valid(doc), doc


def test_a_schema_error_reaches_the_user_as_a_scenario_error(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text('[trajectory]\nkind = "hover"\n[controller]\nkind = "mba"\n'
                    "[params]\ncable_length = true\n", encoding="utf-8")
    with pytest.raises(ScenarioError, match=r"bad.toml: \[params\] cable_length = true"):
        load_scenario(path)


@pytest.mark.parametrize("wind", [
    {"kind": "constant", "velocity": [1.0, 0.0, 0.0], "amplitude": [1.0, 0.0, 0.0]},
    {"kind": "gust", "start": 1.0},  # no amplitude
    {"kind": "dryden", "velocity": [1.0, 0.0, 0.0]},
])
def test_the_json_schema_checks_each_wind_kinds_keys(validator, wind):
    """Per kind (which the reader checks as it builds the wind): an editor catches a key of
    another kind and a missing amplitude or velocity."""
    doc = {**BASE, "environment": {"wind": wind}}
    assert not validator.is_valid(doc)
    with pytest.raises(ScenarioError):
        from slungload.scenario import _disturbances

        _disturbances("f.toml", doc)
    ok = {"constant": {"velocity": [1.0, 0.0, 0.0]}, "gust": {"amplitude": [1.0, 0.0, 0.0]},
          "dryden": {"heading_deg": 30.0, "seed": 2}}[wind["kind"]]
    assert validator.is_valid({**BASE, "environment": {"wind": {"kind": wind["kind"], **ok}}})
